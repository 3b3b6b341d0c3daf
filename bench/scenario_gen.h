// Scenarios for plans that come without one, and small scenario utilities.
#pragma once
#include <cstdint>
#include <string>

#include "instinct/host/plan_desc.h"
#include "instinct/host/scenario.h"

namespace instinct::bench {

// A deterministic pseudo-random scenario over the plan's own senses and
// actions: each sense moves among values just around the thresholds of the
// releasers that read it (below, at and above the value, with and without
// each hysteresis band), actions mostly succeed and sometimes stay in
// progress, fail or err, and `timers 1` comes every 4 cycles. The same plan
// and seed give the same scenario on every machine.
host::Scenario randomScenario(const host::PlanDesc& plan, uint32_t cycles, uint64_t seed);

// The scenario as text that parseScenario (and `instinct run`) reads back.
std::string scenarioText(const host::Scenario& s);

// The scenario run `times` times in a row, each run from the default world
// (every sense and action it sets goes back to 0 / S first): what a
// benchmark that wraps around its table runs.
host::Scenario repeated(const host::Scenario& s, uint32_t times);

// The scenario cut after its first `maxCycles` plan cycles.
host::Scenario truncated(const host::Scenario& s, uint64_t maxCycles);

}  // namespace instinct::bench
