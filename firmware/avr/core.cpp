// The core alone: the RAM planner (plan store, checks, linking), the text
// command interpreter and the engine over a plan in RAM, for 8-bit IDs.
#include "fw/core.h"

namespace instinct {
template class Planner<uint8_t>;
template class Engine<uint8_t, RamMem>;
template CommandResult parseCommand<uint8_t>(const char*, size_t, ParsedCommand&);
template CommandResult executeCommand(Planner<uint8_t>&, const ParsedCommand&, const Output*);
template CommandResult runCommand(Planner<uint8_t>&, const char*, size_t, const Output*);
}  // namespace instinct
