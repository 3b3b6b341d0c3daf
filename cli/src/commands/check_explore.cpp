// instinct check --explore: options and output of part 4 (host/explore.h).
#include "check_explore.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "instinct/host/diagnostic.h"

namespace instinct::cli {

void addExploreOptions(CLI::App& cmd, ExploreCliOptions& o) {
  cmd.add_flag("--explore", o.explore,
               "part 4: explore every reachable state on the reference model (each sense over the value classes the "
               "plan's thresholds cut, each action S/F/P/E, the timer ticking or not); prove or refute no ERROR from "
               "the planner, the part 3 bounds, and which elements can ever run");
  cmd.add_option("--max-states", o.maxStates, "state limit of --explore; beyond it the verdict is incomplete")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--property", o.properties,
                 "a property to prove (implies --explore; repeatable): \"drive X can run\" (or competence, ce, pattern, ape, "
                 "action, element), \"action A never runs "
                 "while sense S < V\" (or <= > >= = !=), \"whenever drive X's releaser holds for N cycles, X runs\"; "
                 "X, A, S by name or number");
  cmd.add_option("--counterexample", o.counterexampleDir,
                 "write each counterexample (and each witness of \"can run\") as a scenario DIR/<property>.scn for "
                 "instinct run");
  cmd.add_flag("--progress", o.progress, "show the exploration's progress on stderr even when it is no terminal");
}

host::ExploreReport runExplore(const ExploreCliOptions& o, const std::string& plan, const std::string& names, int ids,
                               bool lenient, std::vector<host::Finding>& findings) {
  host::ExploreReport none;
  if (!o.explore && o.properties.empty()) return none;
  host::ExploreRequest rq;
  host::Diagnostics diags;
  rq.planFile = plan;
  rq.idBits = ids;
  rq.lenient = lenient;
  rq.properties = o.properties;
  rq.counterexampleDir = o.counterexampleDir;
  rq.options.maxStates = o.maxStates;
  if (!host::readFile(plan, rq.planText, diags)) return none;
  if (!names.empty()) {
    if (!host::readFile(names, rq.namesText, diags)) return none;
    rq.namesFile = names;
  }
  const bool terminal = isatty(fileno(stderr));
  bool shown = false;
  if (terminal || o.progress)
    rq.options.progress = [&](const host::ExploreProgress& p) {
      std::fprintf(stderr, "%sexplore: %zu states, %zu in the frontier, %zu cycles, %.0f states/s%s",
                   terminal ? "\r" : "", p.states, p.frontier, p.cycles, p.seconds > 0 ? p.states / p.seconds : 0.0,
                   terminal ? "\033[K" : "\n");
      shown = true;
    };
  host::ExploreReport r = host::explorePlan(rq);
  if (shown && terminal) std::fprintf(stderr, "\r\033[K");
  for (const host::Finding& f : r.findings) findings.push_back(f);
  return r;
}

namespace {
std::string verdictText(const host::PropertyResult& r, size_t states, size_t depth) {
  if (r.verdict == host::Verdict::Incomplete)
    return "incomplete after " + std::to_string(states) + " states (" +
           (r.property.reachability() ? "no witness within " : "holds on every path of up to ") +
           std::to_string(depth) + " cycles)";
  return host::verdictName(r.verdict);
}
}  // namespace

void printExploreText(const host::ExploreReport& r, const std::string& plan) {
  if (!r.ran) return;
  const host::Exploration& x = r.exploration;
  std::cout << "explore: " << x.states << " states, " << x.cycles << " cycles run, "
            << (x.complete ? "complete"
                           : "incomplete (--max-states), every path of up to " + std::to_string(x.depthChecked) +
                                 " cycles checked")
            << ", " << x.seconds << " s\n";
  for (const host::PropertyResult& p : x.results) {
    std::cout << plan << ": " << verdictText(p, x.states, x.depthChecked) << ": " << p.property.text;
    if (!p.detail.empty() && p.verdict != host::Verdict::Incomplete) std::cout << ": " << p.detail;
    if (!p.path.empty())
      std::cout << " [" << (p.verdict == host::Verdict::Proved ? "witness" : "counterexample") << ": "
                << p.path.size() << " cycle" << (p.path.size() == 1 ? "" : "s")
                << (p.scenarioFile.empty() ? std::string() : ", " + p.scenarioFile) << "]";
    std::cout << "\n";
  }
  if (x.complete)
    std::cout << plan << ": " << x.neverRun.size() << " element" << (x.neverRun.size() == 1 ? "" : "s")
              << " proved dead (W301)\n";
  else
    std::cout << plan << ": " << x.notSeen.size() << " element" << (x.notSeen.size() == 1 ? "" : "s")
              << " not run in the states explored (no proof)\n";
}

nlohmann::ordered_json exploreJson(const host::ExploreReport& r) {
  if (!r.ran) return nullptr;
  const host::Exploration& x = r.exploration;
  nlohmann::ordered_json j;
  j["complete"] = x.complete;
  j["states"] = x.states;
  j["cycles"] = x.cycles;
  j["depth_checked"] = x.complete ? nullptr : nlohmann::ordered_json(x.depthChecked);
  j["seconds"] = x.seconds;
  j["properties"] = nlohmann::ordered_json::array();
  for (const host::PropertyResult& p : x.results) {
    nlohmann::ordered_json q;
    q["property"] = p.property.text;
    q["verdict"] = host::verdictName(p.verdict);
    q["detail"] = p.detail;
    q["path_cycles"] = p.path.size();
    q["scenario"] = p.scenarioFile.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(p.scenarioFile);
    j["properties"].push_back(q);
  }
  j["proved_dead"] = x.neverRun;
  j["not_seen"] = x.notSeen;
  nlohmann::ordered_json classes = nlohmann::ordered_json::object();
  for (const auto& [sense, values] : x.classes) classes[std::to_string(sense)] = values;
  j["sense_classes"] = classes;
  return j;
}

nlohmann::ordered_json exploreSarifPasses(const host::ExploreReport& r, const std::string& plan) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  if (!r.ran) return out;
  for (const host::PropertyResult& p : r.exploration.results) {
    if (p.verdict != host::Verdict::Proved) continue;
    out.push_back({{"ruleId", p.property.type == host::Property::NoPlannerError ? "E301"
                              : p.property.type <= host::Property::NestingBound ? "E302"
                                                                                : "E303"},
                   {"kind", "pass"},
                   {"level", "none"},
                   {"message", {{"text", "proved: " + p.property.text + "."}}},
                   {"locations", nlohmann::ordered_json::array(
                                     {{{"physicalLocation", {{"artifactLocation", {{"uri", plan}}}}}}})}});
  }
  return out;
}

}  // namespace instinct::cli
