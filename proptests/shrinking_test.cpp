// The generators shrink: deliberately false properties ("no plan ever ...")
// are run with fixed seeds and a silent listener, and the counterexample
// RapidCheck ends with must be a tiny plan and a short scenario. Also the
// generators reach what they should: every kind, comparator and edge value.
#include <algorithm>
#include <set>

#include "support/harness.h"

namespace instinct::prop {
namespace {

struct SilentListener : rc::detail::TestListener {
  void onTestCaseFinished(const rc::detail::CaseDescription&) override {}
  void onShrinkTried(const rc::detail::CaseDescription&, bool) override {}
  void onTestFinished(const rc::detail::TestMetadata&, const rc::detail::TestResult&) override {}
};

struct Shrunk {
  bool failed = false;
  size_t elements = 0, steps = 0;
  std::string plan, scenario;
};

// Runs `holds` (false = the deliberate counterexample) as a property and
// returns the last failing case, which is the shrunk one.
template <class Pred>
Shrunk shrinkFalsehood(int bits, uint64_t seed, Pred holds) {
  static Shrunk last;
  last = Shrunk{};
  auto property = [bits, holds] {
    const PlanSpec plan = *genPlan(bits);
    const ScenarioSpec scenario = *genScenario(plan);
    std::string error;
    std::unique_ptr<LoadedCore> core = loadCore(plan, error);
    RC_ASSERT(core != nullptr);
    host::Scenario s;
    RC_ASSERT(parseScenarioSpec(scenario, bits, s, error));
    const Observation obs = core->run(s, true);
    const PlanIndex ix(core->desc());
    if (!holds(ix, obs)) {
      last = Shrunk{true, elementCount(plan), scenario.steps.size(), planText(plan), scenarioText(scenario)};
      RC_FAIL("the deliberate counterexample");
    }
  };
  rc::detail::TestParams params;
  params.seed = seed;
  params.maxSuccess = 5000;
  rc::detail::TestMetadata md;
  md.id = "shrinking";
  SilentListener listener;
  rc::detail::checkProperty(rc::detail::toProperty(property), md, params, listener, {});
  return last;
}

bool anyEvent(const Observation& obs, Event ev, Kind kind) {
  for (const CycleObs& c : obs.cycles)
    for (const Ev& e : c.evs)
      if (e.type == Ev::Monitor && e.m.event == ev && e.m.kind == kind) return true;
  return false;
}

void expectTiny(const Shrunk& s, size_t maxElements, size_t maxSteps) {
  ASSERT_TRUE(s.failed) << "the deliberately false property held";
  EXPECT_LE(s.elements, maxElements) << s.plan << s.scenario;
  EXPECT_LE(s.steps, maxSteps) << s.plan << s.scenario;
  std::cout << "shrunk to " << s.elements << " elements, " << s.steps << " scenario steps:\n"
            << s.plan << s.scenario;
}

// An action pattern succeeds: drive, pattern, one APE, one action.
TEST(Shrinking, PatternSuccessShrinksToFourElements) {
  for (int bits : {8, 16})
    for (uint64_t seed : {1u, 2u, 3u})
      expectTiny(shrinkFalsehood(bits, seed, [](const PlanIndex&, const Observation& o) {
                   return !anyEvent(o, Event::Success, Kind::ActionPattern);
                 }),
                 4, 1);
}

// A CE absorbs a failure (retries): drive, competence, CE, action; one
// failing action and one cycle.
TEST(Shrinking, AbsorbedRetryShrinksToFourElements) {
  for (int bits : {8, 16})
    for (uint64_t seed : {4u, 5u, 6u})
      expectTiny(shrinkFalsehood(bits, seed, [](const PlanIndex& ix, const Observation& o) {
                   for (const CycleObs& c : o.cycles)
                     for (uint32_t x : ix.ces())
                       if (resultOf(c, ix.child(x)) == FAIL && resultOf(c, x) == IN_PROGRESS) return false;
                   return true;
                 }),
                 4, 2);
}

// An OR competence moves to a sibling after a failure: drive, competence,
// two CEs, one action; one failing action and one cycle.
TEST(Shrinking, OrSiblingAfterFailureShrinksToFiveElements) {
  for (int bits : {8, 16})
    for (uint64_t seed : {7u, 8u, 9u})
      expectTiny(shrinkFalsehood(bits, seed, [](const PlanIndex& ix, const Observation& o) {
                   for (const CycleObs& c : o.cycles)
                     for (uint32_t comp : ix.competences())
                       if (ix.useOR(comp) && resultOf(c, comp) == IN_PROGRESS)
                         for (uint32_t x : ix.cesOf(comp))
                           if (resultOf(c, x) == FAIL && st(c.after, comp).current != 0) return false;
                   return true;
                 }),
                 5, 2);
}

// Generated plans reach every kind, comparator, mode and edge value.
TEST(Generators, ReachEveryKindFieldAndEdge) {
  for (int bits : {8, 16}) {
    const uint32_t max = bits == 8 ? 0xFFu : 0xFFFFu;
    std::set<std::string> seen;
    for (int i = 0; i < 3000; ++i) {
      const PlanSpec p = genPlan(bits)(rc::Random(static_cast<uint64_t>(i) * 7919u + 17u), i % 101).value();
      const ScenarioSpec s = genScenario(p)(rc::Random(static_cast<uint64_t>(i) + 99u), i % 101).value();
      std::string error;
      ASSERT_TRUE(loadCore(p, error) != nullptr) << error << planText(p);
      int depth = 0;
      for (const DriveSpec& d : p.drives) depth = std::max(depth, p.depthOf(p.resolve(d.child, 5)));
      for (const NodeSpec& n : p.nodes) {
        seen.insert(n.competence ? (n.useOR ? "OR competence" : "AND competence") : "action pattern");
        std::map<uint32_t, int> prio;
        for (const CESpec& ce : n.ces) {
          ++prio[ce.priority];
          if (ce.priority == 0) seen.insert("CE priority 0");
          if (ce.priority == max) seen.insert("CE priority MAX");
          if (ce.retryLimit > 0) seen.insert("retry limit");
          const uint32_t c = ce.releaser.comparator;
          seen.insert(c < 6 ? "comparator " + std::to_string(c) : "bad comparator");
          if (ce.releaser.hysteresis > 0) seen.insert("CE hysteresis");
          if (ce.releaser.flexHysteresis > 0) seen.insert("CE flex hysteresis");
        }
        for (const auto& [q, k] : prio)
          if (k > 1) seen.insert("equal CE priorities");
        std::map<uint32_t, int> order;
        for (const APESpec& a : n.apes) {
          ++order[a.order];
          if (a.order == max) seen.insert("APE order MAX");
        }
        for (const auto& [q, k] : order)
          if (k > 1) seen.insert("equal APE orders");
      }
      seen.insert("depth " + std::to_string(depth));
      std::map<uint32_t, int> prio;
      for (const DriveSpec& d : p.drives) {
        ++prio[d.priority];
        if (d.priority == 0) seen.insert("drive priority 0");
        if (d.priority == 1) seen.insert("drive priority 1");
        if (d.priority == max) seen.insert("drive priority MAX");
        if (d.interval) seen.insert("interval");
        if (d.rampInterval && d.urgencyMultiplier) seen.insert("ramp with urgency");
        if (d.rampInterval && !d.urgencyMultiplier) seen.insert("ramp without urgency");
        if (d.releaser.hysteresis < 0) seen.insert("negative drive hysteresis");
        if (d.releaser.flexHysteresis != 0) seen.insert("drive flex hysteresis");
      }
      for (const auto& [q, k] : prio)
        if (k > 1) seen.insert("equal drive priorities");
      // Shared children: a node used by two parents.
      std::map<uint32_t, int> uses;
      for (const NodeSpec& n : p.nodes) {
        for (const CESpec& ce : n.ces) ++uses[p.resolve(ce.child, n.level)];
        for (const APESpec& a : n.apes) ++uses[p.resolve(a.child, n.level)];
      }
      for (const DriveSpec& d : p.drives) ++uses[p.resolve(d.child, 5)];
      for (const auto& [c, k] : uses)
        if (k > 1 && c >= p.actions.size()) seen.insert("shared child");
      if (p.idMode == 1) seen.insert("IDs from MAX down");
      if (p.idMode == 2) seen.insert("scattered IDs");
      for (const Step& st : s.steps) {
        if (st.type == Step::Action) seen.insert(std::string("action result ") + "FSPE"[st.b & 3]);
        if (st.type == Step::Timers) seen.insert("timers");
        if (st.type == Step::Sense) seen.insert("sense");
        if (st.type == Step::Cycle && st.a == 0) seen.insert("cycle 0");
      }
    }
    for (const char* want :
         {"OR competence", "AND competence", "action pattern", "CE priority 0", "CE priority MAX", "retry limit",
          "comparator 0", "comparator 1", "comparator 2", "comparator 3", "comparator 4", "comparator 5",
          "bad comparator", "CE hysteresis", "CE flex hysteresis", "equal CE priorities", "APE order MAX",
          "equal APE orders", "depth 0", "depth 1", "depth 2", "depth 3", "depth 4", "drive priority 0",
          "drive priority 1", "drive priority MAX", "interval", "ramp with urgency", "ramp without urgency",
          "negative drive hysteresis", "drive flex hysteresis", "equal drive priorities", "shared child",
          "IDs from MAX down", "scattered IDs", "action result S", "action result F", "action result P",
          "action result E", "timers", "sense", "cycle 0"})
      EXPECT_TRUE(seen.count(want)) << bits << "-bit plans never have: " << want;
  }
}

}  // namespace
}  // namespace instinct::prop
