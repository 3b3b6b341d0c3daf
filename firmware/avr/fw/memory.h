// RAM beyond .data and .bss: from the end of .bss up to the stack. The
// world's tables are taken from its start, then the plan gets the rest as
// `R I` (or the image's runtime state) asks for it; a robot holds one plan,
// so every request gets the same block. At boot every free byte is painted
// (kPaint), so that after a run the harness sees what was never touched.
#pragma once
#include <avr/io.h>
#include <stddef.h>
#include <stdint.h>

namespace fw {

// Bytes below the top of RAM that memory is never handed out from: the
// deepest the stack may grow (main, a command, a plan cycle with its
// callbacks, the trace output) without running into the plan. The harness
// checks it held: the lowest SP of a run must stay above planEnd().
constexpr size_t kStackBudget = RAMEND > 0x1000 ? 1024 : 320;
// And never closer than this below the stack pointer of the moment.
constexpr size_t kStackMargin = 32;

// `bytes` more of free RAM, for good; null when they do not fit.
uint8_t* take(size_t bytes);
// `bytes` for the plan after what take() handed out, or null when they do
// not fit below the stack with kStackReserve to spare.
uint8_t* planMemory(size_t bytes);
// PlannerConfig::reserve signature.
uint8_t* reservePlanMemory(void* context, size_t bytes);
// What planMemory() could still hand out.
size_t freeBytes();
// Bytes of the last request to planMemory(), granted or not.
size_t lastRequest();
// One past the last byte handed out so far (the plan's end once it is in).
uint16_t memoryEnd();

}  // namespace fw
