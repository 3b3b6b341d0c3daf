// SPEC §7 Executing a Competence (with Drive Execution Optimisation).
#include <initializer_list>

#include "tree.h"

namespace instinct::model {

namespace {

void setEveryCE(Competence& c, CEState s) {
  for (CompetenceElement* ce : c.elements) ce->state = s;
}

bool isOneOf(CEState s, std::initializer_list<CEState> states) {
  for (CEState x : states)
    if (s == x) return true;
  return false;
}

// Entry: "take the CE with the highest priority among those NOT_TESTED
// (after the first round, only those with priority at most the last tried
// priority; first in plan order on a tie; priority 0 is never taken — quirk)".
CompetenceElement* highestNotTested(const Competence& c, bool firstRound, uint32_t lastTriedPriority) {
  CompetenceElement* best = nullptr;
  for (CompetenceElement* ce : c.elements) {  // plan order
    if (ce->state != CEState::NotTested || ce->priority == 0) continue;
    if (!firstRound && ce->priority > lastTriedPriority) continue;
    if (best == nullptr || ce->priority > best->priority) best = ce;
  }
  return best;
}

// The three "next CE" searches: among the CEs in one of `states`, the one
// with the lowest priority that is >= p (or > p when `strictlyAbove`), first
// in plan order on a tie. Quirk: they "never find a CE whose priority is the
// largest value (255 in the 8-bit build, 65535 in the 16-bit build)".
CompetenceElement* lowestFrom(const Competence& c, uint32_t p, bool strictlyAbove,
                              std::initializer_list<CEState> states, uint32_t MAX) {
  CompetenceElement* best = nullptr;
  for (CompetenceElement* ce : c.elements) {  // plan order
    if (!isOneOf(ce->state, states)) continue;
    if (ce->priority == MAX) continue;  // quirk
    if (strictlyAbove ? ce->priority <= p : ce->priority < p) continue;
    if (best == nullptr || ce->priority < best->priority) best = ce;
  }
  return best;
}

// Resume: "If ce's child is an Action Pattern whose current is set (a
// running reflex) ..."
bool isRunningReflex(const CompetenceElement& ce) {
  return ce.child != nullptr && ce.child->kind == Kind::ActionPattern &&
         static_cast<const ActionPattern*>(ce.child)->current != nullptr;
}

}  // namespace

Status Model::Impl::executeCompetence(Competence& c, const Drive& drive) {
  // "executions++, emit executed."
  c.executions++;
  emit(Event::Executed, c);

  auto releases = [&](CompetenceElement& ce) {
    // A bad comparator's ERROR "counts as not released" (§3).
    return statusOf(checkReleaser(ce.releaser, ce, drive)) == SUCCESS;
  };

  // Entry or Resume choose the CE that runs, and run it; none ran when the
  // result is FAIL.
  CompetenceElement* ran = nullptr;
  Status r = FAIL;

  if (c.current == nullptr) {
    // **Entry (no current).** "Set every CE of this Competence to NOT_TESTED."
    setEveryCE(c, CEState::NotTested);
    bool firstRound = true;
    uint32_t lastTried = 0;
    for (;;) {
      CompetenceElement* ce = highestNotTested(c, firstRound, lastTried);
      if (ce == nullptr) break;  // "If there is none, the result is FAIL."
      // "check its releaser; if it releases, execute it (§5) and go to After
      // a CE ran; if not, mark it NOT_RELEASED and repeat."
      if (releases(*ce)) {
        r = executeCE(*ce, drive);
        ran = ce;
        break;
      }
      ce->state = CEState::NotReleased;
      firstRound = false;
      lastTried = ce->priority;
    }
  } else {
    // **Resume (current is set).** "Let ce = current and p = ce.priority.
    // Set back to NOT_TESTED every CE of this Competence at priority p that
    // is NOT_RELEASED."
    CompetenceElement* ce = c.current;
    const uint32_t p = ce->priority;
    for (CompetenceElement* x : c.elements)
      if (x->priority == p && x->state == CEState::NotReleased) x->state = CEState::NotTested;
    for (;;) {
      // "If ce's child is an Action Pattern whose current is set (a running
      // reflex), or ce's releaser releases, execute ce and go to After a CE
      // ran." (Higher-priority CEs are not looked at.)
      if (isRunningReflex(*ce) || releases(*ce)) {
        r = executeCE(*ce, drive);
        ran = ce;
        break;
      }
      // "Otherwise mark ce NOT_RELEASED. In AND mode the result is FAIL."
      ce->state = CEState::NotReleased;
      if (!c.useOR) break;
      // "In OR mode take the next CE of priority p that is NOT_TESTED (lowest
      // priority >= p, first in plan order); if it exists and has priority p,
      // set current to it and repeat with it in this same cycle; else the
      // result is FAIL."
      CompetenceElement* next = lowestFrom(c, p, false, {CEState::NotTested}, MAX);
      if (next == nullptr || next->priority != p) break;
      c.current = next;
      ce = next;
    }
  }

  Status result = FAIL;
  if (ran != nullptr) {
    // **After a CE ran**, with its result r; p is the priority of that CE.
    CompetenceElement& ce = *ran;
    const uint32_t p = ce.priority;
    switch (statusOf(r)) {
      case SUCCESS: {
        // "mark it SUCCEEDED. Find the next CE: among CEs that are NOT_TESTED
        // or NOT_RELEASED, the one with the lowest priority that is >= p (AND
        // mode) or > p (OR mode), first in plan order on a tie."
        ce.state = CEState::Succeeded;
        CompetenceElement* next =
            lowestFrom(c, p, /*strictlyAbove=*/c.useOR, {CEState::NotTested, CEState::NotReleased}, MAX);
        if (next != nullptr) {
          // "current = it and the result is IN_PROGRESS (with r's data)"
          c.current = next;
          result = withStatus(r, IN_PROGRESS);
        } else {
          // "the result is SUCCESS: the highest group — the goal — has succeeded"
          result = r;
        }
        break;
      }
      case IN_PROGRESS:
        // "mark it IN_PROGRESS, current = it, the result is r"
        ce.state = CEState::InProgress;
        c.current = &ce;
        result = r;
        break;
      default: {
        // "FAIL or ERROR: mark it FAILED or ERRORED."
        ce.state = statusOf(r) == FAIL ? CEState::Failed : CEState::Errored;
        result = r;
        if (c.useOR) {
          // "In OR mode, look for another CE of the same priority that is
          // NOT_TESTED or NOT_RELEASED (lowest priority >= p, first in plan
          // order); if it has priority p, current = it and the result is a
          // bare IN_PROGRESS (quirk: no data)."
          CompetenceElement* next = lowestFrom(c, p, false, {CEState::NotTested, CEState::NotReleased}, MAX);
          if (next != nullptr && next->priority == p) {
            c.current = next;
            result = IN_PROGRESS;
          }
        }
        break;
      }
    }
  }

  // **Finally**: "on SUCCESS emit success, successes++; on IN_PROGRESS emit
  // in-progress; on FAIL or ERROR emit fail or error. On SUCCESS, FAIL and
  // ERROR, clear current and set all its CEs to NOT_TESTED."
  emitResult(c, result);
  if (statusOf(result) != IN_PROGRESS) {
    c.current = nullptr;
    setEveryCE(c, CEState::NotTested);
  }
  return result;
}

}  // namespace instinct::model
