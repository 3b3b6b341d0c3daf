// Fuzzes the text command interpreter (commands.h) with whole command
// streams, one line at a time, on a RAM planner.
//
// Input: the command lines, after an optional mode byte (fuzz_support.h;
// bit 0: 16-bit IDs; bits 1-3: the buffer size, 7 by default). Invariants: a
// refused command changes nothing: not a byte of the planner, nor of its
// buffer but the kinds' free records (runCommand parses an `A` command into
// the next one before accepting it); a plan that checks well formed runs
// (under ASan and UBSan) without touching memory outside its buffer.
#include <algorithm>
#include <cstring>
#include <memory>

#include "fuzz_support.h"
#include "instinct/commands.h"

namespace {

using namespace instinct;

template <class Id>
void runStream(uint8_t mode, const std::vector<std::string>& lines) {
  fuzz::World world;
  // Buffer sizes from too small for any plan to room for a large one.
  static const size_t kSizes[8] = {0, 16, 64, 200, 512, 1500, 4096, 20000};
  const size_t size = kSizes[(mode >> 1) & 7];
  // Exactly `size` bytes on the heap, so ASan sees a byte past the end.
  std::unique_ptr<uint8_t[]> buffer(new uint8_t[size ? size : 1]());
  PlannerConfig<Id> cfg;
  cfg.buffer = buffer.get();
  cfg.bufferSize = size;
  cfg.env = world.env();
  Planner<Id> planner(cfg);
  Output out;
  out.line = [](void*, const char* text, uint8_t n) {
    if (n > 96) fuzz::broken("reply longer than its buffer");
    (void)text;
  };
  std::vector<uint8_t> before(size), beforeObject(sizeof planner);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    std::copy(buffer.get(), buffer.get() + size, before.begin());
    std::memcpy(beforeObject.data(), static_cast<const void*>(&planner), sizeof planner);
    const CommandResult r = runCommand(planner, line.data(), line.size(), &out);
    if (!r.ok()) {
      // The kinds' free records (past each count) hold nothing: runCommand
      // parses an `A` command into the next one before it is accepted.
      std::vector<std::pair<size_t, size_t>> free;
      for (uint8_t k = 0; k < kKinds; ++k) {
        const size_t rs = RecordSize<Id>::at(static_cast<Kind>(k));
        const uint8_t* b = planner.view().base[k];
        if (b) free.push_back({(b - buffer.get()) + planner.counts().n[k] * rs, (b - buffer.get()) + planner.capacity().n[k] * rs});
      }
      std::sort(free.begin(), free.end());
      bool same = true;
      size_t at = 0;
      for (const auto& [from, to] : free) {
        const size_t upTo = std::min(from, size);
        if (upTo > at) same = same && std::equal(before.begin() + at, before.begin() + upTo, buffer.get() + at);
        at = std::max(at, std::min(to, size));
      }
      same = same && std::equal(before.begin() + at, before.end(), buffer.get() + at);
      INSTINCT_FUZZ_EXPECT(same, "a refused command changed the plan buffer outside its free records");
      INSTINCT_FUZZ_EXPECT(std::memcmp(beforeObject.data(), static_cast<const void*>(&planner), sizeof planner) == 0,
                           "a refused command changed the planner");
      INSTINCT_FUZZ_EXPECT(r.column <= line.size() + 1, "a refusal's column is past the end of the line");
    }
    // Now and then a plan cycle, as a robot interleaves uploads and cycles.
    if (i % 16 == 15) fuzz::runCycles(planner, world, 2);
  }
  if (planner.check()) {
    INSTINCT_FUZZ_EXPECT(planner.nestingLevels() >= 1 && planner.nestingLevels() <= INSTINCT_MAX_DEPTH + 1,
                         "nesting levels out of range");
    fuzz::runCycles(planner, world, 24);
  } else {
    INSTINCT_FUZZ_EXPECT(planner.runPlan() == ERROR, "a plan that is not well formed ran");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fuzz::Input in = fuzz::withMode(data, size, 0x0E);
  const std::vector<std::string> lines = fuzz::splitLines(in.data, in.size);
  if (in.mode & 1)
    runStream<uint16_t>(in.mode, lines);
  else
    runStream<uint8_t>(in.mode, lines);
  return 0;
}
