// A scenario (SPEC §13) compiled into flash, and the world it describes: what
// each sense reads and what each action returns, set by the directives as they
// are reached. The Env callbacks write the canonical trace lines to the serial
// port as the planner calls them, exactly as `instinct run` prints them.
#pragma once
#include <stdint.h>

#include "fw/core.h"
#include "fw/memory.h"

namespace fw {

// One directive. Kinds: sense (arg = senseID, value = reading), action
// (arg = actionID, value = status), timers (arg = N), cycle (arg = K).
// Seven bytes, read from flash field by field.
struct Step {
  uint8_t kind;
  int16_t value;
  uint32_t arg;
};
constexpr uint8_t kStepSense = 0, kStepAction = 1, kStepTimers = 2, kStepCycle = 3;

// The scenario tables (all in flash) and the world state (in RAM): one
// reading per sense and one status per action that the scenario names.
struct Scenario {
  const Step* steps;
  uint16_t stepCount;
  const uint16_t* senseIds;  // sorted
  uint16_t senseCount;
  const uint16_t* actionIds;  // sorted
  uint16_t actionCount;
  int16_t* senseValues;     // senseCount entries
  uint8_t* actionStatuses;  // actionCount entries
};

// Env that reads the world and traces each call; set up by beginWorld.
void beginWorld(const Scenario& s);
instinct::Env worldEnv();
// Monitor that writes `event ...` lines (SPEC §13, --events).
const instinct::Monitor* eventMonitor();

// Applies a sense or action directive to the world.
void applyStep(uint8_t kind, int16_t value, uint32_t arg);
Step readStep(const Step* flashStep);
void traceCycle(uint32_t n);
void traceResult(instinct::Status r);

// Runs every directive on the planner (RamPlanner or FlashPlanner), as
// host::runScenario does.
template <class P>
void runScenario(P& planner, const Scenario& s, bool events) {
  beginWorld(s);
  planner.setEnv(worldEnv());
#if INSTINCT_MONITOR
  planner.attachMonitor(events ? eventMonitor() : nullptr);
  planner.setGlobalMonitorFlags(events ? instinct::kAllEvents : 0);
#else
  (void)events;
#endif
  phase(kPhaseScenario);
  uint32_t cycle = 0;
  for (uint16_t i = 0; i < s.stepCount; ++i) {
    const Step st = readStep(s.steps + i);
    switch (st.kind) {
      case kStepTimers:
        phase(kPhaseCall);
        planner.processTimers(static_cast<uint16_t>(st.arg));
        phase(kPhaseScenario);
        break;
      case kStepCycle:
        for (uint32_t k = 0; k < st.arg; ++k) {
          traceCycle(++cycle);
          phase(kPhaseCall);
          const instinct::Status r = planner.runPlan();
          phase(kPhaseScenario);
          traceResult(r);
        }
        break;
      default: applyStep(st.kind, st.value, st.arg); break;
    }
  }
}

}  // namespace fw
