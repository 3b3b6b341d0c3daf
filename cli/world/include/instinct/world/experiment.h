// `instinct world experiment`: the two tables of robotworld/recorded.csv
// (1 to 1,000 robots, without and with the monitor plan) run over several
// seeds, written as reports/robotworld.md with SVG charts.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "instinct/world/world.h"

namespace instinct::world {

struct RecordedRow {
  uint32_t robots = 0;
  bool monitor = false;
  double moving = -1, ticksPerMating = -1, intervened = -1;  // -1: not recorded (N/A)
};
// The rows of recorded.csv; false with a message when it cannot be read.
bool readRecorded(const std::string& path, std::vector<RecordedRow>& rows, std::string& error);

// Ticks per row: as long as a row needs for its figures to settle (the
// horizons of WORLD §16.2), times `scale`.
uint64_t experimentTicks(uint32_t robots, double scale);

struct ExperimentOptions {
  std::string recorded;     // recorded.csv
  std::string out;          // the folder of robotworld.md and its charts
  std::vector<uint64_t> seeds = {1, 2, 3};
  double scale = 1;         // of experimentTicks
  unsigned jobs = 1;        // worlds run at once (each world on one thread)
  std::vector<uint32_t> only;  // robot counts to run (empty: every row)
  bool progress = true;     // a progress bar on standard error
  std::string command;      // how it was run, for the report
};

struct ExperimentRow {
  RecordedRow recorded;
  uint64_t ticks = 0;
  std::vector<Figures> ours;  // one per seed
  // With the monitor and N >= 500 (WORLD §14.2): the lowest and highest
  // reading of each figure at any tick from kSweepFrom on, per seed.
  std::vector<Figures> sweepLow, sweepHigh;
};
constexpr uint64_t kSweepFrom = 5000;
// The report's snapshot (with the monitor, the first seed).
constexpr uint32_t kSnapshotRobots = 200;
constexpr uint64_t kSnapshotTicks = 5000;

// Runs every row, each seed a world of its own (in parallel up to `jobs`,
// the results independent of it), and writes the report. 0 on success.
int runExperiment(const Plans& robotOnly, const Plans& withMonitor, const ExperimentOptions& o);

// What the report says about the rows (for the tests): each figure's
// relative difference of our mean from the recorded value, and whether it
// is within the tolerance (N >= 3: ticks per mating 10 %,
// interventions 15 %, moving 5 %).
struct RowCheck {
  double moving = 0, ticksPerMating = 0, intervened = 0;  // (ours - recorded) / recorded; NaN: not compared
  bool inside = true;
};
RowCheck checkRow(const ExperimentRow& row);
double mean(const std::vector<Figures>& f, double Figures::*field);

}  // namespace instinct::world
