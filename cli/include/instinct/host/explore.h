// Part 4 of `instinct check`: exhaustive exploration (bounded model
// checking) of a plan on the reference model.
//
// Every reachable runtime state of the plan is visited, breadth first, from
// the initial state. One step is one plan cycle, taken every way the world
// can answer it: each sense a releaser reads takes each of its value
// classes (cut by the plan's own thresholds and hysteresis edges, so that
// every value of a class behaves alike for every releaser), each action call
// each of its four outcomes, and before the cycle the timer ticks
// (processTimers(1)) or not, when the plan has an interval or a ramp.
// Within one cycle a sense keeps the value it was first read with (as a
// scenario gives it, and as part 2's guard reasoning assumes). The host's
// priority commands (SPEC §11) are not explored, nor data bits in action
// results. States are compared
// by the model's runtime state as the decisions see it (Snapshot::state,
// with the latches, CE states and APE states that no rule will read set to
// one value) and the state of the property automata. An exploration that
// reaches its state limit still checked every path of up to
// Exploration::depthChecked cycles.
//
// Properties: built in, no ERROR from the planner's own logic, and no cycle
// beyond the bounds of part 3 (planBounds); every element that no explored
// cycle runs is proved dead when the exploration is complete; and the user's
// (parseProperty). A refuted property, or a proved reachability property,
// comes with the shortest path as a scenario (SPEC §13) that `instinct run`
// replays.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "instinct/host/check.h"
#include "instinct/host/plan_desc.h"

namespace instinct::host {

struct Property {
  enum Type {
    NoPlannerError,   // a cycle that returns ERROR had an action return ERROR
    SenseReadBound,   // no cycle reads more senses than planBounds().senseReads
    ActionCallBound,  // ... calls more actions than planBounds().actionCalls
    NestingBound,     // ... nests deeper than planBounds().nesting
    CanRun,           // "drive X can run" (or ce, action, ...): some reachable cycle runs X
    ActionNeverWhile, // "action A never runs while sense S < v"
    DriveRunsWithin,  // "whenever drive X's releaser holds for N cycles, X runs"
  };
  Type type = NoPlannerError;
  std::string text;  // as given, or the built-in's wording
  std::string slug;  // the counterexample's file name, without .scn
  uint32_t element = 0;            // CanRun: X's element ID
  uint32_t drive = 0;              // DriveRunsWithin: its element ID
  std::vector<uint32_t> actions;   // ActionNeverWhile: the Action elements meant
  uint32_t sense = 0;              // ActionNeverWhile
  std::string op;                  // ActionNeverWhile: < <= > >= = !=
  int32_t value = 0;               // ActionNeverWhile
  uint32_t cycles = 0;             // DriveRunsWithin: N
  size_t bound = 0;                // the bound properties
  bool reachability() const { return type == CanRun; }
};

// The user's properties, one per --property:
//   drive X can run      (or competence, ce, pattern, ape, action, element)
//   action A never runs while sense S OP V      (OP: < <= > >= = !=)
//   whenever drive X's releaser holds for N cycles, X runs
// X, A and S are names (PELEM, RACTION, RSENSE) or numbers: a drive's
// element ID; an Action element's ID, else an actionID (every Action element
// that calls it); a senseID. "A runs" means an Action element of A executes
// (SPEC §6) in that cycle. "The releaser holds" means its comparison is true
// on the value the sense has in that cycle, without hysteresis (TR always
// holds, FL never); "X runs" means drive X executes in that cycle; the
// property fails when N cycles in a row the releaser holds and X does not
// run. On failure, error names the property and the offending word.
bool parseProperty(const std::string& text, const PlanDesc& plan, const Names& names, Property& out,
                   std::string& error);

// The built-in properties for a plan.
std::vector<Property> builtInProperties(const PlanDesc& plan);

enum class Verdict { Proved, Refuted, Incomplete };
const char* verdictName(Verdict v);  // "proved", "refuted", "incomplete"

// One step of a path: what the world did in one plan cycle.
struct Step {
  bool tick = false;                                 // processTimers(1) before the cycle
  std::vector<std::pair<uint32_t, int16_t>> senses;  // each sense the cycle read (or a property names)
  std::vector<std::pair<uint32_t, Status>> actions;  // each action ID called, with its outcome
};

struct PropertyResult {
  Property property;
  Verdict verdict = Verdict::Incomplete;
  // Refuted: the shortest path to the violation, which happens in its last
  // cycle; CanRun proved: the shortest path to a cycle that runs the
  // drive. Empty otherwise (and for "can run" refuted by a complete search).
  std::vector<Step> path;
  uint32_t element = 0;      // the element at fault, when one is (0: none)
  std::string detail;        // what happened in the last cycle, for a person
  std::string scenarioFile;  // where the path was written ("" when not)
};

struct ExploreProgress {
  size_t states = 0, frontier = 0, cycles = 0;
  double seconds = 0;
};

struct ExploreOptions {
  size_t maxStates = 200000;
  // Called at most four times a second while the exploration runs.
  std::function<void(const ExploreProgress&)> progress;
  // The two reductions, on unless a test compares without them: skip a
  // sense's value class that every releaser that read it would treat as one
  // already run; forget in the state key what no decision reads.
  bool pruneClasses = true;
  bool canonicalStates = true;
};

struct Exploration {
  bool complete = false;  // every reachable state was explored
  size_t states = 0;      // distinct states found
  size_t cycles = 0;      // plan cycles run (every combination of choices, from every state)
  // When incomplete: every path of up to this many cycles from the start
  // was checked (bounded model checking to that depth); 0 when complete.
  size_t depthChecked = 0;
  double seconds = 0;
  std::vector<PropertyResult> results;  // the built-ins, then the user's, in order
  std::vector<uint32_t> notSeen;        // elements no explored cycle executes, plan order
  std::vector<uint32_t> neverRun;       // the same when complete (proved dead), else empty
  std::map<uint32_t, std::vector<int16_t>> classes;  // per sense ID, the values tried
};

// Explores the plan (well formed) with the built-in properties and the
// user's; the names serve the details.
Exploration explore(const PlanDesc& plan, const std::vector<Property>& user, const ExploreOptions& options,
                    const Names& names = Names());

// The path as a scenario file: a comment header naming the property and the
// plan, then per step the sense and action lines that change the world,
// `timers 1` when the timer ticked and `cycle 1`.
std::string pathScenario(const PropertyResult& r, const std::string& planFile);

// --- instinct check --explore --------------------------------------------

struct ExploreRequest {
  std::string planFile, planText;
  std::string namesFile, namesText;  // namesFile "" when none
  int idBits = 8;
  bool lenient = false;
  std::vector<std::string> properties;  // --property, as given
  ExploreOptions options;
  std::string counterexampleDir;  // "" : write no scenario
};

struct ExploreReport {
  bool ran = false;  // false: the plan did not load, or a property did not parse
  Exploration exploration;
  // E301..E304 for refutations and bad properties, W301 for every element
  // proved dead, W302 for an incomplete exploration.
  std::vector<Finding> findings;
};

ExploreReport explorePlan(const ExploreRequest& request);

}  // namespace instinct::host
