// One run of `instinct bench` on a simulated AVR, and the figures of it that
// the release gate holds a release to.
#pragma once
#include <string>
#include <vector>

#include "json_file.h"

namespace instinct::report {

struct BenchSpec {
  std::string plan;  // paths as given to `instinct bench`
  std::vector<std::string> scenarios;
  std::string target;  // atmega2560 or atmega328p
  std::string engine;  // core (plan built in RAM from text) or image
  int ids = 8;
  bool lenient = false;  // --lenient: refused plan lines skipped, as the 2016 robot did

  std::vector<std::string> command(const std::string& instinct) const;
  std::string key() const;  // equal for runs that measure the same thing
};

struct BenchRun {
  bool ok = false;
  std::string error;  // why not ok: the bench's own message
  json bench;         // its --format json output (null when it failed)
  std::vector<std::string> command;
  double seconds = 0;
};

BenchRun runBench(const std::string& instinct, const BenchSpec& spec);

// The deterministic figures the gate compares (simavr counts are exact, the
// sizes are the build's): name and meaning, in the order they are printed.
struct GatedFigure {
  const char* name;
  const char* meaning;
};
const std::vector<GatedFigure>& gatedFigures();
bool isGatedFigure(const std::string& name);
// {name: value} for every gated figure; a value the bench did not give is null.
json gatedValues(const json& bench);

}  // namespace instinct::report
