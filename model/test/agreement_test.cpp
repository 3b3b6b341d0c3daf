// The model against the core on real plans: every bundled plan
// (plans/*.inst) under its own scenario and under made-up ones, and every
// .inst of the 2016 corpus (INSTINCT_SHARED_PLANS) under made-up scenarios
// of a few thousand cycles. The traces must be identical with events off and
// on, and the runtime state (host::PlanState) equal after every cycle.
#include "model_test_util.h"

using namespace instinct;
using namespace instinct::modeltest;

namespace {

const fs::path kBundled = INSTINCT_PLANS;
const fs::path kCorpus = INSTINCT_SHARED_PLANS;
constexpr uint64_t kCorpusCycles = 4000;
constexpr uint64_t kBundledCycles = 2000;

std::vector<fs::path> filesUnder(const fs::path& dir, const std::string& ext, bool recursive) {
  std::vector<fs::path> out;
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  } else {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

template <class Id>
bool loadsAs(const std::string& text, bool lenient, host::PlanDesc* desc = nullptr) {
  host::HostPlanner<Id> p;
  host::Diagnostics d;
  const bool ok = p.loadText(text, "plan.inst", lenient, d);
  if (ok && desc) *desc = p.desc();
  return ok;
}

// How a corpus file loads: the narrowest ID width, strictly when it can.
struct LoadMode {
  bool loads = false;
  int bits = 8;
  bool lenient = false;
};

LoadMode loadModeOf(const std::string& text) {
  for (bool lenient : {false, true}) {
    if (loadsAs<uint8_t>(text, lenient)) return {true, 8, lenient};
    if (loadsAs<uint16_t>(text, lenient)) return {true, 16, lenient};
  }
  return {};
}

template <class Id>
void agreeUnderMadeUpScenario(const std::string& text, bool lenient, uint64_t seed, uint64_t cycles,
                              const std::string& what) {
  host::PlanDesc desc;
  ASSERT_TRUE(loadsAs<Id>(text, lenient, &desc));
  const std::string scenario = makeScenario(desc, seed, cycles);
  ASSERT_EQ(scenario, makeScenario(desc, seed, cycles)) << "makeScenario is not deterministic";
  const host::Scenario s = parseOrFail(scenario, IdTraits<Id>::kBits);
  ASSERT_EQ(s.cycles(), cycles);
  expectAgreement<Id>(text, lenient, s, what);
}

}  // namespace

TEST(Model_Bundled, EveryBundledPlanAgreesWithTheCoreUnderItsScenario) {
  const auto plans = filesUnder(kBundled, ".inst", false);
  ASSERT_FALSE(plans.empty()) << "no plan in " << kBundled;
  for (const fs::path& plan : plans) {
    fs::path scenarioFile = plan;
    scenarioFile.replace_extension(".scenario");
    ASSERT_TRUE(fs::exists(scenarioFile)) << plan << " has no scenario";
    const std::string text = readFile(plan);
    const host::Scenario s = parseOrFail(readFile(scenarioFile), 8);
    ASSERT_GT(s.cycles(), 0u) << scenarioFile;
    expectAgreement<uint8_t>(text, false, s, plan.filename().string());
  }
}

TEST(Model_Bundled, EveryBundledPlanAgreesWithTheCoreUnderMadeUpScenarios) {
  for (const fs::path& plan : filesUnder(kBundled, ".inst", false)) {
    const std::string text = readFile(plan);
    for (uint64_t seed : {1u, 2u, 3u})
      agreeUnderMadeUpScenario<uint8_t>(text, false, seed, kBundledCycles,
                                        plan.filename().string() + " seed " + std::to_string(seed));
  }
}

TEST(Model_Corpus, EveryRealPlanAgreesWithTheCoreUnderMadeUpScenarios) {
  if (!fs::is_directory(kCorpus))
    GTEST_SKIP() << "the 2016 plan folder " << kCorpus.string() << " is absent: nothing to compare on";
  int plans = 0;
  for (const fs::path& file : filesUnder(kCorpus, ".inst", true)) {
    const std::string name = fs::relative(file, kCorpus).string();
    const std::string text = readFile(file);
    const LoadMode m = loadModeOf(text);
    if (!m.loads) {
      // Only a names file (r5/Plan6-Names.inst) may load as no plan at all.
      host::Names names;
      host::Diagnostics d;
      EXPECT_TRUE(host::loadNamesFile(file.string(), 16, names, d) && !names.empty())
          << name << " loads neither as a plan nor as names";
      std::cout << "[ model    ] " << name << ": names only, nothing to run\n";
      continue;
    }
    ++plans;
    const uint64_t seed = 2016 + static_cast<uint64_t>(text.size());
    const std::string what = name + " (" + std::to_string(m.bits) + "-bit IDs" + (m.lenient ? ", lenient" : "") + ")";
    if (m.bits == 8)
      agreeUnderMadeUpScenario<uint8_t>(text, m.lenient, seed, kCorpusCycles, what);
    else
      agreeUnderMadeUpScenario<uint16_t>(text, m.lenient, seed, kCorpusCycles, what);
    std::cout << "[ model    ] " << what << ": " << kCorpusCycles << " cycles agree\n";
  }
  EXPECT_GT(plans, 0) << "no plan in " << kCorpus.string();
}

// DiaMonitorPlan3 needs 16-bit IDs (a priority of 600) and lenient loading
// (three stray lines); the general test above finds that out by itself, this
// one says it.
TEST(Model_Corpus, MonitorPlanRunsWith16BitIdsLeniently) {
  const fs::path file = kCorpus / "robotworld/DiaMonitorPlan3.inst";
  if (!fs::exists(file)) GTEST_SKIP() << file.string() << " is absent";
  const LoadMode m = loadModeOf(readFile(file));
  ASSERT_TRUE(m.loads);
  EXPECT_EQ(m.bits, 16);
  EXPECT_TRUE(m.lenient);
  agreeUnderMadeUpScenario<uint16_t>(readFile(file), true, 77, 1000, "DiaMonitorPlan3 seed 77");
}

// §2: the counters wrap at 16 bits, on both.
TEST(Model_Bundled, CountersWrapLikeTheCore) {
  const std::string text = readFile(kBundled / "frequency.inst");
  const host::Scenario s = parseOrFail("cycle 70000\n", 8);
  const SideBySide r = runSideBySide<uint8_t>(text, false, s, false);
  EXPECT_TRUE(r.core == r.model) << firstDifference(r.core, r.model);
  EXPECT_EQ(r.stateMismatchCycle, 0u) << r.stateDiff;
}
