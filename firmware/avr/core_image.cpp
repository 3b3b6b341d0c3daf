// The image planner and the engine over a plan image in flash (PROGMEM), for
// 8-bit IDs: what a robot needs when its plan is burnt in, no text commands.
#include "fw/core.h"

namespace instinct {
template class ImagePlanner<uint8_t, PgmMem>;
template class Engine<uint8_t, PgmMem>;
}  // namespace instinct
