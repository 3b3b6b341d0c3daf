// SPEC §13 scenarios: the directives, their syntax and ranges, and that a
// scenario with a bad directive is reported line by line and runs nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../../planner/test/trace_util.h"
#include "instinct/host/scenario.h"

using namespace instinct;
using host::Diagnostics;
using host::Directive;
using host::Scenario;

namespace {

bool parse(const std::string& text, Scenario& s, Diagnostics& d, int bits = 8) {
  return host::parseScenario(text, "test.scenario", bits, s, d);
}

// The one diagnostic a one-line bad scenario gives, as text.
std::string badLine(const std::string& text, int bits = 8) {
  Scenario s;
  Diagnostics d;
  EXPECT_FALSE(parse(text, s, d, bits)) << text;
  EXPECT_TRUE(s.directives.empty()) << text;
  EXPECT_EQ(d.size(), 1u) << text;
  return d.empty() ? std::string() : d[0].str();
}

std::string show(const Directive& d) {
  const char* type[] = {"sense", "action", "timers", "cycle"};
  return std::string(type[d.type]) + " " + std::to_string(d.a) + " " + std::to_string(d.b) + " @" +
         std::to_string(d.line);
}

std::vector<std::string> shown(const Scenario& s) {
  std::vector<std::string> out;
  for (const auto& d : s.directives) out.push_back(show(d));
  return out;
}

// A drive released while sense 1 is above 5 (GT), calling action 7 with 3.
const char* const kPlan =
    "R I 0 0 0 0 1 1\n"
    "A A 2 7 3\n"
    "A D 1 2 10 0 1 2 5 0 0 0 0 0\n";

}  // namespace

// -------------------------------------------------------------- directives

TEST(Scenario_Directive, EachDirectiveIsRead) {
  Scenario s;
  Diagnostics d;
  ASSERT_TRUE(parse("sense 3 -7\n"
                    "action 4 S\n"
                    "action 5 F\n"
                    "action 6 P\n"
                    "action 7 E\n"
                    "timers 9\n"
                    "cycle 12\n"
                    "cycle\n",
                    s, d));
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(shown(s), (std::vector<std::string>{
                          "sense 3 -7 @1",
                          "action 4 " + std::to_string(SUCCESS) + " @2",
                          "action 5 " + std::to_string(FAIL) + " @3",
                          "action 6 " + std::to_string(IN_PROGRESS) + " @4",
                          "action 7 " + std::to_string(ERROR) + " @5",
                          "timers 9 0 @6",
                          "cycle 12 0 @7",
                          "cycle 1 0 @8",
                      }));
  EXPECT_EQ(s.cycles(), 13u);
}

TEST(Scenario_Directive, CycleWithoutCountIsOneAndCycleZeroIsNone) {
  Scenario s;
  Diagnostics d;
  ASSERT_TRUE(parse("cycle\ncycle 0\n", s, d));
  ASSERT_EQ(s.directives.size(), 2u);
  EXPECT_EQ(s.directives[0].a, 1u);
  EXPECT_EQ(s.directives[1].a, 0u);
  EXPECT_EQ(s.cycles(), 1u);
}

// ------------------------------------------------------------------ syntax

TEST(Scenario_Syntax, CommentsAndBlankLines) {
  Scenario s;
  Diagnostics d;
  ASSERT_TRUE(parse("# a scenario\n"
                    "\n"
                    "   \t \n"
                    "sense 1 5 # the light\n"
                    "cycle 2#no space\n"
                    "    # indented comment\n"
                    "# cycle 99\n"
                    "timers 1\n",
                    s, d));
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(shown(s), (std::vector<std::string>{"sense 1 5 @4", "cycle 2 0 @5", "timers 1 0 @8"}));
}

TEST(Scenario_Syntax, TabsCrLfAndNoFinalNewline) {
  Scenario s;
  Diagnostics d;
  ASSERT_TRUE(parse("\tsense\t1\t-5\r\ncycle  3\r\naction 2 P", s, d));
  EXPECT_TRUE(d.empty()) << (d.empty() ? "" : d[0].str());
  EXPECT_EQ(shown(s), (std::vector<std::string>{"sense 1 -5 @1", "cycle 3 0 @2",
                                                "action 2 " + std::to_string(IN_PROGRESS) + " @3"}));
}

TEST(Scenario_Syntax, EmptyScenarioIsValid) {
  Scenario s;
  Diagnostics d;
  EXPECT_TRUE(parse("", s, d));
  EXPECT_TRUE(parse("# nothing\n\n", s, d));
  EXPECT_TRUE(s.directives.empty());
  EXPECT_TRUE(d.empty());
}

// ---------------------------------------------------------------- bad lines

TEST(Scenario_Bad, UnknownDirectives) {
  EXPECT_EQ(badLine("cycles 2"), "test.scenario:1:1: unknown directive 'cycles' (sense, action, timers, cycle)");
  EXPECT_EQ(badLine("Cycle"), "test.scenario:1:1: unknown directive 'Cycle' (sense, action, timers, cycle)");
  EXPECT_EQ(badLine("  run 3"), "test.scenario:1:3: unknown directive 'run' (sense, action, timers, cycle)");
}

TEST(Scenario_Bad, SenseDirective) {
  EXPECT_EQ(badLine("sense 1"), "test.scenario:1:1: sense: expected 'sense ID VALUE'");
  EXPECT_EQ(badLine("sense 1 2 3"), "test.scenario:1:11: sense: expected 'sense ID VALUE'");
  EXPECT_EQ(badLine("sense x 2"), "test.scenario:1:7: sense: ID 'x' is not a decimal number");
  EXPECT_EQ(badLine("sense 1 2.5"), "test.scenario:1:9: sense: value '2.5' is not a decimal number");
  EXPECT_EQ(badLine("sense 1 32768"), "test.scenario:1:9: sense: value 32768 does not fit a signed 16-bit number (-32768..32767)");
  EXPECT_EQ(badLine("sense 1 -32769"), "test.scenario:1:9: sense: value -32769 does not fit a signed 16-bit number (-32768..32767)");
  EXPECT_EQ(badLine("sense 256 0"), "test.scenario:1:7: sense: ID 256 does not fit an 8-bit ID (0..255)");
  EXPECT_EQ(badLine("sense -1 0"), "test.scenario:1:7: sense: ID -1 does not fit an 8-bit ID (0..255)");
  EXPECT_EQ(badLine("sense 65536 0", 16), "test.scenario:1:7: sense: ID 65536 does not fit a 16-bit ID (0..65535)");
}

TEST(Scenario_Bad, ActionDirective) {
  EXPECT_EQ(badLine("action 1"), "test.scenario:1:1: action: expected 'action ID S|F|P|E'");
  EXPECT_EQ(badLine("action 1 S F"), "test.scenario:1:12: action: expected 'action ID S|F|P|E'");
  EXPECT_EQ(badLine("action 1 s"), "test.scenario:1:10: action: result 's' is not one of S F P E");
  EXPECT_EQ(badLine("action 1 X"), "test.scenario:1:10: action: result 'X' is not one of S F P E");
  EXPECT_EQ(badLine("action 1 SF"), "test.scenario:1:10: action: result 'SF' is not one of S F P E");
  EXPECT_EQ(badLine("action 1 1"), "test.scenario:1:10: action: result '1' is not one of S F P E");
  EXPECT_EQ(badLine("action 300 S"), "test.scenario:1:8: action: ID 300 does not fit an 8-bit ID (0..255)");
}

TEST(Scenario_Bad, TimersDirective) {
  EXPECT_EQ(badLine("timers"), "test.scenario:1:1: timers: expected 'timers N'");
  EXPECT_EQ(badLine("timers 1 2"), "test.scenario:1:10: timers: expected 'timers N'");
  EXPECT_EQ(badLine("timers 65536"), "test.scenario:1:8: timers: N 65536 does not fit 16 bits (0..65535)");
  EXPECT_EQ(badLine("timers -1"), "test.scenario:1:8: timers: N -1 does not fit 16 bits (0..65535)");
  EXPECT_EQ(badLine("timers ten"), "test.scenario:1:8: timers: N 'ten' is not a decimal number");
}

TEST(Scenario_Bad, CycleDirective) {
  EXPECT_EQ(badLine("cycle 1 2"), "test.scenario:1:9: cycle: expected 'cycle [K]'");
  EXPECT_EQ(badLine("cycle 4294967296"), "test.scenario:1:7: cycle: K 4294967296 does not fit 32 bits (0..4294967295)");
  EXPECT_EQ(badLine("cycle 99999999999999999999999"),
            "test.scenario:1:7: cycle: K 99999999999999999999999 does not fit 32 bits (0..4294967295)");
  EXPECT_EQ(badLine("cycle -1"), "test.scenario:1:7: cycle: K -1 does not fit 32 bits (0..4294967295)");
  EXPECT_EQ(badLine("cycle +1"), "test.scenario:1:7: cycle: K '+1' is not a decimal number");
  EXPECT_EQ(badLine("cycle 0x10"), "test.scenario:1:7: cycle: K '0x10' is not a decimal number");
}

TEST(Scenario_Bad, EveryBadLineIsReportedAndNothingIsKept) {
  Scenario s;
  Diagnostics d;
  EXPECT_FALSE(parse("cycle 2\n"
                     "sense 1\n"
                     "# fine\n"
                     "cycle 3\n"
                     "action 2 Q\n"
                     "timers 70000\n"
                     "cycle\n",
                     s, d));
  std::vector<int> lines;
  for (const auto& x : d) lines.push_back(x.line);
  EXPECT_EQ(lines, (std::vector<int>{2, 5, 6}));
  for (const auto& x : d) {
    EXPECT_FALSE(x.warning);
    EXPECT_EQ(x.file, "test.scenario");
  }
  EXPECT_TRUE(s.directives.empty());
  EXPECT_EQ(s.cycles(), 0u);
}

TEST(Scenario_Bad, ABadScenarioReplacesWhatWasParsedBefore) {
  Scenario s;
  Diagnostics d;
  ASSERT_TRUE(parse("cycle 5\n", s, d));
  EXPECT_FALSE(parse("cycle 1\nbad\n", s, d));
  EXPECT_TRUE(s.directives.empty());
}

TEST(Scenario_Bad, MissingFile) {
  Scenario s;
  Diagnostics d;
  EXPECT_FALSE(host::loadScenarioFile("/nonexistent/x.scenario", 8, s, d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].str(), "/nonexistent/x.scenario: cannot read the file");
}

// ------------------------------------------------------------------ ranges

TEST(Scenario_Range, LimitsAreAccepted) {
  Scenario s;
  Diagnostics d;
  ASSERT_TRUE(parse("sense 0 -32768\n"
                    "sense 255 32767\n"
                    "action 0 S\n"
                    "action 255 E\n"
                    "timers 0\n"
                    "timers 65535\n"
                    "cycle 0\n"
                    "cycle 4294967295\n",
                    s, d));
  EXPECT_EQ(shown(s), (std::vector<std::string>{
                          "sense 0 -32768 @1",
                          "sense 255 32767 @2",
                          "action 0 " + std::to_string(SUCCESS) + " @3",
                          "action 255 " + std::to_string(ERROR) + " @4",
                          "timers 0 0 @5",
                          "timers 65535 0 @6",
                          "cycle 0 0 @7",
                          "cycle 4294967295 0 @8",
                      }));
  EXPECT_EQ(s.cycles(), 4294967295u);
}

TEST(Scenario_Range, IdsAsWideAsTheBuild) {
  Scenario s;
  Diagnostics d;
  EXPECT_TRUE(parse("sense 65535 1\naction 600 F\n", s, d, 16));
  EXPECT_EQ(shown(s), (std::vector<std::string>{"sense 65535 1 @1", "action 600 " + std::to_string(FAIL) + " @2"}));
  EXPECT_EQ(badLine("action 600 F"), "test.scenario:1:8: action: ID 600 does not fit an 8-bit ID (0..255)");
}

// --------------------------------------------------------------- running

TEST(Scenario_Run, CycleZeroRunsNothing) {
  EXPECT_TRUE(test::trace(kPlan, "cycle 0\n").empty());
  EXPECT_TRUE(test::trace(kPlan, "sense 1 9\ntimers 4\n").empty());
}

TEST(Scenario_Run, CycleWithoutCountRunsOne) {
  EXPECT_TRACE(test::trace(kPlan, "cycle\n"), R"(
    cycle 1
    sense 1 0
    result F
  )");
}

TEST(Scenario_Run, SensesAndActionsHoldFromTheirLineOn) {
  EXPECT_TRACE(test::trace(kPlan,
                           "cycle\n"
                           "sense 1 6\n"
                           "cycle 2\n"
                           "action 7 F\n"
                           "cycle\n"
                           "sense 1 5\n"
                           "cycle\n"),
               R"(
    cycle 1
    sense 1 0
    result F
    cycle 2
    sense 1 6
    action 7 3 0 -> S
    result S
    cycle 3
    sense 1 6
    action 7 3 0 -> S
    result S
    cycle 4
    sense 1 6
    action 7 3 0 -> F
    result F
    cycle 5
    sense 1 5
    result F
  )");
}

TEST(Scenario_Run, InProgressAndErrorResults) {
  EXPECT_TRACE(test::trace(kPlan,
                           "sense 1 6\n"
                           "action 7 P\n"
                           "cycle 2\n"
                           "action 7 E\n"
                           "cycle\n"),
               R"(
    cycle 1
    sense 1 6
    action 7 3 0 -> P
    result P
    cycle 2
    sense 1 6
    action 7 3 1 -> P
    result P
    cycle 3
    sense 1 6
    action 7 3 1 -> E
    result E
  )");
}

TEST(Scenario_Run, TimersAdvanceTheDrivesInterval) {
  // Interval 2, always released (TR reads no sense).
  const char* plan =
      "R I 0 0 0 0 1 1\n"
      "A A 2 7 3\n"
      "A D 1 2 10 2 0 4 0 0 0 0 0 0\n";
  EXPECT_TRACE(test::trace(plan,
                           "cycle 2\n"
                           "timers 1\n"
                           "cycle\n"
                           "timers 1\n"
                           "cycle\n"),
               R"(
    cycle 1
    action 7 3 0 -> S
    result S
    cycle 2
    result F
    cycle 3
    result F
    cycle 4
    action 7 3 0 -> S
    result S
  )");
  // timers 0 changes nothing; a big step opens the gate at once.
  EXPECT_TRACE(test::trace(plan, "cycle\ntimers 0\ncycle\ntimers 65535\ncycle\n"), R"(
    cycle 1
    action 7 3 0 -> S
    result S
    cycle 2
    result F
    cycle 3
    action 7 3 0 -> S
    result S
  )");
}

TEST(Scenario_Run, CyclesAreNumberedAcrossTheScenario) {
  const auto t = test::trace(kPlan, "cycle 2\ncycle 0\ncycle\ncycle 3\n");
  const auto cycles = test::only(t, {"cycle"});
  EXPECT_EQ(cycles, (std::vector<std::string>{"cycle 1", "cycle 2", "cycle 3", "cycle 4", "cycle 5", "cycle 6"}));
}
