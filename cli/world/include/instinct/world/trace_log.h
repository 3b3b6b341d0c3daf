// Plan traces in the original Robot World's log format (WORLD §16.1), and
// reading the original's logs back.
//
// A line is `date time elapsed-ms type ...`: type R is a sense event
// (`senseID comparator senseValue hysteresis flex latched value`), types
// E S P F Z are executed / success / in-progress / fail / error, followed by
// the element kind (AP APE C CE D A), its name (its ID when it has none),
// its ID, executions, successes and one kind's runtime value, or for a
// Drive four (ramp counter, interval counter, runtime priority, status).
// The 2016 planner updated an element's state after emitting its event,
// so the state shown for patterns, CEs and actions is the one the element
// had when it was entered in this cycle.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "instinct/world/world.h"

namespace instinct::world {

// Formats one robot planner's monitor events (everything after the three
// time fields) and hands each line to `line`.
class LogTracer {
 public:
  LogTracer(const Core& core, const host::Names& names, std::function<void(const std::string&)> line);
  const Monitor* monitor() const { return &monitor_; }

 private:
  const Core& core_;
  const host::Names& names_;
  std::function<void(const std::string&)> line_;
  Monitor monitor_;
  // What each pattern, CE and action showed when it was entered.
  std::vector<Id> patternAtEntry_, competenceAtEntry_;
  std::vector<uint8_t> ceAtEntry_, checkAtEntry_;

  static void onEvent(void* context, const MonitorEvent& e);
  std::string format(const MonitorEvent& e);
};

// The three time fields the world writes before each event: a fixed start
// date and the GUI's default 8 ticks a second, so that a log is the same
// on every run of the same seed.
std::string logTime(uint64_t tick);

// The file name of robot i's log: RobLog-aa.txt, RobLog-ab.txt, ...
std::string logFileName(uint32_t robot);

// One run of the original: each robot's events, time fields dropped.
struct LoggedRun {
  std::string start;  // date and time of its first line
  std::vector<std::string> files;
  std::vector<std::vector<std::string>> robots;  // robot i: file i's part of the run
  size_t events() const;
};

// Splits the original's per-robot logs into runs: a robot's log starts a
// new part where its elapsed milliseconds fall back (a new start), and the
// parts of different files whose times overlap are one run. Robot order is
// the order of `files`. False, with a message, on an unreadable file.
bool readLoggedRuns(const std::vector<std::string>& files, std::vector<LoggedRun>& runs, std::string& error);

// The events of a log line without its three time fields.
std::string eventOf(const std::string& line);

}  // namespace instinct::world
