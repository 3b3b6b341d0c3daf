// Scenarios (SPEC §13): what the world answers and when the planner cycles.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "instinct/host/diagnostic.h"
#include "instinct/types.h"

namespace instinct::host {

struct Directive {
  enum Type { Sense, Action, Timers, Cycle } type = Cycle;
  uint32_t a = 0;  // sense ID, action ID, timer units or cycle count
  int32_t b = 0;   // sense value or action status
  int line = 0;
};

struct Scenario {
  std::vector<Directive> directives;
  uint64_t cycles() const;  // plan cycles it runs in all
};

// Parses a whole scenario; on any bad directive, reports it with its line
// and returns false (nothing may run).
bool parseScenario(const std::string& text, const std::string& fileName, int idBits, Scenario& out,
                   Diagnostics& diags);
bool loadScenarioFile(const std::string& path, int idBits, Scenario& out, Diagnostics& diags);

}  // namespace instinct::host
