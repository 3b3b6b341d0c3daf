// The robot link's frames on the host alone (no simavr): the firmware's
// encoder (firmware/avr/fw/link.h) against the client's decoder.
#include <gtest/gtest.h>

#include <deque>

#include "../../firmware/avr/fw/link.h"
#include "instinct/host/link.h"

using namespace instinct;

namespace {

std::vector<uint8_t> encode(const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out;
  auto sink = [&out](uint8_t b) { out.push_back(b); };
  fwlink::encodeFrame(payload.data(), payload.size(), sink);
  return out;
}

// Bytes handed out as they were queued, nothing written anywhere.
class FakeLine : public host::LinkTransport {
 public:
  std::deque<uint8_t> in;
  std::string written;
  double t = 0;
  bool write(const std::string& b) override {
    written += b;
    return true;
  }
  bool read(std::vector<uint8_t>& out, double seconds) override {
    t += seconds;
    out.insert(out.end(), in.begin(), in.end());
    in.clear();
    return true;
  }
  double now() const override { return t; }
  std::string describe() const override { return "fake"; }
  void frame(const std::vector<uint8_t>& payload) {
    for (uint8_t b : encode(payload)) in.push_back(b);
  }
};

std::vector<uint8_t> sync(uint8_t seq, uint32_t cycle) {
  std::vector<uint8_t> s(20, 0);
  s[0] = fwlink::kSync;
  s[1] = seq;
  for (int i = 0; i < 4; ++i) s[2 + i] = static_cast<uint8_t>(cycle >> (8 * i));
  return s;
}

}  // namespace

TEST(LinkFrames, EveryPayloadComesBackAndNoZeroIsInsideAFrame) {
  uint32_t x = 12345;
  for (size_t n : {0, 1, 2, 253, 254, 255, 256, 508, 600}) {
    for (int fill = 0; fill < 4; ++fill) {
      std::vector<uint8_t> p(n);
      for (uint8_t& b : p) {
        x = x * 1103515245u + 12345u;
        b = fill == 0 ? 0 : fill == 1 ? 0xFF : fill == 2 ? static_cast<uint8_t>(x >> 24) : static_cast<uint8_t>((x >> 24) & 1);
      }
      const std::vector<uint8_t> f = encode(p);
      ASSERT_EQ(f.back(), 0);
      ASSERT_EQ(std::count(f.begin(), f.end() - 1, 0), 0) << n << " " << fill;
      EXPECT_LE(f.size(), fwlink::lineBytes(n));
      std::vector<uint8_t> back(f.size());
      ASSERT_EQ(fwlink::decodeFrame(f.data(), f.size() - 1, back.data()), static_cast<int>(n)) << n << " " << fill;
      back.resize(n);
      EXPECT_EQ(back, p);
      // Any one byte changed is caught (COBS structure or CRC-8).
      if (n && n < 300) {
        for (size_t i = 0; i + 1 < f.size(); ++i) {
          std::vector<uint8_t> bad = f;
          bad[i] = static_cast<uint8_t>(bad[i] ^ 0x10);
          if (!bad[i]) continue;
          std::vector<uint8_t> out(bad.size() + 300);
          const int got = fwlink::decodeFrame(bad.data(), bad.size() - 1, out.data());
          EXPECT_TRUE(got < 0 || std::vector<uint8_t>(out.begin(), out.begin() + got) != p) << n << " at " << i;
        }
      }
    }
  }
}

TEST(LinkFrames, VarintsAndZigzagRoundTrip) {
  for (int64_t v : {0LL, 1LL, -1LL, 63LL, -64LL, 64LL, 32767LL, -32768LL}) {
    uint8_t buf[8];
    uint8_t* end = fwlink::putVarint(buf, fwlink::zigzag(static_cast<int32_t>(v)));
    const uint8_t* p = buf;
    uint32_t u = 0;
    ASSERT_TRUE(fwlink::getVarint(p, end, u));
    EXPECT_EQ(p, end);
    EXPECT_EQ(fwlink::unzigzag(u), v);
    EXPECT_EQ(end - buf, v >= -64 && v <= 63 ? 1 : v >= -8192 && v < 8192 ? 2 : 3);
  }
  const uint8_t cut[] = {0x80};
  const uint8_t* p = cut;
  uint32_t u = 0;
  EXPECT_FALSE(fwlink::getVarint(p, cut + 1, u));
}

// A cycle frame as the firmware packs it: executed, sense, a run of results
// for the innermost open elements, a result by ID; numbers unwrapped from
// the sync before it; sequence gaps and damaged frames counted.
TEST(LinkFrames, TheClientDecodesCyclesRunsAndCountsLoss) {
  FakeLine line;
  host::LinkClient c(line);
  std::vector<host::LinkCycle> got;
  c.onCycle = [&](const host::LinkCycle& cy) { got.push_back(cy); };
  line.frame(sync(0, 70000));
  std::vector<uint8_t> f = {fwlink::kCycle, 1, static_cast<uint8_t>(70000 & 0xFF), static_cast<uint8_t>((70000 >> 8) & 0xFF),
                            0x10, 0x00, 2};
  auto put = [&f](uint32_t v) {
    uint8_t b[5];
    f.insert(f.end(), b, fwlink::putVarint(b, v));
  };
  put(fwlink::executedToken(1));
  put(fwlink::senseToken(27));
  put(fwlink::zigzag(-300));
  put(fwlink::executedToken(105));
  put(fwlink::executedToken(200));
  put(fwlink::resultRunToken(2, 1));     // in-progress 200, then 105
  put(fwlink::resultToken(1, 0));        // success 1, by ID
  line.frame(f);
  line.frame({fwlink::kReply, 2, fwlink::kReplyOk, 'h', 'i'});
  const host::LinkReply r = c.command("!hello");
  EXPECT_EQ(line.written, "!hello\n");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.text, "hi");
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].cycle, 70000u);
  EXPECT_DOUBLE_EQ(got[0].time, 0x10 * 16 * 4e-6);
  EXPECT_EQ(host::traceLines(got[0], 70000),
            (std::vector<std::string>{"cycle 1", "event executed 1", "event sense 27 -300", "event executed 105",
                                      "event executed 200", "event in-progress 200", "event in-progress 105",
                                      "event success 1", "result P"}));
  // Sequence 9 after 2: six frames lost. A damaged frame: one bad.
  line.frame({fwlink::kNotice, 9, 's'});
  std::vector<uint8_t> bad = encode({fwlink::kNotice, 10, 'x'});
  bad[1] ^= 1;
  line.in.insert(line.in.end(), bad.begin(), bad.end());
  // A run longer than what is open is a bad frame too, not a crash.
  line.frame({fwlink::kCycle, 11, 0x71, 0x11, 0x20, 0x00, 1, static_cast<uint8_t>(fwlink::resultRunToken(3, 0))});
  c.pump(0.01);
  EXPECT_EQ(c.counters().lostFrames, 7u);  // 3..8, and the damaged 10
  EXPECT_EQ(c.counters().badFrames, 2u);
  EXPECT_EQ(got.size(), 1u);
}

TEST(LinkFrames, RefusalsAndProblemsInWords) {
  EXPECT_EQ(host::explainRefusal("refused 5 1 5", "A A 300 1 0"), "out of range (field 1, column 5): A A 300 1 0");
  EXPECT_EQ(host::explainRefusal("refused 7 0 1 slot 2800", "R I 9 9 9 9 9 9"),
            "no room: a plan slot holds 2800 bytes: R I 9 9 9 9 9 9");
  EXPECT_EQ(host::explainRefusal("not well formed p 1 5 50 2 99 p 0 0 0 0 0", ""),
            "not well formed: missing child, Drive 50 field 2 (99); no drive");
  EXPECT_EQ(host::planCommandLines("// x\nPLAN  A A 1\t2 3 // c\n\nPELEM a=1\nRSENSE s=2\n"),
            (std::vector<std::string>{"PLAN A A 1 2 3"}));
}
