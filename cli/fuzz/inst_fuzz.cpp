// Fuzzes the `.inst` loader with its names lines (host/plan_file.h), strict
// and lenient, over a planner that already runs a plan.
//
// Input: the file, after an optional mode byte (fuzz_support.h; bit 0:
// 16-bit IDs; bit 1: lenient).
// Invariants: a refused file leaves the running plan, its names and its state
// exactly as a twin that never saw the file; every error names the file and
// a line of it; an accepted plan runs.
#include <algorithm>

#include "fuzz_support.h"
#include "instinct/host/plan_file.h"

namespace {

using namespace instinct;

const char kKnownPlan[] =
    "R C\nR I 1 2 1 2 2 3\nA A 1 10 5\nA A 2 11 -3\nA A 3 12 0\nA P 4\nA L 5 4 1 1\nA L 6 4 2 2\n"
    "A C 7 1\nA E 8 7 4 2 1 20 2 50 5 0\nA E 9 7 3 1 0 21 4 0 0 0\n"
    "A D 10 7 200 0 22 3 10 3 2 0 0 0\nA D 11 2 100 2 0 4 0 0 0 1 2 1\nPELEM Go=10\nRSENSE Light=22\n";

template <class Id>
struct Running {
  fuzz::World world;
  host::HostPlanner<Id> planner;
  Running() {
    planner.setEnv(world.env());
    host::Diagnostics d;
    if (!planner.loadText(kKnownPlan, "known.inst", false, d)) fuzz::broken("the known plan is refused");
    fuzz::runCycles(planner, world, 5);
  }
};

template <class Id>
void load(const std::string& text, bool lenient) {
  Running<Id> run, twin;
  host::Diagnostics diags;
  const bool ok = run.planner.loadText(text, "fuzz.inst", lenient, diags);
  const size_t lines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  for (const host::Diagnostic& d : diags) {
    INSTINCT_FUZZ_EXPECT(d.file == "fuzz.inst", "a diagnostic names another file");
    INSTINCT_FUZZ_EXPECT(d.line >= 0 && static_cast<size_t>(d.line) <= lines, "a diagnostic names no line of the file");
    INSTINCT_FUZZ_EXPECT(!d.message.empty(), "a diagnostic says nothing");
  }
  if (ok) {
    INSTINCT_FUZZ_EXPECT(!host::hasErrors(diags), "a plan loaded with errors");
    fuzz::runCycles(run.planner, run.world, 24);
    return;
  }
  INSTINCT_FUZZ_EXPECT(host::hasErrors(diags), "a file was refused without an error");
  INSTINCT_FUZZ_EXPECT(run.planner.names().elements == twin.planner.names().elements &&
                           run.planner.names().senses == twin.planner.names().senses,
                       "a refused file changed the names");
  const std::vector<Status> a = fuzz::runCycles(run.planner, run.world, 16);
  const std::vector<Status> b = fuzz::runCycles(twin.planner, twin.world, 16);
  INSTINCT_FUZZ_EXPECT(a == b, "a refused file changed the running plan");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fuzz::Input in = fuzz::withMode(data, size, 0);
  if (in.mode & 1)
    load<uint16_t>(in.text(), in.mode & 2);
  else
    load<uint8_t>(in.text(), in.mode & 2);
  return 0;
}
