// The binary image: an ImagePlanner running the image writeImage() made of a
// plan gives the same trace (SPEC §13) as the RAM planner, in both ID
// widths, with and without events; attach() refuses a corrupted image.
#include <dirent.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

template <class Id>
using RamImagePlanner = ImagePlanner<Id, RamMem>;

struct Problems {
  std::vector<Problem> list;
  ProblemSink sink() {
    ProblemSink s;
    s.context = this;
    s.onProblem = [](void* c, const Problem& p) { static_cast<Problems*>(c)->list.push_back(p); };
    return s;
  }
};

template <class Id>
std::vector<uint8_t> imageOf(host::HostPlanner<Id>& p) {
  std::vector<uint8_t> img(imageBytes(p.core().counts()));
  const size_t n = writeImage(p.core(), img.data(), img.size());
  EXPECT_EQ(n, img.size());
  img.resize(n);
  return img;
}

// An image planner with its runtime buffer.
template <class Id>
struct Attached {
  RamImagePlanner<Id> planner{Env()};
  std::vector<uint16_t> rt;  // uint16_t-aligned bytes
  Problems problems;
  bool attach(const std::vector<uint8_t>& img) {
    const size_t need = RamImagePlanner<Id>::runtimeBytesFor(img.data(), img.size());
    rt.assign(need / 2 + 1, 0);
    return planner.attach(img.data(), img.size(), reinterpret_cast<uint8_t*>(rt.data()), rt.size() * 2,
                          problems.sink());
  }
};

template <class Id>
std::vector<std::string> imageTrace(RamImagePlanner<Id>& ip, const std::string& scenario, bool events) {
  host::Scenario s;
  host::Diagnostics d;
  EXPECT_TRUE(host::parseScenario(scenario, "test.scenario", IdTraits<Id>::kBits, s, d));
  std::vector<std::string> out;
  host::CoreTraceTarget<RamImagePlanner<Id>> target(ip);
  host::TraceOptions o;
  o.events = events;
  host::runScenario(target, s, o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

// Expects the RAM planner and the image planner to give the same trace of
// the plan under the scenario, with events off and on.
template <class Id>
void expectSameTrace(const std::string& planText, const std::string& scenario, size_t minLines = 1) {
  for (bool events : {false, true}) {
    SCOPED_TRACE(events ? "events on" : "events off");
    Loaded<Id> ram(planText);
    ASSERT_TRUE(ram.ok);
    const std::vector<std::string> expected = ram.run(scenario, events);
    Loaded<Id> source(planText);
    const std::vector<uint8_t> img = imageOf(source.host);
    Attached<Id> a;
    ASSERT_TRUE(a.attach(img));
    const std::vector<std::string> actual = imageTrace(a.planner, scenario, events);
    EXPECT_GE(expected.size(), minLines);
    EXPECT_EQ(joined(actual), joined(expected));
  }
}

// A plan that uses every feature: intervals, ramping and urgency, latching
// with flex hysteresis, AND and OR competences with retries and a nested
// competence, CEs and APEs added out of order, priority-0 and MAX quirks.
// {n} is an element ID (n + base), {M} the largest value of the ID width.
std::string richPlan(unsigned base, unsigned max) {
  const std::string text = R"(
    A D {1} {20} 10 0 1 2 50 5 10 0 0 0
    A D {2} {40} 5 3 2 3 0 0 0 2 16 4
    A D {3} {30} 1 0 0 4 0 0 0 1 8 2
    A D {4} {11} 0 0 0 4 0 0 0 0 0 0
    A C {20} 0
    A E {23} {20} {12} 1 2 3 0 0 0 0
    A E {21} {20} {30} 3 0 4 1 0 0 0
    A E {22} {20} {13} 2 0 5 2 10 3 6
    A E {24} {20} {14} {M} 0 6 0 1 0 0
    A E {25} {20} {15} 2 0 10 0 0 0 0
    A C {40} 1
    A E {41} {40} {15} 1 0 7 0 0 0 0
    A E {42} {40} {16} 1 1 8 0 0 0 0
    A E {43} {40} {20} 2 0 9 3 100 0 0
    A E {44} {40} {17} {M} 0 11 0 1 0 0
    A E {45} {40} {18} {M} 0 12 0 1 0 0
    A P {30}
    A L {33} {30} {17} 3
    A L {31} {30} {11} 1
    A L {32} {30} {18} 1
    A L {34} {30} {19} {M}
    A A {11} 1 10
    A A {12} 2 -20
    A A {13} 3 30
    A A {14} 4 0
    A A {15} 5 5
    A A {16} 6 6
    A A {17} 7 7
    A A {18} 8 -8
    A A {19} 9 9
  )";
  std::string out;
  std::regex token(R"(\{(\d+|M)\})");
  std::sregex_iterator it(text.begin(), text.end(), token), end;
  size_t at = 0;
  for (; it != end; ++it) {
    out += text.substr(at, static_cast<size_t>(it->position()) - at);
    const std::string v = (*it)[1];
    out += v == "M" ? std::to_string(max) : std::to_string(base + std::stoul(v));
    at = static_cast<size_t>(it->position() + it->length());
  }
  out += text.substr(at);
  return plan(out);
}

const char* const kRichScenario = R"(
  cycle 3
  sense 2 -1
  action 5 P
  cycle 2
  timers 1
  sense 1 60
  cycle 2
  sense 1 52
  action 2 F
  cycle 3
  sense 1 40
  action 5 S
  timers 5
  cycle 4
  sense 7 1
  action 6 F
  cycle 3
  sense 9 50
  sense 8 1
  cycle 3
  action 5 F
  sense 10 0
  cycle 2
  sense 6 1
  sense 1 100
  cycle 2
  action 1 P
  sense 4 1
  sense 5 20
  cycle 4
  sense 5 8
  action 1 S
  cycle 2
  timers 10
  sense 1 0
  sense 2 5
  cycle 5
  sense 2 -4
  sense 11 1
  action 7 E
  timers 0
  cycle 6
)";

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Byte offset of record i of kind k in an image with counts c.
template <class Id>
size_t recordOffset(const Counts<Id>& c, Kind k, size_t i) {
  size_t at = kImageHeaderBytes;
  for (uint8_t j = 0; j < kindIndex(k); ++j) at += static_cast<size_t>(c.n[j]) * RecordSize<Id>::of(static_cast<Kind>(j));
  return at + i * RecordSize<Id>::of(k);
}

// Drive 1 (TR) -> Competence 20 -> CE 21 (priority 1) -> Action 10 and
// CE 22 (priority 2) -> Action 11.
const std::string kSmall = plan(
    "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
    "A C 20 0\n"
    "A E 21 20 10 1 0 9 4 0 0 0\n"
    "A E 22 20 11 2 0 5 0 1 0 0\n"
    "A A 10 1 0\n"
    "A A 11 2 0\n");
const char* const kSmallTrace = R"(
  cycle 1
  sense 5 0
  action 1 0 0 -> S
  result P
)";

}  // namespace

TEST(Image_Trace, SameAsRamPlanner8Bit) {
  expectSameTrace<uint8_t>(richPlan(0, 255), kRichScenario, 150);
}

TEST(Image_Trace, SameAsRamPlanner16Bit) {
  expectSameTrace<uint16_t>(richPlan(1000, 65535), kRichScenario, 150);
  // 16-bit IDs above 255 with 8-bit-sized values too.
  expectSameTrace<uint16_t>(richPlan(60000, 65535), kRichScenario, 150);
  expectSameTrace<uint16_t>(richPlan(0, 255), kRichScenario, 150);
}

TEST(Image_Trace, SmallPlanGivesTheExpectedTrace) {
  Loaded<> source(kSmall);
  const std::vector<uint8_t> img = imageOf(source.host);  // runs in place: must outlive the planner
  Attached<uint8_t> a;
  ASSERT_TRUE(a.attach(img));
  EXPECT_TRACE(imageTrace(a.planner, "cycle\n", false), kSmallTrace);
}

TEST(Image_Trace, BundledPlansWithTheirScenarios) {
  DIR* dir = opendir(INSTINCT_PLANS);
  if (!dir) GTEST_SKIP() << "no bundled plans at " << INSTINCT_PLANS;
  int n = 0;
  while (dirent* e = readdir(dir)) {
    const std::string name = e->d_name;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".inst") continue;
    const std::string base = std::string(INSTINCT_PLANS) + "/" + name.substr(0, name.size() - 5);
    const std::string scenario = readText(base + ".scenario");
    if (scenario.empty()) continue;
    SCOPED_TRACE(name);
    expectSameTrace<uint8_t>(readText(base + ".inst"), scenario);
    ++n;
  }
  closedir(dir);
  EXPECT_GT(n, 0);
}

TEST(Image_Trace, R5Plan6) {
  const std::string text = readText(std::string(INSTINCT_SHARED_PLANS) + "/r5/Plan6.inst");
  if (text.empty()) GTEST_SKIP() << "no R5 plans at " << INSTINCT_SHARED_PLANS;
  const char* scenario = R"(
    sense 17 3000
    sense 8 0
    sense 27 500
    sense 20 800
    sense 21 0
    cycle 8
    timers 1
    sense 20 300
    action 1 P
    cycle 8
    timers 1
    sense 23 1
    sense 25 1
    cycle 8
    timers 1
    sense 27 100
    sense 18 20000
    cycle 8
    timers 1
    sense 17 100
    sense 20 2000
    sense 21 1
    action 1 S
    cycle 16
    timers 1
    sense 23 0
    sense 18 0
    sense 27 250
    cycle 16
  )";
  expectSameTrace<uint8_t>(text, scenario, 64);
}

TEST(Image_Attach, AcceptsTheImageAndCarriesThePlanId) {
  Loaded<> source(kSmall + "I S 4242\n");
  const std::vector<uint8_t> img = imageOf(source.host);
  EXPECT_EQ(img.size(), imageBytes(source.core().counts()));
  Attached<uint8_t> a;
  ASSERT_TRUE(a.attach(img));
  EXPECT_TRUE(a.problems.list.empty());
  EXPECT_EQ(a.planner.planId(), 4242u);
}

// The image names the release that wrote it: this build's, from version.h
// (the host tests have it), and a reader that knows where to find it.
TEST(Image_Write, RecordsTheReleaseThatWroteIt) {
  Loaded<> source(kSmall);
  std::vector<uint8_t> img = imageOf(source.host);
  ImageRelease r;
  ASSERT_TRUE(imageRelease(img.data(), img.size(), r));
  EXPECT_EQ(r.major, INSTINCT_VERSION_MAJOR);
  EXPECT_EQ(r.minor, INSTINCT_VERSION_MINOR);
  EXPECT_EQ(r.patch, INSTINCT_VERSION_PATCH);
  EXPECT_NE(INSTINCT_VERSION, 0) << "version.h should be on the core's include path";
  EXPECT_EQ(img[21], 0) << "the reserved byte";
  // The release is under the CRC: a changed release is a corrupt image.
  img[20] = static_cast<uint8_t>(img[20] + 1);
  RamImagePlanner<uint8_t> ip{Env()};
  std::vector<uint8_t> rt(RamImagePlanner<uint8_t>::runtimeBytesFor(img.data(), img.size()) + 16);
  EXPECT_FALSE(ip.attach(img.data(), img.size(), rt.data(), rt.size()));
  EXPECT_FALSE(imageRelease(img.data(), kImageHeaderBytes - 1, r));
}

TEST(Image_Attach, NotAttachedRunsNothing) {
  RamImagePlanner<uint8_t> ip{Env()};
  EXPECT_EQ(ip.runPlan(), ERROR);
}

TEST(Image_Attach, RefusesCorruptedImages) {
  Loaded<> source(kSmall);
  const std::vector<uint8_t> good = imageOf(source.host);
  const Counts<uint8_t> c = source.core().counts();
  struct Corruption {
    const char* what;
    std::function<void(std::vector<uint8_t>&)> apply;
  };
  const size_t drive0 = recordOffset(c, Kind::Drive, 0);
  const size_t ce0 = recordOffset(c, Kind::CompetenceElement, 0);
  // The nodes' firsts (patterns', then competences'), then their levels and
  // the CRC close the image.
  const size_t nodes = static_cast<size_t>(c[Kind::ActionPattern]) + c[Kind::Competence];
  const size_t firstC0 = good.size() - kImageCrcBytes - nodes - c[Kind::Competence];
  const uint8_t handles = static_cast<uint8_t>(c[Kind::Action] + c[Kind::ActionPattern] + c[Kind::Competence]);
  const Corruption cases[] = {
      {"magic", [](std::vector<uint8_t>& i) { i[0] = 'X'; }},
      {"magic 2", [](std::vector<uint8_t>& i) { i[1] = 'Q'; }},
      {"version", [](std::vector<uint8_t>& i) { i[2] = kImageVersion + 1; }},
      {"ID width", [](std::vector<uint8_t>& i) { i[3] = 2; }},
      {"truncated", [](std::vector<uint8_t>& i) { i.pop_back(); }},
      {"header only", [](std::vector<uint8_t>& i) { i.resize(kImageHeaderBytes); }},
      {"too short for a header", [](std::vector<uint8_t>& i) { i.resize(kImageHeaderBytes - 1); }},
      {"count beyond the data", [](std::vector<uint8_t>& i) { i[4 + 2 * kindIndex(Kind::Action)] += 1; }},
      {"count above MAX", [](std::vector<uint8_t>& i) { i[4 + 2 * kindIndex(Kind::Drive) + 1] = 1; }},
      {"no drive", [](std::vector<uint8_t>& i) {
         i[4 + 2 * kindIndex(Kind::Drive)] = 0;
       }},
      {"drive child out of range", [=](std::vector<uint8_t>& i) { i[drive0 + 1] = handles; }},
      {"CE child out of range", [=](std::vector<uint8_t>& i) { i[ce0 + 1] = 0xFF; }},
      {"CEs not sorted by priority", [=](std::vector<uint8_t>& i) { i[ce0 + 2] = 0; }},
      {"first competence's run not at 0", [=](std::vector<uint8_t>& i) { i[firstC0] = 1; }},
  };
  // Each as it is (the CRC no longer matches, or the header is wrong), and
  // resealed with a matching CRC, so the structure checks see it too.
  for (const Corruption& k : cases)
    for (const bool reseal : {false, true}) {
      SCOPED_TRACE(std::string(k.what) + (reseal ? ", resealed" : ""));
      std::vector<uint8_t> bad = good;
      k.apply(bad);
      if (reseal && bad.size() == good.size()) sealImageBytes(bad.data(), bad.size());
      Attached<uint8_t> a;
      EXPECT_FALSE(a.attach(bad));
      ASSERT_EQ(a.problems.list.size(), 1u);
      EXPECT_EQ(a.problems.list[0].code, ProblemCode::BadImage);
      EXPECT_EQ(a.planner.runPlan(), ERROR);
    }
}

TEST(Image_Attach, RefusesAnImageOfTheOtherIdWidth) {
  Loaded<> source8(kSmall);
  Attached<uint16_t> a16;
  EXPECT_FALSE(a16.attach(imageOf(source8.host)));
  Loaded<uint16_t> source16(kSmall);
  Attached<uint8_t> a8;
  EXPECT_FALSE(a8.attach(imageOf(source16.host)));
}

TEST(Image_Attach, RefusesACycle) {
  // CE 21's child made the competence itself: the image is structurally
  // sound but not well formed (SPEC §12).
  Loaded<> source(kSmall);
  std::vector<uint8_t> img = imageOf(source.host);
  const Counts<uint8_t> c = source.core().counts();
  img[recordOffset(c, Kind::CompetenceElement, 1) + 1] =
      static_cast<uint8_t>(c[Kind::Action] + c[Kind::ActionPattern] + 0);
  Attached<uint8_t> unsealed;
  EXPECT_FALSE(unsealed.attach(img));  // the CRC says the image was changed
  ASSERT_EQ(unsealed.problems.list.size(), 1u);
  EXPECT_EQ(unsealed.problems.list[0].code, ProblemCode::BadImage);
  // Resealed, the CRC matches, and the levels cannot prove it acyclic.
  sealImageBytes(img.data(), img.size());
  Attached<uint8_t> a;
  EXPECT_FALSE(a.attach(img));
  ASSERT_FALSE(a.problems.list.empty());
  EXPECT_EQ(a.problems.list[0].code, ProblemCode::Cycle);
  EXPECT_EQ(a.problems.list[0].id, 20u);
}

TEST(Image_Attach, RefusesATooSmallRuntimeBuffer) {
  Loaded<> source(kSmall);
  const std::vector<uint8_t> img = imageOf(source.host);
  RamImagePlanner<uint8_t> ip{Env()};
  const size_t need = RamImagePlanner<uint8_t>::runtimeBytesFor(img.data(), img.size());
  ASSERT_GT(need, 0u);
  std::vector<uint16_t> rt(need / 2 + 1);
  EXPECT_FALSE(ip.attach(img.data(), img.size(), reinterpret_cast<uint8_t*>(rt.data()), need - 1));
  EXPECT_TRUE(ip.attach(img.data(), img.size(), reinterpret_cast<uint8_t*>(rt.data()), need));
}

TEST(Image_Attach, RefusedImageLeavesThePreviousOneRunning) {
  Loaded<> source(kSmall);
  const std::vector<uint8_t> good = imageOf(source.host);
  Attached<uint8_t> a;
  ASSERT_TRUE(a.attach(good));
  std::vector<uint8_t> bad = good;
  bad[0] = 'X';
  std::vector<uint16_t> rt2(64);
  EXPECT_FALSE(a.planner.attach(bad.data(), bad.size(), reinterpret_cast<uint8_t*>(rt2.data()), rt2.size() * 2));
  EXPECT_TRACE(imageTrace(a.planner, "cycle\n", false), kSmallTrace);
}

TEST(Image_Attach, RefusedImageLeavesTheRunningStateUntouchedInItsOwnBuffer) {
  // A robot has one runtime buffer: an image it refuses is offered the
  // buffer the running image uses, and must not write a byte of it.
  Loaded<> source(kSmall);
  const std::vector<uint8_t> good = imageOf(source.host);
  Attached<uint8_t> a, twin;
  ASSERT_TRUE(a.attach(good));
  ASSERT_TRUE(twin.attach(good));
  imageTrace(a.planner, "cycle 3\n", false);
  imageTrace(twin.planner, "cycle 3\n", false);
  const std::vector<uint16_t> before = a.rt;
  std::vector<uint8_t> cyclic = good;
  const Counts<uint8_t> c = source.core().counts();
  cyclic[recordOffset(c, Kind::CompetenceElement, 1) + 1] = static_cast<uint8_t>(c[Kind::Action] + c[Kind::ActionPattern]);
  sealImageBytes(cyclic.data(), cyclic.size());
  std::vector<uint8_t> flipped = good;
  flipped[good.size() / 2] ^= 4;
  for (const std::vector<uint8_t>* bad : {&cyclic, &flipped}) {
    EXPECT_FALSE(a.planner.attach(bad->data(), bad->size(), reinterpret_cast<uint8_t*>(a.rt.data()), a.rt.size() * 2));
    EXPECT_EQ(a.rt, before);
  }
  EXPECT_EQ(imageTrace(a.planner, "cycle 4\n", false), imageTrace(twin.planner, "cycle 4\n", false));
}

TEST(Image_Attach, EveryBitFlipIsDetected) {
  for (const std::string& text : {kSmall, richPlan(0, 255)}) {
    Loaded<> source(text);
    const std::vector<uint8_t> good = imageOf(source.host);
    ASSERT_GT(RamImagePlanner<uint8_t>::checkImage(good.data(), good.size()), 0u);
    size_t flips = 0, undetected = 0;
    for (size_t byte = 0; byte < good.size(); ++byte)
      for (uint8_t bit = 0; bit < 8; ++bit) {
        std::vector<uint8_t> bad = good;
        bad[byte] = static_cast<uint8_t>(bad[byte] ^ (1u << bit));
        ++flips;
        if (RamImagePlanner<uint8_t>::checkImage(bad.data(), bad.size())) ++undetected;
      }
    std::printf("image of %zu bytes: %zu bit flips tried, %zu undetected\n", good.size(), flips, undetected);
    EXPECT_EQ(flips, good.size() * 8);
    EXPECT_EQ(undetected, 0u);
  }
}

TEST(Image_Attach, LevelsGiveThePlannersNesting) {
  for (const std::string& text : {kSmall, richPlan(0, 255)}) {
    Loaded<> source(text);
    const std::vector<uint8_t> img = imageOf(source.host);
    EXPECT_EQ(RamImagePlanner<uint8_t>::checkImage(img.data(), img.size()), source.core().nestingLevels());
  }
}

TEST(Image_Crc, IsZlibsCrc32) {
  const char* s = "123456789";
  EXPECT_EQ(crc32Of<RamMem>(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
  EXPECT_EQ(crc32Of<RamMem>(reinterpret_cast<const uint8_t*>(s), 0), 0u);
}

// The two-table, byte-at-a-time CRC against the bitwise definition, on
// every byte value in every position of a run.
TEST(Image_Crc, AgreesWithTheBitwiseDefinition) {
  const auto bitwise = [](const std::vector<uint8_t>& v) {
    uint32_t c = 0xFFFFFFFFu;
    for (uint8_t b : v) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ ((c & 1) ? 0xEDB88320u : 0u);
    }
    return ~c;
  };
  std::vector<uint8_t> v;
  uint32_t seed = 12345;
  for (size_t n = 0; n < 300; ++n) {
    EXPECT_EQ(crc32Of<RamMem>(v.data(), v.size()), bitwise(v)) << n << " bytes";
    seed = seed * 1103515245u + 12345u;
    v.push_back(static_cast<uint8_t>(n < 256 ? n : seed >> 16));
  }
}

TEST(Image_Write, RefusesABufferTooSmall) {
  Loaded<> source(kSmall);
  std::vector<uint8_t> img(imageBytes(source.core().counts()) - 1);
  EXPECT_EQ(writeImage(source.core(), img.data(), img.size()), 0u);
}
