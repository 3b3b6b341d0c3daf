// Numbers as the report prints them.
#pragma once
#include <string>

namespace instinct::report {

// 12984 -> "12,984"; 1807.5 with 1 decimal -> "1,807.5"; NaN -> "-".
std::string fmtNum(double x, int decimals = 0);
// 65000 -> "65k", 1500000 -> "1.5M": axis ticks.
std::string fmtShort(double x);
// Text safe inside XML/SVG.
std::string xmlEscape(const std::string& s);

}  // namespace instinct::report
