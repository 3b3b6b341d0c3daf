#include "support/harness.h"

namespace instinct::prop {

void runCoreProperty(int bits, Checker check, int defaultCases, rc::Gen<Generated> (*gen)(int)) {
  checkProperty(
      [bits, check, gen] {
        beginCase();
        const Generated g = *gen(bits);
        const PlanSpec& plan = g.plan;
        const ScenarioSpec& scenario = g.scenario;
        Case kase(plan, scenario);
        std::string error;
        std::unique_ptr<LoadedCore> core = loadCore(plan, error);
        if (!core) kase.fail("generator: the plan loads", error);
        host::Scenario s;
        if (!parseScenarioSpec(plan, scenario, s, error)) kase.fail("generator: the scenario parses", error);
        const Observation obs = core->run(s, true);
        const PlanIndex ix(core->desc());
        check(Observed{kase, ix, obs, *core, s});
        endCase();
      },
      defaultCases);
}

const host::ElementState& st(const host::PlanState& s, uint32_t id) { return s.elements.at(id); }

bool isEvent(const Ev& e, Event ev, uint32_t id) { return e.type == Ev::Monitor && e.m.event == ev && e.m.id == id; }

bool executedIn(const CycleObs& c, uint32_t id) {
  for (const Ev& e : c.evs)
    if (isEvent(e, Event::Executed, id)) return true;
  return false;
}

bool sensedIn(const CycleObs& c, uint32_t id) {
  for (const Ev& e : c.evs)
    if (isEvent(e, Event::Sense, id)) return true;
  return false;
}

int resultOf(const CycleObs& c, uint32_t id) {
  int r = -1;
  for (const Ev& e : c.evs) {
    if (e.type != Ev::Monitor || e.m.id != id) continue;
    switch (e.m.event) {
      case Event::Success: r = SUCCESS; break;
      case Event::InProgress: r = IN_PROGRESS; break;
      case Event::Fail: r = FAIL; break;
      case Event::Error: r = ERROR; break;
      default: break;
    }
  }
  return r;
}

uint32_t driveRan(const CycleObs& c) {
  for (const Ev& e : c.evs)
    if (e.type == Ev::Monitor && e.m.event == Event::Executed && e.m.kind == Kind::Drive) return e.m.id;
  return 0;
}

const char* statusName(int s) {
  switch (s) {
    case FAIL: return "F";
    case SUCCESS: return "S";
    case IN_PROGRESS: return "P";
    case ERROR: return "E";
    default: return "none";
  }
}

std::string idList(const std::vector<uint32_t>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + std::to_string(v[i]);
  return s + "]";
}

}  // namespace instinct::prop
