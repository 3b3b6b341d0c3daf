// Plan diagrams for people: `instinct draw`. The plan hierarchy as Graphviz
// DOT (drives in priority order, competences with their CEs in priority
// groups, action patterns with their APEs in order, releasers on the
// elements), rendered to SVG or PNG by the Graphviz library; with the
// counts of a run, a coverage map of it.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "instinct/host/plan_desc.h"

namespace instinct::host {

// What one element did in a run (from its monitor events, SPEC §10).
struct ElementCounts {
  uint64_t executed = 0, success = 0, inProgress = 0, fail = 0, error = 0;
};

struct Coverage {
  std::string scenario;  // shown in the legend
  uint64_t cycles = 0;
  std::map<uint32_t, ElementCounts> counts;  // by element ID; absent = never ran
  // Reads the event lines of a canonical trace run with events on.
  void addTraceLine(const std::string& line);
};

struct DrawOptions {
  std::string title;                  // the graph's label, e.g. the plan file
  const Coverage* coverage = nullptr;  // colour by what ran
};

// The plan as Graphviz DOT.
std::string planDot(const PlanDesc& plan, const Names& names, const DrawOptions& options);

// Lays DOT out with dot and renders it ("svg", "png", ...); false with a
// message when Graphviz cannot.
bool renderDot(const std::string& dot, const std::string& format, std::string& out, std::string& error);

// "Sonar < 50, h 10": a releaser for a person.
std::string releaserText(const Names& names, int32_t senseID, int32_t comparator, int32_t value, int32_t hysteresis,
                         int32_t flex);

}  // namespace instinct::host
