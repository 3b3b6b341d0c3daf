// Glue for the core properties: generate a plan and a scenario, load and run
// them on the core (events on), and hand the observation to a checker.
#pragma once
#include <string>

#include "support/observe.h"
#include "support/prop.h"

namespace instinct::prop {

struct Observed {
  const Case& kase;
  const PlanIndex& ix;
  const Observation& obs;
  LoadedCore& core;
  const host::Scenario& scenario;
};

using Checker = void (*)(const Observed&);

// Runs `check` on defaultCases generated cases with `bits`-bit IDs.
void runCoreProperty(int bits, Checker check, int defaultCases, rc::Gen<Generated> (*gen)(int) = genCase);

// Small helpers over one observed cycle.
const host::ElementState& st(const host::PlanState& s, uint32_t id);
bool isEvent(const Ev& e, Event ev, uint32_t id);
bool executedIn(const CycleObs& c, uint32_t id);
bool sensedIn(const CycleObs& c, uint32_t id);  // a sense event of its releaser
// The status of the element's result event in the cycle (success,
// in-progress, fail or error), or -1 when it emitted none.
int resultOf(const CycleObs& c, uint32_t id);
uint32_t driveRan(const CycleObs& c);  // 0: none
const char* statusName(int s);           // S F P E, "none"
std::string idList(const std::vector<uint32_t>& v);

}  // namespace instinct::prop
