// simavr_trace: runs a firmware ELF in simavr, captures what it writes on
// USART0 until it sleeps with interrupts off, and compares that byte for byte
// with the canonical trace (SPEC §13) of `instinct run` on the same plan and
// scenario. Also reports how much RAM the run touched: the firmware paints
// the free RAM at boot (avr/memory.cpp), so the untouched gap between the
// plan and the deepest stack is still painted afterwards.
//
//   simavr_trace --mcu atmega2560 --elf plan-ram-atmega2560.elf
//                --instinct build/cli/instinct --plan Plan6.inst --scenario s.scn
//                [--events] [--save PREFIX] [--max-cycles N]
//
// Exit status 0 when the traces are identical, 1 when they differ or the run
// went wrong, 2 on bad arguments.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_irq.h>

namespace {

constexpr uint8_t kPaint = 0xA5;  // as avr/fw/memory.h
// Data-space addresses, the same on every classic megaAVR: the stack pointer
// and GPIOR0, where the firmware writes its phase (avr/fw/memory.h).
constexpr uint16_t kSPL = 0x5D, kSPH = 0x5E, kGPIOR0 = 0x3E;
constexpr int kPhases = 4;
const char* const kPhaseNames[kPhases] = {"boot", "plan load", "scenario", "in runPlan/processTimers"};

struct Options {
  std::string mcu, elf, instinct, plan, scenario, save;
  bool events = false;
  uint64_t maxCycles = 4000000000ull;  // 250 s of a 16 MHz part
  uint32_t frequency = 16000000;
};

int usage(const std::string& why) {
  std::cerr << "simavr_trace: " << why << "\n"
            << "usage: simavr_trace --mcu MCU --elf FILE --instinct EXE --plan PLAN --scenario SCENARIO\n"
            << "                    [--events] [--save PREFIX] [--max-cycles N]\n";
  return 2;
}

// A word safe to pass to /bin/sh.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

bool hostTrace(const Options& o, std::string& out) {
  const std::string cmd = shellQuote(o.instinct) + " run " + shellQuote(o.plan) + " --scenario " +
                          shellQuote(o.scenario) + (o.events ? " --events" : "");
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    std::cerr << "simavr_trace: cannot run " << cmd << "\n";
    return false;
  }
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "simavr_trace: `" << cmd << "` failed (status " << status << ")\n";
    return false;
  }
  return true;
}

void onUartByte(avr_irq_t*, uint32_t value, void* param) {
  static_cast<std::string*>(param)->push_back(static_cast<char>(value & 0xFF));
}

struct RunResult {
  std::string uart;
  int state = cpu_Limbo;
  uint64_t cycles = 0;
  // Lowest stack pointer seen in each phase (0xFFFF: never in it), and the
  // most any one call of runPlan/processTimers pushed below its caller.
  uint16_t lowestSP[kPhases] = {0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF};
  uint16_t deepestCall = 0;
  // RAM: [ramStart, ramEnd]; the longest painted run, [gapStart, gapEnd).
  uint32_t ramStart = 0, ramEnd = 0, gapStart = 0, gapEnd = 0;
};

bool runFirmware(const Options& o, RunResult& r) {
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(o.elf.c_str(), &fw) != 0) {
    std::cerr << "simavr_trace: cannot read " << o.elf << "\n";
    return false;
  }
  avr_t* avr = avr_make_mcu_by_name(o.mcu.c_str());
  if (!avr) {
    std::cerr << "simavr_trace: simavr does not know the part '" << o.mcu << "'\n";
    return false;
  }
  avr_init(avr);
  avr->log = LOG_ERROR;
  avr->frequency = o.frequency;
  avr_load_firmware(avr, &fw);

  // No console echo of the UART, and no usleep() when the firmware polls it.
  uint32_t flags = 0;
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_t* out = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
  if (!out) {
    std::cerr << "simavr_trace: no USART0 on " << o.mcu << "\n";
    return false;
  }
  avr_irq_register_notify(out, onUartByte, &r.uart);

  // One instruction per avr_run. avr-gcc moves SP with two byte writes (SPH,
  // then SREG, then SPL), so SP is not sampled just before an `out SPL` or
  // an `out SREG` that precedes one: it would look up to 255 bytes off.
  auto opcodeAt = [&](uint32_t pc) -> uint16_t {
    return pc + 1 < avr->flashend + 1u ? static_cast<uint16_t>(avr->flash[pc] | (avr->flash[pc + 1] << 8)) : 0;
  };
  auto isOut = [](uint16_t op, uint8_t ioAddr) {
    return (op & 0xF800) == 0xB800 && ((((op >> 5) & 0x30) | (op & 0x0F)) == ioAddr);
  };
  int state = cpu_Running;
  uint8_t lastPhase = 0;
  uint16_t callEntrySP = 0;
  while (state != cpu_Done && state != cpu_Crashed && avr->cycle < o.maxCycles) {
    state = avr_run(avr);
    const uint8_t phase = avr->data[kGPIOR0] < kPhases ? avr->data[kGPIOR0] : 0;
    const uint16_t op = opcodeAt(avr->pc);
    if (isOut(op, 0x3D) || (isOut(op, 0x3F) && isOut(opcodeAt(avr->pc + 2), 0x3D))) continue;
    const uint16_t sp = static_cast<uint16_t>(avr->data[kSPL] | (avr->data[kSPH] << 8));
    if (phase == 3 && lastPhase != 3) callEntrySP = sp;
    lastPhase = phase;
    if (sp < r.lowestSP[phase]) r.lowestSP[phase] = sp;
    if (phase == 3 && callEntrySP > sp && callEntrySP - sp > r.deepestCall)
      r.deepestCall = static_cast<uint16_t>(callEntrySP - sp);
  }
  r.state = state;
  r.cycles = avr->cycle;

  r.ramStart = static_cast<uint32_t>(avr->ioend) + 1;
  r.ramEnd = avr->ramend;
  uint32_t bestStart = 0, bestLen = 0;
  for (uint32_t a = r.ramStart; a <= r.ramEnd;) {
    if (avr->data[a] != kPaint) {
      ++a;
      continue;
    }
    uint32_t b = a;
    while (b <= r.ramEnd && avr->data[b] == kPaint) ++b;
    if (b - a > bestLen) {
      bestStart = a;
      bestLen = b - a;
    }
    a = b;
  }
  r.gapStart = bestStart;
  r.gapEnd = bestStart + bestLen;
  avr_terminate(avr);
  return true;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> v;
  std::string cur;
  for (char c : s) {
    if (c == '\n') {
      v.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) v.push_back(cur + "  <no newline>");
  return v;
}

void save(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// The first line where the traces part, with some context.
void showDifference(const std::string& avr, const std::string& host) {
  const std::vector<std::string> a = splitLines(avr), h = splitLines(host);
  size_t i = 0;
  while (i < a.size() && i < h.size() && a[i] == h[i]) ++i;
  std::cerr << "first difference at line " << i + 1 << " (AVR " << a.size() << " lines, host " << h.size()
            << " lines):\n";
  const size_t from = i >= 3 ? i - 3 : 0;
  for (size_t k = from; k < i; ++k) std::cerr << "    " << a[k] << "\n";
  std::cerr << "  AVR : " << (i < a.size() ? a[i] : "<end of output>") << "\n";
  std::cerr << "  host: " << (i < h.size() ? h[i] : "<end of trace>") << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    std::string n;
    if (a == "--mcu") {
      if (!value(o.mcu)) return usage("--mcu needs a part name");
    } else if (a == "--elf") {
      if (!value(o.elf)) return usage("--elf needs a file");
    } else if (a == "--instinct") {
      if (!value(o.instinct)) return usage("--instinct needs the instinct executable");
    } else if (a == "--plan") {
      if (!value(o.plan)) return usage("--plan needs a file");
    } else if (a == "--scenario") {
      if (!value(o.scenario)) return usage("--scenario needs a file");
    } else if (a == "--save") {
      if (!value(o.save)) return usage("--save needs a path prefix");
    } else if (a == "--events") {
      o.events = true;
    } else if (a == "--max-cycles") {
      if (!value(n)) return usage("--max-cycles needs a number");
      o.maxCycles = std::strtoull(n.c_str(), nullptr, 10);
    } else {
      return usage("unknown argument '" + a + "'");
    }
  }
  if (o.mcu.empty() || o.elf.empty() || o.instinct.empty() || o.plan.empty() || o.scenario.empty())
    return usage("--mcu, --elf, --instinct, --plan and --scenario are required");

  std::string host;
  if (!hostTrace(o, host)) return 1;
  RunResult r;
  if (!runFirmware(o, r)) return 1;
  if (!o.save.empty()) {
    save(o.save + ".avr.trace", r.uart);
    save(o.save + ".host.trace", host);
  }

  const uint32_t ramBytes = r.ramEnd - r.ramStart + 1;
  std::cout << o.elf << " on " << o.mcu << ": " << r.cycles << " CPU cycles, " << r.uart.size()
            << " bytes on USART0, host trace " << host.size() << " bytes\n";
  std::cout << "RAM " << ramBytes << " bytes: " << (r.gapStart - r.ramStart)
            << " used below the gap (.data, .bss, plan), " << (r.gapEnd - r.gapStart)
            << " never touched, " << (r.ramEnd + 1 - r.gapEnd) << " used by the stack at its deepest\n";
  std::cout << "stack depth below RAMEND, deepest per phase:";
  for (int p = 0; p < kPhases; ++p)
    if (r.lowestSP[p] != 0xFFFF) std::cout << " " << kPhaseNames[p] << " " << (r.ramEnd - r.lowestSP[p]);
  std::cout << "; one runPlan/processTimers call, trace output included: " << r.deepestCall << " bytes\n";

  bool ok = true;
  if (r.state != cpu_Done) {
    std::cerr << "simavr_trace: the firmware did not finish by sleeping with interrupts off ("
              << (r.state == cpu_Crashed ? "it crashed" : "cycle limit reached") << ")\n";
    ok = false;
  }
  if (r.gapEnd == r.gapStart) {
    std::cerr << "simavr_trace: no painted RAM left: the stack has met the plan memory\n";
    ok = false;
  }
  if (r.uart != host) {
    std::cerr << "simavr_trace: the AVR trace differs from the host trace\n";
    showDifference(r.uart, host);
    ok = false;
  } else {
    std::cout << "traces identical: " << splitLines(host).size() << " lines\n";
  }
  return ok ? 0 : 1;
}
