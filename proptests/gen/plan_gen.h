// Random well-formed plans for the property tests (SPEC §1, §12).
//
// A PlanSpec is the plan's shape: actions, competences and action patterns
// at nesting levels 1..4 (a node's children are actions or nodes of lower
// levels, so there is no cycle and children may be shared), drives, and
// pools of sense IDs and actionIDs. Element IDs are assigned when the plan
// is written as `.inst` text; the tests load that text through the real
// loader (host::HostPlanner), so the loader is part of every case.
//
// Every list is a RapidCheck container, so shrinking can drop any drive,
// node, CE, APE or action; references are resolved modulo what is left, so
// every shrink is still a well-formed plan. The simplest value of every pick
// is the simplest plan: choices shrink to their first alternative, numbers
// towards 0/1, releasers towards TR, IDs to 1, 2, 3..., and unreachable
// elements are dropped. A shrunk counterexample is a handful of lines.
#pragma once
#include <rapidcheck.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace instinct::prop {

// References are resolved when the plan is written, modulo what exists, so
// every value is valid and RapidCheck may drop any element while shrinking.
struct ReleaserSpec {
  uint32_t sense = 0;       // picks one of PlanSpec::senses (modulo)
  uint32_t comparator = 4;  // 0..255: EQ NE GT LT TR FL, 6..255 bad
  int32_t value = 0;        // signed 16-bit
  int32_t hysteresis = 0;   // Drive: signed 16-bit; CE: unsigned, ID wide
  int32_t flexHysteresis = 0;
};

struct ActionSpec {
  uint32_t actionId = 0;  // picks one of PlanSpec::actionIds (modulo)
  int32_t value = 0;
};

// A child: one of the actions and nodes of a lower level (for a drive: of
// any level), or with `near` one of the level just below (for a drive: of
// the top level) when there is one; `pick` chooses among them (modulo).
struct ChildRef {
  bool near = false;
  uint32_t pick = 0;
};

struct CESpec {
  ChildRef child;
  uint32_t priority = 1;
  uint32_t retryLimit = 0;
  ReleaserSpec releaser;
};

struct APESpec {
  ChildRef child;
  uint32_t order = 0;
};

// A competence or an action pattern at nesting level 1..4; its children
// are actions (level 0) or nodes of lower levels, so there is no cycle and
// children may be shared.
struct NodeSpec {
  bool competence = true;
  bool useOR = false;
  int level = 1;
  std::vector<CESpec> ces;    // competence: at least one
  std::vector<APESpec> apes;  // pattern: at least one
};

struct DriveSpec {
  ChildRef child;
  uint32_t priority = 1;
  uint32_t interval = 0;  // 16-bit
  ReleaserSpec releaser;
  uint32_t rampIncrement = 0, urgencyMultiplier = 0, rampInterval = 0;
};

struct PlanSpec {
  int bits = 8;
  // 0: IDs 1, 2, 3... in plan order; 1: MAX, MAX-1... ; 2: scattered (seeded).
  int idMode = 0;
  uint32_t idSeed = 0;
  bool keepUnreachable = false;  // false: elements no drive reaches are left out
  bool childrenFirst = false;    // line layout: actions and nodes before drives
  bool planPrefix = false;       // every line as `PLAN ...`, as the Instinct Server sends it
  uint32_t slack = 0;            // R I reserves this many more of each kind than the plan uses
  // `M N` lines after the elements: element (one of those written, modulo)
  // and its six monitor flags (bit i: Event i).
  struct MonitorSpec {
    uint32_t pick = 0;
    uint32_t flags = 0;
  };
  std::vector<MonitorSpec> monitor;
  std::vector<uint32_t> senses;     // sense IDs (0..MAX) the releasers use
  std::vector<uint32_t> actionIds;  // actionIDs (0..MAX) the actions use
  std::vector<ActionSpec> actions;  // at least one
  std::vector<NodeSpec> nodes;
  std::vector<DriveSpec> drives;    // at least one

  uint32_t maxId() const { return bits == 8 ? 0xFFu : 0xFFFFu; }
  uint32_t senseOf(const ReleaserSpec& r) const { return senses[r.sense % senses.size()]; }
  uint32_t actionIdOf(const ActionSpec& a) const { return actionIds[a.actionId % actionIds.size()]; }
  // Node number (0..actions-1: actions, then nodes) of a child of a node of
  // `level` (a drive: level 5).
  uint32_t resolve(const ChildRef& c, int level) const;
  // Nesting depth of node number n (actions: 0).
  int depthOf(uint32_t n) const;
};

// The plan as a `.inst` file: `R C`, `R I` with the exact counts, one `A`
// line per element. Deterministic.
std::string planText(const PlanSpec& p);
// Number of elements the text holds (after dropping unreachable ones).
size_t elementCount(const PlanSpec& p);

// Random well-formed plans with `bits`-bit IDs (8 or 16). Their size grows
// with RapidCheck's size parameter.
rc::Gen<PlanSpec> genPlan(int bits);
// One shape, random bands: drive 3 (sense 1 == 1) -> action 1 interrupts
// drive 2 (GT/LT on sense 2) -> competence -> CE (GT/LT on sense 3) ->
// action 2, so CE and drive releasers are often checked latched under an
// INTERRUPTED drive, where the flexible-latch hysteresis decides. The random
// plans reach that in well under 1% of cases.
rc::Gen<PlanSpec> genInterruptionPlan(int bits);

void showValue(const PlanSpec& p, std::ostream& os);

// A choice among alternatives, picked by weight, that shrinks towards the
// first alternative (gen::oneOf and gen::weightedOneOf do not shrink the
// choice). Exposed for the scenario generator.
template <class T>
rc::Gen<T> choose(std::vector<std::pair<uint32_t, rc::Gen<T>>> alternatives);
// Uniform in [lo, hi] whatever the size, shrinking towards lo.
rc::Gen<int32_t> uniform(int32_t lo, int32_t hi);
// Uniform index in [0, n) whatever the size, shrinking towards 0.
rc::Gen<uint32_t> index(uint32_t n);
rc::Gen<uint32_t> chooseIndex(std::vector<uint32_t> weights);

template <class T>
rc::Gen<T> choose(std::vector<std::pair<uint32_t, rc::Gen<T>>> alternatives) {
  std::vector<uint32_t> weights;
  for (const auto& a : alternatives) weights.push_back(a.first);
  return rc::gen::mapcat(chooseIndex(weights), [alternatives](uint32_t i) { return alternatives[i].second; });
}

}  // namespace instinct::prop
