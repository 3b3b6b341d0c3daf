// instinct check --explore (part 4, host/explore.h): its options, and its
// part of each output format. check.cpp calls these in one place each.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "instinct/host/explore.h"

namespace instinct::cli {

struct ExploreCliOptions {
  bool explore = false;
  size_t maxStates = host::ExploreOptions().maxStates;
  std::vector<std::string> properties;
  std::string counterexampleDir;
  bool progress = false;
};

void addExploreOptions(CLI::App& cmd, ExploreCliOptions& o);

// Runs part 4 when --explore (or a --property) asks for it; its findings
// go to the end of `findings`. ran is false when it did not run.
host::ExploreReport runExplore(const ExploreCliOptions& o, const std::string& plan, const std::string& names, int ids,
                               bool lenient, std::vector<host::Finding>& findings);

// One line per result, after the findings.
void printExploreText(const host::ExploreReport& r, const std::string& plan);
// The "explore" member of the JSON output (null when it did not run).
nlohmann::ordered_json exploreJson(const host::ExploreReport& r);
// SARIF results of kind "pass" for the properties it proved.
nlohmann::ordered_json exploreSarifPasses(const host::ExploreReport& r, const std::string& plan);

}  // namespace instinct::cli
