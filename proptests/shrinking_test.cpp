// The generators shrink: deliberately false properties ("no plan ever ...")
// are run with fixed seeds and a silent listener, and the counterexample
// RapidCheck ends with must be a tiny plan and a short scenario. Also the
// generators reach what they should: every kind, comparator and edge value.
#include <algorithm>
#include <set>
#include <map>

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
    const Generated g = *genCase(bits);
    const PlanSpec& plan = g.plan;
    const ScenarioSpec& scenario = g.scenario;
    std::string error;
    std::unique_ptr<LoadedCore> core = loadCore(plan, error);
    RC_ASSERT(core != nullptr);
    host::Scenario s;
    RC_ASSERT(parseScenarioSpec(plan, scenario, s, error));
    const Observation obs = core->run(s, true);
    const PlanIndex ix(core->desc());
    if (!holds(ix, obs)) {
      last = Shrunk{true, elementCount(plan), scenario.steps.size(), planText(plan), scenarioText(plan, scenario)};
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

// Fixed seeds per ID width; a reduced budget (sanitizer builds) runs the
// first seed of the 8-bit width only.
std::vector<std::pair<int, uint64_t>> runs(std::initializer_list<uint64_t> seeds) {
  std::vector<std::pair<int, uint64_t>> out;
  const bool reduced = budget(100) < 100;
  for (int bits : {8, 16})
    for (uint64_t seed : seeds)
      if (!reduced || out.empty()) out.push_back({bits, seed});
  return out;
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
  for (const auto& [bits, seed] : runs({1, 2, 3}))
      expectTiny(shrinkFalsehood(bits, seed, [](const PlanIndex&, const Observation& o) {
                   return !anyEvent(o, Event::Success, Kind::ActionPattern);
                 }),
                 4, 1);
}

// A CE absorbs a failure (retries): drive, competence, CE, action; one
// failing action and one cycle.
TEST(Shrinking, AbsorbedRetryShrinksToFourElements) {
  for (const auto& [bits, seed] : runs({4, 5, 6}))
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
  for (const auto& [bits, seed] : runs({7, 8, 9}))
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

// A competence three levels deep succeeds: drive, three competences with one
// CE each, one action.
TEST(Shrinking, DeepSuccessShrinksToEightElements) {
  for (const auto& [bits, seed] : runs({10, 11, 12}))
      expectTiny(shrinkFalsehood(bits, seed, [](const PlanIndex& ix, const Observation& o) {
                   for (const CycleObs& c : o.cycles)
                     for (uint32_t comp : ix.competences()) {
                       if (resultOf(c, comp) != SUCCESS) continue;
                       // Depth: competences above it on the path of this cycle.
                       int depth = 0;
                       for (const Ev& e : c.evs)
                         if (e.type == Ev::Monitor && e.m.event == Event::Executed &&
                             e.m.kind == Kind::Competence)
                           ++depth;
                       if (depth >= 3) return false;
                     }
                   return true;
                 }),
                 8, 1);
}

// Generated plans reach every kind, comparator, mode and edge value.
TEST(Generators, ReachEveryKindFieldAndEdge) {
  // Generation is deterministic for fixed seeds, so a reduced-budget build
  // (sanitizers, where this takes a minute) would only repeat the result.
  if (budget(100) < 100) GTEST_SKIP() << "generator coverage is checked by the full-budget build";
  for (int bits : {8, 16}) {
    const uint32_t max = bits == 8 ? 0xFFu : 0xFFFFu;
    std::set<std::string> seen;
    for (int i = 0; i < 1500; ++i) {
      const PlanSpec p = genPlan(bits)(rc::Random(static_cast<uint64_t>(i) * 7919u + 17u), i % 101).value();
      const ScenarioSpec s = genScenario(bits)(rc::Random(static_cast<uint64_t>(i) + 99u), i % 101).value();
      std::string error;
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
      host::Scenario sc;
      ASSERT_TRUE(parseScenarioSpec(p, s, sc, error)) << error;
      std::map<int32_t, std::set<int64_t>> thresholds;  // sense ID -> t - h - 1 ... t + h + 1 seen
      for (const host::Directive& d : sc.directives) {
        if (d.type == host::Directive::Action) seen.insert(std::string("action result ") + "FSPE"[d.b & 3]);
        if (d.type == host::Directive::Timers) seen.insert(d.a > 3 ? "timers > 3" : "timers");
        if (d.type == host::Directive::Cycle && d.a == 0) seen.insert("cycle 0");
        if (d.type != host::Directive::Sense) continue;
        seen.insert("sense");
        for (const DriveSpec& dr : p.drives) {
          const ReleaserSpec& r = dr.releaser;
          if (p.senseOf(r) != d.a || r.hysteresis <= 0) continue;
          if (d.b == r.value - r.hysteresis - 1) seen.insert("sense t-h-1");
          if (d.b == r.value - r.hysteresis) seen.insert("sense t-h");
          if (d.b == r.value + 1) seen.insert("sense t+1");
          if (d.b == r.value + r.hysteresis + 1) seen.insert("sense t+h+1");
        }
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
          "action result E", "timers", "timers > 3", "sense", "sense t-h-1", "sense t-h", "sense t+1", "sense t+h+1",
          "cycle 0"})
      EXPECT_TRUE(seen.count(want)) << bits << "-bit plans never have: " << want;
  }
}

}  // namespace
}  // namespace instinct::prop
