// Runtime state: everything a plan cycle changes, kept apart from the plan so
// the plan can live in flash or be shared by many agents. The caller owns the
// memory; Runtime only lays its arrays out in a buffer it is given.
#pragma once
#include "plan.h"

namespace instinct {

template <class Id>
struct DriveRt {
  uint16_t intervalCounter;
  Id priority;         // settable by the host between cycles (SPEC §11)
  Id runtimePriority;  // ramped by processTimers (SPEC §9)
  Id rampCounter;
  uint8_t flags;  // bits 0-1 DriveStatus, bit 2 releaser latched
};

template <class Id>
struct CERt {
  uint8_t flags;  // bits 0-2 CEState, bit 3 releaser latched
  Id retryCount;
};

struct ElementCounters {
  uint16_t executions;
  uint16_t successes;
};

namespace rtbits {
constexpr uint8_t kDriveStatus = 0x03;
constexpr uint8_t kDriveLatched = 0x04;
constexpr uint8_t kCEState = 0x07;
constexpr uint8_t kCELatched = 0x08;
}  // namespace rtbits

// Rounds a byte offset up for a type's alignment (host structs are aligned).
constexpr size_t alignUp(size_t n, size_t a) { return (n + a - 1) / a * a; }

template <class Id>
struct Runtime {
  DriveRt<Id>* drives = nullptr;
  Id* order = nullptr;  // drive indices by runtime priority, highest first, plan order on ties
  CERt<Id>* ces = nullptr;
  Id* competenceCurrent = nullptr;  // CE index + 1, 0 = none
  Id* patternCurrent = nullptr;     // APE index + 1, 0 = none
  uint8_t* checkForComplete = nullptr;  // one bit per Action
#if INSTINCT_COUNTERS
  ElementCounters* counters[kKinds] = {};
#endif
#if INSTINCT_MONITOR
  uint8_t* monitorFlags[kKinds] = {};
  uint8_t globalFlags = 0;
  uint16_t flaggedElements = 0;  // elements whose own flags are not all 0
#endif
  Id running = 0;  // index + 1 of the one RUNNING drive, 0 = none
  uint8_t orderDirty = 1;

  // Bytes needed for the given capacities (the layout of `carve`).
  static size_t bytesFor(const Counts<Id>& cap) { return layout(cap, nullptr, nullptr); }

  // Lays the arrays out in buf (at least bytesFor(cap) bytes, aligned for
  // uint16_t). Contents are undefined until reset(). Monitor flags are kept
  // by reset(), so they are set with the plan and survive a reset.
  void carve(const Counts<Id>& cap, uint8_t* buf) { layout(cap, buf, this); }

  // Every value to its initial state (SPEC §2) for the plan's counts.
  template <class Mem>
  void reset(const PlanView<Id, Mem>& plan) {
    const Id nd = plan.n(Kind::Drive);
    for (Id d = 0; d < nd; ++d) {
      DriveRt<Id>& s = drives[d];
      s.intervalCounter = 0;
      s.priority = static_cast<Id>(rd<Mem>(plan.drive(d)->priority));
      s.runtimePriority = s.priority;
      s.rampCounter = 0;
      s.flags = 0;
      order[d] = d;
    }
    for (Id i = 0; i < plan.n(Kind::CompetenceElement); ++i) ces[i] = CERt<Id>{0, 0};
    for (Id i = 0; i < plan.n(Kind::Competence); ++i) competenceCurrent[i] = 0;
    for (Id i = 0; i < plan.n(Kind::ActionPattern); ++i) patternCurrent[i] = 0;
    for (size_t i = 0; i < (plan.n(Kind::Action) + 7u) / 8u; ++i) checkForComplete[i] = 0;
#if INSTINCT_COUNTERS
    for (uint8_t k = 0; k < kKinds; ++k)
      for (Id i = 0; i < plan.count.n[k]; ++i) counters[k][i] = ElementCounters{0, 0};
#endif
    running = 0;
    orderDirty = 1;
  }

#if INSTINCT_MONITOR
  // One element's six monitor flags (SPEC §10), keeping flaggedElements.
  void setMonitorFlags(Kind k, Id i, uint8_t flags) {
    uint8_t& f = monitorFlags[kindIndex(k)][i];
    flaggedElements = static_cast<uint16_t>(flaggedElements + (flags != 0) - (f != 0));
    f = flags;
  }
  void clearMonitorFlags(const Counts<Id>& cap) {
    for (uint8_t k = 0; k < kKinds; ++k)
      for (Id i = 0; i < cap.n[k]; ++i) monitorFlags[k][i] = 0;
    flaggedElements = 0;
  }
#endif

 private:
  template <class T>
  static T* place(uint8_t* buf, size_t& at, size_t n) {
    at = alignUp(at, alignof(T));
    T* p = buf ? reinterpret_cast<T*>(buf + at) : nullptr;
    at += n * sizeof(T);
    return p;
  }
  static size_t layout(const Counts<Id>& cap, uint8_t* buf, Runtime* rt) {
    size_t at = 0;
    Runtime tmp;
    Runtime& r = rt ? *rt : tmp;
    r.drives = place<DriveRt<Id>>(buf, at, cap[Kind::Drive]);
    r.ces = place<CERt<Id>>(buf, at, cap[Kind::CompetenceElement]);
#if INSTINCT_COUNTERS
    for (uint8_t k = 0; k < kKinds; ++k) r.counters[k] = place<ElementCounters>(buf, at, cap.n[k]);
#endif
    r.order = place<Id>(buf, at, cap[Kind::Drive]);
    r.competenceCurrent = place<Id>(buf, at, cap[Kind::Competence]);
    r.patternCurrent = place<Id>(buf, at, cap[Kind::ActionPattern]);
    r.checkForComplete = place<uint8_t>(buf, at, (cap[Kind::Action] + 7u) / 8u);
#if INSTINCT_MONITOR
    for (uint8_t k = 0; k < kKinds; ++k) r.monitorFlags[k] = place<uint8_t>(buf, at, cap.n[k]);
#endif
    return alignUp(at, 2);
  }
};

}  // namespace instinct
