// A thermostat agent in a user's program: it loads its plan with the text
// commands, as a plan file would give them, and runs a few plan cycles.
// Exit status 0 when the planner did what the plan says.
#include <instinct/commands.h>
#include <instinct/version.h>

#include <cstdio>
#include <cstring>

namespace {

struct Room {
  int16_t temperature = 35;
  int cooled = 0, idled = 0;
};

int16_t readSense(void* context, uint16_t senseID) {
  return senseID == 1 ? static_cast<Room*>(context)->temperature : 0;
}

// Cooling takes a while: the action stays in progress, so the drive keeps
// running and its releaser keeps its latch. Idling is done at once.
instinct::Status act(void* context, uint16_t actionID, int16_t, bool) {
  Room& room = *static_cast<Room*>(context);
  if (actionID == 1) {
    ++room.cooled;
    return instinct::IN_PROGRESS;
  }
  if (actionID == 2) ++room.idled;
  return instinct::SUCCESS;
}

// Cool runs while Temperature > 30 and, once running, down to 25
// (hysteresis 5); Idle otherwise.
const char* const kPlan[] = {
    "PLAN R C",
    "PLAN R I 0 0 0 0 2 2",
    "PLAN A D 1 21 50 0 1 2 30 5 0 0 0 0",
    "PLAN A D 2 22 1 0 0 4 0 0 0 0 0 0",
    "PLAN A A 21 1 0",
    "PLAN A A 22 2 0",
};

}  // namespace

int main() {
  Room room;
  alignas(8) static uint8_t memory[512];
  instinct::PlannerConfig<uint8_t> config;
  config.buffer = memory;
  config.bufferSize = sizeof memory;
  config.env.context = &room;
  config.env.readSense = readSense;
  config.env.executeAction = act;
  instinct::Planner<uint8_t> planner(config);
  for (const char* line : kPlan) {
    const instinct::CommandResult r = instinct::runCommand(planner, line, std::strlen(line));
    if (!r.ok()) {
      std::printf("refused: %s (field %u)\n", line, static_cast<unsigned>(r.field));
      return 1;
    }
  }
  const int16_t temperatures[] = {35, 28, 24};
  for (int16_t t : temperatures) {
    room.temperature = t;
    planner.runPlan();
  }
  std::printf("instinct %s: 3 plan cycles at 35, 28, 24 degrees: Cool ran %d, Idle ran %d\n",
              INSTINCT_VERSION_STRING, room.cooled, room.idled);
  return room.cooled == 2 && room.idled == 1 ? 0 : 1;
}
