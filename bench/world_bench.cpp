// instinct_world_bench: the Robot World (cli/world, WORLD.md) on one core,
// for 10 to 10,000 robots, without and with the monitor plan. One benchmark
// iteration is one world tick; the figures to read are `ticks_per_s` and
// `plan_cycles_per_s` (every robot runs one robot-plan cycle a tick, and
// one monitor-plan cycle when the monitor is on).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>

#include "instinct/world/world.h"

namespace {

using namespace instinct;

// Loaded once: every world shares the plans' images.
const world::Plans* plansFor(bool monitor) {
  static std::unique_ptr<world::Plans> p[2];
  static bool tried[2] = {false, false};
  if (!tried[monitor]) {
    tried[monitor] = true;
    auto plans = std::make_unique<world::Plans>();
    host::Diagnostics d;
    const std::string dir = INSTINCT_BENCH_WORLD_PLANS;
    if (world::loadPlans(dir + "/DiaPlan3.inst", monitor ? dir + "/DiaMonitorPlan3.inst" : "none", *plans, d))
      p[monitor] = std::move(plans);
    else
      std::fprintf(stderr, "world bench: the Robot World plans are not in %s\n", dir.c_str());
  }
  return p[monitor].get();
}

void worldTicks(benchmark::State& state) {
  const uint32_t robots = static_cast<uint32_t>(state.range(0));
  const bool monitor = state.range(1) != 0;
  const world::Plans* plans = plansFor(monitor);
  if (!plans) {
    state.SkipWithError("the Robot World plans are absent");
    return;
  }
  world::World w(*plans, robots, 1);
  // Past the start (every robot on one cell, the monitor idle) before timing.
  w.run(500);
  const uint64_t cycles0 = w.planCycles();
  for (auto _ : state) w.tick();
  const double cycles = static_cast<double>(w.planCycles() - cycles0);
  state.counters["robots"] = robots;
  state.counters["monitor"] = monitor;
  state.counters["ticks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["plan_cycles_per_s"] = benchmark::Counter(cycles, benchmark::Counter::kIsRate);
  state.counters["ns_per_plan_cycle"] =
      benchmark::Counter(cycles, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(worldTicks)
    ->ArgNames({"robots", "monitor"})
    ->ArgsProduct({{10, 100, 1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
