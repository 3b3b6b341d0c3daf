// The release gate: a checked-in budget of deterministic AVR figures per
// plan and target (reports/budget.json), fresh figures measured with
// `instinct bench`, and the comparison of the two. Host wall-clock figures
// are never part of it.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "bench_run.h"
#include "json_file.h"
#include "process.h"

namespace instinct::report {

constexpr const char* kBudgetSchema = "instinct-budget/1";
constexpr const char* kFiguresSchema = "instinct-gate-figures/1";

// Where a budget's paths point: "{shared}/r5/Plan6.inst" is in the corpus
// (INSTINCT_SHARED_PLANS), any other relative path is in the project.
struct Roots {
  std::string root, shared;
  std::string resolve(const std::string& ref) const;
  bool inCorpus(const std::string& ref) const;
};
// "r5/Plan6" for "{shared}/r5/Plan6.inst", "plans/latching" for
// "plans/latching.inst": the names the benchmarks use too.
std::string planLabel(const std::string& ref);

struct BudgetEntry {
  std::string label;  // "r5/Plan6 atmega2560 core ids8", or the entry's "name"
  std::string name;   // optional, for two entries of one plan and target
  std::string plan;
  std::vector<std::string> scenarios;
  std::string target, engine;
  int ids = 8;
  json limits;    // figure -> most allowed (a number), or true
  json measured;  // the figures the limits were set from (not compared)

  BenchSpec spec(const Roots& roots) const;
};

struct Budget {
  std::string file;
  json raw;  // as read, so a rewrite keeps what it does not know
  double marginPercent = 2;
  std::vector<BudgetEntry> entries;
};

// Reads and checks a budget; InputError naming the file and field otherwise.
Budget readBudget(const std::string& file);

// The fresh figures of one entry.
struct EntryFigures {
  std::string label;
  bool skipped = false;  // its plan is in the absent corpus
  bool ok = false;       // the bench ran and printed its figures
  std::string error;     // why skipped or not ok
  json values;           // gatedValues() of the run
  std::vector<std::string> command;
};

using BenchRunner = std::function<BenchRun(const BenchSpec&)>;
std::vector<EntryFigures> measure(const Budget& budget, const Roots& roots, const BenchRunner& run,
                                  Progress& progress);
json figuresJson(const std::vector<EntryFigures>& figures);
std::vector<EntryFigures> readFigures(const std::string& file);

struct Excess {
  std::string label, figure;
  json budget, value;
  std::string note;  // the error of a run that failed
  std::string line() const;  // "LABEL: figure, budget B, value V"
};

struct GateResult {
  size_t entries = 0, figures = 0;  // compared
  std::vector<std::string> skipped;
  std::vector<Excess> exceeded;
  bool passed() const { return exceeded.empty(); }
};

GateResult compare(const Budget& budget, const std::vector<EntryFigures>& figures);
// Standard output for a person: the exceeded figures (figure, budget,
// value) or one line that says it passed.
std::string gateText(const GateResult& r, const Budget& budget);

// The budget with every limit set from the figures: a count times (1 +
// margin/100), rounded away from the value's side (up for a positive
// margin, down for a negative one, so a lowered budget is always below).
// InputError when an entry did not run or its trace differs: a budget is
// never set from a run that fails the gate for another reason.
json rewriteBudget(const Budget& budget, const std::vector<EntryFigures>& figures, double marginPercent,
                   const std::string& stamp);
int64_t applyMargin(int64_t value, double marginPercent);

}  // namespace instinct::report
