// plan-image-<mcu>: the plan is a binary image in flash, made on the host
// from the same .inst file; only its runtime state takes RAM. Then the same
// scenario and the same trace as plan-ram-<mcu>.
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

fw::FlashPlanner planner(instinct::Env{});
int16_t senseValues[fwdata::kSenseCount ? fwdata::kSenseCount : 1];
uint8_t actionStatuses[fwdata::kActionCount ? fwdata::kActionCount : 1];

__attribute__((noinline)) bool attachImage() {
  const size_t need = fw::FlashPlanner::runtimeBytesFor(fwdata::kImage, fwdata::kImageBytes);
  uint8_t* const rt = need ? fw::planMemory(need) : nullptr;
  return rt && planner.attach(fwdata::kImage, fwdata::kImageBytes, rt, need);
}

}  // namespace

int main() {
  fw::serialBegin();
  fw::phase(fw::kPhaseLoad);
  if (!attachImage()) fw::putFlash(PSTR("firmware: the plan image was refused\n"));
  const fw::Scenario scenario = {fwdata::kSteps,     fwdata::kStepCount,   fwdata::kSenseIds,
                                 fwdata::kSenseCount, fwdata::kActionIds, fwdata::kActionCount,
                                 senseValues,        actionStatuses};
  fw::runScenario(planner, scenario, FW_EVENTS);
  fw::halt();
}
