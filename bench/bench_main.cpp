// instinct_bench: host benchmarks of the planner core (bench/README.md).
//
// Benchmarks are registered at start-up from the plans found on disk and the
// sweep sizes; each one builds its fixture (plan, scenario table, checks) on
// first use, outside the timed loop, and keeps it while Google Benchmark
// calls it again with more iterations.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "instinct/commands.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/scenario.h"
#include "instinct/host/trace.h"
#include "instinct/image.h"
#include "plan_gen.h"
#include "scenario_gen.h"
#include "world_table.h"

namespace fs = std::filesystem;
namespace ib = instinct::bench;
namespace host = instinct::host;
using instinct::Env;
using instinct::Kind;
using instinct::Monitor;
using instinct::MonitorEvent;
using instinct::Status;

namespace {

constexpr uint32_t kRandomCycles = 400;  // as long as each scenario of MEASURED.md
constexpr uint64_t kRandomSeed = 2016;
constexpr uint64_t kMaxTableCycles = 100000;  // a longer scenario is cut here
constexpr uint32_t kVerifyPasses = 2;         // the second pass checks the wrap-around
constexpr uint32_t kSweepSizes[] = {118, 300, 1000, 3000, 10000, 30000, 65000};
// Without the ID directory every add scans the plan for a duplicate: the
// load is quadratic, seconds at 65k, so the scan variant stops here.
constexpr uint32_t kScanLoadMax = 10000;

struct Options {
  std::string plans = INSTINCT_BENCH_PLANS;
  std::string shared = INSTINCT_BENCH_SHARED_PLANS;
  std::string trace;       // KEY/idsW: print the table-driven trace and exit
  std::string scenarioOf;  // KEY: print the scenario a plan runs and exit
  uint32_t passes = 1;
  bool events = false;
};

template <class Id>
constexpr int kWidth = sizeof(Id) == 1 ? 0 : 1;  // index into PlanEntry's per-width arrays
template <class Id>
constexpr int kBits = instinct::IdTraits<Id>::kBits;

// A plan the benchmarks run, and how it loads at each ID width.
struct PlanEntry {
  std::string key;           // "plans/or-group", "r5/Plan6", "sweep/path/1000"
  std::string file;          // empty: a generated sweep plan
  std::string scenarioFile;  // empty: a generated scenario
  bool sweep = false;
  ib::Shape shape = ib::Shape::Path;
  uint32_t elements = 0;
  bool loads[2] = {false, false};    // 8-bit, 16-bit
  bool lenient[2] = {false, false};  // loads only with refused lines skipped
};

bool readText(const PlanEntry& e, std::string& text, std::string& error) {
  if (e.sweep) {
    text = ib::makeSweepPlan(e.shape, e.elements).text;
    return true;
  }
  host::Diagnostics d;
  if (host::readPlanFile(e.file, text, d)) return true;
  error = d.empty() ? "cannot read " + e.file : d.front().str();
  return false;
}

std::string firstError(const host::Diagnostics& d) {
  for (const host::Diagnostic& x : d)
    if (!x.warning) return x.str();
  return d.empty() ? "failed" : d.front().str();
}

template <class Id>
bool loadPlan(const PlanEntry& e, host::HostPlanner<Id>& hp, std::string& error) {
  std::string text;
  if (!readText(e, text, error)) return false;
  host::Diagnostics d;
  if (hp.loadText(text, e.sweep ? e.key + ".inst" : e.file, e.lenient[kWidth<Id>], d)) return true;
  error = firstError(d);
  return false;
}

// The scenario a plan runs at this ID width: its own file, the sweep
// scenario, or a pseudo-random one over its senses; at most kMaxTableCycles.
template <class Id>
bool scenarioFor(const PlanEntry& e, const host::PlanDesc& desc, host::Scenario& out, std::string& error) {
  host::Diagnostics d;
  bool ok = true;
  if (!e.scenarioFile.empty()) ok = host::loadScenarioFile(e.scenarioFile, kBits<Id>, out, d);
  else if (e.sweep) ok = host::parseScenario(ib::sweepScenarioText(), e.key + ".scenario", kBits<Id>, out, d);
  else out = ib::randomScenario(desc, kRandomCycles, kRandomSeed);
  if (!ok) {
    error = firstError(d);
    return false;
  }
  out = ib::truncated(out, kMaxTableCycles);
  if (out.cycles() == 0) {
    error = "the scenario runs no plan cycle";
    return false;
  }
  return true;
}

// Highest sense and action IDs the plan can ask for.
void maxIds(const host::PlanDesc& desc, uint32_t& sense, uint32_t& action) {
  sense = action = 0;
  for (const host::ElementDesc& e : desc.elements) {
    if (e.kind == Kind::Drive) sense = std::max(sense, static_cast<uint32_t>(e[host::drive_field::senseID]));
    if (e.kind == Kind::CompetenceElement) sense = std::max(sense, static_cast<uint32_t>(e[host::ce_field::senseID]));
    if (e.kind == Kind::Action) action = std::max(action, static_cast<uint32_t>(e[host::action_field::actionID]));
  }
}

template <class Id>
uint32_t elementCount(const instinct::Planner<Id>& p) {
  uint32_t n = 0;
  for (uint8_t k = 0; k < instinct::kKinds; ++k) n += p.counts().n[k];
  return n;
}

// --- traces ----------------------------------------------------------------

// The canonical trace lines (SPEC §13) of `cycles` cycles driven by the
// table, formatted as host::runScenario formats them. The callbacks read the
// same TableWorld as the timed ones and only add the logging.
template <class Id>
std::vector<std::string> tableTrace(host::HostPlanner<Id>& hp, ib::TableCursor& cursor, uint64_t cycles, bool events) {
  struct Log {
    const ib::TableWorld* world;
    std::vector<std::string> lines;
  } log{cursor.world(), {}};
  Env env;
  env.context = &log;
  env.readSense = [](void* c, uint16_t id) -> int16_t {
    Log& l = *static_cast<Log*>(c);
    const int16_t v = l.world->sense(id);
    l.lines.push_back("sense " + std::to_string(id) + " " + std::to_string(v));
    return v;
  };
  env.executeAction = [](void* c, uint16_t id, int16_t value, bool check) -> Status {
    Log& l = *static_cast<Log*>(c);
    const Status s = l.world->action(id);
    l.lines.push_back("action " + std::to_string(id) + " " + std::to_string(value) + " " + (check ? "1" : "0") +
                      " -> " + host::statusLetter(s));
    return s;
  };
  Monitor monitor;
  monitor.context = &log;
  monitor.onEvent = [](void* c, const MonitorEvent& e) {
    Log& l = *static_cast<Log*>(c);
    if (e.event == instinct::Event::Sense)
      l.lines.push_back("event sense " + std::to_string(e.senseID) + " " + std::to_string(e.value));
    else
      l.lines.push_back(std::string("event ") + host::eventName(e.event) + " " + std::to_string(e.id));
  };
  hp.setEnv(env);
  hp.attachMonitor(events ? &monitor : nullptr);
  hp.setGlobalMonitorFlags(events ? instinct::kAllEvents : 0);
  for (uint64_t i = 0; i < cycles; ++i) {
    log.lines.push_back("cycle " + std::to_string(i + 1));
    const Status r = cursor.cycle(hp.core());
    log.lines.push_back(std::string("result ") + host::statusLetter(r));
  }
  hp.attachMonitor(nullptr);
  hp.setGlobalMonitorFlags(0);
  hp.setEnv(Env());
  return std::move(log.lines);
}

// The trace of the real scenario world (what `instinct run` prints) on a
// freshly loaded planner.
template <class Id>
bool referenceTrace(const PlanEntry& e, const host::Scenario& s, bool events, std::vector<std::string>& out,
                    std::string& error) {
  host::HostPlanner<Id> hp;
  if (!loadPlan(e, hp, error)) return false;
  host::CoreTraceTarget<host::HostPlanner<Id>> target(hp);
  host::TraceOptions o;
  o.events = events;
  host::runScenario(target, s, o, [&](const std::string& line) { out.push_back(line); });
  return true;
}

// Empty when equal, else where they first differ.
std::string compareTraces(const std::vector<std::string>& table, const std::vector<std::string>& ref) {
  const size_t n = std::min(table.size(), ref.size());
  for (size_t i = 0; i < n; ++i)
    if (table[i] != ref[i])
      return "trace line " + std::to_string(i + 1) + ": table '" + table[i] + "', scenario '" + ref[i] + "'";
  if (table.size() != ref.size())
    return "trace lengths differ: table " + std::to_string(table.size()) + ", scenario " + std::to_string(ref.size());
  return "";
}

// --- fixtures ----------------------------------------------------------------

struct Fixture {
  virtual ~Fixture() = default;
  bool ok = false;
  std::string error;
  uint32_t elements = 0, drives = 0;
};

// One fixture at a time: Google Benchmark runs a benchmark's repeated calls
// back to back, and a 65k-element fixture should not outlive its benchmark.
std::string g_cachedKey;
std::unique_ptr<Fixture> g_cached;

template <class F>
F& cachedFixture(const std::string& key, const std::function<std::unique_ptr<F>()>& make) {
  if (!g_cached || g_cachedKey != key) {
    g_cached.reset();
    g_cached = make();
    g_cachedKey = key;
  }
  return static_cast<F&>(*g_cached);
}

template <class Id>
struct CycleFixture : Fixture {
  host::HostPlanner<Id> planner;
  host::Scenario scenario;
  ib::WorldTable table;
  std::unique_ptr<ib::TableCursor> cursor;
  Monitor monitor;
  uint64_t events = 0;
  bool traceMatch = false;
};

// Loads the plan, tables its scenario, checks that the table reproduces the
// scenario's trace for kVerifyPasses passes (on the planner that is then
// timed, which carries on from there), and sets the timed environment.
template <class Id>
void buildCycle(CycleFixture<Id>& f, const PlanEntry& e) {
  if (!loadPlan(e, f.planner, f.error)) return;
  if (!scenarioFor<Id>(e, f.planner.desc(), f.scenario, f.error)) return;
  uint32_t maxSense = 0, maxAction = 0;
  maxIds(f.planner.desc(), maxSense, maxAction);
  f.table = ib::buildWorldTable(f.scenario, maxSense, maxAction);
  f.cursor = std::make_unique<ib::TableCursor>(f.table);
  f.elements = elementCount(f.planner.core());
  f.drives = f.planner.core().counts()[Kind::Drive];
}

template <class Id>
std::unique_ptr<CycleFixture<Id>> makeCycleFixture(const PlanEntry& e, bool monitorOn, const std::string& name) {
  auto f = std::make_unique<CycleFixture<Id>>();
  buildCycle(*f, e);
  if (!f->cursor) return f;
  const uint64_t cycles = static_cast<uint64_t>(kVerifyPasses) * f->table.cycles.size();
  const std::vector<std::string> got = tableTrace(f->planner, *f->cursor, cycles, monitorOn);
  std::vector<std::string> want;
  if (!referenceTrace<Id>(e, ib::repeated(f->scenario, kVerifyPasses), monitorOn, want, f->error)) return f;
  const std::string diff = compareTraces(got, want);
  f->traceMatch = diff.empty();
  if (!f->traceMatch) std::cerr << "bench: " << name << ": the table does not reproduce the scenario: " << diff << "\n";
  f->planner.setEnv(ib::tableEnv(f->cursor->world()));
  if (monitorOn) {
    // The cheapest monitor there is: count the events.
    f->monitor.context = &f->events;
    f->monitor.onEvent = [](void* c, const MonitorEvent&) { ++*static_cast<uint64_t*>(c); };
    f->planner.attachMonitor(&f->monitor);
    f->planner.setGlobalMonitorFlags(instinct::kAllEvents);
  }
  f->ok = true;
  return f;
}

template <class Id>
void benchCycle(benchmark::State& state, const PlanEntry* e, bool monitorOn, const std::string& name) {
  auto& f = cachedFixture<CycleFixture<Id>>(name, [&] { return makeCycleFixture<Id>(*e, monitorOn, name); });
  if (!f.ok) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  instinct::Planner<Id>& core = f.planner.core();
  ib::TableCursor& cursor = *f.cursor;
  const uint64_t events0 = f.events;
  for (auto _ : state) benchmark::DoNotOptimize(cursor.cycle(core));
  const double n = static_cast<double>(state.iterations());
  state.counters["cycles"] = n;
  state.counters["elements"] = f.elements;
  state.counters["drives"] = f.drives;
  state.counters["ids"] = kBits<Id>;
  state.counters["pass_cycles"] = static_cast<double>(f.table.cycles.size());
  state.counters["trace_match"] = f.traceMatch ? 1 : 0;
  state.counters["lenient"] = e->lenient[kWidth<Id>] ? 1 : 0;
  if (monitorOn) state.counters["events_per_cycle"] = n > 0 ? static_cast<double>(f.events - events0) / n : 0;
}

template <class Id>
struct TimersFixture : Fixture {
  host::HostPlanner<Id> planner;
};

template <class Id>
void benchTimers(benchmark::State& state, const PlanEntry* e, const std::string& name) {
  auto& f = cachedFixture<TimersFixture<Id>>(name, [&] {
    auto x = std::make_unique<TimersFixture<Id>>();
    x->ok = loadPlan(*e, x->planner, x->error);
    x->elements = elementCount(x->planner.core());
    x->drives = x->planner.core().counts()[Kind::Drive];
    return x;
  });
  if (!f.ok) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  instinct::Planner<Id>& core = f.planner.core();
  for (auto _ : state) core.processTimers(1);
  state.counters["elements"] = f.elements;
  state.counters["drives"] = f.drives;
  state.counters["ids"] = kBits<Id>;
}

// The plan's lines fed to a bare core Planner through runCommand, then
// check(): what a robot does with a plan arriving over its serial line.
template <class Id>
struct TextLoadFixture : Fixture {
  std::string text;
  std::vector<std::pair<const char*, size_t>> lines;
  std::vector<uint8_t> blocks[2];
  int current = 0;
  std::vector<uint8_t> idKind;
  std::vector<Id> idIndex;
  std::unique_ptr<instinct::Planner<Id>> planner;

  bool load() {
    for (const auto& l : lines) instinct::runCommand(*planner, l.first, l.second);
    return planner->check();
  }
};

template <class Id>
std::unique_ptr<TextLoadFixture<Id>> makeTextLoadFixture(const PlanEntry& e, bool idDirectory) {
  auto f = std::make_unique<TextLoadFixture<Id>>();
  host::HostPlanner<Id> reference;
  if (!loadPlan(e, reference, f->error) || !readText(e, f->text, f->error)) return f;
  for (size_t at = 0; at < f->text.size();) {
    size_t end = f->text.find('\n', at);
    if (end == std::string::npos) end = f->text.size();
    f->lines.push_back({f->text.data() + at, end - at});
    at = end + 1;
  }
  instinct::PlannerConfig<Id> cfg;
  // Two blocks, used in turn, as HostPlanner does: R I may still read the
  // old plan (to clear the ID directory) after asking for new memory. They
  // stop growing after the first load, so the timed loads allocate nothing.
  cfg.reserve = [](void* c, size_t bytes) -> uint8_t* {
    auto* x = static_cast<TextLoadFixture<Id>*>(c);
    x->current ^= 1;
    std::vector<uint8_t>& b = x->blocks[x->current];
    if (b.size() < bytes + 1) b.resize(bytes + 1);
    return b.data();
  };
  cfg.context = f.get();
  if (idDirectory) {
    f->idKind.assign(instinct::IdTraits<Id>::kMax + 1u, 0);
    f->idIndex.assign(instinct::IdTraits<Id>::kMax + 1u, 0);
    cfg.idKind = f->idKind.data();
    cfg.idIndex = f->idIndex.data();
  }
  f->planner = std::make_unique<instinct::Planner<Id>>(cfg);
  if (!f->load()) {
    f->error = "the plan's lines do not load into a bare Planner";
    return f;
  }
  for (uint8_t k = 0; k < instinct::kKinds; ++k)
    if (f->planner->counts().n[k] != reference.core().counts().n[k]) {
      f->error = "a bare Planner loads other element counts than HostPlanner";
      return f;
    }
  f->elements = elementCount(*f->planner);
  f->drives = f->planner->counts()[Kind::Drive];
  f->ok = true;
  return f;
}

template <class Id>
void benchTextLoad(benchmark::State& state, const PlanEntry* e, bool idDirectory, const std::string& name) {
  auto& f = cachedFixture<TextLoadFixture<Id>>(name, [&] { return makeTextLoadFixture<Id>(*e, idDirectory); });
  if (!f.ok) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(f.load());
  state.counters["elements"] = f.elements;
  state.counters["drives"] = f.drives;
  state.counters["lines"] = static_cast<double>(f.lines.size());
  state.counters["bytes"] = static_cast<double>(f.text.size());
  state.counters["ids"] = kBits<Id>;
}

// A binary image in RAM (as flash is on the host) attached to an
// ImagePlanner: checks the image's structure and resets the runtime state.
template <class Id>
struct ImageLoadFixture : Fixture {
  std::vector<uint8_t> image, runtime;
  std::unique_ptr<instinct::ImagePlanner<Id, instinct::RamMem>> planner;
  bool attach() { return planner->attach(image.data(), image.size(), runtime.data(), runtime.size()); }
};

template <class Id>
std::unique_ptr<ImageLoadFixture<Id>> makeImageLoadFixture(const PlanEntry& e) {
  auto f = std::make_unique<ImageLoadFixture<Id>>();
  host::HostPlanner<Id> hp;
  if (!loadPlan(e, hp, f->error)) return f;
  f->image.resize(instinct::imageBytes(hp.core().counts()));
  if (instinct::writeImage(hp.core(), f->image.data(), f->image.size()) != f->image.size()) {
    f->error = "writeImage failed";
    return f;
  }
  using IP = instinct::ImagePlanner<Id, instinct::RamMem>;
  f->runtime.resize(std::max<size_t>(1, IP::runtimeBytesFor(f->image.data(), f->image.size())));
  f->planner = std::make_unique<IP>(Env());
  if (!f->attach()) {
    f->error = "the image is refused";
    return f;
  }
  f->elements = elementCount(hp.core());
  f->drives = hp.core().counts()[Kind::Drive];
  f->ok = true;
  return f;
}

template <class Id>
void benchImageLoad(benchmark::State& state, const PlanEntry* e, const std::string& name) {
  auto& f = cachedFixture<ImageLoadFixture<Id>>(name, [&] { return makeImageLoadFixture<Id>(*e); });
  if (!f.ok) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(f.attach());
  state.counters["elements"] = f.elements;
  state.counters["drives"] = f.drives;
  state.counters["image_bytes"] = static_cast<double>(f.image.size());
  state.counters["runtime_bytes"] = static_cast<double>(f.runtime.size());
  state.counters["ids"] = kBits<Id>;
}

// --- discovery and registration --------------------------------------------

// Loads a plan text at one width: -1 when it does not load, else the number
// of lines a lenient load skipped (0: it loads strictly).
template <class Id>
int probeLoad(const std::string& text, const std::string& name, bool& lenient) {
  host::HostPlanner<Id> hp;
  host::Diagnostics d;
  lenient = false;
  if (hp.loadText(text, name, false, d)) return 0;
  d.clear();
  lenient = true;
  if (!hp.loadText(text, name, true, d)) return -1;
  return static_cast<int>(std::count_if(d.begin(), d.end(), [](const host::Diagnostic& x) { return x.warning; }));
}

// Which widths a plan file runs at, as reports/make-report decides: strict
// when it can, lenient otherwise; 8-bit only when it loads the same plan as
// 16-bit (no line skipped for a value too wide for 8 bits).
bool classify(PlanEntry& e) {
  std::string text, error;
  if (!readText(e, text, error)) {
    std::cerr << "bench: " << e.key << ": " << error << ": skipped\n";
    return false;
  }
  const int r16 = probeLoad<uint16_t>(text, e.file, e.lenient[1]);
  const int r8 = probeLoad<uint8_t>(text, e.file, e.lenient[0]);
  e.loads[1] = r16 >= 0;
  e.loads[0] = r8 >= 0 && (r16 < 0 || r8 == r16);
  if (!e.loads[0] && !e.loads[1]) {
    std::cerr << "bench: " << e.key << ": does not load at 8 or 16 bits: skipped\n";
    return false;
  }
  if (e.lenient[1] && e.loads[1])
    std::cerr << "bench: " << e.key << ": loads only leniently (" << r16 << " refused lines skipped)\n";
  if (!e.loads[0]) std::cerr << "bench: " << e.key << ": needs 16-bit IDs: no ids8 benchmarks\n";
  // A scenario file must also fit the width.
  for (int w = 0; w < 2; ++w) {
    if (!e.loads[w] || e.scenarioFile.empty()) continue;
    host::Scenario s;
    host::Diagnostics d;
    if (!host::loadScenarioFile(e.scenarioFile, w == 0 ? 8 : 16, s, d)) {
      std::cerr << "bench: " << e.key << ": its scenario does not load at " << (w == 0 ? 8 : 16)
                << " bits: " << firstError(d) << "\n";
      e.loads[w] = false;
    }
  }
  return e.loads[0] || e.loads[1];
}

std::deque<PlanEntry> discoverPlans(const Options& o) {
  std::deque<PlanEntry> out;
  auto instFiles = [](const fs::path& dir, bool recursive) {
    std::vector<fs::path> files;
    auto take = [&](const fs::directory_entry& d) {
      const std::string name = d.path().filename().string();
      if (d.is_regular_file() && d.path().extension() == ".inst" && name.find("-Names.inst") == std::string::npos)
        files.push_back(d.path());
    };
    if (recursive)
      for (const auto& d : fs::recursive_directory_iterator(dir)) take(d);
    else
      for (const auto& d : fs::directory_iterator(dir)) take(d);
    std::sort(files.begin(), files.end());
    return files;
  };
  auto add = [&](const fs::path& file, const std::string& key) {
    PlanEntry e;
    e.key = key;
    e.file = file.string();
    fs::path scenario = file;
    scenario.replace_extension(".scenario");
    if (fs::exists(scenario)) e.scenarioFile = scenario.string();
    if (classify(e)) out.push_back(e);
  };
  if (fs::is_directory(o.plans))
    for (const fs::path& f : instFiles(o.plans, false)) add(f, "plans/" + f.stem().string());
  else
    std::cerr << "bench: " << o.plans << " is absent: no benchmarks of the project's plans\n";
  if (fs::is_directory(o.shared))
    for (const fs::path& f : instFiles(o.shared, true))
      add(f, fs::relative(f, o.shared).replace_extension().generic_string());
  else
    std::cerr << "bench: " << o.shared << " (INSTINCT_SHARED_PLANS) is absent: the corpus benchmarks are skipped\n";
  return out;
}

PlanEntry sweepEntry(ib::Shape shape, uint32_t elements) {
  PlanEntry e;
  e.sweep = true;
  e.shape = shape;
  e.elements = elements;
  e.key = std::string("sweep/") + ib::shapeName(shape) + "/" + std::to_string(elements);
  e.loads[0] = elements <= 0xFF;  // the generator's IDs go up to `elements`
  e.loads[1] = true;
  return e;
}

std::deque<PlanEntry> sweepPlans() {
  std::deque<PlanEntry> out;
  for (ib::Shape shape : {ib::Shape::Path, ib::Shape::Worst})
    for (uint32_t n : kSweepSizes) out.push_back(sweepEntry(shape, n));
  return out;
}

template <class Id>
void registerCycles(const PlanEntry* e, bool bothMonitors) {
  const std::string base = "cycle/" + e->key + "/ids" + std::to_string(kBits<Id>);
  for (bool on : {false, true}) {
    if (on && !bothMonitors) continue;
    const std::string name = base + (on ? "/monitor_on" : "/monitor_off");
    benchmark::RegisterBenchmark(name.c_str(), [e, on, name](benchmark::State& s) { benchCycle<Id>(s, e, on, name); })
        ->Unit(benchmark::kNanosecond);
  }
}

template <class Id>
void registerLoads(const PlanEntry* e) {
  const std::string ids = "/ids" + std::to_string(kBits<Id>);
  for (bool dir : {false, true}) {
    if (!dir && e->elements > kScanLoadMax) continue;
    const std::string name = "load/text/" + e->key + ids + (dir ? "/iddir" : "/scan");
    benchmark::RegisterBenchmark(name.c_str(), [e, dir, name](benchmark::State& s) { benchTextLoad<Id>(s, e, dir, name); })
        ->Unit(benchmark::kMicrosecond);
  }
  const std::string name = "load/image/" + e->key + ids;
  benchmark::RegisterBenchmark(name.c_str(), [e, name](benchmark::State& s) { benchImageLoad<Id>(s, e, name); })
      ->Unit(benchmark::kMicrosecond);
}

template <class Id>
void registerTimers(const PlanEntry* e) {
  const std::string name = "timers/" + e->key + "/ids" + std::to_string(kBits<Id>);
  benchmark::RegisterBenchmark(name.c_str(), [e, name](benchmark::State& s) { benchTimers<Id>(s, e, name); })
      ->Unit(benchmark::kNanosecond);
}

// Entries live as long as the benchmarks that point at them.
std::deque<PlanEntry> g_plans, g_sweep;

void registerAll(const Options& o) {
  g_plans = discoverPlans(o);
  g_sweep = sweepPlans();
  for (const PlanEntry& e : g_plans) {
    if (e.loads[0]) registerCycles<uint8_t>(&e, true);
    if (e.loads[1]) registerCycles<uint16_t>(&e, true);
  }
  // The sweep: every size at 16 bits (one series to chart), 8 bits too where
  // the IDs fit; monitor off.
  for (const PlanEntry& e : g_sweep) {
    if (e.loads[0]) registerCycles<uint8_t>(&e, false);
    registerCycles<uint16_t>(&e, false);
  }
  for (const PlanEntry& e : g_plans) {
    if (e.loads[0]) registerTimers<uint8_t>(&e);
    if (e.loads[1]) registerTimers<uint16_t>(&e);
  }
  for (const PlanEntry& e : g_plans) {
    if (e.loads[0]) registerLoads<uint8_t>(&e);
    if (e.loads[1]) registerLoads<uint16_t>(&e);
  }
  // Both shapes load the same plan but for drive priorities: one is enough.
  for (const PlanEntry& e : g_sweep)
    if (e.shape == ib::Shape::Path) registerLoads<uint16_t>(&e);
}

// --- the non-benchmark modes ----------------------------------------------

// The entry a key names: a discovered plan or a sweep plan of any size.
bool findEntry(const Options& o, const std::string& key, PlanEntry& out) {
  const std::string sweepPrefix = "sweep/";
  if (key.compare(0, sweepPrefix.size(), sweepPrefix) == 0) {
    const std::string rest = key.substr(sweepPrefix.size());
    const size_t slash = rest.find('/');
    ib::Shape shape;
    if (slash == std::string::npos || !ib::parseShape(rest.substr(0, slash), shape)) return false;
    const unsigned long n = std::stoul(rest.substr(slash + 1));
    if (n < ib::kMinSweepElements || n > ib::kMaxSweepElements) return false;
    out = sweepEntry(shape, static_cast<uint32_t>(n));
    return true;
  }
  for (const PlanEntry& e : discoverPlans(o))
    if (e.key == key) {
      out = e;
      return true;
    }
  return false;
}

template <class Id>
int printTrace(const PlanEntry& e, const Options& o) {
  CycleFixture<Id> f;
  buildCycle(f, e);
  if (!f.cursor) {
    std::cerr << "bench: " << e.key << ": " << f.error << "\n";
    return 1;
  }
  const uint64_t cycles = uint64_t{std::max<uint32_t>(1, o.passes)} * f.table.cycles.size();
  for (const std::string& line : tableTrace(f.planner, *f.cursor, cycles, o.events))
    std::cout << line << "\n";
  return 0;
}

int traceMode(const Options& o) {
  const size_t slash = o.trace.rfind('/');
  const std::string width = slash == std::string::npos ? "" : o.trace.substr(slash + 1);
  PlanEntry e;
  if ((width != "ids8" && width != "ids16") || !findEntry(o, o.trace.substr(0, slash), e)) {
    std::cerr << "bench: --trace=" << o.trace << ": expected PLAN/ids8 or PLAN/ids16 with a plan the benchmarks run\n";
    return 2;
  }
  if (!e.loads[width == "ids8" ? 0 : 1]) {
    std::cerr << "bench: " << e.key << " does not run at " << width << "\n";
    return 2;
  }
  return width == "ids8" ? printTrace<uint8_t>(e, o) : printTrace<uint16_t>(e, o);
}

int scenarioMode(const Options& o) {
  PlanEntry e;
  if (!findEntry(o, o.scenarioOf, e)) {
    std::cerr << "bench: --scenario-of=" << o.scenarioOf << ": no such plan\n";
    return 2;
  }
  std::string error;
  host::Scenario s;
  bool ok = false;
  if (e.loads[1]) {
    host::HostPlanner<uint16_t> hp;
    ok = loadPlan(e, hp, error) && scenarioFor<uint16_t>(e, hp.desc(), s, error);
  } else {
    host::HostPlanner<uint8_t> hp;
    ok = loadPlan(e, hp, error) && scenarioFor<uint8_t>(e, hp.desc(), s, error);
  }
  if (!ok) {
    std::cerr << "bench: " << e.key << ": " << error << "\n";
    return 1;
  }
  std::cout << ib::scenarioText(ib::repeated(s, std::max<uint32_t>(1, o.passes)));
  return 0;
}

void printOwnHelp() {
  std::cout << "instinct_bench: planner benchmarks (bench/README.md). Besides Google Benchmark's flags:\n"
               "  --plans=DIR          the project's plans (default " INSTINCT_BENCH_PLANS ")\n"
               "  --shared-plans=DIR   the real plans (default " INSTINCT_BENCH_SHARED_PLANS ")\n"
               "  --trace=PLAN/idsW    print the canonical trace the benchmark's table drives, and exit\n"
               "                       (PLAN as in the names: plans/or-group, r5/Plan6, sweep/path/1000)\n"
               "  --passes=N           with --trace or --scenario-of: the scenario N times in a row (default 1)\n"
               "  --events             with --trace: attach a monitor with every global flag set\n"
               "  --scenario-of=PLAN   print the scenario the plan's cycle benchmarks run, and exit\n\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  // Take our own flags out before Google Benchmark reads the rest.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto flag = [&](const char* name, std::string& value) {
      const size_t n = std::strlen(name);
      if (a.compare(0, n, name) != 0 || a.size() <= n || a[n] != '=') return false;
      value = a.substr(n + 1);
      return true;
    };
    std::string passes;
    if (flag("--plans", o.plans) || flag("--shared-plans", o.shared) || flag("--trace", o.trace) ||
        flag("--scenario-of", o.scenarioOf))
      continue;
    if (flag("--passes", passes)) {
      o.passes = static_cast<uint32_t>(std::stoul(passes));
      continue;
    }
    if (a == "--events") {
      o.events = true;
      continue;
    }
    if (a == "--help") printOwnHelp();
    argv[kept++] = argv[i];
  }
  argc = kept;
  argv[argc] = nullptr;
  if (!o.trace.empty()) return traceMode(o);
  if (!o.scenarioOf.empty()) return scenarioMode(o);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  registerAll(o);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
