#pragma once
#include <CLI/CLI.hpp>

namespace instinct::cli {

void addRun(CLI::App& app);
void addInfo(CLI::App& app);
void addBench(CLI::App& app);
void addCheck(CLI::App& app);
void addDia(CLI::App& app);  // import, export, draw

// The exit status the chosen subcommand set.
int exitCode();
void setExitCode(int code);

}  // namespace instinct::cli
