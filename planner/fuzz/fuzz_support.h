// Shared by the fuzz harnesses (planner/fuzz, cli/fuzz): the world a fuzzed
// plan runs in, and the failure that libFuzzer records as a crash.
//
// A harness is one LLVMFuzzerTestOneInput. Built with clang and
// -fsanitize=fuzzer it is a fuzzer; built with replay_main.cpp it replays
// files (the regression corpus) in the ordinary test suite, ASan included.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "instinct/engine.h"

namespace instinct::fuzz {

// An invariant the input broke: print why and abort, which libFuzzer (and
// the replay) reports as a crash with this input.
[[noreturn]] inline void broken(const char* what, const char* detail = "") {
  std::fprintf(stderr, "fuzz invariant broken: %s %s\n", what, detail);
  std::abort();
}
#define INSTINCT_FUZZ_EXPECT(cond, what) \
  do {                                   \
    if (!(cond)) ::instinct::fuzz::broken(what, #cond); \
  } while (0)

// A world whose answers follow from the IDs and a step count only, so a run
// is the same every time: senses change every few cycles, actions succeed,
// fail or stay in progress.
struct World {
  uint32_t step = 0;
  uint64_t calls = 0;
  static uint32_t mix(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    return x ^ (x >> 16);
  }
  Env env() {
    Env e;
    e.context = this;
    e.readSense = [](void* c, uint16_t id) -> int16_t {
      World& w = *static_cast<World*>(c);
      ++w.calls;
      return static_cast<int16_t>(mix(id * 131u + w.step / 3u) % 2001u) - 1000;
    };
    e.executeAction = [](void* c, uint16_t id, int16_t value, bool) -> Status {
      World& w = *static_cast<World*>(c);
      ++w.calls;
      return static_cast<Status>(mix(id * 7u + static_cast<uint16_t>(value) + w.step) % 3u);
    };
    return e;
  }
};

// Runs `cycles` plan cycles of any planner type, with timers between them;
// returns the statuses, so two runs can be compared.
template <class P>
std::vector<Status> runCycles(P& planner, World& world, int cycles) {
  std::vector<Status> out;
  for (int i = 0; i < cycles; ++i) {
    ++world.step;
    out.push_back(planner.runPlan());
    if (i % 4 == 3) planner.processTimers(static_cast<uint16_t>(1 + world.step % 5));
  }
  return out;
}

// An input: its mode byte, which the harness documents, and the rest. The
// mode byte is there only when the first byte is 0x01..0x0F, which no plan
// text, scenario, image ('I') or drawing (gzip 0x1F, XML '<') starts with:
// every real file is a seed as it is, read in the default mode.
struct Input {
  uint8_t mode;
  const uint8_t* data;
  size_t size;
  std::string text() const { return std::string(reinterpret_cast<const char*>(data), size); }
};
inline Input withMode(const uint8_t* data, size_t size, uint8_t defaultMode) {
  if (size && data[0] >= 0x01 && data[0] <= 0x0F) return Input{data[0], data + 1, size - 1};
  return Input{defaultMode, data, size};
}

// The lines of a text, without their line ends.
inline std::vector<std::string> splitLines(const uint8_t* data, size_t size) {
  std::vector<std::string> lines;
  std::string line;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line.push_back(static_cast<char>(data[i]));
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace instinct::fuzz
