#include "avr_harness.h"

#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <unistd.h>

#include <cxxabi.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_irq.h>

#include "../avr/fw/protocol.h"
#include "sim_part.h"
#include "instinct/access.h"
#include "instinct/host/link.h"

namespace instinct::avrbench {

namespace {

struct RawSymbol {
  std::string name;
  uint32_t address = 0, bytes = 0;
  int type = 0, bind = 0;
  size_t section = 0;
};

std::string demangle(const std::string& name) {
  // Only C++ names: __cxa_demangle would read a C name such as "i" as a type.
  if (name.compare(0, 2, "_Z") != 0) return name;
  int status = 0;
  char* d = abi::__cxa_demangle(name.c_str(), nullptr, nullptr, &status);
  std::string out = status == 0 && d ? d : name;
  std::free(d);
  return out;
}

// Of several symbols at one address, the one that names the code best: a
// function, then a sized routine, then a global label before a weak one.
int rank(const RawSymbol& s) {
  return (s.type == STT_FUNC ? 8 : 0) + (s.bytes ? 4 : 0) + (s.bind == STB_GLOBAL ? 2 : s.bind == STB_WEAK ? 1 : 0);
}

// The code symbols of .text, one per address, by address; a label with no
// size runs to the next symbol (or the end of .text).
std::vector<ElfFunction> codeSymbols(std::vector<RawSymbol> raw, size_t text, uint32_t textEnd) {
  raw.erase(std::remove_if(raw.begin(), raw.end(),
                           [&](const RawSymbol& s) {
                             // Local labels (.do_clear_bss_loop, __udivmodhi4_loop) are inside routines.
                             return s.section != text || (s.type != STT_FUNC && s.type != STT_NOTYPE) ||
                                    s.name.empty() || s.name[0] == '.' || (!s.bytes && s.bind == STB_LOCAL);
                           }),
            raw.end());
  std::stable_sort(raw.begin(), raw.end(), [](const RawSymbol& a, const RawSymbol& b) {
    return a.address != b.address ? a.address < b.address : rank(a) > rank(b);
  });
  std::vector<ElfFunction> out;
  for (size_t i = 0; i < raw.size(); ++i) {
    if (i && raw[i].address == raw[i - 1].address) continue;
    ElfFunction f;
    f.name = demangle(raw[i].name);
    f.address = raw[i].address;
    f.bytes = raw[i].bytes;
    if (!f.bytes) {
      size_t j = i + 1;
      while (j < raw.size() && raw[j].address == f.address) ++j;
      const uint32_t next = j < raw.size() ? raw[j].address : textEnd;
      f.bytes = next > f.address ? next - f.address : 0;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace

void setScenario(Session& s, const host::Scenario& scenario) {
  std::set<uint16_t> senses, actions;
  for (const host::Directive& d : scenario.directives) {
    if (d.type == host::Directive::Sense) senses.insert(static_cast<uint16_t>(d.a));
    if (d.type == host::Directive::Action) actions.insert(static_cast<uint16_t>(d.a));
  }
  s.senseIds.assign(senses.begin(), senses.end());
  s.actionIds.assign(actions.begin(), actions.end());
  s.scenario = &scenario;
}

void merge(Profile& into, const Profile& from) {
  into.cycles += from.cycles;
  into.entries += from.entries;
  if (into.functions.size() < from.functions.size()) into.functions.resize(from.functions.size());
  for (size_t i = 0; i < from.functions.size(); ++i) {
    ProfileFunction& a = into.functions[i];
    const ProfileFunction& b = from.functions[i];
    a.self += b.self;
    a.inclusive += b.inclusive;
    a.calls += b.calls;
    a.stack = std::max(a.stack, b.stack);
  }
  if (into.byAddress.size() < from.byAddress.size()) into.byAddress.resize(from.byAddress.size());
  for (size_t i = 0; i < from.byAddress.size(); ++i) into.byAddress[i] += from.byAddress[i];
}

ElfInfo readElf(const std::string& path) {
  ElfInfo info;
  if (elf_version(EV_CURRENT) == EV_NONE) {
    info.error = "libelf is out of date";
    return info;
  }
  const int fd = open(path.c_str(), O_RDONLY);
  if (fd < 0) {
    info.error = "cannot open " + path;
    return info;
  }
  Elf* e = elf_begin(fd, ELF_C_READ, nullptr);
  size_t strIndex = 0;
  if (!e || elf_kind(e) != ELF_K_ELF || elf_getshdrstrndx(e, &strIndex) != 0) {
    info.error = path + " is not an ELF file";
    if (e) elf_end(e);
    close(fd);
    return info;
  }
  std::vector<RawSymbol> symbols;
  size_t textSection = 0;
  uint32_t textEnd = 0;
  for (Elf_Scn* scn = elf_nextscn(e, nullptr); scn; scn = elf_nextscn(e, scn)) {
    GElf_Shdr sh;
    if (!gelf_getshdr(scn, &sh)) continue;
    const char* name = elf_strptr(e, strIndex, sh.sh_name);
    const std::string n = name ? name : "";
    const uint32_t size = static_cast<uint32_t>(sh.sh_size);
    if (n == ".text") {
      info.text += size;
      textSection = elf_ndxscn(scn);
      textEnd = static_cast<uint32_t>(sh.sh_addr + sh.sh_size);
    } else if (n == ".data") {
      info.data += size;
    } else if (n == ".bss" || n == ".noinit") {
      info.bss += size;
    }
    if (sh.sh_type != SHT_SYMTAB) continue;
    Elf_Data* d = elf_getdata(scn, nullptr);
    const size_t count = sh.sh_entsize ? sh.sh_size / sh.sh_entsize : 0;
    for (size_t i = 0; d && i < count; ++i) {
      GElf_Sym sym;
      if (!gelf_getsym(d, static_cast<int>(i), &sym)) continue;
      const char* sname = elf_strptr(e, sh.sh_link, sym.st_name);
      if (sname && std::strcmp(sname, FW_IMAGE_SYMBOL) == 0) {
        info.imageArea = static_cast<uint32_t>(sym.st_value);
        info.imageAreaBytes = static_cast<uint32_t>(sym.st_size);
      }
      if (sname)
        symbols.push_back({sname, static_cast<uint32_t>(sym.st_value), static_cast<uint32_t>(sym.st_size),
                           GELF_ST_TYPE(sym.st_info), GELF_ST_BIND(sym.st_info), sym.st_shndx});
    }
  }
  info.functions = codeSymbols(std::move(symbols), textSection, textEnd);
  elf_end(e);
  close(fd);
  return info;
}

namespace {

std::string problemList(const std::vector<std::string>& problems) {
  std::string s;
  for (const std::string& p : problems) s += (s.empty() ? ": " : "; ") + p;
  return s;
}

// Session::profile: charges each instruction run inside a phase and outside
// the callbacks to the function its address is in (Profile). Driven by the
// run loop after every instruction (avr_run runs one) and by the marks.
struct Profiler {
  const avr_t* avr = nullptr;
  std::vector<int32_t> byWord;   // function index of each flash word, -1 when none
  std::vector<uint32_t> starts;  // first byte address of each function
  int32_t unknown = 0;           // the index of "no symbol"
  Profile* phase = nullptr;      // the phase being profiled, null between phases
  uint16_t callerSP = 0;         // SP at the mark that opened the phase
  // The shadow call stack: pushed by calls (and tail calls), popped by a
  // RET/RETI that restores SP to (or above) what it was before the call, so
  // that a return address pushed and returned to (a push-push-ret jump) is
  // no return. frames[0] is the function holding the marks.
  struct Frame {
    int32_t fn;
    uint16_t sp;  // before the call
    bool tail;    // entered by a jump: leaves with the frame below
  };
  std::vector<Frame> frames;
  std::vector<uint64_t> seen;  // per function: the last step it got inclusive cycles, so recursion counts once
  uint64_t steps = 0;

  void setUp(const avr_t* a, const std::vector<ElfFunction>& fns) {
    avr = a;
    byWord.assign((a->flashend + 1u) / 2u, -1);
    for (size_t i = 0; i < fns.size(); ++i) {
      starts.push_back(fns[i].address);
      // By address: a routine inside another's range takes its own words.
      for (uint32_t w = fns[i].address / 2u; w < (fns[i].address + fns[i].bytes + 1u) / 2u && w < byWord.size(); ++w)
        byWord[w] = static_cast<int32_t>(i);
    }
    unknown = static_cast<int32_t>(fns.size());
    starts.push_back(UINT32_MAX);
    seen.assign(fns.size() + 1, 0);
  }
  int32_t at(uint32_t pc) const {
    const uint32_t w = pc / 2u;
    return w < byWord.size() && byWord[w] >= 0 ? byWord[w] : unknown;
  }
  void begin(Profile& p, uint16_t sp, uint32_t pc) {
    phase = &p;
    ++p.entries;
    callerSP = sp;
    frames.assign(1, Frame{at(pc), 0xFFFF, false});
  }
  void end() {
    phase = nullptr;
    frames.clear();
  }
  // One instruction at pc0 took `cycles`; SP was sp0 before it and is sp1
  // after, the PC is now pc1.
  void step(uint32_t pc0, uint64_t cycles, uint16_t sp0, uint32_t pc1, uint16_t sp1) {
    std::vector<ProfileFunction>& fns = phase->functions;
    const int32_t f = at(pc0);
    phase->cycles += cycles;
    fns[f].self += cycles;
    if (pc0 < phase->byAddress.size()) phase->byAddress[pc0] += cycles;
    // Inclusive: the instruction counts for its function and every function
    // on the stack as it was while it ran (a CALL is the caller's, a RET the
    // callee's), each once however deep it recurses.
    ++steps;
    seen[f] = steps;
    fns[f].inclusive += cycles;
    for (const Frame& fr : frames)
      if (seen[fr.fn] != steps) {
        seen[fr.fn] = steps;
        fns[fr.fn].inclusive += cycles;
      }
    const int32_t g = at(pc1);
    if (sp1 < callerSP) fns[g].stack = std::max(fns[g].stack, static_cast<uint32_t>(callerSP - sp1));
    const uint16_t op = static_cast<uint16_t>(avr->flash[pc0] | (avr->flash[pc0 + 1] << 8));
    // CALL, RCALL, ICALL, EICALL; but not `rcall .+0`, which avr-gcc uses to
    // make room on the stack.
    const bool call =
        (op & 0xFE0E) == 0x940E || ((op & 0xF000) == 0xD000 && op != 0xD000) || op == 0x9509 || op == 0x9519;
    const bool ret = op == 0x9508 || op == 0x9518;  // RET, RETI
    if (call) {
      ++fns[g].calls;
      frames.push_back(Frame{g, sp0, false});
      return;
    }
    if (ret)
      while (frames.size() > 1 && frames.back().sp <= sp1) frames.pop_back();
    if (g == f) return;
    if (!ret && pc1 == starts[g]) {
      // A jump to a function's first instruction: a tail call, which returns
      // with the frame it jumped from.
      ++fns[g].calls;
      frames.push_back(Frame{g, frames.back().sp, true});
      return;
    }
    // Back inside a function from a routine it jumped to (__tablejump2__
    // jumps back into the switch): that routine is done.
    while (frames.size() > 1 && frames.back().tail && frames.back().fn != g) frames.pop_back();
  }
};

// Everything the simulation callbacks see and update.
struct Probe {
  avr_t* avr = nullptr;
  Run* run = nullptr;
  const Session* session = nullptr;

  // Input: the whole session as text, fed to USART0 whenever its FIFO is empty.
  std::string input;
  size_t sent = 0;
  bool wantsInput = false;
  // Output: the line being received, and how the session ends.
  std::string line;
  bool ended = false;
  uint32_t planEnd = 0;  // one past the plan's memory, from `!v`

  // Stack pointer, taken when both halves have been written.
  bool gotLow = false, gotHigh = false;
  uint16_t lowestSP = 0xFFFF;
  uint16_t takenSP = 0;  // the last SP taken
  Profiler* prof = nullptr;  // Session::profile

  bool inPlan = false, inTimers = false, inLoad = false, inCallback = false;
  uint64_t start = 0, callbackStart = 0, callbackCycles = 0;
  uint16_t entrySP = 0, planSP = 0, allSP = 0;

  uint16_t sp() const { return static_cast<uint16_t>(avr->data[fwproto::kSPL] | (avr->data[fwproto::kSPH] << 8)); }
  void fail(const std::string& why) {
    if (run->error.empty()) run->error = why;
  }
  void reply(const std::string& l);
};

void Probe::reply(const std::string& l) {
  std::istringstream in(l.substr(1));
  std::string what;
  in >> what;
  if (what == "fw") {
    std::string engine;
    int baseline = 0;
    in >> engine >> run->idBits >> run->monitor >> run->counters >> baseline >> run->maxDepth;
    if (baseline) fail(session->elf + " is a baseline build (no core): it cannot run a plan");
    if (run->idBits != session->idBits)
      fail(session->elf + " is built for " + std::to_string(run->idBits) + "-bit IDs, not " +
           std::to_string(session->idBits));
    if ((engine == "i") != session->imageBuild)
      fail(session->elf + (session->imageBuild ? " takes text commands, not an image" : " takes an image, not text commands"));
    if (session->events && !run->monitor) fail(session->elf + " has no monitor compiled in: no events");
  } else if (what == "r") {
    int n = 0, refusal = 0, field = 0;
    uint32_t freeBytes = 0, asked = 0;
    in >> n >> refusal >> field >> freeBytes >> asked;
    std::ostringstream m;
    m << "plan line " << n << " refused on the AVR (" << host::refusalName(refusal);
    if (field) m << ", field " << field;
    m << ")";
    if (n >= 1 && static_cast<size_t>(n) <= session->planLines.size()) m << ": " << session->planLines[n - 1];
    if (refusal == 7)
      m << ": the plan needs " << asked << " bytes of RAM, " << freeBytes << " are free (" << run->ramBytes
        << " in all)";
    if (session->lenient && refusal != 7)
      run->skipped.push_back(m.str());
    else
      fail(m.str());
  } else if (what == "p") {
    int code = 0, kind = 0;
    uint32_t id = 0, field = 0, ref = 0;
    in >> code >> kind >> id >> field >> ref;
    run->problems.push_back(host::firmwareProblem(code, kind, id, field, ref, run->maxDepth));
  } else if (what == "k") {
    int ok = 0;
    in >> ok;
    if (!ok) fail("the plan is not well formed on the AVR" + problemList(run->problems));
  } else if (what == "g") {
    int ok = 0;
    uint32_t need = 0, freeBytes = 0;
    in >> ok >> need >> freeBytes;
    run->planRamBytes = need;
    if (!ok) {
      std::ostringstream m;
      m << "the AVR refused the plan image";
      if (need > freeBytes) m << ": its runtime state needs " << need << " bytes of RAM, " << freeBytes << " are free";
      m << problemList(run->problems);
      fail(m.str());
    }
  } else if (what == "o") {
    std::string text;
    std::getline(in >> std::ws, text);
    run->planRamBytes = static_cast<uint32_t>(std::strtoul(text.c_str(), nullptr, 10));
  } else if (what == "v") {
    in >> planEnd;
  } else if (what == "e") {
    ended = true;
  } else {
    std::string why;
    std::getline(in >> std::ws, why);
    if (what == "x" && why == "line too long" && session->longLines)
      ++run->linesTooLong;  // sent on purpose: the test looks at what follows
    else
      fail("the firmware says: " + why);
  }
}

void onUartByte(avr_irq_t*, uint32_t value, void* param) {
  Probe& p = *static_cast<Probe*>(param);
  const char c = static_cast<char>(value & 0xFF);
  if (c != '\n') {
    p.line += c;
    return;
  }
  if (!p.line.empty() && p.line[0] == '!')
    p.reply(p.line);
  else
    p.run->trace += p.line + '\n';
  p.line.clear();
}

void onXon(avr_irq_t*, uint32_t, void* param) { static_cast<Probe*>(param)->wantsInput = true; }

void onSPWrite(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  Probe& p = *static_cast<Probe*>(param);
  avr->data[addr] = v;
  (addr == fwproto::kSPL ? p.gotLow : p.gotHigh) = true;
  if (!(p.gotLow && p.gotHigh)) return;
  p.gotLow = p.gotHigh = false;
  const uint16_t sp = p.sp();
  p.takenSP = sp;
  p.lowestSP = std::min(p.lowestSP, sp);
  if (!p.inPlan) return;
  if (!p.inCallback) p.planSP = std::min(p.planSP, sp);
  p.allSP = std::min(p.allSP, sp);
}

void onCallMark(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  Probe& p = *static_cast<Probe*>(param);
  avr->data[addr] = v;
  const uint64_t now = avr->cycle;
  Run& r = *p.run;
  switch (v) {
    case fwproto::kMarkPlan:
      p.inPlan = true;
      p.start = now;
      p.callbackCycles = 0;
      p.entrySP = p.planSP = p.allSP = p.sp();
      if (p.prof) p.prof->begin(r.planProfile, p.entrySP, avr->pc);
      break;
    case fwproto::kMarkPlanEnd:
      if (!p.inPlan) break;
      p.inPlan = false;
      r.gross.push_back(now - p.start);
      r.net.push_back(now - p.start - p.callbackCycles);
      r.stack.push_back(static_cast<uint32_t>(p.entrySP - p.planSP));
      r.stackWithCallbacks.push_back(static_cast<uint32_t>(p.entrySP - p.allSP));
      if (p.prof) p.prof->end();
      break;
    case fwproto::kMarkTimers:
      p.inTimers = true;
      p.start = now;
      if (p.prof) p.prof->begin(r.timersProfile, p.sp(), avr->pc);
      break;
    case fwproto::kMarkTimersEnd:
      if (p.inTimers) r.timers.push_back(now - p.start);
      p.inTimers = false;
      if (p.prof) p.prof->end();
      break;
    case fwproto::kMarkLoad:
      p.inLoad = true;
      p.start = now;
      if (p.prof) p.prof->begin(r.loadProfile, p.sp(), avr->pc);
      break;
    case fwproto::kMarkLoadEnd:
      if (p.inLoad) {
        r.loadCycles += now - p.start;
        r.load.push_back(now - p.start);
      }
      p.inLoad = false;
      if (p.prof) p.prof->end();
      break;
    default: p.fail("unknown mark " + std::to_string(v) + " in GPIOR1"); break;
  }
}

void onCallbackMark(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  Probe& p = *static_cast<Probe*>(param);
  avr->data[addr] = v;
  if (v == fwproto::kMarkCallback) {
    p.inCallback = true;
    p.callbackStart = avr->cycle;
  } else if (p.inCallback) {
    p.inCallback = false;
    p.callbackCycles += avr->cycle - p.callbackStart;
    if (p.inPlan) ++p.run->callbacks;
  }
}

// simavr's own messages: errors to stderr, the rest (the ELF loader's
// chatter among them) nowhere, so that stdout carries only our output.
void quietLogger(avr_t*, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) return;
  std::fputs("simavr: ", stderr);
  std::vfprintf(stderr, format, ap);
}

// The session as the lines the firmware reads (fw/protocol.h).
std::string sessionText(const Session& s) {
  std::ostringstream o;
  o << "!w " << s.senseIds.size() << " " << s.actionIds.size() << "\n";
  for (uint16_t id : s.senseIds) o << "!s " << id << "\n";
  for (uint16_t id : s.actionIds) o << "!a " << id << "\n";
  if (s.imageBuild) {
    o << "!g " << s.image.size() << "\n";
  } else {
    for (const std::string& l : s.planLines) o << l << "\n";
    o << "!k\n!q S S\n";
  }
  o << "!v " << (s.events ? 1 : 0) << "\n";
  for (const host::Directive& d : s.scenario->directives) {
    switch (d.type) {
      case host::Directive::Sense: o << "s " << d.a << " " << d.b << "\n"; break;
      case host::Directive::Action: o << "a " << d.a << " " << d.b << "\n"; break;
      case host::Directive::Timers: o << "t " << d.a << "\n"; break;
      case host::Directive::Cycle:
        if (d.a) o << "c " << d.a << "\n";
        break;
    }
  }
  o << "!e\n";
  return o.str();
}

// The session from the firmware's point of view: run it to the end, feeding
// USART0. kProfile: hand every instruction to the profiler (a separate
// instantiation, so that the plain run pays nothing for it).
template <bool kProfile>
int drive(avr_t* avr, Probe& p, const Session& s, Run& r, avr_irq_t* in) {
  // Once the firmware has read the whole session (its FIFO empty again after
  // the last byte), it has a while to finish, not forever.
  constexpr uint64_t kEndGrace = 20000000;
  uint64_t deadline = s.maxCycles;
  int state = cpu_Running;
  while (r.error.empty()) {
    if constexpr (kProfile) {
      const uint32_t pc = avr->pc;
      const uint64_t cycle = avr->cycle;
      const uint16_t sp = p.takenSP;
      state = avr_run(avr);
      // The marks open and close a phase during the instruction that writes
      // them: the opening one is inside it, the closing one not, as for the
      // cycle counts; the same for a callback's GPIOR2 marks.
      if (p.prof->phase && !p.inCallback) p.prof->step(pc, avr->cycle - cycle, sp, avr->pc, p.takenSP);
    } else {
      state = avr_run(avr);
    }
    if (state == cpu_Done || state == cpu_Crashed) break;
    if (p.wantsInput && p.sent == p.input.size() && deadline == s.maxCycles)
      deadline = std::min(s.maxCycles, avr->cycle + kEndGrace);
    if (avr->cycle > deadline && deadline != s.maxCycles) {
      r.error = "the firmware read the whole session but did not end";
      break;
    }
    // Less than the 64-byte receive FIFO, only when it is empty: nothing is
    // ever lost, and the firmware reads at the line's speed.
    if (p.wantsInput && p.sent < p.input.size()) {
      p.wantsInput = false;
      const size_t n = std::min<size_t>(32, p.input.size() - p.sent);
      for (size_t i = 0; i < n; ++i) avr_raise_irq(in, static_cast<uint8_t>(p.input[p.sent + i]));
      p.sent += n;
    }
    if (avr->cycle > s.maxCycles) {
      r.error = "the firmware ran past " + std::to_string(s.maxCycles) + " cycles";
      break;
    }
  }
  return state;
}

}  // namespace

avr_t* makePart(const std::string& mcu, const std::string& elf, uint32_t frequency, std::string& error) {
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(elf.c_str(), &fw) != 0) {
    error = "cannot read " + elf;
    return nullptr;
  }
  avr_t* avr = avr_make_mcu_by_name(mcu.c_str());
  if (!avr) {
    std::free(fw.flash);
    std::free(fw.eeprom);
    error = "simavr does not know the part '" + mcu + "'";
    return nullptr;
  }
  avr_init(avr);
  avr->log = LOG_ERROR;
  avr->frequency = frequency;
  avr_load_firmware(avr, &fw);
  avr->frequency = frequency;  // the ELF's own (its .mmcu section) would win otherwise
  std::free(fw.flash);  // avr_load_firmware copied them
  std::free(fw.eeprom);
  return avr;
}

bool quietUsart(avr_t* avr, Usart& u) {
  // No console echo of the UART, and no usleep() when the firmware polls it.
  uint32_t flags = 0;
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  u.out = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
  u.in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  u.xon = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON);
  return u.out && u.in && u.xon;
}

Run run(const Session& s) {
  Run r;
  Probe p;
  p.run = &r;
  p.session = &s;
  for (const std::string& l : s.planLines)
    if (l.size() > fwproto::kLineMax && !s.longLines) {
      r.error = "a plan line of " + std::to_string(l.size()) + " characters is longer than the firmware takes (" +
                std::to_string(fwproto::kLineMax) + "): " + l;
      return r;
    }
  p.input = sessionText(s);

  avr_global_logger_set(quietLogger);
  avr_t* avr = makePart(s.mcu, s.elf, s.frequency, r.error);
  if (!avr) return r;
  p.avr = avr;
  r.ramBytes = static_cast<uint32_t>(avr->ramend - avr->ioend);

  if (s.imageBuild) {
    const ElfInfo info = readElf(s.elf);
    if (!info.error.empty() || !info.imageAreaBytes) {
      r.error = s.elf + ": no " FW_IMAGE_SYMBOL " to write the plan image into" +
                (info.error.empty() ? "" : " (" + info.error + ")");
    } else if (s.image.size() > info.imageAreaBytes) {
      r.error = "the plan image (" + std::to_string(s.image.size()) + " bytes) is larger than the firmware's " +
                FW_IMAGE_SYMBOL " (" + std::to_string(info.imageAreaBytes) + " bytes)";
    } else {
      std::memcpy(avr->flash + info.imageArea, s.image.data(), s.image.size());
    }
    if (!r.error.empty()) {
      avr_terminate(avr);
      return r;
    }
  }

  Usart u;
  if (!quietUsart(avr, u)) {
    avr_terminate(avr);
    r.error = "no USART0 on " + s.mcu;
    return r;
  }
  avr_irq_t* const in = u.in;
  avr_irq_register_notify(u.out, onUartByte, &p);
  avr_irq_register_notify(u.xon, onXon, &p);
  avr_register_io_write(avr, fwproto::kSPL, onSPWrite, &p);
  avr_register_io_write(avr, fwproto::kSPH, onSPWrite, &p);
  avr_register_io_write(avr, fwproto::kGpior1, onCallMark, &p);
  avr_register_io_write(avr, fwproto::kGpior2, onCallbackMark, &p);

  Profiler prof;
  if (s.profile) {
    const ElfInfo info = readElf(s.elf);
    if (!info.error.empty()) {
      avr_terminate(avr);
      r.error = "cannot read the symbols of " + s.elf + " (" + info.error + ")";
      return r;
    }
    r.functions = info.functions;
    for (Profile* pr : {&r.planProfile, &r.loadProfile, &r.timersProfile}) {
      pr->functions.assign(r.functions.size() + 1, ProfileFunction());
      pr->byAddress.assign(avr->flashend + 1u, 0);
    }
    // One instruction per avr_run (simavr's default; the profile needs it).
    avr->run_cycle_limit = 1;
    prof.setUp(avr, r.functions);
    p.prof = &prof;
  }
  p.takenSP = p.sp();
  const int state = s.profile ? drive<true>(avr, p, s, r, in) : drive<false>(avr, p, s, r, in);
  if (r.error.empty() && state == cpu_Crashed) r.error = "the firmware crashed";
  if (r.error.empty() && !p.ended) r.error = "the firmware stopped before the end of the session";
  r.totalCycles = avr->cycle;

  const uint32_t ramStart = static_cast<uint32_t>(avr->ioend) + 1, ramEnd = avr->ramend;
  r.stackPeak = p.lowestSP <= ramEnd ? ramEnd - p.lowestSP : 0;
  for (uint32_t a = ramStart; a <= ramEnd;) {
    if (avr->data[a] != fwproto::kPaint) {
      ++a;
      continue;
    }
    uint32_t b = a;
    while (b <= ramEnd && avr->data[b] == fwproto::kPaint) ++b;
    r.ramUntouched = std::max(r.ramUntouched, b - a);
    a = b;
  }
  if (r.error.empty() && (r.ramUntouched == 0 || p.lowestSP < p.planEnd)) {
    std::ostringstream m;
    m << "the stack (down to 0x" << std::hex << p.lowestSP << ") ran into the plan's memory (up to 0x" << p.planEnd
      << ")";
    r.error = m.str();
  }
  avr_terminate(avr);
  return r;
}

}  // namespace instinct::avrbench
