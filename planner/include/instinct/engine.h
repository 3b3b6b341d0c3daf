// The plan cycle (SPEC §3-§10) over a linked plan and its runtime state.
//
// Engine does not own anything: it joins a plan view, a runtime, the
// environment callbacks and an optional monitor. It is cheap to construct and
// keeps the per-cycle context (the running drive) in members so that the
// recursion through competences and patterns passes only an index.
#pragma once
#include "runtime.h"

namespace instinct {

// What the planner asks of the world. Both callbacks are required.
struct Env {
  void* context = nullptr;
  int16_t (*readSense)(void* context, uint16_t senseID) = nullptr;
  Status (*executeAction)(void* context, uint16_t actionID, int16_t actionValue,
                          bool checkForComplete) = nullptr;
};

// One monitor event (SPEC §10). For Sense, kind/id/index name the element
// that owns the releaser, senseID and value the sense read (0 for TR/FL).
struct MonitorEvent {
  Event event;
  Kind kind;
  uint16_t id;
  uint16_t index;
  uint16_t senseID;
  int16_t value;
};

struct Monitor {
  void* context = nullptr;
  void (*onEvent)(void* context, const MonitorEvent& e) = nullptr;
};

template <class Id, class Mem = RamMem>
class Engine {
 private:
  // The drives in order before the first of runtime priority 0 (quirk: it
  // and the rest never run), counted by sortDrives: every change of a
  // runtime priority marks the order dirty, so it is sorted before the
  // cycle. The drive loop then does not test each drive's priority. First,
  // before the plan view: the command interpreter's assembly reaches the
  // fields from plan_.count to the planner's cap_ with 6-bit displacements.
  Id runnable_ = 0;

 public:
  using Traits = IdTraits<Id>;
  using View = PlanView<Id, Mem>;
  static constexpr Id kMax = Traits::kMax;

  Engine() = default;
  constexpr explicit Engine(const Env& env) : env_(env) {}

  void attachMonitor(const Monitor* m) { monitor_ = m; }

  // One plan cycle (SPEC §4). Returns the result of the drive that ran, or
  // FAIL when no drive ran. The plan must be linked and rt reset for it.
  // Plan cycles do not nest: a callback must not run a plan cycle, of this
  // planner or another (on AVR, 8-bit IDs, the walk's path is static).
  Status runPlan();

  // SPEC §9: advance interval and ramp timers by t units.
  void processTimers(uint16_t t);

  // SPEC §11: the host may set either priority between cycles.
  void setDrivePriority(Id drive, Id p) { rt_.drives[drive].priority = p; }
  void setRuntimeDrivePriority(Id drive, Id p) {
    rt_.drives[drive].runtimePriority = p;
    rt_.orderDirty = 1;
  }

  // The plan and runtime the engine runs, held here rather than pointed at:
  // on AVR every access is then one displacement from `this`. The planners
  // set them up.
  View plan_;
  Runtime<Id> rt_;
  Env env_;
  const Monitor* monitor_ = nullptr;

 private:
  // Context of the drive whose subtree is executing in this cycle.
  DriveStatus driveStatus_ = DriveStatus::NotRunning;
  uint8_t monitorOn_ = 0;

  // "No element": element counts stay below the largest ID.
  static constexpr Id kNone = kMax;
  // Counts nodes on a path: a byte unless the limit needs more.
  using PathDepth = typename Pick<(INSTINCT_MAX_DEPTH > 255), uint16_t, uint8_t>::type;

  void sortDrives();
  // The path of runDrive's walk. On the stack, but in static RAM with the
  // AVR assembly (8-bit IDs, plan in RAM): on the stack it needs a frame,
  // whose set-up and tear-down cost some 20 cycles a plan cycle and take Y
  // from the registers (R5 median -22, max -39 cycles). Plan cycles do not
  // nest: a callback does not run one.
  template <class I, bool kStatic>
  struct PathBuf {
    I a[INSTINCT_MAX_DEPTH];
    I* at() { return a; }
  };
  template <class I>
  struct PathBuf<I, true> {
    static I a[INSTINCT_MAX_DEPTH];
    I* at() { return a; }
  };
  // The first drive in order whose gate and releaser pass (SPEC §4 steps
  // 2-3), as d and its status before latching; false if none. Inline in
  // runPlan. Tag<true>: hand-written AVR for 8-bit IDs and a plan in RAM.
  template <bool b>
  struct Tag {};
#if defined(__AVR__) && INSTINCT_AVR_ASM
  static constexpr bool kAsm = sizeof(Id) == 1 && IsRamMem<Mem>::value;
#else
  static constexpr bool kAsm = false;
#endif
  // sortDrives' test of the drives in place, in AVR assembly for 8-bit IDs
  // and a plan in RAM (-7 cycles a drive, about -30 a sort on R5): o, the last drive
  // checked, moves over those in place after it, prev and prevP with it;
  // it stops before one out of place, or at the end with left 0. The C++
  // loop, which makes the same test, is the reference.
  template <class = void>
  __attribute__((always_inline)) inline void inPlace(Id*&, Id&, Id&, Id&, const DriveRt<Id>*, Tag<false>) {}
#if defined(__AVR__)
  template <class = void>
  __attribute__((always_inline)) inline void inPlace(Id*& o, Id& left, Id& prev, Id& prevP, const DriveRt<Id>* dr,
                                                     Tag<true>);
#endif
  // Member templates, so that an explicit instantiation of Engine (as in
  // firmware/avr/core.cpp) emits no out-of-line copy of them (AVR: the core
  // library's text -1.4 KB).
  template <class = void>
  __attribute__((always_inline)) inline bool releasedDrive(Id& d, DriveStatus& status, const DriveRec<Id>*& rec,
                                                          Tag<false>);
#if defined(__AVR__)
  template <class = void>
  __attribute__((always_inline)) inline bool releasedDrive(Id& d, DriveStatus& status, const DriveRec<Id>*& rec,
                                                          Tag<true>);
#endif
  // The released drive and its subtree, inline in runPlan: the cycle then
  // saves the callee-saved registers once. Out of line it cost a second
  // prologue every cycle (AVR: +50 cycles on plans/frequency, +30 on R5's
  // median; a separate out-of-line walk, +40 on the R5 median).
  __attribute__((always_inline)) inline Status runDrive(Id d, DriveStatus status, const DriveRec<Id>* rec);
  // Reads the releaser at rel (SPEC §3) and returns whether it passes; v is
  // the value read (0 for TR/FL). latchOf() gives 0 unlatched, 1 latched, 2
  // latched with the flexible hysteresis (an interrupted drive); it is asked
  // only for a GT or LT, after the sense is read.
  template <bool kDrive, class LatchOf>
  __attribute__((always_inline)) inline bool checkReleaser(const uint8_t* rel, LatchOf latchOf, int16_t& v);
  // on: monitorOn_, held by the walk (AVR: in a register, not read from
  // memory at each of its tests).
  Status execAction(Id a, uint8_t on);
  // execAction's callback and result, in AVR assembly for 8-bit IDs, a
  // plan in RAM and the counters in: a, its counters and record in; the
  // result out, its checkForComplete bit and successes counted. The C++ in
  // execAction is the reference.
#if defined(__AVR__) && INSTINCT_COUNTERS
  static constexpr bool kAsmAction = kAsm;
#else
  static constexpr bool kAsmAction = false;
#endif
  template <class = void>
  __attribute__((always_inline)) inline Status callAction(Id, uint8_t*, const ActionRec<Id>*, Tag<false>) {
    return FAIL;
  }
#if defined(__AVR__)
  template <class = void>
  __attribute__((always_inline)) inline Status callAction(Id a, uint8_t* counters, const ActionRec<Id>* rec,
                                                         Tag<true>);
#endif
  Id enterPattern(Id p, uint8_t on);
  Status leavePattern(Id p, Status r, uint8_t on);
  // j: c's node index (patterns, then competences), which indexes the
  // first-element table without adding the pattern count back (AVR: R5 max
  // -17 cycles; enterCompetence's end found so too cost the median a cycle).
  Id enterCompetence(Id c, Id j, uint8_t on);
  Status leaveCompetence(Id c, Id j, Status r, uint8_t on);
  // The end of competence c's CEs, node j (its first: plan_.nodeFirst(j)).
  Id endCEOfNode(Id c, Id j) const {
    return static_cast<Id>(c + 1) < plan_.n(Kind::Competence) ? plan_.nodeFirst(static_cast<Id>(j + 1))
                                                              : plan_.n(Kind::CompetenceElement);
  }
  __attribute__((noinline)) Id findNextCE(Id first, Id end, Wide<Id> minPriority, bool notReleasedToo, bool exact) const;

  // ++ on a 16-bit counter: bump16, or with the AVR assembly (8-bit IDs,
  // a plan in RAM) the low byte's inc setting Z, so that a brne passes the
  // high byte over (7 cycles where bump16 takes 8); the memory operand tells
  // the compiler which bytes change.
  __attribute__((always_inline)) static void bump(uint8_t* p) { bump(p, Tag<kAsm>()); }
  __attribute__((always_inline)) static void bump(uint8_t* p, Tag<false>) { bump16(p); }
  __attribute__((always_inline)) static void bump(uint8_t* p, Tag<true>) {
#if defined(__AVR__)
    __asm__ volatile(
        "ld __tmp_reg__, %a[p]\n\t"
        "inc __tmp_reg__\n\t"
        "st %a[p], __tmp_reg__\n\t"
        "brne 1f\n\t"
        "ldd __tmp_reg__, %a[p]+1\n\t"
        "inc __tmp_reg__\n\t"
        "std %a[p]+1, __tmp_reg__\n"
        "1:"
        : "+m"(*reinterpret_cast<uint16_t*>(p))
        : [p] "b"(p));
#else
    bump16(p);
#endif
  }
  // Counters and events. They compile to nothing when switched off. The
  // execution is counted before its event, as the 2016 planner counted it:
  // a monitor that reads the counters (the Robot World's log, WORLD §16.1)
  // sees this execution counted.
  __attribute__((always_inline)) void executed(Kind k, Id i, uint8_t on) {
#if INSTINCT_COUNTERS
    bump(reinterpret_cast<uint8_t*>(&rt_.counter(k, i)) + offsetof(ElementCounters, executions));
#endif
    emit(Event::Executed, k, i, on);
  }
  // Counts a success, then emits the event for result r (SPEC §5 step 4).
  __attribute__((always_inline)) void finished(Kind k, Id i, Status r, uint8_t on) {
#if INSTINCT_COUNTERS
    if (statusOf(r) == SUCCESS) bump(reinterpret_cast<uint8_t*>(&rt_.counter(k, i)) + offsetof(ElementCounters, successes));
#endif
#if INSTINCT_MONITOR
    if (on) emitResult(k, i, r);
#else
    (void)k, (void)i, (void)r, (void)on;
#endif
  }
  __attribute__((always_inline)) void emit(Event e, Kind k, Id i, uint8_t on) {
#if INSTINCT_MONITOR
    if (on) emitSlow(e, k, i, 0);
#else
    (void)e, (void)k, (void)i, (void)on;
#endif
  }
  // After the releaser of drive or CE i: v is the value it read (0 for TR/FL).
  __attribute__((always_inline)) void emitSense(Kind k, Id i, int16_t v) {
#if INSTINCT_MONITOR
    if (monitorOn_) emitSlow(Event::Sense, k, i, v);
#else
    (void)k, (void)i, (void)v;
#endif
  }
#if INSTINCT_MONITOR
  __attribute__((noinline)) void emitResult(Kind k, Id i, Status r) {
    static const uint8_t kEventOf[4] INSTINCT_FLASH = {3, 1, 2, 4};  // FAIL, SUCCESS, IN_PROGRESS, ERROR
    emitSlow(static_cast<Event>(flashByte(kEventOf + statusOf(r))), k, i, 0);
  }
  // Out of line, so the hot path only tests monitorOn_. A Sense event's
  // sense ID is read here from the drive's or CE's record: passing its
  // address kept it live across the sense callback (AVR: 2 callee-saved
  // registers in releases(), a push and pop each per call).
  __attribute__((noinline)) void emitSlow(Event e, Kind k, Id i, int16_t v) {
    if (!((rt_.globalFlags | rt_.monitorFlagsOf(k, i)) & eventBit(e))) return;
    const uint8_t* const rel = e != Event::Sense ? nullptr
                               : k == Kind::Drive ? plan_.drive(i)->senseID.b
                                                  : plan_.ce(i)->senseID.b;
    const MonitorEvent ev{e, k, plan_.idOf(k, i), i, static_cast<uint16_t>(rel ? readId<Id, Mem>(rel) : 0),
                          v};
    monitor_->onEvent(monitor_->context, ev);
  }
#endif

  // The view's endCE and endAPE, with the test in the ID's width: element
  // counts stay below kMax, so i + 1 does not wrap (AVR, 8-bit IDs: a byte
  // compare, not a 16-bit one).
  Id endCE(Id c) const {
    const Id next = static_cast<Id>(c + 1);
    return next < plan_.n(Kind::Competence) ? plan_.firstCE(next) : plan_.n(Kind::CompetenceElement);
  }
  Id endAPE(Id p) const {
    const Id next = static_cast<Id>(p + 1);
    return next < plan_.n(Kind::ActionPattern) ? plan_.firstAPE(next) : plan_.n(Kind::ActionPatternElement);
  }
  CEState ceState(Id ce) const { return rt_.ceState(ce); }
  // Constant shifts only: a variable shift is a loop on AVR.
  // The compiler keeps setCEState out of line (a call, 18 cycles on AVR);
  // setCEStateInline where it pays (inline everywhere it cost 33 cycles at
  // the R5 median).
  void setCEState(Id ce, CEState s) { setCEStateInline(ce, s); }
  __attribute__((always_inline)) void setCEStateInline(Id ce, CEState s) {
    uint8_t& f = rt_.ceFlags[byteOfNibble(ce)];
    const uint8_t v = static_cast<uint8_t>(s);
    f = static_cast<uint8_t>((ce & 1) ? (f & ~(rtbits::kCEState << 4)) | (v << 4) : (f & ~rtbits::kCEState) | v);
  }
  bool isOr(Id c) const { return rd<Mem>(plan_.competence(c)->useOR) != 0; }
  Id cePriority(Id ce) const { return static_cast<Id>(rd<Mem>(plan_.ce(ce)->priority)); }
  // Every CE of [first, end) NOT_TESTED (0), latches kept: a byte (two CEs)
  // at a time, and a nibble at an odd first or an odd end.
  void clearCompetence(Id first, Id end) {
    if (first >= end) return;
    uint8_t* f = rt_.ceFlags + byteOfNibble(first);
    uint8_t* const last = rt_.ceFlags + byteOfNibble(static_cast<Id>(end - 1));
    constexpr uint8_t kLow = rtbits::kCEState, kHigh = rtbits::kCEState << 4;
    if (first & 1) {
      *f = static_cast<uint8_t>(*f & ~kHigh);
      ++f;
    }
    for (; f < last; ++f) *f = static_cast<uint8_t>(*f & ~(kLow | kHigh));
    if (f == last) *f = static_cast<uint8_t>(*f & ~((end & 1) ? kLow : (kLow | kHigh)));
  }
  // The CE's releaser; a CE it does not release is marked NOT_RELEASED.
  __attribute__((always_inline)) inline bool releases(Id ce, const CERec<Id>* rec);
  // The first CE of [ce, end) that releases(), rec its record, or end; a CE
  // of priority 0 ends the scan (quirk: it is never taken, so it is never a
  // competence's `current` either: findNextCE finds none below the priority
  // of a CE that ran). One call for a competence's whole entry scan: the
  // registers it keeps across the sense callbacks are saved once, not once
  // per CE (AVR, C++: R5 max -127 cycles). Tag<true>: hand-written AVR for
  // 8-bit IDs and a plan in RAM.
  __attribute__((noinline)) Id releasedCE(Id ce, Id end, const CERec<Id>* rec) {
    return releasedCE(ce, end, rec, Tag<kAsm>());
  }
  template <class = void>
  __attribute__((always_inline)) inline Id releasedCE(Id ce, Id end, const CERec<Id>* rec, Tag<false>);
#if defined(__AVR__)
  template <class = void>
  __attribute__((always_inline)) inline Id releasedCE(Id ce, Id end, const CERec<Id>* rec, Tag<true>);
#endif
};

template <class Id, class Mem>
template <class I>
I Engine<Id, Mem>::PathBuf<I, true>::a[INSTINCT_MAX_DEPTH];

// ---------------------------------------------------------------------------

template <class Id, class Mem>
void Engine<Id, Mem>::sortDrives() {
  // Insertion sort: the order changes little between cycles, so this is
  // close to one pass. Key: runtime priority descending, plan order ascending.
  // The drive before i and its key are carried along: a drive already in
  // place costs one key read, not two (AVR: R5's six drives, ramped every
  // few cycles, 280 -> 150 cycles a sort).
  Id* const order = rt_.order;
  const DriveRt<Id>* dr = rt_.drives;
  const Id n = plan_.n(Kind::Drive);
  Id prev = n ? order[0] : 0;
  Id prevP = n ? dr[prev].runtimePriority : 0;
  // Walked by pointer, the count down: no index kept beside it (AVR: -5
  // cycles a drive in place).
  Id* o = order;
  for (Id left = n ? static_cast<Id>(n - 1) : 0; left; --left) {
    inPlace(o, left, prev, prevP, dr, Tag<kAsm>());
    if (!left) break;
    const Id d = *++o;
    const Id p = dr[d].runtimePriority;
    if (prevP > p || (prevP == p && prev < d)) {
      prev = d;
      prevP = p;
      continue;
    }
    // d goes before prev, which stays the drive before the next.
    *o = prev;
    Id* j = o - 1;
    while (j > order) {
      const Id e = j[-1];
      const Id q = dr[e].runtimePriority;
      if (q > p || (q == p && e < d)) break;
      *j-- = e;
    }
    *j = d;
  }
  // Sorted highest first: the drives of priority 0 are at the end.
  Id k = n;
  while (k && dr[order[k - 1]].runtimePriority == 0) --k;
  runnable_ = k;
  rt_.orderDirty = 0;
}

#if defined(__AVR__)
template <class Id, class Mem>
template <class>
void Engine<Id, Mem>::inPlace(Id*& o, Id& left, Id& prev, Id& prevP, const DriveRt<Id>* dr, Tag<true>) {
  static_assert(offsetof(DriveRt<Id>, runtimePriority) == 3 && sizeof(DriveRt<Id>) == 6, "the offsets below");
  Id* x = o + 1;  // the next drive
  // In place: p < prevP, or p == prevP and prev < d (d == prev cannot be).
  __asm__ volatile(
      "ldi r23, 6\n"
      "1:\n\t"
      "ld r24, X+\n\t"  // d
      "mul r24, r23\n\t"
      "movw r30, r0\n\t"
      "add r30, %A[dr]\n\t"
      "adc r31, %B[dr]\n\t"
      "ldd r25, Z+3\n\t"  // p
      "cp r25, %[prevP]\n\t"
      "brlo 2f\n\t"
      "brne 8f\n\t"
      "cp r24, %[prev]\n\t"
      "brlo 8f\n"
      "2:\n\t"
      "mov %[prev], r24\n\t"
      "mov %[prevP], r25\n\t"
      "dec %[left]\n\t"
      "brne 1b\n\t"
      "rjmp 9f\n"
      "8:\n\t"
      "sbiw r26, 1\n"  // back to d, out of place
      "9:\n\t"
      "clr r1"
      : [x] "+x"(x), [left] "+r"(left), [prev] "+r"(prev), [prevP] "+r"(prevP)
      : [dr] "r"(dr)
      : "r0", "r23", "r24", "r25", "r30", "r31", "memory");
  o = x - 1;
}
#endif

template <class Id, class Mem>
Status Engine<Id, Mem>::runPlan() {
#if INSTINCT_MONITOR
  monitorOn_ = monitor_ && monitor_->onEvent && (rt_.globalFlags || rt_.flaggedElements);
#endif
  if (rt_.orderDirty) sortDrives();
  Id d;
  DriveStatus status;
  const DriveRec<Id>* rec;  // d's, at hand in the loop (AVR: R5 median -8 cycles)
  if (!releasedDrive(d, status, rec, Tag<kAsm>())) return FAIL;
  return runDrive(d, status, rec);
}

template <class Id, class Mem>
template <class>
bool Engine<Id, Mem>::releasedDrive(Id& d, DriveStatus& status, const DriveRec<Id>*& rec, Tag<false>) {
  const Id* order = rt_.order;
  // The two arrays' addresses held across the loop: the callback would
  // otherwise have them loaded again for every drive (AVR: R5 median -4,
  // max -42 cycles).
  DriveRt<Id>* const drives = rt_.drives;
  const uint8_t* const records = plan_.base[kindIndex(Kind::Drive)];
  for (Id k = runnable_; k; --k) {
    d = *order++;
    DriveRt<Id>& s = drives[d];
    const uint8_t flags = s.flags;
    status = static_cast<DriveStatus>(flags & rtbits::kDriveStatus);
    rec = reinterpret_cast<const DriveRec<Id>*>(records + View::scaled(d, sizeof(DriveRec<Id>)));
    // With interval 0 the counter stays 0 and the gate always passes.
    bool pass = true;
    if ((flags & rtbits::kDriveHasInterval) && status != DriveStatus::Running) {  // the rarer test first
      pass = s.intervalCounter == 0;
      if (pass) s.intervalCounter = rd<Mem>(rec->interval);  // quirk: even if the releaser fails
    }
    if (pass) {
      // Step 3: a NOT_RUNNING drive is unlatched first.
      const DriveStatus st = status;
      const auto latchOf = [&]() __attribute__((always_inline)) {
        return static_cast<uint8_t>(st == DriveStatus::NotRunning || !(flags & rtbits::kDriveLatched) ? 0
                                    : st == DriveStatus::Interrupted                              ? 2
                                                                                                  : 1);
      };
      int16_t v;
      pass = checkReleaser<true>(rec->senseID.b, latchOf, v);
      if (pass) {
        s.flags = static_cast<uint8_t>(flags | rtbits::kDriveLatched);
        emitSense(Kind::Drive, d, v);
        return true;
      }
      s.flags = static_cast<uint8_t>(flags & rtbits::kDriveKept);  // NOT_RUNNING, unlatched
      emitSense(Kind::Drive, d, v);
    } else {
      s.flags = static_cast<uint8_t>(flags & rtbits::kDriveKept);  // NOT_RUNNING, unlatched
    }
    if (status == DriveStatus::Running) rt_.running = 0;
  }
  return false;
}

#if defined(__AVR__)
// The loop above in AVR assembly, for 8-bit IDs and a plan in RAM (a drive
// checked: about 100 cycles of avr-gcc's, 55 here; R5 median -20, max -110,
// flash -50 with the C++ loop gone). What the
// loop needs across the sense callback stays in registers the callback
// saves: the operands in r2-r15 (constraint "l"), which the cycle saves once
// anyway, and Y, the drive's record, saved here as it may be the frame
// pointer; the drive's state is found again for a released drive. The
// callback's pointers are read once a cycle (Env is set between cycles).
// The assembly leaves the loop after a drive it did not release when there
// is a Sense event to emit or a RUNNING drive to forget, which the C++ does
// before going on: one copy of the loop serves the monitor too.
template <class Id, class Mem>
template <class>
bool Engine<Id, Mem>::releasedDrive(Id& d, DriveStatus& status, const DriveRec<Id>*& rec, Tag<true>) {
  static_assert(sizeof(DriveRt<Id>) == 6 && sizeof(DriveRec<Id>) == 16, "the offsets below");
  static_assert(static_cast<uint8_t>(DriveStatus::Running) == 1 && static_cast<uint8_t>(DriveStatus::Interrupted) == 2,
                "the status tests below");
  static_assert(CMP_EQ == 0 && CMP_NE == 1 && CMP_GT == 2 && CMP_LT == 3 && CMP_TR == 4 && CMP_FL == 5,
                "the comparator dispatch below");
  constexpr uint8_t kStopped = 0x80;  // in flags: not released, the loop left to go on
  static_assert(rtbits::kDriveHasInterval == 1 << 3 && !(rtbits::kDriveKept & (kStopped | rtbits::kDriveStatus)),
                "the flag bits below");
  const Id* order = rt_.order;
  DriveRt<Id>* const drives = rt_.drives;
  const uint8_t* records;  // the records in, the released drive's out
  int16_t (*const readSense)(void*, uint16_t) = env_.readSense;
#if INSTINCT_MONITOR
  const uint8_t monitorOn = monitorOn_;
#else
  const uint8_t monitorOn = 0;
#endif
  uint8_t k = runnable_;
  uint8_t dr, flags;
  uintptr_t cv;  // the callback's context in, the value read out
  for (;;) {
    cv = reinterpret_cast<uintptr_t>(env_.context);
    records = plan_.base[kindIndex(Kind::Drive)];
    __asm__ volatile(
        "push r28\n\t"
        "push r29\n\t"
        "tst %[k]\n\t"
        "breq 80f\n"
        // Next drive: d, Z = s = drives + 6d, Y = records + 16d. The common
        // path (a GT or LT not latched, not released) runs straight down to
        // the loop's end; the rest is after the loop.
        "1:\n\t"
        "movw r30, %[order]\n\t"
        "ld %[d], Z+\n\t"
        "movw %[order], r30\n\t"
        "ldi r24, 6\n\t"
        "mul %[d], r24\n\t"
        "movw r30, r0\n\t"
        "ldi r24, 16\n\t"
        "mul %[d], r24\n\t"
        "movw r28, r0\n\t"
        "clr r1\n\t"
        "add r30, %A[drives]\n\t"
        "adc r31, %B[drives]\n\t"
        "add r28, %A[records]\n\t"
        "adc r29, %B[records]\n\t"
        "ldd %[flags], Z+5\n\t"
        "sbrc %[flags], 3\n\t"  // kDriveHasInterval
        "rjmp 5f\n"
        // The releaser: TR and FL read no sense (v = 0). The drive is stored
        // not released first, while Z = s: the common outcome then needs no
        // s after the callback.
        "2:\n\t"
        "mov r20, %[flags]\n\t"
        "andi r20, %[kept]\n\t"  // NOT_RUNNING, unlatched: kDriveKept
        "std Z+5, r20\n\t"
        "ldd r24, Y+6\n\t"
        "cpi r24, 4\n\t"
        "brsh 4f\n"
        "22:\n\t"
        "ldd r22, Y+5\n\t"
        "ldi r23, 0\n\t"
        "movw r24, %[cv]\n\t"
        "movw r30, %[readSense]\n\t"
#if defined(__AVR_HAVE_EIJMP_EICALL__)
        "eicall\n\t"
#else
        "icall\n\t"
#endif
        // v in r25:r24, t in r19:r18, the comparator in r20. GT first, then
        // LT; latched (the latch bit, then the status) off the common path.
        "ldd r20, Y+6\n\t"
        "ldd r18, Y+7\n\t"
        "ldd r19, Y+8\n\t"
        "cpi r20, 2\n\t"
        "brne 30f\n\t"
        "sbrc %[flags], 2\n\t"
        "rjmp 32f\n"
        "33:\n\t"  // GT: released when t < v
        "cp r18, r24\n\t"
        "cpc r19, r25\n\t"
        "brlt 6f\n"
        // Not released (stored so above). Left with cv = v for a Sense event
        // or for a RUNNING drive.
        "7:\n\t"
        "sbrc %[flags], 0\n\t"  // RUNNING (status 3 does not occur)
        "rjmp 72f\n\t"
        "tst %[monitorOn]\n\t"
        "brne 72f\n"
        "71:\n\t"
        "dec %[k]\n\t"
        "brne 1b\n"
        "80:\n\t"
        "rjmp 8f\n"
        // TR, FL: v = 0. Codes 6-255 are bad: read the sense above.
        "4:\n\t"
        "cpi r24, 6\n\t"
        "brsh 22b\n\t"
        "cpi r24, 4\n\t"
        "ldi r24, 0\n\t"
        "ldi r25, 0\n\t"
        "brne 7b\n"
        // Released: latched; cv = v, records = its record (Y).
        "6:\n\t"
        "ldi r20, 6\n\t"
        "mul %[d], r20\n\t"
        "movw r30, r0\n\t"
        "clr r1\n\t"
        "add r30, %A[drives]\n\t"
        "adc r31, %B[drives]\n\t"
        "mov r20, %[flags]\n\t"
        "ori r20, 4\n\t"
        "std Z+5, r20\n\t"
        "movw %[cv], r24\n\t"
        "movw %[records], r28\n\t"
        "rjmp 9f\n"
        "72:\n\t"
        "dec %[k]\n\t"
        "movw %[cv], r24\n\t"
        "mov r20, %[flags]\n\t"
        "ori r20, 0x80\n\t"  // kStopped
        "mov %[flags], r20\n\t"
        "rjmp 9f\n"
        // LT (3); EQ (0), NE (1); codes 6-255 are bad: they read the sense,
        // then never release.
        "30:\n\t"
        "cpi r20, 3\n\t"
        "brne 34f\n\t"
        "sbrc %[flags], 2\n\t"
        "rjmp 32f\n"
        "35:\n\t"  // LT: released when v < t
        "cp r24, r18\n\t"
        "cpc r25, r19\n\t"
        "brlt 6b\n\t"
        "rjmp 7b\n"
        "34:\n\t"
        "cpi r20, 2\n\t"
        "brsh 7b\n\t"
        // EQ, NE: released when (v == t) differs from the code.
        "ldi r21, 1\n\t"
        "cp r24, r18\n\t"
        "cpc r25, r19\n\t"
        "breq 36f\n\t"
        "clr r21\n"
        "36:\n\t"
        "cpse r21, r20\n\t"
        "rjmp 6b\n\t"
        "rjmp 7b\n"
        // GT, LT with the latch bit: latched unless NOT_RUNNING; then the
        // hysteresis in r27:r26, flexible if INTERRUPTED.
        "32:\n\t"
        "mov r21, %[flags]\n\t"
        "andi r21, 3\n\t"
        "brne 37f\n\t"
        "cpi r20, 3\n\t"
        "breq 35b\n\t"
        "rjmp 33b\n"
        "37:\n\t"
        "ldd r26, Y+9\n\t"
        "ldd r27, Y+10\n\t"
        "cpi r21, 2\n\t"
        "brne 38f\n\t"
        "ldd r26, Y+11\n\t"
        "ldd r27, Y+12\n"
        "38:\n\t"
        "cpi r20, 3\n\t"
        "breq 39f\n\t"
        "sub r18, r26\n\t"  // GT: v > t - h
        "sbc r19, r27\n\t"
        "brvs 31f\n\t"
        "rjmp 33b\n"
        "39:\n\t"
        "add r18, r26\n\t"  // LT: v < t + h
        "adc r19, r27\n\t"
        "brvs 31f\n\t"
        "rjmp 35b\n"
        "31:\n\t"  // beyond the int16 range: passed by every value if h > 0
        "cp r1, r26\n\t"
        "cpc r1, r27\n\t"
        "brge 311f\n\t"
        "rjmp 6b\n"
        "311:\n\t"
        "rjmp 7b\n"
        // The interval gate, skipped for a RUNNING drive; Z = s. The counter
        // is reloaded when it passes, even if the releaser then fails; closed,
        // the drive is not RUNNING and reads no sense: no event.
        "5:\n\t"
        "sbrc %[flags], 0\n\t"  // RUNNING
        "rjmp 2b\n\t"
        "ldd r24, Z+0\n\t"
        "ldd r25, Z+1\n\t"
        "or r24, r25\n\t"
        "brne 51f\n\t"
        "ldd r24, Y+3\n\t"
        "ldd r25, Y+4\n\t"
        "std Z+0, r24\n\t"
        "std Z+1, r25\n\t"
        "rjmp 2b\n"
        "51:\n\t"
        "mov r20, %[flags]\n\t"
        "andi r20, %[kept]\n\t"  // NOT_RUNNING, unlatched: kDriveKept
        "std Z+5, r20\n\t"
        "rjmp 71b\n"
        // None.
        "8:\n\t"
        "ldi r24, 0xFF\n\t"
        "mov %[d], r24\n\t"
        "clr %[flags]\n"
        "9:\n\t"
        "pop r29\n\t"
        "pop r28"
        : [order] "+l"(order), [k] "+l"(k), [d] "=&l"(dr), [flags] "=&l"(flags), [cv] "+l"(cv),
          [records] "+l"(records)
        : [drives] "l"(drives), [readSense] "l"(readSense), [monitorOn] "l"(monitorOn),
          [kept] "M"(rtbits::kDriveKept)
        : "r0", "r18", "r19", "r20", "r21", "r22", "r23", "r24", "r25", "r26", "r27", "r30", "r31", "memory");
    if (!(flags & kStopped)) break;
    emitSense(Kind::Drive, dr, static_cast<int16_t>(cv));
    if ((flags & rtbits::kDriveStatus) == static_cast<uint8_t>(DriveStatus::Running)) rt_.running = 0;
  }
  if (dr == kNone) return false;
  emitSense(Kind::Drive, dr, static_cast<int16_t>(cv));
  rec = reinterpret_cast<const DriveRec<Id>*>(records);
  d = dr;
  status = static_cast<DriveStatus>(flags & rtbits::kDriveStatus);
  return true;
}
#endif

// The released drive d: its subtree (SPEC §5-§8), walked without recursion:
// down through the nodes, each choosing its child element, to an action (or
// to a node that yields a result at once), then back up, each node turning
// its child's result into its own. Only the nodes' indices are kept on the
// way down: a node's chosen element is its `current` slot, which nothing
// below changes (the plan is acyclic, so a node is on the path once).
template <class Id, class Mem>
Status Engine<Id, Mem>::runDrive(Id d, DriveStatus status, const DriveRec<Id>* rec) {
  {
    // status: the drive's, as runPlan read it (latching it left it as it was).
    driveStatus_ = status;
    // rt_.running names the one RUNNING drive: this one if its status says so.
    if (status != DriveStatus::Running && rt_.running) {
      uint8_t& f = rt_.drives[rt_.running - 1].flags;
      f = static_cast<uint8_t>((f & ~rtbits::kDriveStatus) | static_cast<uint8_t>(DriveStatus::Interrupted));
    }
  }
  const uint8_t on = monitorOn_;
#if INSTINCT_COUNTERS
  // The drive's counters' address kept across the walk for its success
  // (AVR: R5 median -2 cycles, flash -6 B).
  uint8_t* const counters = reinterpret_cast<uint8_t*>(&rt_.counter(Kind::Drive, d));
  bump(counters + offsetof(ElementCounters, executions));
#endif
  emit(Event::Executed, Kind::Drive, d, on);
  PathBuf<Id, kAsm> buf;
  Id* const path = buf.at();
  PathDepth depth = 0;
  Id h = static_cast<Id>(rd<Mem>(rec->child));
  Status r;
  for (;;) {
    const Id nA = plan_.n(Kind::Action);
    if (h < nA) {
      r = execAction(h, on);
      break;
    }
    const Id j = static_cast<Id>(h - nA);
    const Id nP = plan_.n(Kind::ActionPattern);
    if (j < nP) {
      const Id e = enterPattern(j, on);
      if (e == kNone) {
        r = ERROR;
        break;
      }
      executed(Kind::ActionPatternElement, e, on);
      h = static_cast<Id>(rd<Mem>(plan_.ape(e)->child));
    } else {
      const Id ce = enterCompetence(static_cast<Id>(j - nP), j, on);
      if (ce == kNone) {
        r = FAIL;
        break;
      }
      executed(Kind::CompetenceElement, ce, on);
      h = static_cast<Id>(rd<Mem>(plan_.ce(ce)->child));
    }
    path[depth++] = j;
  }
  while (depth) {
    const Id j = path[--depth];
    const Id nP = plan_.n(Kind::ActionPattern);
    r = j < nP ? leavePattern(j, r, on) : leaveCompetence(static_cast<Id>(j - nP), j, r, on);
  }
#if INSTINCT_COUNTERS
  if (statusOf(r) == SUCCESS) bump(counters + offsetof(ElementCounters, successes));
#endif
#if INSTINCT_MONITOR
  if (on) emitResult(Kind::Drive, d, r);
#endif
  DriveRt<Id>& s = rt_.drives[d];
  if (statusOf(r) == IN_PROGRESS) {
    s.flags = static_cast<uint8_t>((s.flags & ~rtbits::kDriveStatus) | static_cast<uint8_t>(DriveStatus::Running));
    rt_.running = static_cast<Id>(d + 1);
  } else {
    s.flags = static_cast<uint8_t>(s.flags & rtbits::kDriveKept);  // NOT_RUNNING, unlatched
    rt_.running = 0;
    // The priorities first: they are at hand, and nearly always equal.
    if (statusOf(r) == SUCCESS && s.runtimePriority != s.priority && (s.flags & rtbits::kDriveRamps)) {
      s.runtimePriority = s.priority;
      rt_.orderDirty = 1;
    }
  }
  return r;
}

template <class Id, class Mem>
void Engine<Id, Mem>::processTimers(uint16_t t) {
  // Records and states walked by pointer: indexing costs a multiply each. A
  // drive with neither an interval nor a ramp is passed over on its flags,
  // without reading its record (R5 Plan6, 2560: 298 -> 228 cycles, +46 B).
  const DriveRec<Id>* rec = plan_.drive(0);
  DriveRt<Id>* state = rt_.drives;
  for (Id d = plan_.n(Kind::Drive); d; --d, ++rec, ++state) {
    DriveRt<Id>& s = *state;
    const uint8_t flags = s.flags;
    if (!(flags & rtbits::kDriveKept)) continue;
    if (flags & rtbits::kDriveHasInterval)
      s.intervalCounter = static_cast<uint16_t>(s.intervalCounter > t ? s.intervalCounter - t : 0);
    if (!(flags & rtbits::kDriveRamps)) continue;
    s.rampCounter = static_cast<Id>(s.rampCounter > t ? s.rampCounter - t : 0);
    if (s.rampCounter != 0) continue;
    s.rampCounter = static_cast<Id>(rd<Mem>(rec->rampInterval));
    Wide<Id> p = static_cast<Wide<Id>>(static_cast<Wide<Id>>(s.runtimePriority) + rd<Mem>(rec->rampIncrement));
    if (p > kMax) p = kMax;
    const Wide<Id> urgency = rd<Mem>(rec->urgencyMultiplier);
    if ((flags & rtbits::kDriveLatched) && urgency != 0) {
      p += p * urgency / 32u;
      if (p > kMax) p = kMax;
    }
    if (p != s.runtimePriority) {
      s.runtimePriority = static_cast<Id>(p);
      rt_.orderDirty = 1;
    }
  }
}

// v > t - h and v < t + h (SPEC §3: hysteresis moves a latched threshold)
// in 16-bit arithmetic: a threshold beyond the int16 range is passed by every
// value (h > 0) or by none.
template <class H>
inline bool aboveLowered(int16_t v, int16_t t, H h) {
  int16_t x;
  return __builtin_sub_overflow(t, h, &x) ? h > 0 : v > x;
}
template <class H>
inline bool belowRaised(int16_t v, int16_t t, H h) {
  int16_t x;
  return __builtin_add_overflow(t, h, &x) ? h > 0 : v < x;
}

// Reads a releaser (SPEC §3) laid out from `rel`: senseID, comparator,
// senseValue, hysteresis, flexHysteresis (16-bit signed in a drive, ID-wide
// in a CE). Inline in its two callers, which keep rel, latch and little else
// across the sense callback.
template <class Id, class Mem>
template <bool kDrive, class LatchOf>
bool Engine<Id, Mem>::checkReleaser(const uint8_t* rel, LatchOf latchOf, int16_t& v) {
  const uint8_t cmp = Mem::u8(rel + sizeof(Id));
  if (cmp == CMP_TR || cmp == CMP_FL) {
    v = 0;
    return cmp == CMP_TR;
  }
  v = env_.readSense(env_.context, readId<Id, Mem>(rel));
  const int16_t t = static_cast<int16_t>(Mem::u16(rel + sizeof(Id) + 1));
  // The hysteresis is read only for a latched GT or LT.
  const auto hysteresis = [&](uint8_t latch) __attribute__((always_inline)) {
    constexpr uint8_t kHysteresisBytes = kDrive ? 2 : sizeof(Id);
    const uint8_t* hf = rel + sizeof(Id) + 3;
    if (latch == 2) hf += kHysteresisBytes;  // flexible latch
    using H = typename Pick<kDrive, int16_t, Id>::type;  // a drive's is signed 16-bit, a CE's an unsigned ID
    return kDrive ? static_cast<H>(Mem::u16(hf)) : static_cast<H>(readId<Id, Mem>(hf));
  };
  // A drive's comparator is kept across the callback, a CE's read again:
  // releases() keeps as few registers as it can (AVR: -5 cycles at the R5 max).
  switch (kDrive ? cmp : Mem::u8(rel + sizeof(Id))) {
    case CMP_EQ: return v == t;
    case CMP_NE: return v != t;
    case CMP_GT: {
      const uint8_t latch = latchOf();
      return latch ? aboveLowered(v, t, hysteresis(latch)) : v > t;
    }
    case CMP_LT: {
      const uint8_t latch = latchOf();
      return latch ? belowRaised(v, t, hysteresis(latch)) : v < t;
    }
    default: return false;  // a bad comparator never releases
  }
}

template <class Id, class Mem>
bool Engine<Id, Mem>::releases(Id ce, const CERec<Id>* rec) {
  const uint8_t* const rel = rec->senseID.b;  // rec: plan_.ce(ce), which the callers have at hand
  // The latch is worked out after the sense is read, and only for a GT or
  // LT (nothing the callback can do changes it): across the callback only
  // rel and ce stay live.
  const auto latchOf = [&]() __attribute__((always_inline)) {
    return static_cast<uint8_t>(driveStatus_ == DriveStatus::NotRunning || !(rt_.ceNibble(ce) & rtbits::kCELatched) ? 0
                                : driveStatus_ == DriveStatus::Interrupted                                     ? 2
                                                                                                               : 1);
  };
  int16_t v;
  const bool released = checkReleaser<false>(rel, latchOf, v);
  ce = opaque(ce);
  // Released: latched. Not: the nibble becomes NOT_RELEASED, unlatched.
  constexpr uint8_t kNot = static_cast<uint8_t>(CEState::NotReleased);
  uint8_t& f = rt_.ceFlags[byteOfNibble(ce)];
  if (ce & 1)
    f = static_cast<uint8_t>(released ? f | (rtbits::kCELatched << 4) : (f & 0x0F) | (kNot << 4));
  else
    f = static_cast<uint8_t>(released ? f | rtbits::kCELatched : (f & 0xF0) | kNot);
  emitSense(Kind::CompetenceElement, ce, v);
  return released;
}

template <class Id, class Mem>
template <class>
Id Engine<Id, Mem>::releasedCE(Id ce, Id end, const CERec<Id>* rec, Tag<false>) {
  for (; ce < end; ++ce, ++rec) {
    if (rd<Mem>(rec->priority) == 0) break;
    if (releases(ce, rec)) return ce;
  }
  return end;
}

#if defined(__AVR__)
// The loop above in AVR assembly, for 8-bit IDs and a plan in RAM (a CE
// read: about 100 cycles of avr-gcc's, 60 here). Across the sense callback
// it keeps the record in Y and its operands in r2-r17, which the function
// saves once for the scan (the asm clobbers every call-clobbered register,
// so the compiler puts nothing there that the callback would lose). With
// the monitor on it leaves the loop after each CE it reads, for the C++ to
// emit the Sense event.
template <class Id, class Mem>
template <class>
Id Engine<Id, Mem>::releasedCE(Id ce, Id end, const CERec<Id>* rec, Tag<true>) {
  static_assert(sizeof(CERec<Id>) == 10, "the offsets below");
  static_assert(static_cast<uint8_t>(DriveStatus::NotRunning) == 0 &&
                    static_cast<uint8_t>(DriveStatus::Interrupted) == 2 &&
                    static_cast<uint8_t>(CEState::NotReleased) == 5 && rtbits::kCELatched == 8,
                "the state tests below");
  static_assert(CMP_EQ == 0 && CMP_NE == 1 && CMP_GT == 2 && CMP_LT == 3 && CMP_TR == 4 && CMP_FL == 5,
                "the comparator dispatch below");
  uint8_t* const flags = rt_.ceFlags;
  const uint8_t ds = static_cast<uint8_t>(driveStatus_);
  const Env* const env = &env_;
#if INSTINCT_MONITOR
  const uint8_t on = monitorOn_;
#else
  const uint8_t on = 0;
#endif
  for (;;) {
    // Out: ce, the CE released or end; with the monitor on, the first CE it
    // read (released or not), or end. v: the value that CE's releaser read.
    int16_t v;
    __asm__ volatile(
        // Next CE: ce, Y = its record. A priority 0 ends the scan.
        "1:\n\t"
        "cp %[ce], %[end]\n\t"
        "brsh 90f\n\t"
        "ldd r24, Y+2\n\t"
        "tst r24\n\t"
        "breq 90f\n\t"
        "ldd r24, Y+5\n\t"  // TR, FL read no sense
        "cpi r24, 4\n\t"
        "brsh 4f\n"
        "2:\n\t"
        "ldd r22, Y+4\n\t"
        "ldi r23, 0\n\t"
        "movw r30, %[env]\n\t"
        "ldd r24, Z+%[ctx]\n\t"
        "ldd r25, Z+%[ctx]+1\n\t"
        "ldd r0, Z+%[rs]\n\t"
        "ldd r31, Z+%[rs]+1\n\t"
        "mov r30, r0\n\t"
#if defined(__AVR_HAVE_EIJMP_EICALL__)
        "eicall\n\t"
#else
        "icall\n\t"
#endif
        // v in r25:r24, t in r19:r18, the comparator in r20, ce's flags
        // byte in r21 (Z its address).
        "ldd r20, Y+5\n\t"
        "ldd r18, Y+6\n\t"
        "ldd r19, Y+7\n\t"
        "mov r30, %[ce]\n\t"
        "lsr r30\n\t"
        "ldi r31, 0\n\t"
        "add r30, %A[flags]\n\t"
        "adc r31, %B[flags]\n\t"
        "ld r21, Z\n\t"
        "cpi r20, 2\n\t"
        "brne 30f\n\t"
        "tst %[ds]\n\t"  // latched only under a RUNNING or INTERRUPTED drive
        "brne 32f\n"
        "33:\n\t"  // GT: released when t < v
        "cp r18, r24\n\t"
        "cpc r19, r25\n\t"
        "brlt 6f\n"
        // Not released: the nibble NOT_RELEASED, unlatched.
        "7:\n\t"
        "sbrc %[ce], 0\n\t"
        "rjmp 71f\n\t"
        "andi r21, 0xF0\n\t"
        "ori r21, 5\n\t"
        "rjmp 72f\n"
        "71:\n\t"
        "andi r21, 0x0F\n\t"
        "ori r21, 0x50\n"
        "72:\n\t"
        "st Z, r21\n\t"
        "cpse %[on], r1\n\t"
        "rjmp 9f\n\t"
        "inc %[ce]\n\t"
        "adiw r28, 10\n\t"
        "rjmp 1b\n"
        // Released: latched.
        "6:\n\t"
        "ldi r22, 0x08\n\t"
        "sbrc %[ce], 0\n\t"
        "ldi r22, 0x80\n\t"
        "or r21, r22\n\t"
        "st Z, r21\n\t"
        "rjmp 9f\n"
        "90:\n\t"  // none
        "mov %[ce], %[end]\n\t"
        "rjmp 9f\n"
        // TR (4), FL (5): v = 0. Codes 6-255 are bad: they read the sense,
        // then never release.
        "4:\n\t"
        "cpi r24, 6\n\t"
        "brsh 2b\n\t"
        "mov r20, r24\n\t"
        "ldi r24, 0\n\t"
        "ldi r25, 0\n\t"
        "mov r30, %[ce]\n\t"
        "lsr r30\n\t"
        "ldi r31, 0\n\t"
        "add r30, %A[flags]\n\t"
        "adc r31, %B[flags]\n\t"
        "ld r21, Z\n\t"
        "cpi r20, 4\n\t"
        "breq 6b\n\t"
        "rjmp 7b\n"
        // LT (3); EQ (0), NE (1); bad.
        "30:\n\t"
        "cpi r20, 3\n\t"
        "brne 34f\n\t"
        "tst %[ds]\n\t"
        "brne 32f\n"
        "35:\n\t"  // LT: released when v < t
        "cp r24, r18\n\t"
        "cpc r25, r19\n\t"
        "brlt 6b\n\t"
        "rjmp 7b\n"
        "34:\n\t"
        "cpi r20, 2\n\t"
        "brsh 7b\n\t"
        "ldi r23, 1\n\t"  // EQ, NE: released when (v == t) differs from the code
        "cp r24, r18\n\t"
        "cpc r25, r19\n\t"
        "breq 36f\n\t"
        "clr r23\n"
        "36:\n\t"
        "cpse r23, r20\n\t"
        "rjmp 6b\n\t"
        "rjmp 7b\n"
        // GT, LT under a RUNNING or INTERRUPTED drive: latched if the
        // nibble says so; then the hysteresis h (unsigned, ID-wide) in
        // r23:r22, the flexible one under an INTERRUPTED drive.
        "32:\n\t"
        "mov r23, r21\n\t"
        "sbrc %[ce], 0\n\t"
        "swap r23\n\t"
        "sbrs r23, 3\n\t"
        "rjmp 37f\n\t"
        "ldd r22, Y+8\n\t"
        "sbrc %[ds], 1\n\t"
        "ldd r22, Y+9\n\t"
        "clr r23\n\t"
        "cpi r20, 3\n\t"
        "breq 38f\n\t"
        "sub r18, r22\n\t"  // GT: v > t - h; beyond the int16 range (so h > 0) every v passes
        "sbc r19, r23\n\t"
        "brvs 39f\n\t"
        "rjmp 33b\n"
        "38:\n\t"
        "add r18, r22\n\t"  // LT: v < t + h
        "adc r19, r23\n\t"
        "brvs 39f\n\t"
        "rjmp 35b\n"
        "39:\n\t"
        "rjmp 6b\n"
        "37:\n\t"
        "cpi r20, 3\n\t"
        "breq 35b\n\t"
        "rjmp 33b\n"
        "9:\n\t"
        "movw r26, r24"
        : [ce] "+r"(ce), [rec] "+y"(rec), [v] "=&x"(v)
        : [end] "r"(end), [flags] "r"(flags), [ds] "r"(ds), [on] "r"(on), [env] "r"(env),
          [ctx] "n"(offsetof(Env, context)), [rs] "n"(offsetof(Env, readSense))
        : "r0", "r18", "r19", "r20", "r21", "r22", "r23", "r24", "r25", "r30", "r31", "memory");
    // end returned as end: one return register, not a callee-saved copy of
    // ce (AVR: one push and pop less a call, R5 max -15 cycles).
    if (!on) return ce;
    if (ce == end) return end;
    emitSense(Kind::CompetenceElement, ce, v);
    if (rt_.ceLatched(ce)) return ce;  // released
    ++ce;
    ++rec;
  }
}
#endif

template <class Id, class Mem>
Status Engine<Id, Mem>::execAction(Id a, uint8_t on) {
  // With 8-bit IDs an action's counters and record are both 4 bytes: one
  // scaled index serves both (AVR: one MUL, not two).
  constexpr bool kSameSize = INSTINCT_COUNTERS && sizeof(ActionRec<Id>) == sizeof(ElementCounters);
  const size_t off = kSameSize ? View::scaled(a, sizeof(ElementCounters)) : 0;
#if INSTINCT_COUNTERS
  // The counters' address worked out once, kept across the callback for the
  // success (AVR: -4 cycles an action that succeeds).
  uint8_t* const counters = kSameSize ? reinterpret_cast<uint8_t*>(rt_.kindCounters[kindIndex(Kind::Action)]) + off
                                      : reinterpret_cast<uint8_t*>(&rt_.counter(Kind::Action, a));
  bump(counters + offsetof(ElementCounters, executions));
#endif
  emit(Event::Executed, Kind::Action, a, on);
#if INSTINCT_COUNTERS
  if (kAsmAction) {
    const Status r = callAction(a, counters, reinterpret_cast<const ActionRec<Id>*>(plan_.base[kindIndex(Kind::Action)] + off),
                                Tag<kAsmAction>());
#if INSTINCT_MONITOR
    if (on) emitResult(Kind::Action, a, r);
#endif
    return r;
  }
#endif
  uint8_t& bits = rt_.checkForComplete[byteOfBit(a)];
  const uint8_t bit = bitOf(a);
  const bool checkForComplete = (bits & bit) != 0;
  // Worked out here: AVR, in Z or Y, read with ldd (-7 cycles an action).
  const ActionRec<Id>* rec =
      opaque(kSameSize ? reinterpret_cast<const ActionRec<Id>*>(plan_.base[kindIndex(Kind::Action)] + off)
                       : plan_.action(a));
  const Status r = env_.executeAction(env_.context, rd<Mem>(rec->actionID),
                                       static_cast<int16_t>(rd<Mem>(rec->actionValue)), checkForComplete);
  bits = static_cast<uint8_t>(statusOf(r) == IN_PROGRESS ? (bits | bit) : (bits & ~bit));
  // finished(Kind::Action, a, r, on), the counters at hand.
#if INSTINCT_COUNTERS
  if (statusOf(r) == SUCCESS) bump(counters + offsetof(ElementCounters, successes));
#endif
#if INSTINCT_MONITOR
  if (on) emitResult(Kind::Action, a, r);
#endif
  return r;
}

#if defined(__AVR__)
// What the result needs after the callback (the counters, the
// checkForComplete byte and bit) is kept in r2-r15, which the callback saves;
// the bit is worked out without the flash table (R5 median -1, max -6
// cycles, flash -30 B).
template <class Id, class Mem>
template <class>
Status Engine<Id, Mem>::callAction(Id a, uint8_t* counters, const ActionRec<Id>* rec, Tag<true>) {
  static_assert(sizeof(ActionRec<Id>) == 4 && offsetof(ElementCounters, successes) == 2 && IN_PROGRESS == 2 &&
                    SUCCESS == 1,
                "the offsets and codes below");
  const Env* env = &env_;  // in X, the record in Z: both spent
  uint8_t* bits;
  uint8_t bit;
  Status r;
  __asm__ volatile(
      "ldd r22, Z+1\n\t"  // actionID
      "ldi r23, 0\n\t"
      "ldd r20, Z+2\n\t"  // actionValue
      "ldd r21, Z+3\n\t"
      "movw r30, r26\n\t"  // the Env
      // The checkForComplete byte, bits + (a >> 3), and bit, 1 << (a & 7);
      // r18 its value.
      "mov r26, %[a]\n\t"
      "lsr r26\n\t"
      "lsr r26\n\t"
      "lsr r26\n\t"
      "ldi r27, 0\n\t"
      "add r26, %A[cfb]\n\t"
      "adc r27, %B[cfb]\n\t"
      "movw %[bits], r26\n\t"
      "ldi r25, 1\n\t"
      "sbrc %[a], 1\n\t"
      "ldi r25, 4\n\t"
      "sbrc %[a], 0\n\t"
      "lsl r25\n\t"
      "sbrc %[a], 2\n\t"
      "swap r25\n\t"
      "mov %[bit], r25\n\t"
      "ld r18, X\n\t"
      "and r18, r25\n\t"
      "breq 2f\n\t"
      "ldi r18, 1\n"
      "2:\n\t"
      "ldd r24, Z+%[ctx]\n\t"
      "ldd r25, Z+%[ctx]+1\n\t"
      "ldd r0, Z+%[xa]\n\t"
      "ldd r31, Z+%[xa]+1\n\t"
      "mov r30, r0\n\t"
#if defined(__AVR_HAVE_EIJMP_EICALL__)
      "eicall\n\t"
#else
      "icall\n\t"
#endif
      // The bit set for IN_PROGRESS, else cleared; successes + 1 on SUCCESS.
      "movw r26, %[bits]\n\t"
      "ld r25, X\n\t"
      "or r25, %[bit]\n\t"
      "mov r23, r24\n\t"
      "andi r23, 3\n\t"
      "cpi r23, 2\n\t"
      "breq 3f\n\t"
      "eor r25, %[bit]\n"
      "3:\n\t"
      "st X, r25\n\t"
      "cpi r23, 1\n\t"
      "brne 4f\n\t"
      "movw r26, %[cnt]\n\t"
      "adiw r26, 2\n\t"
      "ld r0, X\n\t"
      "inc r0\n\t"
      "st X+, r0\n\t"
      "brne 4f\n\t"
      "ld r0, X\n\t"
      "inc r0\n\t"
      "st X, r0\n"
      "4:\n\t"
      "mov %[r], r24"
      : [bits] "=&l"(bits), [bit] "=&l"(bit), [z] "+z"(rec), [env] "+x"(env), [r] "=r"(r)
      : [a] "r"(a), [cnt] "l"(counters), [cfb] "r"(rt_.checkForComplete), [ctx] "n"(offsetof(Env, context)),
        [xa] "n"(offsetof(Env, executeAction))
      : "r0", "r18", "r19", "r20", "r21", "r22", "r23", "r24", "r25", "memory");
  (void)bits, (void)bit, (void)rec, (void)env;
  return r;
}
#endif

// A pattern's element for this cycle (SPEC §8), or kNone after reporting
// ERROR. APE states are implicit: those before `current` in the run succeeded.
template <class Id, class Mem>
Id Engine<Id, Mem>::enterPattern(Id p, uint8_t on) {
  executed(Kind::ActionPattern, p, on);
  const Id current = rt_.patternCurrent[p];
  if (current) return static_cast<Id>(current - 1);
  const Id e = plan_.firstAPE(p);
  if (e >= endAPE(p) || rd<Mem>(plan_.ape(e)->order) == kMax) {  // quirk: order MAX is never found
    finished(Kind::ActionPattern, p, ERROR, on);
    return kNone;
  }
  return e;
}

template <class Id, class Mem>
Status Engine<Id, Mem>::leavePattern(Id p, Status r, uint8_t on) {
  Id& current = rt_.patternCurrent[p];
  const Id e = current ? static_cast<Id>(current - 1) : plan_.firstAPE(p);
  finished(Kind::ActionPatternElement, e, r, on);
  switch (statusOf(r)) {
    case SUCCESS: {
      const Id next = static_cast<Id>(e + 1);
      if (next < endAPE(p) && rd<Mem>(plan_.ape(next)->order) != kMax) {
        current = static_cast<Id>(next + 1);
        r = withStatus(r, IN_PROGRESS);
      } else {
        current = 0;
      }
      break;
    }
    case IN_PROGRESS: current = static_cast<Id>(e + 1); break;
    default: current = 0; break;
  }
  finished(Kind::ActionPattern, p, r, on);
  return r;
}

// Among CEs [first, end) that are NOT_TESTED (or NOT_RELEASED too), the one
// with the lowest priority >= minPriority (exactly minPriority if exact),
// first in plan order; never one of priority MAX (quirk). The run is sorted
// highest priority first, so scan it from the end and stop at the first
// group above a candidate's (above minPriority's if exact).
template <class Id, class Mem>
Id Engine<Id, Mem>::findNextCE(Id first, Id end, Wide<Id> minPriority, bool notReleasedToo, bool exact) const {
  Id found = end;
  // No priority reaches a minimum past kMax (an OR's p + 1): then none is
  // found. Below it the tests are in the ID's width (AVR, 8-bit IDs: byte
  // compares in the loop, not 16-bit ones).
  if (minPriority > kMax) return found;
  const Id minP = static_cast<Id>(minPriority);
  Id foundPriority = 0;
  const CERec<Id>* rec = plan_.ce(end);  // walked down with i: no multiply per CE
  for (Id i = end; i > first;) {
    --i;
    --rec;
    const Id p = static_cast<Id>(rd<Mem>(rec->priority));
    if (p < minP) continue;
    if (p == kMax || (exact && p != minP)) break;
    if (found != end && p != foundPriority) break;
    const CEState st = ceState(i);
    if (st == CEState::NotTested || (notReleasedToo && st == CEState::NotReleased)) {
      found = i;
      foundPriority = p;
    }
  }
  return found;
}

// The CE a competence runs this cycle (SPEC §7), made its `current`; or
// kNone after reporting FAIL and clearing the competence.
template <class Id, class Mem>
Id Engine<Id, Mem>::enterCompetence(Id c, Id j, uint8_t on) {
  executed(Kind::Competence, c, on);
  const Id first = plan_.nodeFirst(j);
  const Id end = endCE(c);
  // competenceCurrent[c]: the competences' slots follow the patterns' in one
  // array (Runtime::carveLinked), so node j's (AVR: R5 max -9 cycles).
  Id& current = rt_.patternCurrent[j];
  Id ce = end;
  if (!current) {
    // Entry: highest released CE, trying groups from the top. SPEC §7 sets
    // every CE to NOT_TESTED first; they already are, as every way of
    // clearing `current` clears them too.
    ce = releasedCE(first, end, plan_.ce(first));
  } else {
    // Resume (Drive Execution Optimisation): keep the focus on `current`.
    ce = static_cast<Id>(current - 1);
    // The group of p is the run around ce: a competence's CEs are sorted
    // highest priority first. Records walked by pointer.
    const CERec<Id>* rec = plan_.ce(ce);
    const Id p = static_cast<Id>(rd<Mem>(rec->priority));
    Id i = ce;
    for (; i > first && rd<Mem>(rec[-1].priority) == p; --rec) --i;
    // NOT_RELEASED to NOT_TESTED (0), the latch kept. The flags' address in
    // a local: a byte store may alias the member, which was loaded again
    // after each (AVR: R5 max -20 cycles).
    uint8_t* const flags = rt_.ceFlags;
    constexpr uint8_t kNot = static_cast<uint8_t>(CEState::NotReleased);
    for (; i < end && rd<Mem>(rec->priority) == p; ++i, ++rec) {
      uint8_t* const f = flags + byteOfNibble(i);
      const uint8_t x = *f;
      if (i & 1) {
        if ((x & (rtbits::kCEState << 4)) == (kNot << 4)) *f = static_cast<uint8_t>(x & ~(rtbits::kCEState << 4));
      } else if ((x & rtbits::kCEState) == kNot) {
        *f = static_cast<uint8_t>(x & ~rtbits::kCEState);
      }
    }
    for (;;) {
      const CERec<Id>* const crec = plan_.ce(ce);
      const Id h = static_cast<Id>(rd<Mem>(crec->child));
      // A running pattern below: the CE is not re-checked (SPEC §8).
      const Id j = static_cast<Id>(h - plan_.n(Kind::Action));
      const bool reflex = h >= plan_.n(Kind::Action) && j < plan_.n(Kind::ActionPattern) && rt_.patternCurrent[j] != 0;
      if (reflex || releasedCE(ce, static_cast<Id>(ce + 1), crec) == ce) break;
      // AND: the focus is lost. OR: a sibling of its group may take it.
      if (!isOr(c)) {
        ce = end;
        break;
      }
      ce = findNextCE(first, end, p, false, true);
      if (ce == end) break;
    }
  }
  if (ce == end) {
    finished(Kind::Competence, c, FAIL, on);
    current = 0;
    clearCompetence(first, end);
    return kNone;
  }
  current = static_cast<Id>(ce + 1);
  return ce;
}

// The CE's result (retries, SPEC §5), then the competence's (SPEC §7).
template <class Id, class Mem>
Status Engine<Id, Mem>::leaveCompetence(Id c, Id j, Status r, uint8_t on) {
  Id& current = rt_.competenceCurrent[c];
  const Id ce = static_cast<Id>(current - 1);
  // The retry count only for a success or a failure: IN_PROGRESS, the
  // common result under a running drive, leaves it (AVR: R5 median -1 cycle).
  if (statusOf(r) == SUCCESS) {
    rt_.retry[ce] = 0;
  } else if (statusOf(r) == FAIL) {
    Id& retryCount = rt_.retry[ce];
    // The record only here, for the retry limit (AVR: R5 max -5 cycles).
    const Id limit = static_cast<Id>(rd<Mem>(plan_.ce(ce)->retryLimit));
    if (limit > 0 && retryCount < limit) {
      ++retryCount;
      r = withStatus(r, IN_PROGRESS);
    } else {
      retryCount = 0;
    }
  }
  finished(Kind::CompetenceElement, ce, r, on);
  if (statusOf(r) == IN_PROGRESS) {
    // The common case under a running drive: `current` already names ce, and
    // nothing else of the competence is needed.
    setCEStateInline(ce, CEState::InProgress);  // inline here: R5 max -22 cycles
    finished(Kind::Competence, c, r, on);
    return r;
  }
  const Id first = plan_.nodeFirst(j);
  const Id end = endCEOfNode(c, j);
  const bool orMode = isOr(c);
  const Id p = cePriority(ce);
  if (statusOf(r) == SUCCESS) {
    setCEState(ce, CEState::Succeeded);
    // Widened before the + 1: with 16-bit IDs on AVR an unsigned int is 16
    // bits, and a priority of 65535 + 1 would wrap to 0 there.
    const Id next = findNextCE(first, end, orMode ? static_cast<Wide<Id>>(static_cast<Wide<Id>>(p) + 1u) : p, true, false);
    if (next != end) {
      current = static_cast<Id>(next + 1);
      r = withStatus(r, IN_PROGRESS);
    }
  } else {
    setCEState(ce, statusOf(r) == FAIL ? CEState::Failed : CEState::Errored);
    if (orMode) {
      const Id next = findNextCE(first, end, p, true, true);
      if (next != end) {
        current = static_cast<Id>(next + 1);
        r = IN_PROGRESS;  // quirk: bare, the data bits are dropped
      }
    }
  }
  finished(Kind::Competence, c, r, on);
  if (statusOf(r) != IN_PROGRESS) {
    current = 0;
    clearCompetence(first, end);
  }
  return r;
}

}  // namespace instinct
