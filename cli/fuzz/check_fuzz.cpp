// Fuzzes the front end of `instinct check` (host/check.h: checkPlan), with
// and without a names file.
//
// Input: the plan, after an optional mode byte (fuzz_support.h; bit 0:
// 16-bit IDs; bit 1: lenient; bit 2: the text after the first NUL byte is a
// names file). Invariants: every finding carries a known rule, the file it
// is about, a line of that file and a message.
#include <algorithm>

#include "fuzz_support.h"
#include "instinct/host/check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace instinct;
  const fuzz::Input in = fuzz::withMode(data, size, 0);
  std::string text = in.text();
  host::CheckRequest rq;
  rq.planFile = "fuzz.inst";
  rq.idBits = in.mode & 1 ? 16 : 8;
  rq.lenient = in.mode & 2;
  rq.pathLimit = 2000;  // the guard analysis is exponential by design; keep an input quick
  const size_t nul = text.find('\0');
  if ((in.mode & 4) && nul != std::string::npos) {
    rq.namesFile = "fuzz-names.inst";
    rq.namesText = text.substr(nul + 1);
    text.resize(nul);
  }
  rq.planText = text;
  const auto linesOf = [](const std::string& t) { return static_cast<int>(std::count(t.begin(), t.end(), '\n')) + 1; };
  const std::vector<host::Finding> findings = host::checkPlan(rq);
  for (const host::Finding& f : findings) {
    INSTINCT_FUZZ_EXPECT(host::findCheckRule(f.rule) != nullptr, "a finding under no rule");
    INSTINCT_FUZZ_EXPECT(f.file == rq.planFile || f.file == rq.namesFile, "a finding about another file");
    const int lines = linesOf(f.file == rq.planFile ? rq.planText : rq.namesText);
    INSTINCT_FUZZ_EXPECT(f.line >= 0 && f.line <= lines, "a finding at no line of its file");
    INSTINCT_FUZZ_EXPECT(!f.message.empty(), "a finding says nothing");
  }
  return 0;
}
