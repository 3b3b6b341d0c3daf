// The immutable plan: one fixed-size record per element, one array per kind,
// and a read-only view over them that reads through a Mem policy.
//
// Linked form (what the engine runs, and what a binary image holds):
// - CE records are grouped by parent competence, each group sorted by
//   priority (highest first), plan order on ties; APE records are grouped by
//   parent pattern, sorted by order (lowest first), plan order on ties. So a
//   competence's or pattern's children are one contiguous run, already in
//   the order the SPEC searches them.
// - `child` holds a child handle: an index into [Actions | Patterns |
//   Competences]; `parent` holds the parent's index in its kind's array;
//   Competence and ActionPattern `first` hold the index of their first child.
// In build form (while a plan is being added to), references hold IDs.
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
  FId<Id> first;
};

template <class Id>
struct CERec {
  FId<Id> id, parent, child, priority, retryLimit, senseID;
  F8 comparator;
  F16 senseValue;  // signed
  FId<Id> hysteresis, flexHysteresis;
};

template <class Id>
struct PatternRec {
  FId<Id> id, first;
};

template <class Id>
struct APERec {
  FId<Id> id, parent, child, order;
};

template <class Id>
struct ActionRec {
  FId<Id> id, actionID;
  F16 actionValue;  // signed
};

// Record size per kind, indexed by Kind.
template <class Id>
struct RecordSize {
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
static_assert(sizeof(CERec<uint8_t>) == 11, "CE record, 8-bit IDs");
static_assert(sizeof(CERec<uint16_t>) == 19, "CE record, 16-bit IDs");
static_assert(sizeof(CompetenceRec<uint8_t>) == 3, "competence record");
static_assert(sizeof(PatternRec<uint8_t>) == 2, "pattern record");
static_assert(sizeof(APERec<uint8_t>) == 4, "APE record");
static_assert(sizeof(ActionRec<uint8_t>) == 4, "action record");

// A read-only view of a linked plan. `base` pointers are addresses in the
// Mem policy's address space (RAM, flash or EEPROM).
template <class Id, class Mem = RamMem>
struct PlanView {
  using Traits = IdTraits<Id>;
  const uint8_t* base[kKinds] = {};
  Counts<Id> count = {};

  Id n(Kind k) const { return count[k]; }
  const DriveRec<Id>* drive(Id i) const {
    return reinterpret_cast<const DriveRec<Id>*>(base[kindIndex(Kind::Drive)]) + i;
  }
  const CERec<Id>* ce(Id i) const {
    return reinterpret_cast<const CERec<Id>*>(base[kindIndex(Kind::CompetenceElement)]) + i;
  }
  const CompetenceRec<Id>* competence(Id i) const {
    return reinterpret_cast<const CompetenceRec<Id>*>(base[kindIndex(Kind::Competence)]) + i;
  }
  const PatternRec<Id>* pattern(Id i) const {
    return reinterpret_cast<const PatternRec<Id>*>(base[kindIndex(Kind::ActionPattern)]) + i;
  }
  const APERec<Id>* ape(Id i) const {
    return reinterpret_cast<const APERec<Id>*>(base[kindIndex(Kind::ActionPatternElement)]) + i;
  }
  const ActionRec<Id>* action(Id i) const {
    return reinterpret_cast<const ActionRec<Id>*>(base[kindIndex(Kind::Action)]) + i;
  }
  const uint8_t* record(Kind k, Id i) const {
    return base[kindIndex(k)] + static_cast<size_t>(i) * RecordSize<Id>::of(k);
  }
  // Every record starts with its element ID.
  Id idOf(Kind k, Id i) const { return static_cast<Id>(rd<Mem>(*reinterpret_cast<const FId<Id>*>(record(k, i)))); }

  // Children of competence c are CEs [firstCE(c), endCE(c)); likewise patterns.
  Id firstCE(Id c) const { return static_cast<Id>(rd<Mem>(competence(c)->first)); }
  Id endCE(Id c) const {
    return static_cast<Id>(c + 1 < n(Kind::Competence) ? rd<Mem>(competence(c + 1)->first)
                                                       : n(Kind::CompetenceElement));
  }
  Id firstAPE(Id p) const { return static_cast<Id>(rd<Mem>(pattern(p)->first)); }
  Id endAPE(Id p) const {
    return static_cast<Id>(p + 1 < n(Kind::ActionPattern) ? rd<Mem>(pattern(p + 1)->first)
                                                          : n(Kind::ActionPatternElement));
  }

  // A child handle names an Action, a Pattern or a Competence.
  Kind childKind(Id h) const {
    return h < n(Kind::Action) ? Kind::Action
           : static_cast<uint32_t>(h) < static_cast<uint32_t>(n(Kind::Action)) + n(Kind::ActionPattern)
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
