// SPEC §9: processTimers — interval counters and Dynamic Drive
// Reprioritisation (ramping and urgency).
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Drive 1 with the given "priority interval senseID comparator senseValue
// hysteresis flex rampIncrement urgencyMultiplier rampInterval" -> Action 10.
std::string drive(const std::string& fields) { return plan("A D 1 10 " + fields + "\nA A 10 1 0\n"); }

}  // namespace

TEST(Timers_Interval, CountsDownAndStopsAtZero) {
  Loaded<> l(drive("1 10 1 4 0 0 0 0 0 0"));
  l.run("cycle\n");
  EXPECT_EQ(l.drive(1).intervalCounter, 10u);
  l.run("timers 3\n");
  EXPECT_EQ(l.drive(1).intervalCounter, 7u);
  l.run("timers 100\n");
  EXPECT_EQ(l.drive(1).intervalCounter, 0u);
  l.run("timers 5\n");
  EXPECT_EQ(l.drive(1).intervalCounter, 0u);
}

TEST(Timers_Interval, CounterIsUnsigned16Bit) {
  Loaded<> l(drive("1 65535 1 4 0 0 0 0 0 0"));
  EXPECT_TRACE(l.run("cycle\ntimers 65534\ncycle\n"), R"(
    cycle 1
    action 1 0 0 -> S
    result S
    cycle 2
    result F
  )");
  EXPECT_EQ(l.drive(1).intervalCounter, 1u);
  EXPECT_TRACE(l.run("timers 1\ncycle\n"), "cycle 1\naction 1 0 0 -> S\nresult S");
}

TEST(Timers_Ramp, FirstCallRampsAtOnceEvenWithZeroTime) {
  Loaded<> l(drive("5 0 1 4 0 0 0 3 0 10"));
  EXPECT_EQ(l.runtimePriority(1), 5u);
  l.run("timers 0\n");
  EXPECT_EQ(l.runtimePriority(1), 8u);
  EXPECT_EQ(l.drive(1).rampCounter, 10u);
  l.run("timers 0\n");
  EXPECT_EQ(l.runtimePriority(1), 8u);
  l.run("timers 9\n");
  EXPECT_EQ(l.runtimePriority(1), 8u);
  EXPECT_EQ(l.drive(1).rampCounter, 1u);
  l.run("timers 1\n");
  EXPECT_EQ(l.runtimePriority(1), 11u);
  EXPECT_EQ(l.drive(1).rampCounter, 10u);
}

TEST(Timers_Ramp, AtMostOneRampPerCall) {
  Loaded<> l(drive("5 0 1 4 0 0 0 3 0 10"));
  l.run("timers 1000\n");
  EXPECT_EQ(l.runtimePriority(1), 8u);
  l.run("timers 1000\n");
  EXPECT_EQ(l.runtimePriority(1), 11u);
  l.run("timers 65535\n");
  EXPECT_EQ(l.runtimePriority(1), 14u);
}

TEST(Timers_Ramp, NoRampWithoutRampInterval) {
  Loaded<> l(drive("5 0 1 4 0 0 0 3 16 0"));
  l.run("action 1 P\ncycle\ntimers 0\ntimers 100\n");
  EXPECT_EQ(l.runtimePriority(1), 5u);
  EXPECT_EQ(l.drive(1).rampCounter, 0u);
}

TEST(Timers_Ramp, RampCounterIsIdWide) {
  Loaded<> l8(drive("5 0 1 4 0 0 0 1 0 255"));
  l8.run("timers 0\ntimers 254\n");
  EXPECT_EQ(l8.runtimePriority(1), 6u);
  EXPECT_EQ(l8.drive(1).rampCounter, 1u);
  l8.run("timers 1\n");
  EXPECT_EQ(l8.runtimePriority(1), 7u);
  Loaded<uint16_t> l16(drive("5 0 1 4 0 0 0 1 0 1000"));
  l16.run("timers 0\ntimers 999\n");
  EXPECT_EQ(l16.runtimePriority(1), 6u);
  l16.run("timers 1\n");
  EXPECT_EQ(l16.runtimePriority(1), 7u);
}

TEST(Timers_Ramp, SaturatesAtMax) {
  Loaded<> l8(drive("250 0 1 4 0 0 0 10 0 1"));
  l8.run("timers 0\n");
  EXPECT_EQ(l8.runtimePriority(1), 255u);
  l8.run("timers 1\n");
  EXPECT_EQ(l8.runtimePriority(1), 255u);
  Loaded<uint16_t> l16(drive("65530 0 1 4 0 0 0 10 0 1"));
  l16.run("timers 0\n");
  EXPECT_EQ(l16.runtimePriority(1), 65535u);
  // 250 + 10 is not capped in the 16-bit build.
  Loaded<uint16_t> m16(drive("250 0 1 4 0 0 0 10 0 1"));
  m16.run("timers 0\n");
  EXPECT_EQ(m16.runtimePriority(1), 260u);
}

TEST(Timers_Ramp, RampChangesWhichDriveRuns) {
  // Drive 2 ramps above drive 1, runs, succeeds and falls back to 3.
  const std::string p = plan(
      "A D 1 10 5 0 1 4 0 0 0 0 0 0\n"
      "A D 2 11 3 0 2 4 0 0 0 3 0 10\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  EXPECT_TRACE(trace(p, "cycle\ntimers 0\ncycle 2\n"), R"(
    cycle 1
    action 1 0 0 -> S
    result S
    cycle 2
    action 2 0 0 -> S
    result S
    cycle 3
    action 1 0 0 -> S
    result S
  )");
}

TEST(Timers_Ramp, ZeroPriorityDriveRunsOnceRamped) {
  // The §4 quirk is about the runtime priority: ramped above 0 the drive
  // runs; its SUCCESS resets it to 0.
  Loaded<> l(drive("0 0 1 4 0 0 0 1 0 5"));
  EXPECT_TRACE(l.run("cycle\ntimers 0\ncycle 2\n"), R"(
    cycle 1
    result F
    cycle 2
    action 1 0 0 -> S
    result S
    cycle 3
    result F
  )");
  EXPECT_EQ(l.runtimePriority(1), 0u);
}

TEST(Timers_Ramp, EveryDriveIsProcessed) {
  const std::string p = plan(
      "A D 1 10 5 0 1 4 0 0 0 1 0 4\n"
      "A D 2 10 7 3 1 4 0 0 0 2 0 6\n"
      "A D 3 10 9 0 1 4 0 0 0 3 0 0\n"
      "A A 10 1 0\n");
  Loaded<> l(p);
  l.run("cycle\ntimers 0\n");  // drive 3 runs first (priority 9)
  EXPECT_EQ(l.runtimePriority(1), 6u);
  EXPECT_EQ(l.runtimePriority(2), 9u);
  EXPECT_EQ(l.runtimePriority(3), 9u);
  EXPECT_EQ(l.drive(1).rampCounter, 4u);
  EXPECT_EQ(l.drive(2).rampCounter, 6u);
}

TEST(Timers_Urgency, AppliedOnlyWhenTheDriveReleaserIsLatched) {
  // Priority 10, increment 2, urgency 16/32 = half, ramp every 5.
  Loaded<> l(drive("10 0 1 2 0 0 0 2 16 5"));
  l.run("timers 0\n");  // not latched: 10 + 2
  EXPECT_EQ(l.runtimePriority(1), 12u);
  l.run("sense 1 1\naction 1 P\ncycle\n");
  ASSERT_TRUE(l.driveLatched(1));
  l.run("timers 5\n");  // latched: 14 + 14 * 16 / 32
  EXPECT_EQ(l.runtimePriority(1), 21u);
}

TEST(Timers_Urgency, IntegerDivisionTruncates) {
  // 11 + 2 = 13; 13 * 5 / 32 = 2; 15.
  Loaded<> l(drive("11 0 1 4 0 0 0 2 5 5"));
  l.run("action 1 P\ncycle\ntimers 0\n");
  EXPECT_EQ(l.runtimePriority(1), 15u);
}

TEST(Timers_Urgency, ZeroMultiplierAddsOnlyTheIncrement) {
  Loaded<> l(drive("11 0 1 4 0 0 0 2 0 5"));
  l.run("action 1 P\ncycle\ntimers 0\n");
  ASSERT_TRUE(l.driveLatched(1));
  EXPECT_EQ(l.runtimePriority(1), 13u);
}

TEST(Timers_Urgency, ComputedIn32BitsAndCappedAtMax) {
  // 8-bit: 200 + 200 * 2 / 32 = 212 (not 200 + (400 mod 256) / 32).
  Loaded<> a(drive("200 0 1 4 0 0 0 0 2 5"));
  a.run("action 1 P\ncycle\ntimers 0\n");
  EXPECT_EQ(a.runtimePriority(1), 212u);
  // 8-bit: 200 * 255 / 32 = 1593: capped at 255.
  Loaded<> b(drive("200 0 1 4 0 0 0 0 255 5"));
  b.run("action 1 P\ncycle\ntimers 0\n");
  EXPECT_EQ(b.runtimePriority(1), 255u);
  // 16-bit: 1000 + 1000 * 100 / 32 = 4125 (the product exceeds 16 bits).
  Loaded<uint16_t> c(drive("1000 0 1 4 0 0 0 0 100 5"));
  c.run("action 1 P\ncycle\ntimers 0\n");
  EXPECT_EQ(c.runtimePriority(1), 4125u);
  // 16-bit: 60000 * 65535 fits 32 unsigned bits; capped at 65535.
  Loaded<uint16_t> d(drive("60000 0 1 4 0 0 0 0 65535 5"));
  d.run("action 1 P\ncycle\ntimers 0\n");
  EXPECT_EQ(d.runtimePriority(1), 65535u);
}

TEST(Timers_Urgency, InterruptedDriveKeepsItsLatch) {
  // Drive 2 runs and latches (TR), drive 1 interrupts it; the urgency still
  // applies to drive 2: 4 + 1 = 5, 5 + 5 * 32 / 32 = 10.
  const std::string p = plan(
      "A D 1 11 20 0 1 0 1 0 0 0 0 0\n"
      "A D 2 10 4 0 2 4 0 0 0 1 32 5\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  Loaded<> l(p);
  l.run("action 1 P\ncycle\nsense 1 1\ncycle\n");
  ASSERT_EQ(l.driveStatus(2), DriveStatus::Interrupted);
  l.run("timers 0\n");
  EXPECT_EQ(l.runtimePriority(2), 10u);
}

TEST(Timers_Urgency, NotAppliedAfterTheDriveStopped) {
  // The drive ran (latched) and finished with FAIL: NOT_RUNNING, unlatched.
  Loaded<> l(drive("10 0 1 4 0 0 0 2 16 5"));
  l.run("action 1 F\ncycle\ntimers 0\n");
  EXPECT_EQ(l.runtimePriority(1), 12u);
}
