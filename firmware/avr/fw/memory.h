// RAM for the plan: the free memory between the end of .bss and the stack,
// handed out once (a robot holds one plan), as `R I` asks for it. At boot
// every free byte is painted, so that after a run the harness can see how
// deep the stack went and how much never got touched (memory.cpp).
#pragma once
#include <avr/io.h>
#include <stddef.h>
#include <stdint.h>

namespace fw {

constexpr uint8_t kPaint = 0xA5;
// Bytes kept free below the stack pointer of the caller when the plan memory
// is handed out: the deepest the stack may grow from there (commands, plan
// cycles, the trace output) without running into the plan.
constexpr size_t kStackReserve = 160;

// `bytes` at the start of free RAM, or null when they do not fit below the
// stack with kStackReserve to spare. Every call returns the same block.
uint8_t* planMemory(size_t bytes);
// PlannerConfig::reserve signature.
uint8_t* reservePlanMemory(void* context, size_t bytes);

// What the firmware is doing, in GPIOR0 (a spare I/O register), so that the
// harness can tell the stack depth of each phase apart. Two plain writes to
// an I/O register; nothing else reads it.
constexpr uint8_t kPhaseBoot = 0, kPhaseLoad = 1, kPhaseScenario = 2, kPhaseCall = 3;
inline void phase(uint8_t p) { GPIOR0 = p; }

}  // namespace fw
