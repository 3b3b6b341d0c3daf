// sketch_run: runs a sketch's ELF in simavr for a stretch of simulated time,
// typing lines into its USART0 at given moments as someone at the Serial
// Monitor would, and prints every line the sketch wrote, for
// build_sketch.py to check.
//
//   sketch_run MCU ELF RUN_MS [AT_MS:LINE]...
//
// A LINE is sent with a newline once the simulated clock passes AT_MS, no
// faster than the part reads it (a little at a time, when simavr's receive
// FIFO has room), so nothing is lost.
#include <avr_uart.h>
#include <sim_avr.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "sim_part.h"

namespace {

constexpr uint32_t kHz = 16000000;

struct Console {
  std::string line;
  bool wantsInput = true;
};

void onByte(avr_irq_t*, uint32_t value, void* param) {
  Console& c = *static_cast<Console*>(param);
  const char ch = static_cast<char>(value & 0xFF);
  if (ch == '\n') {
    std::cout << c.line << "\n";
    c.line.clear();
  } else if (ch != '\r') {
    c.line += ch;
  }
}

void onXon(avr_irq_t*, uint32_t, void* param) { static_cast<Console*>(param)->wantsInput = true; }

struct Typed {
  uint64_t atCycle;
  std::string text;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: sketch_run MCU ELF RUN_MS [AT_MS:LINE]...\n";
    return 2;
  }
  const uint64_t end = std::strtoull(argv[3], nullptr, 10) * (kHz / 1000);
  std::vector<Typed> typed;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    const size_t colon = a.find(':');
    if (colon == std::string::npos) {
      std::cerr << "sketch_run: '" << a << "' is not AT_MS:LINE\n";
      return 2;
    }
    typed.push_back({std::strtoull(a.substr(0, colon).c_str(), nullptr, 10) * (kHz / 1000), a.substr(colon + 1) + "\n"});
  }
  std::stable_sort(typed.begin(), typed.end(), [](const Typed& a, const Typed& b) { return a.atCycle < b.atCycle; });

  std::string error;
  avr_t* avr = instinct::avrbench::makePart(argv[1], argv[2], kHz, error);
  instinct::avrbench::Usart u;
  if (!avr || !instinct::avrbench::quietUsart(avr, u)) {
    std::cerr << "sketch_run: " << (avr ? "no USART0 on " + std::string(argv[1]) : error) << "\n";
    return 1;
  }
  Console console;
  avr_irq_register_notify(u.out, onByte, &console);
  avr_irq_register_notify(u.xon, onXon, &console);

  std::string pending;  // due, not yet in the FIFO
  size_t next = 0;
  while (avr->cycle < end) {
    const int state = avr_run(avr);
    if (state == cpu_Done || state == cpu_Crashed) {
      std::cerr << "sketch_run: the part stopped (" << (state == cpu_Crashed ? "crashed" : "done") << ") at cycle "
                << avr->cycle << "\n";
      break;
    }
    while (next < typed.size() && typed[next].atCycle <= avr->cycle) pending += typed[next++].text;
    if (console.wantsInput && !pending.empty()) {
      console.wantsInput = false;
      const size_t n = std::min<size_t>(32, pending.size());
      for (size_t i = 0; i < n; ++i) avr_raise_irq(u.in, static_cast<uint8_t>(pending[i]));
      pending.erase(0, n);
    }
  }
  if (!console.line.empty()) std::cout << console.line << "\n";
  if (next < typed.size() || !pending.empty()) {
    std::cerr << "sketch_run: the run ended before every line was typed\n";
    return 1;
  }
  return 0;
}
