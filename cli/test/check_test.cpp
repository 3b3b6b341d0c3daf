// instinct check (host/check.h): for every rule a small plan that triggers it
// and one, as close to it as possible, that does not; the 2016 corpus's real
// findings; and the tool's formats and exit statuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "instinct/host/check.h"
#include "shell_run.h"

using namespace instinct;
using namespace instinct::host;
namespace fs = std::filesystem;

namespace {

const char* kRoom = "R I 5 10 5 10 5 10\n";

struct Case {
  std::string rule;
  std::string triggers;  // plan text whose findings hold the rule
  std::string clean;     // one whose findings do not
  std::string names = "", cleanNames = "";  // names file texts, when the rule needs one
  int idBits = 8, cleanIdBits = 8;
  size_t pathLimit = CheckInput().pathLimit;
};

std::vector<Finding> run(const std::string& plan, int idBits = 8, const std::string& names = "",
                         size_t pathLimit = CheckInput().pathLimit) {
  CheckRequest rq;
  rq.planFile = "test.inst";
  rq.planText = plan;
  rq.idBits = idBits;
  rq.pathLimit = pathLimit;
  if (!names.empty()) {
    rq.namesFile = "test-names.inst";
    rq.namesText = names;
  }
  return checkPlan(rq);
}

std::string codes(const std::vector<Finding>& fs) {
  std::string s;
  for (const Finding& f : fs) s += f.rule + " ";
  return s;
}
bool has(const std::vector<Finding>& fs, const std::string& rule) {
  return std::any_of(fs.begin(), fs.end(), [&](const Finding& f) { return f.rule == rule; });
}
bool hasFor(const std::vector<Finding>& fs, const std::string& rule, uint32_t element) {
  return std::any_of(fs.begin(), fs.end(), [&](const Finding& f) { return f.rule == rule && f.element == element; });
}
const Finding* first(const std::vector<Finding>& fs, const std::string& rule) {
  for (const Finding& f : fs)
    if (f.rule == rule) return &f;
  return nullptr;
}

// A drive (ID 90, priority 5, TR) over `child`, with room reserved.
std::string withDrive(const std::string& body, const std::string& child = "1") {
  return kRoom + std::string("A A 1 1 0\n") + body + "A D 90 " + child + " 5 0 1 4 0 0 0 0 0 0\n";
}

// A competence 20 under drive 90 whose releaser is `driveReleaser`
// (senseID comparator value hysteresis flex), with CEs `ces`.
std::string competence(const std::string& ces, const std::string& driveReleaser = "1 4 0 0 0", int useOR = 0) {
  return kRoom + std::string("A A 1 1 0\nA A 2 2 0\nA C 20 ") + std::to_string(useOR) + "\n" + ces + "A D 90 20 5 0 " +
         driveReleaser + " 0 0 0\n";
}

// A chain of n competences, each with one TR CE whose child is the next; the
// last CE's child is action 1. 16-bit IDs.
std::string chain(int n) {
  std::ostringstream s;
  s << "R I 0 0 " << n << " " << n << " 1 1\nA A 1 1 0\n";
  for (int i = 0; i < n; ++i) {
    const int c = 100 + 2 * i, ce = c + 1;
    s << "A C " << c << " 0\nA E " << ce << " " << c << " " << (i + 1 < n ? c + 2 : 1) << " 1 0 1 4 0 0 0\n";
  }
  s << "A D 99 100 5 0 1 4 0 0 0 0 0 0\n";
  return s.str();
}

std::vector<Case> cases() {
  const std::string ok = withDrive("");
  return {
      {"E101", withDrive("A X 5 1\n"), ok},
      {"E102", withDrive("A E 30 20 1 1 0 1 300 0 0 0\n"), ok},
      {"E103", withDrive("A A 300 1 0\n"), withDrive("A A 300 1 0\n"), "", "", 8, 16},
      {"E104", withDrive("A A 2 1 0\nA A 2 3 0\n"), withDrive("A A 2 1 0\nA A 3 3 0\n")},
      {"E105", "R I 0 0 0 0 1 1\nA A 1 1 0\nA A 2 1 0\nA D 90 1 5 0 1 4 0 0 0 0 0 0\n",
       "R I 0 0 0 0 1 2\nA A 1 1 0\nA A 2 1 0\nA D 90 1 5 0 1 4 0 0 0 0 0 0\n"},
      {"E106", ok + "PELEM Go\n", ok + "PELEM Go=1\n"},
      {"E111", std::string(kRoom) + "A A 1 1 0\n", ok},
      {"E112", withDrive("", "7"), ok},
      {"E113", withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\n", "21"),
       withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\n", "20")},
      {"E114", withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\nA E 22 77 1 1 0 1 4 0 0 0\n", "20"),
       withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\nA E 22 20 1 1 0 1 4 0 0 0\n", "20")},
      {"E115", withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\nA E 22 1 1 1 0 1 4 0 0 0\n", "20"),
       withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\nA E 22 20 1 1 0 1 4 0 0 0\n", "20")},
      {"E116", withDrive("A C 20 0\n", "20"), withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\n", "20")},
      {"E117", withDrive("A P 30\n", "30"), withDrive("A P 30\nA L 31 30 1 1\n", "30")},
      {"E118", withDrive("A C 20 0\nA E 21 20 20 1 0 1 4 0 0 0\n", "20"),
       withDrive("A C 20 0\nA E 21 20 1 1 0 1 4 0 0 0\n", "20")},
      {"E119", chain(INSTINCT_MAX_DEPTH + 1), chain(INSTINCT_MAX_DEPTH - 1), "", "", 16, 16},
      {"W201", kRoom + std::string("A A 1 1 0\nA D 90 1 0 0 1 4 0 0 0 0 0 0\nA D 91 1 5 0 1 4 0 0 0 0 0 0\n"), ok},
      {"W202", competence("A E 21 20 1 1 0 1 4 0 0 0\nA E 22 20 2 0 0 1 4 0 0 0\n"),
       competence("A E 21 20 1 1 0 1 4 0 0 0\nA E 22 20 2 2 0 1 4 0 0 0\n")},
      {"W203", competence("A E 21 20 1 255 0 1 4 0 0 0\n"), competence("A E 21 20 1 254 0 1 4 0 0 0\n")},
      {"W204", withDrive("A P 30\nA L 31 30 1 1\nA L 32 30 1 255\n", "30"),
       withDrive("A P 30\nA L 31 30 1 1\nA L 32 30 1 254\n", "30")},
      {"W210", withDrive("A A 2 2 0\n"), withDrive("A A 2 2 0\nA D 91 2 4 0 1 4 0 0 0 0 0 0\n")},
      {"W211", competence("A E 21 20 1 2 0 1 4 0 0 0\nA E 22 20 2 1 0 1 5 0 0 0\n"),
       competence("A E 21 20 1 2 0 1 4 0 0 0\nA E 22 20 2 1 0 1 4 0 0 0\n")},
      {"W220", ok, ok, "PELEM Go=1\nPELEM Run=90\nPELEM Ghost=77\n", "PELEM Go=1\nPELEM Run=90\n"},
      {"W221", ok, ok, "PELEM Go=1\n", "PELEM Go=1\nPELEM Run=90\n"},
      {"W222", ok, ok, "PELEM Go=1\nPELEM Go=90\n", "PELEM Go=1\nPELEM Run=90\n"},
      {"W230", competence("A E 21 20 1 1 0 3 0 50 5 0\n"), competence("A E 21 20 1 1 0 3 0 50 0 0\n")},
      {"W231", competence("A E 21 20 1 1 0 3 2 50 0 5\n"), competence("A E 21 20 1 1 0 3 2 50 5 5\n")},
      {"W232", kRoom + std::string("A A 1 1 0\nA D 90 1 5 0 1 4 0 0 0 3 0 0\n"),
       kRoom + std::string("A A 1 1 0\nA D 90 1 5 0 1 4 0 0 0 3 0 10\n")},
      {"W233", kRoom + std::string("A A 1 1 0\nA D 90 1 5 0 1 4 0 0 0 0 0 10\n"),
       kRoom + std::string("A A 1 1 0\nA D 90 1 5 0 1 4 0 0 0 0 8 10\n")},
      {"W240", withDrive("A D 91 1 5 0 2 2 0 0 0 0 0 0\n"), withDrive("A D 91 1 6 0 2 2 0 0 0 0 0 0\n")},
      {"W241", competence("A E 21 20 1 1 0 3 2 50 0 0\nA E 22 20 2 1 0 4 2 50 0 0\n"),
       competence("A E 21 20 1 1 0 3 2 50 0 0\nA E 22 20 2 2 0 4 2 50 0 0\n")},
      {"W242", withDrive("A P 30\nA L 31 30 1 1\nA L 32 30 1 1\n", "30"),
       withDrive("A P 30\nA L 31 30 1 1\nA L 32 30 1 2\n", "30")},
      // Drive: sense 3 > 100; CE: sense 3 < 50.
      {"W250", competence("A E 21 20 1 1 0 3 3 50 0 0\n", "3 2 100 0 0"),
       competence("A E 21 20 1 1 0 3 3 150 0 0\n", "3 2 100 0 0")},
      // OR group: 22 (sense 1 > 20) implies 21 (sense 1 > 10), and 21 comes first.
      {"W251", competence("A E 21 20 1 1 0 1 2 10 0 0\nA E 22 20 2 1 0 1 2 20 0 0\n", "1 4 0 0 0", 1),
       competence("A E 21 20 1 1 0 1 2 20 0 0\nA E 22 20 2 1 0 1 2 10 0 0\n", "1 4 0 0 0", 1)},
      // The same plan: with a path limit of 1 the walk gives up, with the default it does not.
      {"W259", competence("A E 21 20 1 1 0 1 2 10 0 0\n"), competence("A E 21 20 1 1 0 1 2 10 0 0\n"), "", "", 8, 8, 1},
  };
}

// E100 (an unreadable file) is the tool's: see CheckTool.UnreadableFileIsE100.
// E301-E304, W301 and W302 are part 4's (--explore): explore_test.cpp.
const std::set<std::string> kToolOnly = {"E100", "E301", "E302", "E303", "E304", "W301", "W302"};

TEST(CheckRules, EveryRuleHasACase) {
  std::set<std::string> covered = kToolOnly;
  for (const Case& c : cases()) covered.insert(c.rule);
  for (const CheckRule& r : checkRules()) EXPECT_TRUE(covered.count(r.code)) << r.code << " " << r.name << " has no test case";
  for (const std::string& code : covered) EXPECT_NE(findCheckRule(code), nullptr) << code;
}

TEST(CheckRules, EachCaseTriggersItsRuleAndItsCleanTwinDoesNot) {
  for (const Case& c : cases()) {
    const auto bad = run(c.triggers, c.idBits, c.names, c.pathLimit);
    const auto good = run(c.clean, c.cleanIdBits, c.cleanNames);
    EXPECT_TRUE(has(bad, c.rule)) << c.rule << " not found; findings: " << codes(bad);
    EXPECT_FALSE(has(good, c.rule)) << c.rule << " found in its clean twin; findings: " << codes(good);
    const CheckRule* rule = findCheckRule(c.rule);
    ASSERT_NE(rule, nullptr);
    for (const Finding& f : bad)
      if (f.rule == c.rule) {
        EXPECT_EQ(f.severity, rule->severity) << c.rule;
        EXPECT_FALSE(f.message.empty()) << c.rule;
        if (f.rule != "W259" && f.rule != "E111") {  // about the plan as a whole
          EXPECT_GT(f.line, 0) << c.rule << ": " << f.message;
        }
      }
  }
}

TEST(CheckRules, ErrorsStopTheAnalysisAndWarningsNeedAWellFormedPlan) {
  // A plan with a §12 problem gets no warnings: they would be about a plan
  // that never runs.
  const auto fs = run(withDrive("A A 2 2 0\n", "7"));
  EXPECT_TRUE(has(fs, "E112"));
  EXPECT_FALSE(has(fs, "W210")) << codes(fs);
}

TEST(CheckRules, FindingsNameTheFileLineColumnAndElement) {
  const std::string plan = competence("// CompetenceElement: Wave\nA E 21 20 1 1 0 3 0 50 5 0\n");
  const auto fs = run(plan);
  const Finding* f = first(fs, "W230");
  ASSERT_NE(f, nullptr) << codes(fs);
  EXPECT_EQ(f->file, "test.inst");
  EXPECT_EQ(f->line, 6);
  EXPECT_EQ(f->column, 24);  // the hysteresis field
  EXPECT_EQ(f->element, 21u);
  EXPECT_EQ(f->elementName, "Wave");  // from the 2016 export's comment
  EXPECT_NE(f->message.find("Wave(21)"), std::string::npos) << f->message;
  EXPECT_FALSE(f->fix.empty());
  // A PELEM name wins over the comment.
  const auto named = run(plan + "PELEM Hello=21\n");
  ASSERT_NE(first(named, "W230"), nullptr);
  EXPECT_EQ(first(named, "W230")->elementName, "Hello");
}

TEST(CheckRules, IdWidthErrorSaysSixteenBitsWouldHoldIt) {
  const auto fs = run(withDrive("A A 300 1 0\n"));
  const Finding* f = first(fs, "E103");
  ASSERT_NE(f, nullptr) << codes(fs);
  EXPECT_NE(f->message.find("8-bit"), std::string::npos) << f->message;
  // So is an R I count beyond the ID width.
  EXPECT_TRUE(has(run("R I 0 0 0 0 1 300\nA A 1 1 0\nA D 90 1 5 0 1 4 0 0 0 0 0 0\n"), "E103"));
  // A comparator code out of range is no ID-width problem.
  EXPECT_FALSE(has(run(withDrive("A E 30 20 1 1 0 1 300 0 0 0\n")), "E103"));
}

TEST(CheckRules, RampingDrivePriorityZeroIsSurprisingNotDead) {
  const std::string plan = kRoom + std::string("A A 1 1 0\nA A 2 2 0\nA D 90 1 0 0 1 4 0 0 0 2 0 10\n"
                                               "A D 91 2 5 0 1 4 0 0 0 0 0 0\n");
  const auto fs = run(plan);
  const Finding* f = first(fs, "W201");
  ASSERT_NE(f, nullptr) << codes(fs);
  EXPECT_NE(f->message.find("ramps"), std::string::npos) << f->message;
  EXPECT_FALSE(has(fs, "W210")) << "action 1 runs once drive 90 has ramped: " << codes(fs);
  // Without the ramp the drive is dead, and so is the action only it reaches.
  const auto dead = run(kRoom + std::string("A A 1 1 0\nA A 2 2 0\nA D 90 1 0 0 1 4 0 0 0 0 0 0\n"
                                            "A D 91 2 5 0 1 4 0 0 0 0 0 0\n"));
  const Finding* w = first(dead, "W210");
  ASSERT_NE(w, nullptr) << codes(dead);
  EXPECT_EQ(w->element, 1u);
  EXPECT_NE(w->message.find("Drive 90"), std::string::npos) << w->message;
}

TEST(CheckRules, UnreachableReportsTheTopOfADeadSubtreeOnly) {
  // Competence 40 and everything under it hang from nothing.
  const auto fs = run(withDrive("A A 2 2 0\nA C 40 0\nA E 41 40 2 1 0 1 4 0 0 0\n"));
  std::vector<uint32_t> reported;
  for (const Finding& f : fs)
    if (f.rule == "W210") reported.push_back(f.element);
  EXPECT_EQ(reported, std::vector<uint32_t>{40}) << codes(fs);
}

TEST(CheckRules, MaxOrderFirstApeMeansThePatternAlwaysErrors) {
  const auto fs = run(withDrive("A P 30\nA L 31 30 1 255\n", "30"));
  const Finding* f = first(fs, "W204");
  ASSERT_NE(f, nullptr) << codes(fs);
  EXPECT_NE(f->message.find("ERROR every time"), std::string::npos) << f->message;
  // With 16-bit IDs 255 is an ordinary order.
  EXPECT_FALSE(has(run(withDrive("A P 30\nA L 31 30 1 255\n", "30"), 16), "W204"));
}

TEST(CheckRules, MaxPriorityDependsOnTheIdWidth) {
  EXPECT_TRUE(has(run(competence("A E 21 20 1 65535 0 1 4 0 0 0\n"), 16), "W203"));
  EXPECT_FALSE(has(run(competence("A E 21 20 1 255 0 1 4 0 0 0\n"), 16), "W203"));
}

TEST(CheckRules, NeverReleasingReleasers) {
  // A bad comparator code, and a threshold no int16 passes.
  for (const std::string& rel : {std::string("1 9 0 0 0"), std::string("1 2 32767 0 0"), std::string("1 3 -32768 0 0")}) {
    const auto fs = run(competence("A E 21 20 1 1 0 " + rel + "\n"));
    EXPECT_TRUE(has(fs, "W211")) << rel << ": " << codes(fs);
    EXPECT_FALSE(has(fs, "W250")) << rel;
  }
  // A drive that never releases: its child is then unreachable.
  const auto fs = run(kRoom + std::string("A A 1 1 0\nA D 90 1 5 0 1 5 0 0 0 0 0 0\n"));
  EXPECT_TRUE(has(fs, "W211")) << codes(fs);
  EXPECT_TRUE(has(fs, "W210")) << codes(fs);
  // A band lets GT 32767 hold for nothing still; GT 32766 holds for 32767.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 1 2 32766 0 0\n")), "W211"));
}

TEST(CheckRules, ContradictionTakesHysteresisIntoAccount) {
  // Drive: sense 3 > 100, but latched with hysteresis 60 it holds down to 41;
  // the CE needs < 50: 41..49 satisfies both.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 3 3 50 0 0\n", "3 2 100 60 0")), "W250"));
  // The flexible band counts as well.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 3 3 50 0 0\n", "3 2 100 0 60")), "W250"));
  // A negative drive hysteresis narrows, never widens.
  EXPECT_TRUE(has(run(competence("A E 21 20 1 1 0 3 3 50 0 0\n", "3 2 100 -60 0")), "W250"));
  // The CE's own band: < 95 with hysteresis 10 holds up to 104, > 100 from 101.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 3 3 95 10 0\n", "3 2 100 0 0")), "W250"));
  // EQ and NE: == 100 under > 100 is dead; != 100 is not.
  EXPECT_TRUE(has(run(competence("A E 21 20 1 1 0 3 0 100 0 0\n", "3 2 100 0 0")), "W250"));
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 3 1 100 0 0\n", "3 2 100 0 0")), "W250"));
  // Another sense is no contradiction.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 4 3 50 0 0\n", "3 2 100 0 0")), "W250"));
}

TEST(CheckRules, ContradictionThroughNestedCompetencesAndItsDeadSubtree) {
  // Drive 90 (TR) -> C 20 -> CE 21 (sense 3 > 100) -> C 40 -> CE 41 (sense 3 < 50) -> action 2.
  const std::string plan = competence("A E 21 20 40 1 0 3 2 100 0 0\nA C 40 0\nA E 41 40 2 1 0 3 3 50 0 0\n");
  const auto fs = run(plan);
  const Finding* f = first(fs, "W250");
  ASSERT_NE(f, nullptr) << codes(fs);
  EXPECT_EQ(f->element, 41u);
  EXPECT_NE(f->message.find("CE 21"), std::string::npos) << f->message;
  EXPECT_TRUE(hasFor(fs, "W210", 2)) << "action 2 is reached only through CE 41: " << codes(fs);
  // A second path to C 40 where the guard allows it: nothing is dead.
  const std::string two = competence(
      "A E 21 20 40 2 0 3 2 100 0 0\nA E 22 20 40 1 0 3 3 10 0 0\nA C 40 0\nA E 41 40 2 1 0 3 3 50 0 0\n");
  const auto fs2 = run(two);
  EXPECT_FALSE(has(fs2, "W250")) << codes(fs2);
  EXPECT_FALSE(hasFor(fs2, "W210", 2)) << codes(fs2);
}

TEST(CheckRules, AReflexDropsTheGuardOfTheCeAboveIt) {
  // CE 21 (sense 3 > 100) runs pattern 30, whose second step runs competence
  // 40. While the pattern runs, CE 21 is not re-checked (SPEC §8), so CE 41
  // (sense 3 < 50) can run: no contradiction.
  const std::string viaPattern = competence(
      "A E 21 20 30 1 0 3 2 100 0 0\nA P 30\nA L 31 30 1 1\nA L 32 30 40 2\nA C 40 0\nA E 41 40 2 1 0 3 3 50 0 0\n");
  EXPECT_FALSE(has(run(viaPattern), "W250")) << codes(run(viaPattern));
  // The drive's guard is checked every cycle, pattern or not.
  const std::string driveGuard = competence(
      "A E 21 20 30 1 0 4 4 0 0 0\nA P 30\nA L 31 30 1 1\nA L 32 30 40 2\nA C 40 0\nA E 41 40 2 1 0 3 3 50 0 0\n",
      "3 2 100 0 0");
  EXPECT_TRUE(has(run(driveGuard), "W250")) << codes(run(driveGuard));
}

TEST(CheckRules, ShadowingNeedsOrModeTheSamePriorityAndACertainImplication) {
  const std::string ces = "A E 21 20 1 1 0 1 2 10 0 0\nA E 22 20 2 1 0 1 2 20 0 0\n";
  EXPECT_TRUE(has(run(competence(ces, "1 4 0 0 0", 1)), "W251"));
  EXPECT_FALSE(has(run(competence(ces, "1 4 0 0 0", 0)), "W251")) << "AND mode runs both";
  EXPECT_FALSE(has(run(competence("A E 21 20 1 2 0 1 2 10 0 0\nA E 22 20 2 1 0 1 2 20 0 0\n", "1 4 0 0 0", 1)),
                   "W251"))
      << "different priorities";
  // The earlier sibling's band only widens what it surely releases (a CE's
  // hysteresis is unsigned): > 20 still implies > 10 with hysteresis 15.
  EXPECT_TRUE(has(run(competence("A E 21 20 1 1 0 1 2 10 15 0\nA E 22 20 2 1 0 1 2 20 0 0\n", "1 4 0 0 0", 1)),
                  "W251"));
  // ... but a band is no certainty: > 10 with hysteresis 15 holds below 11
  // only while latched, so > 0 does not imply it.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 1 2 10 15 0\nA E 22 20 2 1 0 1 2 0 0 0\n", "1 4 0 0 0", 1)),
                   "W251"));
  // The later sibling's band can take it below the earlier one's threshold.
  EXPECT_FALSE(has(run(competence("A E 21 20 1 1 0 1 2 10 0 0\nA E 22 20 2 1 0 1 2 20 15 0\n", "1 4 0 0 0", 1)),
                   "W251"));
  // A TR sibling first shadows whatever follows.
  EXPECT_TRUE(has(run(competence("A E 21 20 1 1 0 1 4 0 0 0\nA E 22 20 2 1 0 5 3 7 0 0\n", "1 4 0 0 0", 1)),
                  "W251"));
}

TEST(CheckRules, NamesRules) {
  const std::string plan = withDrive("");
  // Given twice for one ID, and one name for two IDs.
  auto fs = run(plan, 8, "PELEM Go=1\nPELEM Stop=1\nPELEM Run=90\n");
  ASSERT_NE(first(fs, "W222"), nullptr) << codes(fs);
  EXPECT_EQ(first(fs, "W222")->file, "test-names.inst");
  EXPECT_EQ(first(fs, "W222")->line, 2);
  // RACTION and RSENSE names are not element names: no W221 for them, and a
  // sense name shared with an element name is no duplicate.
  fs = run(plan, 8, "PELEM Go=1\nPELEM Run=90\nRSENSE Go=3\nRACTION Run=1\n");
  EXPECT_FALSE(has(fs, "W222")) << codes(fs);
  EXPECT_FALSE(has(fs, "W221")) << codes(fs);
  // Without any names, unnamed elements are no finding.
  EXPECT_FALSE(has(run(plan), "W221"));
  // Names in the plan file itself count.
  EXPECT_TRUE(has(run(plan + "PELEM Go=1\n"), "W221"));
  EXPECT_FALSE(has(run(plan + "PELEM Go=1\nPELEM Run=90\n"), "W221"));
}

TEST(CheckRules, TiesSayWhichComesFirst) {
  const auto fs = run(competence("A E 21 20 1 1 0 3 2 50 0 0\nA E 22 20 2 1 0 4 2 50 0 0\n", "1 4 0 0 0", 1));
  const Finding* f = first(fs, "W241");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->element, 22u);  // at the one plan order puts second
  EXPECT_NE(f->message.find("tries CE 21 first"), std::string::npos) << f->message;
  EXPECT_NE(f->message.find("OR"), std::string::npos) << f->message;
}

TEST(CheckRules, LenientSkipsRefusedLinesAsWarnings) {
  CheckRequest rq;
  rq.planFile = "t.inst";
  rq.planText = withDrive("HighByte 3\n");
  rq.lenient = true;
  const auto fs = checkPlan(rq);
  const Finding* f = first(fs, "E101");
  ASSERT_NE(f, nullptr) << codes(fs);
  EXPECT_EQ(f->severity, Severity::Warning);
  EXPECT_EQ(checkExitStatus(fs, false), 0);
  EXPECT_EQ(checkExitStatus(fs, true), 1);
  rq.lenient = false;
  EXPECT_EQ(checkExitStatus(checkPlan(rq), false), 2);
}

// --- the 2016 corpus -------------------------------------------------------

const fs::path kCorpus = INSTINCT_SHARED_PLANS;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CheckCorpus, Plan6HasSevenTiesAndOneDeadCe) {
  if (!fs::is_directory(kCorpus)) GTEST_SKIP() << "the plan corpus folder " << kCorpus.string() << " is absent: skipped";
  CheckRequest rq;
  rq.planFile = (kCorpus / "r5/Plan6.inst").string();
  rq.planText = readAll(rq.planFile);
  rq.namesFile = (kCorpus / "r5/Plan6-Names.inst").string();
  rq.namesText = readAll(rq.namesFile);
  const auto fs = checkPlan(rq);
  size_t ties = 0;
  std::vector<uint32_t> dead;
  for (const Finding& f : fs) {
    ties += f.rule == "W241" || f.rule == "W242" || f.rule == "W240";
    if (f.rule == "W250") dead.push_back(f.element);
  }
  EXPECT_EQ(ties, 7u) << codes(fs);
  // FS1 (Stop when MinRangeAhead < 400) sits in ForwardSafely, which only
  // AheadFree (> 1000) and TIN1 (> 600) enter.
  EXPECT_EQ(dead, std::vector<uint32_t>{17}) << codes(fs);
  EXPECT_EQ(first(fs, "W250")->elementName, "FS1");
  EXPECT_FALSE(has(fs, "W221")) << "the names file names every element";
  EXPECT_EQ(checkExitStatus(fs, false), 0);
}

// --- the tool --------------------------------------------------------------

std::string tempPlan(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("instinct_check_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

test::ShellResult tool(const std::string& args) { return test::runShell(std::string(INSTINCT_EXE) + " check " + args); }

TEST(CheckTool, ExitStatusCleanWarningsStrictAndErrors) {
  const std::string clean = tempPlan("clean.inst", withDrive(""));
  const std::string warn = tempPlan("warn.inst", withDrive("A A 2 2 0\n"));
  const std::string bad = tempPlan("bad.inst", withDrive("", "7"));
  EXPECT_EQ(tool(test::shellQuote(clean)).status, 0);
  EXPECT_EQ(tool("--strict " + test::shellQuote(clean)).status, 0);
  EXPECT_EQ(tool(test::shellQuote(warn)).status, 0);
  EXPECT_EQ(tool("--strict " + test::shellQuote(warn)).status, 1);
  const auto r = tool(test::shellQuote(bad));
  EXPECT_EQ(r.status, 2);
  // One finding a line: file:line:column, severity, code and name.
  EXPECT_NE(r.out.find(bad + ":3:8: error: E112 missing-child: "), std::string::npos) << r.out;
  for (const auto& p : {clean, warn, bad}) fs::remove(p);
}

TEST(CheckTool, UnreadableFileIsE100) {
  const auto r = tool("/nonexistent/plan.inst");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("E100"), std::string::npos) << r.out;
}

TEST(CheckTool, JsonAndSarif) {
  const std::string warn = tempPlan("warn2.inst", withDrive("A A 2 2 0\n"));
  const auto j = tool("--format json " + test::shellQuote(warn));
  ASSERT_EQ(j.status, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  ASSERT_EQ(doc["findings"].size(), 1u);
  EXPECT_EQ(doc["findings"][0]["rule"], "W210");
  EXPECT_EQ(doc["findings"][0]["name"], "unreachable");
  EXPECT_EQ(doc["findings"][0]["line"], 3);
  EXPECT_EQ(doc["findings"][0]["element"], 2);
  EXPECT_EQ(doc["warnings"], 1);
  EXPECT_EQ(doc["exit_status"], 0);
  EXPECT_EQ(doc["bounds"]["sense_reads"], 0);  // the drive's releaser is TR
  EXPECT_EQ(doc["bounds"]["action_calls"], 1);
  EXPECT_EQ(doc["bounds"]["nesting"], 0);
  const auto s = tool("--format sarif --strict " + test::shellQuote(warn));
  EXPECT_EQ(s.status, 1);
  const auto sarif = nlohmann::json::parse(s.out);
  EXPECT_EQ(sarif["version"], "2.1.0");
  const auto& run0 = sarif["runs"][0];
  EXPECT_EQ(run0["tool"]["driver"]["rules"].size(), checkRules().size());
  ASSERT_EQ(run0["results"].size(), 1u);
  EXPECT_EQ(run0["results"][0]["ruleId"], "W210");
  EXPECT_EQ(run0["results"][0]["level"], "warning");
  EXPECT_EQ(run0["results"][0]["locations"][0]["physicalLocation"]["region"]["startLine"], 3);
  EXPECT_EQ(run0["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"], warn);
  fs::remove(warn);
}

TEST(CheckTool, BoundsAreMeasuredInTheGivenAndRandomWorlds) {
  // A drive reading sense 1 over a competence of two CEs reading 2 and 3:
  // at most 3 reads, all of them when the first CE fails and the second runs.
  const std::string plan = tempPlan("measured.inst",
                                    "R I 0 0 1 2 1 1\nA A 1 1 0\nA C 20 0\nA E 21 20 1 2 0 2 2 5 0 0\n"
                                    "A E 22 20 1 1 0 3 2 5 0 0\nA D 90 20 5 0 1 2 0 0 0 0 0 0\n");
  const std::string scn = tempPlan("measured.scn", "sense 1 9\nsense 3 9\ncycle 2\n");
  const auto j = nlohmann::json::parse(tool("--format json --worlds 0 --scenario " + test::shellQuote(scn) + " " +
                                            test::shellQuote(plan))
                                           .out);
  EXPECT_EQ(j["bounds"]["sense_reads"], 3);
  EXPECT_EQ(j["bounds"]["measured"]["worlds"], 1);
  EXPECT_EQ(j["bounds"]["measured"]["cycles"], 2);
  EXPECT_EQ(j["bounds"]["measured"]["sense_reads"], 3);
  EXPECT_EQ(j["bounds"]["measured"]["action_calls"], 1);
  // The random worlds: eight by default, each 300 cycles.
  const auto r = nlohmann::json::parse(tool("--format json " + test::shellQuote(plan)).out);
  EXPECT_EQ(r["bounds"]["measured"]["worlds"], 8);
  EXPECT_EQ(r["bounds"]["measured"]["cycles"], 2400);
  EXPECT_LE(r["bounds"]["measured"]["sense_reads"].get<int>(), 3);
  EXPECT_GE(r["bounds"]["measured"]["sense_reads"].get<int>(), 1);
  // The text says how tight the bound was.
  const auto t = tool("--worlds 0 --scenario " + test::shellQuote(scn) + " " + test::shellQuote(plan));
  EXPECT_NE(t.out.find("up to 3 sense reads (bound 1.00x that)"), std::string::npos) << t.out;
  // A scenario that cannot be read stops the check.
  EXPECT_EQ(tool("--scenario /nonexistent.scn " + test::shellQuote(plan)).status, 2);
  for (const auto& p : {plan, scn}) fs::remove(p);
}

TEST(CheckTool, RulesListsEveryRule) {
  const auto r = tool("--rules");
  EXPECT_EQ(r.status, 0);
  for (const CheckRule& rule : checkRules()) EXPECT_NE(r.out.find(std::string(rule.code) + " " + rule.name), std::string::npos);
}

}  // namespace
