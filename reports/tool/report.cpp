#include "report.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "bench_run.h"
#include "format.h"
#include "gate.h"
#include "json_file.h"
#include "process.h"
#include "svg.h"

namespace instinct::report {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kTargets[] = {"atmega2560", "atmega328p"};
const char* const kEngines[] = {"core", "image"};
// Kinds as `instinct info --format json` names them, in the order a plan
// cycle meets them.
const char* const kKinds[] = {"drive", "competence", "competence_element", "action_pattern",
                              "action_pattern_element", "action"};
const char* const kKindNames[] = {"Drive", "Competence", "Competence element", "Action pattern",
                                  "Action pattern element", "Action"};

// --- what is measured ---------------------------------------------------------------

struct AvrRun {
  BenchSpec spec;
  BenchRun run;
};

struct PlanItem {
  std::string label;   // "plans/latching", "r5/Plan6"
  std::string file;    // relative to the project
  std::string origin;  // "project" or "corpus"
  std::vector<std::string> scenarios;
  std::vector<std::string> generatedBy;  // per scenario: the command that wrote it, or ""
  bool loads = false, lenient = false;
  std::string loadError;
  json info;  // instinct info --format json
  json check;  // instinct check --format json (null when it could not run)
  std::vector<std::string> checkCommand;
  std::vector<AvrRun> avr;
  std::string avrSkipped;  // why there are no AVR runs

  bool fits8() const { return info.value("fits_8bit", false); }
  int ids() const { return fits8() ? 8 : 16; }
  double elements() const { return info.value("elements", 0.0); }
  const AvrRun* find(const std::string& target, const std::string& engine, int ids) const {
    for (const AvrRun& r : avr)
      if (r.spec.target == target && r.spec.engine == engine && r.spec.ids == ids) return &r;
    return nullptr;
  }
  const json* bench(const std::string& target, const std::string& engine, int ids) const {
    const AvrRun* r = find(target, engine, ids);
    return r && r->run.ok ? &r->run.bench : nullptr;
  }
};

// A number inside a bench's JSON ("net_cycles.median"), NaN when absent.
double at(const json* j, const std::string& path) {
  if (!j) return kNaN;
  const json* v = j;
  std::istringstream parts(path);
  for (std::string p; std::getline(parts, p, '.');) {
    if (!v->is_object() || !v->contains(p)) return kNaN;
    v = &(*v)[p];
  }
  return v->is_number() ? v->get<double>() : kNaN;
}

// The host benchmarks' medians by run name.
struct HostBench {
  bool ran = false;
  std::string why;  // not ran: why
  std::vector<std::string> command;
  json context;
  std::map<std::string, json> byName;
  double seconds = 0;

  double time(const std::string& name, const char* field = "cpu_time") const {
    auto it = byName.find(name);
    return it == byName.end() ? kNaN : it->second.value(field, kNaN);
  }
  std::vector<Point> sweep(const std::string& shape, const char* xCounter = "elements") const {
    std::vector<Point> p;
    for (const auto& [name, b] : byName)
      if (name.rfind("cycle/sweep/" + shape + "/", 0) == 0 && name.find("/ids16/") != std::string::npos)
        p.push_back({b.value(xCounter, kNaN), b.value("cpu_time", kNaN)});
    std::sort(p.begin(), p.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    return p;
  }
};

// The worst case's growth is fitted from this many drives up: below it the
// cycle's fixed part (the active drive's subtree, about 30 ns) is a large
// share, and a cost linear in drives fits well under 1 (0.91 over 11 to 6,500
// drives, against 0.97 from 100).
constexpr double kWorstFitFromDrives = 100;

struct TargetRow {
  std::string id, target, limit, value, basis;
  double number = kNaN;
  int met = -1;  // 1 met, 0 not met, -1 not measured
};

std::string rel(const std::string& p, const std::string& root) {
  return fs::weakly_canonical(p).lexically_proximate(fs::weakly_canonical(root)).string();
}

struct Context {
  ReportOptions o;
  Roots roots;
  bool corpus = false;
  std::string instinct, instinctBench;
  std::vector<std::string> notes;
  std::vector<PlanItem> plans;
  HostBench host;
  std::map<std::string, BenchRun> cache;
  Progress progress;
  json scenariosConfig, baseline;
  Budget budget;
  bool budgetRead = false;
  std::string budgetError;
  GateResult gate;
  std::vector<EntryFigures> gateFigures;
  std::vector<TargetRow> targets;

  void note(const std::string& n) {
    notes.push_back(n);
    progress.note(n);
  }
  const PlanItem* plan(const std::string& label) const {
    for (const PlanItem& p : plans)
      if (p.label == label) return &p;
    return nullptr;
  }
  // The report's runs and the gate's name the same files differently
  // (relative, or through the budget's roots): one run for both.
  BenchRun runCached(BenchSpec s) {
    s.plan = rel(s.plan, o.root);
    for (std::string& sc : s.scenarios) sc = rel(sc, o.root);
    auto it = cache.find(s.key());
    if (it != cache.end()) return it->second;
    BenchRun r = runBench(instinct, s);
    cache[s.key()] = r;
    return r;
  }
};

// The bench's words for a build without the firmware or the harness.
bool missingFirmware(const std::string& error) {
  return error.find("no bench firmware") != std::string::npos || error.find("no simavr harness") != std::string::npos;
}

std::string today() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string firstLine(const std::string& s) {
  std::string l = s.substr(0, s.find('\n'));
  while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.pop_back();
  return l;
}

// --- 1. the plans and their scenarios -------------------------------------------------

void discoverPlans(Context& c) {
  std::vector<fs::path> project, corpus;
  for (const auto& e : fs::directory_iterator(c.o.root + "/plans"))
    if (e.path().extension() == ".inst") project.push_back(e.path());
  std::sort(project.begin(), project.end());
  for (const fs::path& p : project) {
    PlanItem it;
    it.file = rel(p.string(), c.o.root);
    it.label = "plans/" + p.stem().string();
    it.origin = "project";
    fs::path sc = p;
    sc.replace_extension(".scenario");
    if (fs::exists(sc)) {
      it.scenarios.push_back(rel(sc.string(), c.o.root));
      it.generatedBy.push_back("");
    }
    c.plans.push_back(it);
  }
  c.corpus = !c.o.shared.empty() && fs::is_directory(c.o.shared);
  if (!c.corpus) {
    c.note("the corpus " + (c.o.shared.empty() ? std::string("(INSTINCT_SHARED_PLANS)") : c.o.shared) +
           " is absent: reporting on plans/ only; the targets on r5/Plan6 are not measured");
    return;
  }
  for (const auto& e : fs::recursive_directory_iterator(c.o.shared))
    if (e.path().extension() == ".inst" && e.path().stem().string().find("-Names") == std::string::npos)
      corpus.push_back(e.path());
  std::sort(corpus.begin(), corpus.end());
  const Field listed = Field(c.scenariosConfig, c.o.root + "/reports/scenarios.json")["corpus"];
  for (const fs::path& p : corpus) {
    PlanItem it;
    it.file = rel(p.string(), c.o.root);
    it.label = fs::weakly_canonical(p).replace_extension("").lexically_proximate(fs::weakly_canonical(c.o.shared)).string();
    it.origin = "corpus";
    if (listed.has(it.label.c_str())) {
      const Field l = listed[it.label.c_str()];
      for (size_t i = 0; i < l.size(); ++i) {
        it.scenarios.push_back(l.at(i).string());
        it.generatedBy.push_back("");
      }
    }
    c.plans.push_back(it);
  }
}

// A plan without a scenario gets one from the project's generator, always
// with the same arguments: the same plan gives the same scenario.
void generateScenario(Context& c, PlanItem& p) {
  const Field g = Field(c.scenariosConfig, c.o.root + "/reports/scenarios.json")["generated_scenario"];
  std::vector<std::string> cmd = {c.o.python, g["tool"].string(), p.file};
  const Field args = g["args"];
  for (size_t i = 0; i < args.size(); ++i) cmd.push_back(args.at(i).string());
  const std::string dir = c.o.build + "/reports/scenarios";
  fs::create_directories(dir);
  std::string name = p.label;
  std::replace(name.begin(), name.end(), '/', '-');
  const std::string file = rel(dir + "/" + name + ".scn", c.o.root);
  const ProcessResult r = runProcess(cmd);
  if (r.status != 0) {
    c.note(p.label + ": no scenario (" + commandLine(cmd) + ": " + firstLine(r.err) + ")");
    return;
  }
  writeTextFile(file, r.out);
  p.scenarios.push_back(file);
  p.generatedBy.push_back(commandLine(cmd) + " > " + file);
}

void loadInfo(Context& c, PlanItem& p) {
  for (bool lenient : {false, true}) {
    std::vector<std::string> cmd = {c.instinct, "info", p.file, "--format", "json"};
    if (lenient) cmd.push_back("--lenient");
    const ProcessResult r = runProcess(cmd);
    if (r.status == 0) {
      p.info = json::parse(r.out);
      p.loads = true;
      p.lenient = lenient;
      return;
    }
    if (!lenient) p.loadError = firstLine(r.err);
  }
}

// `instinct check` as a user would run it: the plan's ID width, leniently
// when it only loads so, with its names file (PLAN-Names.inst) when there is
// one. Exit status 1 and 2 are findings, not failures.
void checkPlan(Context& c, PlanItem& p) {
  // With part 4, the exploration, at its default state limit.
  std::vector<std::string> cmd = {c.instinct, "check", p.file, "--format", "json", "--explore", "--ids",
                                  std::to_string(p.loads ? p.ids() : 16)};
  if (p.lenient) cmd.push_back("--lenient");
  fs::path names = fs::path(p.file).parent_path() / (fs::path(p.file).stem().string() + "-Names.inst");
  if (fs::exists(fs::path(c.o.root) / names)) {
    cmd.push_back("--names");
    cmd.push_back(names.string());
  }
  // With the ATmega2560's bounds (stack, CPU cycles) when this build has its
  // firmware; else without.
  std::vector<std::string> withTarget = cmd;
  withTarget.insert(withTarget.end(), {"--target", "atmega2560"});
  ProcessResult r = runProcess(withTarget);
  p.checkCommand = withTarget;
  if (missingFirmware(r.err)) {
    r = runProcess(cmd);
    p.checkCommand = cmd;
  }
  try {
    if (r.status <= 2) p.check = json::parse(r.out);
  } catch (const json::exception&) {
    p.check = nullptr;
  }
  if (p.check.is_null()) c.note(p.label + ": instinct check failed (" + firstLine(r.err) + ")");
}

// --- 2. measuring ---------------------------------------------------------------------

std::vector<BenchSpec> avrSpecs(const PlanItem& p) {
  std::vector<BenchSpec> out;
  for (const char* t : kTargets)
    for (const char* e : kEngines)
      for (int ids : {8, 16}) {
        if (ids == 8 && !p.fits8()) continue;
        BenchSpec s;
        s.plan = p.file;
        s.scenarios = p.scenarios;
        s.target = t;
        s.engine = e;
        s.ids = ids;
        s.lenient = p.lenient;
        out.push_back(s);
      }
  return out;
}

// Google Benchmark writes NaN (the cv of a counter that is always 0), which
// JSON does not have: such values become null.
std::string withoutNaN(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    bool replaced = false;
    if (text[i] == ':' )
      for (const char* bad : {" NaN", " -NaN", " nan", " -nan", " inf", " -inf", " Infinity", " -Infinity"}) {
        const size_t n = std::char_traits<char>::length(bad);
        const size_t end = i + 1 + n;
        if (text.compare(i + 1, n, bad) == 0 && (end >= text.size() || text[end] == ',' || text[end] == '\n')) {
          out += ": null";
          i = end;
          replaced = true;
          break;
        }
      }
    if (!replaced) out += text[i++];
  }
  return out;
}

void runHostBenchmarks(Context& c) {
  HostBench& h = c.host;
  if (!c.o.hostBenchmarks) {
    h.why = "not run (--no-host-benchmarks)";
    return;
  }
  if (!fs::exists(c.instinctBench)) {
    h.why = c.instinctBench + " is not built (Google Benchmark, libbenchmark-dev, missing?)";
    c.note("host benchmarks skipped: " + h.why);
    return;
  }
  const std::string out = c.o.build + "/reports/host-benchmarks.json";
  fs::create_directories(c.o.build + "/reports");
  char minTime[32];
  std::snprintf(minTime, sizeof minTime, "%g", c.o.minTime);
  h.command = {c.instinctBench,
               std::string("--benchmark_min_time=") + minTime,
               "--benchmark_repetitions=" + std::to_string(c.o.repetitions),
               "--benchmark_report_aggregates_only=true",
               "--benchmark_out=" + out,
               "--benchmark_out_format=json",
               "--benchmark_format=console",
               "--benchmark_color=false"};
  // One progress line per benchmark: its median line of the console output.
  const ProcessResult r = runProcess(h.command, [&](const std::string& line) {
    const size_t sp = line.find(' ');
    const std::string name = line.substr(0, sp);
    const bool aggregated = c.o.repetitions > 1;
    if (name.empty() || name.find('/') == std::string::npos) return;
    if (aggregated && name.size() > 7 && name.compare(name.size() - 7, 7, "_median") == 0)
      c.progress.step("host " + name.substr(0, name.size() - 7));
    else if (!aggregated)
      c.progress.step("host " + name);
  });
  h.seconds = r.seconds;
  if (r.status != 0) {
    h.why = commandLine(h.command) + " failed: " + firstLine(r.err);
    c.note("host benchmarks: " + h.why);
    return;
  }
  json j;
  try {
    j = json::parse(withoutNaN(readTextFile(out)));
  } catch (const json::parse_error& e) {
    throw InputError(out + ": not valid JSON: " + e.what());
  }
  h.context = j.value("context", json::object());
  for (const json& b : j.value("benchmarks", json::array())) {
    const std::string agg = b.value("aggregate_name", "");
    if (c.o.repetitions > 1 ? agg != "median" : !agg.empty()) continue;
    h.byName[b.value("run_name", b.value("name", ""))] = b;
  }
  h.ran = true;
}

size_t hostBenchmarkCount(const Context& c) {
  if (!c.o.hostBenchmarks || !fs::exists(c.instinctBench)) return 0;
  const ProcessResult r = runProcess({c.instinctBench, "--benchmark_list_tests=true"});
  return static_cast<size_t>(std::count(r.out.begin(), r.out.end(), '\n'));
}

// --- 3. the targets ---------------------------------------------------------------------

std::string metText(int met) { return met == 1 ? "met" : met == 0 ? "**not met**" : "not measured"; }

void computeTargets(Context& c) {
  const PlanItem* p6 = c.plan("r5/Plan6");
  const json* core = p6 ? p6->bench("atmega2560", "core", 8) : nullptr;
  const json* image = p6 ? p6->bench("atmega2560", "image", 8) : nullptr;
  const double el = p6 ? p6->elements() : kNaN;
  const std::string why = !c.corpus ? "corpus absent" : !p6 ? "r5/Plan6 not found" : "";
  auto add = [&](const std::string& id, const std::string& target, const std::string& limitText, double limit,
                 double value, int decimals, const std::string& unit, const std::string& basis) {
    TargetRow t;
    t.id = id;
    t.target = target;
    t.limit = limitText;
    t.number = value;
    t.value = std::isnan(value) ? (why.empty() ? "-" : why) : fmtNum(value, decimals) + unit;
    t.met = std::isnan(value) ? -1 : value <= limit ? 1 : 0;
    t.basis = basis;
    c.targets.push_back(t);
  };
  const std::string run = "r5/Plan6, ATmega2560, 8-bit IDs, plan built from text, six worlds pooled";
  add("net_cycles_median", "CPU cycles per plan cycle, median (net of callbacks)", "≤ 600", 600,
      at(core, "net_cycles.median"), 0, "", run);
  add("net_cycles_max", "CPU cycles per plan cycle, max (net of callbacks)", "≤ 1,500", 1500, at(core, "net_cycles.max"),
      0, "", run);
  add("stack_bytes", "stack inside runPlan", "≤ 96 bytes", 96, at(core, "stack_bytes"), 0, " bytes",
      run + "; below runPlan's caller, callbacks excluded");
  add("ram_per_element_no_counters", "plan in RAM, counters and monitor compiled out", "≤ 6 bytes/element", 6,
      p6 && p6->loads ? at(&p6->info, "layouts.ids8.ram_plan.without_counters") / el : kNaN, 2, " bytes/element",
      "instinct info (the core's own sizes; the bench firmware has counters on)");
  add("ram_per_element_counters", "plan in RAM, with counters and monitor flags", "≤ 10 bytes/element", 10,
      at(core, "plan_ram_bytes") / el, 2, " bytes/element", "measured: the AVR's `S S` / elements, " + run);
  add("image_ram_per_element", "plan as flash image: RAM, no counters", "≤ 2 bytes/element", 2,
      p6 && p6->loads ? at(&p6->info, "layouts.ids8.image.ram_without_counters") / el : kNaN, 2, " bytes/element",
      "instinct info (runtime state only; the firmware's image runtime with counters is " +
          fmtNum(at(image, "plan_ram_bytes")) + " bytes)");
  // Room to spare on the 328P: it runs, its trace is the host's, a quarter
  // of the RAM is never touched and a quarter of the flash is free (the
  // image firmware's reserved image area counted as free, its plan not).
  for (const char* engine : kEngines) {
    const AvrRun* r = p6 ? p6->find("atmega328p", engine, 8) : nullptr;
    TargetRow t;
    t.id = std::string("atmega328p_") + engine;
    t.target = std::string("runs on ATmega328P with room to spare, ") +
               (std::string(engine) == "core" ? "plan built from text" : "plan as flash image");
    t.limit = "≥ 512 of 2,048 bytes RAM untouched, ≤ 75% of flash";
    t.basis = "r5/Plan6, 8-bit IDs, six worlds; untouched = paint left after the run";
    if (!r) {
      t.value = why.empty() ? "-" : why;
    } else if (!r->run.ok && missingFirmware(r->run.error)) {
      t.value = "no firmware in this build";
    } else if (!r->run.ok) {
      t.value = "does not run: " + r->run.error;
      t.met = 0;
    } else {
      const json& b = r->run.bench;
      const double untouched = at(&b, "ram_untouched_bytes");
      const double flash = at(&b, "firmware.text") + at(&b, "firmware.data") - at(&b, "firmware.image_area_bytes") +
                           (std::string(engine) == "image" ? at(&b, "plan_image_bytes") : 0);
      t.number = untouched;
      const json* fw = b.contains("firmware") ? &b["firmware"] : nullptr;
      const bool counters = !fw || !fw->contains("counters") || (*fw)["counters"].get<bool>();
      t.value = fmtNum(untouched) + " bytes untouched, flash " + fmtNum(100 * flash / 32768, 0) + "%" +
                (counters ? "" : " (counters compiled out on this part)");
      t.met = untouched >= 512 && flash <= 0.75 * 32768 ? 1 : 0;
    }
    c.targets.push_back(t);
  }
  // Two decimals: one would print a load just under the limit as the limit.
  add("load_ms", "text plan load", "≤ 5 ms", 5, at(core, "load_ms"), 2, " ms",
      "r5/Plan6 command lines through runCommand, then check(), at 16 MHz");
  add("flash_bytes", "core + command interpreter, flash", "≤ 6 KB (6,144 bytes)", 6144, at(core, "flash_bytes"), 0,
      " bytes", "bench-ram ELF minus the baseline ELF, ATmega2560, 8-bit IDs");
  const HostBench& h = c.host;
  const double p118 = h.time("cycle/sweep/path/118/ids16/monitor_off");
  const double p65k = h.time("cycle/sweep/path/65000/ids16/monitor_off");
  {
    TargetRow t;
    t.id = "host_path_ratio";
    t.target = "host: cost per cycle on the fixed path, 65k elements / 118";
    t.limit = "≤ 1.5x";
    t.number = p65k / p118;
    t.value = std::isnan(t.number) ? (h.ran ? "-" : "host benchmarks not run")
                                   : fmtNum(t.number, 2) + "x (" + fmtNum(p65k, 1) + " / " + fmtNum(p118, 1) + " ns)";
    t.met = std::isnan(t.number) ? -1 : t.number <= 1.5 ? 1 : 0;
    t.basis = "cycle/sweep/path/{65000,118}/ids16, CPU time, median of repetitions";
    c.targets.push_back(t);
  }
  {
    const double k = fitExponent(h.sweep("worst", "drives"), kWorstFitFromDrives);
    TargetRow t;
    t.id = "host_worst_exponent";
    t.target = "host: worst case linear in drives (fitted exponent of ns vs drives)";
    t.limit = "≈ 1 (0.9 to 1.1)";
    t.number = k;
    t.value = std::isnan(k) ? (h.ran ? "-" : "host benchmarks not run") : fmtNum(k, 3);
    t.met = std::isnan(k) ? -1 : std::fabs(k - 1) <= 0.1 ? 1 : 0;
    t.basis = "least squares of log ns against log drives, cycle/sweep/worst/*/ids16, 100 to 6,500 drives (" +
              fmtNum(fitExponent(h.sweep("worst", "drives")), 3) + " from 11, where the fixed part still counts)";
    c.targets.push_back(t);
  }
}

// --- 4. writing ----------------------------------------------------------------------------

class Table {
 public:
  Table(std::vector<std::string> head, std::string align) : head_(std::move(head)), align_(std::move(align)) {}
  void row(std::vector<std::string> r) { rows_.push_back(std::move(r)); }
  bool empty() const { return rows_.empty(); }
  std::string str() const {
    std::ostringstream s;
    auto line = [&](const std::vector<std::string>& r) {
      s << "|";
      for (const std::string& x : r) s << " " << x << " |";
      s << "\n";
    };
    line(head_);
    s << "|";
    for (size_t i = 0; i < head_.size(); ++i) s << (i < align_.size() && align_[i] == 'r' ? " ---: |" : " --- |");
    s << "\n";
    for (const auto& r : rows_) line(r);
    return s.str();
  }

 private:
  std::vector<std::string> head_;
  std::string align_;
  std::vector<std::vector<std::string>> rows_;
};

std::string n0(double x) { return fmtNum(x, 0); }

// An exploration's verdicts in a few words: "4 proved, 223 states", or
// "incomplete at 200,000 states (every path of 3 cycles)".
std::string explored(const json& e) {
  if (!e.is_object()) return "-";
  std::map<std::string, int> verdicts;
  for (const json& p : e["properties"]) verdicts[p["verdict"].get<std::string>()]++;
  std::string v;
  for (const auto& [verdict, n] : verdicts) v += (v.empty() ? "" : ", ") + std::to_string(n) + " " + verdict;
  v += ", " + n0(e["states"].get<double>()) + " states";
  if (!e["complete"].get<bool>() && e["depth_checked"].is_number())
    v += " (every path of " + n0(e["depth_checked"].get<double>()) + " cycles)";
  return v;
}

std::string n1(double x) { return fmtNum(x, 1); }
std::string n2(double x) { return fmtNum(x, 2); }
// Bytes per element: as many decimals as it has, up to 3 (4, 0.125, 9.125).
std::string n3(double x) {
  std::string s = fmtNum(x, 3);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::string traceText(const AvrRun* r) {
  if (!r) return "-";
  if (!r->run.ok) return r->run.error.find("differs") != std::string::npos ? "**DIFFERS**" : "failed";
  return r->run.bench.value("trace_matches_host", false) ? "identical" : "**DIFFERS**";
}

std::string why(const AvrRun* r) {
  if (!r) return "not run";
  std::string e = r->run.error;
  const size_t colon = e.rfind(": ");
  if (e.size() > 90 && colon != std::string::npos) e = e.substr(colon + 2);
  return "failed: " + e;
}

const json* baselineFigure(const Context& c, const std::string& id) {
  if (!c.baseline.contains("figures") || !c.baseline["figures"].is_array()) return nullptr;
  for (const json& f : c.baseline["figures"])
    if (f.value("id", "") == id) return &f;
  return nullptr;
}

std::string chartAvr(Context& c) {
  BarChart ch;
  ch.title = "AVR CPU cycles per plan cycle (ATmega2560, plan built from text, net of callbacks)";
  ch.yLabel = "CPU cycles per plan cycle";
  BarSeries med{"median", {}}, max{"max", {}};
  for (const PlanItem& p : c.plans) {
    const json* b = p.bench("atmega2560", "core", p.ids());
    if (!b) continue;
    ch.categories.push_back(p.label + (p.ids() == 16 ? " (16-bit)" : ""));
    med.values.push_back(at(b, "net_cycles.median"));
    max.values.push_back(at(b, "net_cycles.max"));
  }
  ch.series = {med, max};
  if (c.plan("r5/Plan6")) ch.lines = {{600, "Plan6 target: median ≤ 600"}, {1500, "Plan6 target: max ≤ 1,500"}};
  writeTextFile(c.o.out + "/avr-cycles.svg", barChartSvg(ch));
  return "avr-cycles.svg";
}

std::string chartHost(Context& c) {
  LogLogChart ch;
  ch.title = "Host: ns per plan cycle against plan size (16-bit IDs, monitor off)";
  ch.xLabel = "plan elements (log)";
  ch.yLabel = "ns per plan cycle, CPU time (log)";
  ch.series.push_back({"fixed path (sweep/path)", c.host.sweep("path")});
  ch.series.push_back({"worst case, every drive read (sweep/worst)", c.host.sweep("worst")});
  if (const json* f = baselineFigure(c, "host_ns_per_cycle_60k"))
    ch.series.push_back({"2016 planner, 60k elements (MEASURED.md)",
                         {{f->value("elements", 60000.0), f->value("value", 40000.0)}},
                         false});
  writeTextFile(c.o.out + "/host-sweep.svg", logLogChartSvg(ch));
  return "host-sweep.svg";
}

std::string chartBytes(Context& c, const json& perElement) {
  BarChart ch;
  ch.title = "Bytes per element, by kind (8-bit IDs)";
  ch.yLabel = "bytes per element";
  const json& e8 = perElement["ids8"];
  BarSeries a{"plan in RAM, no counters", {}}, b{"plan in RAM, counters + monitor flags", {}},
      f{"image: flash/EEPROM", {}}, r{"image: RAM, no counters", {}}, old{"2016 planner (all in RAM)", {}};
  const json old8 = c.baseline.value("bytes_per_element", json::object()).value("ids8", json::object());
  for (size_t k = 0; k < 6; ++k) {
    const json& x = e8[kKinds[k]];
    ch.categories.push_back(kKindNames[k]);
    a.values.push_back(at(&x, "ram_plan.without_counters"));
    b.values.push_back(at(&x, "ram_plan.with_counters"));
    f.values.push_back(at(&x, "image.flash"));
    r.values.push_back(at(&x, "image.ram_without_counters"));
    old.values.push_back(old8.value(kKinds[k], kNaN));
  }
  ch.series = {a, b, f, r, old};
  writeTextFile(c.o.out + "/bytes-per-element.svg", barChartSvg(ch));
  return "bytes-per-element.svg";
}

std::string markdown(Context& c, double seconds) {
  std::ostringstream md;
  const ProcessResult head = runProcess({"git", "-C", c.o.root, "rev-parse", "--short", "HEAD"});
  const ProcessResult dirty = runProcess({"git", "-C", c.o.root, "status", "--porcelain", "--", "planner", "cli",
                                          "firmware", "bench", "model"});
  md << "# instinct report\n\n";
  md << "Written by `.ci/main` (`reports/make-report`) on " << today() << " from commit "
     << (head.status == 0 ? firstLine(head.out) : "unknown") << (dirty.out.empty() ? "" : " with local changes")
     << ", in " << n0(seconds) << " s. Every figure is also in [results.json](results.json) "
     << "([SCHEMA.md](SCHEMA.md)).\n\n";
  if (!c.notes.empty()) md << "**Notes:**\n\n";
  for (const std::string& n : c.notes) md << "- " << n << "\n";
  if (!c.notes.empty()) md << "\n";

  // Targets.
  md << "## Against the targets\n\n";
  md << "On `r5/Plan6.inst` (118 elements), ATmega2560 at 16 MHz in simavr, 8-bit IDs, unless the basis says "
        "otherwise. The core is being optimised: a target not met is reported here, it does not fail the job.\n\n";
  Table t({"target", "limit", "value", "", "basis"}, "llrll");
  size_t met = 0, measured = 0;
  for (const TargetRow& r : c.targets) {
    t.row({r.target, r.limit, r.value, metText(r.met), r.basis});
    measured += r.met >= 0;
    met += r.met == 1;
  }
  md << t.str() << "\n" << met << " of " << measured << " measured targets met.\n\n";

  // 2016 for scale.
  md << "### The 2016 planner, for scale\n\n";
  md << "From `" << c.baseline.value("source", "") << "` (the same plan, part and conditions):\n\n";
  const PlanItem* p6 = c.plan("r5/Plan6");
  const PlanItem* dia = c.plan("robotworld/DiaPlan3");
  const json* core6 = p6 ? p6->bench("atmega2560", "core", 8) : nullptr;
  const json* coreDia = dia ? dia->bench("atmega2560", "core", 8) : nullptr;
  const std::map<std::string, double> now = {
      {"net_cycles_median", at(core6, "net_cycles.median")},
      {"net_cycles_max", at(core6, "net_cycles.max")},
      {"timers_cycles", at(core6, "timers_cycles.median")},
      {"stack_bytes", at(core6, "stack_bytes")},
      {"plan_ram_bytes", at(core6, "plan_ram_bytes")},
      {"load_ms", at(core6, "load_ms")},
      {"flash_bytes", at(core6, "flash_bytes")},
      {"diaplan3_net_cycles_median", at(coreDia, "net_cycles.median")},
      {"diaplan3_net_cycles_max", at(coreDia, "net_cycles.max")},
      {"host_ns_per_cycle", c.host.time("cycle/r5/Plan6/ids8/monitor_off")},
      {"host_ns_per_cycle_60k", c.host.time("cycle/sweep/worst/65000/ids16/monitor_off")},
  };
  Table b({"figure", "2016", "now", "now / 2016"}, "lrrr");
  for (const json& f : c.baseline.value("figures", json::array())) {
    const std::string id = f.value("id", "");
    const auto it = now.find(id);
    const double v = it == now.end() ? kNaN : it->second;
    std::string nowText = fmtNum(v, id == "load_ms" ? 2 : id.rfind("host", 0) == 0 ? 1 : 0);
    if (id == "host_ns_per_cycle_60k") nowText += " (65k elements, worst case)";
    b.row({f.value("figure", ""), f.value("text", ""), nowText, fmtNum(v / f.value("value", kNaN), 2)});
  }
  md << b.str() << "\n";

  // (a) AVR.
  md << "## AVR: CPU cycles per plan cycle\n\n";
  md << "![AVR CPU cycles per plan cycle](" << chartAvr(c) << ")\n\n";
  md << "ATmega2560, plan built in RAM from its text commands (as the R5 received it), CPU cycles per `runPlan`, "
        "net of the sense/action callbacks; 8-bit IDs unless the plan needs 16. Stack: bytes below `runPlan`'s "
        "caller, callbacks excluded. Load: every command line through `runCommand` plus `check()`.\n\n";
  Table a({"plan", "IDs", "scenarios", "cycles", "net median", "net max", "with callbacks, median", "processTimers",
           "stack", "plan RAM", "load ms", "trace vs host"},
          "lrrrrrrrrrrl");
  for (const PlanItem& p : c.plans) {
    const AvrRun* r = p.find("atmega2560", "core", p.ids());
    if (!r || !r->run.ok) {
      a.row({p.label, p.loads ? std::to_string(p.ids()) : "-", std::to_string(p.scenarios.size()), "-", "-", "-", "-",
             "-", "-", "-", "-", p.avrSkipped.empty() ? why(r) : p.avrSkipped});
      continue;
    }
    const json* j = &r->run.bench;
    a.row({p.label + (p.lenient ? " (lenient)" : ""), std::to_string(p.ids()), std::to_string(p.scenarios.size()), n0(at(j, "cycles")),
           n0(at(j, "net_cycles.median")), n0(at(j, "net_cycles.max")), n0(at(j, "gross_cycles.median")),
           n0(at(j, "timers_cycles.median")), n0(at(j, "stack_bytes")), n0(at(j, "plan_ram_bytes")),
           n1(at(j, "load_ms")), traceText(r)});
  }
  md << a.str() << "\n";
  md << "<details><summary>Every run: both parts, both plan stores (plan built in RAM from text, flash image), "
        "both ID widths</summary>\n\n";
  Table all({"plan", "part", "store", "IDs", "net median", "net max", "stack", "plan RAM", "static RAM",
             "RAM untouched", "flash (core)", "load ms", "trace vs host"},
            "llllrrrrrrrrl");
  for (const PlanItem& p : c.plans)
    for (const AvrRun& r : p.avr) {
      const json* j = r.run.ok ? &r.run.bench : nullptr;
      const std::string store = r.spec.engine == "core" ? "RAM (text)" : "image";
      if (!j) {
        all.row({p.label, r.spec.target, store, std::to_string(r.spec.ids), "-", "-", "-", "-", "-", "-", "-", "-",
                 why(&r)});
        continue;
      }
      all.row({p.label + (p.lenient ? " (lenient)" : ""), r.spec.target, store, std::to_string(r.spec.ids), n0(at(j, "net_cycles.median")),
               n0(at(j, "net_cycles.max")), n0(at(j, "stack_bytes")), n0(at(j, "plan_ram_bytes")),
               n0(at(j, "static_ram_bytes")), n0(at(j, "ram_untouched_bytes")), n0(at(j, "flash_bytes")),
               n2(at(j, "load_ms")), traceText(&r)});
    }
  md << all.str() << "\n</details>\n\n";
  md << "Flash: the bench ELF's text + data minus its baseline's (the same firmware, the core replaced by stubs): "
        "the core and the command interpreter for the RAM store, the core alone for the image store.\n\n";

  // (b) Host.
  md << "## Host: ns per plan cycle against plan size\n\n";
  if (!c.host.ran) {
    md << "Not measured: " << c.host.why << ".\n\n";
  } else {
    md << "![ns per cycle against plan size](" << chartHost(c) << ")\n\n";
    md << "`build/bench/instinct_bench` (bench/README.md), CPU time, median of " << c.o.repetitions
       << " repetitions at `--benchmark_min_time=" << c.o.minTime << "`, on " << c.host.context.value("num_cpus", 0)
       << " CPUs shared with the rest of the machine; wall-clock figures are reported, never gated. `path`: a "
          "fixed path through a plan of N elements; `worst`: the active drive last, every other drive's releaser "
          "read each cycle.\n\n";
    Table s({"elements", "drives", "path ns/cycle", "worst ns/cycle", "path / path@118"}, "rrrrr");
    const std::vector<Point> path = c.host.sweep("path"), worst = c.host.sweep("worst"),
                             drives = c.host.sweep("worst", "drives");
    for (size_t i = 0; i < path.size(); ++i)
      s.row({n0(path[i].x), i < drives.size() ? n0(drives[i].x) : "-", n1(path[i].y),
             i < worst.size() ? n1(worst[i].y) : "-", n2(path[i].y / path[0].y)});
    md << s.str() << "\n";
    md << "Fitted exponent of worst-case ns against drives, from 100 drives: **"
       << fmtNum(fitExponent(drives, kWorstFitFromDrives), 3) << "** (1 is linear, 2 quadratic; "
       << fmtNum(fitExponent(drives), 3) << " from 11 drives, where the fixed part of the cycle still counts); "
       << "of the fixed path against elements: " << fmtNum(fitExponent(path), 3)
       << " (0 is flat).\n\n";
    md << "Per plan (ns per plan cycle under its scenario, monitor off / on with every event and a counting "
          "callback; text load with the ID directory, as `HostPlanner` loads; image attach):\n\n";
    Table hp({"plan", "IDs", "cycle, monitor off", "cycle, monitor on", "processTimers", "text load µs",
              "image attach µs"},
             "lrrrrrr");
    for (const PlanItem& p : c.plans)
      for (int ids : {8, 16}) {
        const std::string w = "/ids" + std::to_string(ids);
        const double off = c.host.time("cycle/" + p.label + w + "/monitor_off");
        if (std::isnan(off)) continue;
        hp.row({p.label, std::to_string(ids), n1(off), n1(c.host.time("cycle/" + p.label + w + "/monitor_on")),
                n1(c.host.time("timers/" + p.label + w)), n1(c.host.time("load/text/" + p.label + w + "/iddir")),
                n2(c.host.time("load/image/" + p.label + w))});
      }
    md << hp.str() << "\n";
  }

  // (c) Bytes.
  md << "## Footprint: bytes per element\n\n";
  const PlanItem* any = nullptr;
  for (const PlanItem& p : c.plans)
    if (p.loads) {
      any = &p;
      break;
    }
  if (any) {
    const json& per = any->info["per_element"];
    md << "![bytes per element by kind](" << chartBytes(c, per) << ")\n\n";
    md << "From `instinct info --format json` (the core's own record and runtime sizes, AVR packing): what one "
          "element of each kind adds. *RAM plan*: built in RAM by the text commands, records and runtime state in "
          "RAM. *Image*: the records in flash or EEPROM, only the runtime state in RAM. Counters (executions and "
          "successes, 4 bytes) and monitor flags (1 byte) per element are compiled in or out together here; an "
          "action's runtime state is one bit.\n\n";
    Table k({"kind", "IDs", "record", "runtime", "RAM plan, no counters", "RAM plan, counters + flags", "image flash",
             "image RAM, no counters", "image RAM, counters + flags", "2016 (RAM)"},
            "llrrrrrrrr");
    for (int ids : {8, 16}) {
      const std::string w = "ids" + std::to_string(ids);
      const json old = c.baseline.value("bytes_per_element", json::object()).value(w, json::object());
      for (size_t i = 0; i < 6; ++i) {
        const json& x = per[w][kKinds[i]];
        k.row({kKindNames[i], std::to_string(ids), n3(at(&x, "records")), n3(at(&x, "runtime")),
               n3(at(&x, "ram_plan.without_counters")), n3(at(&x, "ram_plan.with_counters")),
               n3(at(&x, "image.flash")), n3(at(&x, "image.ram_without_counters")),
               n3(at(&x, "image.ram_with_counters")), n3(old.value(kKinds[i], kNaN))});
      }
    }
    md << k.str() << "\n";
    md << "Each bundled plan (bytes, and per element; *measured*: the AVR firmware's `S S` reply for the RAM "
          "plan and the image's runtime state, counters and monitor flags compiled in):\n\n";
    Table pt({"plan", "elements", "IDs", "RAM plan, no counters", "RAM plan, counters + flags", "measured (AVR)",
              "image flash", "image RAM, no counters", "image RAM, counters + flags", "measured (AVR)"},
             "lrrrrrrrrr");
    for (const PlanItem& p : c.plans) {
      if (!p.loads) continue;
      for (int ids : {8, 16}) {
        if (ids == 8 && !p.fits8()) continue;
        const json& l = p.info["layouts"]["ids" + std::to_string(ids)];
        const double e = p.elements();
        auto both = [&](double v) { return n0(v) + " (" + n1(v / e) + ")"; };
        pt.row({p.label + (p.lenient ? " (lenient)" : ""), n0(e), std::to_string(ids),
                both(at(&l, "ram_plan.without_counters")), both(at(&l, "ram_plan.with_counters")),
                n0(at(p.bench("atmega2560", "core", ids), "plan_ram_bytes")), both(at(&l, "image.flash")),
                both(at(&l, "image.ram_without_counters")), both(at(&l, "image.ram_with_counters")),
                n0(at(p.bench("atmega2560", "image", ids), "plan_ram_bytes"))});
      }
    }
    md << pt.str() << "\n";
  }

  // The gate.
  md << "## The release gate\n\n";
  if (!c.budgetRead) {
    md << "Not checked: " << c.budgetError << "\n\n";
  } else {
    md << "`" << rel(c.budget.file, c.o.root) << "` holds, per plan and target, the deterministic AVR figures a "
       << "release may not exceed; `ctest -L gate` (part of `.ci/test`) fails when one does. Against today's "
       << "figures: **" << (c.gate.passed() ? "passes" : "FAILS") << "** (" << c.gate.figures << " figures of "
       << c.gate.entries << " runs";
    if (!c.gate.skipped.empty()) md << ", " << c.gate.skipped.size() << " skipped";
    md << ").\n\n";
    if (!c.gate.exceeded.empty()) {
      md << "```\n";
      for (const Excess& x : c.gate.exceeded) md << x.line() << "\n";
      md << "```\n\n";
    }
    Table g({"entry", "net median", "net max", "stack", "plan RAM", "static RAM", "flash", "load"}, "lrrrrrrr");
    for (const BudgetEntry& e : c.budget.entries) {
      const EntryFigures* f = nullptr;
      for (const EntryFigures& x : c.gateFigures)
        if (x.label == e.label) f = &x;
      std::vector<std::string> row = {e.label};
      for (const char* k : {"net_cycles_median", "net_cycles_max", "stack_bytes", "plan_ram_bytes", "static_ram_bytes",
                            "flash_bytes", "load_cycles"}) {
        const double v = f && f->values.contains(k) && f->values[k].is_number() ? f->values[k].get<double>() : kNaN;
        const double lim = e.limits.contains(k) ? e.limits[k].get<double>() : kNaN;
        row.push_back(fmtNum(v) + " / " + fmtNum(lim));
      }
      g.row(row);
    }
    md << "Value / budget:\n\n" << g.str() << "\n";
  }

  // instinct check on every plan.
  md << "## Plan checks\n\n";
  md << "`instinct check` on every plan (rules: `instinct check --rules`; a plan that does not load gets its errors "
        "only). The plans in `plans/` are written to show one feature each, so their ties are on purpose. The bounds "
        "hold in any world, per plan cycle: competences and patterns nested on the path that runs, sense reads, action "
        "calls (cli/test/check_bounds_test.cpp holds the core to them under random worlds); on the ATmega2560 "
        "(`--target atmega2560`), the stack below the caller's stack pointer outside the callbacks (frames from the "
        "firmware's `-fstack-usage`) and the CPU cycles outside the callbacks with the monitor off (step costs measured "
        "in simavr on calibration plans), with the plan rate that guarantees at 16 MHz. "
        "cli/test/check_target_test.cpp runs the bench firmware on every plan under its scenarios and random worlds "
        "and holds every measured cycle and stack to these bounds; its log gives the tightness. In brackets: the "
        "largest value `check` measured in its eight random worlds of 300 plan cycles (host core for sense reads "
        "and action calls, the bench firmware in simavr for the rest). *Explored*: `--explore`, every reachable "
        "runtime state on the reference model (each sense over the value classes the plan's thresholds and bands cut, "
        "each action's four outcomes, the timer ticking or not), up to 200,000 states: the four built-in properties "
        "(no ERROR from the planner's own logic, and the three bounds above) proved, or how deep every path was "
        "checked when the limit stopped it; a complete exploration also proves which elements are dead (W301).\n\n";
  Table ck({"plan", "errors", "warnings", "rules", "nesting", "sense reads", "action calls", "stack ≤ (2560)",
            "CPU cycles ≤ (2560)", "plan cycles/s ≥", "explored"},
           "lrrlrrrrrrl");
  for (const PlanItem& p : c.plans) {
    if (p.check.is_null()) {
      ck.row({p.label, "-", "-", "did not run", "-", "-", "-", "-", "-", "-", "-"});
      continue;
    }
    const json& b = p.check["bounds"];
    const json& t = p.check["target"];
    auto onTarget = [&](const char* k, const char* measuredKey) {
      if (!t.is_object() || !t.contains(k) || !t[k].is_number()) return std::string("-");
      std::string v = n0(t[k].get<double>());
      if (measuredKey && t.contains("measured") && t["measured"].is_object())
        v += " (" + n0(t["measured"][measuredKey].get<double>()) + ")";
      return v;
    };
    auto bound = [&](const char* k) {
      if (!b.is_object()) return std::string("-");
      std::string v = n0(b[k].get<double>());
      if (b.contains("measured") && b["measured"].is_object()) v += " (" + n0(b["measured"][k].get<double>()) + ")";
      return v;
    };
    std::map<std::string, int> rules;
    for (const json& f : p.check["findings"]) rules[f["rule"].get<std::string>() + " " + f["name"].get<std::string>()]++;
    std::string list;
    for (const auto& [rule, n] : rules) list += (list.empty() ? "" : ", ") + rule + (n > 1 ? " ×" + std::to_string(n) : "");
    ck.row({p.label, n0(p.check["errors"].get<double>()), n0(p.check["warnings"].get<double>()),
            list.empty() ? "none" : list, b.is_object() ? n0(b["nesting"].get<double>()) : std::string("-"), bound("sense_reads"),
            bound("action_calls"),
            onTarget("stack_bytes", "max_stack_bytes"), onTarget("cycles", "max_cycles"),
            onTarget("plan_cycles_per_second", nullptr), explored(p.check["explore"])});
  }
  md << ck.str() << "\n";
  for (const PlanItem& p : c.plans) {
    if (p.check.is_null() || p.check["findings"].empty()) continue;
    md << "`" << commandLine(p.checkCommand) << "`:\n\n";
    for (const json& f : p.check["findings"]) {
      md << "- " << (f["line"].get<int>() ? "line " + std::to_string(f["line"].get<int>()) + ": " : "") << "**"
         << f["rule"].get<std::string>() << "** " << f["severity"].get<std::string>() << ": "
         << f["message"].get<std::string>() << "\n";
    }
    md << "\n";
  }

  // The Robot World experiment, which .ci/main runs just before this
  // report (`instinct world experiment`): a link and its rows outside the
  // tolerance.
  std::ifstream world(c.o.out + "/robotworld.md");
  if (world) {
    md << "## Robot World\n\n"
       << "A thousand planners in one world (`instinct world`, `../shared/WORLD.md`): the recorded experiment "
          "against ours in [robotworld.md](robotworld.md).\n\n"
       << "![moving per 1000](robotworld-moving.svg)\n![ticks per mating](robotworld-ticks-per-mating.svg)\n\n"
       << "Rows outside the tolerance (N ≥ 3):\n\n";
    bool in = false, any = false;
    for (std::string line; std::getline(world, line);) {
      if (line.rfind("## ", 0) == 0) in = line == "## Outside the tolerance";
      else if (in && line.rfind("- ", 0) == 0) {
        md << line << "\n";
        any = true;
      }
    }
    md << (any ? "\n" : "none.\n\n");
  }

  // Plans and scenarios.
  md << "## Plans and scenarios\n\n";
  Table ps({"plan", "file", "elements", "fits 8-bit IDs", "scenarios"}, "llrll");
  for (const PlanItem& p : c.plans) {
    std::string scs;
    for (size_t i = 0; i < p.scenarios.size(); ++i)
      scs += (i ? ", " : "") + std::string("`") + p.scenarios[i] + "`" + (p.generatedBy[i].empty() ? "" : " (generated)");
    ps.row({p.label, "`" + p.file + "`", p.loads ? n0(p.elements()) : "-",
            p.loads ? (p.fits8() ? "yes" : "no") : "does not load", scs.empty() ? "none" : scs});
  }
  md << ps.str() << "\n";
  bool generated = false;
  for (const PlanItem& p : c.plans)
    for (const std::string& g : p.generatedBy)
      if (!g.empty()) {
        if (!generated) md << "Generated scenarios (deterministic: the same command gives the same file):\n\n";
        generated = true;
        md << "- `" << g << "`\n";
      }
  if (generated) md << "\n";
  return md.str();
}

json resultsJson(Context& c, double seconds) {
  json j;
  j["schema"] = "instinct-report/1";
  const ProcessResult head = runProcess({"git", "-C", c.o.root, "rev-parse", "HEAD"});
  j["generated"] = {{"date", today()},
                    {"commit", head.status == 0 ? json(firstLine(head.out)) : json(nullptr)},
                    {"seconds", std::round(seconds)},
                    {"corpus", c.corpus ? json(rel(c.o.shared, c.o.root)) : json(nullptr)}};
  j["notes"] = c.notes;
  j["targets"] = json::array();
  for (const TargetRow& t : c.targets)
    j["targets"].push_back({{"id", t.id},
                            {"target", t.target},
                            {"limit", t.limit},
                            {"value", std::isnan(t.number) ? json(nullptr) : json(t.number)},
                            {"value_text", t.value},
                            {"met", t.met < 0 ? json(nullptr) : json(t.met == 1)},
                            {"basis", t.basis}});
  j["plans"] = json::array();
  for (const PlanItem& p : c.plans) {
    json pj;
    pj["label"] = p.label;
    pj["file"] = p.file;
    pj["origin"] = p.origin;
    pj["loads"] = p.loads;
    pj["lenient"] = p.lenient;
    pj["load_error"] = p.loadError.empty() ? json(nullptr) : json(p.loadError);
    pj["scenarios"] = json::array();
    for (size_t i = 0; i < p.scenarios.size(); ++i)
      pj["scenarios"].push_back(
          {{"file", p.scenarios[i]}, {"generated_by", p.generatedBy[i].empty() ? json(nullptr) : json(p.generatedBy[i])}});
    pj["info"] = p.info;
    pj["check"] = p.check;
    pj["avr_skipped"] = p.avrSkipped.empty() ? json(nullptr) : json(p.avrSkipped);
    pj["avr"] = json::array();
    for (const AvrRun& r : p.avr)
      pj["avr"].push_back({{"target", r.spec.target},
                           {"engine", r.spec.engine},
                           {"ids", r.spec.ids},
                           {"ok", r.run.ok},
                           {"error", r.run.error.empty() ? json(nullptr) : json(r.run.error)},
                           {"command", commandLine(r.run.command)},
                           {"bench", r.run.bench}});
    j["plans"].push_back(pj);
  }
  json h;
  h["ran"] = c.host.ran;
  h["why_not"] = c.host.ran ? json(nullptr) : json(c.host.why);
  h["command"] = commandLine(c.host.command);
  h["seconds"] = std::round(c.host.seconds);
  h["time"] = "cpu_time, median of the repetitions";
  h["context"] = c.host.context;
  h["benchmarks"] = json::array();
  for (const auto& [name, b] : c.host.byName) {
    json e = b;
    e["run_name"] = name;
    h["benchmarks"].push_back(e);
  }
  h["sweep"] = json::object();
  for (const char* shape : {"path", "worst"}) {
    h["sweep"][shape] = json::array();
    const std::vector<Point> e = c.host.sweep(shape), d = c.host.sweep(shape, "drives");
    for (size_t i = 0; i < e.size(); ++i)
      h["sweep"][shape].push_back({{"elements", e[i].x}, {"drives", i < d.size() ? d[i].x : kNaN}, {"ns_per_cycle", e[i].y}});
  }
  const double k = fitExponent(c.host.sweep("worst", "drives"), kWorstFitFromDrives);
  const double kAll = fitExponent(c.host.sweep("worst", "drives"));
  const double kp = fitExponent(c.host.sweep("path"));
  h["worst_exponent_vs_drives"] = std::isnan(k) ? json(nullptr) : json(k);
  h["worst_exponent_vs_drives_all"] = std::isnan(kAll) ? json(nullptr) : json(kAll);
  h["path_exponent_vs_elements"] = std::isnan(kp) ? json(nullptr) : json(kp);
  j["host"] = h;
  for (const PlanItem& p : c.plans)
    if (p.loads) {
      j["bytes_per_element"] = p.info["per_element"];
      break;
    }
  json g;
  g["budget"] = c.budgetRead ? json(rel(c.budget.file, c.o.root)) : json(nullptr);
  g["error"] = c.budgetError.empty() ? json(nullptr) : json(c.budgetError);
  g["passed"] = c.budgetRead ? json(c.gate.passed()) : json(nullptr);
  g["figures_compared"] = c.gate.figures;
  g["skipped"] = c.gate.skipped;
  g["exceeded"] = json::array();
  for (const Excess& x : c.gate.exceeded)
    g["exceeded"].push_back({{"entry", x.label}, {"figure", x.figure}, {"budget", x.budget}, {"value", x.value}});
  g["figures"] = figuresJson(c.gateFigures)["entries"];
  j["gate"] = g;
  j["baseline_2016"] = c.baseline;
  return j;
}

}  // namespace

int runReport(const ReportOptions& options) {
  Context c;
  c.o = options;
  try {
    c.o.root = fs::canonical(c.o.root).string();
    c.o.build = fs::absolute(c.o.build).string();
    c.o.out = fs::absolute(c.o.out).string();
    if (!c.o.shared.empty()) c.o.shared = fs::absolute(c.o.shared).lexically_normal().string();
    if (c.o.budget.empty()) c.o.budget = c.o.root + "/reports/budget.json";
    // Every command runs in the project, with paths relative to it, so that
    // results.json reads the same on every machine.
    fs::current_path(c.o.root);
    c.instinct = rel(c.o.build + "/cli/instinct", c.o.root);
    c.instinctBench = rel(c.o.build + "/bench/instinct_bench", c.o.root);
    if (c.instinct.find('/') == std::string::npos) c.instinct = "./" + c.instinct;
    if (!fs::exists(c.instinct)) throw InputError(c.instinct + ": not built (build the project first)");
    c.scenariosConfig = readJsonFile(c.o.root + "/reports/scenarios.json");
    c.baseline = readJsonFile(c.o.root + "/reports/baseline-2016.json");
    c.roots = {c.o.root, c.o.shared};
    fs::create_directories(c.o.out);

    discoverPlans(c);
    c.progress.setTotal(c.plans.size());
    for (PlanItem& p : c.plans) {
      loadInfo(c, p);
      checkPlan(c, p);
      if (p.loads && p.scenarios.empty()) generateScenario(c, p);
      c.progress.step("info " + p.label + (p.loads ? (p.lenient ? " (loads only leniently)" : "") : ": does not load"));
    }
    try {
      c.budget = readBudget(c.o.budget);
      c.budgetRead = true;
    } catch (const InputError& e) {
      c.budgetError = e.what();
      c.note("the gate is not checked: " + c.budgetError);
    }
    size_t runs = 0;
    for (PlanItem& p : c.plans) {
      if (!p.loads) {
        p.avrSkipped = "does not load: " + p.loadError;
      } else if (p.scenarios.empty()) {
        p.avrSkipped = "no scenario";
      }
      if (!p.avrSkipped.empty()) c.note(p.label + ": no AVR runs: " + p.avrSkipped);
      else runs += avrSpecs(p).size();
    }
    const size_t hostCount = hostBenchmarkCount(c);
    c.progress.setTotal(c.plans.size() + runs + hostCount + (c.budgetRead ? c.budget.entries.size() : 0));

    // A build without the firmware or the harness says so on the first run
    // of a part: once is enough.
    std::map<std::string, std::string> noFirmware;
    for (PlanItem& p : c.plans) {
      if (!p.avrSkipped.empty()) continue;
      for (const BenchSpec& s : avrSpecs(p)) {
        if (noFirmware.count(s.target)) {
          AvrRun r{s, BenchRun()};
          r.run.error = noFirmware[s.target];
          p.avr.push_back(r);
          c.progress.step("avr " + p.label + " " + s.target + ": skipped");
          continue;
        }
        AvrRun r{s, c.runCached(s)};
        if (!r.run.ok && missingFirmware(r.run.error)) {
          noFirmware[s.target] = firstLine(r.run.error);
          c.note(s.target + ": no AVR figures: " + noFirmware[s.target]);
        }
        c.progress.step("avr " + p.label + " " + s.target + " " + s.engine + " ids" + std::to_string(s.ids) +
                        (r.run.ok ? ": net median " + n0(at(&r.run.bench, "net_cycles.median"))
                                  : ": " + why(&r)));
        p.avr.push_back(r);
      }
    }
    runHostBenchmarks(c);
    if (c.budgetRead) {
      c.gateFigures = measure(c.budget, c.roots, [&](const BenchSpec& s) { return c.runCached(s); }, c.progress);
      c.gate = compare(c.budget, c.gateFigures);
    }
    computeTargets(c);
    const double seconds = secondsSinceStart();
    writeTextFile(c.o.out + "/REPORT.md", markdown(c, seconds));
    writeTextFile(c.o.out + "/results.json", resultsJson(c, seconds).dump(2) + "\n");
    std::cerr << "wrote " << c.o.out << "/REPORT.md, results.json and the charts in " << n0(secondsSinceStart())
              << " s\n";
    for (const TargetRow& t : c.targets)
      std::cerr << "  " << (t.met == 1 ? "met      " : t.met == 0 ? "NOT MET  " : "unknown  ") << t.target << ": "
                << t.value << " (" << t.limit << ")\n";
    if (c.budgetRead) std::cerr << gateText(c.gate, c.budget);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "instinct_report: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace instinct::report
