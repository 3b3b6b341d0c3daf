// Sizes the footprint figures rely on: plan records and runtime structures
// are packed byte arrays, so the same image runs, and the same bytes are
// counted, on every target.
#include <gtest/gtest.h>

#include "instinct/image.h"
#include "instinct/planner.h"

using namespace instinct;

TEST(Layout_Records, HaveNoPaddingIn8BitBuild) {
  EXPECT_EQ(sizeof(ActionRec<uint8_t>), 4u);
  EXPECT_EQ(sizeof(PatternRec<uint8_t>), 1u);
  EXPECT_EQ(sizeof(CompetenceRec<uint8_t>), 2u);
  EXPECT_EQ(sizeof(CERec<uint8_t>), 10u);
  EXPECT_EQ(sizeof(APERec<uint8_t>), 3u);
  EXPECT_EQ(sizeof(DriveRec<uint8_t>), 16u);
  EXPECT_EQ(alignof(DriveRec<uint8_t>), 1u);
}

TEST(Layout_Records, HaveNoPaddingIn16BitBuild) {
  EXPECT_EQ(sizeof(ActionRec<uint16_t>), 6u);
  EXPECT_EQ(sizeof(PatternRec<uint16_t>), 2u);
  EXPECT_EQ(sizeof(CompetenceRec<uint16_t>), 3u);
  EXPECT_EQ(sizeof(CERec<uint16_t>), 17u);
  EXPECT_EQ(sizeof(APERec<uint16_t>), 6u);
  EXPECT_EQ(sizeof(DriveRec<uint16_t>), 23u);
  EXPECT_EQ(alignof(CERec<uint16_t>), 1u);
}

// A robot keeps its planner in a global built from a constant config: the
// constructors are constexpr, so the compiler puts the planner in .data and
// no constructor code runs at boot (AVR bench firmware: 160 B less flash).
// Each of these fails to compile when a member loses its constant form.
template <class P, class C>
constexpr bool constantInitializable(const C& config) {
  return (P(config), true);
}
TEST(Layout_Planners, AreConstantInitialized) {
  static_assert(constantInitializable<Planner<uint8_t>>(PlannerConfig<uint8_t>{}), "Planner<uint8_t>");
  static_assert(constantInitializable<Planner<uint16_t>>(PlannerConfig<uint16_t>{}), "Planner<uint16_t>");
  static_assert(constantInitializable<ImagePlanner<uint8_t, RamMem>>(Env{}), "ImagePlanner<uint8_t>");
  static_assert(constantInitializable<ImagePlanner<uint16_t, PgmMem>>(Env{}), "ImagePlanner<uint16_t>");
  constexpr PlannerConfig<uint8_t> config{};
  static Planner<uint8_t> planner(config);
  EXPECT_EQ(planner.bytesUsed(), 0u);
}

TEST(Layout_Runtime, IsPacked) {
  EXPECT_EQ(sizeof(DriveRt<uint8_t>), 6u);
  EXPECT_EQ(sizeof(DriveRt<uint16_t>), 9u);
  EXPECT_EQ(alignof(DriveRt<uint16_t>), 1u);
  EXPECT_EQ(sizeof(ElementCounters), 4u);
}

// The R5 robot's plan: D 6, C 4, CE 12, AP 10, APE 53, A 33 (118 elements).
TEST(Layout_Runtime, LinkedStateOfTheR5Plan) {
  Counts<uint8_t> c{{33, 10, 4, 12, 53, 6}};
  // Drives 6 x (6 + 1 order), current 10 + 4, retries 12, CE nibbles 6,
  // action bits 5.
  EXPECT_EQ(Runtime<uint8_t>::linkedBytes(c), 42u + 14u + 12u + 6u + 5u);
  // RAM planner: firsts 14, then max(linked 79, parent IDs 65).
  EXPECT_EQ(Planner<uint8_t>::unionBytes(c), 14u + 79u);
  EXPECT_EQ(Planner<uint8_t>::recordBytes(c), 33u * 4 + 10u * 1 + 4u * 2 + 12u * 10 + 53u * 3 + 6u * 16);
}

TEST(Layout_Runtime, ParentIdsCanOutgrowTheLinkedState) {
  // One drive, one pattern with 100 APEs: the build-time parent IDs are larger.
  Counts<uint8_t> c{{1, 1, 0, 0, 100, 1}};
  EXPECT_EQ(Planner<uint8_t>::unionBytes(c), 1u + 100u);
  Counts<uint16_t> w{{1, 1, 0, 0, 100, 1}};
  EXPECT_EQ(Planner<uint16_t>::unionBytes(w), 2u + 200u);
}
