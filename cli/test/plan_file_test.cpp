// The host loader of `.inst` plan files (SPEC §11, §12): diagnostics with
// file, line, column and field; strict loads as one unit that keep the
// previous plan when refused; lenient loads; names lines and names files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <fstream>
#include <string>
#include <vector>

#include "../../planner/test/trace_util.h"
#include "instinct/host/plan_file.h"

using namespace instinct;
using host::Diagnostics;
using host::HostPlanner;

namespace {

std::vector<std::string> strs(const Diagnostics& d) {
  std::vector<std::string> out;
  for (const auto& x : d) out.push_back(x.str());
  return out;
}

std::string dump(const Diagnostics& d) {
  std::string s;
  for (const auto& x : d) s += x.str() + "\n";
  return s;
}

template <class Id>
bool load(HostPlanner<Id>& p, const std::string& text, Diagnostics& d, bool lenient = false) {
  return p.loadText(text, "test.inst", lenient, d);
}

// A temporary file that is removed at the end of the test.
class TempFile {
 public:
  explicit TempFile(const std::string& text, const std::string& suffix = ".inst") {
    char name[] = "/tmp/instinct_plan_file_XXXXXX";
    const int fd = mkstemp(name);
    EXPECT_GE(fd, 0);
    close(fd);
    path_ = std::string(name) + suffix;
    std::rename(name, path_.c_str());
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A drive (always released) that calls action 7 with value 5.
const char* const kPlanA =
    "// plan A\n"
    "R I 0 0 0 0 1 1\n"
    "A A 2 7 5\n"
    "A D 1 2 10 3 0 4 0 0 0 0 0 0\n"
    "PELEM Go=1\n"
    "PELEM Move5=2\n"
    "RACTION Move=7\n";

// A drive that calls action 9 through an action pattern.
const char* const kPlanB =
    "R I 1 1 0 0 1 1\n"
    "A D 1 3 20 0 0 4 0 0 0 0 0 0\n"
    "A P 3\n"
    "A L 4 3 5 1\n"
    "A A 5 9 -1\n"
    "RSENSE Light=4\n";

}  // namespace

// ------------------------------------------------------------ diagnostics

TEST(PlanFile_Diagnostic, NamesFileLineColumnAndField) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 0 0 1 1 1 1\n"
                    "A C 2 0\n"
                    "A E 3 30 11 300 0 0 4 0 0 0\n",
                    d));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].file, "test.inst");
  EXPECT_EQ(d[0].line, 3);
  EXPECT_EQ(d[0].column, 13);
  EXPECT_FALSE(d[0].warning);
  EXPECT_EQ(d[0].str(), "test.inst:3:13: A E: priority 300 does not fit an 8-bit ID (0..255)");
}

TEST(PlanFile_Diagnostic, EachRefusalHasAClearMessage) {
  // One line each; the message names the command, the field and the value.
  struct Case {
    const char* line;
    const char* message;
  };
  const Case cases[] = {
      {"A P", "test.inst:2:4: A P: missing field id"},
      {"A E 3 2 1 5 0 0 4 0", "test.inst:2:20: A E: missing field hysteresis"},
      {"A P 5 6", "test.inst:2:7: A P: too many fields (1 expected)"},
      {"A A 5 x 0", "test.inst:2:7: A A: actionID 'x' is not a decimal number"},
      {"A P 0", "test.inst:2:5: A P: id 0 is not an element ID (1..255 with 8-bit IDs)"},
      {"A P 256", "test.inst:2:5: A P: id 256 is not an element ID (1..255 with 8-bit IDs)"},
      {"A L 5 256 1 1", "test.inst:2:7: A L: parent 256 does not fit an 8-bit ID (0..255)"},
      {"A D 5 1 1 0 0 256 0 0 0 0 0 0", "test.inst:2:15: A D: comparator 256 is not a comparator code (0..255)"},
      {"A C 5 2", "test.inst:2:7: A C: useOR 2 must be 0 or 1"},
      {"A D 5 1 1 65536 0 2 0 0 0 0 0 0", "test.inst:2:11: A D: interval 65536 does not fit 16 bits (0..65535)"},
      {"A E 5 1 1 1 0 0 2 32768 0 0",
       "test.inst:2:19: A E: senseValue 32768 does not fit a signed 16-bit number (-32768..32767)"},
      {"A A 5 1 -32769", "test.inst:2:9: A A: actionValue -32769 does not fit a signed 16-bit number (-32768..32767)"},
      {"A D 5 1 1 0 0 2 0 0 0 0 0 256", "test.inst:2:27: A D: rampInterval 256 does not fit an 8-bit ID (0..255)"},
      {"X Y", "test.inst:2:1: unknown command 'X Y'"},
      {"a p 5", "test.inst:2:1: unknown command 'a p' (command letters are upper case)"},
      {"HighByte = New Priority =", "test.inst:2:1: unknown command 'HighByte'"},
      {"R I 1 1 1 1 1 256", "test.inst:2:15: R I: nA 256 does not fit an 8-bit ID (0..255)"},
      {"M G 1 1 1 1 1 2", "test.inst:2:15: M G: sense 2 must be 0 or 1"},
      {"M N 5 1 1 1 1 1 1", "test.inst:2:5: M N: no element with id 5"},
      {"D N 5", "test.inst:2:5: D N: no element with id 5"},
      {"I S 70000", "test.inst:2:5: I S: planId 70000 does not fit 16 bits (0..65535)"},
  };
  for (const Case& c : cases) {
    HostPlanner<uint8_t> p;
    Diagnostics d;
    EXPECT_FALSE(load(p, std::string("R I 1 1 1 1 1 1\n") + c.line + "\nA A 9 1 0\nA D 8 9 1 0 0 4 0 0 0 0 0 0\n", d))
        << c.line;
    ASSERT_EQ(d.size(), 1u) << c.line << "\n" << dump(d);
    EXPECT_EQ(d[0].str(), c.message);
  }
}

TEST(PlanFile_Diagnostic, MessagesFor16BitIds) {
  HostPlanner<uint16_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 0 0 0 0 1 1\n"
                    "A A 2 7 0\n"
                    "A D 1 2 70000 0 0 4 0 0 0 0 0 0\n"
                    "A P 65536\n",
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:3:9: A D: priority 70000 does not fit a 16-bit ID (0..65535)",
                         "test.inst:4:5: A P: id 65536 is not an element ID (1..65535 with 16-bit IDs)",
                         "test.inst: the plan has no drive",
                     }));
}

TEST(PlanFile_Diagnostic, DuplicateIdNamesTheFirstUse) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 1 0 0 0 1 2\n"
                    "A A 2 7 0\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0\n"
                    "PLAN A P  2\n",
                    d));
  EXPECT_EQ(strs(d), std::vector<std::string>{"test.inst:4:11: A P: id 2 is already used (by the A A on line 2)"});
}

TEST(PlanFile_Diagnostic, NoRoomSaysWhatWasReserved) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "A P 3\n"
                    "R I 0 0 0 0 1 1\n"
                    "A A 2 7 0\n"
                    "A A 4 7 0\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0\n",
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:1:1: A P: no room for another Action Pattern (no R I before this line reserved room)",
                         "test.inst:4:1: A A: no room for another Action (the R I on line 2 reserved room for 1)",
                     }));
}

TEST(PlanFile_Diagnostic, ColumnsCountFromTheLineStartWithPlanAndTabs) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p, "R I 0 0 0 0 1 1\nPLAN\tA A\t2 7 99999\n", d));
  ASSERT_GE(d.size(), 1u);
  EXPECT_EQ(d[0].line, 2);
  EXPECT_EQ(d[0].column, 14);
  EXPECT_EQ(d[0].message, "A A: actionValue 99999 does not fit a signed 16-bit number (-32768..32767)");
}

// ----------------------------------------------------------------- strict

TEST(PlanFile_Strict, OneBadLineRefusesTheWholeFile) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 0 0 0 0 2 2\n"
                    "A A 2 7 0\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0\n"
                    "A A 3 7 0 0\n"  // one field too many
                    "A A 4 7 0\n",
                    d));
  EXPECT_EQ(strs(d), std::vector<std::string>{"test.inst:4:11: A A: too many fields (3 expected)"});
  // Nothing of the file was loaded.
  EXPECT_TRUE(p.desc().elements.empty());
  EXPECT_EQ(p.core().counts()[Kind::Action], 0);
  EXPECT_EQ(p.runPlan(), ERROR);
}

TEST(PlanFile_Strict, ListsEveryProblemInLineOrder) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 0 0 0 0 1 2\n"
                    "A A 2 7 x\n"
                    "A A 3 7 0\n"
                    "Q Q\n"
                    "A D 1 3 10 0 0 4 0 0 0 0 0 0\n"
                    "A A 3 8 0\n",
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:2:9: A A: actionValue 'x' is not a decimal number",
                         "test.inst:4:1: unknown command 'Q Q'",
                         "test.inst:6:5: A A: id 3 is already used (by the A A on line 3)",
                     }));
}

TEST(PlanFile_Strict, RefusedLinesAndStructureProblemsAreListedTogether) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 1 0 0 0 1 1\n"
                    "A A 2 7 0\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0 1\n"  // refused: the plan then has no drive
                    "A P 5\n",                           // empty
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:3:30: A D: too many fields (12 expected)",
                         "test.inst: the plan has no drive",
                         "test.inst:4: A P 5: the action pattern has no action pattern elements",
                     }));
}

TEST(PlanFile_Strict, MalformedNamesLineRefusesTheFile) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p, std::string(kPlanA) + "PELEM Broken\n", d));
  EXPECT_EQ(strs(d),
            std::vector<std::string>{"test.inst:8:7: PELEM: expected name=id, got 'Broken'"});
}

TEST(PlanFile_Strict, GoodFileLoadsAndRuns) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanA, d)) << dump(d);
  EXPECT_TRUE(d.empty());
  ASSERT_EQ(p.desc().elements.size(), 2u);
  EXPECT_EQ(p.desc().elements[0].kind, Kind::Action);
  EXPECT_EQ(p.desc().elements[0].line, 3);
  EXPECT_EQ(p.desc().elements[1].fields, (std::vector<int32_t>{1, 2, 10, 3, 0, 4, 0, 0, 0, 0, 0, 0}));
  EXPECT_TRACE(test::traceWith(p, "cycle", false), R"(
    cycle 1
    action 7 5 0 -> S
    result S
  )");
}

TEST(PlanFile_Strict, CrLfAndNoFinalNewline) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, "R I 0 0 0 0 1 1\r\nA A 2 7 -5\r\nPELEM Go=1\r\nA D 1 2 10 0 0 4 0 0 0 0 0 0", d)) << dump(d);
  EXPECT_EQ(p.names().element(1), "Go(1)");
  EXPECT_EQ(p.desc().elements.size(), 2u);
}

TEST(PlanFile_Strict, OutputOfDisplayCommandsIsKept) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, std::string(kPlanA) + "S C\nD H\nD N 1\nI S 7\nI R\n", d)) << dump(d);
  EXPECT_EQ(p.output(), (std::vector<std::string>{"0 0 0 0 1 1", "2", "A D 1 2 10 3 0 4 0 0 0 0 0 0", "7"}));
  EXPECT_EQ(p.desc().planId, 7);
}

// --------------------------------------------------------- previous plan

TEST(PlanFile_Previous, RefusedFileKeepsThePreviousPlanAndItsState) {
  HostPlanner<uint8_t> p, reference;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanA, d));
  ASSERT_TRUE(load(reference, kPlanA, d));
  // Both run one cycle: the drive's interval (3) now closes its gate.
  const auto first = test::traceWith(p, "cycle", false);
  EXPECT_EQ(test::traceWith(reference, "cycle", false), first);

  Diagnostics bad;
  EXPECT_FALSE(load(p, std::string(kPlanB) + "A A 6 1 1 1\n", bad));
  EXPECT_FALSE(bad.empty());
  // The old plan, its names and its description are still there...
  ASSERT_EQ(p.desc().elements.size(), 2u);
  EXPECT_EQ(p.desc().elements[0].id(), 2u);
  EXPECT_EQ(p.names().element(1), "Go(1)");
  EXPECT_EQ(p.names().action(7), "Move(7)");
  EXPECT_TRUE(p.names().senses.empty());
  EXPECT_EQ(p.core().counts()[Kind::ActionPattern], 0);
  // ...and so is its runtime state: the gate is still closed.
  const char* rest = "cycle 2\ntimers 3\ncycle\n";
  const auto after = test::traceWith(p, rest, false);
  EXPECT_EQ(after, test::traceWith(reference, rest, false));
  EXPECT_TRACE(after, R"(
    cycle 1
    result F
    cycle 2
    result F
    cycle 3
    action 7 5 0 -> S
    result S
  )");
}

TEST(PlanFile_Previous, NotWellFormedFileKeepsThePreviousPlan) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanB, d));
  EXPECT_FALSE(load(p, "R I 0 0 0 0 1 1\nA D 1 2 10 0 0 4 0 0 0 0 0 0\n", d));
  EXPECT_EQ(p.desc().elements.size(), 4u);
  EXPECT_EQ(p.names().sense(4), "Light(4)");
  EXPECT_TRACE(test::traceWith(p, "cycle", false), R"(
    cycle 1
    action 9 -1 0 -> S
    result S
  )");
}

TEST(PlanFile_Previous, FailedLenientLoadKeepsThePreviousPlan) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanB, d));
  // Leniently, the bad drive line is skipped; then there is no drive.
  EXPECT_FALSE(load(p, "R I 0 0 0 0 1 1\nA A 2 1 0\nA D 1 2 300 0 0 4 0 0 0 0 0 0\n", d, true));
  EXPECT_EQ(p.desc().elements.size(), 4u);
  EXPECT_EQ(p.core().counts()[Kind::ActionPattern], 1);
}

TEST(PlanFile_Previous, UnreadableFileKeepsThePreviousPlan) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanA, d));
  EXPECT_FALSE(p.loadFile("/nonexistent/dir/plan.inst", false, d));
  EXPECT_EQ(d.back().str(), "/nonexistent/dir/plan.inst: cannot read the file");
  EXPECT_EQ(p.desc().elements.size(), 2u);
  EXPECT_TRACE(test::traceWith(p, "cycle", false), R"(
    cycle 1
    action 7 5 0 -> S
    result S
  )");
}

TEST(PlanFile_Previous, AcceptedFileReplacesPlanAndNames) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanA, d));
  ASSERT_TRUE(load(p, kPlanB, d));
  EXPECT_EQ(p.desc().elements.size(), 4u);
  EXPECT_TRUE(p.names().elements.empty());
  EXPECT_TRUE(p.names().actions.empty());
  EXPECT_EQ(p.names().sense(4), "Light(4)");
  EXPECT_TRACE(test::traceWith(p, "cycle", false), R"(
    cycle 1
    action 9 -1 0 -> S
    result S
  )");
}

TEST(PlanFile_Previous, MonitorAndWorldCarryOverToANewPlan) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, kPlanA, d));
  int events = 0;
  Monitor m;
  m.context = &events;
  m.onEvent = [](void* c, const MonitorEvent&) { ++*static_cast<int*>(c); };
  int actions = 0;
  Env env;
  env.context = &actions;
  env.executeAction = [](void* c, uint16_t, int16_t, bool) -> Status {
    ++*static_cast<int*>(c);
    return SUCCESS;
  };
  p.setEnv(env);
  p.attachMonitor(&m);
  p.setGlobalMonitorFlags(kAllEvents);
  ASSERT_TRUE(load(p, kPlanB, d));
  EXPECT_EQ(p.runPlan(), SUCCESS);
  EXPECT_EQ(actions, 1);
  // The sense event of D1's TR releaser, then executed and success of D1,
  // AP3, APE4 and A5.
  EXPECT_EQ(events, 9);
}

// ---------------------------------------------------------------- lenient

TEST(PlanFile_Lenient, SkipsBadLinesWithWarningsAndLoadsTheRest) {
  const std::string text =
      "R I 0 0 0 0 1 2\n"
      "A A 2 7 0\n"
      "stray text from an export\n"
      "A A 3 7 0 9\n"
      "A D 1 2 10 0 0 4 0 0 0 0 0 0\n"
      "PELEM =1\n"
      "A A 3 8 0\n";
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, text, d, true)) << dump(d);
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:3:1: warning: unknown command 'stray' (line skipped)",
                         "test.inst:4:11: warning: A A: too many fields (3 expected) (line skipped)",
                         "test.inst:6:7: warning: PELEM: expected name=id, got '=1' (line skipped)",
                     }));
  EXPECT_FALSE(host::hasErrors(d));
  EXPECT_EQ(p.desc().elements.size(), 3u);
  EXPECT_EQ(p.desc().find(3)->fields, (std::vector<int32_t>{3, 8, 0}));
  EXPECT_TRACE(test::traceWith(p, "cycle", false), R"(
    cycle 1
    action 7 0 0 -> S
    result S
  )");
  // Strictly, the same lines are errors and nothing loads.
  HostPlanner<uint8_t> strict;
  Diagnostics ds;
  EXPECT_FALSE(load(strict, text, ds));
  ASSERT_EQ(ds.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_FALSE(ds[i].warning);
    EXPECT_EQ(ds[i].line, d[i].line);
    EXPECT_EQ(ds[i].column, d[i].column);
  }
}

TEST(PlanFile_Lenient, StructureProblemsStillRefuseTheFile) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  // The skipped action leaves the drive's child unresolved.
  EXPECT_FALSE(load(p,
                    "R I 0 0 0 0 1 1\n"
                    "A A 2 7 40000\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0\n",
                    d, true));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:2:9: warning: A A: actionValue 40000 does not fit a signed 16-bit number "
                         "(-32768..32767) (line skipped)",
                         "test.inst:3:7: A D 1: child 2 is not an element of the plan",
                     }));
  EXPECT_TRUE(host::hasErrors(d));
}

// ------------------------------------------------------------------ names

TEST(PlanFile_Names, NamesLinesInThePlanFile) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(load(p, std::string(kPlanA) + "PLAN RSENSE Sonar=3 // front\n\tRACTION  Stop=0\n", d)) << dump(d);
  EXPECT_EQ(p.names().element(1), "Go(1)");
  EXPECT_EQ(p.names().element(2), "Move5(2)");
  EXPECT_EQ(p.names().element(3), "3");
  EXPECT_EQ(p.names().action(7), "Move(7)");
  EXPECT_EQ(p.names().action(0), "Stop(0)");
  EXPECT_EQ(p.names().sense(3), "Sonar(3)");
  EXPECT_EQ(p.names().elementLines.at(1), 5);
  EXPECT_EQ(p.names().senseLines.at(3), 8);
  // Names do not change the plan.
  EXPECT_EQ(p.desc().elements.size(), 2u);
}

TEST(PlanFile_Names, NamesFileIgnoresOtherLines) {
  TempFile f(
      "// names of a plan\n"
      "PLAN R C\n"
      "PELEM Explore=10\n"
      "A A 1 2 3\n"
      "RACTION SetSpeed=2\n"
      "\n"
      "RSENSE Sonar=1\r\n");
  host::Names names;
  Diagnostics d;
  ASSERT_TRUE(host::loadNamesFile(f.path(), 8, names, d)) << dump(d);
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(names.elements, (std::map<uint32_t, std::string>{{10, "Explore"}}));
  EXPECT_EQ(names.actions, (std::map<uint32_t, std::string>{{2, "SetSpeed"}}));
  EXPECT_EQ(names.senses, (std::map<uint32_t, std::string>{{1, "Sonar"}}));
  EXPECT_EQ(names.elementLines.at(10), 3);
}

TEST(PlanFile_Names, MalformedNamesLinesAreEachReported) {
  TempFile f(
      "PELEM Good=1\n"
      "PELEM NoId\n"
      "PELEM =3\n"
      "RACTION Move=\n"
      "RSENSE Light=x1\n"
      "PELEM Big=256\n"
      "PELEM\n"
      "RSENSE a=1 b=2\n"
      "PELEM Fine=2\n");
  host::Names names;
  Diagnostics d;
  EXPECT_FALSE(host::loadNamesFile(f.path(), 8, names, d));
  const std::string p = f.path();
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         p + ":2:7: PELEM: expected name=id, got 'NoId'",
                         p + ":3:7: PELEM: expected name=id, got '=3'",
                         p + ":4:9: RACTION: expected name=id, got 'Move='",
                         p + ":5:8: RSENSE: id 'x1' is not a decimal number",
                         p + ":6:7: PELEM: id 256 does not fit an 8-bit ID (0..255)",
                         p + ":7:1: PELEM: expected name=id after it (the name of an element ID)",
                         p + ":8:12: RSENSE: expected one name=id, got more words ('b=2')",
                     }));
  // The good lines are still read.
  EXPECT_EQ(names.element(1), "Good(1)");
  EXPECT_EQ(names.element(2), "Fine(2)");
}

TEST(PlanFile_Names, IdsAsWideAsTheBuild) {
  host::Names names;
  std::string error;
  int column = -1;
  EXPECT_TRUE(host::parseNamesLine("PELEM Mate=600", 16, names, 1, error, &column));
  EXPECT_EQ(names.element(600), "Mate(600)");
  EXPECT_FALSE(host::parseNamesLine("PELEM Mate=600", 8, names, 1, error, &column));
  EXPECT_EQ(error, "PELEM: id 600 does not fit an 8-bit ID (0..255)");
  EXPECT_EQ(column, 7);
  EXPECT_FALSE(host::parseNamesLine("PELEM Mate=65536", 16, names, 1, error, &column));
  EXPECT_EQ(error, "PELEM: id 65536 does not fit a 16-bit ID (0..65535)");
}

TEST(PlanFile_Names, OtherLinesAreNoNamesLines) {
  host::Names names;
  std::string error;
  for (const char* l : {"A A 1 2 3", "", "// PELEM x", "PELEMENT x=1", "R C"})
    EXPECT_TRUE(host::parseNamesLine(l, 8, names, 1, error)) << l;
  EXPECT_TRUE(names.empty());
}

TEST(PlanFile_Names, MissingNamesFile) {
  host::Names names;
  Diagnostics d;
  EXPECT_FALSE(host::loadNamesFile("/nonexistent/names.inst", 8, names, d));
  EXPECT_EQ(strs(d), std::vector<std::string>{"/nonexistent/names.inst: cannot read the file"});
}

// -------------------------------------------------- §12 at the element line

TEST(PlanFile_Structure, ProblemsAtTheLineAndFieldOfTheElement) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 2 2 2 3 2 1\n"              // 1
                    "A D 1 99 10 0 0 4 0 0 0 0 0 0\n"  // 2 child missing
                    "A D 2 0 10 0 0 4 0 0 0 0 0 0\n"   // 3 child 0
                    "A C 10 0\n"                      // 4
                    "A E 11 10 12 1 0 0 4 0 0 0\n"    // 5 child is a CE
                    "A E 12 20 30 1 0 0 4 0 0 0\n"    // 6 parent is an AP
                    "A P 20\n"                        // 7
                    "A L 21 10 30 1\n"                // 8 parent is a C
                    "A A 30 1 0\n"                    // 9
                    "A C 40 1\n"                      // 10 empty
                    "A P 50\n"                        // 11 empty
                    "A E 13 10 2 1 0 0 4 0 0 0\n",    // 12 child is a drive
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:2:7: A D 1: child 99 is not an element of the plan",
                         "test.inst:3:7: A D 2: child is 0 (none)",
                         "test.inst:5:11: A E 11: child 12 is a Competence Element; a child must be an Action, an "
                         "Action Pattern or a Competence",
                         "test.inst:6:8: A E 12: parent 20 is an Action Pattern, not a Competence",
                         "test.inst:12:11: A E 13: child 2 is a Drive; a child must be an Action, an Action Pattern "
                         "or a Competence",
                         "test.inst:8:8: A L 21: parent 10 is a Competence, not an Action Pattern",
                         "test.inst:10: A C 40: the competence has no competence elements",
                         "test.inst:7: A P 20: the action pattern has no action pattern elements",
                         "test.inst:11: A P 50: the action pattern has no action pattern elements",
                     }))
      << dump(d);
}

TEST(PlanFile_Structure, CyclesAtTheLinesOfTheirElements) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 1 1 1 1 1 0\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0\n"
                    "A C 2 0\n"
                    "A E 3 2 4 1 0 0 4 0 0 0\n"
                    "A P 4\n"
                    "A L 5 4 2 1\n",
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:5: A P 4: it can reach itself through its children (a cycle)",
                         "test.inst:3: A C 2: it can reach itself through its children (a cycle)",
                     }));
}

TEST(PlanFile_Structure, CyclesAreListedBesideReferenceProblems) {
  // SPEC §12: every problem is listed, even when the core stopped at the
  // unresolved reference before looking for cycles.
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p,
                    "R I 0 0 2 2 1 0\n"
                    "A D 1 2 10 0 0 4 0 0 0 0 0 0\n"
                    "A C 2 0\n"
                    "A E 3 2 2 1 0 0 4 0 0 0\n"  // C2 is its own child
                    "A C 4 0\n"
                    "A E 5 4 77 1 0 0 4 0 0 0\n",  // child missing
                    d));
  EXPECT_EQ(strs(d), (std::vector<std::string>{
                         "test.inst:6:9: A E 5: child 77 is not an element of the plan",
                         "test.inst:3: A C 2: it can reach itself through its children (a cycle)",
                     }));
}

TEST(PlanFile_Structure, NoDriveIsAboutTheWholeFile) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_FALSE(load(p, "R I 0 0 0 0 0 1\nA A 1 1 1\n", d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].line, 0);
  EXPECT_EQ(d[0].str(), "test.inst: the plan has no drive");
  Diagnostics e;
  EXPECT_FALSE(load(p, "", e));
  EXPECT_EQ(strs(e), std::vector<std::string>{"test.inst: the plan has no drive"});
}

TEST(PlanFile_Structure, ForwardReferencesLoad) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_TRUE(load(p,
                   "R I 1 1 1 1 1 1\n"
                   "A D 1 2 10 0 0 4 0 0 0 0 0 0\n"
                   "A E 3 2 4 1 0 0 4 0 0 0\n"
                   "A L 5 4 6 1\n"
                   "A C 2 0\n"
                   "A P 4\n"
                   "A A 6 3 0\n",
                   d))
      << dump(d);
}
