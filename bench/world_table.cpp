#include "world_table.h"

#include "instinct/host/trace.h"

namespace instinct::bench {

WorldTable buildWorldTable(const host::Scenario& s, uint32_t maxSenseID, uint32_t maxActionID) {
  WorldTable t;
  t.senseSlots = maxSenseID + 1;
  t.actionSlots = maxActionID + 1;
  host::ScenarioWorld world;  // the reference semantics of the directives
  bool changed = true;
  uint32_t pending = 0;  // first timer not yet given to a cycle
  for (const host::Directive& d : s.directives) {
    switch (d.type) {
      case host::Directive::Sense:
      case host::Directive::Action:
        world.apply(d);
        changed = true;
        break;
      case host::Directive::Timers: t.timers.push_back(static_cast<uint16_t>(d.a)); break;
      case host::Directive::Cycle:
        for (uint32_t k = 0; k < d.a; ++k) {
          if (changed) {
            for (uint32_t id = 0; id < t.senseSlots; ++id) t.senses.push_back(world.sense(static_cast<uint16_t>(id)));
            for (uint32_t id = 0; id < t.actionSlots; ++id) t.actions.push_back(world.action(static_cast<uint16_t>(id)));
            changed = false;
          }
          const uint32_t end = static_cast<uint32_t>(t.timers.size());
          t.cycles.push_back({t.snapshots() - 1, pending, end});
          pending = end;
        }
        break;
    }
  }
  t.trailingBegin = pending;
  t.trailingEnd = static_cast<uint32_t>(t.timers.size());
  return t;
}

Env tableEnv(const TableWorld* world) {
  Env env;
  env.context = const_cast<TableWorld*>(world);
  env.readSense = [](void* c, uint16_t id) -> int16_t { return static_cast<const TableWorld*>(c)->sense(id); };
  env.executeAction = [](void* c, uint16_t id, int16_t, bool) -> Status {
    return static_cast<const TableWorld*>(c)->action(id);
  };
  return env;
}

}  // namespace instinct::bench
