// The harness's own use of simavr, shared by its runners (avr_harness.cpp,
// store_harness.cpp): a part made from an ELF, and its USART0.
#pragma once
#include <sim_avr.h>
#include <sim_irq.h>

#include <cstdint>
#include <string>

namespace instinct::avrbench {

// The part `mcu` with `elf` loaded, clocked at `frequency`; null, with the
// reason in error, when the ELF cannot be read or simavr has no such part.
avr_t* makePart(const std::string& mcu, const std::string& elf, uint32_t frequency, std::string& error);

// USART0's lines, with simavr's console echo and polling sleep turned off;
// false when the part has no USART0.
struct Usart {
  avr_irq_t* out = nullptr;
  avr_irq_t* in = nullptr;
  avr_irq_t* xon = nullptr;
};
bool quietUsart(avr_t* avr, Usart& u);

}  // namespace instinct::avrbench
