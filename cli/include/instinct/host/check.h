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
// bounds, its planBounds).
std::vector<Finding> checkPlan(const CheckRequest& request, PlanBounds* bounds = nullptr);

// The exit status of `instinct check`: 2 with an error, 1 with a warning
// under strict, else 0.
int checkExitStatus(const std::vector<Finding>& findings, bool strict);

}  // namespace instinct::host
