// instinct bench: what a plan costs, for any plan and scenarios.
//
//   --target host: the core on this machine, ns per plan cycle (std::chrono
//     around each run of plan cycles, callbacks from a table indexed by ID),
//     the median over many repetitions of the whole scenario set;
//   --target atmega2560|atmega328p: the bench firmware (firmware/avr) in
//     simavr (firmware/harness): CPU cycles per plan cycle with and without
//     the callbacks, processTimers, the stack, RAM, flash and the load.
//
// Either way the run's trace must equal that of `instinct run` on the same
// plan and scenario; the exit status is 1 when it does not.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <filesystem>
#include <sstream>

#include "commands.h"
#include "instinct/host/link.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "instinct/image.h"
#if INSTINCT_BENCH_AVR
#include "avr_harness.h"
#include "bench_profile.h"
#endif

#ifndef INSTINCT_FIRMWARE_DIR
#define INSTINCT_FIRMWARE_DIR ""
#endif

namespace instinct::cli {

namespace {

using json = nlohmann::ordered_json;
constexpr uint32_t kFcpu = 16000000;

struct BenchOptions {
  std::string plan;
  std::vector<std::string> scenarios;
  std::string target = "host";
  int ids = 0;  // 0: 8 when the plan fits 8-bit IDs, else 16 (idsFor)
  std::string engine = "core";
  std::string format = "text";
  std::string firmware = INSTINCT_FIRMWARE_DIR;
  bool events = false;
  bool lenient = false;  // skip refused plan lines, as the 2016 robot did
  int repeat = 0;  // host: 0 picks a number
  bool profile = false;  // AVR: cycles, calls and stack per function
  std::string profileAddresses;  // AVR: and cycles per instruction address, to this file
};

// --- figures --------------------------------------------------------------------

struct Stats {
  size_t n = 0;
  double min = 0, median = 0, max = 0, mean = 0;
};

// Median: the lower middle value, so that it is always one that was measured.
template <class T>
Stats stats(std::vector<T> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = v.size();
  s.min = static_cast<double>(v.front());
  s.max = static_cast<double>(v.back());
  s.median = static_cast<double>(v[(v.size() - 1) / 2]);
  double sum = 0;
  for (const T& x : v) sum += static_cast<double>(x);
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

json statsJson(const Stats& s, bool integral) {
  if (!s.n) return nullptr;
  json j;
  auto num = [&](double x) { return integral ? json(static_cast<uint64_t>(x)) : json(x); };
  j["min"] = num(s.min);
  j["median"] = num(s.median);
  j["max"] = num(s.max);
  j["mean"] = std::round(s.mean * 10) / 10;
  return j;
}

// A scenario as the text report names it.
std::string shortName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string triple(const Stats& s, int precision = 0) {
  if (!s.n) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << s.min << " / " << s.median << " / " << s.max;
  return o.str();
}

template <class Id>
std::vector<uint8_t> imageWith(const std::string& text, const std::string& file, bool lenient) {
  host::Diagnostics diags;
  host::HostPlanner<Id> hp;
  if (!hp.loadText(text, file, lenient, diags)) return {};
  std::vector<uint8_t> image(imageBytes(hp.core().counts()));
  image.resize(writeImage(hp.core(), image.data(), image.size()));
  return image;
}

}  // namespace

std::vector<uint8_t> planImageOf(const std::string& text, const std::string& file, int ids, bool lenient) {
  return ids == 16 ? imageWith<uint16_t>(text, file, lenient) : imageWith<uint8_t>(text, file, lenient);
}

// --- the plan as the robot receives it ------------------------------------------------

std::vector<std::string> commandLines(const std::string& text) { return host::planCommandLines(text); }

namespace {

struct Loaded {
  std::string planText;
  std::vector<std::string> lines;
  std::vector<host::Scenario> scenarios;
};

template <class Id>
bool load(const BenchOptions& o, Loaded& l) {
  host::Diagnostics diags;
  host::HostPlanner<Id> p;
  bool ok = host::readPlanFile(o.plan, l.planText, diags) && p.loadText(l.planText, o.plan, o.lenient, diags);
  l.scenarios.resize(o.scenarios.size());
  for (size_t i = 0; i < o.scenarios.size(); ++i)
    ok = host::loadScenarioFile(o.scenarios[i], IdTraits<Id>::kBits, l.scenarios[i], diags) && ok;
  for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
  l.lines = commandLines(l.planText);
  return ok;
}

// The trace of `instinct run` (--engine core or image) on the plan.
template <class Id>
std::string referenceTrace(const BenchOptions& o, const Loaded& l, const host::Scenario& sc) {
  host::Diagnostics diags;
  host::HostPlanner<Id> hp;
  hp.loadText(l.planText, o.plan, o.lenient, diags);
  std::vector<uint8_t> image, rt;
  std::unique_ptr<ImagePlanner<Id, RamMem>> ip;
  std::unique_ptr<host::TraceTarget> target;
  if (o.engine == "image") {
    image.resize(imageBytes(hp.core().counts()));
    writeImage(hp.core(), image.data(), image.size());
    rt.resize(ImagePlanner<Id, RamMem>::runtimeBytesFor(image.data(), image.size()));
    ip = std::make_unique<ImagePlanner<Id, RamMem>>(Env());
    ip->attach(image.data(), image.size(), rt.data(), rt.size());
    target = std::make_unique<host::CoreTraceTarget<ImagePlanner<Id, RamMem>>>(*ip);
  } else {
    target = std::make_unique<host::CoreTraceTarget<host::HostPlanner<Id>>>(hp);
  }
  host::TraceOptions topt;
  topt.events = o.events;
  std::string out;
  host::runScenario(*target, sc, topt, [&](const std::string& line) { out += line + "\n"; });
  return out;
}

template <class Id>
std::vector<uint8_t> planImage(const BenchOptions& o, const Loaded& l) {
  return planImageOf(l.planText, o.plan, IdTraits<Id>::kBits, o.lenient);
}

struct Report {
  json j;
  std::vector<std::string> text;
  bool matches = true;
};

bool has(const json& j, const char* key) { return j.is_object() && j.contains(key); }

json scenarioHead(const std::string& file, const host::Scenario& sc) {
  json s;
  s["file"] = file;
  s["cycles"] = sc.cycles();
  return s;
}

// --- host -------------------------------------------------------------------------

// The scenario's world as two tables indexed by ID, so that a callback costs
// one load. The traced variant writes trace lines as well (the check run).
struct TableWorld {
  std::vector<int16_t> senses = std::vector<int16_t>(65536, 0);
  std::vector<Status> actions = std::vector<Status>(65536, SUCCESS);
  std::string* trace = nullptr;

  void reset() {
    std::fill(senses.begin(), senses.end(), 0);
    std::fill(actions.begin(), actions.end(), SUCCESS);
  }
  void apply(const host::Directive& d) {
    if (d.type == host::Directive::Sense) senses[static_cast<uint16_t>(d.a)] = static_cast<int16_t>(d.b);
    if (d.type == host::Directive::Action) actions[static_cast<uint16_t>(d.a)] = static_cast<Status>(d.b);
  }
  static int16_t readSense(void* c, uint16_t id) { return static_cast<TableWorld*>(c)->senses[id]; }
  static Status executeAction(void* c, uint16_t id, int16_t, bool) {
    return static_cast<TableWorld*>(c)->actions[id];
  }
  static int16_t readSenseTraced(void* c, uint16_t id) {
    TableWorld& w = *static_cast<TableWorld*>(c);
    *w.trace += "sense " + std::to_string(id) + " " + std::to_string(w.senses[id]) + "\n";
    return w.senses[id];
  }
  static Status executeActionTraced(void* c, uint16_t id, int16_t value, bool check) {
    TableWorld& w = *static_cast<TableWorld*>(c);
    *w.trace += "action " + std::to_string(id) + " " + std::to_string(value) + (check ? " 1" : " 0") + " -> " +
                host::statusLetter(w.actions[id]) + "\n";
    return w.actions[id];
  }
  static void onEvent(void* c, const MonitorEvent& e) {
    TableWorld& w = *static_cast<TableWorld*>(c);
    *w.trace += std::string("event ") + host::eventName(e.event) + " ";
    *w.trace += e.event == Event::Sense ? std::to_string(e.senseID) + " " + std::to_string(e.value)
                                        : std::to_string(e.id);
    *w.trace += "\n";
  }
  Env env() {
    Env e;
    e.context = this;
    e.readSense = trace ? readSenseTraced : readSense;
    e.executeAction = trace ? executeActionTraced : executeAction;
    return e;
  }
};

// The core planner as the robot builds it: command lines through runCommand
// into memory it asks for, then check(); or a binary image attached.
template <class Id>
class HostCore {
 public:
  HostCore() = default;
  HostCore(const HostCore&) = delete;
  HostCore& operator=(const HostCore&) = delete;

  // lenient: a refused line is skipped, as the 2016 robot skipped it.
  bool buildFromLines(const std::vector<std::string>& lines, bool lenient) {
    PlannerConfig<Id> c;
    c.reserve = reserve;
    c.context = &mem_;
    planner_ = std::make_unique<Planner<Id>>(c);
    for (const std::string& l : lines)
      if (!runCommand(*planner_, l.data(), l.size()).ok() && !lenient) return false;
    return planner_->check();
  }
  bool attach(const std::vector<uint8_t>& image) {
    image_ = std::make_unique<ImagePlanner<Id, RamMem>>(Env());
    mem_.assign(ImagePlanner<Id, RamMem>::runtimeBytesFor(image.data(), image.size()), 0);
    return image_->attach(image.data(), image.size(), mem_.data(), mem_.size());
  }
  void setEnv(const Env& e) {
    if (planner_) planner_->setEnv(e);
    if (image_) image_->setEnv(e);
  }
  void setMonitor(const Monitor* m) {
#if INSTINCT_MONITOR
    if (planner_) {
      planner_->attachMonitor(m);
      planner_->setGlobalMonitorFlags(m ? kAllEvents : 0);
    }
    if (image_) {
      image_->attachMonitor(m);
      image_->setGlobalMonitorFlags(m ? kAllEvents : 0);
    }
#else
    (void)m;
#endif
  }
  Status runPlan() { return planner_ ? planner_->runPlan() : image_->runPlan(); }
  void processTimers(uint16_t t) { planner_ ? planner_->processTimers(t) : image_->processTimers(t); }
  // What `S S` says (the plan's RAM), or the image's runtime state.
  size_t ramBytes() {
    if (!planner_) return mem_.size();
    std::string reply;
    Output out;
    out.context = &reply;
    out.line = [](void* c, const char* text, uint8_t n) { static_cast<std::string*>(c)->assign(text, n); };
    static const char kQuery[] = "S S";
    runCommand(*planner_, kQuery, sizeof kQuery - 1, &out);
    return static_cast<size_t>(std::strtoul(reply.c_str(), nullptr, 10));
  }

 private:
  static uint8_t* reserve(void* context, size_t bytes) {
    auto* m = static_cast<std::vector<uint8_t>*>(context);
    m->assign(bytes, 0);
    return m->data();
  }
  std::vector<uint8_t> mem_;
  std::unique_ptr<Planner<Id>> planner_;
  std::unique_ptr<ImagePlanner<Id, RamMem>> image_;
};

using Clock = std::chrono::steady_clock;
double nsSince(Clock::time_point t0) { return std::chrono::duration<double, std::nano>(Clock::now() - t0).count(); }

template <class Id>
bool buildHost(const BenchOptions& o, HostCore<Id>& c, const std::vector<std::string>& lines,
               const std::vector<uint8_t>& image) {
  return o.engine == "image" ? c.attach(image) : c.buildFromLines(lines, o.lenient);
}

template <class Id>
int benchHost(const BenchOptions& o, const Loaded& l, Report& rep) {
  const std::vector<uint8_t> image = o.engine == "image" ? planImage<Id>(o, l) : std::vector<uint8_t>();
  auto world = std::make_unique<TableWorld>();

  // The check run: the same planner and world, traced.
  std::vector<bool> matches;
  size_t ramBytes = 0;
  for (size_t i = 0; i < l.scenarios.size(); ++i) {
    HostCore<Id> c;
    if (!buildHost(o, c, l.lines, image)) {
      std::cerr << o.plan << ": the plan did not build from its command lines\n";
      return 1;
    }
    ramBytes = c.ramBytes();
    std::string trace;
    world->reset();
    world->trace = &trace;
    c.setEnv(world->env());
    Monitor monitor;
    monitor.context = world.get();
    monitor.onEvent = TableWorld::onEvent;
    c.setMonitor(o.events ? &monitor : nullptr);
    uint64_t n = 0;
    for (const host::Directive& d : l.scenarios[i].directives) {
      if (d.type == host::Directive::Timers) c.processTimers(static_cast<uint16_t>(d.a));
      if (d.type != host::Directive::Cycle) {
        world->apply(d);
        continue;
      }
      for (uint32_t k = 0; k < d.a; ++k) {
        trace += "cycle " + std::to_string(++n) + "\n";
        const Status r = c.runPlan();
        trace += std::string("result ") + host::statusLetter(r) + "\n";
      }
    }
    world->trace = nullptr;
    matches.push_back(trace == referenceTrace<Id>(o, l, l.scenarios[i]));
  }

  // The timed runs: every scenario once per repetition, each from a freshly
  // built planner; only runPlan (and, apart, processTimers and the build) timed.
  const size_t ns = l.scenarios.size();
  std::vector<std::vector<double>> perScenario(ns);
  std::vector<double> pooled, timerNs, loadNs;
  uint64_t totalCycles = 0;
  for (const host::Scenario& sc : l.scenarios) totalCycles += sc.cycles();
  const auto begin = Clock::now();
  for (int rep = 0;; ++rep) {
    if (o.repeat ? rep >= o.repeat
                 : rep >= 2000 || (rep >= 20 && nsSince(begin) > 5e8) || (rep >= 3 && nsSince(begin) > 5e9))
      break;
    double all = 0;
    for (size_t i = 0; i < ns; ++i) {
      HostCore<Id> c;
      const auto t0 = Clock::now();
      buildHost(o, c, l.lines, image);
      loadNs.push_back(nsSince(t0));
      world->reset();
      c.setEnv(world->env());
      // With --events the monitor is on here too, with a callback that does
      // nothing: the cost of emitting the events, not of printing them.
      Monitor quiet;
      quiet.onEvent = [](void*, const MonitorEvent&) {};
      c.setMonitor(o.events ? &quiet : nullptr);
      double spent = 0;
      for (const host::Directive& d : l.scenarios[i].directives) {
        if (d.type == host::Directive::Cycle) {
          const auto t1 = Clock::now();
          for (uint32_t k = 0; k < d.a; ++k) c.runPlan();
          spent += nsSince(t1);
        } else if (d.type == host::Directive::Timers) {
          const auto t1 = Clock::now();
          c.processTimers(static_cast<uint16_t>(d.a));
          timerNs.push_back(nsSince(t1));
        } else {
          world->apply(d);
        }
      }
      const uint64_t cycles = l.scenarios[i].cycles();
      if (cycles) perScenario[i].push_back(spent / static_cast<double>(cycles));
      all += spent;
    }
    if (totalCycles) pooled.push_back(all / static_cast<double>(totalCycles));
  }

  json& j = rep.j;
  json list = json::array();
  for (size_t i = 0; i < ns; ++i) {
    json s = scenarioHead(o.scenarios[i], l.scenarios[i]);
    json nsj = statsJson(stats(perScenario[i]), false);
    s["ns_per_cycle"] = nsj;
    s["trace_matches_host"] = static_cast<bool>(matches[i]);
    list.push_back(s);
    rep.matches = rep.matches && matches[i];
    std::ostringstream t;
    t << "  " << std::left << std::setw(24) << shortName(o.scenarios[i]) << std::right << std::setw(7) << l.scenarios[i].cycles()
      << "   " << std::setw(26) << triple(stats(perScenario[i]), 1) << "   "
      << (matches[i] ? "identical" : "DIFFERS");
    rep.text.push_back(t.str());
  }
  const Stats pooledStats = stats(pooled), timerStats = stats(timerNs), loadStats = stats(loadNs);
  j["scenarios"] = list;
  j["cycles"] = totalCycles;
  j["repetitions"] = pooled.size();
  j["net_cycles"] = nullptr;
  j["gross_cycles"] = nullptr;
  j["ns_per_cycle"] = statsJson(pooledStats, false);
  j["timers_ns"] = statsJson(timerStats, false);
  j["stack_bytes"] = nullptr;
  j["plan_ram_bytes"] = ramBytes;
  j["static_ram_bytes"] = nullptr;
  j["flash_bytes"] = nullptr;
  j["load_ms"] = loadStats.n ? json(loadStats.median / 1e6) : json(nullptr);
  j["trace_matches_host"] = rep.matches;

  std::ostringstream h;
  h << "  " << std::left << std::setw(24) << "scenario" << std::right << std::setw(7) << "cycles" << "   "
    << std::setw(26) << "ns/cycle min/median/max" << "   trace";
  rep.text.insert(rep.text.begin(), h.str());
  std::ostringstream t;
  t << "  " << std::left << std::setw(24) << "all" << std::right << std::setw(7) << totalCycles << "   " << std::setw(26)
    << triple(pooledStats, 1) << "   (median of " << pooled.size() << " repetitions)";
  rep.text.push_back(t.str());
  rep.text.push_back("processTimers: " + triple(timerStats, 1) + " ns");
  std::ostringstream lt;
  lt << "load: " << std::fixed << std::setprecision(1) << loadStats.median / 1e3 << " us median ("
     << (o.engine == "image" ? "attach the image" : std::to_string(l.lines.size()) + " command lines + check") << ")";
  rep.text.push_back(lt.str());
  rep.text.push_back("plan RAM: " + std::to_string(ramBytes) + " bytes (host layout)");
  return 0;
}

// --- AVR --------------------------------------------------------------------------

#if INSTINCT_BENCH_AVR
template <class Id>
int benchAvr(const BenchOptions& o, const Loaded& l, Report& rep) {
  const std::string store = o.engine == "image" ? "image" : "ram";
  const std::string tail = store + "-id" + std::to_string(o.ids) + "-" + o.target + ".elf";
  const std::string elf = o.firmware + "/bench-" + tail, base = o.firmware + "/base-" + tail;
  const avrbench::ElfInfo info = avrbench::readElf(elf), baseInfo = avrbench::readElf(base);
  if (!info.error.empty()) {
    std::cerr << "instinct bench: no bench firmware for " << o.target << " (" << info.error
              << "); build the firmware (avr-gcc) or pass --firmware DIR\n";
    return 1;
  }
  const std::vector<uint8_t> image = store == "image" ? planImage<Id>(o, l) : std::vector<uint8_t>();

  std::vector<uint64_t> gross, net, timers;
  std::vector<uint32_t> stack, stackAll;
  avrbench::Run first;
  uint64_t callbacks = 0;
  uint32_t untouched = UINT32_MAX, stackPeak = 0;
  avrbench::Profile planProfile, timersProfile;  // --profile: over all scenarios
  json list = json::array();
  for (size_t i = 0; i < l.scenarios.size(); ++i) {
    const host::Scenario& sc = l.scenarios[i];
    avrbench::Session s;
    s.mcu = o.target;
    s.elf = elf;
    s.frequency = kFcpu;
    avrbench::setScenario(s, sc);
    s.imageBuild = store == "image";
    s.idBits = o.ids;
    if (s.imageBuild)
      s.image = image;
    else
      s.planLines = l.lines;
    s.events = o.events;
    s.lenient = o.lenient;
    s.profile = o.profile || !o.profileAddresses.empty();
    avrbench::Run r = avrbench::run(s);
    if (!r.error.empty()) {
      std::cerr << "instinct bench: " << o.target << ", " << o.scenarios[i] << ": " << r.error << "\n";
      return 1;
    }
    const bool same = r.trace == referenceTrace<Id>(o, l, sc);
    rep.matches = rep.matches && same;
    if (!same) std::cerr << "instinct bench: " << o.scenarios[i] << ": the AVR trace differs from `instinct run`'s\n";
    gross.insert(gross.end(), r.gross.begin(), r.gross.end());
    net.insert(net.end(), r.net.begin(), r.net.end());
    timers.insert(timers.end(), r.timers.begin(), r.timers.end());
    stack.insert(stack.end(), r.stack.begin(), r.stack.end());
    stackAll.insert(stackAll.end(), r.stackWithCallbacks.begin(), r.stackWithCallbacks.end());
    callbacks += r.callbacks;
    untouched = std::min(untouched, r.ramUntouched);
    stackPeak = std::max(stackPeak, r.stackPeak);
    avrbench::merge(planProfile, r.planProfile);
    avrbench::merge(timersProfile, r.timersProfile);

    json sj = scenarioHead(o.scenarios[i], sc);
    sj["net_cycles"] = statsJson(stats(r.net), true);
    sj["gross_cycles"] = statsJson(stats(r.gross), true);
    sj["timers_cycles"] = statsJson(stats(r.timers), true);
    sj["stack_bytes"] = r.stack.empty() ? 0u : *std::max_element(r.stack.begin(), r.stack.end());
    sj["trace_matches_host"] = same;
    list.push_back(sj);
    std::ostringstream t;
    t << "  " << std::left << std::setw(24) << shortName(o.scenarios[i]) << std::right << std::setw(7) << sc.cycles() << "   "
      << std::setw(22) << triple(stats(r.net)) << "   " << std::setw(22) << triple(stats(r.gross)) << "   "
      << std::setw(5) << sj["stack_bytes"].get<uint32_t>() << "   " << (same ? "identical" : "DIFFERS");
    rep.text.push_back(t.str());
    if (i == 0) first = std::move(r);
  }

  const Stats netS = stats(net), grossS = stats(gross), timerS = stats(timers);
  const uint32_t stackMax = stack.empty() ? 0 : *std::max_element(stack.begin(), stack.end());
  const uint32_t stackAllMax = stackAll.empty() ? 0 : *std::max_element(stackAll.begin(), stackAll.end());
  const bool haveBase = baseInfo.error.empty();
  const double loadMs = static_cast<double>(first.loadCycles) * 1000.0 / kFcpu;
  json& j = rep.j;
  j["scenarios"] = list;
  j["cycles"] = net.size();
  j["net_cycles"] = statsJson(netS, true);
  j["gross_cycles"] = statsJson(grossS, true);
  j["callbacks_per_cycle"] = net.empty() ? 0.0 : std::round(10.0 * callbacks / net.size()) / 10;
  j["timers_cycles"] = statsJson(timerS, true);
  j["ns_per_cycle"] = netS.n ? json{{"median", netS.median * 1e9 / kFcpu}} : json(nullptr);
  j["stack_bytes"] = stackMax;
  j["stack_bytes_with_callbacks"] = stackAllMax;
  j["plan_ram_bytes"] = first.planRamBytes;
  j["static_ram_bytes"] = info.staticRam();
  j["core_static_ram_bytes"] = haveBase ? json(static_cast<int64_t>(info.staticRam()) - baseInfo.staticRam())
                                        : json(nullptr);
  j["ram_bytes"] = first.ramBytes;
  j["ram_untouched_bytes"] = untouched;
  j["stack_peak_bytes"] = stackPeak;
  j["flash_bytes"] = haveBase ? json(static_cast<int64_t>(info.flash()) - baseInfo.flash()) : json(nullptr);
  j["flash_measured_as"] = store == "image" ? "core (image planner + engine): text+data of bench ELF - baseline ELF"
                                            : "core + command interpreter: text+data of bench ELF - baseline ELF";
  json fwj;
  fwj["elf"] = elf;
  fwj["text"] = info.text;
  fwj["data"] = info.data;
  fwj["bss"] = info.bss;
  fwj["baseline_elf"] = base;
  fwj["baseline_text"] = haveBase ? json(baseInfo.text) : json(nullptr);
  fwj["baseline_data"] = haveBase ? json(baseInfo.data) : json(nullptr);
  fwj["baseline_bss"] = haveBase ? json(baseInfo.bss) : json(nullptr);
  fwj["image_area_bytes"] = info.imageAreaBytes;
  fwj["monitor"] = first.monitor != 0;
  fwj["counters"] = first.counters != 0;
  j["firmware"] = fwj;
  if (store == "image") j["plan_image_bytes"] = image.size();
  j["load_calls"] = first.load.size();
  j["load_cycles"] = first.loadCycles;
  j["load_ms"] = loadMs;
  if (store != "image" && !first.load.empty()) {
    // The last call is the check; the others are the command lines.
    const std::vector<uint64_t> commands(first.load.begin(), first.load.end() - 1);
    j["load_command_cycles"] = statsJson(stats(commands), true);
    j["load_check_cycles"] = first.load.back();
  }
  j["f_cpu"] = kFcpu;
  j["trace_matches_host"] = rep.matches;
  if (o.lenient) j["skipped_plan_lines"] = first.skipped;

  std::ostringstream h;
  h << "  " << std::left << std::setw(24) << "scenario" << std::right << std::setw(7) << "cycles" << "   "
    << std::setw(22) << "net min/median/max" << "   " << std::setw(22) << "with callbacks" << "   "
    << std::setw(5) << "stack" << "   trace";
  rep.text.insert(rep.text.begin(), h.str());
  std::ostringstream t;
  t << "  " << std::left << std::setw(24) << "all" << std::right << std::setw(7) << net.size() << "   "
    << std::setw(22) << triple(netS) << "   " << std::setw(22) << triple(grossS) << "   " << std::setw(5) << stackMax;
  rep.text.push_back(t.str());
  std::ostringstream x;
  x << std::fixed << std::setprecision(1) << "(CPU cycles per plan cycle; " << j["callbacks_per_cycle"].get<double>()
    << " callbacks a cycle; net median " << netS.median * 1e6 / kFcpu << " us at 16 MHz)";
  rep.text.push_back(x.str());
  rep.text.push_back("processTimers: " + triple(timerS) + " cycles");
  for (const std::string& s : first.skipped) rep.text.push_back("skipped (--lenient): " + s);
  std::ostringstream lt;
  lt << "load: " << first.loadCycles << " cycles = " << std::fixed << std::setprecision(2) << loadMs << " ms ("
     << (store == "image" ? std::string("attach the image") : std::to_string(l.lines.size()) + " command lines + check")
     << ")";
  if (has(j, "load_check_cycles"))
    lt << "; a command " << triple(stats(std::vector<uint64_t>(first.load.begin(), first.load.end() - 1)))
       << " cycles, the check " << first.load.back();
  rep.text.push_back(lt.str());
  rep.text.push_back("stack: " + std::to_string(stackMax) + " bytes below runPlan's caller (" +
                     std::to_string(stackAllMax) + " with the callbacks); deepest of the whole run " +
                     std::to_string(stackPeak) + " bytes below the top of RAM");
  rep.text.push_back("RAM: plan " + std::to_string(first.planRamBytes) + " bytes, static " +
                     std::to_string(info.staticRam()) + " bytes (.data+.bss), " + std::to_string(untouched) + " of " +
                     std::to_string(first.ramBytes) + " never touched");
  if (haveBase)
    rep.text.push_back(std::string("flash: ") + (store == "image" ? "core " : "core + command interpreter ") +
                       std::to_string(static_cast<int64_t>(info.flash()) - baseInfo.flash()) + " bytes (" +
                       std::to_string(info.flash()) + " - baseline " + std::to_string(baseInfo.flash()) + ")");
  if (o.profile) {
    // The load is the same in every scenario: the first one's.
    auto sum = [](const std::vector<uint64_t>& v) { return std::accumulate(v.begin(), v.end(), uint64_t{0}); };
    addProfile(j, rep.text, first.functions, {"profile", "plan", "plan cycles", "cycle", &planProfile, sum(net)});
    addProfile(j, rep.text, first.functions,
               {"profile_load", "load", "load (runCommand lines and check, or attach)", "call", &first.loadProfile,
                first.loadCycles});
    addProfile(j, rep.text, first.functions,
               {"profile_timers", "timers", "processTimers", "call", &timersProfile, sum(timers)});
  }
  if (!o.profileAddresses.empty()) {
    std::ofstream out(o.profileAddresses);
    const std::pair<const char*, const avrbench::Profile*> phases[] = {
        {"plan", &planProfile}, {"load", &first.loadProfile}, {"timers", &timersProfile}};
    for (const auto& ph : phases)
      for (size_t a = 0; a < ph.second->byAddress.size(); ++a)
        if (ph.second->byAddress[a]) out << ph.first << " " << std::hex << a << std::dec << " " << ph.second->byAddress[a] << "\n";
    if (!out) {
      std::cerr << "instinct bench: cannot write " << o.profileAddresses << "\n";
      return 1;
    }
  }
  return 0;
}
#endif

template <class Id>
int bench(const BenchOptions& o) {
  Loaded l;
  if (!load<Id>(o, l)) return 1;
  Report rep;
  rep.j["target"] = o.target;
  rep.j["plan"] = o.plan;
  rep.j["engine"] = o.engine;
  rep.j["ids"] = o.ids;
  rep.j["events"] = o.events;
  int rc = 0;
  if ((o.profile || !o.profileAddresses.empty()) && o.target == "host") {
    std::cerr << "instinct bench: --profile is for the AVR targets\n";
    return 1;
  }
  if (o.target == "host") {
    rc = benchHost<Id>(o, l, rep);
  } else {
#if INSTINCT_BENCH_AVR
    rc = benchAvr<Id>(o, l, rep);
#else
    std::cerr << "instinct bench: this build has no simavr harness (libsimavr-dev, libelf-dev): "
              << "only --target host works\n";
    rc = 1;
#endif
  }
  if (rc) return rc;
  if (o.format == "json") {
    std::cout << rep.j.dump(2) << "\n";
  } else {
    std::cout << "instinct bench: " << o.plan << " on " << o.target << ", "
              << (o.engine == "image" ? "binary image" : "built from text commands") << ", " << o.ids
              << "-bit IDs" << (o.events ? ", every monitor event on" : "") << "\n";
    for (const std::string& line : rep.text) std::cout << line << "\n";
  }
  return rep.matches ? 0 : 1;
}

}  // namespace

void addBench(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* b = app.add_subcommand(
      "bench", "Measure a plan under scenarios: ns per cycle on the host, or CPU cycles, stack, RAM and flash on a "
               "simulated AVR (simavr)");
  b->add_option("plan", o->plan, "plan file (.inst)")->required()->check(CLI::ExistingFile);
  b->add_option("--scenario", o->scenarios, "scenario file; repeat for several (figures are pooled)")
      ->required()
      ->expected(1)
      ->allow_extra_args(false)  // one file per --scenario: the plan may follow
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::ExistingFile);
  b->add_option("--target", o->target, "host, atmega2560 or atmega328p")
      ->check(CLI::IsMember({"host", "atmega2560", "atmega328p"}));
  b->add_option("--ids", o->ids, "element ID width: 8 or 16 (default: 8 when the plan fits, else 16)")->check(CLI::IsMember({8, 16}));
  b->add_option("--engine", o->engine, "core (plan built in RAM from text commands) or image (binary image)")
      ->check(CLI::IsMember({"core", "image"}));
  b->add_option("--format", o->format, "text or json")->check(CLI::IsMember({"text", "json"}));
  b->add_option("--firmware", o->firmware, "folder of the bench firmware ELFs (AVR targets)");
  b->add_flag("--events", o->events, "attach a monitor with every event on (the trace gets the event lines)");
  b->add_flag("--lenient", o->lenient, "skip refused plan lines with a warning, as the 2016 robot did");
  b->add_option("--repeat", o->repeat, "host: repetitions of the scenarios (default: as many as fit in 0.5 s)")
      ->check(CLI::NonNegativeNumber);
  b->add_flag("--profile", o->profile,
              "AVR: cycles, calls and stack per function of the firmware (plan cycles, load, processTimers)");
  b->add_option("--profile-addresses", o->profileAddresses,
                 "AVR: write the cycles of each instruction address (hex), by phase, to this file, to read "
                 "against avr-objdump -d");
  b->callback([o] {
    o->ids = idsFor(o->plan, o->lenient, o->ids, "instinct bench");
    setExitCode(o->ids == 8 ? bench<uint8_t>(*o) : bench<uint16_t>(*o));
  });
}

}  // namespace instinct::cli
