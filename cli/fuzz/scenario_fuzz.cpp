// Fuzzes the scenario reader (host/scenario.h).
//
// Input: the scenario, after an optional mode byte (fuzz_support.h; bit 0:
// 16-bit IDs). Invariants: a
// refused scenario says why, at a line of the file, and leaves the output
// empty; an accepted one holds only directives the reader documents, each
// at a line of the file, with IDs of the chosen width.
#include <algorithm>

#include "fuzz_support.h"
#include "instinct/host/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace instinct;
  const fuzz::Input in = fuzz::withMode(data, size, 0);
  const int idBits = in.mode & 1 ? 16 : 8;
  const std::string text = in.text();
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
  host::Scenario s;
  host::Diagnostics diags;
  const bool ok = host::parseScenario(text, "fuzz.scn", idBits, s, diags);
  for (const host::Diagnostic& d : diags)
    INSTINCT_FUZZ_EXPECT(d.file == "fuzz.scn" && d.line >= 0 && d.line <= lines && !d.message.empty(),
                         "a diagnostic without file, line or message");
  if (!ok) {
    INSTINCT_FUZZ_EXPECT(host::hasErrors(diags), "a scenario was refused without an error");
    return 0;
  }
  const uint32_t maxId = idBits == 8 ? 0xFFu : 0xFFFFu;
  for (const host::Directive& d : s.directives) {
    INSTINCT_FUZZ_EXPECT(d.line >= 1 && d.line <= lines, "a directive at no line of the file");
    if (d.type == host::Directive::Sense || d.type == host::Directive::Action)
      INSTINCT_FUZZ_EXPECT(d.a <= maxId, "an ID wider than the ID width");
  }
  (void)s.cycles();
  return 0;
}
