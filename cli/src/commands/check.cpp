// instinct check: the plan's findings (host/check.h), for a person, as JSON
// or as SARIF 2.1.0 for CI code scanning.
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>

#include "check_explore.h"
#include "check_target.h"
#include "commands.h"
#include "instinct/host/check.h"
#include "instinct/host/plan_file.h"

#ifndef INSTINCT_FIRMWARE_DIR
#define INSTINCT_FIRMWARE_DIR ""
#endif

namespace instinct::cli {

namespace {

struct CheckOptions {
  std::string plan;
  std::string names;
  int ids = 8;
  std::string format = "text";
  bool strict = false;
  bool lenient = false;
  // Worlds the bounds are measured in, to show how tight they are.
  std::vector<std::string> scenarios;
  int worlds = 8;
  // --target: host, or an AVR part whose bench firmware this build made.
  std::string target = "host";
  std::string engine = "core";
  std::string firmware = INSTINCT_FIRMWARE_DIR;
};

const char* severityWord(host::Severity s) { return s == host::Severity::Error ? "error" : "warning"; }

std::vector<host::Finding> findings(const CheckOptions& o, host::CheckRequest& rq, host::PlanBounds& bounds,
                                    host::PlanDesc& plan) {
  host::Diagnostics diags;
  rq.planFile = o.plan;
  rq.idBits = o.ids;
  rq.lenient = o.lenient;
  std::vector<int> drawingLines;  // a .dia: where each imported line came from
  if (!host::readPlanFile(o.plan, rq.planText, diags, o.lenient, &drawingLines)) return host::findingsOf(diags);
  const std::vector<host::Finding> importNotes = host::findingsOf(diags);
  if (!o.names.empty()) {
    if (!host::readFile(o.names, rq.namesText, diags)) return host::findingsOf(diags);
    rq.namesFile = o.names;
  }
  std::vector<host::Finding> fs = host::checkPlan(rq, &bounds, &plan);
  for (host::Finding& f : fs)  // point findings on a drawing's imported text at its objects
    if (!drawingLines.empty() && f.file == o.plan && f.line > 0) {
      const size_t at = static_cast<size_t>(f.line - 1);
      f.line = at < drawingLines.size() ? drawingLines[at] : 0;
      f.column = 0;
    }
  fs.insert(fs.begin(), importNotes.begin(), importNotes.end());
  return fs;
}

constexpr int kWorldCycles = 300;

// What the bounds were measured against.
struct Measured {
  host::MeasuredCycles host;
  const TargetBounds* target = nullptr;
};

std::string times(double bound, double measured);

std::string thousands(uint64_t v) {
  std::string s = std::to_string(v);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<size_t>(i), ",");
  return s;
}

void printTargetText(const TargetBounds& t) {
  if (!t.stack.error.empty()) {
    std::cout << "on " << t.target << ": no stack bound: " << t.stack.error << "\n";
  } else {
    std::cout << "on " << t.target << ", any world, events on or off: stack <= " << t.stack.bytes
              << " bytes below the caller's stack pointer outside the callbacks (";
    for (size_t i = 0; i < t.stack.chain.size(); ++i) std::cout << (i ? " > " : "") << t.stack.chain[i];
    std::cout << ")\n";
  }
  if (!t.costsKnown) return;
  const host::CycleWork& w = t.work;
  std::cout << "on " << t.target << ", any world, monitor off: <= " << thousands(t.cycles)
            << " CPU cycles a plan cycle outside the callbacks (" << w.drives << " drives tried, " << w.sortDrives
            << " re-sorted with " << w.sortPairs << " swaps, " << w.competences << " competences with " << w.ces
            << " CEs and " << w.orPairs << " OR-group pairs, " << w.patterns << " action patterns), so at least "
            << thousands(static_cast<uint64_t>(t.rate())) << " plan cycles a second at " << t.frequency / 1000000
            << " MHz, callbacks excluded\n";
  if (t.measuredScenarios)
    std::cout << "  measured in simavr in " << t.measuredScenarios << (t.measuredScenarios == 1 ? " world (" : " worlds (") << thousands(t.measuredCycles)
              << " plan cycles): up to " << thousands(t.maxCycles) << " CPU cycles (bound "
              << times(static_cast<double>(t.cycles), static_cast<double>(t.maxCycles)) << " that), stack up to "
              << t.maxStack << " bytes with the monitor off and on ("
              << times(t.stack.bytes, t.maxStack) << ")\n";
  const host::StepCosts& c = t.costs;
  std::cout << "  step costs measured in simavr (" << t.calibration.size() << " calibration cycles, "
            << t.firmware.substr(t.firmware.find_last_of('/') + 1) << "): cycle " << c.cycle << ", drive "
            << c.drive << ", sort " << c.sortDrive << " a drive + " << c.sortPair << " a swap, competence "
            << c.competence << ", CE " << c.ce << ", OR pair " << c.orPair << ", pattern " << c.pattern << "\n";
}

void printText(const std::vector<host::Finding>& fs, const host::PlanBounds& b, const Measured& m) {
  size_t errors = 0, warnings = 0;
  for (const host::Finding& f : fs) {
    const host::CheckRule* rule = host::findCheckRule(f.rule);
    std::cout << f.file;
    if (f.line) std::cout << ':' << f.line;
    if (f.line && f.column) std::cout << ':' << f.column;
    std::cout << ": " << severityWord(f.severity) << ": " << f.rule << ' ' << (rule ? rule->name : host::importRuleName(f.rule)) << ": "
              << f.message;
    if (!f.fix.empty()) std::cout << " [fix: " << f.fix << "]";
    std::cout << "\n";
    (f.severity == host::Severity::Error ? errors : warnings)++;
  }
  std::cout << errors << " error" << (errors == 1 ? "" : "s") << ", " << warnings << " warning"
            << (warnings == 1 ? "" : "s") << "\n";
  if (b.known)
    std::cout << "bounds per plan cycle, any world: " << b.nesting << " nested competences and patterns, "
              << b.senseReads << " sense reads, " << b.actionCalls << " action call" << (b.actionCalls == 1 ? "" : "s")
              << "\n";
  if (b.known && m.host.scenarios)
    std::cout << "  measured on this host's core in " << m.host.scenarios << (m.host.scenarios == 1 ? " world (" : " worlds (") << thousands(m.host.cycles)
              << " plan cycles): up to " << m.host.senseReads << " sense reads (bound "
              << times(static_cast<double>(b.senseReads), static_cast<double>(m.host.senseReads)) << " that), "
              << m.host.actionCalls << " action call" << (m.host.actionCalls == 1 ? "" : "s") << " ("
              << times(static_cast<double>(b.actionCalls), static_cast<double>(m.host.actionCalls)) << ")\n";
}

nlohmann::ordered_json boundsJson(const host::PlanBounds& b) {
  if (!b.known) return nullptr;
  return {{"nesting", b.nesting}, {"sense_reads", b.senseReads}, {"action_calls", b.actionCalls}};
}

nlohmann::ordered_json targetJson(const TargetBounds& t) {
  using json = nlohmann::ordered_json;
  json j;
  j["target"] = t.target;
  j["engine"] = t.engine;
  j["firmware"] = t.firmware;
  j["error"] = t.error.empty() ? json(nullptr) : json(t.error);
  j["stack_bytes"] = t.stack.error.empty() ? json(t.stack.bytes) : json(nullptr);
  j["stack_chain"] = t.stack.chain;
  if (!t.costsKnown) return j;
  const host::CycleWork& w = t.work;
  const host::StepCosts& c = t.costs;
  j["cycles"] = t.cycles;
  j["frequency_hz"] = t.frequency;
  j["plan_cycles_per_second"] = static_cast<uint64_t>(t.rate());
  j["work"] = {{"drives", w.drives},           {"sort_drives", w.sortDrives}, {"sort_pairs", w.sortPairs},
               {"competences", w.competences}, {"ces", w.ces},               {"or_pairs", w.orPairs},
               {"patterns", w.patterns}};
  j["step_costs"] = {{"cycle", c.cycle},       {"drive", c.drive}, {"sort_drive", c.sortDrive},
                     {"sort_pair", c.sortPair}, {"competence", c.competence}, {"ce", c.ce},
                     {"or_pair", c.orPair},     {"pattern", c.pattern}};
  if (t.measuredScenarios)
    j["measured"] = {{"worlds", t.measuredScenarios},
                     {"cycles", t.measuredCycles},
                     {"max_cycles", t.maxCycles},
                     {"max_stack_bytes", t.maxStack}};
  else
    j["measured"] = t.measureError.empty() ? json(nullptr) : json(t.measureError);
  j["calibration_cycles"] = t.calibration.size();
  // Each calibration cycle, measured against what the step costs make of it.
  json cal = json::array();
  for (const CalibrationPoint& p : t.calibration)
    cal.push_back({{"series", p.series}, {"size", p.size}, {"cycle", p.cycle}, {"measured", p.measured},
                   {"bound", p.work.cost(c)}});
  j["calibration"] = cal;
  return j;
}

nlohmann::ordered_json findingJson(const host::Finding& f) {
  const host::CheckRule* rule = host::findCheckRule(f.rule);
  nlohmann::ordered_json j;
  j["rule"] = f.rule;
  j["name"] = rule ? rule->name : host::importRuleName(f.rule);
  j["severity"] = severityWord(f.severity);
  j["file"] = f.file;
  j["line"] = f.line;
  j["column"] = f.column;
  j["element"] = f.element ? nlohmann::ordered_json(f.element) : nlohmann::ordered_json(nullptr);
  j["element_name"] = f.elementName;
  j["message"] = f.message;
  j["fix"] = f.fix;
  return j;
}

void printJson(const CheckOptions& o, const std::vector<host::Finding>& fs, const host::PlanBounds& b,
               const Measured& m, int status, const host::ExploreReport& explored) {
  const TargetBounds* t = m.target;
  nlohmann::ordered_json j;
  j["plan"] = o.plan;
  j["names"] = o.names.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.names);
  j["ids"] = o.ids;
  size_t errors = 0, warnings = 0;
  j["findings"] = nlohmann::ordered_json::array();
  for (const host::Finding& f : fs) {
    j["findings"].push_back(findingJson(f));
    (f.severity == host::Severity::Error ? errors : warnings)++;
  }
  j["errors"] = errors;
  j["warnings"] = warnings;
  j["bounds"] = boundsJson(b);
  if (b.known)
    j["bounds"]["measured"] = {{"worlds", m.host.scenarios},
                               {"cycles", m.host.cycles},
                               {"sense_reads", m.host.senseReads},
                               {"action_calls", m.host.actionCalls}};
  j["target"] = t ? targetJson(*t) : nlohmann::ordered_json(o.target);
  j["explore"] = exploreJson(explored);
  j["exit_status"] = status;
  std::cout << j.dump(2) << "\n";
}

// SARIF 2.1.0: one run, every rule in the driver, one result per finding.
void printSarif(const std::vector<host::Finding>& fs, const host::ExploreReport& explored, const std::string& plan) {
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  for (const host::CheckRule& r : host::checkRules())
    rules.push_back({{"id", r.code},
                     {"name", r.name},
                     {"shortDescription", {{"text", r.summary}}},
                     {"defaultConfiguration", {{"level", severityWord(r.severity)}}}});
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const host::Finding& f : fs) {
    nlohmann::ordered_json region;
    if (f.line) region["startLine"] = f.line;
    if (f.line && f.column) region["startColumn"] = f.column;
    nlohmann::ordered_json location = {{"physicalLocation", {{"artifactLocation", {{"uri", f.file}}}}}};
    if (!region.empty()) location["physicalLocation"]["region"] = region;
    nlohmann::ordered_json r = {{"ruleId", f.rule},
                                {"level", severityWord(f.severity)},
                                {"message", {{"text", f.message + "." + (f.fix.empty() ? "" : " Fix: " + f.fix + ".")}}},
                                {"locations", nlohmann::ordered_json::array({location})}};
    if (f.element)
      r["logicalLocations"] = nlohmann::ordered_json::array(
          {{{"name", f.elementName.empty() ? std::to_string(f.element) : f.elementName},
            {"fullyQualifiedName", std::to_string(f.element)}}});
    results.push_back(r);
  }
  for (const auto& pass : exploreSarifPasses(explored, plan)) results.push_back(pass);
  nlohmann::ordered_json s = {
      {"$schema", "https://json.schemastore.org/sarif-2.1.0.json"},
      {"version", "2.1.0"},
      {"runs", nlohmann::ordered_json::array(
                   {{{"tool", {{"driver", {{"name", "instinct check"}, {"rules", rules}}}}}, {"results", results}}})}};
  std::cout << s.dump(2) << "\n";
}

void printRules() {
  for (const host::CheckRule& r : host::checkRules())
    std::cout << r.code << ' ' << r.name << " (" << severityWord(r.severity) << "): " << r.summary << "\n";
}

// The worlds the bounds are measured in: the given scenarios, then the
// random worlds. False (and a message) when a scenario cannot be read.
bool measuringWorlds(const CheckOptions& o, const host::PlanDesc& plan, std::vector<host::Scenario>& out) {
  for (const std::string& file : o.scenarios) {
    host::Scenario s;
    host::Diagnostics d;
    if (!host::loadScenarioFile(file, o.ids, s, d)) {
      for (const host::Diagnostic& x : d) std::cerr << x.str() << "\n";
      return false;
    }
    out.push_back(s);
  }
  for (int seed = 1; seed <= o.worlds; ++seed) {
    host::Scenario s;
    host::Diagnostics d;
    host::parseScenario(host::randomWorld(plan, static_cast<uint32_t>(seed), kWorldCycles), "random world", o.ids, s, d);
    out.push_back(s);
  }
  return true;
}

std::string times(double bound, double measured) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  if (measured > 0) s << bound / measured << "x";
  else s << "-";
  return s.str();
}

// A measured value above its bound is a bug in the bound, reported as such.
bool within(const char* what, double bound, double measured) {
  if (measured <= bound) return true;
  std::cerr << "instinct check: UNSOUND: a plan cycle measured " << measured << " " << what << ", above the bound "
            << bound << "; please report it\n";
  return false;
}

int check(const CheckOptions& o, const ExploreCliOptions& x) {
  host::CheckRequest rq;
  host::PlanBounds bounds;
  host::PlanDesc plan;
  std::vector<host::Finding> fs = findings(o, rq, bounds, plan);
  // Part 4 (check_explore.cpp): its findings follow the others.
  const host::ExploreReport explored = runExplore(x, o.plan, o.names, o.ids, o.lenient, fs);
  int status = host::checkExitStatus(fs, o.strict);
  Measured m;
  std::vector<host::Scenario> worlds;
  if (bounds.known) {
    if (!measuringWorlds(o, plan, worlds)) return 2;
    m.host = host::measureOnHost(rq, worlds);
    if (!within("sense reads", static_cast<double>(bounds.senseReads), static_cast<double>(m.host.senseReads)) ||
        !within("action calls", static_cast<double>(bounds.actionCalls), static_cast<double>(m.host.actionCalls)))
      status = 2;
  }
  // The target's bounds need a well-formed plan; without them the check
  // did not do what it was asked, so it fails.
  std::unique_ptr<TargetBounds> target;
  if (o.target != "host" && bounds.known) {
    target = std::make_unique<TargetBounds>(targetBounds(plan, o.target, o.engine, o.ids, o.firmware));
    if (!target->error.empty()) {
      std::cerr << "instinct check: --target " << o.target << ": " << target->error
                << "; build the firmware (avr-gcc) or pass --firmware DIR\n";
      status = 2;
    } else if (target->maxDepth && bounds.nesting > static_cast<size_t>(target->maxDepth)) {
      // The part's firmware keeps a path of maxDepth on its stack and
      // refuses the plan when it checks it: an error for this target.
      host::Finding f;
      f.rule = "E119";
      f.file = o.plan;
      f.severity = host::Severity::Error;
      f.message = "on " + o.target + " the plan nests " + std::to_string(bounds.nesting) +
                  " competence/pattern levels, more than its firmware's " + std::to_string(target->maxDepth) +
                  " (INSTINCT_MAX_DEPTH, set by the part's RAM: the path is on the stack), so the firmware refuses it";
      f.fix = "flatten the deepest path, or run the plan on a part with more RAM";
      fs.push_back(f);
      status = 2;
    } else if (!worlds.empty()) {
      measureTarget(*target, rq.planText, o.ids, worlds);
      if (!target->measureError.empty())
        std::cerr << "instinct check: --target " << o.target << ": not measured: " << target->measureError << "\n";
      else if (!within("CPU cycles", static_cast<double>(target->cycles), static_cast<double>(target->maxCycles)) ||
               !within("stack bytes", target->stack.bytes, target->maxStack))
        status = 2;
    }
  }
  m.target = target.get();
  if (o.format == "json") {
    printJson(o, fs, bounds, m, status, explored);
  } else if (o.format == "sarif") {
    printSarif(fs, explored, o.plan);
  } else {
    printText(fs, bounds, m);
    if (target) printTargetText(*target);
    printExploreText(explored, o.plan);
  }
  return status;
}

}  // namespace

void addCheck(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  auto listRules = std::make_shared<bool>(false);
  auto x = std::make_shared<ExploreCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Find what is wrong with a plan: SPEC §12 problems, elements that never run, settings with no effect, "
               "ties and contradictory guards. Exit status 0 clean, 1 warnings under --strict, 2 errors");
  cmd->add_option("plan", o->plan, "plan file (.inst)");
  cmd->add_option("--names", o->names, "names file (PELEM, RACTION, RSENSE lines); every element should be named");
  cmd->add_option("--ids", o->ids, "element ID width: 8 or 16")->check(CLI::IsMember({8, 16}));
  cmd->add_option("--format", o->format, "text (one finding a line), json or sarif (SARIF 2.1.0, for code scanning)")
      ->check(CLI::IsMember({"text", "json", "sarif"}));
  cmd->add_flag("--strict", o->strict, "exit 1 when there are warnings");
  cmd->add_flag("--lenient", o->lenient, "skip refused plan lines with a warning, as a robot does");
  cmd->add_option("--target", o->target,
                  "host, or an AVR part: then also the worst-case stack and CPU cycles of a plan cycle there, from "
                  "the bench firmware (frames from -fstack-usage, step costs measured in simavr)")
      ->check(CLI::IsMember({"host", "atmega2560", "atmega328p"}));
  cmd->add_option("--engine", o->engine,
                  "with --target: core (the plan built in RAM from its text, as the R5 robot took it) or image "
                  "(its binary image in flash)")
      ->check(CLI::IsMember({"core", "image"}));
  cmd->add_option("--firmware", o->firmware, "folder of the bench firmware ELFs (AVR targets)");
  cmd->add_option("--scenario", o->scenarios,
                  "a world (SPEC §13 scenario) to measure the bounds in, to show how tight they are (repeatable)")
      ->allow_extra_args(false)  // one file per --scenario: the plan may follow
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--worlds", o->worlds, "random worlds of 300 plan cycles to measure the bounds in (default 8)")
      ->check(CLI::Range(0, 1000));
  cmd->add_flag("--rules", *listRules, "list every rule and exit");
  addExploreOptions(*cmd, *x);
  cmd->callback([o, listRules, x] {
    if (*listRules) {
      printRules();
      setExitCode(0);
      return;
    }
    if (o->plan.empty()) throw CLI::RequiredError("plan");
    setExitCode(check(*o, *x));
  });
}

}  // namespace instinct::cli
