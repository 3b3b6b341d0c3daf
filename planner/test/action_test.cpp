// SPEC §6: executing an Action and its checkForComplete flag.
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Drive 1 (released by sense 1 EQ 0) -> Action 10 (actionID 1, value 0).
const std::string kOne = plan(
    "A D 1 10 1 0 1 0 0 0 0 0 0 0\n"
    "A A 10 1 0\n");

}  // namespace

TEST(Action_Call, PassesActionIdAndValueNotElementId) {
  const std::string p = plan(
      "A D 1 10 1 0 1 4 0 0 0 0 0 0\n"
      "A A 10 3 -7\n");
  EXPECT_TRACE(trace(p, "cycle\n", true), R"(
    cycle 1
    event sense 1 0
    event executed 1
    event executed 10
    action 3 -7 0 -> S
    event success 10
    event success 1
    result S
  )");
}

TEST(Action_Call, ActionIdAndValueAtTheirLimits) {
  auto t8 = trace(plan("A D 1 10 1 0 1 4 0 0 0 0 0 0\nA A 10 255 -32768\n"), "cycle\n");
  EXPECT_TRACE(t8, "cycle 1\naction 255 -32768 0 -> S\nresult S");
  auto t16 = trace<uint16_t>(plan("A D 1 10 1 0 1 4 0 0 0 0 0 0\nA A 10 65535 32767\n"), "cycle\n");
  EXPECT_TRACE(t16, "cycle 1\naction 65535 32767 0 -> S\nresult S");
  auto z = trace(plan("A D 1 10 1 0 1 4 0 0 0 0 0 0\nA A 10 0 0\n"), "cycle\n");
  EXPECT_TRACE(z, "cycle 1\naction 0 0 0 -> S\nresult S");
}

TEST(Action_CheckForComplete, SetOnlyAfterInProgress) {
  auto t = trace(kOne, R"(
    action 1 P
    cycle 2
    action 1 S
    cycle 2
    action 1 P
    cycle
    action 1 F
    cycle 2
    action 1 P
    cycle
    action 1 E
    cycle 2
  )");
  EXPECT_TRACE(only(t, {"action"}), R"(
    action 1 0 0 -> P
    action 1 0 1 -> P
    action 1 0 1 -> S
    action 1 0 0 -> S
    action 1 0 0 -> P
    action 1 0 1 -> F
    action 1 0 0 -> F
    action 1 0 0 -> P
    action 1 0 1 -> E
    action 1 0 0 -> E
  )");
}

TEST(Action_CheckForComplete, StaysSetWhenTheDriveAbandonsIt) {
  // The drive stops after an IN_PROGRESS; two cycles later it calls the
  // action again, which gets CHECK 1.
  auto t = trace(kOne, R"(
    action 1 P
    cycle
    sense 1 1
    cycle
    sense 1 0
    action 1 S
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    result F
    cycle 3
    sense 1 0
    action 1 0 1 -> S
    result S
  )");
}

TEST(Action_CheckForComplete, StaysSetWhenTheCompetenceAbandonsIt) {
  // OR competence: CE 21 (sense 1 EQ 0) -> Action 10; CE 22 (TR) -> Action
  // 11. CE 21 returns IN_PROGRESS, is abandoned for CE 22, and when the
  // competence is entered again Action 10 is called with CHECK 1.
  const std::string p = plan(
      "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 1\n"
      "A E 21 20 10 1 0 1 0 0 0 0\n"
      "A E 22 20 11 1 0 8 4 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, R"(
    action 1 P
    cycle
    sense 1 1
    cycle
    sense 1 0
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    action 2 0 0 -> S
    result S
    cycle 3
    sense 1 0
    action 1 0 1 -> P
    result P
  )");
}

TEST(Action_CheckForComplete, OneFlagPerElementSharedByItsParents) {
  // Drives 1 and 2 both have Action 10 as child: one flag.
  const std::string shared = plan(
      "A D 1 10 2 0 1 0 1 0 0 0 0 0\n"
      "A D 2 10 1 0 2 4 0 0 0 0 0 0\n"
      "A A 10 1 0\n");
  const char* scenario = R"(
    action 1 P
    cycle
    sense 1 1
    action 1 S
    cycle
  )";
  EXPECT_TRACE(trace(shared, scenario), R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    action 1 0 1 -> S
    result S
  )");
  // Two elements with the same actionID have a flag each.
  const std::string separate = plan(
      "A D 1 11 2 0 1 0 1 0 0 0 0 0\n"
      "A D 2 10 1 0 2 4 0 0 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 1 0\n");
  EXPECT_TRACE(trace(separate, scenario), R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    action 1 0 0 -> S
    result S
  )");
}

TEST(Action_CheckForComplete, FlagsOfManyActionsAreIndependent) {
  // Ten actions: the flags of the 2nd and the 10th element must not be
  // confused (they sit at the same bit of different bytes).
  std::string body =
      "A D 1 19 2 0 1 0 0 0 0 0 0 0\n"
      "A D 2 11 1 0 2 4 0 0 0 0 0 0\n";
  for (int i = 0; i < 10; ++i) body += "A A " + std::to_string(10 + i) + " " + std::to_string(1 + i) + " 0\n";
  auto t = trace(plan(body), R"(
    action 10 P
    cycle
    sense 1 1
    cycle
    sense 1 0
    cycle
  )");
  EXPECT_TRACE(only(t, {"action"}), R"(
    action 10 0 0 -> P
    action 2 0 0 -> S
    action 10 0 1 -> P
  )");
}

TEST(Action_Result, PassedUpUnchanged) {
  auto t = trace(kOne, R"(
    action 1 F
    cycle
    action 1 E
    cycle
  )", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    event sense 1 0
    event executed 1
    event executed 10
    action 1 0 0 -> F
    event fail 10
    event fail 1
    result F
    cycle 2
    sense 1 0
    event sense 1 0
    event executed 1
    event executed 10
    action 1 0 0 -> E
    event error 10
    event error 1
    result E
  )");
}

TEST(Action_Counters, SuccessesOnlyOnSuccess) {
  Loaded<> l(kOne);
  l.run(R"(
    cycle
    action 1 P
    cycle
    action 1 F
    cycle
    action 1 E
    cycle
    action 1 S
    cycle
  )");
  EXPECT_EQ(l.counters(10).executions, 5u);
  EXPECT_EQ(l.counters(10).successes, 2u);
}
