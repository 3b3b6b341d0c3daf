#include "instinct/host/scenario.h"

#include <sstream>

namespace instinct::host {

uint64_t Scenario::cycles() const {
  uint64_t n = 0;
  for (const Directive& d : directives)
    if (d.type == Directive::Cycle) n += d.a;
  return n;
}

namespace {

bool parseInt(const std::string& s, int64_t& v) {
  size_t i = 0;
  const bool neg = !s.empty() && s[0] == '-';
  if (neg) i = 1;
  if (i == s.size()) return false;
  uint64_t x = 0;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    if (x < (1ull << 40)) x = x * 10 + static_cast<uint64_t>(s[i] - '0');
  }
  v = neg ? -static_cast<int64_t>(x) : static_cast<int64_t>(x);
  return true;
}

}  // namespace

bool parseScenario(const std::string& text, const std::string& file, int idBits, Scenario& out, Diagnostics& diags) {
  out.directives.clear();
  const size_t before = diags.size();
  const int64_t maxId = idBits == 8 ? 0xFF : 0xFFFF;
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string line = raw.substr(0, raw.find('#'));
    std::istringstream ws(line);
    std::vector<std::string> w;
    for (std::string x; ws >> x;) w.push_back(x);
    if (w.empty()) continue;
    auto bad = [&](const std::string& m) { diags.push_back({file, lineNo, 0, w[0] + ": " + m, false}); };
    Directive d;
    d.line = lineNo;
    int64_t a = 0, b = 0;
    if (w[0] == "sense") {
      if (w.size() != 3) { bad("expected 'sense ID VALUE'"); continue; }
      if (!parseInt(w[1], a) || a < 0 || a > maxId) { bad("sense ID " + w[1] + " does not fit an " + std::to_string(idBits) + "-bit ID"); continue; }
      if (!parseInt(w[2], b) || b < -32768 || b > 32767) { bad("value " + w[2] + " does not fit a signed 16-bit number"); continue; }
      d.type = Directive::Sense;
    } else if (w[0] == "action") {
      if (w.size() != 3) { bad("expected 'action ID S|F|P|E'"); continue; }
      if (!parseInt(w[1], a) || a < 0 || a > maxId) { bad("action ID " + w[1] + " does not fit an " + std::to_string(idBits) + "-bit ID"); continue; }
      const std::string& s = w[2];
      if (s == "S") b = SUCCESS;
      else if (s == "F") b = FAIL;
      else if (s == "P") b = IN_PROGRESS;
      else if (s == "E") b = ERROR;
      else { bad("result '" + s + "' is not one of S F P E"); continue; }
      d.type = Directive::Action;
    } else if (w[0] == "timers") {
      if (w.size() != 2) { bad("expected 'timers N'"); continue; }
      if (!parseInt(w[1], a) || a < 0 || a > 65535) { bad("N " + w[1] + " is not 0..65535"); continue; }
      d.type = Directive::Timers;
    } else if (w[0] == "cycle") {
      if (w.size() > 2) { bad("expected 'cycle [K]'"); continue; }
      a = 1;
      if (w.size() == 2 && (!parseInt(w[1], a) || a < 0 || a > 4294967295LL)) { bad("K " + w[1] + " is not 0..4294967295"); continue; }
      d.type = Directive::Cycle;
    } else {
      diags.push_back({file, lineNo, 0, "unknown directive '" + w[0] + "' (sense, action, timers, cycle)", false});
      continue;
    }
    d.a = static_cast<uint32_t>(a);
    d.b = static_cast<int32_t>(b);
    out.directives.push_back(d);
  }
  return diags.size() == before;
}

bool loadScenarioFile(const std::string& path, int idBits, Scenario& out, Diagnostics& diags) {
  std::string text;
  if (!readFile(path, text, diags)) return false;
  return parseScenario(text, path, idBits, out, diags);
}

}  // namespace instinct::host
