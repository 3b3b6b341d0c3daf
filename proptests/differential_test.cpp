// The differential property: for every generated plan and scenario, the
// core and the reference model (model/) write the same SPEC §13 trace, with
// monitor events on and off, and hold the same element-by-element state
// (host::PlanState) after every plan cycle and every timer call.
#include <algorithm>
#include <sstream>

#include "instinct/model/model.h"
#include "support/harness.h"

namespace instinct::prop {
namespace {

// Trace and states of the model under a scenario.
struct ModelRun {
  std::vector<std::string> trace;
  std::vector<host::PlanState> afterCycle, afterTimers;
};

class RecordingModelTarget : public host::TraceTarget {
 public:
  RecordingModelTarget(model::Model& m, ModelRun& run) : m_(m), inner_(m), run_(run) {}
  void setEnv(const Env& env) override { inner_.setEnv(env); }
  void setEventMonitor(const Monitor* monitor) override { inner_.setEventMonitor(monitor); }
  Status runPlan() override {
    const Status r = inner_.runPlan();
    run_.afterCycle.push_back(m_.state());
    return r;
  }
  void processTimers(uint16_t t) override {
    inner_.processTimers(t);
    run_.afterTimers.push_back(m_.state());
  }

 private:
  model::Model& m_;
  model::ModelTraceTarget inner_;
  ModelRun& run_;
};

// Thrown when the model's trace runs far past the core's: a model that
// does not terminate fails the case instead of hanging the suite.
struct Runaway {};

ModelRun runModel(const host::PlanDesc& desc, const host::Scenario& s, bool events, size_t maxLines,
                  bool& runaway) {
  model::Model m(desc);
  ModelRun run;
  RecordingModelTarget target(m, run);
  host::TraceOptions o;
  o.events = events;
  runaway = false;
  try {
    host::runScenario(target, s, o, [&](const std::string& l) {
      run.trace.push_back(l);
      if (run.trace.size() > maxLines) throw Runaway{};
    });
  } catch (const Runaway&) {
    runaway = true;
  }
  return run;
}

// "line N: core '...' / model '...'" with the lines before it.
std::string firstDifference(const std::vector<std::string>& core, const std::vector<std::string>& model) {
  size_t i = 0;
  while (i < core.size() && i < model.size() && core[i] == model[i]) ++i;
  std::ostringstream s;
  s << "traces differ at line " << i + 1 << ":\n";
  for (size_t k = i > 8 ? i - 8 : 0; k < i; ++k) s << "      " << core[k] << "\n";
  s << "core  > " << (i < core.size() ? core[i] : "<end of trace>") << "\n";
  s << "model > " << (i < model.size() ? model[i] : "<end of trace>");
  return s.str();
}

void coreAgreesWithModel(int bits) {
  checkProperty(
      [bits] {
        const Generated g = *genCase(bits);
        const PlanSpec& plan = g.plan;
        const ScenarioSpec& scenario = g.scenario;
        Case kase(plan, scenario);
        const char* rule = "Core and model agree (SPEC §13)";
        std::string error;
        std::unique_ptr<LoadedCore> core = loadCore(plan, error);
        if (!core) kase.fail("generator: the plan loads", error);
        host::Scenario s;
        if (!parseScenarioSpec(plan, scenario, s, error)) kase.fail("generator: the scenario parses", error);
        const Observation c = core->run(s, true);
        bool runaway = false;
        const size_t limit = 4 * c.trace.size() + 1000;
        const ModelRun m = runModel(core->desc(), s, true, limit, runaway);
        PROP_CHECK(kase, rule, !runaway,
                   "the model wrote more than " << limit << " trace lines (the core " << c.trace.size()
                                                << "): it does not terminate; "
                                                << firstDifference(c.trace, m.trace));
        PROP_CHECK(kase, rule, c.trace == m.trace, "with events on, " << firstDifference(c.trace, m.trace));
        for (size_t i = 0; i < c.cycles.size() && i < m.afterCycle.size(); ++i)
          PROP_CHECK(kase, rule, c.cycles[i].after == m.afterCycle[i],
                     "state after cycle " << i + 1 << " differs:\n"
                                          << c.cycles[i].after.diff(m.afterCycle[i]) << c.cycleText(c.cycles[i]));
        for (size_t i = 0; i < c.timers.size() && i < m.afterTimers.size(); ++i)
          PROP_CHECK(kase, rule, c.timers[i].after == m.afterTimers[i],
                     "state after timer call " << i + 1 << " (timers " << c.timers[i].t << ") differs:\n"
                                               << c.timers[i].after.diff(m.afterTimers[i]));
        // Events off: a fresh core and model, no monitor attached.
        std::unique_ptr<LoadedCore> quiet = loadCore(plan, error);
        const Observation cq = quiet->run(s, false);
        const ModelRun mq = runModel(quiet->desc(), s, false, 4 * cq.trace.size() + 1000, runaway);
        PROP_CHECK(kase, rule, cq.trace == mq.trace, "with events off, " << firstDifference(cq.trace, mq.trace));
      },
      // Default case count per ID width (README.md).
      15000);
}

}  // namespace

TEST(Differential8, CoreAgreesWithModel) { coreAgreesWithModel(8); }
TEST(Differential16, CoreAgreesWithModel) { coreAgreesWithModel(16); }

}  // namespace instinct::prop
