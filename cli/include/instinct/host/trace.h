// Running a scenario and writing the canonical trace (SPEC §13).
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "instinct/engine.h"
#include "instinct/host/scenario.h"

namespace instinct::host {

// Anything that runs plan cycles: the core, an image planner, the model.
class TraceTarget {
 public:
  virtual ~TraceTarget() = default;
  virtual void setEnv(const Env& env) = 0;
  // Attach (or, with null, detach) a monitor with every global flag set.
  virtual void setEventMonitor(const Monitor* monitor) = 0;
  virtual Status runPlan() = 0;
  virtual void processTimers(uint16_t t) = 0;
};

// The scenario's world: sense values and action results, as set so far.
class ScenarioWorld {
 public:
  int16_t sense(uint16_t id) const;
  Status action(uint16_t id) const;
  void apply(const Directive& d);

 private:
  std::map<uint16_t, int16_t> senses_;
  std::map<uint16_t, Status> actions_;
};

struct TraceOptions {
  bool events = false;
  // Called after each cycle with its number and result (for --pretty and
  // the state-comparing tests); may be empty.
  std::function<void(uint64_t cycle, Status result)> afterCycle;
};

// Runs the scenario on the target, sending each trace line (no newline) to
// `line`.
void runScenario(TraceTarget& target, const Scenario& scenario, const TraceOptions& options,
                 const std::function<void(const std::string&)>& line);

char statusLetter(Status s);  // S F P E
const char* eventName(Event e);

// Adapter for any core-like planner with runPlan/processTimers/setEnv/
// attachMonitor and global monitor flags (Planner, ImagePlanner).
template <class P>
class CoreTraceTarget : public TraceTarget {
 public:
  explicit CoreTraceTarget(P& p) : p_(p) {}
  void setEnv(const Env& env) override { p_.setEnv(env); }
  void setEventMonitor(const Monitor* m) override {
    p_.attachMonitor(m);
    p_.setGlobalMonitorFlags(m ? kAllEvents : 0);
  }
  Status runPlan() override { return p_.runPlan(); }
  void processTimers(uint16_t t) override { p_.processTimers(t); }

 private:
  P& p_;
};

}  // namespace instinct::host
