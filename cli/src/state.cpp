#include "instinct/host/state.h"

#include "instinct/host/plan_desc.h"

#include <sstream>

namespace instinct::host {

bool ElementState::operator==(const ElementState& o) const {
  return kind == o.kind && id == o.id && executions == o.executions && successes == o.successes &&
         status == o.status && priority == o.priority && runtimePriority == o.runtimePriority &&
         intervalCounter == o.intervalCounter && rampCounter == o.rampCounter && latched == o.latched &&
         ceState == o.ceState && retryCount == o.retryCount && current == o.current &&
         apeState == o.apeState && checkForComplete == o.checkForComplete;
}

const char* driveStatusName(DriveStatus s) {
  switch (s) {
    case DriveStatus::NotRunning: return "NOT_RUNNING";
    case DriveStatus::Running: return "RUNNING";
    case DriveStatus::Interrupted: return "INTERRUPTED";
  }
  return "?";
}

const char* ceStateName(CEState s) {
  switch (s) {
    case CEState::NotTested: return "NOT_TESTED";
    case CEState::Succeeded: return "SUCCEEDED";
    case CEState::InProgress: return "IN_PROGRESS";
    case CEState::Failed: return "FAILED";
    case CEState::Errored: return "ERRORED";
    case CEState::NotReleased: return "NOT_RELEASED";
  }
  return "?";
}

std::string ElementState::str() const {
  std::ostringstream s;
  s << kindName(kind) << " " << id << ": exec=" << executions << " succ=" << successes;
  switch (kind) {
    case Kind::Drive:
      s << " status=" << driveStatusName(status) << " priority=" << priority << " runtimePriority=" << runtimePriority
        << " interval=" << intervalCounter << " ramp=" << rampCounter << " latched=" << latched;
      break;
    case Kind::CompetenceElement:
      s << " state=" << ceStateName(ceState) << " retry=" << retryCount << " latched=" << latched;
      break;
    case Kind::Competence:
    case Kind::ActionPattern: s << " current=" << current; break;
    case Kind::ActionPatternElement:
      s << " state=" << (apeState == APEState::Succeeded ? "SUCCEEDED" : "NOT_TESTED");
      break;
    case Kind::Action: s << " checkForComplete=" << checkForComplete; break;
  }
  return s.str();
}

std::string PlanState::diff(const PlanState& other, const char* a, const char* b) const {
  std::ostringstream s;
  for (const auto& [id, e] : elements) {
    auto it = other.elements.find(id);
    if (it == other.elements.end())
      s << a << " only: " << e.str() << "\n";
    else if (it->second != e)
      s << a << ": " << e.str() << "\n" << b << ": " << it->second.str() << "\n";
  }
  for (const auto& [id, e] : other.elements)
    if (!elements.count(id)) s << b << " only: " << e.str() << "\n";
  return s.str();
}

template <class Id>
PlanState snapshot(const Planner<Id>& p) {
  PlanState out;
  const auto& v = p.view();
  const Runtime<Id>& rt = p.runtime();
  for (uint8_t k = 0; k < kKinds; ++k) {
    const Kind kind = static_cast<Kind>(k);
    for (Id i = 0; i < v.n(kind); ++i) {
      ElementState e;
      e.kind = kind;
      e.id = v.idOf(kind, i);
#if INSTINCT_COUNTERS
      e.executions = rt.counter(kind, i).executions;
      e.successes = rt.counter(kind, i).successes;
#endif
      switch (kind) {
        case Kind::Drive: {
          const DriveRt<Id>& d = rt.drives[i];
          e.status = static_cast<DriveStatus>(d.flags & rtbits::kDriveStatus);
          e.latched = d.flags & rtbits::kDriveLatched;
          e.priority = d.priority;
          e.runtimePriority = d.runtimePriority;
          e.intervalCounter = d.intervalCounter;
          e.rampCounter = d.rampCounter;
          break;
        }
        case Kind::CompetenceElement:
          e.ceState = rt.ceState(i);
          e.latched = rt.ceLatched(i);
          e.retryCount = rt.retry[i];
          break;
        case Kind::Competence: {
          const Id c = rt.competenceCurrent[i];
          e.current = c ? v.idOf(Kind::CompetenceElement, static_cast<Id>(c - 1)) : 0;
          break;
        }
        case Kind::ActionPattern: {
          const Id c = rt.patternCurrent[i];
          e.current = c ? v.idOf(Kind::ActionPatternElement, static_cast<Id>(c - 1)) : 0;
          break;
        }
        case Kind::ActionPatternElement: {
          // Implicit in the core: the elements before `current` in its run.
          Id parent = 0;
          while (parent + 1u < v.n(Kind::ActionPattern) && i >= v.endAPE(parent)) ++parent;
          const Id c = rt.patternCurrent[parent];
          e.apeState = c && i < c - 1 ? APEState::Succeeded : APEState::NotTested;
          break;
        }
        case Kind::Action: e.checkForComplete = rt.checkForCompleteOf(i); break;
      }
      out.elements[e.id] = e;
    }
  }
  return out;
}

template PlanState snapshot<uint8_t>(const Planner<uint8_t>&);
template PlanState snapshot<uint16_t>(const Planner<uint16_t>&);

}  // namespace instinct::host
