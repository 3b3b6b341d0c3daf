// Model::snapshot() and restore(): a model restored to a snapshot runs on as
// the model did from the moment it was taken (same trace with events, same
// state), on every bundled plan and the 2016 corpus, into the same model and
// into a fresh one; without its bookkeeping the counters start at 0 and the
// trace is still the same.
#include "model_test_util.h"

using namespace instinct;
using namespace instinct::modeltest;

namespace {

std::vector<fs::path> plansToTry() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") v.push_back(e.path());
  if (fs::is_directory(INSTINCT_SHARED_PLANS)) {
    for (const auto& e : fs::recursive_directory_iterator(INSTINCT_SHARED_PLANS))
      if (e.path().extension() == ".inst" && e.path().stem().string().find("-Names") == std::string::npos)
        v.push_back(e.path());
  } else {
    std::cout << "[ note     ] the plan corpus " << INSTINCT_SHARED_PLANS << " is absent: plans/ only\n";
  }
  std::sort(v.begin(), v.end());
  return v;
}

Trace run(model::Model& m, const host::Scenario& s) {
  model::ModelTraceTarget target(m);
  host::TraceOptions o;
  o.events = true;
  Trace out;
  host::runScenario(target, s, o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

// "action ID VALUE CHECK -> S" without its CHECK; other lines as they are.
std::string withoutCheck(const std::string& line) {
  if (line.rfind("action ", 0) != 0) return line;
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w.size() == 6 ? w[0] + " " + w[1] + " " + w[2] + " " + w[4] + " " + w[5] : line;
}

TEST(ModelSnapshot, RestoreThenRunGivesTheSameTrace) {
  for (const fs::path& file : plansToTry()) {
    SCOPED_TRACE(file.string());
    host::HostPlanner<uint16_t> p;
    host::Diagnostics d;
    ASSERT_TRUE(p.loadFile(file.string(), /*lenient=*/true, d));
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const host::Scenario before = parseOrFail(makeScenario(p.desc(), seed, 40), 16);
      const host::Scenario after = parseOrFail(makeScenario(p.desc(), seed + 100, 40), 16);
      model::Model m(p.desc());
      run(m, before);
      const model::Model::Snapshot snap = m.snapshot();
      const host::PlanState stateThen = m.state();
      const Trace original = run(m, after);
      const host::PlanState stateAfter = m.state();
      ASSERT_FALSE(snap == m.snapshot()) << "the second part changed nothing; the test proves little";

      // Back into the same model.
      m.restore(snap);
      EXPECT_TRUE(m.state() == stateThen) << m.state().diff(stateThen, "restored", "then");
      EXPECT_TRUE(m.snapshot() == snap);
      EXPECT_EQ(run(m, after), original);
      EXPECT_TRUE(m.state() == stateAfter);

      // Into a fresh model of the same plan.
      model::Model fresh(p.desc());
      fresh.restore(snap);
      EXPECT_TRUE(fresh.state() == stateThen);
      EXPECT_EQ(run(fresh, after), original);

      // Without the bookkeeping: counters from 0, same trace.
      model::Model lean(p.desc());
      lean.restore(model::Model::Snapshot{snap.state, snap.world, {}});
      EXPECT_EQ(run(lean, after), original);
      EXPECT_EQ(lean.snapshot().state, m.snapshot().state);
      // Decision state only: the same decisions, so the same trace but for
      // the CHECK column of the actions.
      model::Model bare(p.desc());
      bare.restore(model::Model::Snapshot{snap.state, {}, {}});
      const Trace t = run(bare, after);
      ASSERT_EQ(t.size(), original.size());
      for (size_t i = 0; i < t.size(); ++i) EXPECT_EQ(withoutCheck(t[i]), withoutCheck(original[i]));
      EXPECT_EQ(bare.snapshot().state, m.snapshot().state);
    }
  }
}

// The layout model.h documents for Snapshot::state (the explorer relies on
// it), word by word against state().
void expectLayout(const host::PlanDesc& plan, const model::Model& m) {
  const std::vector<uint16_t> w = m.snapshot().state;
  const host::PlanState st = m.state();
  size_t i = 0;
  auto position = [&](uint32_t current) -> uint16_t {
    if (current == 0) return 0;
    const host::ElementDesc& child = *plan.find(current);
    uint16_t k = 0;
    for (const host::ElementDesc& e : plan.elements)
      if (e.kind == child.kind && e[1] == child[1]) {
        ++k;
        if (e.id() == current) return k;
      }
    return 0xFFFF;
  };
  for (const host::ElementDesc& e : plan.elements) {
    const host::ElementState& s = st.elements.at(e.id());
    switch (e.kind) {
      case Kind::Drive:
        EXPECT_EQ(w.at(i++), static_cast<uint16_t>(s.status));
        EXPECT_EQ(w.at(i++), s.priority);
        EXPECT_EQ(w.at(i++), s.runtimePriority);
        EXPECT_EQ(w.at(i++), s.intervalCounter);
        EXPECT_EQ(w.at(i++), s.rampCounter);
        EXPECT_EQ(w.at(i++), s.latched);
        break;
      case Kind::Competence:
      case Kind::ActionPattern: EXPECT_EQ(w.at(i++), position(s.current)) << e.id(); break;
      case Kind::CompetenceElement:
        EXPECT_EQ(w.at(i++), static_cast<uint16_t>(s.ceState));
        EXPECT_EQ(w.at(i++), s.retryCount);
        EXPECT_EQ(w.at(i++), s.latched);
        break;
      case Kind::ActionPatternElement: EXPECT_EQ(w.at(i++), static_cast<uint16_t>(s.apeState)); break;
      case Kind::Action: break;
    }
  }
  EXPECT_EQ(i, w.size());
}

TEST(ModelSnapshot, StateHasTheDocumentedLayout) {
  for (const fs::path& file : plansToTry()) {
    SCOPED_TRACE(file.string());
    host::HostPlanner<uint16_t> p;
    host::Diagnostics d;
    ASSERT_TRUE(p.loadFile(file.string(), /*lenient=*/true, d));
    model::Model m(p.desc());
    model::ModelTraceTarget target(m);
    host::TraceOptions o;
    uint64_t checked = 0;
    o.afterCycle = [&](uint64_t, Status) {
      if (++checked % 7 == 0) expectLayout(p.desc(), m);
    };
    host::runScenario(target, parseOrFail(makeScenario(p.desc(), 5, 200), 16), o, [](const std::string&) {});
    EXPECT_GT(checked, 0u);
  }
}

TEST(ModelSnapshot, ASnapshotOfAnotherPlanIsRefused) {
  host::HostPlanner<uint8_t> a, b;
  host::Diagnostics d;
  ASSERT_TRUE(a.loadText("R I 0 0 0 0 1 1\nA D 1 2 1 0 0 4 0 0 0 0 0 0\nA A 2 1 0\n", "a.inst", false, d));
  ASSERT_TRUE(b.loadText("R I 0 0 0 0 2 1\nA D 1 3 1 0 0 4 0 0 0 0 0 0\nA D 2 3 1 0 0 4 0 0 0 0 0 0\nA A 3 1 0\n",
                         "b.inst", false, d));
  model::Model ma(a.desc()), mb(b.desc());
  EXPECT_THROW(ma.restore(mb.snapshot()), std::invalid_argument);
  EXPECT_THROW(mb.restore(ma.snapshot()), std::invalid_argument);
  EXPECT_NO_THROW(ma.restore(ma.snapshot()));
}

}  // namespace
