// Fuzzes the Dia importer (host/dia.h): gzip-compressed or plain XML.
//
// Input: the drawing's bytes, after an optional mode byte (fuzz_support.h;
// bit 0: lenient).
// Invariants: a refused drawing says why and gives no text; an accepted one
// gives plan text with a source line for each of its lines, text the
// `.inst` loader then reads without crashing.
#include <algorithm>

#include "fuzz_support.h"
#include "instinct/host/dia.h"
#include "instinct/host/plan_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace instinct;
  const fuzz::Input in = fuzz::withMode(data, size, 0);
  const bool lenient = in.mode & 1;
  const std::string bytes = in.text();
  std::string text;
  host::Diagnostics diags;
  std::vector<int> sourceLines;
  const bool ok = host::importDia(bytes, "fuzz.dia", lenient, text, diags, &sourceLines);
  for (const host::Diagnostic& d : diags) INSTINCT_FUZZ_EXPECT(!d.message.empty(), "a diagnostic says nothing");
  if (!ok) {
    INSTINCT_FUZZ_EXPECT(host::hasErrors(diags), "a drawing was refused without an error");
    INSTINCT_FUZZ_EXPECT(text.empty(), "a refused drawing gave text");
    return 0;
  }
  const size_t lines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
  INSTINCT_FUZZ_EXPECT(sourceLines.size() >= lines, "an imported line without its source line");
  fuzz::World world;
  host::HostPlanner<uint16_t> planner;
  planner.setEnv(world.env());
  host::Diagnostics loadDiags;
  if (planner.loadText(text, "fuzz.dia", lenient, loadDiags)) fuzz::runCycles(planner, world, 8);
  return 0;
}
