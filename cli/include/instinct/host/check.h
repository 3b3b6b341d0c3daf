// `instinct check`: findings about a plan, each under a rule code. The
// errors are SPEC §11 refusals and §12 problems (the loader's diagnostics);
// the warnings come from analysing a well-formed plan's description:
// elements that can never run, settings with no effect, ties that plan order
// decides, and guards that contradict the guards above them.
#pragma once
#include <string>
#include <vector>

#include "instinct/host/diagnostic.h"
#include "instinct/host/plan_desc.h"
#include "instinct/host/scenario.h"

namespace instinct::host {

enum class Severity { Error, Warning };

struct CheckRule {
  const char* code;     // "W250"
  const char* name;     // "contradictory-guard"
  Severity severity;
  const char* summary;  // one sentence, for --rules and SARIF
};
// Every rule, in code order.
const std::vector<CheckRule>& checkRules();
// Null for a code no rule has.
const CheckRule* findCheckRule(const std::string& code);

struct Finding {
  std::string rule;         // a CheckRule code
  std::string file;
  int line = 0;             // 0: about the file as a whole
  int column = 0;
  uint32_t element = 0;     // 0: about no one element
  std::string elementName;  // "" when the plan gives it no name
  std::string message;      // what is wrong
  std::string fix;          // how to fix it
  Severity severity = Severity::Warning;  // the rule's, but a line --lenient skipped is a warning
};

// A plan's names, each as given: unlike Names, a name given twice is kept
// twice, so duplicates can be reported.
struct NameEntry {
  enum Table { Element, Action, Sense } table = Element;
  uint32_t id = 0;
  std::string name;
  std::string file;
  int line = 0;
};

struct CheckInput {
  const PlanDesc* plan = nullptr;  // well formed
  std::string planFile;
  std::vector<std::string> planLines;  // the plan file's text, for the names in its comments
  std::vector<NameEntry> names;        // from the plan file and the names file
  bool namesFile = false;              // a names file was given: every element should be named
  // Paths explored per drive before the guard analysis gives up (and then
  // claims nothing is dead by its guards).
  size_t pathLimit = 200000;
};

// Part 2 of `instinct check`: the warnings, in line order.
std::vector<Finding> analysePlan(const CheckInput& in);

// The loader's diagnostics as findings; each error carries its rule code.
std::vector<Finding> findingsOf(const Diagnostics& diags);

// Names lines of a text, each as given; false (and diagnostics) when one is
// malformed.
bool collectNames(const std::string& text, const std::string& file, int idBits, std::vector<NameEntry>& out,
                  Diagnostics& diags);

// Part 3, the bounds a plan's own structure gives, for any world: in one
// plan cycle, the most competences and patterns nested on the path that
// runs, the most sense reads and the most action calls.
struct PlanBounds {
  bool known = false;      // false: the plan is not well formed
  size_t nesting = 0;      // competences and action patterns on one path below a drive
  size_t senseReads = 0;   // every drive's releaser, then the worst path through one drive's subtree
  size_t actionCalls = 0;  // 1 when any action is reachable: a cycle runs at most one
};
PlanBounds planBounds(const PlanDesc& plan);

// What one step of the core's plan cycle costs on a target, in CPU cycles
// outside the callbacks (monitor off): `instinct check --target` measures
// them in simavr on calibration plans (each the most one more step was seen
// to add, so that the bound is an upper one).
struct StepCosts {
  uint32_t cycle = 0;       // the call, its set-up, the drive that runs and its action call
  uint32_t drive = 0;       // each further drive tried that does not run
  uint32_t sortDrive = 0;   // re-sorting the drives (after a priority changed): each drive
  uint32_t sortPair = 0;    // ... and each pair of drives it has to swap
  uint32_t competence = 0;  // each competence on the path
  uint32_t ce = 0;          // each CE of such a competence (its releaser, the scans over it)
  uint32_t orPair = 0;      // an OR competence's resume: each CE of its largest priority group, times each CE
  uint32_t pattern = 0;     // each action pattern on the path
};

// The step counts of the worst plan cycle the plan's structure allows, for
// any world, and what they cost.
struct CycleWork {
  uint64_t drives = 0, sortDrives = 0, sortPairs = 0, competences = 0, ces = 0, orPairs = 0, patterns = 0;
  uint64_t cost(const StepCosts& c) const;
};
// The costliest cycle: every drive tried before the last, the drives
// re-sorted from the worst order, then the costliest path below one drive.
// Returns the cost; `work` (if given) gets its step counts.
uint64_t worstCycleCost(const PlanDesc& plan, const StepCosts& costs, CycleWork* work = nullptr);

// A random world for a plan, as a scenario (SPEC §13): each cycle some of
// the plan's senses take a value at or either side of a threshold or band
// edge of the plan's, now and then an action's outcome changes (any of the
// four) and the timers tick. The text depends on the arguments alone.
std::string randomWorld(const PlanDesc& plan, uint32_t seed, int cycles);

// The most one plan cycle of the core did on this host under the scenarios.
struct MeasuredCycles {
  size_t scenarios = 0;
  uint64_t cycles = 0;
  size_t senseReads = 0, actionCalls = 0;
};
// What `instinct check` reads: the plan's text and, optionally, a names
// file's.
struct CheckRequest {
  std::string planFile, planText;
  std::string namesFile, namesText;  // namesFile "" when none
  int idBits = 8;
  bool lenient = false;
  size_t pathLimit = CheckInput().pathLimit;
};

// Parts 1 and 2: the load's errors (and, with lenient, its skipped lines),
// then, when the plan is well formed, analysePlan's warnings (and, given
// bounds, its planBounds; given plan, the plan's description).
std::vector<Finding> checkPlan(const CheckRequest& request, PlanBounds* bounds = nullptr, PlanDesc* plan = nullptr);

// Runs the request's plan (it must load) under each scenario on the core.
MeasuredCycles measureOnHost(const CheckRequest& request, const std::vector<Scenario>& scenarios);

// The exit status of `instinct check`: 2 with an error, 1 with a warning
// under strict, else 0.
int checkExitStatus(const std::vector<Finding>& findings, bool strict);

}  // namespace instinct::host
