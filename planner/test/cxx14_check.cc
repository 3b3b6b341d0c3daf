// Instantiates the whole core as C++14 without exceptions or RTTI, so a
// construct avr-g++ 5.4 would refuse fails the host build first.
#include "instinct/commands.h"
#include "instinct/image.h"

namespace instinct {
template class Planner<uint8_t>;
template class Planner<uint16_t>;
template class Engine<uint8_t, RamMem>;
template class Engine<uint16_t, RamMem>;
template class ImagePlanner<uint8_t, RamMem>;
template class ImagePlanner<uint16_t, RamMem>;
template CommandResult runCommand<Planner<uint8_t>>(Planner<uint8_t>&, const char*, size_t, const Output*);
template CommandResult runCommand<Planner<uint16_t>>(Planner<uint16_t>&, const char*, size_t, const Output*);
}  // namespace instinct
