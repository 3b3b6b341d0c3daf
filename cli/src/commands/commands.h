#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace instinct::cli {

void addRun(CLI::App& app);
void addInfo(CLI::App& app);
void addBench(CLI::App& app);
void addCheck(CLI::App& app);
void addDia(CLI::App& app);  // import, export, draw
void addImage(CLI::App& app);  // a plan's binary image (image.cpp)
void addWorld(CLI::App& app);  // the Robot World (world.cpp)
void addLink(CLI::App& app);    // the robot link
void addReplay(CLI::App& app);  // a monitor log of the link

// The command lines of a plan file as the bench firmware receives them:
// `//` comments cut, blank lines and names lines (PELEM, RACTION, RSENSE:
// ignored by the planner) dropped, runs of spaces and tabs made one space.
std::vector<std::string> commandLines(const std::string& text);

// The binary plan image (image.h) of a plan's text, as the image firmware
// takes it; empty when the plan does not load.
// lenient: refused plan lines are skipped (as `--lenient` loads).
std::vector<uint8_t> planImageOf(const std::string& text, const std::string& file, int ids, bool lenient = false);

// Reads a monitor log (instinct link monitor --log: one JSON object a line,
// each with at least "cycle" and "event"), calling each(object, line number)
// for every line but blank ones. False, with "FILE:LINE: why" in error, when
// the file cannot be read or a line is not one of a log (each has then seen
// the lines before it).
bool readMonitorLog(const std::string& path, const std::function<void(const nlohmann::json&, int)>& each,
                    std::string& error);

// The ID width a command runs a plan with: `given` when the user chose one
// (8 or 16), else (0) 8 when the plan loads with 8-bit IDs and 16 when only
// 16-bit IDs hold it, which `who` then says on standard error, so a plan
// numbered past 255 runs without a page of refusals.
int idsFor(const std::string& plan, bool lenient, int given, const char* who);

// The exit status the chosen subcommand set.
int exitCode();
void setExitCode(int code);

}  // namespace instinct::cli
