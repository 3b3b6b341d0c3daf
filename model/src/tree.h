// The reference model's plan: a tree of objects, one per element, with the
// fields of SPEC §1 and the runtime state of SPEC §2 under their SPEC names.
// Internal to the model (model/src); the public face is model.h.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "instinct/model/model.h"

namespace instinct::model {

// ------------------------------------------------------------------ §1, §2

// What every element has: its kind and ID, its two counters (§2: they wrap
// at 16 bits) and its six monitor flags (§10, one bit per Event).
struct Element {
  Kind kind;
  uint32_t id;
  uint16_t executions = 0;
  uint16_t successes = 0;
  uint8_t monitorFlags = 0;

  Element(Kind k, uint32_t i) : kind(k), id(i) {}
  virtual ~Element() = default;
};

// A releaser (§1): (senseID, comparator, senseValue, hysteresis,
// flexLatchHysteresis), and its runtime latch (§2).
struct Releaser {
  uint32_t senseID = 0;
  uint32_t comparator = CMP_EQ;  // 0..255; 6..255 are bad comparators (§3)
  int32_t senseValue = 0;
  int32_t hysteresis = 0;
  int32_t flexLatchHysteresis = 0;
  bool latched = false;  // §2: initially false
};

struct Competence;
struct ActionPattern;

// Action (A): id, actionID, actionValue; runtime checkForComplete.
struct Action : Element {
  uint32_t actionID = 0;
  int32_t actionValue = 0;
  bool checkForComplete = false;  // §2: initially false
  explicit Action(uint32_t id) : Element(Kind::Action, id) {}
};

// Competence Element (CE): id, parent, child, priority, retryLimit, releaser;
// runtime state and retryCount.
struct CompetenceElement : Element {
  Competence* parent = nullptr;
  Element* child = nullptr;  // an Action, Action Pattern or Competence; null when none
  uint32_t priority = 0;
  uint32_t retryLimit = 0;
  Releaser releaser;
  CEState state = CEState::NotTested;  // §2: initially NOT_TESTED
  uint32_t retryCount = 0;            // §2: initially 0
  explicit CompetenceElement(uint32_t id) : Element(Kind::CompetenceElement, id) {}
};

// Competence (C): id, useOR; its CEs in plan order; runtime `current` CE.
struct Competence : Element {
  bool useOR = false;  // false: AND groups, true: OR groups
  std::vector<CompetenceElement*> elements;  // plan order
  CompetenceElement* current = nullptr;     // §2: initially none
  explicit Competence(uint32_t id) : Element(Kind::Competence, id) {}
};

// Action Pattern Element (APE): id, parent, child, order; runtime state.
struct ActionPatternElement : Element {
  ActionPattern* parent = nullptr;
  Element* child = nullptr;
  uint32_t order = 0;
  APEState state = APEState::NotTested;  // §2: initially NOT_TESTED
  explicit ActionPatternElement(uint32_t id) : Element(Kind::ActionPatternElement, id) {}
};

// Action Pattern (AP): id; its APEs in plan order; runtime `current` APE.
struct ActionPattern : Element {
  std::vector<ActionPatternElement*> elements;  // plan order
  ActionPatternElement* current = nullptr;     // §2: initially none
  explicit ActionPattern(uint32_t id) : Element(Kind::ActionPattern, id) {}
};

// Drive (D): id, child, priority, interval, releaser, rampIncrement,
// urgencyMultiplier, rampInterval; runtime status, runtimePriority,
// intervalCounter, rampCounter, checked.
struct Drive : Element {
  Element* child = nullptr;
  uint32_t priority = 0;
  uint32_t interval = 0;
  Releaser releaser;
  uint32_t rampIncrement = 0;
  uint32_t urgencyMultiplier = 0;
  uint32_t rampInterval = 0;
  DriveStatus status = DriveStatus::NotRunning;  // §2: initially NOT_RUNNING
  uint32_t runtimePriority = 0;                  // §2: initially = priority
  uint32_t intervalCounter = 0;                  // §2: initially 0
  uint32_t rampCounter = 0;                      // §2: initially 0
  bool checked = false;                          // per-cycle flag
  explicit Drive(uint32_t id) : Element(Kind::Drive, id) {}
};

// ------------------------------------------------------------------ the model

struct Model::Impl {
  uint32_t MAX = 0xFF;  // the largest ID value: 255 or 65535 (§1)

  // Every element, in plan order; the Drive Collection (§1).
  std::vector<std::unique_ptr<Element>> elements;
  std::vector<Drive*> drives;  // plan order

  // The world and the observer.
  Env env;
  const Monitor* monitor = nullptr;
  uint8_t globalFlags = 0;

  explicit Impl(const host::PlanDesc& plan);  // build.cpp
  Element* find(uint32_t id) const;

  // §3 releaser.cpp
  Status checkReleaser(Releaser& r, const Element& owner, const Drive& drive);
  // §4 plan_cycle.cpp
  Status runPlan();
  // §5 nodes.cpp
  Status executeDrive(Drive& d);
  Status executeCE(CompetenceElement& ce, const Drive& drive);
  Status executeAPE(ActionPatternElement& ape, const Drive& drive);
  Status executeChild(Element* child, const Drive& drive);
  // §6 nodes.cpp
  Status executeActionElement(Action& a);
  // §7 competence.cpp
  Status executeCompetence(Competence& c, const Drive& drive);
  // §8 pattern.cpp
  Status executePattern(ActionPattern& ap, const Drive& drive);
  // §9 timers.cpp
  void processTimers(uint16_t t);
  // §2 snapshot.cpp: one walk over the runtime state for Model::snapshot()
  // and restore(); `decision` sees what a decision reads, `world` what only
  // the world sees, `books` the rest.
  template <class Tape>
  void walkState(Tape& decision, Tape& world, Tape& books);
  // §10 monitor.cpp
  void emit(Event e, const Element& el) const;
  void emitSense(const Element& owner, const Releaser& r, int16_t value) const;
  void emitResult(Element& el, Status r);  // the event for r; SUCCESS also successes++
  // The world (§3 step 4, §6)
  int16_t readSense(uint32_t senseID) const;
  Status executeAction(uint32_t actionID, int32_t actionValue, bool checkForComplete) const;
};

}  // namespace instinct::model
