// The bench firmware: one program per MCU, ID width and plan store, for any
// plan and any scenario. The host (../harness) sends everything over USART0,
// as the R5 robot received its plan over its serial line: the world's IDs,
// then the plan (text command lines built in RAM, or, for the image build, a
// binary image the harness has written into fwImageArea), then the
// scenario's directives one line at a time. The firmware answers with the
// canonical trace (SPEC §13) and marks every call into the core in GPIOR1
// and every callback in GPIOR2 (fw/protocol.h), which is what the harness
// times.
//
// Build switches: FW_ID_BITS (8 or 16), FW_IMAGE (plan image in flash instead
// of text commands), FW_BASELINE (everything but the core, which stubs
// replace: the flash the core costs is this build's size subtracted from the
// real one's), FW_IMAGE_AREA (bytes of flash kept for the image).
#include <avr/io.h>
#include <avr/pgmspace.h>

#include <instinct/commands.h>
#include <instinct/image.h>

#include "fw/memory.h"
#include "fw/protocol.h"
#include "fw/serial.h"
#include "fw/world.h"
#include "fw/words.h"

#ifndef FW_ID_BITS
#define FW_ID_BITS 8
#endif
#ifndef FW_IMAGE
#define FW_IMAGE 0
#endif
#ifndef FW_BASELINE
#define FW_BASELINE 0
#endif
#ifndef FW_IMAGE_AREA
#define FW_IMAGE_AREA 4096
#endif

namespace {

#if FW_ID_BITS == 16
using Id = uint16_t;
#else
using Id = uint8_t;
#endif

#if FW_IMAGE
// Where the harness writes the plan image before the run. Zeros here; kept
// (used), and under its own name (externally_visible), for the harness to
// find in the ELF's symbol table.
extern "C" __attribute__((used, externally_visible)) const uint8_t fwImageArea[FW_IMAGE_AREA] PROGMEM = {0};
#endif

// Reports SPEC §12 problems as `!p` lines (defined with the replies below).
// The baseline keeps it too, so the core's flash figure does not count it.
void reportProblem(void*, const instinct::Problem& p);
constexpr instinct::ProblemSink problemSink() {
  instinct::ProblemSink s;
  s.onProblem = reportProblem;
  return s;
}

#if FW_BASELINE
// Stand-in for the core: calls each callback through a pointer it cannot
// see through, so that the gates, the world and the trace output all stay
// in the build, and does nothing else.
struct Stub {
  instinct::Env env;
  const instinct::Monitor* monitor = nullptr;
  void setEnv(const instinct::Env& e) { env = e; }
  instinct::Status runPlan() {
    int16_t (*volatile sense)(void*, uint16_t) = env.readSense;
    instinct::Status (*volatile action)(void*, uint16_t, int16_t, bool) = env.executeAction;
    const instinct::Monitor* volatile m = monitor;
    void (*volatile report)(void*, const instinct::Problem&) = problemSink().onProblem;
    if (!m) report(nullptr, instinct::Problem());
    const int16_t v = sense(env.context, 0);
    if (m) m->onEvent(m->context, instinct::MonitorEvent());
    return action(env.context, 0, v, false);
  }
};
Stub planner;
#elif FW_IMAGE
using Planner = instinct::ImagePlanner<Id, instinct::PgmMem>;
Planner planner{instinct::Env()};
#else
// A constant config, so that the planner is constant-initialized (its
// constructors are constexpr): no constructor code at boot, as a robot
// would build it.
constexpr instinct::PlannerConfig<Id> plannerConfig() {
  instinct::PlannerConfig<Id> c;
  c.reserve = fw::reservePlanMemory;
  c.problems = problemSink();
  return c;
}
instinct::Planner<Id> planner(plannerConfig());
#endif

void mark(uint8_t m) { GPIOR1 = m; }

// Each call into the core is out of line and bracketed by marks outside it:
// the compiler cannot move the core's work across the marks.
__attribute__((noinline)) instinct::Status runPlanOnce() { return planner.runPlan(); }

__attribute__((noinline)) void processTimersOnce(uint16_t t) {
#if FW_BASELINE
  (void)t;
#else
  planner.processTimers(t);
#endif
}

#if !FW_IMAGE
__attribute__((noinline)) instinct::CommandResult runCommandOnce(const char* line, uint8_t len,
                                                                 const instinct::Output* out) {
#if FW_BASELINE
  (void)line;
  (void)len;
  (void)out;
  return instinct::CommandResult();
#else
  return instinct::runCommand(planner, line, len, out);
#endif
}

__attribute__((noinline)) bool checkOnce() {
#if FW_BASELINE
  return true;
#else
  return planner.check();
#endif
}
#else
__attribute__((noinline)) bool attachOnce(size_t bytes, size_t& need) {
#if FW_BASELINE
  need = bytes;
  return pgm_read_byte(fwImageArea) == 'I';  // keeps the area in the build, as in the real one
#else
  need = Planner::runtimeBytesFor(fwImageArea, bytes);
  uint8_t* const rt = need ? fw::planMemory(need) : nullptr;
  return rt && planner.attach(fwImageArea, bytes, rt, need, problemSink());
#endif
}
#endif

// --- replies -----------------------------------------------------------------

void reply(char what) {
  fw::put('!');
  fw::put(what);
}

void replyNumber(uint32_t v) {
  fw::space();
  fw::putUnsigned(v);
}

void refuse(const char* why) {
  reply('x');
  fw::space();
  fw::putFlash(why);
  fw::newline();
}

#if !FW_IMAGE
void outputLine(void*, const char* text, uint8_t length) {
  reply('o');
  fw::space();
  for (uint8_t i = 0; i < length; ++i) fw::put(text[i]);
  fw::newline();
}
#endif

// --- parsing -------------------------------------------------------------------

using fw::number;

// --- the session -----------------------------------------------------------------

uint32_t cycleNumber = 0;
bool inScenario = false;

void hello() {
  reply('f');
  fw::put('w');
  fw::space();
  fw::put(FW_IMAGE ? 'i' : 'r');
  replyNumber(FW_ID_BITS);
  replyNumber(INSTINCT_MONITOR);
  replyNumber(INSTINCT_COUNTERS);
  replyNumber(FW_BASELINE);
  replyNumber(INSTINCT_MAX_DEPTH);
  fw::newline();
}

// Each SPEC §12 problem of a refused plan or image, for the host to explain.
void reportProblem(void*, const instinct::Problem& p) {
  reply('p');
  replyNumber(static_cast<uint8_t>(p.code));
  replyNumber(static_cast<uint8_t>(p.kind));
  replyNumber(p.id);
  replyNumber(p.field);
  replyNumber(p.ref);
  fw::newline();
}

void startScenario(bool events) {
  planner.setEnv(fw::worldEnv());
#if INSTINCT_MONITOR
#if FW_BASELINE
  planner.monitor = events ? fw::worldMonitor() : nullptr;
#else
  planner.attachMonitor(events ? fw::worldMonitor() : nullptr);
  planner.setGlobalMonitorFlags(events ? instinct::kAllEvents : 0);
#endif
#else
  if (events) refuse(PSTR("no monitor in this build"));
#endif
  inScenario = true;
  reply('v');
  replyNumber(fw::memoryEnd());
  fw::newline();
}

// A line that starts with '!'.
void control(const char* line) {
  const char what = line[1];
  const char* p = line + 2;
  int32_t a = 0, b = 0;
  switch (what) {
    case 'w':
      if (!number(p, a) || !number(p, b) || !fw::worldBegin(static_cast<uint16_t>(a), static_cast<uint16_t>(b)))
        refuse(PSTR("world"));
      return;
    case 's':
      if (!number(p, a) || !fw::worldAddSense(static_cast<uint16_t>(a))) refuse(PSTR("sense"));
      return;
    case 'a':
      if (!number(p, a) || !fw::worldAddAction(static_cast<uint16_t>(a))) refuse(PSTR("action"));
      return;
#if !FW_IMAGE
    case 'k': {
      mark(fwproto::kMarkLoad);
      const bool ok = checkOnce();
      mark(fwproto::kMarkLoadEnd);
      reply('k');
      replyNumber(ok);
      fw::newline();
      return;
    }
    case 'q': {
      instinct::Output out;
      out.line = outputLine;
      uint8_t len = 0;
      while (p[len]) ++len;
      const instinct::CommandResult r = runCommandOnce(p, len, &out);
      if (!r.ok()) refuse(PSTR("query"));
      return;
    }
#else
    case 'g': {
      size_t need = 0;
      if (!number(p, a) || a < 0 || a > FW_IMAGE_AREA) {
        refuse(PSTR("image size"));
        return;
      }
      mark(fwproto::kMarkLoad);
      const bool ok = attachOnce(static_cast<size_t>(a), need);
      mark(fwproto::kMarkLoadEnd);
      reply('g');
      replyNumber(ok);
      replyNumber(need);
      replyNumber(fw::freeBytes());
      fw::newline();
      return;
    }
#endif
    case 'v':
      startScenario(number(p, a) && a);
      return;
    case 'e':
      reply('e');
      fw::newline();
      fw::halt();
    default: refuse(PSTR("control")); return;
  }
}

#if !FW_IMAGE
uint16_t planLine = 0;

void planCommand(const char* line, uint8_t len) {
  ++planLine;
  mark(fwproto::kMarkLoad);
  const instinct::CommandResult r = runCommandOnce(line, len, nullptr);
  mark(fwproto::kMarkLoadEnd);
  if (r.ok()) return;
  reply('r');
  replyNumber(planLine);
  replyNumber(static_cast<uint8_t>(r.refusal));
  replyNumber(r.field);
  replyNumber(fw::freeBytes());
  replyNumber(fw::lastRequest());
  fw::newline();
}
#endif

// One scenario directive: s ID V, a ID S, t N, c K.
void directive(const char* line) {
  const char* p = line + 1;
  int32_t a = 0, b = 0;
  if (!number(p, a)) {
    refuse(PSTR("directive"));
    return;
  }
  switch (line[0]) {
    case 's':
      if (number(p, b)) fw::worldSetSense(static_cast<uint16_t>(a), static_cast<int16_t>(b));
      return;
    case 'a':
      if (number(p, b)) fw::worldSetAction(static_cast<uint16_t>(a), static_cast<instinct::Status>(b));
      return;
    case 't':
      mark(fwproto::kMarkTimers);
      processTimersOnce(static_cast<uint16_t>(a));
      mark(fwproto::kMarkTimersEnd);
      return;
    case 'c':
      for (uint32_t k = static_cast<uint32_t>(a); k; --k) {
        fw::traceCycle(++cycleNumber);
        mark(fwproto::kMarkPlan);
        const instinct::Status r = runPlanOnce();
        mark(fwproto::kMarkPlanEnd);
        fw::traceFlush();
        fw::traceResult(r);
      }
      return;
    default: refuse(PSTR("directive")); return;
  }
}

}  // namespace

int main() {
  fw::serialBegin();
  hello();
  char* const line = fw::lineBuffer();
  for (;;) {
    const int16_t n = fw::getLine(line, fwproto::kLineMax + 1);
    if (n < 0) {
      refuse(PSTR("line too long"));
    } else if (line[0] == '!') {
      control(line);
    } else if (inScenario) {
      directive(line);
    } else {
#if FW_IMAGE
      refuse(PSTR("no text commands in the image build"));
#else
      planCommand(line, static_cast<uint8_t>(n));
#endif
    }
  }
}
