// instinct_report: the main job's report and the release gate.
//
//   instinct_report run    --root DIR --build DIR [--shared DIR] [--out DIR] [--min-time S] ...
//   instinct_report gate   --budget FILE (--instinct EXE [--root DIR] [--shared DIR] | --figures FILE)
//                          [--save-figures FILE]
//   instinct_report budget --budget FILE (--instinct EXE ... | --figures FILE) [--margin PCT] [--out FILE]
//
// gate: exit 0 when every figure is within the budget, 1 when one is not
// (each printed as figure, budget, value), 2 on bad input.
#include <CLI/CLI.hpp>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "gate.h"
#include "report.h"

namespace fs = std::filesystem;
using namespace instinct::report;

namespace {

struct GateOptions {
  std::string budget, instinct, root = ".", shared, figures, saveFigures, out;
  double margin = 2;
  bool marginSet = false;
};

// Fresh figures: read from --figures, or measured now with --instinct.
std::vector<EntryFigures> freshFigures(const GateOptions& o, const Budget& b) {
  if (!o.figures.empty()) return readFigures(o.figures);
  if (o.instinct.empty()) throw InputError("give --instinct EXE (to measure) or --figures FILE (measured before)");
  Progress progress(b.entries.size());
  const Roots roots{o.root, o.shared.empty() ? (fs::path(o.root) / "../shared/plans").string() : o.shared};
  std::vector<EntryFigures> f =
      measure(b, roots, [&](const BenchSpec& s) { return runBench(o.instinct, s); }, progress);
  if (!o.saveFigures.empty()) writeTextFile(o.saveFigures, figuresJson(f).dump(2) + "\n");
  return f;
}

int gate(const GateOptions& o) {
  try {
    const Budget b = readBudget(o.budget);
    const GateResult r = compare(b, freshFigures(o, b));
    std::cout << gateText(r, b);
    return r.passed() ? 0 : 1;
  } catch (const InputError& e) {
    std::cerr << "instinct_report gate: " << e.what() << "\n";
    return 2;
  }
}

int budget(const GateOptions& o) {
  try {
    const Budget b = readBudget(o.budget);
    const double margin = o.marginSet ? o.margin : b.marginPercent;
    const std::time_t t = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%d", std::gmtime(&t));
    const json out = rewriteBudget(b, freshFigures(o, b), margin, stamp);
    const std::string file = o.out.empty() ? o.budget : o.out;
    writeTextFile(file, out.dump(2) + "\n");
    std::cerr << "wrote " << file << " (" << b.entries.size() << " entries, margin " << margin << "%)\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "instinct_report budget: " << e.what() << "\n";
    return 2;
  }
}

void measureOptions(CLI::App* c, GateOptions& o) {
  c->add_option("--budget", o.budget, "the budget file (reports/budget.json)")->required();
  c->add_option("--instinct", o.instinct, "the instinct tool, to measure the budget's entries now");
  c->add_option("--root", o.root, "the project, which the budget's paths are relative to");
  c->add_option("--shared", o.shared, "the corpus, which {shared}/ stands for (default ROOT/../shared/plans)");
  c->add_option("--figures", o.figures, "figures measured before (--save-figures), instead of measuring");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"instinct_report: the main job's report (REPORT.md, results.json, charts) and the release gate"};
  app.require_subcommand(1);
  int rc = 0;

  ReportOptions ro;
  bool noHost = false;
  CLI::App* run = app.add_subcommand("run", "Measure every bundled plan and write the report");
  run->add_option("--root", ro.root, "the project")->required();
  run->add_option("--build", ro.build, "its Release build (instinct, instinct_bench, the firmware)")->required();
  run->add_option("--shared", ro.shared, "the corpus of real plans (skipped, saying so, when absent)");
  run->add_option("--out", ro.out, "where the report goes (default ROOT/reports)");
  run->add_option("--budget", ro.budget, "the gate's budget (default ROOT/reports/budget.json)");
  run->add_option("--python", ro.python, "python3, for the scenario generator");
  run->add_option("--min-time", ro.minTime, "--benchmark_min_time of the host benchmarks, seconds");
  run->add_option("--repetitions", ro.repetitions, "repetitions of each host benchmark (the median is taken)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--no-host-benchmarks", noHost, "leave the host benchmarks out (a quick report)");
  run->callback([&] {
    ro.hostBenchmarks = !noHost;
    if (ro.out.empty()) ro.out = ro.root + "/reports";
    rc = runReport(ro);
  });

  GateOptions go;
  CLI::App* g = app.add_subcommand("gate", "Compare fresh figures with the budget; exit 1 when one is over it");
  measureOptions(g, go);
  g->add_option("--save-figures", go.saveFigures, "also write the measured figures here");
  g->callback([&] { rc = gate(go); });

  GateOptions bo;
  CLI::App* b = app.add_subcommand("budget", "Rewrite the budget's limits from fresh figures plus a margin");
  measureOptions(b, bo);
  b->add_option("--margin", bo.margin, "percent over the measured values (default: the file's margin_percent)")
      ->each([&](const std::string&) { bo.marginSet = true; });
  b->add_option("--out", bo.out, "write here instead of over --budget");
  b->add_option("--save-figures", bo.saveFigures, "also write the measured figures here");
  b->callback([&] { rc = budget(bo); });

  CLI11_PARSE(app, argc, argv);
  return rc;
}
