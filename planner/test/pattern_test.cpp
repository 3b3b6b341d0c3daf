// SPEC §8: executing an Action Pattern (a reflex).
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Drive 1 (TR, senseID 99) -> AP 30 with the given APE (and other) lines;
// Actions 11..19 have actionIDs 1..9. APE lines read "A L id 30 child order".
std::string pattern(const std::string& apes, const std::string& driveReleaser = "99 4 0 0 0") {
  std::string s = "A D 1 30 1 0 " + driveReleaser + " 0 0 0\nA P 30\n" + apes;
  for (int k = 1; k <= 9; ++k) s += "A A " + std::to_string(10 + k) + " " + std::to_string(k) + " 0\n";
  return plan(s);
}

const std::string kThreeSteps = "A L 31 30 11 1\nA L 32 30 12 2\nA L 33 30 13 3\n";

}  // namespace

TEST(Pattern_Sequence, OneApePerCycleByOrder) {
  // Added out of order: the order field decides.
  const std::string p = pattern("A L 33 30 13 3\nA L 31 30 11 1\nA L 32 30 12 2\n");
  auto t = trace(p, "cycle 4\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> S
    result P
    cycle 3
    action 3 0 0 -> S
    result S
    cycle 4
    action 1 0 0 -> S
    result P
  )");
}

TEST(Pattern_Sequence, EventsOfAStepAndOfTheLastStep) {
  const std::string p = pattern("A L 31 30 11 1\nA L 32 30 12 2\n");
  auto t = trace(p, "cycle 2\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 30
    event executed 31
    event executed 11
    action 1 0 0 -> S
    event success 11
    event success 31
    event in-progress 30
    event in-progress 1
    result P
    cycle 2
    event sense 99 0
    event executed 1
    event executed 30
    event executed 32
    event executed 12
    action 2 0 0 -> S
    event success 12
    event success 32
    event success 30
    event success 1
    result S
  )");
}

TEST(Pattern_Sequence, EqualOrdersRunInPlanOrder) {
  const std::string p = pattern("A L 32 30 12 1\nA L 31 30 11 1\nA L 33 30 13 0\n");
  auto t = trace(p, "cycle 3\n");
  EXPECT_TRACE(only(t, {"action"}), R"(
    action 3 0 0 -> S
    action 2 0 0 -> S
    action 1 0 0 -> S
  )");
}

TEST(Pattern_Sequence, OrdersAreIdWide16Bit) {
  const std::string p = pattern("A L 33 30 13 256\nA L 31 30 11 1\nA L 32 30 12 255\n");
  auto t = trace<uint16_t>(p, "cycle 3\n");
  EXPECT_TRACE(only(t, {"action"}), R"(
    action 1 0 0 -> S
    action 2 0 0 -> S
    action 3 0 0 -> S
  )");
}

TEST(Pattern_Sequence, InProgressApeRepeats) {
  auto t = trace(pattern(kThreeSteps), R"(
    action 1 P
    cycle 2
    action 1 S
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> P
    result P
    cycle 2
    action 1 0 1 -> P
    result P
    cycle 3
    action 1 0 1 -> S
    result P
    cycle 4
    action 2 0 0 -> S
    result P
  )");
}

TEST(Pattern_Sequence, FailAbortsAndTheNextRunRestarts) {
  auto t = trace(pattern(kThreeSteps), R"(
    action 2 F
    cycle 3
  )", true);
  EXPECT_TRACE(only(t, {"action", "result", "event fail", "event success", "event in-progress"}), R"(
    action 1 0 0 -> S
    event success 11
    event success 31
    event in-progress 30
    event in-progress 1
    result P
    action 2 0 0 -> F
    event fail 12
    event fail 32
    event fail 30
    event fail 1
    result F
    action 1 0 0 -> S
    event success 11
    event success 31
    event in-progress 30
    event in-progress 1
    result P
  )");
}

TEST(Pattern_Sequence, ErrorAbortsAndTheNextRunRestarts) {
  auto t = trace(pattern(kThreeSteps), R"(
    action 2 E
    cycle 3
  )", true);
  EXPECT_TRACE(only(t, {"action", "result", "event error"}), R"(
    action 1 0 0 -> S
    result P
    action 2 0 0 -> E
    event error 12
    event error 32
    event error 30
    event error 1
    result E
    action 1 0 0 -> S
    result P
  )");
}

TEST(Pattern_Counters, SuccessCountedOnlyWhenTheLastApeSucceeds) {
  Loaded<> l(pattern(kThreeSteps));
  l.run("cycle 3\n");
  EXPECT_EQ(l.counters(30).executions, 3u);
  EXPECT_EQ(l.counters(30).successes, 1u);
  for (uint16_t ape : {31, 32, 33}) {
    EXPECT_EQ(l.counters(ape).executions, 1u);
    EXPECT_EQ(l.counters(ape).successes, 1u);
  }
}

TEST(Pattern_Data, StepDataPassesUpAsInProgressAndLastAsItIs) {
  Loaded<> l(pattern("A L 31 30 11 1\nA L 32 30 12 2\n"));
  ScriptWorld w;
  w.results[1] = withData(SUCCESS, 7);
  w.results[2] = withData(SUCCESS, 9);
  l.core().setEnv(w.env());
  EXPECT_EQ(l.core().runPlan(), withData(IN_PROGRESS, 7));
  EXPECT_EQ(l.core().runPlan(), withData(SUCCESS, 9));
  w.results[1] = withData(FAIL, 5);
  EXPECT_EQ(l.core().runPlan(), withData(FAIL, 5));
  w.results[1] = withData(IN_PROGRESS, 3);
  EXPECT_EQ(l.core().runPlan(), withData(IN_PROGRESS, 3));
}

TEST(Pattern_Quirk, MaxOrderApeNeverFoundFirst8Bit) {
  // The only APE has order 255: none is found, the pattern errs without
  // executing an APE.
  auto t = trace(pattern("A L 31 30 11 255\n"), "cycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 30
    event error 30
    event error 1
    result E
  )");
}

TEST(Pattern_Quirk, MaxOrderApeNeverFoundFirst16Bit) {
  auto t = trace<uint16_t>(pattern("A L 31 30 11 65535\n"), "cycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 30
    event error 30
    event error 1
    result E
  )");
  // 255 is an ordinary order in the 16-bit build.
  auto ok = trace<uint16_t>(pattern("A L 31 30 11 255\n"), "cycle\n");
  EXPECT_TRACE(ok, "cycle 1\naction 1 0 0 -> S\nresult S");
}

TEST(Pattern_Quirk, MaxOrderApeNeverFoundNext) {
  // After the order-1 APE succeeds the order-MAX ones are never found: the
  // pattern succeeds after one step.
  const std::string p8 = pattern("A L 31 30 11 1\nA L 32 30 12 255\nA L 33 30 13 255\n");
  const char* oneStep = R"(
    cycle 1
    action 1 0 0 -> S
    result S
    cycle 2
    action 1 0 0 -> S
    result S
  )";
  EXPECT_TRACE(trace(p8, "cycle 2\n"), oneStep);
  const std::string p16 = pattern("A L 31 30 11 1\nA L 32 30 12 65535\n");
  EXPECT_TRACE(trace<uint16_t>(p16, "cycle 2\n"), oneStep);
  EXPECT_TRACE(trace<uint16_t>(p8, "cycle 3\n"), R"(
    cycle 1
    action 1 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> S
    result P
    cycle 3
    action 3 0 0 -> S
    result S
  )");
}

TEST(Pattern_Reflex, DriveReleaserStillCheckedEveryCycle) {
  // The drive (sense 1 EQ 0) stops mid-pattern; the pattern keeps its place.
  const std::string p = pattern(kThreeSteps, "1 0 0 0 0");
  auto t = trace(p, R"(
    cycle
    sense 1 1
    cycle
    sense 1 0
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> S
    result P
    cycle 2
    sense 1 1
    result F
    cycle 3
    sense 1 0
    action 2 0 0 -> S
    result P
    cycle 4
    sense 1 0
    action 3 0 0 -> S
    result S
  )");
}

TEST(Pattern_Reflex, CeAboveARunningPatternIsNotRechecked) {
  // Drive 1 (TR) -> C 20 -> CE 21 (sense 2 EQ 0) -> AP 30: the CE's sense is
  // read when the pattern starts, not while it runs, and again when it is
  // entered afresh.
  const std::string p = plan(
      "A D 1 20 1 0 99 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 30 1 0 2 0 0 0 0\n"
      "A P 30\n"
      "A L 31 30 11 1\n"
      "A L 32 30 12 2\n"
      "A L 33 30 13 3\n"
      "A A 11 1 0\n"
      "A A 12 2 0\n"
      "A A 13 3 0\n");
  auto t = trace(p, R"(
    cycle
    sense 2 1
    cycle 2
    cycle
  )", true);
  EXPECT_TRACE(only(t, {"cycle", "sense", "event sense", "action", "result"}), R"(
    cycle 1
    event sense 99 0
    sense 2 0
    event sense 2 0
    action 1 0 0 -> S
    result P
    cycle 2
    event sense 99 0
    action 2 0 0 -> S
    result P
    cycle 3
    event sense 99 0
    action 3 0 0 -> S
    result S
    cycle 4
    event sense 99 0
    sense 2 1
    event sense 2 1
    result F
  )");
}

TEST(Pattern_Nested, InnerPatternRunsToItsEndBeforeTheOuterAdvances) {
  // AP 30: APE 31 -> AP 40 (two steps), APE 32 -> Action 13.
  const std::string p = pattern(
      "A L 31 30 40 1\n"
      "A L 32 30 13 2\n"
      "A P 40\n"
      "A L 41 40 11 1\n"
      "A L 42 40 12 2\n");
  auto t = trace(p, "cycle 4\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> S
    result P
    cycle 3
    action 3 0 0 -> S
    result S
    cycle 4
    action 1 0 0 -> S
    result P
  )");
}
