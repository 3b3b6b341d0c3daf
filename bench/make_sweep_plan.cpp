// make_sweep_plan: writes a sweep plan (bench/plan_gen.h) or its scenario.
//
//   make_sweep_plan --shape path|worst --elements N [--scenario] > file
#include <cstdlib>
#include <iostream>
#include <string>

#include "plan_gen.h"

namespace {

int usage() {
  std::cerr << "usage: make_sweep_plan --shape path|worst --elements N [--scenario]\n"
               "  writes the sweep plan of N elements (10..65535; 16-bit IDs above 255) to standard output,\n"
               "  or with --scenario the scenario the benchmarks run it under\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  instinct::bench::Shape shape = instinct::bench::Shape::Path;
  bool haveShape = false, scenario = false;
  long elements = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // Accept both "--flag value" and "--flag=value".
    std::string value;
    auto takes = [&](const std::string& name) {
      if (a == name && i + 1 < argc) {
        value = argv[++i];
        return true;
      }
      if (a.compare(0, name.size() + 1, name + "=") == 0) {
        value = a.substr(name.size() + 1);
        return true;
      }
      return false;
    };
    if (takes("--shape")) {
      if (!instinct::bench::parseShape(value, shape)) return usage();
      haveShape = true;
    } else if (takes("--elements")) {
      char* end = nullptr;
      elements = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end) return usage();
    } else if (a == "--scenario") {
      scenario = true;
    } else {
      return usage();
    }
  }
  if (scenario) {
    std::cout << instinct::bench::sweepScenarioText();
    return 0;
  }
  if (!haveShape || elements < static_cast<long>(instinct::bench::kMinSweepElements) ||
      elements > static_cast<long>(instinct::bench::kMaxSweepElements))
    return usage();
  const instinct::bench::SweepPlan plan = instinct::bench::makeSweepPlan(shape, static_cast<uint32_t>(elements));
  std::cout << plan.text;
  std::cerr << "make_sweep_plan: " << plan.elements << " elements, " << plan.drives << " drives, " << plan.idBits
            << "-bit IDs (instinct run --ids " << plan.idBits << ")\n";
  return 0;
}
