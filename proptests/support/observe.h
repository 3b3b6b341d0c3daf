// Running a generated plan and scenario on the core and watching it from
// outside: the canonical trace (SPEC §13), every sense read, action call and
// monitor event as a struct, and the element-by-element state
// (host::snapshot) before and after every plan cycle and timer call.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gen/plan_gen.h"
#include "gen/scenario_gen.h"
#include "instinct/engine.h"
#include "instinct/host/plan_desc.h"
#include "instinct/host/scenario.h"
#include "instinct/host/state.h"

namespace instinct::prop {

// Read-only lookups over a loaded plan's description.
struct Releaser {
  uint32_t senseID = 0, comparator = 0;
  int32_t value = 0, hysteresis = 0, flexHysteresis = 0;
};

class PlanIndex {
 public:
  explicit PlanIndex(const host::PlanDesc& desc);
  const host::PlanDesc& desc() const { return *desc_; }
  uint32_t max() const { return desc_->maxId(); }
  bool has(uint32_t id) const { return byId_.count(id) != 0; }
  const host::ElementDesc& el(uint32_t id) const { return *byId_.at(id); }
  Kind kind(uint32_t id) const { return el(id).kind; }
  const std::vector<uint32_t>& drives() const { return drives_; }
  const std::vector<uint32_t>& competences() const { return competences_; }
  const std::vector<uint32_t>& patterns() const { return patterns_; }
  const std::vector<uint32_t>& ces() const { return allCes_; }
  const std::vector<uint32_t>& actions() const { return actions_; }
  // CEs of a competence / APEs of a pattern, in plan order.
  const std::vector<uint32_t>& cesOf(uint32_t c) const { return ces_.at(c); }
  const std::vector<uint32_t>& apesOf(uint32_t p) const { return apes_.at(p); }
  uint32_t parent(uint32_t id) const;  // CE or APE
  uint32_t child(uint32_t id) const;   // Drive, CE or APE
  uint32_t priority(uint32_t id) const;  // Drive or CE
  uint32_t order(uint32_t ape) const;
  uint32_t retryLimit(uint32_t ce) const;
  bool useOR(uint32_t c) const;
  // Position in plan order among the elements of its kind.
  size_t position(uint32_t id) const { return position_.at(id); }
  Releaser releaser(uint32_t id) const;  // Drive or CE
  // Drive fields.
  uint32_t interval(uint32_t d) const;
  uint32_t rampIncrement(uint32_t d) const;
  uint32_t urgencyMultiplier(uint32_t d) const;
  uint32_t rampInterval(uint32_t d) const;

 private:
  const host::PlanDesc* desc_;
  std::map<uint32_t, const host::ElementDesc*> byId_;
  std::map<uint32_t, size_t> position_;
  std::map<uint32_t, std::vector<uint32_t>> ces_, apes_;
  std::vector<uint32_t> drives_, competences_, patterns_, allCes_, actions_;
};

// One thing the core did, in order.
struct Ev {
  enum Type { Read, Call, Monitor } type = Read;
  uint16_t id = 0;   // Read: senseID; Call: actionID
  int32_t value = 0; // Read: the value; Call: actionValue
  bool check = false;  // Call: checkForComplete
  Status result = 0;   // Call: what the world answered
  MonitorEvent m{};    // Monitor
};

struct CycleObs {
  uint64_t number = 0;
  Status result = 0;
  host::PlanState before, after;
  std::vector<Ev> evs;
  size_t traceBegin = 0, traceEnd = 0;  // its lines in Observation::trace
};

struct TimersObs {
  uint16_t t = 0;
  host::PlanState before, after;
};

struct Observation {
  std::vector<std::string> trace;
  std::vector<CycleObs> cycles;
  std::vector<TimersObs> timers;
  // Cycles and timer calls in the order they happened: (true, cycle index)
  // or (false, timers index).
  std::vector<std::pair<bool, size_t>> sequence;
  // The trace lines of one cycle, for failure messages.
  std::string cycleText(const CycleObs& c) const;
};

// A plan loaded into a core planner of its ID width.
class LoadedCore {
 public:
  virtual ~LoadedCore() = default;
  virtual const host::PlanDesc& desc() const = 0;
  // Runs the scenario and observes it; `events` attaches a monitor with
  // these global flags (all of them: SPEC §13 --events).
  virtual Observation run(const host::Scenario& s, bool events, uint8_t globalFlags = kAllEvents) = 0;
};

// Loads the plan's text through host::HostPlanner (strict). Null, with the
// diagnostics in `error`, when it does not load (a generator bug).
std::unique_ptr<LoadedCore> loadCore(const PlanSpec& plan, std::string& error);
// The scenario resolved against the plan, through the real scenario parser.
bool parseScenarioSpec(const PlanSpec& plan, const ScenarioSpec& s, host::Scenario& out, std::string& error);

}  // namespace instinct::prop
