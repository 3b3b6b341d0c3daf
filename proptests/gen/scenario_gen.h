// Random scenarios (SPEC §13) over a generated plan: sense values around
// its thresholds (t-h-1, t-h, t-h+1, t-1, t, t+1, t+h-1, t+h, t+h+1 for both
// hysteresis values of every releaser on that sense) and random ones,
// action results S/F/P/E for its actionIDs, timer ticks and cycles.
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
  uint32_t a = 1;  // cycle count, sense ID, actionID or timer units
  int32_t b = 0;   // sense value or action status (instinct::Status)
};

struct ScenarioSpec {
  std::vector<Step> steps;
  uint64_t cycles() const;
};

std::string scenarioText(const ScenarioSpec& s);
rc::Gen<ScenarioSpec> genScenario(const PlanSpec& plan);
void showValue(const ScenarioSpec& s, std::ostream& os);

}  // namespace instinct::prop
