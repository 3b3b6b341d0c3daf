// The model against the core on made-up plans: well formed (SPEC §12) but
// full of the values the quirks are about — priority 0 and MAX, order MAX,
// equal priorities and orders, bad comparators, retries, intervals, ramps,
// negative hysteresis, shared children, nested competences and patterns —
// run step by step in lockstep: senses and action results (with data bits)
// change, timers tick, the host sets drive priorities, monitor flags change
// per element and globally, the monitor comes and goes. After every step the
// two must have made the same calls, returned the same values (data bits
// included), emitted the same events and hold the same state.
#include "model_test_util.h"

using namespace instinct;
using namespace instinct::modeltest;

namespace {

// ------------------------------------------------------------------ plans

struct MadeUpPlan {
  std::string text;
  std::vector<uint32_t> ids, driveIds, senseIds, actionIds;
};

// `size` 1 gives small plans, 2 plans about twice as big (more drives, more
// elements per group, so more ties).
MadeUpPlan makePlan(Random& rnd, uint32_t MAX, uint32_t size) {
  MadeUpPlan plan;
  std::set<uint32_t> used;
  auto newId = [&]() {
    for (;;) {
      const uint32_t id = rnd.chance(3) ? MAX : 1 + rnd.below(MAX);
      if (used.insert(id).second) return id;
    }
  };
  auto pickOf = [&](const std::vector<uint32_t>& choices) { return rnd.pick(choices); };
  const std::vector<uint32_t> senseIds = {1, 2, 3, 4};
  plan.senseIds = senseIds;
  auto releaser = [&](std::ostream& s, bool driveHysteresis) {
    s << " " << pickOf(senseIds);
    const uint32_t cmp = rnd.chance(6) ? pickOf({6, 17, 255}) : rnd.below(6);
    s << " " << cmp;
    const int64_t value = rnd.chance(5) ? rnd.pick(std::vector<int64_t>{32767, -32768, -32767, 1}) : rnd.below(6);
    s << " " << (rnd.chance(10) && value > 0 ? -value : value);
    if (driveHysteresis) {
      s << " " << static_cast<int>(rnd.below(7)) - 3 << " " << static_cast<int>(rnd.below(7)) - 2;
    } else {
      s << " " << (rnd.chance(3) ? MAX : rnd.below(4)) << " " << (rnd.chance(3) ? MAX : rnd.below(5));
    }
  };

  std::vector<std::string> lines;
  const uint32_t nA = 1 + rnd.below(6 * size), nAP = rnd.below(4 * size), nC = 1 + rnd.below(4 * size),
                 nD = 1 + rnd.below(4 * size);
  std::vector<uint32_t> actions;
  for (uint32_t i = 0; i < nA; ++i) {
    const uint32_t id = newId();
    const uint32_t actionID = rnd.chance(5) ? pickOf({0, MAX}) : 1 + rnd.below(5);
    plan.actionIds.push_back(actionID);
    actions.push_back(id);
    lines.push_back("A A " + std::to_string(id) + " " + std::to_string(actionID) + " " +
                    std::to_string(static_cast<int>(rnd.below(200)) - 100));
  }
  // Composites in a random nesting order: each may use as children the
  // actions and the composites before it, so there is never a cycle.
  std::vector<std::pair<bool, uint32_t>> composites;  // (is a competence, id)
  for (uint32_t i = 0; i < nAP; ++i) composites.push_back({false, newId()});
  for (uint32_t i = 0; i < nC; ++i) composites.push_back({true, newId()});
  for (size_t i = composites.size(); i > 1; --i) std::swap(composites[i - 1], composites[rnd.below(static_cast<uint32_t>(i))]);
  std::vector<uint32_t> children = actions;
  uint32_t nCE = 0, nAPE = 0;
  const std::vector<uint32_t> priorities = {0, 1, 1, 2, 2, 2, 3, 3, 5, MAX - 1, MAX};
  for (const auto& [isCompetence, id] : composites) {
    const uint32_t n = 1 + rnd.below((isCompetence ? 5 : 4) * size);
    if (isCompetence) {
      lines.push_back("A C " + std::to_string(id) + " " + std::to_string(rnd.below(2)));
      for (uint32_t k = 0; k < n; ++k, ++nCE) {
        std::ostringstream s;
        s << "A E " << newId() << " " << id << " " << pickOf(children) << " " << pickOf(priorities) << " "
          << pickOf({0, 0, 0, 1, 2, 3, MAX});
        releaser(s, false);
        lines.push_back(s.str());
      }
    } else {
      lines.push_back("A P " + std::to_string(id));
      for (uint32_t k = 0; k < n; ++k, ++nAPE)
        lines.push_back("A L " + std::to_string(newId()) + " " + std::to_string(id) + " " +
                        std::to_string(pickOf(children)) + " " + std::to_string(pickOf({0, 1, 2, 2, 3, MAX - 1, MAX})));
    }
    children.push_back(id);
  }
  for (uint32_t i = 0; i < nD; ++i) {
    std::ostringstream s;
    const uint32_t id = newId();
    plan.driveIds.push_back(id);
    s << "A D " << id << " " << pickOf(children) << " " << pickOf({0, 1, 2, 3, 3, 4, MAX - 1, MAX}) << " "
      << pickOf({0, 0, 0, 1, 2, 5, 300, 65535});
    releaser(s, true);
    s << " " << pickOf({0, 1, 2, MAX}) << " " << pickOf({0, 0, 16, 32, 255}) << " "
      << pickOf({0, 0, 1, 2, 3, MAX});
    lines.push_back(s.str());
  }
  for (size_t i = lines.size(); i > 1; --i) std::swap(lines[i - 1], lines[rnd.below(static_cast<uint32_t>(i))]);
  plan.ids.assign(used.begin(), used.end());
  std::ostringstream text;
  text << "R I " << nAP << " " << nAPE << " " << nC << " " << nCE << " " << nD << " " << nA << "\n";
  for (const std::string& l : lines) text << l << "\n";
  plan.text = text.str();
  return plan;
}

// ------------------------------------------------------------------ the run

// The world both implementations live in, and what each one did.
struct World {
  std::map<uint16_t, int16_t> senses;
  std::map<uint16_t, Status> actions;  // may carry data bits
};

struct Recorder {
  World* world = nullptr;
  Trace lines;
  Env env() {
    Env e;
    e.context = this;
    e.readSense = [](void* c, uint16_t id) -> int16_t {
      Recorder& r = *static_cast<Recorder*>(c);
      const auto it = r.world->senses.find(id);
      const int16_t v = it == r.world->senses.end() ? 0 : it->second;
      r.lines.push_back("sense " + std::to_string(id) + " " + std::to_string(v));
      return v;
    };
    e.executeAction = [](void* c, uint16_t id, int16_t value, bool check) -> Status {
      Recorder& r = *static_cast<Recorder*>(c);
      const auto it = r.world->actions.find(id);
      const Status s = it == r.world->actions.end() ? SUCCESS : it->second;
      r.lines.push_back("action " + std::to_string(id) + " " + std::to_string(value) + " " + (check ? "1" : "0") +
                        " -> " + std::to_string(s));
      return s;
    };
    return e;
  }
  Monitor monitor() {
    Monitor m;
    m.context = this;
    m.onEvent = [](void* c, const MonitorEvent& e) {
      Recorder& r = *static_cast<Recorder*>(c);
      std::string l = std::string("event ") + host::eventName(e.event) + " " + host::kindName(e.kind) + " " +
                      std::to_string(e.id);  // not e.index: the core's own numbering (the model gives 0)
      if (e.event == Event::Sense) l += " senseID " + std::to_string(e.senseID) + " value " + std::to_string(e.value);
      r.lines.push_back(l);
    };
    return m;
  }
};

template <class Id>
struct Lockstep {
  host::HostPlanner<Id> core;
  std::unique_ptr<model::Model> model;
  World world;
  Recorder coreRec, modelRec;
  Monitor coreMonitor, modelMonitor;
  Trace steps;  // what was done, for the failure message

  bool load(const std::string& text) {
    host::Diagnostics d;
    if (!core.loadText(text, "made-up.inst", false, d)) {
      std::string msg;
      for (const auto& x : d) msg += x.str() + "\n";
      ADD_FAILURE() << "a made-up plan does not load:\n" << text << msg;
      return false;
    }
    model = std::make_unique<model::Model>(core.desc());
    coreRec.world = modelRec.world = &world;
    core.setEnv(coreRec.env());
    model->setEnv(modelRec.env());
    coreMonitor = coreRec.monitor();
    modelMonitor = modelRec.monitor();
    return true;
  }

  Id index(uint32_t id) {
    Kind k;
    Id i = 0;
    EXPECT_TRUE(core.core().find(static_cast<Id>(id), k, i));
    return i;
  }
  Kind kind(uint32_t id) {
    Kind k = Kind::Action;
    Id i = 0;
    core.core().find(static_cast<Id>(id), k, i);
    return k;
  }

  // Both sides after a step: the same lines and the same state.
  bool agree(std::string& why) {
    if (coreRec.lines != modelRec.lines) {
      why = "the calls differ: " + firstDifference(coreRec.lines, modelRec.lines);
      return false;
    }
    const host::PlanState a = host::snapshot(core.core()), b = model->state();
    if (!(a == b)) {
      why = "the states differ:\n" + a.diff(b);
      return false;
    }
    return true;
  }
};

template <class Id>
void runMadeUpPlan(const MadeUpPlan& plan, uint64_t seed, int stepsToRun) {
  constexpr uint32_t MAX = IdTraits<Id>::kMax;
  Lockstep<Id> run;
  if (!run.load(plan.text)) return;
  Random rnd(seed);
  uint64_t cycle = 0;
  for (int step = 0; step < stepsToRun; ++step) {
    std::ostringstream did;
    const uint32_t what = rnd.below(100);
    if (what < 20) {
      const uint16_t id = static_cast<uint16_t>(rnd.pick(plan.senseIds));
      const int16_t v = static_cast<int16_t>(rnd.chance(5) ? rnd.pick(std::vector<int>{32767, -32768, 32766}) :
                                                              static_cast<int>(rnd.below(9)) - 2);
      run.world.senses[id] = v;
      did << "sense " << id << " " << v;
    } else if (what < 30) {
      const uint16_t id = static_cast<uint16_t>(rnd.pick(plan.actionIds));
      Status s = static_cast<Status>(rnd.below(4));
      if (rnd.chance(30)) s = static_cast<Status>(s | (rnd.below(64) << 2));  // data bits
      run.world.actions[id] = s;
      did << "action " << id << " returns " << +s;
    } else if (what < 38) {
      const uint16_t t = static_cast<uint16_t>(rnd.pick(std::vector<uint32_t>{0, 1, 1, 2, 3, 10, 65535}));
      run.core.processTimers(t);
      run.model->processTimers(t);
      did << "timers " << t;
    } else if (what < 41) {
      const uint32_t d = rnd.pick(plan.driveIds);
      const Id p = static_cast<Id>(rnd.chance(20) ? MAX : rnd.below(6));
      if (rnd.chance(50)) {
        run.core.core().engine().setDrivePriority(run.index(d), p);
        run.model->setDrivePriority(d, p);
        did << "setDrivePriority " << d << " " << +p;
      } else {
        run.core.core().engine().setRuntimeDrivePriority(run.index(d), p);
        run.model->setRuntimeDrivePriority(d, p);
        did << "setRuntimeDrivePriority " << d << " " << +p;
      }
    } else if (what < 44) {
      const uint32_t choice = rnd.below(3);
      if (choice == 0) {
        const uint8_t f = static_cast<uint8_t>(rnd.below(64));
        run.core.core().setGlobalMonitorFlags(f);
        run.model->setGlobalMonitorFlags(f);
        did << "global flags " << +f;
      } else if (choice == 1) {
        const uint32_t id = rnd.pick(plan.ids);
        const uint8_t f = static_cast<uint8_t>(rnd.below(64));
        run.core.core().setMonitorFlags(run.kind(id), run.index(id), f);
        run.model->setMonitorFlags(id, f);
        did << "flags of " << id << " " << +f;
      } else {
        const bool attach = rnd.chance(70);
        run.core.core().attachMonitor(attach ? &run.coreMonitor : nullptr);
        run.model->attachMonitor(attach ? &run.modelMonitor : nullptr);
        did << (attach ? "monitor attached" : "monitor detached");
      }
    } else {
      ++cycle;
      run.coreRec.lines.push_back("cycle " + std::to_string(cycle));
      run.modelRec.lines.push_back("cycle " + std::to_string(cycle));
      const Status a = run.core.runPlan();
      const Status b = run.model->runPlan();
      run.coreRec.lines.push_back("result " + std::to_string(a));
      run.modelRec.lines.push_back("result " + std::to_string(b));
      did << "cycle " << cycle;
    }
    run.steps.push_back(did.str());
    std::string why;
    if (!run.agree(why)) {
      std::ostringstream s;
      const size_t from = run.steps.size() > 40 ? run.steps.size() - 40 : 0;
      for (size_t i = from; i < run.steps.size(); ++i) s << "  " << run.steps[i] << "\n";
      ADD_FAILURE() << "core and model disagree (" << +IdTraits<Id>::kBits << "-bit IDs, step seed " << seed
                    << ") after step " << step + 1 << ": " << why << "\nplan:\n"
                    << plan.text << "last steps:\n"
                    << s.str();
      return;
    }
  }
}

template <class Id>
void runManyMadeUpPlans(uint64_t firstSeed, int plans, int steps, uint32_t size) {
  for (int i = 0; i < plans; ++i) {
    const uint64_t seed = firstSeed + static_cast<uint64_t>(i);
    Random rnd(seed);
    const MadeUpPlan plan = makePlan(rnd, IdTraits<Id>::kMax, size);
    const int failuresBefore = ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
    runMadeUpPlan<Id>(plan, seed * 7919u, steps);
    if (::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count() != failuresBefore)
      return;  // one disagreement is enough to read
  }
}

}  // namespace

TEST(Model_MadeUpPlans, AgreeWithTheCoreWith8BitIds) { runManyMadeUpPlans<uint8_t>(1000, 400, 1500, 1); }

TEST(Model_MadeUpPlans, AgreeWithTheCoreWith16BitIds) { runManyMadeUpPlans<uint16_t>(50000, 150, 1500, 1); }

TEST(Model_MadeUpPlans, BiggerPlansAgreeWithTheCore) {
  runManyMadeUpPlans<uint8_t>(7000, 100, 2000, 2);
  runManyMadeUpPlans<uint16_t>(90000, 50, 2000, 2);
}
