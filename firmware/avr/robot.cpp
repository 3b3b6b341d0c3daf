// The robot firmware: a plan running at a set plan rate, uploaded, controlled
// and watched over USART0 (115200 baud) as fw/link.h describes, with its
// senses and actions behind fw/board.h (board_scenario.cpp under simavr).
//
// Two plan slots, A and B, each a Planner in half of the free RAM: one runs,
// an upload builds the other, and `!commit` swaps them once the upload is
// well formed (SPEC §12). Lines are handled in the main loop and never
// inside a plan cycle, so a cycle always runs one plan from start to end.
//
// The line never slows a plan cycle: both directions are interrupt driven
// rings. During a cycle the monitor's events are packed into a cycle buffer;
// after it the cycle's frame goes into the transmit ring if there is room
// for it (and for a reply beside it), else a short frame that says how many
// events were dropped goes instead, else nothing (a lost cycle, counted).
// The plan's calls are the same whatever the line does.
//
// Build switches: FW_ID_BITS (8 or 16), FW_LINK_BAUD (default 115200).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>

#include <instinct/commands.h>

#include "fw/board.h"
#include "fw/link.h"
#include "fw/memory.h"
#include "fw/protocol.h"
#include "fw/words.h"

#ifndef FW_ID_BITS
#define FW_ID_BITS 8
#endif
#ifndef FW_LINK_BAUD
#define FW_LINK_BAUD 115200
#endif

#if defined(USART0_RX_vect)
#define FW_RX_VECT USART0_RX_vect
#define FW_UDRE_VECT USART0_UDRE_vect
#else
#define FW_RX_VECT USART_RX_vect
#define FW_UDRE_VECT USART_UDRE_vect
#endif

namespace {

#if FW_ID_BITS == 16
using Id = uint16_t;
#else
using Id = uint8_t;
#endif
using Planner = instinct::Planner<Id>;

constexpr bool kBig = RAMEND > 0x1000;  // ATmega2560 (8 KB) rather than 328P (2 KB)

// --- the line: interrupt-driven rings ----------------------------------------------

constexpr uint16_t kTxBytes = kBig ? 1536 : 160;  // on the 2560: 40 cycles of Plan6 at full events
constexpr uint8_t kRxBytes = 128;  // one whole line and a bit: the host waits for each reply
uint8_t txRing[kTxBytes];
volatile uint16_t txHead = 0, txTail = 0;
uint8_t rxRing[kRxBytes];
volatile uint8_t rxHead = 0, rxTail = 0, rxLines = 0;
volatile bool rxOverrun = false;

uint16_t txNext(uint16_t i) { return static_cast<uint16_t>(i + 1 == kTxBytes ? 0 : i + 1); }

void lineBegin() {
  // U2X: UBRR = F_CPU / (8 baud) - 1, rounded (16 at 115200: 117,647 baud, 2.1% off, as on an Arduino).
  // U2X before the divisor: simavr takes the baud rate when UBRR0L is written.
  constexpr uint32_t ubrr = (F_CPU + 4ul * FW_LINK_BAUD) / (8ul * FW_LINK_BAUD) - 1;
  UCSR0A = _BV(U2X0);
  UBRR0H = static_cast<uint8_t>(ubrr >> 8);
  UBRR0L = static_cast<uint8_t>(ubrr);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(TXEN0) | _BV(RXEN0) | _BV(RXCIE0);
}

}  // namespace

ISR(FW_RX_VECT) {
  const uint8_t c = UDR0;
  const uint8_t next = static_cast<uint8_t>(rxHead + 1 == kRxBytes ? 0 : rxHead + 1);
  if (next == rxTail) {
    rxOverrun = true;  // the line is dropped when it is read
    return;
  }
  rxRing[rxHead] = c;
  rxHead = next;
  if (c == '\n') ++rxLines;
}

ISR(FW_UDRE_VECT) {
  const uint16_t t = txTail;
  if (t == txHead) {
    UCSR0B = static_cast<uint8_t>(UCSR0B & ~_BV(UDRIE0));
    return;
  }
  UDR0 = txRing[t];
  txTail = txNext(t);
}

namespace {

uint16_t txFree() {
  const uint8_t s = SREG;
  cli();
  const uint16_t used = static_cast<uint16_t>(txHead >= txTail ? txHead - txTail : kTxBytes - txTail + txHead);
  SREG = s;
  return static_cast<uint16_t>(kTxBytes - 1 - used);
}

struct TxSink {
  uint16_t head;
  void operator()(uint8_t b) {
    txRing[head] = b;
    head = txNext(head);
  }
};

uint8_t sequence = 0;
uint32_t framesSent = 0;

// Queues payload[0..n) as a frame (payload[1] gets the sequence number) if
// it leaves `reserve` bytes of the ring free; false, nothing queued, if not.
bool queueFrame(uint8_t* payload, uint8_t n, uint16_t reserve) {
  if (txFree() < fwlink::lineBytes(n) + reserve) return false;
  payload[1] = sequence;
  TxSink sink{txHead};
  fwlink::encodeFrame(payload, n, sink);
  const uint8_t s = SREG;
  cli();
  txHead = sink.head;
  UCSR0B = static_cast<uint8_t>(UCSR0B | _BV(UDRIE0));
  SREG = s;
  ++sequence;
  ++framesSent;
  return true;
}

// Room kept free for a reply: events never take it, so a short reply does
// not wait behind a saturated line (a long one waits a few ms at most).
constexpr uint16_t kReplyRoom = 40;

// A reply or notice: waits for room (between plan cycles only).
uint8_t replyBuf[3 + fwproto::kLineMax];
uint8_t replyLen = 0;

void replyStart(uint8_t type, uint8_t code) {
  replyBuf[0] = type;
  replyLen = 2;
  if (type == fwlink::kReply) replyBuf[replyLen++] = code;
}
void replyPut(char c) {
  if (replyLen < sizeof replyBuf) replyBuf[replyLen++] = static_cast<uint8_t>(c);
}
void replyText(const char* flash) {
  for (char c; (c = static_cast<char>(pgm_read_byte(flash++)));) replyPut(c);
}
void replyRam(const char* text) {
  while (*text) replyPut(*text++);
}
void replyNumber(uint32_t v, bool space = true) {
  if (space) replyPut(' ');
  char d[10];
  uint8_t k = 0;
  do {
    d[k++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v);
  while (k) replyPut(d[--k]);
}
void replySend() {
  while (!queueFrame(replyBuf, replyLen, 0)) {
  }
}
void ok(const char* flash = nullptr) {
  replyStart(fwlink::kReply, fwlink::kReplyOk);
  if (flash) replyText(flash);
  replySend();
}
void refuse(const char* flash) {
  replyStart(fwlink::kReply, fwlink::kReplyError);
  replyText(flash);
  replySend();
}

// --- the clock: Timer1 at clk/64, 4 us a tick ----------------------------------------

volatile uint16_t overflows = 0;

uint32_t ticks() {
  const uint8_t s = SREG;
  cli();
  const uint16_t lo = TCNT1;
  uint16_t hi = overflows;
  if ((TIFR1 & _BV(TOV1)) && lo < 0x8000) ++hi;  // an overflow not yet counted
  SREG = s;
  return static_cast<uint32_t>(hi) << 16 | lo;
}

void clockBegin() {
  TCCR1A = 0;
  TCCR1B = _BV(CS11) | _BV(CS10);
  TIMSK1 = _BV(TOIE1) | _BV(OCIE1A);
}

}  // namespace

ISR(TIMER1_OVF_vect) { ++overflows; }
// Only wakes the main loop when a plan cycle is due.
EMPTY_INTERRUPT(TIMER1_COMPA_vect);

namespace {

constexpr uint32_t kTicksPerSecond = 1000000000ul / fwlink::kTickNs;

// --- the two plan slots ----------------------------------------------------------------

struct Slot {
  uint8_t* base = nullptr;
  size_t size = 0;
};
Slot slots[2];
bool slotsReady = false;

uint8_t* reserveIn(void* context, size_t bytes) {
  const Slot& s = *static_cast<const Slot*>(context);
  return bytes <= s.size ? s.base : nullptr;
}

// §12 problems of a refused commit, as numbers for the host to explain.
void collectProblem(void*, const instinct::Problem& p) {
  if (replyLen + 24u > sizeof replyBuf) return;
  replyText(PSTR(" p"));
  replyNumber(static_cast<uint8_t>(p.code));
  replyNumber(static_cast<uint8_t>(p.kind));
  replyNumber(p.id);
  replyNumber(p.field);
  replyNumber(p.ref);
}

int16_t readSense(void*, uint16_t id) { return fw::board::readSense(id); }
instinct::Status executeAction(void*, uint16_t id, int16_t value, bool check) {
  return fw::board::executeAction(id, value, check);
}

// constexpr: the two planners are constant-initialized, with no
// constructor code at boot.
constexpr instinct::PlannerConfig<Id> configFor(Slot& s) {
  instinct::PlannerConfig<Id> c;
  c.reserve = reserveIn;
  c.context = &s;
  c.env.readSense = readSense;
  c.env.executeAction = executeAction;
  c.problems.onProblem = collectProblem;
  return c;
}
Planner planA(configFor(slots[0])), planB(configFor(slots[1]));
Planner* active = &planA;
Planner* staging = &planB;
bool hasPlan = false, uploading = false;

void slotsBegin() {
  if (slotsReady) return;
  const size_t half = (fw::freeBytes() / 2) & ~static_cast<size_t>(1);
  slots[0].base = fw::take(half);
  slots[0].size = half;
  slots[1].base = fw::take(half);
  slots[1].size = half;
  slotsReady = true;
}

// --- plan cycles and their frames -------------------------------------------------------

constexpr uint8_t kCycleBytes = kBig ? 240 : 96;
uint8_t cycleBuf[kCycleBytes];
uint8_t cycleLen = 0;
uint16_t cycleEvents = 0;
bool cycleFull = false;

uint32_t cycleNumber = 0, eventsSent = 0, eventsDropped = 0, cyclesLost = 0, late = 0;
uint16_t longest = 0, lastTook = 0;  // ticks of the longest and the last plan cycle, frame included
uint32_t due = 0, period = kTicksPerSecond / 50, lastFrameTicks = 0;
uint32_t clockTicks = 0, timerDue = 0;
uint32_t stepsLeft = 0;  // 0: run until !stop
bool running = false, syncDue = true;
uint16_t rate = 50;
uint8_t monFlags = 0;

#if INSTINCT_MONITOR
// The elements whose executed event has had no result yet, and the run of
// like results being gathered into one token (fw/link.h).
Id open[fwlink::kOpenMax];
uint8_t openCount = 0, runK = 0, runN = 0;

void append(const uint8_t* ev, uint8_t n) {
  if (cycleFull) return;
  if (cycleLen + n > kCycleBytes) {
    cycleFull = true;
    return;
  }
  for (uint8_t i = 0; i < n; ++i) cycleBuf[cycleLen++] = ev[i];
}

void flushRun() {
  if (!runN) return;
  uint8_t ev[5];
  append(ev, static_cast<uint8_t>(fwlink::putVarint(ev, fwlink::resultRunToken(runN, runK)) - ev));
  runN = 0;
}

void onEvent(void*, const instinct::MonitorEvent& e) {
  ++cycleEvents;
  uint8_t ev[10];
  uint8_t* p = ev;
  const Id id = static_cast<Id>(e.id);
  if (e.event != instinct::Event::Executed && e.event != instinct::Event::Sense) {
    const uint8_t k = static_cast<uint8_t>(static_cast<uint8_t>(e.event) - 1);
    if (openCount && open[openCount - 1] == id) {
      --openCount;
      if (runN && (runK != k || runN == fwlink::kRunMax)) flushRun();
      runK = k;
      ++runN;
      return;
    }
    flushRun();
    p = fwlink::putVarint(p, fwlink::resultToken(id, k));
  } else {
    flushRun();
    if (e.event == instinct::Event::Executed) {
      p = fwlink::putVarint(p, fwlink::executedToken(id));
      if (openCount < fwlink::kOpenMax) open[openCount++] = id;
    } else {
      p = fwlink::putVarint(p, fwlink::senseToken(e.senseID));
      p = fwlink::putVarint(p, fwlink::zigzag(e.value));
    }
  }
  append(ev, static_cast<uint8_t>(p - ev));
}
const instinct::Monitor kMonitor = {nullptr, onEvent};
#endif

void put16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put32(uint8_t* p, uint32_t v) {
  put16(p, static_cast<uint16_t>(v));
  put16(p + 2, static_cast<uint16_t>(v >> 16));
}

void sendSync(uint32_t now) {
  uint8_t s[20];
  s[0] = fwlink::kSync;
  put32(s + 2, cycleNumber);
  put32(s + 6, now);
  put32(s + 10, eventsDropped);
  put32(s + 14, cyclesLost);
  put16(s + 18, rate);
  if (queueFrame(s, sizeof s, kReplyRoom)) syncDue = false;
}

void runCycle(uint32_t now) {
  GPIOR1 = fwproto::kMarkLoad;  // the whole cycle, frame and all
  ++cycleNumber;
  // Due until a sync frame is queued: one that finds the line full is sent
  // with a later cycle.
  syncDue = syncDue || cycleNumber % fwlink::kSyncEvery == 0 ||
            now - lastFrameTicks >= (1ul << (15 + fwlink::kCycleTimeShift));
  if (syncDue) sendSync(now);
  cycleLen = fwlink::kCycleHeader;
  cycleEvents = 0;
  cycleFull = false;
#if INSTINCT_MONITOR
  openCount = 0;
  runN = 0;
#endif
  GPIOR1 = fwproto::kMarkPlan;  // for the simulator's timing (link_sim.h); one out each
  const instinct::Status r = active->runPlan();
  GPIOR1 = fwproto::kMarkPlanEnd;
#if INSTINCT_MONITOR
  flushRun();
#endif
  if (stepsLeft && --stepsLeft == 0) running = false;
  cycleBuf[0] = fwlink::kCycle;
  put16(cycleBuf + 2, static_cast<uint16_t>(cycleNumber));
  put16(cycleBuf + 4, static_cast<uint16_t>(now >> fwlink::kCycleTimeShift));
  cycleBuf[6] = r;
  lastFrameTicks = now;
  if (!cycleFull && queueFrame(cycleBuf, cycleLen, kReplyRoom)) {
    eventsSent += cycleEvents;
  } else {
    cycleBuf[0] = fwlink::kCycleDropped;
    const uint8_t n = static_cast<uint8_t>(fwlink::putVarint(cycleBuf + fwlink::kCycleHeader, cycleEvents) - cycleBuf);
    if (!queueFrame(cycleBuf, n, kReplyRoom)) ++cyclesLost;
    eventsDropped += cycleEvents;
  }
  GPIOR1 = fwproto::kMarkLoadEnd;
  const uint32_t took = ticks() - now;
  lastTook = static_cast<uint16_t>(took > 0xFFFF ? 0xFFFF : took);
  if (lastTook > longest) longest = lastTook;
  if (!running) {
    replyStart(fwlink::kNotice, 0);
    replyText(PSTR("stopped"));
    replyNumber(cycleNumber);
    replySend();
  }
}

void start() {
  running = true;
  syncDue = true;
  due = ticks();
  timerDue = due + clockTicks;
}

// --- commands ---------------------------------------------------------------------------

char line[fwproto::kLineMax + 1];

using fw::isWord;

// The number after the command word; false when there is none or more.
bool argument(const char* p, uint32_t lo, uint32_t hi, uint32_t& v) {
  while (*p && *p != ' ') ++p;
  while (*p == ' ') ++p;
  if (*p < '0' || *p > '9') return false;
  v = 0;
  while (*p >= '0' && *p <= '9') {
    if (v > 429496729ul) return false;
    v = v * 10u + static_cast<uint8_t>(*p++ - '0');
  }
  while (*p == ' ') ++p;
  return !*p && v >= lo && v <= hi;
}

void outputLine(void*, const char* text, uint8_t length) {
  for (uint8_t i = 0; i < length; ++i) replyPut(text[i]);
}

void setMonitor(Planner& p) {
#if INSTINCT_MONITOR
  p.attachMonitor(&kMonitor);
  p.setGlobalMonitorFlags(monFlags);
#else
  (void)p;
#endif
}

void planCommand(const char* text, uint8_t n) {
  instinct::Output out;
  out.line = outputLine;
  replyStart(fwlink::kReply, fwlink::kReplyOk);
  instinct::CommandResult r;
  if (uploading) {
    r = instinct::runCommand(*staging, text, n, &out);
  } else {
    instinct::ParsedCommand pc;
    r = instinct::parseCommand<Id>(text, n, pc);
    if (r.ok() && (pc.group == 'R' || pc.group == 'A')) {
      refuse(PSTR("plan edits go in an upload (!upload)"));
      return;
    }
    if (r.ok()) r = instinct::executeCommand(*active, pc, &out);
  }
  if (!r.ok()) {
    // Numbers, which the host puts in words beside the line it sent.
    replyStart(fwlink::kReply, fwlink::kReplyError);
    replyText(PSTR("refused"));
    replyNumber(static_cast<uint8_t>(r.refusal));
    replyNumber(r.field);
    replyNumber(r.column);
    if (r.refusal == instinct::Refusal::NoRoom) {
      replyText(PSTR(" slot"));
      replyNumber(slots[0].size);
    }
  }
  replySend();
}

void hello(uint8_t type) {
  replyStart(type, fwlink::kReplyOk);
  replyText(PSTR("instinct-robot 1 ids"));
  replyNumber(FW_ID_BITS);
  replyText(PSTR(" ram"));
  replyNumber(RAMEND + 1ul);
  replyText(PSTR(" depth"));
  replyNumber(INSTINCT_MAX_DEPTH);
  replyText(PSTR(" monitor"));
  replyNumber(INSTINCT_MONITOR);
  replyText(PSTR(" board "));
  replyText(fw::board::name());
  replySend();
}

void status() {
  replyStart(fwlink::kReply, fwlink::kReplyOk);
  replyText(PSTR("cycle"));
  replyNumber(cycleNumber);
  replyText(PSTR(" running"));
  replyNumber(running);
  replyText(PSTR(" rate"));
  replyNumber(rate);
  replyText(PSTR(" sent"));
  replyNumber(eventsSent);
  replyText(PSTR(" dropped"));
  replyNumber(eventsDropped);
  replyText(PSTR(" lost"));
  replyNumber(cyclesLost);
  replyText(PSTR(" late"));
  replyNumber(late);
  replyText(PSTR(" longest"));
  replyNumber(longest * (fwlink::kTickNs / 1000u));
  replyText(PSTR("us last"));
  replyNumber(lastTook * (fwlink::kTickNs / 1000u));
  replyText(PSTR("us"));
  replyText(PSTR(" plan"));
  replyNumber(hasPlan ? active->planId() : 0);
  replyText(PSTR(" slot"));
  replyNumber(slots[0].size);
  replySend();
}

void control(const char* text) {
  uint32_t v = 0;
  if (isWord(text, PSTR("!upload"))) {
    slotsBegin();
    staging->clear();
    uploading = true;
    ok();
  } else if (isWord(text, PSTR("!commit"))) {
    if (!uploading) return refuse(PSTR("no upload"));
    uploading = false;
    replyStart(fwlink::kReply, fwlink::kReplyError);
    replyText(PSTR("not well formed"));
    if (!staging->check()) {
      replySend();
      staging->clear();
      return;
    }
    // Between two plan cycles: the next one runs the new plan, from its start.
    Planner* const old = active;
    active = staging;
    staging = old;
    staging->clear();
    hasPlan = true;
    setMonitor(*active);
    replyStart(fwlink::kReply, fwlink::kReplyOk);
    replyText(PSTR("from cycle"));
    replyNumber(cycleNumber + 1);
    replySend();
  } else if (isWord(text, PSTR("!abort"))) {
    uploading = false;
    staging->clear();
    ok();
  } else if (isWord(text, PSTR("!run"))) {
    if (!hasPlan) return refuse(PSTR("no plan"));
    stepsLeft = 0;
    start();
    ok();
  } else if (isWord(text, PSTR("!stop"))) {
    running = false;
    stepsLeft = 0;
    ok();
  } else if (isWord(text, PSTR("!step"))) {
    if (!argument(text, 1, 0xFFFFFFFFul, v)) v = text[5] ? 0 : 1;
    if (!v) return refuse(PSTR("expected !step [K], K >= 1"));
    if (!hasPlan) return refuse(PSTR("no plan"));
    stepsLeft = v;
    start();
    ok();
  } else if (isWord(text, PSTR("!rate"))) {
    if (!argument(text, 1, fwlink::kMaxRate, v)) return refuse(PSTR("expected !rate HZ, 1..2000"));
    rate = static_cast<uint16_t>(v);
    period = kTicksPerSecond / rate;
    syncDue = true;
    ok();
  } else if (isWord(text, PSTR("!mon"))) {
    if (!argument(text, 0, instinct::kAllEvents, v)) return refuse(PSTR("expected !mon FLAGS, 0..63"));
#if !INSTINCT_MONITOR
    if (v) return refuse(PSTR("no monitor in this build"));
#endif
    monFlags = static_cast<uint8_t>(v);
    setMonitor(*active);
    ok();
  } else if (isWord(text, PSTR("!clock"))) {
    if (!argument(text, 0, 60000, v)) return refuse(PSTR("expected !clock MS, 0..60000"));
    clockTicks = v * (kTicksPerSecond / 1000);
    timerDue = ticks() + clockTicks;
    ok();
  } else if (isWord(text, PSTR("!tick"))) {
    if (!argument(text, 0, 65535, v)) return refuse(PSTR("expected !tick N, 0..65535"));
    active->processTimers(static_cast<uint16_t>(v));
    ok();
  } else if (isWord(text, PSTR("!status"))) {
    status();
  } else if (isWord(text, PSTR("!hello"))) {
    hello(fwlink::kReply);
  } else {
    char answer[49];
    bool fine = false;
    if (slotsReady && (isWord(text, PSTR("!world")))) return refuse(PSTR("the world comes before the first upload"));
    if (!fw::board::command(text, answer, fine)) return refuse(PSTR("unknown command"));
    replyStart(fwlink::kReply, fine ? fwlink::kReplyOk : fwlink::kReplyError);
    replyRam(answer);
    replySend();
  }
}

// Takes the next line out of the receive ring, if a whole one is there.
void nextLine() {
  if (!rxLines) return;
  uint8_t n = 0;
  bool tooLong = false;
  for (;;) {
    const uint8_t c = rxRing[rxTail];
    rxTail = static_cast<uint8_t>(rxTail + 1 == kRxBytes ? 0 : rxTail + 1);
    if (c == '\n') break;
    if (c == '\r') continue;
    if (n < fwproto::kLineMax)
      line[n++] = static_cast<char>(c);
    else
      tooLong = true;
  }
  line[n] = '\0';
  const uint8_t s = SREG;
  cli();
  --rxLines;
  const bool overrun = rxOverrun;
  rxOverrun = false;
  SREG = s;
  if (overrun) return refuse(PSTR("receive overrun: line dropped"));
  if (tooLong) return refuse(PSTR("line too long"));
  if (line[0] == '!')
    control(line);
  else
    planCommand(line, n);
}

}  // namespace

int main() {
  lineBegin();
  clockBegin();
  fw::board::begin();
  setMonitor(planA);
  setMonitor(planB);
  sei();
  hello(fwlink::kNotice);
  for (;;) {
    nextLine();
    uint32_t now = ticks();
    if (running && static_cast<int32_t>(now - due) >= 0) {
      runCycle(now);
      due += period;
      now = ticks();
      if (running && static_cast<int32_t>(now - due) > static_cast<int32_t>(period)) {
        ++late;  // more than a period behind: start again from now, no burst
        due = now;
      }
    }
    if (running && clockTicks && static_cast<int32_t>(now - timerDue) >= 0) {
      active->processTimers(1);
      timerDue += clockTicks;
    }
    // Sleep until a line, a due cycle or a byte to send wakes us. The check
    // and the sleep are atomic: sei's next instruction runs before any interrupt.
    cli();
    OCR1A = static_cast<uint16_t>(due);
    if (!rxLines && !(running && static_cast<int32_t>(ticks() - due) >= 0)) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
}
