#include "instinct/host/scenario.h"

#include <algorithm>
#include <cctype>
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
  const std::string idWidth = std::string(idBits == 8 ? "an " : "a ") + std::to_string(idBits) + "-bit ID (0.." +
                              std::to_string(maxId) + ")";
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string line = raw.substr(0, raw.find('#'));
    // Words and their 1-based columns.
    std::vector<std::string> w;
    std::vector<int> col;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      const size_t start = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > start) {
        w.push_back(line.substr(start, i - start));
        col.push_back(static_cast<int>(start + 1));
      }
    }
    if (w.empty()) continue;
    auto bad = [&](size_t word, const std::string& m) {
      diags.push_back({file, lineNo, col[std::min(word, col.size() - 1)], w[0] + ": " + m, false});
    };
    // Reads word i as a number in [lo, hi]; reports it otherwise.
    auto number = [&](size_t i, const std::string& what, int64_t lo, int64_t hi, const std::string& range,
                      int64_t& v) {
      if (!parseInt(w[i], v)) {
        bad(i, what + " '" + w[i] + "' is not a decimal number");
        return false;
      }
      if (v < lo || v > hi) {
        bad(i, what + " " + w[i] + " does not fit " + range);
        return false;
      }
      return true;
    };
    Directive d;
    d.line = lineNo;
    int64_t a = 0, b = 0;
    if (w[0] == "sense") {
      if (w.size() != 3) { bad(w.size() > 3 ? 3 : 0, "expected 'sense ID VALUE'"); continue; }
      if (!number(1, "ID", 0, maxId, idWidth, a)) continue;
      if (!number(2, "value", -32768, 32767, "a signed 16-bit number (-32768..32767)", b)) continue;
      d.type = Directive::Sense;
    } else if (w[0] == "action") {
      if (w.size() != 3) { bad(w.size() > 3 ? 3 : 0, "expected 'action ID S|F|P|E'"); continue; }
      if (!number(1, "ID", 0, maxId, idWidth, a)) continue;
      const std::string& s = w[2];
      if (s == "S") b = SUCCESS;
      else if (s == "F") b = FAIL;
      else if (s == "P") b = IN_PROGRESS;
      else if (s == "E") b = ERROR;
      else { bad(2, "result '" + s + "' is not one of S F P E"); continue; }
      d.type = Directive::Action;
    } else if (w[0] == "timers") {
      if (w.size() != 2) { bad(w.size() > 2 ? 2 : 0, "expected 'timers N'"); continue; }
      if (!number(1, "N", 0, 65535, "16 bits (0..65535)", a)) continue;
      d.type = Directive::Timers;
    } else if (w[0] == "cycle") {
      if (w.size() > 2) { bad(2, "expected 'cycle [K]'"); continue; }
      a = 1;
      if (w.size() == 2 && !number(1, "K", 0, 4294967295LL, "32 bits (0..4294967295)", a)) continue;
      d.type = Directive::Cycle;
    } else {
      diags.push_back({file, lineNo, col[0], "unknown directive '" + w[0] + "' (sense, action, timers, cycle)", false});
      continue;
    }
    d.a = static_cast<uint32_t>(a);
    d.b = static_cast<int32_t>(b);
    out.directives.push_back(d);
  }
  if (diags.size() == before) return true;
  out.directives.clear();  // nothing of a bad scenario may run
  return false;
}

bool loadScenarioFile(const std::string& path, int idBits, Scenario& out, Diagnostics& diags) {
  std::string text;
  if (!readFile(path, text, diags)) return false;
  return parseScenario(text, path, idBits, out, diags);
}

}  // namespace instinct::host
