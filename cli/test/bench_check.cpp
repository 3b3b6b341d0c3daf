// bench_check: runs `instinct bench ... --format json` and checks what it
// says: every field there, the trace identical to the host's, and figures
// that make sense together (net <= with callbacks, the stack inside the RAM,
// plan + static RAM + stack within it, ...). Counts only; wall-clock times
// are never compared with anything.
//
//   bench_check --instinct EXE [--twice] [--expect-error TEXT] [--allow-error TEXT]
//               [--expect-skipped N] -- BENCH ARGS...
//
// --twice runs the bench a second time and requires the same JSON (simavr
// counts are exact). --expect-error requires the bench to fail, saying TEXT;
// --allow-error lets it fail that way (a plan too big for the part's RAM).
// --expect-skipped requires N refused plan lines skipped (bench --lenient).
// Exit status 0 when every check holds.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "shell_run.h"

namespace {

using json = nlohmann::json;

int failures = 0;

void expect(bool ok, const std::string& what) {
  if (ok) return;
  ++failures;
  std::cerr << "bench_check: FAILED: " << what << "\n";
}


using Result = instinct::test::ShellResult;
Result runCommand(const std::string& cmd) { return instinct::test::runShell(cmd); }
using instinct::test::shellQuote;

bool has(const json& j, const char* key) { return j.is_object() && j.contains(key); }

double num(const json& j, const char* key) { return has(j, key) && j[key].is_number() ? j[key].get<double>() : -1; }

void checkStats(const json& j, const char* key, const std::string& where) {
  expect(has(j, key) && j[key].is_object(), where + ": " + key + " {min, median, max}");
  if (!has(j, key) || !j[key].is_object()) return;
  const json& s = j[key];
  for (const char* k : {"min", "median", "max"}) expect(has(s, k) && s[k].is_number(), where + ": " + key + "." + k);
  expect(num(s, "min") <= num(s, "median") && num(s, "median") <= num(s, "max"),
         where + ": " + key + ": min <= median <= max");
}

// net <= gross figure by figure; strictly less on average when callbacks ran.
void checkNetGross(const json& j, bool callbacks, const std::string& where) {
  if (!has(j, "net_cycles") || !has(j, "gross_cycles") || !j["net_cycles"].is_object() ||
      !j["gross_cycles"].is_object())
    return;
  for (const char* k : {"min", "median", "max", "mean"})
    expect(num(j["net_cycles"], k) <= num(j["gross_cycles"], k),
           where + ": net_cycles." + k + " <= gross_cycles." + k);
  if (callbacks)
    expect(num(j["net_cycles"], "mean") < num(j["gross_cycles"], "mean"),
           where + ": net cycles below the cycles with callbacks");
  expect(num(j["net_cycles"], "min") > 0, where + ": a plan cycle costs cycles");
}

void checkAvr(const json& j) {
  const double ram = num(j, "ram_bytes");
  expect(ram == 8192 || ram == 2048, "ram_bytes is the part's RAM");
  checkStats(j, "net_cycles", "all");
  checkStats(j, "gross_cycles", "all");
  checkNetGross(j, num(j, "callbacks_per_cycle") > 0, "all");
  expect(has(j, "ns_per_cycle") && has(j["ns_per_cycle"], "median"), "ns_per_cycle.median");
  const double stack = num(j, "stack_bytes"), stackAll = num(j, "stack_bytes_with_callbacks");
  expect(stack > 0 && stack < ram, "0 < stack_bytes < RAM");
  expect(stack <= stackAll && stackAll < ram, "stack_bytes <= stack_bytes_with_callbacks < RAM");
  const double plan = num(j, "plan_ram_bytes"), stat = num(j, "static_ram_bytes");
  expect(plan > 0 && plan < ram, "0 < plan_ram_bytes < RAM");
  expect(stat > 0 && stat < ram, "0 < static_ram_bytes < RAM");
  expect(plan + stat + stackAll < ram, "plan + static RAM + stack fit in the RAM");
  expect(plan + stat + num(j, "stack_peak_bytes") <= ram, "plan + static RAM + the deepest stack fit in the RAM");
  expect(num(j, "ram_untouched_bytes") > 0, "some RAM was never touched");
  const double flash = num(j, "flash_bytes");
  expect(flash > 0 && has(j, "firmware") && flash < num(j["firmware"], "text"),
         "0 < flash_bytes < the firmware's text");
  expect(num(j, "load_cycles") > 0 && num(j, "load_ms") > 0 && num(j, "load_calls") > 0, "the load was timed");
  expect(std::abs(num(j, "load_ms") - num(j, "load_cycles") / 16000.0) < 1e-6, "load_ms = load_cycles at 16 MHz");
  if (has(j, "timers_cycles") && j["timers_cycles"].is_object()) checkStats(j, "timers_cycles", "all");
  for (const json& s : j["scenarios"]) {
    const std::string where = has(s, "file") ? s["file"].get<std::string>() : "?";
    if (num(s, "cycles") <= 0) continue;
    checkStats(s, "net_cycles", where);
    checkStats(s, "gross_cycles", where);
    checkNetGross(s, num(j, "callbacks_per_cycle") > 0, where);
    expect(num(s, "stack_bytes") > 0 && num(s, "stack_bytes") <= stack, where + ": 0 < stack_bytes <= the deepest");
  }
}

void checkHost(const json& j) {
  expect(has(j, "ns_per_cycle") && j["ns_per_cycle"].is_object(), "ns_per_cycle {min, median, max}");
  if (has(j, "ns_per_cycle") && j["ns_per_cycle"].is_object()) checkStats(j, "ns_per_cycle", "all");
  expect(num(j, "repetitions") >= 1, "at least one repetition");
  expect(num(j, "plan_ram_bytes") > 0, "plan_ram_bytes > 0");
}

}  // namespace

int main(int argc, char** argv) {
  std::string instinct, expectError, allowError;
  int expectSkipped = -1;
  bool twice = false;
  std::vector<std::string> args;
  int i = 1;
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--instinct" && i + 1 < argc) {
      instinct = argv[++i];
    } else if (a == "--twice") {
      twice = true;
    } else if (a == "--expect-error" && i + 1 < argc) {
      expectError = argv[++i];
    } else if (a == "--allow-error" && i + 1 < argc) {
      allowError = argv[++i];
    } else if (a == "--expect-skipped" && i + 1 < argc) {
      expectSkipped = std::atoi(argv[++i]);
    } else if (a == "--") {
      ++i;
      break;
    } else {
      std::cerr << "usage: bench_check --instinct EXE [--twice] [--expect-error TEXT] [--allow-error TEXT] "
                   "[--expect-skipped N] -- BENCH ARGS...\n";
      return 2;
    }
  }
  for (; i < argc; ++i) args.push_back(argv[i]);
  if (instinct.empty()) {
    std::cerr << "bench_check: --instinct is required\n";
    return 2;
  }
  std::string cmd = shellQuote(instinct) + " bench";
  for (const std::string& a : args) cmd += " " + shellQuote(a);
  cmd += " --format json";
  std::cout << cmd << "\n";

  const Result r = runCommand(cmd);
  std::cerr << r.err;
  if (!expectError.empty()) {
    expect(r.status != 0, "the bench fails");
    expect(r.err.find(expectError) != std::string::npos, "it says '" + expectError + "'");
    return failures ? 1 : 0;
  }
  if (!allowError.empty() && r.status != 0 && r.err.find(allowError) != std::string::npos) {
    std::cout << "bench_check: the bench failed as allowed ('" << allowError << "')\n";
    return 0;
  }
  expect(r.status == 0, "exit status 0 (was " + std::to_string(r.status) + ")");
  json j;
  try {
    j = json::parse(r.out);
  } catch (const std::exception& e) {
    std::cerr << "bench_check: FAILED: the output is no JSON (" << e.what() << "):\n" << r.out;
    return 1;
  }
  std::cout << j.dump(2) << "\n";
  for (const char* k : {"target", "plan", "cycles", "net_cycles", "ns_per_cycle", "stack_bytes", "plan_ram_bytes",
                        "static_ram_bytes", "flash_bytes", "load_ms", "trace_matches_host", "scenarios"})
    expect(has(j, k), std::string("the field ") + k);
  expect(has(j, "trace_matches_host") && j["trace_matches_host"] == true, "trace_matches_host");
  double cycles = 0;
  if (has(j, "scenarios"))
    for (const json& s : j["scenarios"]) {
      cycles += num(s, "cycles");
      expect(has(s, "trace_matches_host") && s["trace_matches_host"] == true,
             "trace_matches_host for " + (has(s, "file") ? s["file"].get<std::string>() : std::string("?")));
    }
  expect(num(j, "cycles") == cycles && cycles > 0, "cycles is the scenarios' total, and not 0");
  if (expectSkipped >= 0) {
    const bool listed = has(j, "skipped_plan_lines") && j["skipped_plan_lines"].is_array();
    expect(listed && j["skipped_plan_lines"].size() == static_cast<size_t>(expectSkipped),
           std::to_string(expectSkipped) + " skipped plan lines (was " +
               (listed ? std::to_string(j["skipped_plan_lines"].size()) : std::string("none listed")) + ")");
  }
  if (has(j, "target") && j["target"] == "host")
    checkHost(j);
  else
    checkAvr(j);

  if (twice) {
    const Result again = runCommand(cmd);
    expect(again.status == 0 && again.out == r.out, "a second run gives the same JSON");
  }
  if (!failures) std::cout << "bench_check: all checks hold\n";
  return failures ? 1 : 0;
}
