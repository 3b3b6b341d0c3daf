// The longest command line the firmware takes (fwproto::kLineMax): a line of
// that length is carried out; one character more is refused whole, as "line
// too long", never cut into a shorter command (here, the same command
// without the end of its comment).
#include <gtest/gtest.h>

#include "../avr/fw/protocol.h"
#include "avr_harness.h"

using namespace instinct;

namespace {

avrbench::Run runWith(const std::string& mcu, const std::string& lastLine) {
  avrbench::Session s;
  s.mcu = mcu;
  s.elf = std::string(INSTINCT_FIRMWARE_DIR) + "/bench-ram-id8-" + mcu + ".elf";
  s.idBits = 8;
  s.longLines = true;
  s.senseIds = {};
  s.actionIds = {1, 2};
  s.planLines = {"R I 0 0 0 0 1 2", "A D 1 10 5 0 0 4 0 0 0 0 0 0", "A A 10 1 0", lastLine};
  static host::Scenario none;
  s.scenario = &none;
  return avrbench::run(s);
}

// "A A 11 2 0 // xxx..." padded to n characters.
std::string lineOf(size_t n) {
  std::string l = "A A 11 2 0 // ";
  l.resize(n, 'x');
  return l;
}

}  // namespace

TEST(FirmwareLimits, TheLongestLineIsTakenAndOneCharacterMoreIsRefusedWhole) {
  for (const std::string mcu : {"atmega2560", "atmega328p"}) {
    SCOPED_TRACE(mcu);
    const avrbench::Run two = runWith(mcu, lineOf(fwproto::kLineMax));
    ASSERT_TRUE(two.error.empty()) << two.error;
    const avrbench::Run one = runWith(mcu, "//");
    ASSERT_TRUE(one.error.empty()) << one.error;
    EXPECT_GT(two.planRamBytes, one.planRamBytes);  // action 11 is in
    EXPECT_EQ(two.linesTooLong, 0u);
    const avrbench::Run tooLong = runWith(mcu, lineOf(fwproto::kLineMax + 1));
    ASSERT_TRUE(tooLong.error.empty()) << tooLong.error;
    EXPECT_EQ(tooLong.linesTooLong, 1u);
    EXPECT_EQ(tooLong.planRamBytes, one.planRamBytes);  // and not cut into "A A 11 2 0 // xxx"
  }
}
