// The two-slot plan store (store.h) on a model of EEPROM that can lose power
// after any byte written: an upload interrupted anywhere leaves the previous
// plan the one that boots; every single bit flipped in the newest slot is
// detected, and the older plan boots instead.
#include <fstream>
#include <functional>
#include <sstream>

#include "instinct/store.h"
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// EEPROM as bytes in RAM. After `budget` more writes the power is gone:
// later writes do nothing (a reset cuts the upload there).
struct ModelEeprom {
  using Mem = RamMem;
  std::vector<uint8_t> bytes = std::vector<uint8_t>(4096, 0xFF);  // an ATmega2560's; erased EEPROM reads 0xFF
  long budget = -1;  // -1: no power cut
  long writes = 0;
  void write(uint8_t* at, uint8_t v) {
    if (budget == 0) return;
    if (budget > 0) --budget;
    ++writes;
    *at = v;
  }
};

using Store = PlanStore<uint8_t, ModelEeprom>;
constexpr uint16_t kSlotBytes = 2048;

std::vector<uint8_t> imageOfText(const std::string& text) {
  Loaded<uint8_t> p(text);
  std::vector<uint8_t> img(imageBytes(p.core().counts()));
  img.resize(writeImage(p.core(), img.data(), img.size()));
  EXPECT_FALSE(img.empty());
  return img;
}

// Three plans that differ in their drives' priorities and plan IDs.
std::vector<uint8_t> planImage(int which) {
  return imageOfText(plan(
      "A D 1 20 " + std::to_string(10 + which) + " 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 0 9 4 0 0 0\n"
      "A E 22 20 11 2 0 5 0 1 0 0\n"
      "A A 10 1 " + std::to_string(which) + "\n"
      "A A 11 2 0\n"
      "I S " + std::to_string(100 + which) + "\n"));
}

// The R5 robot's plan, with plan ID id; empty without the corpus.
std::vector<uint8_t> plan6Image(int id) {
  std::ifstream in(std::string(INSTINCT_SHARED_PLANS) + "/r5/Plan6.inst");
  if (!in) return {};
  std::stringstream text;
  text << in.rdbuf() << "\nI S " << id << "\n";
  return imageOfText(text.str());
}

bool upload(Store& s, const std::vector<uint8_t>& img) {
  if (!s.begin(static_cast<uint16_t>(img.size()))) return false;
  for (size_t i = 0; i < img.size(); ++i) s.write(static_cast<uint16_t>(i), img[i]);
  return s.commit();
}

// What boots from the EEPROM: the newest valid slot's image, or empty.
std::vector<uint8_t> boot(ModelEeprom& e, int* reported = nullptr) {
  Store s(e, e.bytes.data(), kSlotBytes);
  int problems = 0;
  ProblemSink sink;
  sink.context = &problems;
  sink.onProblem = [](void* c, const Problem&) { ++*static_cast<int*>(c); };
  const int8_t slot = s.newest(sink);
  if (reported) *reported = problems;
  if (slot < 0) return {};
  const uint8_t* p = s.image(static_cast<uint8_t>(slot));
  return std::vector<uint8_t>(p, p + s.length(static_cast<uint8_t>(slot)));
}

// The image boots and runs: an ImagePlanner attaches it from the EEPROM bytes.
bool runs(const std::vector<uint8_t>& img) {
  ImagePlanner<uint8_t, RamMem> ip{Env()};
  std::vector<uint16_t> rt(ImagePlanner<uint8_t, RamMem>::runtimeBytesFor(img.data(), img.size()) / 2 + 1);
  return ip.attach(img.data(), img.size(), reinterpret_cast<uint8_t*>(rt.data()), rt.size() * 2);
}

}  // namespace

TEST(Store_Boot, EmptyEepromBootsNothingAndReportsNothing) {
  ModelEeprom e;
  int reported = -1;
  EXPECT_TRUE(boot(e, &reported).empty());
  EXPECT_EQ(reported, 0);
}

TEST(Store_Upload, NewestUploadBootsAndSlotsAlternate) {
  ModelEeprom e;
  Store s(e, e.bytes.data(), kSlotBytes);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(upload(s, planImage(i)));
    EXPECT_EQ(s.uploadSlot(), i % 2);
    EXPECT_EQ(boot(e), planImage(i));
  }
}

TEST(Store_Upload, RefusesAnImageTooLargeForASlotAndWritesNothing) {
  ModelEeprom e;
  Store s(e, e.bytes.data(), 40);
  EXPECT_FALSE(s.begin(static_cast<uint16_t>(planImage(0).size())));
  EXPECT_EQ(e.writes, 0);
}

TEST(Store_Upload, ABadImageIsNotCommittedAndThePreviousPlanStays) {
  ModelEeprom e;
  Store s(e, e.bytes.data(), kSlotBytes);
  ASSERT_TRUE(upload(s, planImage(0)));
  std::vector<uint8_t> bad = planImage(1);
  bad[bad.size() / 2] ^= 1;
  EXPECT_FALSE(upload(s, bad));
  EXPECT_EQ(boot(e), planImage(0));
}

TEST(Store_Upload, SequenceNumbersWrap) {
  ModelEeprom e;
  Store s(e, e.bytes.data(), kSlotBytes);
  ASSERT_TRUE(upload(s, planImage(0)));
  // Slot 0's record says 0xFFFF: the next upload (slot 1) is 0x0000, newer.
  uint8_t* rec = e.bytes.data();
  rec[2] = rec[3] = 0xFF;
  const uint32_t crc = crc32Of<RamMem>(rec, 6);
  for (int i = 0; i < 4; ++i) rec[6 + i] = static_cast<uint8_t>(crc >> (8 * i));
  ASSERT_EQ(boot(e), planImage(0));
  ASSERT_TRUE(upload(s, planImage(1)));
  EXPECT_EQ(s.sequence(1), 0u);
  EXPECT_EQ(boot(e), planImage(1));
}

// A reset after every single byte of an upload, into an empty slot (the
// first plan's other slot) and into a slot that held an older plan.
TEST(Store_PowerLoss, AResetAtAnyByteOfAnUploadLosesNoPlan) {
  const std::vector<uint8_t> a = planImage(0), b = planImage(1), c = planImage(2);
  struct Case {
    const char* what;
    std::vector<std::vector<uint8_t>> before;  // committed first, in order
    std::vector<uint8_t> next, previous;
  };
  std::vector<Case> cases = {{"second plan into the empty slot", {a}, b, a},
                             {"third plan over the oldest", {a, b}, c, b}};
  const std::vector<uint8_t> r5a = plan6Image(1), r5b = plan6Image(2);
  if (r5a.empty())
    std::printf("store: no R5 plan at %s: the small plans only\n", INSTINCT_SHARED_PLANS);
  else
    cases.push_back({"R5 Plan6 over a small plan and Plan6", {r5a, a}, r5b, a});
  long points = 0, lost = 0, expectedPoints = 0;
  for (const Case& k : cases) {
    SCOPED_TRACE(k.what);
    long total = 0;
    {
      ModelEeprom e;
      Store s(e, e.bytes.data(), kSlotBytes);
      for (const auto& img : k.before) ASSERT_TRUE(upload(s, img));
      const long before = e.writes;
      ASSERT_TRUE(upload(s, k.next));
      total = e.writes - before;
    }
    EXPECT_EQ(total, static_cast<long>(2 + k.next.size() + kSlotRecordBytes));
    expectedPoints += total + 1;
    for (long cut = 0; cut <= total; ++cut) {
      ModelEeprom e;
      Store s(e, e.bytes.data(), kSlotBytes);
      for (const auto& img : k.before) ASSERT_TRUE(upload(s, img));
      e.budget = cut;
      upload(s, k.next);
      e.budget = -1;
      int reported = 0;
      const std::vector<uint8_t> booted = boot(e, &reported);
      ++points;
      // Once the upload has begun and until it is committed, its slot holds
      // an interrupted upload, and says so.
      if (cut > 1 && cut < total) {
        EXPECT_EQ(reported, 1) << "reset after " << cut << " bytes";
      }
      const std::vector<uint8_t>& expected = cut == total ? k.next : k.previous;
      if (booted != expected || !runs(booted)) ++lost;
    }
  }
  RecordProperty("reset_points", static_cast<int>(points));
  std::printf("store: %ld reset points tried, %ld plans lost\n", points, lost);
  EXPECT_EQ(points, expectedPoints);
  EXPECT_EQ(lost, 0);
}

// Every single bit of the newest slot (record and image) flipped: the flip
// is detected and reported, and the older plan boots instead.
TEST(Store_Corruption, EveryBitFlipInTheNewestSlotIsDetected) {
  std::vector<std::pair<std::vector<uint8_t>, std::vector<uint8_t>>> pairs = {{planImage(0), planImage(1)}};
  if (!plan6Image(1).empty()) pairs.push_back({planImage(0), plan6Image(2)});
  long flips = 0, undetected = 0, expectedFlips = 0;
  for (const auto& [a, b] : pairs) {
    ModelEeprom clean;
    {
      Store s(clean, clean.bytes.data(), kSlotBytes);
      ASSERT_TRUE(upload(s, a));
      ASSERT_TRUE(upload(s, b));  // slot 1, the newest
    }
    ASSERT_EQ(boot(clean), b);
    const size_t slot1 = kSlotBytes, used = kSlotRecordBytes + b.size();
    expectedFlips += static_cast<long>(used * 8);
    for (size_t byte = slot1; byte < slot1 + used; ++byte)
      for (int bit = 0; bit < 8; ++bit) {
        ModelEeprom e = clean;
        e.bytes[byte] = static_cast<uint8_t>(e.bytes[byte] ^ (1 << bit));
        int reported = 0;
        const std::vector<uint8_t> booted = boot(e, &reported);
        ++flips;
        if (booted != a || reported != 1) {
          ++undetected;
          ADD_FAILURE() << "flip of bit " << bit << " of slot byte " << byte - slot1 << " undetected";
        }
      }
  }
  std::printf("store: %ld bit flips tried, %ld undetected\n", flips, undetected);
  EXPECT_EQ(flips, expectedFlips);
  EXPECT_EQ(undetected, 0);
}
