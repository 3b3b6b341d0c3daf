// The immutable plan: one fixed-size record per element, one array per kind,
// and a read-only view over them that reads through a Mem policy.
//
// Records hold what the plan says about an element except its parent: CEs
// and APEs are kept grouped under their parent, so the parent is where the
// record sits, not a field. The linked form (what the engine runs, and what a
// binary image holds):
// - "nodes" are the patterns then the competences: node j is pattern j for
//   j < nAP, competence j - nAP after that. `first[j]` is the index of node
//   j's first child element (APE or CE); its children are one contiguous run
//   up to the next node's first (or the end of the array).
// - CE runs are sorted by priority (highest first), APE runs by order (lowest
//   first), plan order on ties: the order the SPEC searches them.
// - `child` holds a child handle: an index into [Actions | Patterns |
//   Competences], so handle h is node h - nA when it is not an action.
// While a plan is being added to (build form), `child` holds the child's ID
// and the planner keeps each CE's and APE's parent ID aside (planner.h).
#pragma once
#include "port.h"
#include "types.h"

namespace instinct {

template <class Id>
struct DriveRec {
  FId<Id> id, child, priority;
  F16 interval;
  FId<Id> senseID;
  F8 comparator;
  F16 senseValue, hysteresis, flexHysteresis;  // signed
  FId<Id> rampIncrement, urgencyMultiplier, rampInterval;
};

template <class Id>
struct CompetenceRec {
  FId<Id> id;
  F8 useOR;
};

template <class Id>
struct CERec {
  FId<Id> id, child, priority, retryLimit, senseID;
  F8 comparator;
  F16 senseValue;  // signed
  FId<Id> hysteresis, flexHysteresis;
};

template <class Id>
struct PatternRec {
  FId<Id> id;
};

template <class Id>
struct APERec {
  FId<Id> id, child, order;
};

template <class Id>
struct ActionRec {
  FId<Id> id, actionID;
  F16 actionValue;  // signed
};

// Record size per kind, indexed by Kind. Every record starts with the
// element's ID; Drive, CE and APE records continue with `child`.
template <class Id>
struct RecordSize {
  // By table when k is not a constant (the loader's loops).
  static uint8_t at(Kind k) {
    static const uint8_t kBytes[kKinds] INSTINCT_FLASH = {of(Kind::Action), of(Kind::ActionPattern),
                                                          of(Kind::Competence), of(Kind::CompetenceElement),
                                                          of(Kind::ActionPatternElement), of(Kind::Drive)};
    return flashByte(kBytes + kindIndex(k));
  }
  static constexpr uint8_t of(Kind k) {
    return k == Kind::Action                 ? sizeof(ActionRec<Id>)
           : k == Kind::ActionPattern        ? sizeof(PatternRec<Id>)
           : k == Kind::Competence           ? sizeof(CompetenceRec<Id>)
           : k == Kind::CompetenceElement    ? sizeof(CERec<Id>)
           : k == Kind::ActionPatternElement ? sizeof(APERec<Id>)
                                             : sizeof(DriveRec<Id>);
  }
};

static_assert(sizeof(DriveRec<uint8_t>) == 16, "drive record, 8-bit IDs");
static_assert(sizeof(DriveRec<uint16_t>) == 23, "drive record, 16-bit IDs");
static_assert(sizeof(CERec<uint8_t>) == 10, "CE record, 8-bit IDs");
static_assert(sizeof(CERec<uint16_t>) == 17, "CE record, 16-bit IDs");
static_assert(sizeof(CompetenceRec<uint8_t>) == 2, "competence record");
static_assert(sizeof(PatternRec<uint8_t>) == 1, "pattern record");
static_assert(sizeof(APERec<uint8_t>) == 3, "APE record");
static_assert(sizeof(ActionRec<uint8_t>) == 4, "action record");

// Counts over several kinds (nodes, handles, global element numbers): 16 bits
// hold 6 x 255 elements, 16-bit IDs need 32. Keeps AVR code 16-bit.
template <class Id>
using Wide = typename Pick<sizeof(Id) == 1, uint16_t, uint32_t>::type;

// Reads an ID-wide little-endian value.
template <class Id, class Mem>
inline Id readId(const uint8_t* p) {
  return static_cast<Id>(sizeof(Id) == 1 ? Mem::u8(p) : Mem::u16(p));
}
template <class Id>
inline void writeId(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  if (sizeof(Id) == 2) p[1] = static_cast<uint8_t>(v >> 8);
}

// A read-only view of a linked plan. `base` and `first` are addresses in the
// Mem policy's address space (RAM, flash or EEPROM).
template <class Id, class Mem = RamMem>
struct PlanView {
  using Traits = IdTraits<Id>;
  const uint8_t* base[kKinds] = {};
  const uint8_t* first = nullptr;  // ID-wide, one per node
  Counts<Id> count = {};

  Id n(Kind k) const { return count[k]; }
  // Byte offset of record i of the given size. The record accessors the plan
  // cycle uses are inline: a call costs more than the multiply and add.
  static size_t scaled(Id i, uint8_t size) {
    return sizeof(Id) == 1 ? mulU8(static_cast<uint8_t>(i), size) : static_cast<size_t>(i) * size;
  }
  __attribute__((always_inline)) const DriveRec<Id>* drive(Id i) const {
    return reinterpret_cast<const DriveRec<Id>*>(base[kindIndex(Kind::Drive)] + scaled(i, sizeof(DriveRec<Id>)));
  }
  __attribute__((always_inline)) const CERec<Id>* ce(Id i) const {
    return reinterpret_cast<const CERec<Id>*>(base[kindIndex(Kind::CompetenceElement)] + scaled(i, sizeof(CERec<Id>)));
  }
  const CompetenceRec<Id>* competence(Id i) const {
    return reinterpret_cast<const CompetenceRec<Id>*>(base[kindIndex(Kind::Competence)] + scaled(i, sizeof(CompetenceRec<Id>)));
  }
  const APERec<Id>* ape(Id i) const {
    return reinterpret_cast<const APERec<Id>*>(base[kindIndex(Kind::ActionPatternElement)] + scaled(i, sizeof(APERec<Id>)));
  }
  const ActionRec<Id>* action(Id i) const {
    return reinterpret_cast<const ActionRec<Id>*>(base[kindIndex(Kind::Action)] + scaled(i, sizeof(ActionRec<Id>)));
  }
  const uint8_t* record(Kind k, Id i) const {
    return base[kindIndex(k)] + scaled(i, RecordSize<Id>::at(k));
  }
  Id idOf(Kind k, Id i) const { return readId<Id, Mem>(record(k, i)); }
  // The child handle of a Drive, CE or APE record.
  Id childOf(Kind k, Id i) const { return readId<Id, Mem>(record(k, i) + sizeof(Id)); }

  // Nodes: patterns, then competences.
  Wide<Id> nodes() const { return static_cast<Wide<Id>>(n(Kind::ActionPattern)) + n(Kind::Competence); }
  bool nodeIsPattern(Wide<Id> j) const { return j < n(Kind::ActionPattern); }
  Kind childKindOfNode(Wide<Id> j) const {
    return nodeIsPattern(j) ? Kind::ActionPatternElement : Kind::CompetenceElement;
  }
  Id nodeFirst(Wide<Id> j) const { return readId<Id, Mem>(first + j * sizeof(Id)); }
  // One past node j's last child element.
  Id nodeEnd(Wide<Id> j) const {
    const Wide<Id> next = j + 1;
    if (next == n(Kind::ActionPattern)) return n(Kind::ActionPatternElement);
    if (next == nodes()) return n(Kind::CompetenceElement);
    return nodeFirst(next);
  }
  Id nodeId(Wide<Id> j) const {
    return nodeIsPattern(j) ? idOf(Kind::ActionPattern, static_cast<Id>(j))
                            : idOf(Kind::Competence, static_cast<Id>(j - n(Kind::ActionPattern)));
  }

  // Children of competence c are CEs [firstCE(c), endCE(c)); likewise patterns.
  Id firstCE(Id c) const { return nodeFirst(static_cast<Wide<Id>>(n(Kind::ActionPattern)) + c); }
  // The kind is known here, so one test instead of nodeEnd's two.
  Id endCE(Id c) const {
    return static_cast<Wide<Id>>(c + 1u) < n(Kind::Competence)
               ? nodeFirst(static_cast<Wide<Id>>(n(Kind::ActionPattern)) + c + 1u)
               : n(Kind::CompetenceElement);
  }
  Id firstAPE(Id p) const { return nodeFirst(p); }
  Id endAPE(Id p) const { return static_cast<Wide<Id>>(p + 1u) < n(Kind::ActionPattern) ? nodeFirst(p + 1u) : n(Kind::ActionPatternElement); }

  // A child handle names an Action, a Pattern or a Competence.
  Kind childKind(Id h) const {
    return h < n(Kind::Action) ? Kind::Action
           : static_cast<Wide<Id>>(h) < static_cast<Wide<Id>>(n(Kind::Action)) + n(Kind::ActionPattern)
               ? Kind::ActionPattern
               : Kind::Competence;
  }
  Id childIndex(Id h) const {
    Kind k = childKind(h);
    return static_cast<Id>(k == Kind::Action          ? h
                           : k == Kind::ActionPattern ? h - n(Kind::Action)
                                                      : h - n(Kind::Action) - n(Kind::ActionPattern));
  }
  Id handleOf(Kind k, Id i) const {
    return static_cast<Id>(k == Kind::Action          ? i
                           : k == Kind::ActionPattern ? i + n(Kind::Action)
                                                      : i + n(Kind::Action) + n(Kind::ActionPattern));
  }
};

}  // namespace instinct
