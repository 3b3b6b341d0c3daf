#include "format.h"

#include <cmath>
#include <cstdio>

namespace instinct::report {

std::string fmtNum(double x, int decimals) {
  if (std::isnan(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(x));
  std::string s(buf);
  const size_t dot = s.find('.');
  std::string whole = s.substr(0, dot), frac = dot == std::string::npos ? "" : s.substr(dot);
  for (int i = static_cast<int>(whole.size()) - 3; i > 0; i -= 3) whole.insert(static_cast<size_t>(i), ",");
  const bool negative = x < 0 && (std::stod(s) != 0);
  return (negative ? "-" : "") + whole + frac;
}

std::string fmtShort(double x) {
  const char* suffix[] = {"", "k", "M", "G"};
  int k = 0;
  double v = x;
  while (std::fabs(v) >= 1000 && k < 3) {
    v /= 1000;
    ++k;
  }
  char buf[32];
  if (std::fabs(v - std::round(v)) < 1e-9)
    std::snprintf(buf, sizeof buf, "%.0f%s", v, suffix[k]);
  else if (std::fabs(v) < 1)
    std::snprintf(buf, sizeof buf, "%.2g%s", v, suffix[k]);
  else
    std::snprintf(buf, sizeof buf, "%.1f%s", v, suffix[k]);
  return buf;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace instinct::report
