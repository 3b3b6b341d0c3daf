// Runtime state of a plan, element by element, in a form both the core and
// the reference model can produce, so the property tests can compare them
// after every cycle (SPEC §2 lists the state).
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "instinct/planner.h"

namespace instinct::host {

struct ElementState {
  Kind kind = Kind::Action;
  uint32_t id = 0;
  uint16_t executions = 0, successes = 0;
  // Drive
  DriveStatus status = DriveStatus::NotRunning;
  uint32_t priority = 0, runtimePriority = 0, intervalCounter = 0, rampCounter = 0;
  // Drive and CE: their releaser's latch
  bool latched = false;
  // CE
  CEState ceState = CEState::NotTested;
  uint32_t retryCount = 0;
  // Competence / Action Pattern: ID of the current CE / APE, 0 for none
  uint32_t current = 0;
  // APE
  APEState apeState = APEState::NotTested;
  // Action
  bool checkForComplete = false;

  bool operator==(const ElementState& o) const;
  bool operator!=(const ElementState& o) const { return !(*this == o); }
  std::string str() const;  // "CE 12: state=SUCCEEDED retry=0 latched=1 ..."
};

struct PlanState {
  std::map<uint32_t, ElementState> elements;  // by element ID
  bool operator==(const PlanState& o) const { return elements == o.elements; }
  // The elements that differ, one line each ("" when equal).
  std::string diff(const PlanState& other, const char* thisName = "core", const char* otherName = "model") const;
};

// The state of a core planner's plan (it must be checked well formed).
template <class Id>
PlanState snapshot(const Planner<Id>& planner);

const char* driveStatusName(DriveStatus s);
const char* ceStateName(CEState s);

}  // namespace instinct::host
