// The main job's report: measures every bundled plan (instinct info, instinct
// bench on the AVR targets, the host benchmarks), checks the release gate
// (reporting, never failing), and writes reports/REPORT.md, the SVG charts
// it links and reports/results.json (reports/SCHEMA.md).
#pragma once
#include <string>

namespace instinct::report {

struct ReportOptions {
  std::string root;       // the project
  std::string build;      // its build folder (instinct, instinct_bench, scratch files)
  std::string shared;     // the corpus; absent is fine (skipped, saying so)
  std::string out;        // where REPORT.md, results.json and the SVGs go
  std::string budget;     // the gate's budget
  std::string python = "python3";
  double minTime = 0.1;   // --benchmark_min_time of the host benchmarks, seconds
  int repetitions = 3;    // of each host benchmark; the report takes the median
  bool hostBenchmarks = true;
};

// 0 when the report was written (whatever the figures say); 1 on a failure
// to measure or write, with the reason on standard error.
int runReport(const ReportOptions& o);

}  // namespace instinct::report
