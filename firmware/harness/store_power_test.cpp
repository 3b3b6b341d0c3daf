// The two-slot plan store on the parts' real EEPROM code (firmware/avr/
// store.cpp, AVR Libc's eeprom_update_byte) under simavr: the power is cut
// after every byte written of an upload, the part boots again from
// the EEPROM as it was left, and must run the previous plan (or the new one
// once committed), never none. The host test (planner/test/store_test.cpp)
// does the same on a model of EEPROM, and flips bits; this runs the real code.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "avr_harness.h"
#include "instinct/host/plan_file.h"
#include "instinct/store.h"

using namespace instinct;

namespace {

const char* const kMcus[] = {"atmega2560", "atmega328p"};

std::string elfFor(const std::string& mcu) { return std::string(INSTINCT_FIRMWARE_DIR) + "/store-id8-" + mcu + ".elf"; }

std::vector<uint8_t> imageOf(const std::string& text) {
  host::HostPlanner<uint8_t> p;
  host::Diagnostics d;
  EXPECT_TRUE(p.loadText(text, "store.inst", false, d));
  std::vector<uint8_t> img(4096);
  img.resize(writeImage(p.core(), img.data(), img.size()));
  EXPECT_FALSE(img.empty());
  return img;
}

// The firmware's demo plan with plan ID id: every kind of element.
std::vector<uint8_t> planImage(int id) {
  std::FILE* f = std::fopen(INSTINCT_FIRMWARE_SOURCE_DIR "/plans/demo.inst", "rb");
  std::string text;
  if (f) {
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
  }
  EXPECT_FALSE(text.empty());
  return imageOf(text + "\nI S " + std::to_string(id) + "\n");
}

std::string uploadLines(const std::vector<uint8_t>& img, long cut) {
  std::ostringstream o;
  o << "!u " << img.size() << " " << cut << "\n";
  static const char* const kHex = "0123456789abcdef";
  for (size_t i = 0; i < img.size(); i += 48) {
    o << "!d ";
    for (size_t j = i; j < img.size() && j < i + 48; ++j) o << kHex[img[j] >> 4] << kHex[img[j] & 15];
    o << "\n";
  }
  o << "!c\n!e\n";
  return o.str();
}

// What the part says at boot: "!b SLOT PLAN_ID REPORTED".
struct Boot {
  int slot = -2;
  unsigned planId = 0, reported = 0;
};
Boot bootLine(const avrbench::StoreRun& r) {
  Boot b;
  for (const std::string& l : r.lines)
    if (l.rfind("!b ", 0) == 0) std::sscanf(l.c_str() + 3, "%d %u %u", &b.slot, &b.planId, &b.reported);
  return b;
}

}  // namespace

TEST(StorePowerLoss, AResetAtAnyByteOfAnUploadOnTheRealEepromCodeLosesNoPlan) {
  const std::vector<uint8_t> a = planImage(1), b = planImage(2);
  long points = 0, lost = 0;
  for (const std::string mcu : kMcus) {
    SCOPED_TRACE(mcu);
    std::FILE* f = std::fopen(elfFor(mcu).c_str(), "rb");
    if (!f) GTEST_SKIP() << "no store firmware " << elfFor(mcu) << " (built without avr-gcc)";
    std::fclose(f);
    // Plan 1 uploaded into an erased EEPROM, and it boots.
    avrbench::StoreRun first = avrbench::runStore(mcu, elfFor(mcu), std::vector<uint8_t>(mcu == "atmega2560" ? 4096 : 1024, 0xFF),
                                                  uploadLines(a, 0));
    ASSERT_TRUE(first.error.empty()) << first.error;
    ASSERT_EQ(bootLine(first).slot, -1);
    avrbench::StoreRun booted = avrbench::runStore(mcu, elfFor(mcu), first.eeprom, "!e\n");
    ASSERT_EQ(bootLine(booted).slot, 0);
    ASSERT_EQ(bootLine(booted).planId, 1u);
    // Plan 2's upload: 2 + image + 10 record bytes written. The power cut
    // after every one of them but the last (simavr's EEPROM is quick enough).
    const long total = static_cast<long>(2 + b.size() + kSlotRecordBytes);
    for (long cut = 1; cut < total; ++cut) {
      SCOPED_TRACE("power cut after " + std::to_string(cut) + " of " + std::to_string(total) + " EEPROM writes");
      const avrbench::StoreRun upload = avrbench::runStore(mcu, elfFor(mcu), first.eeprom, uploadLines(b, cut));
      ASSERT_TRUE(upload.error.empty()) << upload.error;
      const avrbench::StoreRun after = avrbench::runStore(mcu, elfFor(mcu), upload.eeprom, "!e\n");
      ASSERT_TRUE(after.error.empty()) << after.error;
      const Boot boot = bootLine(after);
      ++points;
      if (boot.slot != 0 || boot.planId != 1u) ++lost;
      EXPECT_EQ(boot.reported, cut >= 2 ? 1u : 0u);  // the interrupted upload is seen, and said
    }
    // Uncut, plan 2 boots from slot 1.
    const avrbench::StoreRun whole = avrbench::runStore(mcu, elfFor(mcu), first.eeprom, uploadLines(b, 0));
    const avrbench::StoreRun after = avrbench::runStore(mcu, elfFor(mcu), whole.eeprom, "!e\n");
    EXPECT_EQ(bootLine(after).slot, 1);
    EXPECT_EQ(bootLine(after).planId, 2u);
  }
  std::printf("store under simavr: %ld reset points tried, %ld plans lost\n", points, lost);
  EXPECT_EQ(lost, 0);
}
