// The core as the firmware uses it: 8-bit element IDs, the planner that
// builds a plan in RAM from text commands, and the planner that runs a plan
// image from flash. The templates are instantiated once, in core.cpp and
// core_image.cpp (the libraries core-<mcu> and core-image-<mcu>); every other
// file sees only these declarations, so the core's size can be measured
// alone and is linked once.
#pragma once
#include <instinct/commands.h>
#include <instinct/image.h>

namespace fw {
using Id = uint8_t;
using RamPlanner = instinct::Planner<Id>;
using FlashPlanner = instinct::ImagePlanner<Id, instinct::PgmMem>;
}  // namespace fw

namespace instinct {
extern template class Planner<uint8_t>;
extern template class Engine<uint8_t, RamMem>;
extern template CommandResult parseCommand<uint8_t>(const char*, size_t, ParsedCommand&);
extern template CommandResult executeCommand(Planner<uint8_t>&, const ParsedCommand&, const Output*);
extern template CommandResult runCommand(Planner<uint8_t>&, const char*, size_t, const Output*);

extern template class ImagePlanner<uint8_t, PgmMem>;
extern template class Engine<uint8_t, PgmMem>;
}  // namespace instinct
