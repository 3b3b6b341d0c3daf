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

      // Decision state only: counters from 0, same trace.
      model::Model lean(p.desc());
      lean.restore(model::Model::Snapshot{snap.state, {}});
      EXPECT_EQ(run(lean, after), original);
      EXPECT_EQ(lean.snapshot().state, m.snapshot().state);
    }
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
