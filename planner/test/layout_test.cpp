// Sizes the footprint figures rely on: plan records are byte arrays with no
// padding, so the same image runs on every target.
#include <gtest/gtest.h>

#include "instinct/image.h"

using namespace instinct;

TEST(Layout_Records, HaveNoPaddingIn8BitBuild) {
  EXPECT_EQ(sizeof(ActionRec<uint8_t>), 4u);
  EXPECT_EQ(sizeof(PatternRec<uint8_t>), 2u);
  EXPECT_EQ(sizeof(CompetenceRec<uint8_t>), 3u);
  EXPECT_EQ(sizeof(CERec<uint8_t>), 11u);
  EXPECT_EQ(sizeof(APERec<uint8_t>), 4u);
  EXPECT_EQ(sizeof(DriveRec<uint8_t>), 16u);
  EXPECT_EQ(alignof(DriveRec<uint8_t>), 1u);
}

TEST(Layout_Records, HaveNoPaddingIn16BitBuild) {
  EXPECT_EQ(sizeof(ActionRec<uint16_t>), 6u);
  EXPECT_EQ(sizeof(PatternRec<uint16_t>), 4u);
  EXPECT_EQ(sizeof(CompetenceRec<uint16_t>), 5u);
  EXPECT_EQ(sizeof(CERec<uint16_t>), 19u);
  EXPECT_EQ(sizeof(APERec<uint16_t>), 8u);
  EXPECT_EQ(sizeof(DriveRec<uint16_t>), 23u);
  EXPECT_EQ(alignof(CERec<uint16_t>), 1u);
}
