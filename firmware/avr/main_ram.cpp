// plan-ram-<mcu>: the R5 robot's way. The plan arrives as text commands, one
// line at a time (here from flash, as they would come over the serial line),
// and is built in RAM; then the scenario runs and the canonical trace goes
// out on USART0.
#include <avr/pgmspace.h>

#include "fw/core.h"
#include "fw/memory.h"
#include "fw/scenario.h"
#include "fw/serial.h"
#include FW_DATA_HEADER

#ifndef FW_EVENTS
#define FW_EVENTS 0
#endif

namespace {

instinct::PlannerConfig<fw::Id> plannerConfig() {
  instinct::PlannerConfig<fw::Id> c;
  c.reserve = fw::reservePlanMemory;
  return c;
}

fw::RamPlanner planner(plannerConfig());
int16_t senseValues[fwdata::kSenseCount ? fwdata::kSenseCount : 1];
uint8_t actionStatuses[fwdata::kActionCount ? fwdata::kActionCount : 1];

void refused(uint16_t line, const instinct::CommandResult& r) {
  fw::putFlash(PSTR("firmware: plan line "));
  fw::putUnsigned(line);
  fw::putFlash(PSTR(" refused, reason "));
  fw::putUnsigned(static_cast<uint8_t>(r.refusal));
  fw::putFlash(PSTR(", field "));
  fw::putUnsigned(r.field);
  fw::newline();
}

// Each line of the stream to the command interpreter, as received.
__attribute__((noinline)) void loadPlan() {
  char line[fwdata::kPlanLineMax + 1];
  const char* p = fwdata::kPlanText;
  for (uint16_t n = 1; n <= fwdata::kPlanLines; ++n) {
    uint8_t len = 0;
    for (;;) {
      const char c = static_cast<char>(pgm_read_byte(p++));
      if (c == '\n') break;
      line[len++] = c;
    }
    line[len] = '\0';
    const instinct::CommandResult r = instinct::runCommand(planner, line, len);
    if (!r.ok()) refused(n, r);
  }
}

}  // namespace

int main() {
  fw::serialBegin();
  fw::phase(fw::kPhaseLoad);
  loadPlan();
  if (!planner.check()) fw::putFlash(PSTR("firmware: the plan is not well formed\n"));
  const fw::Scenario scenario = {fwdata::kSteps,     fwdata::kStepCount,   fwdata::kSenseIds,
                                 fwdata::kSenseCount, fwdata::kActionIds, fwdata::kActionCount,
                                 senseValues,        actionStatuses};
  fw::runScenario(planner, scenario, FW_EVENTS);
  fw::halt();
}
