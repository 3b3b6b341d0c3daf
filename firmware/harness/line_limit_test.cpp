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

// The largest plan a part's RAM takes: one drive over n actions with 16-bit
// IDs, n found by bisection on the firmware itself. At the limit the plan
// loads and runs, and the stack never reaches its memory (the harness fails
// a run whose lowest SP went below the plan's end); one action more is
// refused when R I asks for the room, saying how many bytes it needs and
// how many are free.
namespace {

avrbench::Run runActions(const std::string& mcu, size_t n) {
  avrbench::Session s;
  s.mcu = mcu;
  s.elf = std::string(INSTINCT_FIRMWARE_DIR) + "/bench-ram-id16-" + mcu + ".elf";
  s.idBits = 16;
  s.actionIds = {1};
  s.planLines = {"R I 0 0 0 0 1 " + std::to_string(n), "A D 1 2 5 0 0 4 0 0 0 0 0 0"};
  for (size_t i = 0; i < n; ++i) s.planLines.push_back("A A " + std::to_string(2 + i) + " 1 0");
  static host::Scenario cycles;
  if (cycles.directives.empty()) {
    host::Diagnostics d;
    host::parseScenario("cycle 3\n", "limit.scn", 16, cycles, d);
  }
  s.scenario = &cycles;
  return avrbench::run(s);
}

}  // namespace

TEST(FirmwareLimits, TheLargestPlanTheRamTakesRunsAndOneElementMoreIsRefused) {
  for (const std::string mcu : {"atmega2560", "atmega328p"}) {
    SCOPED_TRACE(mcu);
    size_t fits = 1, fails = 4000;  // 4,000 actions need more than any part's RAM
    ASSERT_TRUE(runActions(mcu, fits).error.empty()) << runActions(mcu, fits).error;
    ASSERT_NE(runActions(mcu, fails).error.find("bytes of RAM"), std::string::npos);
    while (fails - fits > 1) {
      const size_t mid = (fits + fails) / 2;
      (runActions(mcu, mid).error.empty() ? fits : fails) = mid;
    }
    const avrbench::Run at = runActions(mcu, fits);
    EXPECT_TRUE(at.error.empty()) << at.error;
    EXPECT_EQ(at.net.size(), 3u);  // it ran
    const avrbench::Run past = runActions(mcu, fits + 1);
    EXPECT_NE(past.error.find("plan line 1 refused on the AVR (no room"), std::string::npos) << past.error;
    EXPECT_NE(past.error.find("are free"), std::string::npos) << past.error;
    std::printf("%s, 16-bit IDs: the largest plan is a drive and %zu actions (%zu elements, %u bytes of RAM)\n",
                mcu.c_str(), fits, fits + 1, at.planRamBytes);
  }
}
