// instinct check: the plan's findings (host/check.h), for a person, as JSON
// or as SARIF 2.1.0 for CI code scanning.
#include <iostream>
#include <nlohmann/json.hpp>

#include "check_explore.h"
#include "commands.h"
#include "instinct/host/check.h"
#include "instinct/host/plan_file.h"

namespace instinct::cli {

namespace {

struct CheckOptions {
  std::string plan;
  std::string names;
  int ids = 8;
  std::string format = "text";
  bool strict = false;
  bool lenient = false;
};

const char* severityWord(host::Severity s) { return s == host::Severity::Error ? "error" : "warning"; }

std::vector<host::Finding> findings(const CheckOptions& o, host::PlanBounds& bounds) {
  host::Diagnostics diags;
  host::CheckRequest rq;
  rq.planFile = o.plan;
  rq.idBits = o.ids;
  rq.lenient = o.lenient;
  if (!host::readFile(o.plan, rq.planText, diags)) return host::findingsOf(diags);
  if (!o.names.empty()) {
    if (!host::readFile(o.names, rq.namesText, diags)) return host::findingsOf(diags);
    rq.namesFile = o.names;
  }
  return host::checkPlan(rq, &bounds);
}

void printText(const std::vector<host::Finding>& fs, const host::PlanBounds& b) {
  size_t errors = 0, warnings = 0;
  for (const host::Finding& f : fs) {
    const host::CheckRule* rule = host::findCheckRule(f.rule);
    std::cout << f.file;
    if (f.line) std::cout << ':' << f.line;
    if (f.line && f.column) std::cout << ':' << f.column;
    std::cout << ": " << severityWord(f.severity) << ": " << f.rule << ' ' << (rule ? rule->name : "?") << ": "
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
}

nlohmann::ordered_json boundsJson(const host::PlanBounds& b) {
  if (!b.known) return nullptr;
  return {{"nesting", b.nesting}, {"sense_reads", b.senseReads}, {"action_calls", b.actionCalls}};
}

nlohmann::ordered_json findingJson(const host::Finding& f) {
  const host::CheckRule* rule = host::findCheckRule(f.rule);
  nlohmann::ordered_json j;
  j["rule"] = f.rule;
  j["name"] = rule ? rule->name : "";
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

void printJson(const CheckOptions& o, const std::vector<host::Finding>& fs, const host::PlanBounds& b, int status,
               const host::ExploreReport& explored) {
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

int check(const CheckOptions& o, const ExploreCliOptions& x) {
  host::PlanBounds bounds;
  std::vector<host::Finding> fs = findings(o, bounds);
  // Part 4 (check_explore.cpp): its findings follow the others.
  const host::ExploreReport explored = runExplore(x, o.plan, o.names, o.ids, o.lenient, fs);
  const int status = host::checkExitStatus(fs, o.strict);
  if (o.format == "json") {
    printJson(o, fs, bounds, status, explored);
  } else if (o.format == "sarif") {
    printSarif(fs, explored, o.plan);
  } else {
    printText(fs, bounds);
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
