// Fuzzes the binary plan image loader (image.h, ImagePlanner::attach).
//
// Input: the image, after an optional mode byte (fuzz_support.h; bit 0:
// 16-bit IDs; bit 1: reseal its CRC first, so that mutations get past the
// CRC to the structure and level checks). A planner runs a
// known image first. Invariants: a refused image leaves that plan running
// exactly as a twin that was never offered the image; an accepted image runs
// (under ASan and UBSan) reading only its own bytes and writing only its
// runtime buffer, both allocated to their exact sizes.
#include <memory>

#include "fuzz_support.h"
#include "instinct/commands.h"
#include "instinct/image.h"

namespace {

using namespace instinct;

const char* const kKnownPlan[] = {
    "R I 1 2 1 2 2 3", "A A 1 10 5", "A A 2 11 -3", "A A 3 12 0",
    "A P 4", "A L 5 4 1 1", "A L 6 4 2 2",
    "A C 7 1", "A E 8 7 4 2 1 20 2 50 5 0", "A E 9 7 3 1 0 21 4 0 0 0",
    "A D 10 7 200 0 22 3 10 3 2 0 0 0", "A D 11 2 100 2 0 4 0 0 0 1 2 1",
};

// The known plan's image for ID type Id.
template <class Id>
std::vector<uint8_t> knownImage() {
  static std::vector<uint8_t> buffer(4096);
  PlannerConfig<Id> cfg;
  cfg.buffer = buffer.data();
  cfg.bufferSize = buffer.size();
  Planner<Id> p(cfg);
  for (const char* line : kKnownPlan)
    if (!runCommand(p, line, std::strlen(line)).ok()) fuzz::broken("the known plan is refused", line);
  std::vector<uint8_t> image(2048);
  image.resize(writeImage(p, image.data(), image.size()));
  if (image.empty()) fuzz::broken("the known plan is not well formed");
  return image;
}

template <class Id>
struct Running {
  fuzz::World world;
  std::vector<uint8_t> image = knownImage<Id>();
  std::vector<uint8_t> rt = std::vector<uint8_t>(ImagePlanner<Id, RamMem>::runtimeBytesFor(image.data(), image.size()));
  ImagePlanner<Id, RamMem> planner{world.env()};
  Running() {
    if (!planner.attach(image.data(), image.size(), rt.data(), rt.size())) fuzz::broken("the known image is refused");
    fuzz::runCycles(planner, world, 5);
  }
};

template <class Id>
void offer(const uint8_t* data, size_t size, bool reseal) {
  Running<Id> run, twin;
  std::unique_ptr<uint8_t[]> image(new uint8_t[size ? size : 1]);
  if (size) std::memcpy(image.get(), data, size);
  Counts<Id> c;
  if (reseal && ImagePlanner<Id, RamMem>::imageCounts(image.get(), size, c)) sealImageBytes(image.get(), imageBytes(c));
  const size_t rtBytes = ImagePlanner<Id, RamMem>::runtimeBytesFor(image.get(), size);
  if (rtBytes > (1u << 20)) return;  // counts of a huge plan: nothing to learn from allocating it
  std::unique_ptr<uint8_t[]> rt(new uint8_t[rtBytes ? rtBytes : 1]);
  if (run.planner.attach(image.get(), size, rt.get(), rtBytes)) {
    fuzz::runCycles(run.planner, run.world, 24);
    return;
  }
  const std::vector<Status> a = fuzz::runCycles(run.planner, run.world, 16);
  const std::vector<Status> b = fuzz::runCycles(twin.planner, twin.world, 16);
  INSTINCT_FUZZ_EXPECT(a == b, "a refused image changed the running plan");
  INSTINCT_FUZZ_EXPECT(run.rt == twin.rt, "a refused image changed the running plan's state");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fuzz::Input in = fuzz::withMode(data, size, 0);
  if (in.mode & 1)
    offer<uint16_t>(in.data, in.size, in.mode & 2);
  else
    offer<uint8_t>(in.data, in.size, in.mode & 2);
  return 0;
}
