// The robot link's wire format (robot.cpp and the host's `instinct link`):
// plain C++ with no library, so that the firmware and the host include the
// same encoder and the host's decoder is tested against it.
//
// Host to robot: text lines (at most fwproto::kLineMax characters, then
// '\n'), each answered by exactly one reply frame, in order:
//   SPEC §11 commands   D, S, I and M go to the running plan; R and A only
//                       inside an upload, where every command goes to the
//                       plan being uploaded
//   !upload             start an upload into the slot that is not running
//   !commit             check the upload (SPEC §12); if it is well formed it
//                       runs from the next plan cycle on, else it is dropped
//                       and the old plan keeps running
//   !abort              drop the upload
//   !run, !stop         run at the plan rate / stop after the cycle under way
//   !step K             run K cycles at the plan rate, then stop ("stopped")
//   !rate HZ            plan cycles a second (1..kMaxRate)
//   !mon FLAGS          global monitor flags (SPEC §10 bits, 0..63) of the
//                       running plan and of every plan committed later
//   !clock MS           processTimers(1) every MS ms while running (0: never)
//   !tick N             processTimers(N) now
//   !status             cycle, rate, running, events sent and dropped ...
//   !hello              what this firmware is
//   anything else that starts with '!' goes to the board (board.h), e.g. the
//   scenario board's world: !world NS NA, !ws ID, !wa ID, !s ID V, !a ID S
//
// Robot to host: frames. A frame is a payload, then its CRC-8, COBS-encoded
// (no zero byte inside) and ended by a zero byte, so that the host finds the
// next frame after any damage. The payload's first byte is its type, the
// second a sequence number (one more per frame sent, mod 256) so that a frame
// lost on the line shows. Numbers are little-endian.
//   'C' cycle      seq, cycle (low 16 bits), time (low 16 bits, 64 us units),
//                  runPlan's result (8 bits, data bits included), then the
//                  cycle's monitor events in order, each a token varint(x):
//                    x = id << 1              executed (id: the element's ID)
//                    x = senseID << 2 | 1     sense, then zigzag varint(value)
//                    x = (n - 1) << 5 | k << 3 | 3
//                                             result k (0 success, 1 in-progress,
//                                             2 fail, 3 error) of the innermost
//                                             open element, and of the n - 1
//                                             open ones around it, innermost first
//                    x = id << 5 | k << 3 | 7 result k of element id
//                  An element is open from its executed event to its result.
//                  The engine's results come innermost first, often several
//                  alike (a success climbing up as in-progress), so most take
//                  one byte for them all; the encoder and the decoder keep the
//                  same stack of open elements (kOpenMax deep, empty at a
//                  cycle's start).
//   'D' cycle whose events were dropped: as 'C' (no events), then
//                  varint(events dropped in this cycle)
//   'S' sync       seq, cycle (32 bits), time (32 bits, 4 us units), events
//                  dropped (32), cycles whose frame was dropped outright (32),
//                  plan rate (16): before the first cycle frame after a start,
//                  every 256 cycles, and whenever a cycle's 16-bit time could
//                  have wrapped; the host unwraps cycle frames from it
//   'R' reply      seq, code (0 OK, 1 error), text: the command's output line,
//                  or why it was refused
//   'N' notice     seq, text: unasked news ("stopped CYCLE", "hello ...")
// A varint is 7 bits a byte, low first, the top bit set on all but the last;
// zigzag maps 0, -1, 1, -2 ... to 0, 1, 2, 3 ...
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace fwlink {

constexpr uint8_t kCycle = 'C', kCycleDropped = 'D', kSync = 'S', kReply = 'R', kNotice = 'N';
constexpr uint8_t kReplyOk = 0, kReplyError = 1;
constexpr uint32_t kDefaultBaud = 115200;
constexpr uint16_t kMaxRate = 2000;
// Timer ticks (Timer1, clk/64 at 16 MHz): 4 us; a cycle frame's time is in
// units of 16 ticks.
constexpr uint32_t kTickNs = 4000;
constexpr uint8_t kCycleTimeShift = 4;
constexpr uint16_t kSyncEvery = 256;
// A cycle frame's fixed part: type, seq, cycle, time, result.
constexpr uint8_t kCycleHeader = 7;
// Open elements the event encoder keeps (more than any path holds: drive,
// competence and CE pairs, pattern and APE, action).
constexpr uint8_t kOpenMax = 40;
// Token kinds.
constexpr uint32_t executedToken(uint32_t id) { return id << 1; }
constexpr uint32_t senseToken(uint32_t senseId) { return senseId << 2 | 1u; }
constexpr uint32_t resultRunToken(uint8_t n, uint8_t k) {
  return static_cast<uint32_t>(n - 1u) << 5 | static_cast<uint32_t>(k) << 3 | 3u;
}
constexpr uint32_t resultToken(uint32_t id, uint8_t k) { return id << 5 | static_cast<uint32_t>(k) << 3 | 7u; }
constexpr uint8_t kRunMax = 4;  // a run token of up to 4 results is one byte
// Bytes a payload of n bytes takes on the line: CRC, COBS code bytes, the end.
constexpr size_t lineBytes(size_t n) { return n + 1 + (n + 1) / 254 + 1 + 1; }

// CRC-8, polynomial 0x07 (CRC-8/SMBUS), by nibbles: a 16-entry table keeps
// the firmware small and costs two lookups a byte.
inline uint8_t crc8(uint8_t crc, uint8_t byte) {
  static const uint8_t kNibble[16] = {0x00, 0x07, 0x0E, 0x09, 0x1C, 0x1B, 0x12, 0x15,
                                      0x38, 0x3F, 0x36, 0x31, 0x24, 0x23, 0x2A, 0x2D};
  crc = static_cast<uint8_t>(crc ^ byte);
  crc = static_cast<uint8_t>((crc << 4) ^ kNibble[crc >> 4]);
  crc = static_cast<uint8_t>((crc << 4) ^ kNibble[crc >> 4]);
  return crc;
}
inline uint8_t crc8(const uint8_t* p, size_t n) {
  uint8_t c = 0;
  for (size_t i = 0; i < n; ++i) c = crc8(c, p[i]);
  return c;
}

// Appends varint(v) at p (at most 5 bytes); returns the end.
inline uint8_t* putVarint(uint8_t* p, uint32_t v) {
  while (v >= 0x80) {
    *p++ = static_cast<uint8_t>(v | 0x80);
    v >>= 7;
  }
  *p++ = static_cast<uint8_t>(v);
  return p;
}
inline uint32_t zigzag(int32_t v) {
  return v < 0 ? (static_cast<uint32_t>(-(v + 1)) << 1) | 1u : static_cast<uint32_t>(v) << 1;
}
inline int32_t unzigzag(uint32_t u) {
  return (u & 1u) ? -static_cast<int32_t>(u >> 1) - 1 : static_cast<int32_t>(u >> 1);
}
// Reads a varint at p, not past end; false when it is cut off or too long.
inline bool getVarint(const uint8_t*& p, const uint8_t* end, uint32_t& v) {
  v = 0;
  for (uint8_t shift = 0; p < end && shift < 35; shift = static_cast<uint8_t>(shift + 7)) {
    const uint8_t b = *p++;
    v |= static_cast<uint32_t>(b & 0x7F) << shift;
    if (!(b & 0x80)) return true;
  }
  return false;
}

// COBS-encodes payload[0..n) followed by its CRC, then the closing zero,
// handing each byte to sink(b) in order. The code byte of each run is only
// known at the run's end, so the run is scanned before it is sent: no
// buffer beyond the payload itself.
template <class Sink>
void encodeFrame(const uint8_t* payload, size_t n, Sink& sink) {
  const uint8_t crc = crc8(payload, n);
  const size_t total = n + 1;
  auto at = [&](size_t i) { return i < n ? payload[i] : crc; };
  size_t i = 0;
  for (;;) {
    // The run from i: up to 254 non-zero bytes, ended by a zero or the end.
    size_t j = i;
    while (j < total && j - i < 254 && at(j) != 0) ++j;
    const bool full = j - i == 254;  // code 0xFF: no zero implied after it
    sink(static_cast<uint8_t>(j - i + 1));
    for (size_t k = i; k < j; ++k) sink(at(k));
    if (j == total) break;
    i = full ? j : j + 1;  // else the zero at j is what the code byte implies
  }
  sink(0);
}

// Decodes one COBS frame (without its closing zero) into out; the payload's
// length without the CRC, or -1 when the frame is malformed or its CRC is
// wrong. out needs n bytes.
inline int decodeFrame(const uint8_t* in, size_t n, uint8_t* out) {
  size_t o = 0, i = 0;
  while (i < n) {
    const uint8_t code = in[i++];
    if (code == 0 || i + code - 1 > n) return -1;
    for (uint8_t k = 1; k < code; ++k) out[o++] = in[i++];
    if (code < 0xFF && i < n) out[o++] = 0;
  }
  if (o < 1) return -1;
  const size_t len = o - 1;
  if (crc8(out, len) != out[len]) return -1;
  return static_cast<int>(len);
}

}  // namespace fwlink
