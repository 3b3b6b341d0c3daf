// runStore (avr_harness.h): the plan store firmware (firmware/avr/store.cpp)
// under simavr, from a given EEPROM, fed lines over USART0 until it stops.
#include <cstdlib>
#include <cstring>

#include <avr_eeprom.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_irq.h>

#include "avr_harness.h"
#include "sim_part.h"

namespace instinct::avrbench {

namespace {

struct StoreProbe {
  StoreRun* run = nullptr;
  std::string line;
  bool wantsInput = false;
};

void onStoreByte(avr_irq_t*, uint32_t value, void* param) {
  StoreProbe& p = *static_cast<StoreProbe*>(param);
  const char c = static_cast<char>(value & 0xFF);
  if (c != '\n') {
    p.line += c;
    return;
  }
  p.run->lines.push_back(p.line);
  p.line.clear();
}

void onStoreXon(avr_irq_t*, uint32_t, void* param) { static_cast<StoreProbe*>(param)->wantsInput = true; }

void quiet(avr_t*, const int, const char*, va_list) {}

}  // namespace

StoreRun runStore(const std::string& mcu, const std::string& elf, const std::vector<uint8_t>& eeprom,
                  const std::string& input, uint64_t maxCycles) {
  StoreRun r;
  avr_global_logger_set(quiet);
  avr_t* avr = makePart(mcu, elf, 16000000, r.error);
  if (!avr) return r;
  const uint32_t eepromBytes = avr->e2end + 1;
  if (eeprom.size() != eepromBytes) {
    avr_terminate(avr);
    r.error = mcu + " has " + std::to_string(eepromBytes) + " bytes of EEPROM, not " + std::to_string(eeprom.size());
    return r;
  }
  std::vector<uint8_t> ee = eeprom;
  avr_eeprom_desc_t set{ee.data(), 0, eepromBytes};
  avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &set);  // (its result: see below)

  Usart u;
  if (!quietUsart(avr, u)) {
    avr_terminate(avr);
    r.error = "no USART0 on " + mcu;
    return r;
  }
  avr_irq_t* const in = u.in;
  StoreProbe p;
  p.run = &r;
  avr_irq_register_notify(u.out, onStoreByte, &p);
  avr_irq_register_notify(u.xon, onStoreXon, &p);
  size_t sent = 0;
  int state = cpu_Running;
  while (state != cpu_Done && state != cpu_Crashed && avr->cycle < maxCycles) {
    state = avr_run(avr);
    if (p.wantsInput && sent < input.size()) {
      p.wantsInput = false;
      const size_t n = std::min<size_t>(32, input.size() - sent);
      for (size_t i = 0; i < n; ++i) avr_raise_irq(in, static_cast<uint8_t>(input[sent + i]));
      sent += n;
    }
  }
  if (state == cpu_Crashed) r.error = "the store firmware crashed";
  if (state != cpu_Done && r.error.empty()) r.error = "the store firmware ran past " + std::to_string(maxCycles) + " cycles";
  r.cycles = avr->cycle;
  // simavr copies into the buffer given. Its 1.6 returns -1 for the EEPROM
  // ioctls even when they worked, so the result is not looked at.
  std::vector<uint8_t> after(eepromBytes);
  avr_eeprom_desc_t get{after.data(), 0, eepromBytes};
  avr_ioctl(avr, AVR_IOCTL_EEPROM_GET, &get);
  r.eeprom = after;
  avr_terminate(avr);
  return r;
}

}  // namespace instinct::avrbench
