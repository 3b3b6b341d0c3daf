#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace instinct::cli {

void addRun(CLI::App& app);
void addInfo(CLI::App& app);
void addBench(CLI::App& app);
void addCheck(CLI::App& app);

// The command lines of a plan file as the bench firmware receives them:
// `//` comments cut, blank lines and names lines (PELEM, RACTION, RSENSE:
// ignored by the planner) dropped, runs of spaces and tabs made one space.
std::vector<std::string> commandLines(const std::string& text);

// The exit status the chosen subcommand set.
int exitCode();
void setExitCode(int code);

}  // namespace instinct::cli
