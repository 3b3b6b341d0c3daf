// instinct world: the Instinct Robot World (../shared/WORLD.md), headless.
//
//   instinct world --robots N --ticks T --seed S [--monitor-plan FILE|none] [--format text|json]
//                  [--log DIR] [--snapshot FILE.svg]
//   instinct world replay [LOG...]          the original's logs, every event checked
//   instinct world experiment [--seeds K] [--scale F] [--jobs J]   recorded.csv against ours
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.h"
#include "instinct/world/experiment.h"
#include "instinct/world/replay.h"
#include "instinct/world/snapshot.h"
#include "instinct/world/trace_log.h"
#include "instinct/world/world.h"

namespace instinct::cli {

namespace {

namespace fs = std::filesystem;

struct WorldOptions {
  uint32_t robots = 10;
  uint64_t ticks = 1000, seed = 1;
  std::string plan = world::defaultPlanDir() + "/DiaPlan3.inst";
  std::string monitorPlan = world::defaultPlanDir() + "/DiaMonitorPlan3.inst";
  std::string format = "text", logDir, snapshot;
};

bool load(const std::string& plan, const std::string& monitor, world::Plans& plans) {
  host::Diagnostics diags;
  const bool ok = world::loadPlans(plan, monitor, plans, diags);
  for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
  return ok;
}

nlohmann::ordered_json figuresJson(const world::Figures& f, uint64_t seed, bool monitor) {
  nlohmann::ordered_json j;
  j["robots"] = f.robots;
  j["ticks"] = f.ticks;
  j["seed"] = seed;
  j["monitor_plan"] = monitor;
  j["moving_per_1000"] = f.movingPer1000;
  j["ticks_per_mating"] = f.ticksPerMating;
  j["monitor_intervened"] = f.monitorIntervened;
  j["matings"] = f.matings;
  return j;
}

int runWorld(const WorldOptions& o) {
  world::Plans plans;
  if (!load(o.plan, o.monitorPlan, plans)) return 2;
  world::World w(plans, o.robots, o.seed);
  // --log: one trace per robot in the original's format.
  std::vector<std::unique_ptr<std::ofstream>> logs;
  std::vector<std::unique_ptr<world::LogTracer>> tracers;
  if (!o.logDir.empty()) {
    // One open file per robot; the GUI itself held at most 1,000 robots.
    if (w.size() > 1000) {
      std::cerr << "instinct world: --log takes at most 1000 robots (one open log file each)\n";
      return 2;
    }
    std::error_code ec;
    fs::create_directories(o.logDir, ec);
    for (uint32_t i = 0; i < w.size(); ++i) {
      logs.push_back(std::make_unique<std::ofstream>(fs::path(o.logDir) / world::logFileName(i)));
      if (!*logs.back()) {
        std::cerr << "instinct world: cannot write " << (fs::path(o.logDir) / world::logFileName(i)).string() << "\n";
        return 2;
      }
      std::ofstream* out = logs.back().get();
      tracers.push_back(std::make_unique<world::LogTracer>(*w.robot(i).planner, plans.robot.names,
                                                           [out, &w](const std::string& line) {
                                                             *out << world::logTime(w.ticks()) << " " << line << "\n";
                                                           }));
      w.attachRobotMonitor(i, tracers.back()->monitor());
    }
  }
  const auto start = std::chrono::steady_clock::now();
  w.run(o.ticks);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (uint32_t i = 0; i < w.size(); ++i) w.attachRobotMonitor(i, nullptr);
  if (!o.snapshot.empty() && !world::writeSnapshot(w, o.snapshot, o.seed)) {
    std::cerr << "instinct world: cannot write " << o.snapshot << "\n";
    return 2;
  }
  const world::Figures f = w.figures();
  const bool monitor = plans.monitor.present();
  if (o.format == "json") {
    nlohmann::ordered_json j = figuresJson(f, o.seed, monitor);
    j["plan_cycles"] = w.planCycles();
    j["seconds"] = seconds;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  // As the GUI showed them: whole numbers, per mille (§11.3).
  std::cout << "robots " << f.robots << ", ticks " << f.ticks << ", seed " << o.seed << ", monitor plan "
            << (monitor ? "yes" : "no") << "\n"
            << "Avg Moving/1000          " << static_cast<uint64_t>(f.movingPer1000) << "\n"
            << "Avg Ticks/Mating         " << static_cast<uint64_t>(f.ticksPerMating) << "\n"
            << "Avg Monitor Intervened   " << static_cast<uint64_t>(f.monitorIntervened) << "\n"
            << "matings " << f.matings << ", " << w.planCycles() << " plan cycles in " << seconds << " s\n";
  return 0;
}

struct ReplayOptions {
  std::vector<std::string> logs;
  std::string plan = world::defaultPlanDir() + "/DiaPlan3.inst";
  std::string monitorPlan = world::defaultPlanDir() + "/DiaMonitorPlan3.inst";
};

int runReplay(const ReplayOptions& o) {
  world::Plans plans;
  if (!load(o.plan, o.monitorPlan, plans)) return 2;
  const std::vector<std::string> files = o.logs.empty() ? world::defaultLogFiles() : o.logs;
  if (files.empty()) {
    std::cerr << "instinct world replay: no logs (looked in " << world::defaultPlanDir() << "/logs)\n";
    return 2;
  }
  std::vector<world::LoggedRun> runs;
  std::string error;
  if (!world::readLoggedRuns(files, runs, error)) {
    std::cerr << "instinct world replay: " << error << "\n";
    return 2;
  }
  size_t events = 0, reproduced = 0;
  bool ok = true;
  for (size_t i = 0; i < runs.size(); ++i) {
    const world::ReplayResult r = world::replayRun(plans, runs[i]);
    events += r.events;
    reproduced += r.reproduced;
    ok = ok && r.ok();
    std::cout << "run " << i + 1 << " (" << runs[i].start << "): " << r.robots << " robots, " << r.ticks << " ticks, "
              << r.reproduced << " of " << r.events << " events reproduced; " << r.turnDraws
              << " RandomTurn directions found in " << r.tries << " tries\n";
    if (!r.ok()) std::cout << "  first difference: " << r.difference << "\n";
  }
  std::cout << (ok ? "all " : "NOT all: ") << reproduced << " of " << events << " logged events reproduced in "
            << runs.size() << " runs\n";
  return ok ? 0 : 1;
}

struct ExperimentCli {
  std::vector<uint64_t> seeds = {1, 2, 3};
  std::vector<uint32_t> only;
  double scale = 1;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::string recorded = world::defaultPlanDir() + "/recorded.csv";
  std::string out = "reports";
  std::string plan = world::defaultPlanDir() + "/DiaPlan3.inst";
  std::string monitorPlan = world::defaultPlanDir() + "/DiaMonitorPlan3.inst";
  bool noProgress = false;
};

int runExperimentCli(const ExperimentCli& e) {
  world::Plans robotOnly, both;
  if (!load(e.plan, "none", robotOnly) || !load(e.plan, e.monitorPlan, both)) return 2;
  world::ExperimentOptions o;
  o.recorded = e.recorded;
  o.out = e.out;
  o.seeds = e.seeds;
  o.scale = e.scale;
  o.jobs = e.jobs;
  o.only = e.only;
  o.progress = !e.noProgress;
  std::ostringstream cmd;
  cmd << "instinct world experiment --seeds ";
  for (size_t i = 0; i < e.seeds.size(); ++i) cmd << (i ? "," : "") << e.seeds[i];
  cmd << " --scale " << e.scale;
  o.command = cmd.str();
  return world::runExperiment(robotOnly, both, o);
}

}  // namespace

void addWorld(CLI::App& app) {
  auto o = std::make_shared<WorldOptions>();
  CLI::App* w = app.add_subcommand("world", "The Instinct Robot World (WORLD.md), headless: N robots on both plans");
  w->add_option("--robots", o->robots, "robots, added in one batch")->check(CLI::Range(1u, 1000000u));
  w->add_option("--ticks", o->ticks, "ticks to run");
  w->add_option("--seed", o->seed, "seed of the world's random stream (same seed, same run)");
  w->add_option("--plan", o->plan, "the robot plan (default ../shared/plans/robotworld/DiaPlan3.inst)");
  w->add_option("--monitor-plan", o->monitorPlan, "the monitor plan, or none");
  w->add_option("--format", o->format, "text or json")->check(CLI::IsMember({"text", "json"}));
  w->add_option("--log", o->logDir, "write one trace per robot in the original's log format into DIR");
  w->add_option("--snapshot", o->snapshot, "draw the world after the last tick (SVG)");
  w->require_subcommand(0, 1);

  auto r = std::make_shared<ReplayOptions>();
  CLI::App* rp = w->add_subcommand("replay", "Replay the original's logs, checking every event (WORLD §16.1)");
  rp->add_option("logs", r->logs, "the original's per-robot logs (default ../shared/plans/robotworld/logs)");
  rp->add_option("--plan", r->plan, "the robot plan");
  rp->add_option("--monitor-plan", r->monitorPlan, "the monitor plan, or none");
  rp->callback([r] { setExitCode(runReplay(*r)); });

  auto e = std::make_shared<ExperimentCli>();
  CLI::App* ex = w->add_subcommand("experiment", "Both tables of recorded.csv over several seeds: reports/robotworld.md");
  ex->add_option("--seeds", e->seeds, "seeds, each row run once with each (default 1,2,3)")->delimiter(',');
  ex->add_option("--scale", e->scale, "ticks per row, times the full setting's (WORLD §16.2 horizons)")
      ->check(CLI::PositiveNumber);
  ex->add_option("--jobs", e->jobs, "worlds run at once (default: the cores); the report does not depend on it");
  ex->add_option("--robots", e->only, "only these rows (robot counts)")->delimiter(',');
  ex->add_option("--recorded", e->recorded, "the recorded table (default ../shared/plans/robotworld/recorded.csv)");
  ex->add_option("--out", e->out, "where robotworld.md and its charts go (default reports/)");
  ex->add_option("--plan", e->plan, "the robot plan");
  ex->add_option("--monitor-plan", e->monitorPlan, "the monitor plan");
  ex->add_flag("--no-progress", e->noProgress, "no progress bar");
  ex->callback([e] { setExitCode(runExperimentCli(*e)); });

  w->callback([o, w] {
    for (CLI::App* sub : w->get_subcommands())
      if (sub->parsed()) return;
    setExitCode(runWorld(*o));
  });
}

}  // namespace instinct::cli
