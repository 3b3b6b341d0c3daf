// instinct check --target atmega2560|atmega328p: the bounds that depend on
// the target, from the bench firmware that the build made for it:
//
//   - the worst-case stack of a plan cycle, from the frames -fstack-usage
//     gave the linked firmware and the calls in its link-time assembly
//     (host/stack_usage.h);
//   - the step costs of a plan cycle (host::StepCosts), measured in simavr
//     on calibration plans written here, and from them the worst-case CPU
//     cycles of one plan cycle of this plan outside the callbacks, and the
//     plan rate that guarantees at 16 MHz.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "instinct/host/check.h"
#include "instinct/host/stack_usage.h"

namespace instinct::cli {

struct CalibrationPoint {
  std::string series;   // "drive/interrupted", ...
  size_t size = 0;      // the series' parameter (drives, CEs, depth)
  size_t cycle = 0;     // which plan cycle of the run (from 0)
  host::CycleWork work;  // its step counts
  uint64_t measured = 0; // its net CPU cycles in simavr
};

struct TargetBounds {
  std::string target;   // atmega2560, atmega328p
  std::string engine = "core";  // core: the plan built in RAM from its text; image: its binary image in flash
  std::string error;    // empty when both bounds are known
  std::string firmware; // the ELF measured
  host::StackBound stack;
  int maxDepth = 0;     // the firmware's INSTINCT_MAX_DEPTH: it refuses a plan nested deeper
  bool costsKnown = false;
  host::StepCosts costs;
  std::vector<CalibrationPoint> calibration;
  host::CycleWork work;  // the plan's worst cycle
  uint64_t cycles = 0;   // its cost
  uint32_t frequency = 16000000;
  double rate() const { return cycles ? static_cast<double>(frequency) / static_cast<double>(cycles) : 0; }

  // measureTarget: the bench firmware under scenarios, against the bounds.
  std::string measureError;      // empty when measured
  size_t measuredScenarios = 0;
  uint64_t measuredCycles = 0;    // plan cycles run
  uint64_t maxCycles = 0;         // the costliest, outside the callbacks, monitor off
  uint32_t maxStack = 0;          // the deepest, monitor off and (first scenario) on
};

// Whether this build can measure AVR targets (the simavr harness is in).
bool haveAvrTargets();

// The bounds of `plan` on `target` with `ids`-bit IDs, from the bench
// firmware in firmwareDir (bench-ram-id<ids>-<target>.elf, or with engine
// "image" bench-image-...).
TargetBounds targetBounds(const host::PlanDesc& plan, const std::string& target, const std::string& engine, int ids,
                          const std::string& firmwareDir);

// Runs the plan (given as its text) under each scenario on the bench
// firmware of t, monitor off, and the first with every event on too, for
// the stack; fills t's measured figures.
void measureTarget(TargetBounds& t, const std::string& planText, int ids, const std::vector<host::Scenario>& scenarios);

}  // namespace instinct::cli
