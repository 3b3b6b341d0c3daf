// The planner a robot holds: a plan built in RAM by the text commands, its
// runtime state and the engine, all in memory the caller provides.
//
// Usage: fill a PlannerConfig (buffer, callbacks), construct a Planner, feed
// it commands (commands.h) or call reserve()/add() directly, then call
// runPlan() and processTimers(). The plan is checked (SPEC §12) and linked
// before the first cycle after any change; a plan that is not well formed is
// never run.
#pragma once
#include "access.h"
#include "engine.h"

// Hosts may give the planner an ID directory (PlannerConfig::idKind/idIndex)
// for constant-time lookups in large plans; robots scan, and leave the code out.
#ifndef INSTINCT_ID_DIRECTORY
#if defined(__AVR__)
#define INSTINCT_ID_DIRECTORY 0
#else
#define INSTINCT_ID_DIRECTORY 1
#endif
#endif

// With 16-bit IDs and no directory, the check looks IDs up in a table on
// the stack of 2 bytes a slot, for plans of up to 4/5 this many elements
// (Planner::Lookup); larger plans it searches.
// On AVR it follows the part's RAM, as the table is on the stack: 512
// bytes on a part with 8 KB, 128 on one with 2 KB (ATmega328P).
#ifndef INSTINCT_CHECK_SLOTS
#if defined(__AVR__)
#include <avr/io.h>
#if RAMEND >= 0x1000
#define INSTINCT_CHECK_SLOTS 256
#else
#define INSTINCT_CHECK_SLOTS 64
#endif
#else
#define INSTINCT_CHECK_SLOTS 4096
#endif
#endif

namespace instinct {

// Why a command or an add was refused. None means accepted.
enum class Refusal : uint8_t {
  None,
  UnknownCommand,
  MissingField,
  ExtraField,
  NotANumber,
  OutOfRange,
  DuplicateId,
  NoRoom,
  NotFound,
  ReadOnly,
};

template <class Id>
struct PlannerConfig {
  // Memory for the plan and its runtime state. `R I` needs
  // Planner::bytesFor(counts) of it; with `reserve` set, R I asks it for that
  // many bytes instead (return null to refuse; the old memory may be reused
  // once a new block is returned, because R I clears the plan).
  uint8_t* buffer = nullptr;
  size_t bufferSize = 0;
  uint8_t* (*reserve)(void* context, size_t bytes) = nullptr;
  void* context = nullptr;
  // Optional ID directory, IdTraits<Id>::kMax + 1 entries each, zeroed: makes
  // lookups by ID constant-time (hosts with large plans). Without it, lookups
  // scan the plan, which is fine for robot-sized plans.
  uint8_t* idKind = nullptr;  // kind + 1 of the element with that ID, 0 = none
  Id* idIndex = nullptr;
  Env env;
  ProblemSink problems;
};

// The IDs in use, for the duplicate check of every `A` command: a bitmap
// with 8-bit IDs (32 bytes); with 16-bit IDs the plan is searched, but only
// when the ID may be in use: not above every ID in use (`highest`, as plan
// files mostly number their elements upwards) and its low byte's bit set
// in a bitmap of the low bytes in use (exact for IDs below 256). The 8-bit
// bitmap also bounds the IDs in use, for the size of the check's lookup table.
template <class Id>
struct IdsInUse {
  static constexpr bool kKept = false;
  uint8_t bits[32] = {};
  Id highest = 0;
  bool has(Id) const { return false; }
  bool mayHave(Id id) const {
    const uint8_t low = static_cast<uint8_t>(id);
    return id <= highest && (bits[byteOfBit(low)] & bitOf(low));
  }
  void add(Id id) {
    const uint8_t low = static_cast<uint8_t>(id);
    bits[byteOfBit(low)] = static_cast<uint8_t>(bits[byteOfBit(low)] | bitOf(low));
    if (id > highest) highest = id;
  }
  void clear() {
    for (uint8_t& b : bits) b = 0;
    highest = 0;
  }
  uint16_t bound() const { return 0; }
};
template <>
struct IdsInUse<uint8_t> {
  static constexpr bool kKept = true;
  uint8_t bits[32] = {};
  __attribute__((always_inline)) static uint8_t maskOf(uint8_t id) { return bitOf(id); }
  __attribute__((always_inline)) static uint8_t byteOf(uint8_t id) { return byteOfBit(id); }
  __attribute__((always_inline)) bool has(uint8_t id) const { return bits[byteOf(id)] & maskOf(id); }
  bool mayHave(uint8_t) const { return true; }
  void add(uint8_t id) { bits[byteOf(id)] = static_cast<uint8_t>(bits[byteOf(id)] | maskOf(id)); }
  void clear() {
    for (uint8_t& b : bits) b = 0;
  }
  // Every ID in use is below this: 8 past the last bitmap byte with a bit.
  uint16_t bound() const {
    uint8_t j = 32;
    while (j && !bits[j - 1]) --j;
    return static_cast<uint16_t>(j * 8u);
  }
};

namespace detail {

// The check's 16-bit ID table (Planner::Lookup): `size` slots, each 0 or
// element number + 1, an element from the slot of its ID's hash on, then
// the hash's mask (2^k - 1, the least at least size - 1). Free functions,
// so that only a planner with 16-bit IDs holds their code.
__attribute__((always_inline)) inline uint16_t slotOf(const uint16_t* slots, uint16_t size, uint16_t id) {
  const uint16_t s = static_cast<uint16_t>((id ^ (id >> 8)) & slots[size]);  // mask + 1 < 2 * size
  return s >= size ? static_cast<uint16_t>(s - size) : s;
}
// The ID of element number g, across the kinds in kind order.
template <class Id>
inline Id idOfElement(const PlanView<Id, RamMem>& v, uint16_t g) {
  uint8_t k = 0;
  while (g >= v.count.n[k]) g = static_cast<uint16_t>(g - v.count.n[k++]);
  return v.idOf(static_cast<Kind>(k), static_cast<Id>(g));
}
// Calls f(id, g) for every element of the plan, g its number across the
// kinds in kind order (Actions, Patterns, Competences, CEs, APEs, Drives):
// a byte with 8-bit IDs (at most 255 elements).
template <class Id, class F>
__attribute__((always_inline)) inline void forEachElementId(const PlanView<Id, RamMem>& v, F f) {
  using G = typename Pick<sizeof(Id) == 1, uint8_t, uint16_t>::type;
  G g = 0;
  for (uint8_t k = 0; k < kKinds; ++k) {
    const uint8_t* p = v.base[k];
    const uint8_t stride = RecordSize<Id>::at(static_cast<Kind>(k));
    for (Id i = 0; i < v.count.n[k]; ++i, p += stride) f(readId<Id, RamMem>(p), g++);
  }
}
// IDs are unique (Planner::addRecord), so each element takes the first free
// slot from its ID's on.
template <class Id>
inline void fillSlots(const PlanView<Id, RamMem>& v, uint16_t* slots, uint16_t size) {
  for (uint16_t i = 0; i < size; ++i) slots[i] = 0;
  uint16_t mask = 0;
  while (mask < size - 1u) mask = static_cast<uint16_t>(mask * 2 + 1);
  slots[size] = mask;
  forEachElementId(v, [&](Id id, uint16_t g) __attribute__((always_inline)) {
    uint16_t s = slotOf(slots, size, id);
    while (slots[s]) s = s + 1u == size ? 0 : static_cast<uint16_t>(s + 1);
    slots[s] = static_cast<uint16_t>(g + 1);
  });
}
// Element number + 1 of the element with ID id, 0 for none (a free slot
// ends the search: one is always left).
template <class Id>
inline uint16_t findSlot(const PlanView<Id, RamMem>& v, const uint16_t* slots, uint16_t size, Id id) {
  uint16_t s = slotOf(slots, size, id), e;
  while ((e = slots[s]) != 0 && idOfElement(v, static_cast<uint16_t>(e - 1)) != id)
    s = s + 1u == size ? 0 : static_cast<uint16_t>(s + 1);
  return e;
}

}  // namespace detail

namespace detail {
// The kinds whose records hold a child reference, in the order the check
// takes them.
constexpr uint8_t kWithChild[3] INSTINCT_FLASH = {kindIndex(Kind::Drive), kindIndex(Kind::CompetenceElement),
                                                  kindIndex(Kind::ActionPatternElement)};
struct PlainLineAsm;  // loadLine's AVR assembly (commands.h): it adds a record as addAt does
}  // namespace detail

template <class Id>
class Planner {
  friend struct detail::PlainLineAsm;

 public:
  using IdType = Id;
  using Traits = IdTraits<Id>;
  using View = PlanView<Id, RamMem>;
  static constexpr Id kMax = Traits::kMax;

  constexpr explicit Planner(const PlannerConfig<Id>& config) : cfg_(config), engine_(config.env) {}
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // Bytes of buffer needed to reserve the given capacities. The buffer holds
  // the linked state (which, while a plan is being built, holds the CEs' and
  // APEs' parent IDs instead), then counters and monitor flags, then the
  // plan records.
  static size_t bytesFor(const Counts<Id>& cap) {
    return unionBytes(cap) + Runtime<Id>::persistentBytes(cap) + recordBytes(cap);
  }
  static size_t recordBytes(const Counts<Id>& cap) {
    size_t n = 0;
    for (uint8_t k = 0; k < kKinds; ++k) n += static_cast<size_t>(cap.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
    return n;
  }
  static size_t firstBytes(const Counts<Id>& cap) {
    return (static_cast<size_t>(cap[Kind::ActionPattern]) + cap[Kind::Competence]) * sizeof(Id);
  }
  static size_t scratchBytes(const Counts<Id>& cap) {
    return (static_cast<size_t>(cap[Kind::ActionPatternElement]) + cap[Kind::CompetenceElement]) * sizeof(Id);
  }
  // Node firsts, then the larger of the linked state and the parent IDs.
  static size_t unionBytes(const Counts<Id>& cap) {
    const size_t linked = Runtime<Id>::linkedBytes(cap), scratch = scratchBytes(cap);
    return firstBytes(cap) + alignUp(linked > scratch ? linked : scratch, sizeof(Id));
  }

  // R I: clear the plan and reserve room for cap elements of each kind.
  // Refused with NoRoom, the plan unchanged, when the memory is too small.
  // The buffer must be aligned for Id.
  Refusal reserve(const Counts<Id>& cap) {
    const size_t need = bytesFor(cap);
    uint8_t* buf = cfg_.buffer;
    size_t size = cfg_.bufferSize;
    if (cfg_.reserve) {
      buf = cfg_.reserve(cfg_.context, need);
      size = buf ? need : 0;
    }
    if (!buf || need > size) return Refusal::NoRoom;
    clear();
    cap_ = cap;
    const size_t u = unionBytes(cap);
    union_ = buf;
    engine_.plan_.first = buf;
    scratch_ = buf + u - scratchBytes(cap);
    engine_.rt_.carvePersistent(cap, buf + u);
    countersZero_ = true;
    buf += u + Runtime<Id>::persistentBytes(cap);
    for (uint8_t k = 0; k < kKinds; ++k) {
      engine_.plan_.base[k] = buf;
      buf += static_cast<size_t>(cap.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
    }
    return Refusal::None;
  }

  // R C: clear the plan and its room. Global monitor flags stay.
  void clear() {
#if INSTINCT_ID_DIRECTORY
    if (cfg_.idKind)
      for (uint8_t k = 0; k < kKinds; ++k)
        for (Id i = 0; i < engine_.plan_.count.n[k]; ++i) cfg_.idKind[engine_.plan_.idOf(static_cast<Kind>(k), i)] = 0;
#endif
    for (uint8_t k = 0; k < kKinds; ++k) engine_.plan_.count.n[k] = cap_.n[k] = 0;
    ids_.clear();
#if INSTINCT_MONITOR
    engine_.rt_.flaggedElements = 0;
#endif
    linked_ = false;
    changed_ = true;
  }

  // A D/C/A/P/E/L: add one element (fields in command order, already range
  // checked by parseCommand). Refused, the plan unchanged, when
  // the ID is taken or no room is left for that kind.
  Refusal add(const ElementFields& e) { return addFields(e.kind, e.f, e.n); }
  // add() from the fields of a parsed command: f[0..n) in command order.
  Refusal addFields(Kind kind, const uint16_t* f, uint8_t n) {
    uint8_t* const record = nextRecord(kind);
    if (!record) return Refusal::NoRoom;
    uint8_t* p = record;
    uint16_t parent = 0;
    const char* spec = fieldSpec(kind);
    for (uint8_t i = 0; i < n; ++i) {
      const char t = static_cast<char>(flashByte(spec + i));
      if (t == 'p') {
        parent = f[i];
        continue;
      }
      p[0] = static_cast<uint8_t>(f[i]);
      if (fieldWidth<Id>(t) == 2) p[1] = static_cast<uint8_t>(f[i] >> 8);
      p += fieldWidth<Id>(t);
    }
    return addRecord(kind, record, parent);
  }
  // Where the next element of a kind is written before addRecord() adds it:
  // the first free record, which no check, link or plan cycle reads, so
  // bytes written there change nothing until then. Null when the kind is full.
  // Inline, the record's address worked out here: PlanView::record's call
  // cost 48 cycles a line on AVR.
  __attribute__((always_inline)) uint8_t* nextRecord(Kind kind) {
    const uint8_t k = kindIndex(kind);
    const Id i = engine_.plan_.count.n[k];
    if (i >= cap_.n[k]) return nullptr;
    return const_cast<uint8_t*>(engine_.plan_.base[k]) + View::scaled(i, RecordSize<Id>::at(kind));
  }
  // Adds the element whose record bytes are at `record`, what nextRecord(kind)
  // gave (a CE's or APE's parent aside, given here). Refused, the plan
  // unchanged, when the ID is taken or no room is left for that kind (record
  // is then null).
  Refusal addRecord(Kind kind, const uint8_t* record, uint16_t parent) {
    if (!record) return Refusal::NoRoom;
    return addAt(kind, record, parent);
  }
  // addRecord with room, inline where a line is added at once (loadLine):
  // the call and its saved registers cost 45 cycles a line on AVR.
  __attribute__((always_inline)) Refusal addAt(Kind kind, const uint8_t* record, uint16_t parent) {
    const uint8_t k = kindIndex(kind);
    const Id index = engine_.plan_.count.n[k];
    const Id id = readId<Id, RamMem>(record);
    Kind ok = Kind::Action;
    Id oi = 0;
    if (IdsInUse<Id>::kKept ? ids_.has(id) : ids_.mayHave(id) && find(id, ok, oi)) return Refusal::DuplicateId;
    ids_.add(id);
    if (linked_) unlink();
    if (kind == Kind::CompetenceElement || kind == Kind::ActionPatternElement) writeId<Id>(parentSlot(kind, index), parent);
    // Its monitor flags and counters are 0 already: reserve() cleared them,
    // and records only ever move within [0, count).
    engine_.plan_.count.n[k] = static_cast<Id>(index + 1);
#if INSTINCT_ID_DIRECTORY
    if (cfg_.idKind) {
      cfg_.idKind[id] = static_cast<uint8_t>(k + 1);
      cfg_.idIndex[id] = index;
    }
#endif
    changed_ = true;
    return Refusal::None;
  }

  bool find(Id id, Kind& kind, Id& index) const {
#if INSTINCT_ID_DIRECTORY
    if (cfg_.idKind) {
      if (!cfg_.idKind[id]) return false;
      kind = static_cast<Kind>(cfg_.idKind[id] - 1);
      index = cfg_.idIndex[id];
      return true;
    }
#endif
    return findElement(engine_.plan_, id, kind, index);
  }

  void describe(Kind k, Id index, ElementFields& out) const {
    const bool hasParent = k == Kind::CompetenceElement || k == Kind::ActionPatternElement;
    describeElement(engine_.plan_, k, index, linked_, !linked_ && hasParent ? parentSlot(k, index) : nullptr, out);
  }
  Id highestId() const { return highestElementId(engine_.plan_); }
  const Counts<Id>& counts() const { return engine_.plan_.count; }
  const Counts<Id>& capacity() const { return cap_; }
  // Bytes the plan and its runtime state take for the elements it holds.
  size_t bytesUsed() const { return bytesFor(engine_.plan_.count); }
  uint16_t planId() const { return planId_; }
  void setPlanId(uint16_t id) { planId_ = id; }
  bool readOnly() const { return false; }

#if INSTINCT_COUNTERS
  ElementCounters counters(Kind k, Id index) const { return engine_.rt_.counter(k, index); }
#endif
#if INSTINCT_MONITOR
  void setMonitorFlags(Kind k, Id index, uint8_t flags) { engine_.rt_.setMonitorFlags(k, index, flags); }
  uint8_t monitorFlags(Kind k, Id index) const { return engine_.rt_.monitorFlagsOf(k, index); }
  void setGlobalMonitorFlags(uint8_t flags) { engine_.rt_.globalFlags = flags; }
  uint8_t globalMonitorFlags() const { return engine_.rt_.globalFlags; }
#endif
  void attachMonitor(const Monitor* m) { engine_.attachMonitor(m); }
  void setEnv(const Env& env) { engine_.env_ = env; }
  void setProblemSink(const ProblemSink& sink) { cfg_.problems = sink; }

  // Checks SPEC §12 and links the plan if anything changed since the last
  // check, reporting each problem to config.problems. True when well formed
  // (the runtime state is then reset to its initial values). With 8-bit IDs
  // it takes a byte of stack per ID up to the highest in use, rounded up to
  // 8, at most 256, while it runs (see Lookup); runPlan() and
  // processTimers() check first when the plan changed.
  bool check() {
    if (!changed_) return wellFormed_;
    return checkNow();
  }

  // 1 + the most patterns and competences on one path from a drive; 0 until
  // the plan has been checked well formed.
  Id nestingLevels() const { return wellFormed_ ? depth_ : 0; }
  bool linked() const { return linked_; }

  // State inspection, by kind-local index (see find()). Valid once check()
  // returned true.
  const View& view() const { return engine_.plan_; }
  const Runtime<Id>& runtime() const { return engine_.rt_; }
  Engine<Id, RamMem>& engine() { return engine_; }

  // One plan cycle (SPEC §4). ERROR without running anything when the plan
  // is not well formed. A callback must not run a plan cycle (Engine::runPlan).
  Status runPlan() { return ready() ? engine_.runPlan() : ERROR; }
  void processTimers(uint16_t t) {
    if (ready()) engine_.processTimers(t);
  }

 private:
  // The plan cycle's test: inline, so an unchanged plan costs one flag.
  bool ready() { return changed_ ? checkNow() : wellFormed_; }

  // The check's ID lookups. With 8-bit IDs a table on the stack, indexed by
  // ID, holds the element of each ID in use (below IdsInUse::bound(), at
  // most 256 bytes; R5 plans number their IDs from 1, so about a byte per
  // element): a lookup is a compare and a read, where ranking the ID in the
  // bitmap took 80 cycles on AVR, and a scan of the plan 400. With 16-bit
  // IDs and no ID directory, a hash table on the stack holds element
  // number + 1 of each element, from the slot of its ID's hash on (linear
  // probing, at most 4/5 full: 2.5 bytes an element): a lookup reads an
  // element's ID or two, where find() scans the plan, which made the check
  // quadratic. Its slots are bounded by kMaxSlots (INSTINCT_CHECK_SLOTS); a
  // larger plan is checked with find().
  struct Lookup {
    uint8_t* element = nullptr;  // 8-bit: kNoEntry where no element has the ID; 16-bit: the slots
    uint16_t size = 0;           // 8-bit: bytes; 16-bit: slots, 0 for none
  };
  static constexpr uint8_t kNoEntry = 0xFF;  // element numbers are 0..254
  static constexpr uint16_t kMaxSlots = INSTINCT_CHECK_SLOTS;
  // The element of an ID as its number across the kinds in kind order
  // (Actions, Patterns, Competences, CEs, APEs, Drives). For the first three
  // kinds that is the child handle, and a pattern's or competence's node
  // number is it minus the Actions. kNoElement when no element has the ID.
  // With 8-bit IDs, unique and 1..255, a plan has at most 255 elements, so
  // element numbers, handles and node numbers are bytes (kNoElement is
  // kNoEntry): half the registers on AVR.
  using Elem = typename Pick<sizeof(Id) == 1, uint8_t, Wide<Id>>::type;
  static constexpr Elem kNoElement = static_cast<Elem>(~static_cast<Elem>(0));
  Elem elementOf(const Lookup& l, Id id) const {
    if (IdsInUse<Id>::kKept) return id < l.size ? static_cast<Elem>(l.element[id]) : kNoElement;
    if (l.size) {
      const uint16_t e = detail::findSlot(engine_.plan_, reinterpret_cast<const uint16_t*>(l.element), l.size, id);
      return e ? static_cast<Elem>(e - 1) : kNoElement;
    }
    Kind k = Kind::Action;
    Id i = 0;
    if (!find(id, k, i)) return kNoElement;
    Elem g = i;
    for (uint8_t j = 0; j < kindIndex(k); ++j) g = static_cast<Elem>(g + engine_.plan_.count.n[j]);
    return g;
  }
  void fillLookup(Lookup& l) const {
    fillBytes(l.element, l.size, kNoEntry);
    detail::forEachElementId(engine_.plan_, [&](Id id, uint8_t g) __attribute__((always_inline)) { l.element[id] = g; });
  }
  __attribute__((noinline)) bool checkNow() {
    changed_ = false;
    wellFormed_ = false;
    if (linked_) unlink();
    Lookup l;
    if (IdsInUse<Id>::kKept) {
      // With 8-bit IDs at most 255 elements: IDs are unique and 1..255.
      l.size = ids_.bound();
      l.element = static_cast<uint8_t*>(__builtin_alloca(l.size));
      fillLookup(l);
    } else if (!(INSTINCT_ID_DIRECTORY && cfg_.idKind)) {  // else, or with no room for the table, elementOf() uses find()
      const size_t n = Runtime<Id>::total(engine_.plan_.count);
      const size_t slots = n + n / 4 + 1;  // at most 4/5 full
      if (slots <= kMaxSlots) {
        l.size = static_cast<uint16_t>(slots);
        l.element = static_cast<uint8_t*>(__builtin_alloca((slots + 1) * sizeof(uint16_t)));
        detail::fillSlots(engine_.plan_, reinterpret_cast<uint16_t*>(l.element), l.size);
      }
    }
    if (!linkReferences(l, ByWidth<IdsInUse<Id>::kKept>())) return false;
    // The lookup's memory, which it is done with, for group's order: an
    // ID-wide entry per element of a kind (8-bit: a byte per ID in use;
    // 16-bit: 2 bytes a slot, 5 slots to 4 elements).
    uint8_t* order = l.element;
    if (!l.size) {
      const Id most = engine_.plan_.n(Kind::ActionPatternElement) > engine_.plan_.n(Kind::CompetenceElement)
                          ? engine_.plan_.n(Kind::ActionPatternElement)
                          : engine_.plan_.n(Kind::CompetenceElement);
      order = static_cast<uint8_t*>(__builtin_alloca(static_cast<size_t>(most) * sizeof(Id) + 1));
    }
    group(Kind::ActionPatternElement, order);
    group(Kind::CompetenceElement, order);
    linked_ = true;
    engine_.rt_.carveLinked(engine_.plan_.count, union_ + firstBytes(cap_));
    depth_ = peelPlan(engine_.plan_, engine_.rt_, cfg_.problems);
    if (!depth_) {
      unlink();
      return false;
    }
    // A plan cycle runs only on a plan reset here, so until the first reset
    // after R I the counters are as R I cleared them.
    engine_.rt_.reset(engine_.plan_, countersZero_);
    countersZero_ = false;
    wellFormed_ = true;
    return true;
  }

  PlannerConfig<Id> cfg_;
  Engine<Id, RamMem> engine_;  // holds the plan view and the runtime
  Counts<Id> cap_ = {};
  IdsInUse<Id> ids_;
  uint8_t* union_ = nullptr;
  uint8_t* scratch_ = nullptr;  // build form: parent IDs of APEs, then of CEs
  uint16_t planId_ = 0;
  Id depth_ = 0;
  bool linked_ = false;
  bool changed_ = true;
  bool wellFormed_ = false;
  bool countersZero_ = false;  // no plan cycle since R I cleared the counters

  uint8_t* rec(Kind k, Id i) { return const_cast<uint8_t*>(engine_.plan_.record(k, i)); }
  uint8_t* parentSlot(Kind k, Id i) const {
    const size_t at = k == Kind::ActionPatternElement ? i : static_cast<size_t>(cap_[Kind::ActionPatternElement]) + i;
    return scratch_ + at * sizeof(Id);
  }
  uint8_t* firstSlot(Wide<Id> node) { return union_ + node * sizeof(Id); }

  // The references checked (SPEC §12) and turned into handles. With 8-bit
  // IDs in one pass (link); at a problem it puts back what it turned, and
  // resolve() reports every problem. With 16-bit IDs, where flash is
  // short, resolve() checks them and convert() turns them after. By a tag,
  // so that a planner holds the code of its own way only.
  template <bool B>
  struct ByWidth {};
  bool linkReferences(const Lookup& l, ByWidth<true>) {
    if (link(l)) return true;
    resolve(l);
    return false;
  }
  bool linkReferences(const Lookup& l, ByWidth<false>) {
    if (!resolve(l)) return false;
    convert(l);
    return true;
  }

  // SPEC §12 references: reports each problem and counts every node's
  // children (in the node firsts); convert() then turns them into handles
  // (16-bit IDs). With 8-bit IDs it runs on a plan link() found a problem in.
  bool resolve(const Lookup& lookup) {
    const Lookup l = lookup;  // a copy -Os keeps in registers, not read through the reference per lookup
    bool ok = true;
    auto problem = [&](ProblemCode c, Kind k, Id i, uint8_t field, uint16_t ref) {
      cfg_.problems(Problem{c, k, engine_.plan_.idOf(k, i), field, ref});
      ok = false;
    };
    const Elem nodes = static_cast<Elem>(engine_.plan_.nodes());
    if (engine_.plan_.n(Kind::Drive) == 0) {
      cfg_.problems(Problem{ProblemCode::NoDrive, Kind::Drive, 0, 0, 0});
      ok = false;
    }
    for (Elem j = 0; j < nodes; ++j) writeId<Id>(firstSlot(j), 0);
    const Elem nA = engine_.plan_.n(Kind::Action);
    const Elem handles = static_cast<Elem>(nA + nodes);  // Actions, Patterns, Competences
    for (uint8_t w = 0; w < 3; ++w) {
      const Kind k = static_cast<Kind>(flashByte(detail::kWithChild + w));
      // None of the kind: its base may be null, and null + 1 is undefined.
      if (engine_.plan_.n(k) == 0) continue;
      const bool isDrive = k == Kind::Drive;
      const uint8_t stride = RecordSize<Id>::at(k);
      uint8_t* childAt = rec(k, 0) + sizeof(Id);
      uint8_t* const parentAt = isDrive ? nullptr : parentSlot(k, 0);
      // A CE's parent is a Competence, an APE's a Pattern.
      const Elem parentsFrom = static_cast<Elem>(k == Kind::CompetenceElement ? nA + engine_.plan_.n(Kind::ActionPattern) : nA);
      const Elem parentsTo = k == Kind::CompetenceElement ? handles : static_cast<Elem>(nA + engine_.plan_.n(Kind::ActionPattern));
      // The count and the firsts held here: the problem sink's call might
      // change them, as far as the compiler knows, so it read them again
      // for every element (AVR).
      const Id n = engine_.plan_.n(k);
      uint8_t* const firsts = union_;
      for (Id i = 0; i < n; ++i, childAt += stride) {
        const Id child = readId<Id, RamMem>(childAt);
        const Elem g = elementOf(l, child);
        if (g >= handles)
          problem(g == kNoElement ? ProblemCode::MissingChild : ProblemCode::WrongChildKind, k, i, isDrive ? 2 : 3, child);
        if (isDrive) continue;
        // By index from a base that does not change: a pointer advanced
        // here was kept on the stack across the problem sink's call (AVR).
        const Id parent = readId<Id, RamMem>(parentAt + static_cast<size_t>(i) * sizeof(Id));
        const Elem pg = elementOf(l, parent);
        if (pg < parentsFrom || pg >= parentsTo) {
          problem(pg == kNoElement ? ProblemCode::MissingParent : ProblemCode::WrongParentKind, k, i, 2, parent);
          continue;
        }
        uint8_t* const f = firsts + static_cast<Elem>(pg - nA) * sizeof(Id);
        writeId<Id>(f, static_cast<uint16_t>(readId<Id, RamMem>(f) + 1));
      }
    }
    // Empty competences, then empty patterns.
    for (Wide<Id> m = engine_.plan_.n(Kind::ActionPattern); m < nodes + engine_.plan_.n(Kind::ActionPattern); ++m) {
      const Wide<Id> j = static_cast<Wide<Id>>(m < nodes ? m : m - nodes);
      if (!readId<Id, RamMem>(firstSlot(j))) {
        const bool pattern = engine_.plan_.nodeIsPattern(j);
        problem(pattern ? ProblemCode::EmptyPattern : ProblemCode::EmptyCompetence,
                pattern ? Kind::ActionPattern : Kind::Competence,
                static_cast<Id>(pattern ? j : j - engine_.plan_.n(Kind::ActionPattern)), 0, 0);
      }
    }
    return ok;
  }

  // resolve()'s checks and the node firsts' child counts without a report,
  // as each child becomes its handle and each parent its node number: a
  // loop with no call, whose values stay in registers on AVR, where
  // resolve's loop, around the problem sink's call, kept them on the stack
  // (R5 Plan6: resolve and a pass to convert after it 7.8k -> 2.7k cycles).
  // False at the first problem, every reference as it was (toIds).
  bool link(const Lookup& lookup) {
    const Lookup l = lookup;
    const Elem nodes = static_cast<Elem>(engine_.plan_.nodes());
    if (engine_.plan_.n(Kind::Drive) == 0) return false;
    uint8_t* const firsts = union_;
    for (Elem j = 0; j < nodes; ++j) writeId<Id>(firsts + j * sizeof(Id), 0);
    const Elem nA = engine_.plan_.n(Kind::Action);
    const Elem handles = static_cast<Elem>(nA + nodes);
    uint8_t w = 0;
    Id i = 0;
    for (; w < 3; ++w) {
      const Kind k = static_cast<Kind>(flashByte(detail::kWithChild + w));
      const Id n = engine_.plan_.n(k);
      if (n == 0) continue;  // its base may be null
      const bool isDrive = k == Kind::Drive;
      const uint8_t stride = RecordSize<Id>::at(k);
      uint8_t* childAt = rec(k, 0) + sizeof(Id);
      uint8_t* parentAt = isDrive ? nullptr : parentSlot(k, 0);
      const Elem parentsFrom = static_cast<Elem>(k == Kind::CompetenceElement ? nA + engine_.plan_.n(Kind::ActionPattern) : nA);
      const Elem parentsTo = k == Kind::CompetenceElement ? handles : static_cast<Elem>(nA + engine_.plan_.n(Kind::ActionPattern));
      for (i = 0; i < n; ++i, childAt += stride) {
        const Elem g = elementOf(l, readId<Id, RamMem>(childAt));
        if (g >= handles) goto problem;
        if (!isDrive) {
          const Elem pg = elementOf(l, readId<Id, RamMem>(parentAt));
          if (pg < parentsFrom || pg >= parentsTo) goto problem;
          const Elem node = static_cast<Elem>(pg - nA);
          writeId<Id>(parentAt, node);
          parentAt += sizeof(Id);
          uint8_t* const f = firsts + node * sizeof(Id);
          writeId<Id>(f, static_cast<uint16_t>(readId<Id, RamMem>(f) + 1));
        }
        writeId<Id>(childAt, g);
      }
    }
    for (Elem j = 0; j < nodes; ++j)
      if (!readId<Id, RamMem>(firsts + j * sizeof(Id))) goto problem;  // an empty pattern or competence
    return true;
  problem:
    toIds(w, i, true);
    return false;
  }
  // 16-bit IDs, on a plan resolve() passed: each child becomes its handle,
  // each parent its node number. A pass of its own, with none of the checks: half the
  // cycles of resolve's loop on AVR, where one loop did both.
  void convert(const Lookup& lookup) {
    const Lookup l = lookup;
    // Every reference resolved, so with 8-bit IDs each is below the table's
    // size: read without elementOf's bound test (R5 Plan6 on AVR: -3
    // cycles a reference).
    auto found = [&](Id id) __attribute__((always_inline)) {
      return IdsInUse<Id>::kKept ? static_cast<Elem>(l.element[id]) : elementOf(l, id);
    };
    const Elem nA = engine_.plan_.n(Kind::Action);
    for (uint8_t w = 0; w < 3; ++w) {
      const Kind k = static_cast<Kind>(flashByte(detail::kWithChild + w));
      const Id n = engine_.plan_.n(k);
      if (n == 0) continue;  // its base may be null
      const uint8_t stride = RecordSize<Id>::at(k);
      uint8_t* childAt = rec(k, 0) + sizeof(Id);
      for (Id i = 0; i < n; ++i, childAt += stride)
        writeId<Id>(childAt, static_cast<uint16_t>(found(readId<Id, RamMem>(childAt))));
      if (k == Kind::Drive) continue;
      uint8_t* parentAt = parentSlot(k, 0);
      for (Id i = 0; i < n; ++i, parentAt += sizeof(Id))
        writeId<Id>(parentAt, static_cast<uint16_t>(found(readId<Id, RamMem>(parentAt)) - nA));
    }
  }

  // Groups CE (APE) records under their parent node, plan order kept, by a
  // counting sort (the firsts hold each node's child count from the check
  // pass), then sorts each run by priority descending (order ascending),
  // stably. Monitor flags move with their records. Linear in the plan, as
  // Dia-exported plans list children in any order, but for the runs' sort.
  // The order is found first, in `order` (an ID-wide entry per element: the
  // element that goes to each place, sorted there with the keys in the
  // parent slots), and then the records swapped along the cycles of the
  // order, each once: where they were swapped into their runs and then
  // sorted there by swaps: 18.3k -> 14.0k cycles on AVR (R5 Plan6).
  void group(Kind k, uint8_t* order) {
    const Id n = engine_.plan_.n(k);
    const bool ces = k == Kind::CompetenceElement;
    const Wide<Id> from = ces ? engine_.plan_.n(Kind::ActionPattern) : 0;
    const Wide<Id> to = ces ? engine_.plan_.nodes() : engine_.plan_.n(Kind::ActionPattern);
    uint8_t* const slots = parentSlot(k, 0);  // ID-wide, one per element
    auto slot = [&](Id e) { return slots + static_cast<size_t>(e) * sizeof(Id); };
    auto at = [&](Id d) { return order + static_cast<size_t>(d) * sizeof(Id); };
    // The node firsts, held here: read through the member, they were
    // loaded again after every store (AVR).
    uint8_t* const firsts = union_;
    auto firstSlot = [&](Wide<Id> j) { return firsts + j * sizeof(Id); };
    // Firsts from the counts; then each element's place in its run, in plan
    // order, the firsts, advanced past each run, shifted back.
    Id first = 0;
    for (Wide<Id> j = from; j < to; ++j) {
      const Id count = readId<Id, RamMem>(firstSlot(j));
      writeId<Id>(firstSlot(j), first);
      first = static_cast<Id>(first + count);
    }
    for (Id e = 0; e < n; ++e) {
      uint8_t* f = firstSlot(readId<Id, RamMem>(slot(e)));
      const Id d = readId<Id, RamMem>(f);
      writeId<Id>(f, static_cast<Id>(d + 1));
      writeId<Id>(at(d), e);
    }
    for (Wide<Id> j = to; j-- > from + 1;) writeId<Id>(firstSlot(j), readId<Id, RamMem>(firstSlot(j - 1)));
    if (to > from) writeId<Id>(firstSlot(from), 0);
    // Each element's key in its parent slot, which the linked plan holds
    // other state in: an APE's order, a CE's priority complemented, so both
    // sort ascending, by one test in the inner loop (no kind test there).
    const Mover move(*this, k);
    const uint8_t* r = move.record(0) + 2 * sizeof(Id);
    const Id flip = ces ? static_cast<Id>(~Id(0)) : Id(0);
    for (Id e = 0; e < n; ++e, r += move.size) writeId<Id>(slot(e), static_cast<Id>(readId<Id, RamMem>(r) ^ flip));
    // Within each run: by key, stably (insertion), walked by pointer: each
    // place's address is not worked out again from its index.
    for (Wide<Id> j = from; j < to; ++j) {
      uint8_t* const runFirst = at(readId<Id, RamMem>(firstSlot(j)));
      uint8_t* const end = at(j + 1 < to ? readId<Id, RamMem>(firstSlot(j + 1)) : n);
      for (uint8_t* i = runFirst + sizeof(Id); i < end; i += sizeof(Id)) {
        const Id e = readId<Id, RamMem>(i), ke = readId<Id, RamMem>(slot(e));
        // The hole e leaves moves down; tested at the loop's end, as i is
        // past the run's first place.
        uint8_t* h = i;
        do {
          const Id b = readId<Id, RamMem>(h - sizeof(Id));
          if (ke >= readId<Id, RamMem>(slot(b))) break;
          writeId<Id>(h, b);
          h -= sizeof(Id);
        } while (h > runFirst);
        writeId<Id>(h, e);
      }
    }
    // Each record to its place: along each cycle of the order, place d
    // takes the record at order[d] by a swap, which leaves the one it held
    // where the next swap takes it from. Swaps, not a record held aside:
    // no stack for it.
    // The record at place j is found once, as the one the swap before took
    // from (AVR, R5 Plan6: with the firsts held, group 14.0k -> 13.5k cycles).
#if defined(__AVR__) && INSTINCT_AVR_ASM
    if (sizeof(Id) == 1 && !move.movesFlags()) {
      placeByCycles(order, static_cast<uint8_t>(n), move.records, move.size);
    } else
#endif
    for (Id d = 0; d < n; ++d) {
      Id from = readId<Id, RamMem>(at(d));
      writeId<Id>(at(d), d);
      if (from == d) continue;
      uint8_t* x = move.record(d);
      for (Id j = d;;) {
        uint8_t* const y = move.record(from);
        move.swap(x, y, j, from);
        x = y;
        j = from;
        from = readId<Id, RamMem>(at(j));
        writeId<Id>(at(j), j);
        if (from == d) break;
      }
    }
#if INSTINCT_ID_DIRECTORY
    if (cfg_.idIndex)
      for (Id i = 0; i < n; ++i) cfg_.idIndex[engine_.plan_.idOf(k, i)] = i;
#endif
  }
#if defined(__AVR__) && INSTINCT_AVR_ASM
  // group()'s walk along the order's cycles, for 8-bit IDs and no monitor
  // flags to move with the records, by hand: the C++ above is the
  // reference. There, the records' base and size were read from the
  // stack on every swap (R5 Plan6: group -0.7k cycles).
  static void placeByCycles(uint8_t* order, uint8_t n, uint8_t* records, uint8_t size) {
    uint8_t d, from, left, a, b;
    uint8_t* x;
    uint8_t* z;
    __asm__ volatile(
        "clr %[d]\n"
        "1:\tcp %[d], %[n]\n\t"
        "brsh 9f\n\t"
        "movw %A[z], %A[ord]\n\t"  // from = order[d]; order[d] = d
        "add %A[z], %[d]\n\t"
        "adc %B[z], __zero_reg__\n\t"
        "ld %[from], Z\n\t"
        "st Z, %[d]\n\t"
        "cp %[from], %[d]\n\t"
        "breq 8f\n\t"
        "mul %[d], %[sz]\n\t"  // X: place d's record
        "movw %A[x], r0\n\t"
        "clr __zero_reg__\n\t"
        "add %A[x], %A[rec]\n\t"
        "adc %B[x], %B[rec]\n"
        "2:\tmul %[from], %[sz]\n\t"  // Z: the record place j takes
        "movw %A[z], r0\n\t"
        "clr __zero_reg__\n\t"
        "add %A[z], %A[rec]\n\t"
        "adc %B[z], %B[rec]\n\t"
        "mov %[left], %[sz]\n"
        "3:\tld %[a], X\n\t"
        "ld %[b], Z\n\t"
        "st X+, %[b]\n\t"
        "st Z+, %[a]\n\t"
        "dec %[left]\n\t"
        "brne 3b\n\t"
        "movw %A[x], %A[z]\n\t"  // X: the record taken from, now place j's
        "sub %A[x], %[sz]\n\t"
        "sbc %B[x], __zero_reg__\n\t"
        "movw %A[z], %A[ord]\n\t"  // j = from; from = order[j]; order[j] = j
        "add %A[z], %[from]\n\t"
        "adc %B[z], __zero_reg__\n\t"
        "mov %[a], %[from]\n\t"
        "ld %[from], Z\n\t"
        "st Z, %[a]\n\t"
        "cp %[from], %[d]\n\t"
        "brne 2b\n"
        "8:\tinc %[d]\n\t"
        "rjmp 1b\n"
        "9:\n"
        : [d] "=&r"(d), [from] "=&r"(from), [left] "=&r"(left), [a] "=&r"(a), [b] "=&r"(b), [x] "=&x"(x),
          [z] "=&z"(z)
        : [ord] "r"(order), [rec] "r"(records), [n] "r"(n), [sz] "r"(size)
        : "r0", "memory");
  }
#endif
  // Swaps two records of one kind and their monitor flags; the kind's
  // addresses and sizes are looked up once.
  struct Mover {
    uint8_t* records;
    uint8_t size;
#if INSTINCT_MONITOR
    Runtime<Id>* rt;  // null when no element has flags
    typename Runtime<Id>::G flagsBase;
#endif
    Mover(Planner& p, Kind k) : records(p.rec(k, 0)), size(RecordSize<Id>::at(k)) {
#if INSTINCT_MONITOR
      rt = p.engine_.rt_.flaggedElements ? &p.engine_.rt_ : nullptr;
      flagsBase = static_cast<typename Runtime<Id>::G>(p.engine_.rt_.base[kindIndex(k)]);
#endif
    }
    uint8_t* record(Id i) const { return records + View::scaled(i, size); }
    bool movesFlags() const {
#if INSTINCT_MONITOR
      return rt != nullptr;
#else
      return false;
#endif
    }
    // Records a and b, at x and y. Inline and apart from the flags: the
    // byte swap alone needs no saved registers, where one body for both
    // cost 60 cycles a swap on AVR.
    __attribute__((always_inline)) void swap(uint8_t* x, uint8_t* y, Id a, Id b) const {
      uint8_t n = size;
      do {
        const uint8_t t = *x;
        *x++ = *y;
        *y++ = t;
      } while (--n);
#if INSTINCT_MONITOR
      if (rt) swapFlags(a, b);
#else
      (void)a, (void)b;
#endif
    }
#if INSTINCT_MONITOR
    __attribute__((noinline)) void swapFlags(Id a, Id b) const {
      const auto ga = static_cast<typename Runtime<Id>::G>(flagsBase + a);
      const auto gb = static_cast<typename Runtime<Id>::G>(flagsBase + b);
      const uint8_t fa = rt->flagsAt(ga);
      rt->setFlagsAt(ga, rt->flagsAt(gb));
      rt->setFlagsAt(gb, fa);
    }
#endif
  };

  // Linked form -> build form.
  void unlink() {
    toIds(3, 0, false);
    for (Wide<Id> j = 0; j < engine_.plan_.nodes(); ++j) {
      const Kind k = engine_.plan_.childKindOfNode(j);
      for (Id e = engine_.plan_.nodeFirst(j); e < engine_.plan_.nodeEnd(j); ++e) writeId<Id>(parentSlot(k, e), engine_.plan_.nodeId(j));
    }
    linked_ = false;
  }
  // Child handles back to IDs, for unlink() and a link() that failed: those
  // of the kinds before kWithChild[w] and of the first upTo elements of
  // that kind; with `parents` (link), the parents' node numbers too.
  __attribute__((noinline)) void toIds(uint8_t w, Id upTo, bool parents) {
    for (uint8_t x = 0; x <= w && x < 3; ++x) {
      const Kind k = static_cast<Kind>(flashByte(detail::kWithChild + x));
      const Id n = x < w ? engine_.plan_.n(k) : upTo;
      for (Id i = 0; i < n; ++i) {
        const Id h = engine_.plan_.childOf(k, i);
        writeId<Id>(rec(k, i) + sizeof(Id), engine_.plan_.idOf(engine_.plan_.childKind(h), engine_.plan_.childIndex(h)));
        if (parents && k != Kind::Drive) {
          uint8_t* const p = parentSlot(k, i);
          writeId<Id>(p, engine_.plan_.nodeId(readId<Id, RamMem>(p)));
        }
      }
    }
  }
};

}  // namespace instinct
