// SPEC §3: releasers, comparators and latching (Flexible Sense Hysteresis).
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// One Drive (ID 1, priority 1, interval 0) whose releaser is
// "senseID comparator senseValue hysteresis flexHysteresis"; its child is
// Action 10 (actionID 1, value 0).
std::string driveWith(const std::string& releaser) {
  return plan("A D 1 10 1 0 " + releaser + " 0 0 0\nA A 10 1 0\n");
}

// Drive 1 (TR) -> Competence 20 (AND) -> CE 21 with the given releaser ->
// Action 10 (actionID 1).
std::string ceWith(const std::string& releaser) {
  return plan(
      "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 0 " + releaser + "\n"
      "A A 10 1 0\n");
}

}  // namespace

TEST(Releaser_Eq, ReleasedOnlyWhenEqualAndIgnoresHysteresis) {
  // Hysteresis 3 would widen a GT/LT threshold; EQ ignores it even latched.
  auto t = trace(driveWith("1 0 5 3 3"), R"(
    action 1 P
    sense 1 5
    cycle
    sense 1 6
    cycle
    sense 1 4
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 5
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 6
    result F
    cycle 3
    sense 1 4
    result F
  )");
}

TEST(Releaser_Ne, ReleasedOnlyWhenDifferentAndIgnoresHysteresis) {
  auto t = trace(driveWith("1 1 5 3 3"), R"(
    action 1 P
    sense 1 4
    cycle
    sense 1 5
    cycle
    sense 1 6
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 4
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 5
    result F
    cycle 3
    sense 1 6
    action 1 0 1 -> P
    result P
  )");
}

TEST(Releaser_Gt, ReleasedOnlyWhenStrictlyGreater) {
  auto t = trace(driveWith("1 2 10 0 0"), R"(
    sense 1 10
    cycle
    sense 1 11
    cycle
    sense 1 -5
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 10
    result F
    cycle 2
    sense 1 11
    action 1 0 0 -> S
    result S
    cycle 3
    sense 1 -5
    result F
  )");
}

TEST(Releaser_Lt, ReleasedOnlyWhenStrictlyLess) {
  auto t = trace(driveWith("1 3 10 0 0"), R"(
    sense 1 10
    cycle
    sense 1 9
    cycle
    sense 1 20
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 10
    result F
    cycle 2
    sense 1 9
    action 1 0 0 -> S
    result S
    cycle 3
    sense 1 20
    result F
  )");
}

TEST(Releaser_Latching, GtThresholdLoweredByHysteresisWhileLatched) {
  // GT 10, hysteresis 3: once released (latched) the threshold is 7.
  auto t = trace(driveWith("1 2 10 3 0"), R"(
    action 1 P
    sense 1 11
    cycle
    sense 1 8
    cycle
    sense 1 7
    cycle
    sense 1 8
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 11
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 8
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 7
    result F
    cycle 4
    sense 1 8
    result F
  )");
}

TEST(Releaser_Latching, LtThresholdRaisedByHysteresisWhileLatched) {
  auto t = trace(driveWith("1 3 10 3 0"), R"(
    action 1 P
    sense 1 9
    cycle
    sense 1 12
    cycle
    sense 1 13
    cycle
    sense 1 12
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 9
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 12
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 13
    result F
    cycle 4
    sense 1 12
    result F
  )");
}

TEST(Releaser_Latching, CeLatchUsesHysteresisWhileDriveRunning) {
  // The CE's releaser GT 10 hyst 3 latches in cycle 1; the Drive is RUNNING
  // in cycle 2, so 9 > 7 still releases.
  auto t = trace(ceWith("1 2 10 3 0"), R"(
    action 1 P
    sense 1 11
    cycle
    sense 1 9
    cycle
    sense 1 7
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 11
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 9
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 7
    result F
  )");
}

TEST(Releaser_Latching, NotRunningDriveClearsCeLatchBeforeReading) {
  // Step 3: the CE latched in cycle 1, then its Drive stopped (NOT_RUNNING).
  // When the Drive runs again the CE is resumed, but its latch is cleared
  // first, so 9 is compared with 10, not with 10 - 3.
  const std::string p = plan(
      "A D 1 20 1 0 2 0 1 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 0 1 2 10 3 0\n"
      "A A 10 1 0\n");
  auto t = trace(p, R"(
    action 1 P
    sense 2 1
    sense 1 11
    cycle
    sense 2 0
    cycle
    sense 2 1
    sense 1 9
    cycle
  )", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 2 1
    event sense 2 1
    event executed 1
    event executed 20
    sense 1 11
    event sense 1 11
    event executed 21
    event executed 10
    action 1 0 0 -> P
    event in-progress 10
    event in-progress 21
    event in-progress 20
    event in-progress 1
    result P
    cycle 2
    sense 2 0
    event sense 2 0
    result F
    cycle 3
    sense 2 1
    event sense 2 1
    event executed 1
    event executed 20
    sense 1 9
    event sense 1 9
    event fail 20
    event fail 1
    result F
  )");
}

TEST(Releaser_Latching, FlexHysteresisUsedWhenDriveInterrupted) {
  // Drive 2 (GT 10, hysteresis 3, flex 7) runs and latches, Drive 1
  // interrupts it, then Drive 2 is checked while INTERRUPTED: threshold 10-7.
  const std::string p = plan(
      "A D 1 11 2 0 1 0 1 0 0 0 0 0\n"
      "A D 2 10 1 0 2 2 10 3 7 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, R"(
    action 1 P
    sense 2 11
    cycle
    sense 1 1
    cycle
    sense 1 0
    sense 2 5
    cycle
    sense 2 5
    cycle
  )");
  // Cycle 4: Drive 2 is RUNNING again, so the hysteresis is 3: 5 > 7 fails.
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    sense 2 11
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    action 2 0 0 -> S
    result S
    cycle 3
    sense 1 0
    sense 2 5
    action 1 0 1 -> P
    result P
    cycle 4
    sense 1 0
    sense 2 5
    result F
  )");
}

TEST(Releaser_Latching, FlexHysteresisUsedForCeWhenDriveInterrupted) {
  // Drive 2 (TR) -> C 20 -> CE 21 (sense 3 GT 10, hyst 3, flex 7).
  const std::string p = plan(
      "A D 1 11 2 0 1 0 1 0 0 0 0 0\n"
      "A D 2 20 1 0 0 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 0 3 2 10 3 7\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, R"(
    action 1 P
    sense 3 11
    cycle
    sense 1 1
    cycle
    sense 1 0
    sense 3 5
    cycle
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    sense 3 11
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    action 2 0 0 -> S
    result S
    cycle 3
    sense 1 0
    sense 3 5
    action 1 0 1 -> P
    result P
    cycle 4
    sense 1 0
    sense 3 5
    result F
  )");
}

TEST(Releaser_Latching, UnlatchedReleaserUsesPlainThreshold) {
  // Hysteresis only applies once latched: a fresh GT 10 hyst 3 needs > 10.
  auto t = trace(driveWith("1 2 10 3 3"), R"(
    sense 1 8
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 8
    result F
  )");
}

TEST(Releaser_Latching, DriveHysteresisIsSigned) {
  // A negative hysteresis narrows the band: GT 10 hyst -5 latched needs > 15.
  auto t = trace(driveWith("1 2 10 -5 0"), R"(
    action 1 P
    sense 1 11
    cycle
    sense 1 15
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 11
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 15
    result F
  )");
}

TEST(Releaser_Tr, ReleasesAndLatchesWithoutReadingSense) {
  Loaded<> l(driveWith("7 4 99 0 0"));
  auto t = l.run("action 1 P\ncycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 7 0
    event executed 1
    event executed 10
    action 1 0 0 -> P
    event in-progress 10
    event in-progress 1
    result P
  )");
  EXPECT_TRUE(l.driveLatched(1));
}

TEST(Releaser_Fl, NeverReleasesAndReadsNoSense) {
  Loaded<> l(driveWith("7 5 99 0 0"));
  auto t = l.run("cycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 7 0
    result F
  )");
  EXPECT_FALSE(l.driveLatched(1));
}

TEST(Releaser_Fl, CeWithFlIsNotReleased) {
  // FL on a CE: not released, so the next CE of the group is tried.
  const std::string p = plan(
      "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 2 0 5 5 0 0 0\n"
      "A E 22 20 11 1 0 6 4 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, "cycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 9 0
    event executed 1
    event executed 20
    event sense 5 0
    event sense 6 0
    event executed 22
    event executed 11
    action 2 0 0 -> S
    event success 11
    event success 22
    event in-progress 20
    event in-progress 1
    result P
  )");
}

TEST(Releaser_BadComparator, ReadsSenseAndCountsAsNotReleased) {
  // Codes 6..255 load; they read the sense and never release.
  for (const char* code : {"6", "200", "255"}) {
    SCOPED_TRACE(code);
    Loaded<> l(driveWith(std::string("1 ") + code + " 5 0 0"));
    auto t = l.run("sense 1 5\ncycle\n", true);
    EXPECT_TRACE(t, R"(
      cycle 1
      sense 1 5
      event sense 1 5
      result F
    )");
    EXPECT_FALSE(l.driveLatched(1));
  }
}

TEST(Releaser_BadComparator, CeWithBadComparatorIsSkipped) {
  // The ERROR of a bad comparator counts as "not released": the competence
  // marks the CE NOT_RELEASED and tries the next one.
  const std::string p = plan(
      "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 2 0 1 9 0 0 0\n"
      "A E 22 20 11 1 0 2 0 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, "cycle\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    sense 2 0
    action 2 0 0 -> S
    result P
  )");
}

TEST(Releaser_Reads, EverySenseReadAnewWithinACycle) {
  // Drive 1 and CE 21 both read sense 1; the competence's two CEs read
  // sense 2 each. Nothing is cached.
  const std::string p = plan(
      "A D 1 20 1 0 1 2 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 3 0 1 3 0 0 0\n"
      "A E 22 20 10 2 0 2 0 1 0 0\n"
      "A E 23 20 10 1 0 2 0 0 0 0\n"
      "A A 10 1 0\n");
  auto t = trace(p, "sense 1 4\ncycle\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 4
    sense 1 4
    sense 2 0
    sense 2 0
    action 1 0 0 -> S
    result P
  )");
}

TEST(Releaser_Arithmetic, DriveThresholdNearLimitsDoesNotWrap) {
  // GT -32768 hyst 10, latched: threshold -32778 (wraps to 32758 in 16 bits).
  auto gt = trace(driveWith("1 2 -32768 10 0"), R"(
    action 1 P
    sense 1 -32767
    cycle
    sense 1 -32768
    cycle
  )");
  EXPECT_TRACE(gt, R"(
    cycle 1
    sense 1 -32767
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 -32768
    action 1 0 1 -> P
    result P
  )");
  // LT 32767 hyst 10, latched: threshold 32777.
  auto lt = trace(driveWith("1 3 32767 10 0"), R"(
    action 1 P
    sense 1 32766
    cycle
    sense 1 32767
    cycle
  )");
  EXPECT_TRACE(lt, R"(
    cycle 1
    sense 1 32766
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 32767
    action 1 0 1 -> P
    result P
  )");
}

TEST(Releaser_Arithmetic, CeHysteresisIsUnsignedIdWide16Bit) {
  // 16-bit build: a CE hysteresis of 40000 is unsigned. GT 0 latched gives
  // threshold -40000, so -32768 still releases (read as a signed 16-bit
  // number, 40000 would be -25536 and the threshold 25536).
  auto t = trace<uint16_t>(ceWith("1 2 0 40000 0"), R"(
    action 1 P
    sense 1 1
    cycle
    sense 1 -32768
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 1
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 -32768
    action 1 0 1 -> P
    result P
  )");
}

TEST(Releaser_Arithmetic, CeHysteresisIsUnsignedIdWide8Bit) {
  // 8-bit build: CE hysteresis 200 (not -56): LT 0 latched gives 200.
  auto t = trace(ceWith("1 3 0 200 0"), R"(
    action 1 P
    sense 1 -1
    cycle
    sense 1 199
    cycle
    sense 1 200
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 -1
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 199
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 200
    result F
  )");
}
