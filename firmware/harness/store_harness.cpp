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
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(elf.c_str(), &fw) != 0) {
    r.error = "cannot read " + elf;
    return r;
  }
  avr_t* avr = avr_make_mcu_by_name(mcu.c_str());
  if (!avr) {
    std::free(fw.flash);
    std::free(fw.eeprom);
    r.error = "simavr does not know the part '" + mcu + "'";
    return r;
  }
  avr_init(avr);
  avr->log = LOG_ERROR;
  avr->frequency = 16000000;
  avr_load_firmware(avr, &fw);
  avr->frequency = 16000000;
  std::free(fw.flash);
  std::free(fw.eeprom);
  const uint32_t eepromBytes = avr->e2end + 1;
  if (eeprom.size() != eepromBytes) {
    avr_terminate(avr);
    r.error = mcu + " has " + std::to_string(eepromBytes) + " bytes of EEPROM, not " + std::to_string(eeprom.size());
    return r;
  }
  std::vector<uint8_t> ee = eeprom;
  avr_eeprom_desc_t set{ee.data(), 0, eepromBytes};
  avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &set);  // (its result: see below)

  uint32_t flags = 0;
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_t* out = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
  avr_irq_t* in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_t* xon = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON);
  StoreProbe p;
  p.run = &r;
  avr_irq_register_notify(out, onStoreByte, &p);
  avr_irq_register_notify(xon, onStoreXon, &p);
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
