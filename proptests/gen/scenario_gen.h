// Random scenarios (SPEC §13) for generated plans: sense values around the
// plan's thresholds (t-h-1, t-h, t-h+1, t-1, t, t+1, t+h-1, t+h, t+h+1 for
// both hysteresis values of every releaser on that sense) and random ones,
// action results S/F/P/E for its actionIDs, timer ticks (small, the plan's
// intervals, random) and cycles.
//
// A ScenarioSpec is generated without looking at the plan: each step says
// "a sense of the plan, pick k" or "sense ID 17", "a value of the plan for
// that sense, pick k" or "value -3", and is resolved against the plan only
// when written out. So when RapidCheck shrinks the plan, the scenario stays
// the same steps, and plan and scenario shrink together (genCase).
#pragma once
#include <rapidcheck.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "gen/plan_gen.h"

namespace instinct::prop {

struct Step {
  enum Type { Cycle, Sense, Action, Timers } type = Cycle;
  // Cycle: a = K. Sense: ID (planA: the plan's sense pickA) and value
  // (planB: the plan's value pickB, else b). Action: actionID (planA: the
  // plan's pickA, else a) and result b (a Status). Timers: units (planA: the
  // plan's interval or ramp interval pickA, else a).
  uint32_t a = 1;
  int32_t b = 0;
  bool planA = false, planB = false;
  uint32_t pickA = 0, pickB = 0;
};

struct ScenarioSpec {
  std::vector<Step> steps;
  uint64_t cycles() const;
};

// The scenario file for that plan.
std::string scenarioText(const PlanSpec& plan, const ScenarioSpec& s);
rc::Gen<ScenarioSpec> genScenario(int bits);

// A plan and a scenario, generated (and shrunk) together.
struct Generated {
  PlanSpec plan;
  ScenarioSpec scenario;
};
rc::Gen<Generated> genCase(int bits);
// genInterruptionPlan with a random scenario.
rc::Gen<Generated> genInterruptionCase(int bits);
void showValue(const Generated& g, std::ostream& os);

}  // namespace instinct::prop
