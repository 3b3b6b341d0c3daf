// profile_check: runs `instinct bench ... --format json` on an AVR target
// with and without --profile and checks that the profile makes sense:
//
//   - profiling changes none of the bench's own figures;
//   - in each phase (plan cycles, load, processTimers) the functions' self
//     cycles add up to the phase's net total, and the plan's total agrees
//     with the bench's net figure;
//   - the function running the plan (runPlan, or the firmware's wrapper it
//     is inlined into) is there, entered once per plan cycle;
//   - no callback code is charged: the world's callbacks and the rest of
//     the firmware's fw:: code have no cycles in the plan, and the gates
//     only their few instructions outside the GPIOR2 marks;
//   - the deepest stack of any function is the bench's stack figure.
//
//   profile_check --instinct EXE -- BENCH ARGS...
//
// Exit status 0 when every check holds.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "shell_run.h"

namespace {

using json = nlohmann::json;

int failures = 0;

void expect(bool ok, const std::string& what) {
  if (ok) return;
  ++failures;
  std::cerr << "profile_check: FAILED: " << what << "\n";
}


// stdout of a shell command (stderr passes through); status -1 if it did not run.
std::string runCommand(const std::string& cmd, int& status) {
  const instinct::test::ShellResult r = instinct::test::runShell(cmd, true);
  status = r.status;
  return r.out;
}
using instinct::test::shellQuote;

bool has(const json& j, const char* key) { return j.is_object() && j.contains(key); }

double num(const json& j, const char* key) { return has(j, key) && j[key].is_number() ? j[key].get<double>() : -1; }

std::string nameOf(const json& f) { return has(f, "function") ? f["function"].get<std::string>() : ""; }

bool near(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance; }

std::string str(double x) {
  std::ostringstream o;
  o << std::setprecision(15) << x;
  return o.str();
}

// The checks every phase's table must pass; returns the deepest stack in it.
double checkPhase(const json& j, const char* key, const char* phase) {
  const std::string where = std::string(key) + ": ";
  expect(has(j, key) && j[key].is_array(), where + "an array");
  expect(has(j, "profile_totals") && has(j["profile_totals"], phase), where + "profile_totals." + phase);
  if (!has(j, key) || !j[key].is_array() || !has(j, "profile_totals") || !has(j["profile_totals"], phase)) return 0;
  const json& t = j["profile_totals"][phase];
  const double net = num(t, "net_cycles"), charged = num(t, "profiled_cycles");
  double self = 0, percent = 0, stack = 0;
  bool root = false;
  for (const json& f : j[key]) {
    const double s = num(f, "self_cycles"), incl = num(f, "inclusive_cycles");
    self += s;
    percent += num(f, "self_percent");
    stack = std::max(stack, num(f, "stack_bytes"));
    root = root || (charged > 0 && incl == charged);
    expect(s <= incl && incl <= charged, where + nameOf(f) + ": self <= inclusive <= the total");
    expect(num(f, "calls") >= 0 && num(f, "stack_bytes") >= 0, where + nameOf(f) + ": calls and stack");
  }
  // Every cycle is charged to exactly one function: equal, give or take
  // rounding if a figure is ever derived.
  expect(near(self, net, 1 + net * 1e-3), where + "self cycles (" + str(self) + ") add up to the net total (" +
                                              str(net) + ")");
  expect(charged == net, where + "the profiled cycles are the net total");
  if (net > 0) {
    expect(near(percent, 100, 1.5), where + "the percentages add up to 100 (" + str(percent) + ")");
    expect(root, where + "the function holding the marks includes every cycle");
  }
  return stack;
}

}  // namespace

int main(int argc, char** argv) {
  std::string instinct;
  std::vector<std::string> args;
  int i = 1;
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--instinct" && i + 1 < argc) {
      instinct = argv[++i];
    } else if (a == "--") {
      ++i;
      break;
    } else {
      std::cerr << "usage: profile_check --instinct EXE -- BENCH ARGS...\n";
      return 2;
    }
  }
  for (; i < argc; ++i) args.push_back(argv[i]);
  if (instinct.empty()) {
    std::cerr << "profile_check: --instinct is required\n";
    return 2;
  }
  std::string cmd = shellQuote(instinct) + " bench";
  for (const std::string& a : args) cmd += " " + shellQuote(a);
  cmd += " --format json";
  std::cout << cmd << " [--profile]\n";
  int plainStatus = 0, status = 0;
  const std::string plainOut = runCommand(cmd, plainStatus), out = runCommand(cmd + " --profile", status);
  expect(plainStatus == 0 && status == 0, "both benches exit 0");
  json plain, j;
  try {
    plain = json::parse(plainOut);
    j = json::parse(out);
  } catch (const std::exception& e) {
    std::cerr << "profile_check: FAILED: the output is no JSON (" << e.what() << ")\n";
    return 1;
  }

  // Profiling adds its fields and changes nothing else.
  json rest = j;
  for (const char* k : {"profile", "profile_load", "profile_timers", "profile_totals"}) {
    expect(has(j, k), std::string("the field ") + k);
    rest.erase(k);
  }
  expect(rest == plain, "the figures with --profile are those without");

  const double planStack = checkPhase(j, "profile", "plan");
  checkPhase(j, "profile_load", "load");
  checkPhase(j, "profile_timers", "timers");
  if (failures || !j["profile"].is_array()) return 1;

  // The plan cycles against the bench's own figures.
  const double cycles = num(j, "cycles");
  const json& totals = j["profile_totals"];
  expect(near(num(totals["plan"], "net_cycles"), num(j["net_cycles"], "mean") * cycles, 0.05 * cycles + 1),
         "the plan's net total is the net mean times the cycles");
  expect(num(totals["plan"], "calls") == cycles, "one plan phase per plan cycle");
  expect(planStack == num(j, "stack_bytes"), "the deepest function's stack (" + str(planStack) +
                                                 ") is stack_bytes (" + str(num(j, "stack_bytes")) + ")");
  bool runPlan = false;
  double gateCalls = 0;
  for (const json& f : j["profile"]) {
    const std::string n = nameOf(f);
    if (n.find("runPlan") != std::string::npos && num(f, "calls") == cycles && num(f, "self_cycles") > 0)
      runPlan = true;
    const bool gate = n == "fwReadSenseGate" || n == "fwExecuteActionGate" || n == "fwOnEventGate";
    if (gate) {
      gateCalls += num(f, "calls");
      // ldi, out and ret outside the marks: at most 8 cycles a call.
      expect(num(f, "self_cycles") <= 8 * num(f, "calls"), n + ": only the gate's own instructions");
    }
    const bool callback = n == "fwReadSense" || n == "fwExecuteAction" || n == "fwOnEvent" || n.rfind("fw::", 0) == 0;
    expect(!callback || num(f, "self_cycles") == 0, n + ": callback code charged to the plan");
  }
  expect(runPlan, "a runPlan function, entered once per plan cycle");
  expect(near(gateCalls, num(j, "callbacks_per_cycle") * cycles, 0.05 * cycles + 1),
         "the gates are entered once per callback");

  // The load: its total is the bench's load figure, spent in the command
  // interpreter (text build) or the attach (image build).
  expect(num(totals["load"], "net_cycles") == num(j, "load_cycles"), "the load's net total is load_cycles");
  expect(num(totals["load"], "calls") == num(j, "load_calls"), "one load phase per load call");
  bool loader = false;
  for (const json& f : j["profile_load"]) {
    const std::string n = nameOf(f);
    loader = loader || ((n.find("runCommand") != std::string::npos || n.find("attach") != std::string::npos) &&
                        num(f, "self_cycles") > 0);
  }
  expect(loader, "the load runs in runCommand or attach");

  std::cout << "profile_check: " << j["profile"].size() << " functions in the plan cycles, "
            << j["profile_load"].size() << " in the load\n";
  if (!failures) std::cout << "profile_check: all checks hold\n";
  return failures ? 1 : 0;
}
