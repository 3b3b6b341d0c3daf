// instinct check --explore (host/explore.h): small plans written here that
// prove and refute each property, their counterexamples replayed on the
// model and on the core, the value classes, the state limit, agreement with
// part 2's dead elements, every bundled and corpus plan, and the tool.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "instinct/host/check.h"
#include "instinct/host/explore.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "instinct/model/model.h"
#include "shell_run.h"

using namespace instinct;
using namespace instinct::host;
namespace fs = std::filesystem;

namespace {

// The state limit for the corpus: Plan6 and DiaPlan3 do not finish in it
// (they end incomplete), and a sanitizer build is many times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr size_t kCorpusStates = 2000;
constexpr uint32_t kMadeUpPlans = 15;
constexpr size_t kMadeUpStates = 2000;
#else
constexpr size_t kCorpusStates = 20000;
constexpr uint32_t kMadeUpPlans = 60;
constexpr size_t kMadeUpStates = 20000;
#endif

ExploreReport exploreText(const std::string& plan, const std::vector<std::string>& properties = {},
                          size_t maxStates = 100000, const std::string& dir = "", int idBits = 8) {
  ExploreRequest rq;
  rq.planFile = "test.inst";
  rq.planText = plan;
  rq.idBits = idBits;
  rq.properties = properties;
  rq.options.maxStates = maxStates;
  rq.counterexampleDir = dir;
  return explorePlan(rq);
}

const PropertyResult& result(const ExploreReport& r, const std::string& text) {
  for (const PropertyResult& p : r.exploration.results)
    if (p.property.text == text) return p;
  static PropertyResult none;
  ADD_FAILURE() << "no result for " << text;
  return none;
}
const PropertyResult& builtIn(const ExploreReport& r, Property::Type t) {
  for (const PropertyResult& p : r.exploration.results)
    if (p.property.type == t) return p;
  static PropertyResult none;
  ADD_FAILURE() << "no built-in result";
  return none;
}
bool hasFinding(const ExploreReport& r, const std::string& rule, uint32_t element = 0) {
  return std::any_of(r.findings.begin(), r.findings.end(),
                     [&](const Finding& f) { return f.rule == rule && (element == 0 || f.element == element); });
}
std::set<uint32_t> deadOf(const ExploreReport& r) {
  return std::set<uint32_t>(r.exploration.neverRun.begin(), r.exploration.neverRun.end());
}

// One cycle of a replayed trace: its lines, and the world in force.
struct ReplayCycle {
  std::vector<std::string> lines;
  std::map<uint32_t, int16_t> senses;  // as the scenario set them (others 0)
};

// The scenario's trace, cycle by cycle, with events, on the model or the core.
std::vector<ReplayCycle> replay(const std::string& planText, const std::string& scenarioText, bool model) {
  HostPlanner<uint8_t> planner;
  Diagnostics d;
  EXPECT_TRUE(planner.loadText(planText, "test.inst", false, d));
  Scenario scenario;
  EXPECT_TRUE(parseScenario(scenarioText, "counterexample.scn", 8, scenario, d)) << (d.empty() ? "" : d[0].str());
  std::vector<ReplayCycle> cycles;
  std::map<uint32_t, int16_t> world;
  // The world at each cycle, from the directives.
  std::vector<std::map<uint32_t, int16_t>> worlds;
  for (const Directive& x : scenario.directives) {
    if (x.type == Directive::Sense) world[x.a] = static_cast<int16_t>(x.b);
    if (x.type == Directive::Cycle)
      for (uint32_t k = 0; k < x.a; ++k) worlds.push_back(world);
  }
  auto collect = [&](const std::string& line) {
    if (line.rfind("cycle ", 0) == 0) {
      cycles.emplace_back();
      cycles.back().senses = worlds.at(cycles.size() - 1);
    }
    if (!cycles.empty()) cycles.back().lines.push_back(line);
  };
  TraceOptions o;
  o.events = true;
  if (model) {
    model::Model m(planner.desc());
    model::ModelTraceTarget target(m);
    runScenario(target, scenario, o, collect);
  } else {
    CoreTraceTarget<HostPlanner<uint8_t>> target(planner);
    runScenario(target, scenario, o, collect);
  }
  return cycles;
}

bool hasLine(const ReplayCycle& c, const std::string& prefix) {
  return std::any_of(c.lines.begin(), c.lines.end(), [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
}
bool hasExact(const ReplayCycle& c, const std::string& line) {
  return std::find(c.lines.begin(), c.lines.end(), line) != c.lines.end();
}
std::string joined(const std::vector<ReplayCycle>& cs) {
  std::string s;
  for (const ReplayCycle& c : cs)
    for (const std::string& l : c.lines) s += l + "\n";
  return s;
}

// Writes the path of r as a scenario and replays it on both engines.
template <class Check>
void replayBoth(const std::string& plan, const PropertyResult& r, Check check) {
  ASSERT_FALSE(r.path.empty());
  const std::string scn = pathScenario(r, "test.inst");
  for (bool model : {true, false}) {
    SCOPED_TRACE(model ? "replayed on the model" : "replayed on the core");
    const std::vector<ReplayCycle> cycles = replay(plan, scn, model);
    ASSERT_EQ(cycles.size(), r.path.size()) << scn;
    check(cycles);
  }
}

// --- plans ------------------------------------------------------------------

const std::string kRoom = "R I 5 10 5 10 5 10\n";

// A drive that always runs a two-step pattern: nothing can go wrong.
const std::string kClean = kRoom +
                           "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
                           "A P 10\n"
                           "A L 11 10 20 1\n"
                           "A L 12 10 21 2\n"
                           "A A 20 1 0\n"
                           "A A 21 2 0\n";

// Drive 1 (sense 1 > 5) runs a pattern whose only APE has order 255: it is
// never found, and the pattern returns ERROR (SPEC §8 quirk). Drive 2 runs
// otherwise.
const std::string kPlannerError = kRoom +
                                  "A D 1 10 2 0 1 2 5 0 0 0 0 0\n"
                                  "A D 2 21 1 0 0 4 0 0 0 0 0 0\n"
                                  "A P 10\n"
                                  "A L 11 10 20 255\n"
                                  "A A 20 1 0\n"
                                  "A A 21 2 0\n";

// Drive 1 (sense 1 > 5) always runs its action; drive 2 (sense 1 > 10) is
// looked at only when drive 1 is not released, so never: dead by guards
// that contradict across drives, which part 2 does not see.
std::string guardedDrives(int drive2Comparator, int drive2Value) {
  return kRoom + "A D 1 20 2 0 1 2 5 0 0 0 0 0\n" + "A D 2 21 1 0 1 " + std::to_string(drive2Comparator) + " " +
         std::to_string(drive2Value) + " 0 0 0 0 0\n" +
         "A A 20 1 0\n"
         "A A 21 2 0\n";
}

// A competence under drive 1 (sense 1 > 10) whose CE needs sense 1 < 5:
// part 2's W250 (contradictory guard); its action is dead too.
const std::string kContradictoryCE = kRoom +
                                     "A D 1 10 2 0 1 2 10 0 0 0 0 0\n"
                                     "A D 2 22 1 0 0 4 0 0 0 0 0 0\n"
                                     "A C 10 0\n"
                                     "A E 11 10 20 2 0 1 3 5 0 0\n"
                                     "A E 12 10 21 1 0 0 4 0 0 0\n"
                                     "A A 20 1 0\n"
                                     "A A 21 2 0\n"
                                     "A A 22 3 0\n";

// Action 30 (actionID 3) runs only under a CE that needs sense 1 > 5.
const std::string kGuardedAction = kRoom +
                                   "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
                                   "A C 10 1\n"
                                   "A E 11 10 30 2 0 1 2 5 0 0\n"
                                   "A E 12 10 31 1 0 0 4 0 0 0\n"
                                   "A A 30 3 0\n"
                                   "A A 31 4 0\n"
                                   "PELEM Act=30\n"
                                   "RSENSE Light=1\n"
                                   "RACTION Shine=3\n";

// Drive 1 (sense 1 > 0, priority 2) preempts drive 2 (sense 2 > 0).
const std::string kStarving = kRoom +
                              "A D 1 20 2 0 1 2 0 0 0 0 0 0\n"
                              "A D 2 21 1 0 2 2 0 0 0 0 0 0\n"
                              "A A 20 1 0\n"
                              "A A 21 2 0\n"
                              "PELEM Top=1\n"
                              "PELEM Low=2\n";

// Drive 1: sense 1 < 20 with hysteresis -10 (a Drive's hysteresis is
// signed, SPEC §1): once latched, it releases only below 10. Its pattern
// keeps it running after the first step. Drive 2 (sense 1 > 5) puts 5 among
// the points. Only a value in 10..19 while drive 1 is latched stops it while
// its releaser (without hysteresis) holds: the classes must hold the edge
// t + h = 10, for 6 (the value between 5 and 20) would not do.
const std::string kEdge = kRoom +
                          "A D 1 10 2 0 1 3 20 -10 0 0 0 0\n"
                          "A D 2 22 1 0 1 2 5 0 0 0 0 0\n"
                          "A P 10\n"
                          "A L 11 10 20 1\n"
                          "A L 12 10 21 2\n"
                          "A A 20 1 0\n"
                          "A A 21 2 0\n"
                          "A A 22 3 0\n";

// --- built-in properties ------------------------------------------------------

TEST(Explore, ProvesNoPlannerErrorAndTheBounds) {
  const ExploreReport r = exploreText(kClean);
  ASSERT_TRUE(r.ran);
  EXPECT_TRUE(r.exploration.complete);
  for (const PropertyResult& p : r.exploration.results) EXPECT_EQ(p.verdict, Verdict::Proved) << p.property.text;
  EXPECT_TRUE(r.exploration.neverRun.empty());
  EXPECT_TRUE(r.findings.empty());
}

TEST(Explore, RefutesNoPlannerErrorWithAReplayableCounterexample) {
  const ExploreReport r = exploreText(kPlannerError);
  ASSERT_TRUE(r.ran);
  const PropertyResult& p = builtIn(r, Property::NoPlannerError);
  EXPECT_EQ(p.verdict, Verdict::Refuted);
  EXPECT_EQ(p.element, 10u) << "the error starts at the pattern";
  EXPECT_TRUE(hasFinding(r, "E301", 10));
  EXPECT_EQ(p.path.size(), 1u) << "breadth first: the shortest path";
  replayBoth(kPlannerError, p, [](const std::vector<ReplayCycle>& cycles) {
    const ReplayCycle& last = cycles.back();
    EXPECT_TRUE(hasLine(last, "result E")) << joined(cycles);
    for (const std::string& l : last.lines)
      EXPECT_FALSE(l.rfind("action ", 0) == 0 && l.back() == 'E') << "an action returned ERROR: " << l;
    EXPECT_GT(last.senses.at(1), 5);
  });
  // The other built-ins still hold.
  EXPECT_EQ(builtIn(r, Property::SenseReadBound).verdict, Verdict::Proved);
  EXPECT_EQ(builtIn(r, Property::NestingBound).verdict, Verdict::Proved);
}

TEST(Explore, AnActionErrorIsNoPlannerError) {
  // kClean's actions may return ERROR, and the drive then does: allowed.
  const ExploreReport r = exploreText(kClean);
  EXPECT_EQ(builtIn(r, Property::NoPlannerError).verdict, Verdict::Proved);
}

// The bound properties can fail: one below planBounds, each is refuted on
// a plan that reaches its bound, and the replay shows the cycle beyond it.
TEST(Explore, BoundsOneBelowAreRefuted) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(p.loadText(kGuardedAction, "test.inst", false, d));
  std::vector<Property> lowered = builtInProperties(p.desc());
  lowered.erase(lowered.begin());  // keep the three bounds
  for (Property& b : lowered) {
    ASSERT_GT(b.bound, 0u);
    b.bound -= 1;
    b.text += " minus one";
  }
  const Exploration x = explore(p.desc(), lowered, ExploreOptions());
  ASSERT_TRUE(x.complete);
  for (size_t i = 4; i < x.results.size(); ++i) {
    const PropertyResult& r = x.results[i];
    SCOPED_TRACE(r.property.text);
    EXPECT_EQ(x.results[i - 3].verdict, Verdict::Proved) << "the bound itself holds";
    ASSERT_EQ(r.verdict, Verdict::Refuted);
    replayBoth(kGuardedAction, r, [&](const std::vector<ReplayCycle>& cycles) {
      size_t reads = 0, calls = 0;
      for (const std::string& l : cycles.back().lines) {
        reads += l.rfind("sense ", 0) == 0;
        calls += l.rfind("action ", 0) == 0;
      }
      if (r.property.type == Property::SenseReadBound) {
        EXPECT_GT(reads, r.property.bound) << joined(cycles);
      } else if (r.property.type == Property::ActionCallBound) {
        EXPECT_GT(calls, r.property.bound) << joined(cycles);
      } else {
        EXPECT_TRUE(hasExact(cycles.back(), "event executed 10")) << joined(cycles);
      }
    });
  }
}

// --- dead code ------------------------------------------------------------------

TEST(Explore, ProvesADriveDeadByContradictoryGuardsAndItsTwinAlive) {
  const std::string dead = guardedDrives(CMP_GT, 10), alive = guardedDrives(CMP_LT, 3);
  const ExploreReport r = exploreText(dead, {"drive 2 can run"});
  ASSERT_TRUE(r.exploration.complete);
  EXPECT_EQ(deadOf(r), (std::set<uint32_t>{2, 21}));
  EXPECT_TRUE(hasFinding(r, "W301", 2));
  EXPECT_TRUE(hasFinding(r, "W301", 21));
  EXPECT_EQ(result(r, "drive 2 can run").verdict, Verdict::Refuted);
  EXPECT_TRUE(hasFinding(r, "E303"));
  // Part 2 reasons per path, not across drives: it finds nothing here.
  CheckRequest rq;
  rq.planFile = "test.inst";
  rq.planText = dead;
  for (const Finding& f : checkPlan(rq)) EXPECT_NE(f.element, 2u) << f.rule << " " << f.message;

  const ExploreReport twin = exploreText(alive, {"drive 2 can run"});
  ASSERT_TRUE(twin.exploration.complete);
  EXPECT_TRUE(twin.exploration.neverRun.empty());
  EXPECT_FALSE(hasFinding(twin, "W301"));
  const PropertyResult& w = result(twin, "drive 2 can run");
  EXPECT_EQ(w.verdict, Verdict::Proved);
  replayBoth(alive, w, [](const std::vector<ReplayCycle>& cycles) {
    EXPECT_TRUE(hasExact(cycles.back(), "event executed 2")) << joined(cycles);
  });
}

TEST(Explore, AgreesWithPart2OnAContradictoryCE) {
  const ExploreReport r = exploreText(kContradictoryCE);
  ASSERT_TRUE(r.exploration.complete);
  CheckRequest rq;
  rq.planFile = "test.inst";
  rq.planText = kContradictoryCE;
  const std::vector<Finding> part2 = checkPlan(rq);
  ASSERT_TRUE(std::any_of(part2.begin(), part2.end(), [](const Finding& f) { return f.rule == "W250" && f.element == 11; }));
  EXPECT_EQ(deadOf(r), (std::set<uint32_t>{11, 20}));
  // "X can run" for any kind of element.
  const ExploreReport q = exploreText(kContradictoryCE, {"ce 11 can run", "action 20 can run", "ce 12 can run",
                                                         "competence 10 can run", "element 22 can run"});
  EXPECT_EQ(result(q, "ce 11 can run").verdict, Verdict::Refuted);
  EXPECT_TRUE(hasFinding(q, "E303", 11));
  EXPECT_EQ(result(q, "action 20 can run").verdict, Verdict::Refuted);
  EXPECT_EQ(result(q, "competence 10 can run").verdict, Verdict::Proved);
  EXPECT_EQ(result(q, "element 22 can run").verdict, Verdict::Proved);
  const PropertyResult& w = result(q, "ce 12 can run");
  ASSERT_EQ(w.verdict, Verdict::Proved);
  replayBoth(kContradictoryCE, w, [](const std::vector<ReplayCycle>& cycles) {
    EXPECT_TRUE(hasExact(cycles.back(), "event executed 12")) << joined(cycles);
  });
  EXPECT_FALSE(exploreText(kContradictoryCE, {"ce 1 can run"}).ran) << "1 is a drive";
}

// Every quirk of part 2 that makes an element dead, in one plan.
const std::string kQuirks = kRoom +
                            "A D 1 10 2 0 0 4 0 0 0 0 0 0\n"   // TR -> C10
                            "A D 2 20 0 0 0 4 0 0 0 0 0 0\n"   // priority 0 (W201)
                            "A C 10 1\n"
                            "A E 11 10 30 0 0 0 4 0 0 0\n"     // priority 0 (W202)
                            "A E 12 10 21 2 0 0 5 0 0 0\n"     // FL (W211)
                            "A E 13 10 40 1 0 0 4 0 0 0\n"
                            "A P 30\n"
                            "A L 31 30 22 1\n"
                            "A P 40\n"
                            "A L 41 40 23 1\n"
                            "A L 42 40 24 255\n"               // order 255 (W204)
                            "A A 20 1 0\nA A 21 2 0\nA A 22 3 0\nA A 23 4 0\nA A 24 5 0\n"
                            "A A 25 6 0\n";                    // no one's child (W210)

// Every element part 2 calls dead is proved dead by a complete exploration
// (part 2 is sound, or one of the two is wrong), on the plans above and
// every bundled plan that explores completely.
TEST(Explore, ProvesDeadWhatPart2CallsDead) {
  std::vector<std::pair<std::string, std::string>> plans = {{"quirks", kQuirks},
                                                            {"contradictory CE", kContradictoryCE}};
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") {
      std::ifstream in(e.path());
      std::stringstream text;
      text << in.rdbuf();
      plans.push_back({e.path().string(), text.str()});
    }
  size_t compared = 0;
  for (const auto& [name, text] : plans) {
    SCOPED_TRACE(name);
    const ExploreReport r = exploreText(text);
    ASSERT_TRUE(r.ran);
    ASSERT_TRUE(r.exploration.complete);
    HostPlanner<uint8_t> p;
    Diagnostics d;
    ASSERT_TRUE(p.loadText(text, name, false, d));
    CheckRequest rq;
    rq.planFile = name;
    rq.planText = text;
    const std::set<uint32_t> dead = deadOf(r);
    for (const Finding& f : checkPlan(rq)) {
      static const std::set<std::string> kDead = {"W202", "W204", "W210", "W211", "W250"};
      const ElementDesc* e = f.element ? p.desc().find(f.element) : nullptr;
      const bool deadDrive = f.rule == "W201" && e && (*e)[drive_field::rampInterval] == 0;
      if (!kDead.count(f.rule) && !deadDrive) continue;
      ++compared;
      EXPECT_TRUE(dead.count(f.element)) << f.rule << " " << f.message;
    }
  }
  std::cout << "[ explore  ] " << compared << " part 2 dead findings, each proved dead\n";
  EXPECT_GE(compared, 6u);
  EXPECT_EQ(deadOf(exploreText(kQuirks)), (std::set<uint32_t>{2, 11, 12, 20, 21, 22, 24, 25, 30, 31, 42}));
}

// Stronger than part 2: in the R5's Plan1, CE FS1 (sense 11 < 240, band 10)
// sits under a CE that needs sense 11 > 250 (band 10). The bands overlap,
// so part 2's interval reasoning lets it live; but FS1 can only latch after
// it released once, which needs the value below 240 while its guard needs
// it above 240.
TEST(Explore, ProvesPlan1sFS1DeadWherePart2CannotSay) {
  const fs::path file = fs::path(INSTINCT_SHARED_PLANS) / "r5" / "Plan1.inst";
  if (!fs::exists(file)) {
    std::cout << "[ note     ] " << file << " is absent: skipped\n";
    GTEST_SKIP();
  }
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const ExploreReport r = exploreText(text.str());
  ASSERT_TRUE(r.exploration.complete);
  EXPECT_EQ(deadOf(r), (std::set<uint32_t>{16, 20}));  // FS1 and its action
  CheckRequest rq;
  rq.planFile = file.string();
  rq.planText = text.str();
  for (const Finding& f : checkPlan(rq)) EXPECT_NE(f.element, 20u) << f.rule;
}

// --- user properties ------------------------------------------------------------

TEST(Explore, ActionNeverRunsWhileSense) {
  // Act runs only when Light > 5: never while Light < 3 (by names), but
  // while Light < 8 it can (by numbers: the action ID, the sense ID).
  const ExploreReport r = exploreText(kGuardedAction, {"action Act never runs while sense Light < 3",
                                                       "action Shine never runs while sense 1 <= 5",
                                                       "action 3 never runs while sense 1 < 8"});
  ASSERT_TRUE(r.exploration.complete);
  EXPECT_EQ(result(r, "action Act never runs while sense Light < 3").verdict, Verdict::Proved);
  EXPECT_EQ(result(r, "action Shine never runs while sense 1 <= 5").verdict, Verdict::Proved);
  const PropertyResult& p = result(r, "action 3 never runs while sense 1 < 8");
  EXPECT_EQ(p.verdict, Verdict::Refuted);
  EXPECT_EQ(p.element, 30u);
  replayBoth(kGuardedAction, p, [](const std::vector<ReplayCycle>& cycles) {
    const ReplayCycle& last = cycles.back();
    EXPECT_TRUE(hasLine(last, "action 3 ")) << joined(cycles);
    EXPECT_LT(last.senses.count(1) ? last.senses.at(1) : 0, 8);
  });
}

TEST(Explore, WheneverTheReleaserHoldsTheDriveRuns) {
  const ExploreReport r = exploreText(kStarving, {"whenever drive Top's releaser holds for 1 cycles, Top runs",
                                                  "whenever drive Low's releaser holds for 3 cycles, Low runs"});
  ASSERT_TRUE(r.exploration.complete);
  EXPECT_EQ(result(r, "whenever drive Top's releaser holds for 1 cycles, Top runs").verdict, Verdict::Proved);
  const PropertyResult& p = result(r, "whenever drive Low's releaser holds for 3 cycles, Low runs");
  EXPECT_EQ(p.verdict, Verdict::Refuted);
  EXPECT_EQ(p.path.size(), 3u);
  replayBoth(kStarving, p, [](const std::vector<ReplayCycle>& cycles) {
    for (const ReplayCycle& c : cycles) {
      EXPECT_GT(c.senses.count(2) ? c.senses.at(2) : 0, 0) << "drive 2's releaser holds";
      EXPECT_FALSE(hasExact(c, "event executed 2")) << joined(cycles);
    }
  });
}

TEST(Explore, ClassesHoldTheHysteresisEdge) {
  const ExploreReport r = exploreText(kEdge, {"whenever drive 1's releaser holds for 1 cycles, 1 runs"});
  ASSERT_TRUE(r.exploration.complete);
  const std::vector<int16_t>& c = r.exploration.classes.at(1);
  EXPECT_EQ(c, (std::vector<int16_t>{4, 5, 6, 10, 11, 20, 21}));
  const PropertyResult& p = result(r, "whenever drive 1's releaser holds for 1 cycles, 1 runs");
  ASSERT_EQ(p.verdict, Verdict::Refuted);
  ASSERT_EQ(p.path.size(), 2u);
  replayBoth(kEdge, p, [](const std::vector<ReplayCycle>& cycles) {
    const int16_t v = cycles.back().senses.at(1);
    EXPECT_TRUE(v >= 10 && v < 20) << v;
    EXPECT_FALSE(hasExact(cycles.back(), "event executed 1")) << joined(cycles);
    EXPECT_TRUE(hasExact(cycles.front(), "event executed 1")) << joined(cycles);
  });
}

TEST(Explore, ValueClasses) {
  // sense 1: GT 10 h 3 fh 5 (edges 7 and 5); sense 2: LT 32767 h 5
  // (saturates); sense 3: EQ -32768; sense 4: only a bad comparator.
  const ExploreReport r = exploreText(kRoom +
                                      "A D 1 20 4 0 1 2 10 3 5 0 0 0\n"
                                      "A D 2 20 3 0 2 3 32767 5 0 0 0 0\n"
                                      "A D 3 20 2 0 3 0 -32768 0 0 0 0 0\n"
                                      "A D 4 20 1 0 4 9 0 0 0 0 0 0\n"
                                      "A A 20 1 0\n");
  const auto& c = r.exploration.classes;
  EXPECT_EQ(c.at(1), (std::vector<int16_t>{4, 5, 6, 7, 8, 10, 11}));
  EXPECT_EQ(c.at(2), (std::vector<int16_t>{32766, 32767}));
  EXPECT_EQ(c.at(3), (std::vector<int16_t>{-32768, -32767}));
  EXPECT_EQ(c.at(4), (std::vector<int16_t>{0}));
}

TEST(Explore, TheStateLimitGivesIncomplete) {
  std::ifstream in(fs::path(INSTINCT_PLANS) / "ramping.inst");
  std::stringstream text;
  text << in.rdbuf();
  const ExploreReport r = exploreText(text.str(), {"drive 999 can run"}, 100);
  ASSERT_FALSE(r.ran) << "drive 999 is no drive";
  const ExploreReport limited = exploreText(text.str(), {}, 100);
  ASSERT_TRUE(limited.ran);
  EXPECT_FALSE(limited.exploration.complete);
  EXPECT_EQ(limited.exploration.states, 100u);
  for (const PropertyResult& p : limited.exploration.results) EXPECT_EQ(p.verdict, Verdict::Incomplete);
  EXPECT_TRUE(hasFinding(limited, "W302"));
  EXPECT_FALSE(hasFinding(limited, "W301"));
  EXPECT_TRUE(limited.exploration.neverRun.empty());
  EXPECT_GT(limited.exploration.depthChecked, 0u);
  EXPECT_EQ(exploreText(text.str(), {}, 1).exploration.depthChecked, 0u) << "one state: no path checked in full";
  // Bounded model checking: a violation 3 cycles deep is found once every
  // path of 3 cycles is checked, and not before.
  for (size_t limit = 1; limit < 40; ++limit) {
    const ExploreReport k = exploreText(kStarving, {"whenever drive Low's releaser holds for 3 cycles, Low runs"}, limit);
    const PropertyResult& p = result(k, "whenever drive Low's releaser holds for 3 cycles, Low runs");
    if (k.exploration.complete || k.exploration.depthChecked >= 3) {
      EXPECT_EQ(p.verdict, Verdict::Refuted) << limit;
    }
    if (p.verdict == Verdict::Refuted) {
      EXPECT_EQ(p.path.size(), 3u);
    }
    if (!k.exploration.complete && k.exploration.depthChecked < 2) {
      EXPECT_EQ(p.verdict, Verdict::Incomplete) << limit;
    }
  }
  const ExploreReport full = exploreText(text.str());
  EXPECT_TRUE(full.exploration.complete);
  EXPECT_GT(full.exploration.states, 100u);
}

TEST(Explore, BadPropertiesNameTheWord) {
  struct Bad {
    std::string text, word;
  };
  for (const Bad& b : std::vector<Bad>{{"drive Top can fly", "`fly`"},
                                      {"drive Nobody can run", "`Nobody`"},
                                      {"action Act never runs while sense Light ~ 3", "`~`"},
                                      {"action Act never runs while sense Light < 99999", "`99999`"},
                                      {"whenever drive Top releaser holds for 2 cycles, Top runs", "`Top`"},
                                      {"whenever drive Top's releaser holds for 2 cycles, Low runs", "`Low`"},
                                      {"sometimes", "`sometimes`"},
                                      {"drive Top can run now", "`now`"}}) {
    const ExploreReport r = exploreText(kStarving + "A A 30 3 0\nPELEM Act=30\nRSENSE Light=1\n", {b.text});
    EXPECT_FALSE(r.ran) << b.text;
    ASSERT_EQ(r.findings.size(), 1u) << b.text;
    EXPECT_EQ(r.findings[0].rule, "E304");
    EXPECT_NE(r.findings[0].message.find(b.text), std::string::npos) << r.findings[0].message;
    EXPECT_NE(r.findings[0].message.find(b.word), std::string::npos) << r.findings[0].message;
  }
}

TEST(Explore, WritesCounterexamplesAsScenarios) {
  const fs::path dir = fs::temp_directory_path() / ("instinct_explore_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const ExploreReport r = exploreText(kPlannerError, {"drive 2 can run"}, 1000, dir.string());
  const PropertyResult& p = builtIn(r, Property::NoPlannerError);
  ASSERT_EQ(p.scenarioFile, (dir / "no-planner-error.scn").string());
  std::ifstream in(p.scenarioFile);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("# instinct check --explore: counterexample to \"no ERROR from the planner's own logic\""),
            std::string::npos);
  EXPECT_NE(text.str().find("sense 1 "), std::string::npos);
  EXPECT_NE(text.str().find("cycle 1"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "drive-2-can-run.scn")) << "a witness too";
  fs::remove_all(dir);
}

// --- every bundled plan ------------------------------------------------------------

TEST(Explore, EveryBundledPlanExploresToAVerdict) {
  struct Item {
    fs::path file;
    int ids = 8;
    bool lenient = false;
  };
  std::vector<Item> items;
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") items.push_back({e.path()});
  if (fs::is_directory(INSTINCT_SHARED_PLANS)) {
    for (const auto& e : fs::recursive_directory_iterator(INSTINCT_SHARED_PLANS))
      if (e.path().extension() == ".inst" && e.path().stem().string().find("-Names") == std::string::npos) {
        const bool monitor = e.path().stem() == "DiaMonitorPlan3";
        items.push_back({e.path(), monitor ? 16 : 8, monitor});
      }
  } else {
    std::cout << "[ note     ] the plan corpus " << INSTINCT_SHARED_PLANS << " is absent: plans/ only\n";
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.file < b.file; });
  for (const Item& item : items) {
    SCOPED_TRACE(item.file.string());
    std::ifstream in(item.file);
    std::stringstream text;
    text << in.rdbuf();
    ExploreRequest rq;
    rq.planFile = item.file.string();
    rq.planText = text.str();
    rq.idBits = item.ids;
    rq.lenient = item.lenient;
    rq.options.maxStates = kCorpusStates;
    ExploreReport r;
    ASSERT_NO_THROW(r = explorePlan(rq));
    ASSERT_TRUE(r.ran);
    std::string verdicts;
    for (const PropertyResult& p : r.exploration.results) {
      verdicts += std::string(" ") + verdictName(p.verdict);
      EXPECT_NE(p.verdict, Verdict::Refuted) << p.property.text << ": " << p.detail;
      if (r.exploration.complete) {
        EXPECT_EQ(p.verdict, Verdict::Proved);
      }
    }
    EXPECT_EQ(r.exploration.complete, !hasFinding(r, "W302"));
    std::cout << "[ explore  ] " << item.file.filename().string() << ": " << r.exploration.states << " states, "
              << r.exploration.cycles << " cycles, " << (r.exploration.complete ? "complete" : "incomplete") << ","
              << verdicts << ", " << r.exploration.neverRun.size() << " proved dead\n";
  }
}

// The reductions change how much is run, never what is found: without
// them, the same verdicts, the same dead elements, and (without the class
// pruning alone) the same states.
TEST(Explore, TheReductionsFindWhatTheFullSearchFinds) {
  std::vector<std::pair<std::string, std::string>> plans = {
      {"quirks", kQuirks},      {"planner error", kPlannerError}, {"guarded action", kGuardedAction},
      {"starving", kStarving},  {"edge", kEdge},                  {"contradictory CE", kContradictoryCE}};
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") {
      std::ifstream in(e.path());
      std::stringstream text;
      text << in.rdbuf();
      plans.push_back({e.path().filename().string(), text.str()});
    }
  size_t prunedRuns = 0, fullRuns = 0, canonicalStates = 0, fullStates = 0;
  for (const auto& [name, text] : plans)
    for (bool withProperties : {false, true}) {
      SCOPED_TRACE(name + (withProperties ? ", with properties" : ""));
      HostPlanner<uint8_t> p;
      Diagnostics d;
      ASSERT_TRUE(p.loadText(text, name, false, d));
      // With properties: every drive can run, and runs within 2 cycles of
      // its releaser holding (which makes every sense a drive reads one
      // chosen before the cycle, where classes are not pruned).
      std::vector<Property> user;
      for (const ElementDesc* drive : p.desc().ofKind(Kind::Drive)) {
        if (!withProperties) break;
        const std::string id = std::to_string(drive->id());
        for (const std::string& text : {"drive " + id + " can run",
                                        "whenever drive " + id + "'s releaser holds for 2 cycles, " + id + " runs"}) {
          Property x;
          std::string error;
          ASSERT_TRUE(parseProperty(text, p.desc(), p.names(), x, error)) << error;
          user.push_back(x);
        }
      }
      ExploreOptions reduced, noPruning, nothing;
      noPruning.pruneClasses = false;
      nothing.pruneClasses = false;
      nothing.canonicalStates = false;
      const Exploration a = explore(p.desc(), user, reduced), b = explore(p.desc(), user, noPruning),
                        c = explore(p.desc(), user, nothing);
      ASSERT_TRUE(a.complete && b.complete && c.complete);
      EXPECT_EQ(a.states, b.states);
      EXPECT_LE(a.cycles, b.cycles);
      EXPECT_LE(b.states, c.states);
      for (const Exploration* x : {&b, &c}) {
        EXPECT_EQ(x->neverRun, a.neverRun);
        ASSERT_EQ(x->results.size(), a.results.size());
        for (size_t i = 0; i < a.results.size(); ++i) {
          EXPECT_EQ(x->results[i].verdict, a.results[i].verdict) << a.results[i].property.text;
          EXPECT_EQ(x->results[i].path.size(), a.results[i].path.size()) << a.results[i].property.text;
        }
      }
      prunedRuns += a.cycles;
      fullRuns += b.cycles;
      canonicalStates += a.states;
      fullStates += c.states;
    }
  std::cout << "[ explore  ] cycles run " << prunedRuns << " with class pruning, " << fullRuns << " without; states "
            << canonicalStates << " canonical, " << fullStates << " exact\n";
  EXPECT_LT(prunedRuns, fullRuns);
  EXPECT_LT(canonicalStates, fullStates);
}

// Made-up plans: small, full of quirks (equal priorities, priority 0 and
// 255, order 255, retries, hysteresis either way, intervals, ramps), each
// explored with and without the reductions. They must find the same, every
// counterexample and witness must replay on the model and the core, and
// part 2's dead elements must be proved dead.
std::string madeUpPlan(uint32_t seed) {
  uint64_t state = seed * 6364136223846793005ull + 1442695040888963407ull;
  auto below = [&](uint32_t n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((state >> 33) % n);
  };
  auto pick = [&](std::initializer_list<int> v) { return *(v.begin() + below(static_cast<uint32_t>(v.size()))); };
  std::ostringstream o;
  o << kRoom;
  int id = 0;
  std::vector<int> children;  // actions, patterns, competences made so far
  auto releaser = [&](bool drive) {
    std::ostringstream r;
    const int cmp = pick({2, 2, 3, 3, 0, 1, 4, 5});
    r << 1 + below(2) << " " << cmp << " " << below(8) - 2 << " "
      << (drive ? pick({0, 0, 2, -2}) : pick({0, 0, 2})) << " " << pick({0, 0, 3});
    return r.str();
  };
  for (int a = 0; a < 3; ++a) {
    o << "A A " << ++id << " " << a + 1 << " 0\n";
    children.push_back(id);
  }
  for (int p = 0, n = below(3); p < n; ++p) {
    const int ap = ++id;
    o << "A P " << ap << "\n";
    for (int k = 0, m = 1 + below(3); k < m; ++k)
      o << "A L " << ++id << " " << ap << " " << children[static_cast<size_t>(below(3))] << " "
        << pick({1, 1, 2, 3, 255}) << "\n";
    children.push_back(ap);
  }
  for (int c = 0, n = below(3); c < n; ++c) {
    const int comp = ++id;
    o << "A C " << comp << " " << below(2) << "\n";
    for (int k = 0, m = 1 + below(3); k < m; ++k)
      o << "A E " << ++id << " " << comp << " " << children[static_cast<size_t>(below(static_cast<uint32_t>(children.size())))]
        << " " << pick({1, 1, 2, 3, 0, 255}) << " " << pick({0, 0, 1, 2}) << " " << releaser(false) << "\n";
    children.push_back(comp);
  }
  for (int d = 0, n = 1 + below(3); d < n; ++d)
    o << "A D " << ++id << " " << children[static_cast<size_t>(below(static_cast<uint32_t>(children.size())))] << " "
      << pick({1, 2, 3, 3, 0}) << " " << pick({0, 0, 0, 2}) << " " << releaser(true) << " " << pick({0, 0, 1}) << " "
      << pick({0, 0, 16}) << " " << pick({0, 0, 0, 2}) << "\n";
  return o.str();
}

TEST(Explore, MadeUpPlansFindTheSameEveryWayAndReplay) {
  size_t explored = 0, refutations = 0, dead = 0, part2Dead = 0;
  for (uint32_t seed = 1; seed <= kMadeUpPlans; ++seed) {
    const std::string text = madeUpPlan(seed);
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + text);
    HostPlanner<uint8_t> p;
    Diagnostics d;
    ASSERT_TRUE(p.loadText(text, "made-up.inst", false, d)) << (d.empty() ? "" : d[0].str());
    std::vector<Property> user;
    for (const ElementDesc* drive : p.desc().ofKind(Kind::Drive)) {
      Property x;
      std::string error;
      const std::string id = std::to_string(drive->id());
      ASSERT_TRUE(parseProperty("whenever drive " + id + "'s releaser holds for 2 cycles, " + id + " runs", p.desc(),
                                p.names(), x, error));
      user.push_back(x);
      ASSERT_TRUE(parseProperty("action 1 never runs while sense 1 > 3", p.desc(), p.names(), x, error));
      user.push_back(x);
    }
    ExploreOptions reduced, nothing;
    reduced.maxStates = nothing.maxStates = kMadeUpStates;
    nothing.pruneClasses = nothing.canonicalStates = false;
    const Exploration a = explore(p.desc(), user, reduced);
    if (!a.complete) continue;
    const Exploration c = explore(p.desc(), user, nothing);
    if (!c.complete) continue;
    ++explored;
    EXPECT_EQ(a.neverRun, c.neverRun);
    ASSERT_EQ(a.results.size(), c.results.size());
    for (size_t i = 0; i < a.results.size(); ++i) {
      const PropertyResult& r = a.results[i];
      EXPECT_EQ(r.verdict, c.results[i].verdict) << r.property.text;
      EXPECT_EQ(r.path.size(), c.results[i].path.size()) << r.property.text;
      if (r.path.empty()) continue;
      ++refutations;
      // Both engines run the path to its end with the same trace (the
      // properties' own replays are the tests above); an ERROR path ends
      // in result E.
      const std::string scn = pathScenario(r, "made-up.inst");
      const std::vector<ReplayCycle> onModel = replay(text, scn, true), onCore = replay(text, scn, false);
      ASSERT_EQ(onModel.size(), r.path.size());
      EXPECT_EQ(joined(onModel), joined(onCore)) << r.property.text;
      if (r.property.type == Property::NoPlannerError) {
        EXPECT_TRUE(hasLine(onModel.back(), "result E")) << joined(onModel);
      }
    }
    dead += a.neverRun.size();
    CheckRequest rq;
    rq.planFile = "made-up.inst";
    rq.planText = text;
    const std::set<uint32_t> deadSet(a.neverRun.begin(), a.neverRun.end());
    for (const Finding& f : checkPlan(rq)) {
      static const std::set<std::string> kDead = {"W202", "W204", "W210", "W211", "W250"};
      if (!kDead.count(f.rule)) continue;
      ++part2Dead;
      EXPECT_TRUE(deadSet.count(f.element)) << f.rule << " " << f.message;
    }
  }
  std::cout << "[ explore  ] " << explored << " made-up plans explored completely both ways, " << refutations
            << " paths replayed, " << dead << " elements proved dead, " << part2Dead << " of them by part 2 too\n";
  EXPECT_GE(explored, kMadeUpPlans / 2);
  EXPECT_GT(refutations, 0u);
}

// --- the tool ------------------------------------------------------------------------

TEST(Explore, TheToolsOutputsAndExitStatuses) {
  using instinct::test::runShell;
  using instinct::test::shellQuote;
  const fs::path dir = fs::temp_directory_path() / ("instinct_explore_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path bad = dir / "bad.inst", good = dir / "good.inst";
  std::ofstream(bad) << kPlannerError;
  std::ofstream(good) << kStarving;
  const std::string exe = shellQuote(INSTINCT_EXE) + " check ";

  // Refuted: exit 2, one line per result, the counterexample replays.
  auto r = runShell(exe + shellQuote(bad.string()) + " --explore --counterexample " + shellQuote((dir / "cx").string()));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("refuted: no ERROR from the planner's own logic"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("E301 planner-error"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("proved: no cycle calls more than 1 action"), std::string::npos) << r.out;
  const auto run = runShell(shellQuote(INSTINCT_EXE) + " run " + shellQuote(bad.string()) + " --scenario " +
                            shellQuote((dir / "cx" / "no-planner-error.scn").string()));
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("result E"), std::string::npos) << run.out;

  // Proved: exit 0; plain check does not explore.
  r = runShell(exe + shellQuote(good.string()) + " --property \"drive Top can run\"");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("proved: drive Top can run"), std::string::npos) << r.out;
  r = runShell(exe + shellQuote(good.string()));
  EXPECT_EQ(r.out.find("explore:"), std::string::npos) << r.out;

  // Incomplete: a warning, exit 1 under --strict.
  r = runShell(exe + shellQuote(good.string()) + " --explore --max-states 2 --strict");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("incomplete after 2 states"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("W302"), std::string::npos) << r.out;

  // A bad property: exit 2, naming it.
  r = runShell(exe + shellQuote(good.string()) + " --property \"drive Top can fly\"");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("`fly`"), std::string::npos) << r.out;

  // JSON and SARIF.
  r = runShell(exe + shellQuote(bad.string()) + " --explore --format json");
  EXPECT_EQ(r.status, 2);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["explore"].is_object()) << r.out;
  EXPECT_TRUE(j["explore"]["complete"].get<bool>());
  EXPECT_EQ(j["explore"]["properties"][0]["verdict"], "refuted");
  EXPECT_EQ(j["explore"]["properties"][1]["verdict"], "proved");
  r = runShell(exe + shellQuote(bad.string()) + " --explore --format sarif");
  const nlohmann::json s = nlohmann::json::parse(r.out);
  size_t passes = 0, errors = 0;
  for (const auto& x : s["runs"][0]["results"]) {
    passes += x.value("kind", "") == "pass";
    errors += x["ruleId"] == "E301" && x["level"] == "error";
  }
  EXPECT_EQ(passes, 3u) << r.out;
  EXPECT_EQ(errors, 1u) << r.out;
  fs::remove_all(dir);
}

}  // namespace
