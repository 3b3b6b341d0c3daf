// A scenario precomputed into tables, so that the environment callbacks of a
// timed plan cycle are one array read each and the time measured is the
// planner's.
//
// Each plan cycle of the scenario gets a snapshot of the world (every sense
// value and action result, indexed by ID) and the processTimers calls that
// come before it. Consecutive cycles with no sense or action directive
// between them share one snapshot. TableCursor walks the cycles and wraps
// around, so a benchmark runs the scenario over and over, each pass from the
// default world, the trailing timers of one pass before the first cycle of
// the next: the scenario bench::repeated() writes out.
#pragma once
#include <cstdint>
#include <vector>

#include "instinct/engine.h"
#include "instinct/host/scenario.h"

namespace instinct::bench {

struct WorldTable {
  struct Cycle {
    uint32_t snapshot;
    uint32_t timersBegin, timersEnd;  // into `timers`
  };
  uint32_t senseSlots = 1;   // sense IDs 0..senseSlots-1 are in the table
  uint32_t actionSlots = 1;  // likewise action IDs
  std::vector<int16_t> senses;   // snapshot * senseSlots + senseID
  std::vector<Status> actions;   // snapshot * actionSlots + actionID
  std::vector<Cycle> cycles;
  std::vector<uint16_t> timers;  // processTimers arguments, in order
  uint32_t trailingBegin = 0, trailingEnd = 0;  // timers after the last cycle
  uint32_t snapshots() const { return static_cast<uint32_t>(senses.size() / senseSlots); }
};

// The table of a scenario for a plan that reads senses up to maxSenseID and
// runs actions up to maxActionID (IDs above read as the scenario's defaults:
// sense 0, action SUCCESS). The world of each cycle is what
// host::ScenarioWorld holds at that point.
WorldTable buildWorldTable(const host::Scenario& s, uint32_t maxSenseID, uint32_t maxActionID);

// The current snapshot, which the callbacks read.
struct TableWorld {
  const int16_t* senses = nullptr;
  const Status* actions = nullptr;
  uint32_t senseSlots = 0, actionSlots = 0;

  int16_t sense(uint16_t id) const { return id < senseSlots ? senses[id] : 0; }
  Status action(uint16_t id) const { return id < actionSlots ? actions[id] : SUCCESS; }
};

// An Env whose callbacks read a TableWorld (the context).
Env tableEnv(const TableWorld* world);

// Steps a planner (Planner, ImagePlanner: anything with runPlan and
// processTimers) through a table, one plan cycle per call.
class TableCursor {
 public:
  explicit TableCursor(const WorldTable& t) : t_(&t) {
    world_.senseSlots = t.senseSlots;
    world_.actionSlots = t.actionSlots;
    select(0);
  }
  const TableWorld* world() const { return &world_; }
  uint32_t position() const { return next_; }  // index of the next cycle in the pass

  template <class P>
  Status cycle(P& p) {
    const WorldTable::Cycle& c = t_->cycles[next_];
    for (uint32_t i = c.timersBegin; i < c.timersEnd; ++i) p.processTimers(t_->timers[i]);
    select(c.snapshot);
    const Status r = p.runPlan();
    if (++next_ == t_->cycles.size()) {
      next_ = 0;
      for (uint32_t i = t_->trailingBegin; i < t_->trailingEnd; ++i) p.processTimers(t_->timers[i]);
    }
    return r;
  }

 private:
  const WorldTable* t_;
  TableWorld world_;
  uint32_t next_ = 0;

  void select(uint32_t snapshot) {
    world_.senses = t_->senses.data() + static_cast<size_t>(snapshot) * t_->senseSlots;
    world_.actions = t_->actions.data() + static_cast<size_t>(snapshot) * t_->actionSlots;
  }
};

}  // namespace instinct::bench
