// SPEC §4: one plan cycle — drive selection, the frequency gate, running a
// drive and what its result does to its status, latch and priority.
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Three drives, each released when its sense (1, 2, 3) is 0; priorities
// 1, 3, 2; each runs its own action (actionIDs 1, 2, 3).
const std::string kThreeDrives = plan(
    "A D 1 10 1 0 1 0 0 0 0 0 0 0\n"
    "A D 2 11 3 0 2 0 0 0 0 0 0 0\n"
    "A D 3 12 2 0 3 0 0 0 0 0 0 0\n"
    "A A 10 1 0\n"
    "A A 11 2 0\n"
    "A A 12 3 0\n");

// Drive 1: priority 2, released by sense 1 EQ 1, runs actionID 2.
// Drive 2: priority 1, interval 3, TR releaser (senseID 2), runs actionID 1.
const std::string kInterrupter = plan(
    "A D 1 11 2 0 1 0 1 0 0 0 0 0\n"
    "A D 2 10 1 3 2 4 0 0 0 0 0 0\n"
    "A A 10 1 0\n"
    "A A 11 2 0\n");

// Drive 1, interval 3, released by sense 1 EQ 0, runs actionID 1.
const std::string kGated = plan(
    "A D 1 10 1 3 1 0 0 0 0 0 0 0\n"
    "A A 10 1 0\n");

}  // namespace

TEST(Drive_Selection, HighestRuntimePriorityFirstThenNextWhenNotReleased) {
  auto t = trace(kThreeDrives, R"(
    cycle
    sense 2 1
    cycle
    sense 3 1
    cycle
    sense 1 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 2 0
    action 2 0 0 -> S
    result S
    cycle 2
    sense 2 1
    sense 3 0
    action 3 0 0 -> S
    result S
    cycle 3
    sense 2 1
    sense 3 1
    sense 1 0
    action 1 0 0 -> S
    result S
    cycle 4
    sense 2 1
    sense 3 1
    sense 1 1
    result F
  )");
}

TEST(Drive_Selection, TieGoesToFirstInPlanOrder) {
  // Equal priorities: plan order, not ID order.
  const std::string p = plan(
      "A D 5 10 2 0 5 0 0 0 0 0 0 0\n"
      "A D 3 11 2 0 3 0 0 0 0 0 0 0\n"
      "A D 4 12 2 0 4 0 0 0 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n"
      "A A 12 3 0\n");
  auto t = trace(p, R"(
    cycle
    sense 5 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 5 0
    action 1 0 0 -> S
    result S
    cycle 2
    sense 5 1
    sense 3 0
    action 2 0 0 -> S
    result S
  )");
}

TEST(Drive_Selection, RuntimePriorityDecidesNotPlanPriority) {
  Loaded<> l(plan(
      "A D 1 10 1 0 1 4 0 0 0 0 0 0\n"
      "A D 2 11 2 0 2 4 0 0 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n"));
  EXPECT_TRACE(l.run("cycle\n"), "cycle 1\naction 2 0 0 -> S\nresult S");
  l.setRuntimePriority(1, 5);
  EXPECT_TRACE(l.run("cycle\n"), "cycle 1\naction 1 0 0 -> S\nresult S");
  l.setRuntimePriority(1, 2);  // tie with drive 2: plan order
  EXPECT_TRACE(l.run("cycle\n"), "cycle 1\naction 1 0 0 -> S\nresult S");
  l.setRuntimePriority(1, 1);
  EXPECT_TRACE(l.run("cycle\n"), "cycle 1\naction 2 0 0 -> S\nresult S");
}

TEST(Drive_Selection, NoDriveReleasedReturnsFail) {
  auto t = trace(plan(
      "A D 1 10 1 0 1 0 1 0 0 0 0 0\n"
      "A D 2 10 2 0 2 5 0 0 0 0 0 0\n"
      "A A 10 1 0\n"), "cycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 2 0
    sense 1 0
    event sense 1 0
    result F
  )");
}

TEST(Drive_Selection, AtMostOneDriveRunsPerCycle) {
  // Drive 1 runs and fails; drive 2 (released too) is not tried: the cycle
  // returns drive 1's result.
  auto t = trace(plan(
      "A D 1 10 2 0 1 4 0 0 0 0 0 0\n"
      "A D 2 11 1 0 2 4 0 0 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n"), "action 1 F\ncycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 1 0
    event executed 1
    event executed 10
    action 1 0 0 -> F
    event fail 10
    event fail 1
    result F
  )");
}

TEST(Drive_Selection, MaxPriorityDriveRuns) {
  auto t8 = trace(plan("A D 1 10 255 0 1 4 0 0 0 0 0 0\nA A 10 1 0\n"), "cycle\n");
  EXPECT_TRACE(t8, "cycle 1\naction 1 0 0 -> S\nresult S");
  auto t16 = trace<uint16_t>(plan("A D 1 10 65535 0 1 4 0 0 0 0 0 0\nA A 10 1 0\n"), "cycle\n");
  EXPECT_TRACE(t16, "cycle 1\naction 1 0 0 -> S\nresult S");
}

TEST(Drive_Selection, PrioritiesAreIdWide16Bit) {
  // 256 > 255 > 1 in the 16-bit build (not 0, 255, 1).
  const std::string p = plan(
      "A D 1 10 1 0 1 0 0 0 0 0 0 0\n"
      "A D 2 11 255 0 2 0 0 0 0 0 0 0\n"
      "A D 3 12 256 0 3 0 0 0 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n"
      "A A 12 3 0\n");
  EXPECT_TRACE(trace<uint16_t>(p, "sense 3 1\ncycle\n"), R"(
    cycle 1
    sense 3 1
    sense 2 0
    action 2 0 0 -> S
    result S
  )");
}

TEST(Drive_Quirk, PriorityZeroNeverRuns) {
  // Released (sense 1 EQ 0 holds) but priority 0: never taken, its sense is
  // never even read. The same in the 16-bit build.
  const std::string p = plan(
      "A D 1 10 0 0 1 0 0 0 0 0 0 0\n"
      "A A 10 1 0\n");
  const char* expected = R"(
    cycle 1
    result F
    cycle 2
    result F
  )";
  EXPECT_TRACE(trace(p, "cycle 2\n", true), expected);
  EXPECT_TRACE(trace<uint16_t>(p, "cycle 2\n", true), expected);
}

TEST(Drive_Quirk, RuntimePriorityZeroNeverRuns) {
  // The rule is on the runtime priority: a priority-5 drive set to runtime
  // priority 0 stops running; a lower drive runs instead.
  Loaded<> l(plan(
      "A D 1 10 5 0 1 4 0 0 0 0 0 0\n"
      "A D 2 11 1 0 2 4 0 0 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n"));
  l.setRuntimePriority(1, 0);
  EXPECT_TRACE(l.run("cycle\n", true), R"(
    cycle 1
    event sense 2 0
    event executed 2
    event executed 11
    action 2 0 0 -> S
    event success 11
    event success 2
    result S
  )");
}

TEST(Drive_Run, CycleReturnsTheDrivesResult) {
  auto t = trace(plan("A D 1 10 1 0 1 4 0 0 0 0 0 0\nA A 10 1 0\n"), R"(
    cycle
    action 1 F
    cycle
    action 1 P
    cycle
    action 1 E
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> S
    result S
    cycle 2
    action 1 0 0 -> F
    result F
    cycle 3
    action 1 0 0 -> P
    result P
    cycle 4
    action 1 0 1 -> E
    result E
  )");
}

TEST(Drive_FrequencyGate, NotRunningDriveRunsOncePerInterval) {
  Loaded<> l(kGated);
  auto t = l.run(R"(
    cycle
    cycle
    timers 2
    cycle
    timers 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> S
    result S
    cycle 2
    result F
    cycle 3
    result F
    cycle 4
    sense 1 0
    action 1 0 0 -> S
    result S
  )");
  EXPECT_EQ(l.drive(1).intervalCounter, 3u);
}

TEST(Drive_Quirk, IntervalRestartsEvenWhenReleaserFails) {
  // Cycle 1 passes the gate (counter := 3) and then fails the releaser; in
  // cycle 2 the releaser would pass, but the gate fails and it is not read.
  Loaded<> l(kGated);
  auto t1 = l.run("sense 1 1\ncycle\n");
  EXPECT_TRACE(t1, "cycle 1\nsense 1 1\nresult F");
  EXPECT_EQ(l.drive(1).intervalCounter, 3u);
  auto t2 = l.run(R"(
    cycle
    timers 3
    cycle
  )");
  EXPECT_TRACE(t2, R"(
    cycle 1
    result F
    cycle 2
    sense 1 0
    action 1 0 0 -> S
    result S
  )");
}

TEST(Drive_FrequencyGate, RunningDriveBypassesGate) {
  auto t = trace(kGated, R"(
    action 1 P
    cycle 2
    action 1 S
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 0
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 0
    action 1 0 1 -> S
    result S
    cycle 4
    result F
  )");
}

TEST(Drive_FrequencyGate, InterruptedDriveIsGatedAndStopsWhenGateFails) {
  Loaded<> l(kInterrupter);
  auto t = l.run(R"(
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
    result F
  )");
  EXPECT_EQ(l.driveStatus(2), DriveStatus::NotRunning);
  EXPECT_FALSE(l.driveLatched(2));
  auto t2 = l.run("action 1 P\ntimers 3\ncycle\n");
  EXPECT_TRACE(t2, R"(
    cycle 1
    sense 1 0
    action 1 0 1 -> P
    result P
  )");
}

TEST(Drive_Run, OtherRunningDriveBecomesInterrupted) {
  Loaded<> l(kInterrupter);
  l.run("action 1 P\ncycle\n");
  EXPECT_EQ(l.driveStatus(2), DriveStatus::Running);
  EXPECT_EQ(l.driveStatus(1), DriveStatus::NotRunning);
  l.run("sense 1 1\naction 2 P\ncycle\n");
  EXPECT_EQ(l.driveStatus(1), DriveStatus::Running);
  EXPECT_EQ(l.driveStatus(2), DriveStatus::Interrupted);
  EXPECT_TRUE(l.driveLatched(2));  // an interrupted drive keeps its latch
  l.run("sense 1 1\naction 2 S\ncycle\n");
  EXPECT_EQ(l.driveStatus(1), DriveStatus::NotRunning);
  EXPECT_EQ(l.driveStatus(2), DriveStatus::Interrupted);
}

TEST(Drive_Run, InProgressMakesRunningOtherResultsStopAndUnlatch) {
  // GT 10, hysteresis 3: latched while it runs.
  Loaded<> l(plan("A D 1 10 1 0 1 2 10 3 0 0 0 0\nA A 10 1 0\n"));
  l.run("sense 1 11\naction 1 P\ncycle\n");
  EXPECT_EQ(l.driveStatus(1), DriveStatus::Running);
  EXPECT_TRUE(l.driveLatched(1));
  for (const char* r : {"S", "F", "E"}) {
    SCOPED_TRACE(r);
    l.run("sense 1 11\naction 1 P\ncycle\n");
    EXPECT_EQ(l.driveStatus(1), DriveStatus::Running);
    EXPECT_TRUE(l.driveLatched(1));
    l.run(std::string("sense 1 11\naction 1 ") + r + "\ncycle\n");
    EXPECT_EQ(l.driveStatus(1), DriveStatus::NotRunning);
    EXPECT_FALSE(l.driveLatched(1));
  }
}

TEST(Drive_Run, NotReleasedDriveBecomesNotRunningAndUnlatched) {
  // Step 6: a RUNNING drive whose releaser fails stops; next time the
  // frequency gate applies again (interval 3, counter still 3).
  Loaded<> l(kGated);
  auto t = l.run(R"(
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
    result F
    cycle 3
    result F
  )");
  EXPECT_EQ(l.driveStatus(1), DriveStatus::NotRunning);
  EXPECT_FALSE(l.driveLatched(1));
}

TEST(Drive_Run, SuccessResetsRampedRuntimePriority) {
  // Priority 5, rampIncrement 10, rampInterval 100: the first processTimers
  // ramps to 15. FAIL and IN_PROGRESS keep it; SUCCESS resets it to 5.
  Loaded<> l(plan("A D 1 10 5 0 1 4 0 0 0 10 0 100\nA A 10 1 0\n"));
  l.run("timers 0\n");
  EXPECT_EQ(l.runtimePriority(1), 15u);
  l.run("action 1 F\ncycle\n");
  EXPECT_EQ(l.runtimePriority(1), 15u);
  l.run("action 1 E\ncycle\n");
  EXPECT_EQ(l.runtimePriority(1), 15u);
  l.run("action 1 P\ncycle\n");
  EXPECT_EQ(l.runtimePriority(1), 15u);
  l.run("action 1 S\ncycle\n");
  EXPECT_EQ(l.runtimePriority(1), 5u);
}

TEST(Drive_Run, SuccessWithoutRampKeepsRuntimePriority) {
  Loaded<> l(plan("A D 1 10 5 0 1 4 0 0 0 10 0 0\nA A 10 1 0\n"));
  l.setRuntimePriority(1, 9);
  l.run("cycle\n");
  EXPECT_EQ(l.runtimePriority(1), 9u);
}

TEST(Drive_Run, SuccessResetsToTheHostSetPriority) {
  // SPEC §11: setting priority leaves runtimePriority alone until step 5.
  Loaded<> l(plan("A D 1 10 5 0 1 4 0 0 0 1 0 50\nA A 10 1 0\n"));
  l.run("timers 0\n");
  EXPECT_EQ(l.runtimePriority(1), 6u);
  l.setPriority(1, 20);
  EXPECT_EQ(l.runtimePriority(1), 6u);
  l.run("action 1 S\ncycle\n");
  EXPECT_EQ(l.runtimePriority(1), 20u);
}

TEST(Drive_Resume, SubtreeStateKeptWhenDriveInterrupted) {
  const std::string p = plan(
      "A D 1 11 2 0 1 0 1 0 0 0 0 0\n"
      "A D 2 30 1 0 0 4 0 0 0 0 0 0\n"
      "A P 30\n"
      "A L 31 30 12 1\n"
      "A L 32 30 13 2\n"
      "A L 33 30 14 3\n"
      "A A 11 9 0\n"
      "A A 12 1 0\n"
      "A A 13 2 0\n"
      "A A 14 3 0\n");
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
    action 9 0 0 -> S
    result S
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

TEST(Drive_Resume, SubtreeStateKeptWhenDriveStopsOnItsReleaser) {
  // Drive 1 -> Competence 20: CE 23 (priority 3, sense 7 EQ 1), CE 21
  // (priority 2, sense 5 EQ 1) and CE 22 (priority 1, TR). Entry runs CE 22,
  // then current = CE 21. The drive stops (sense 1), and when it runs again
  // the competence resumes at CE 21: CE 23 (sense 7) is not looked at.
  const std::string p = plan(
      "A D 1 20 1 0 1 0 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 23 20 11 3 0 7 0 1 0 0\n"
      "A E 21 20 11 2 0 5 0 1 0 0\n"
      "A E 22 20 10 1 0 6 4 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, R"(
    cycle
    sense 1 1
    cycle
    sense 1 0
    sense 5 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    sense 7 0
    sense 5 0
    action 1 0 0 -> S
    result P
    cycle 2
    sense 1 1
    result F
    cycle 3
    sense 1 0
    sense 5 1
    action 2 0 0 -> S
    result P
  )");
}
