// Replaying the original's logs (WORLD §16.1): the world is run with the
// logged Random values and initial Mate priorities, each RandomTurn
// direction (not logged) found by search, and every event it traces is
// compared with the logged one.
#pragma once
#include <string>
#include <vector>

#include "instinct/world/trace_log.h"

namespace instinct::world {

struct ReplayResult {
  size_t robots = 0;
  uint64_t ticks = 0;
  size_t events = 0;      // logged
  size_t reproduced = 0;  // equal events, each robot's from its first
  size_t turnDraws = 0;   // RandomTurn directions the search settled
  size_t tries = 0;       // world runs the search took
  bool ok() const { return events == reproduced; }
  // The first difference, when not ok: robot, event number, both lines.
  std::string difference;
};

ReplayResult replayRun(const Plans& plans, const LoggedRun& run);

// The original's logs under ../shared/plans/robotworld/logs, in name order.
std::vector<std::string> defaultLogFiles();

}  // namespace instinct::world
