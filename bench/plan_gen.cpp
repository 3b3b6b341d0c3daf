#include "plan_gen.h"

#include <algorithm>

namespace instinct::bench {

namespace {

// Sense IDs of the generated plans (the scenario sets them).
constexpr int kActiveDriveSense = 5;  // GT 0: released at 1
constexpr int kGoalSense = 7;         // EQ 1: the goal CE
constexpr int kPatternSense = 8;      // EQ 1: the pattern CE
constexpr int kFillerCESense = 4;     // the filler CEs' sense, never read

// Appends "A <letter> f0 f1 ..." as one line.
void line(std::string& out, char letter, std::initializer_list<long> fields) {
  out += "A ";
  out += letter;
  for (long f : fields) {
    out += ' ';
    out += std::to_string(f);
  }
  out += '\n';
}

}  // namespace

const char* shapeName(Shape s) { return s == Shape::Path ? "path" : "worst"; }

bool parseShape(const std::string& name, Shape& out) {
  if (name == "path") out = Shape::Path;
  else if (name == "worst") out = Shape::Worst;
  else return false;
  return true;
}

SweepPlan makeSweepPlan(Shape shape, uint32_t elements) {
  elements = std::clamp(elements, kMinSweepElements, kMaxSweepElements);
  const uint32_t units = elements / kUnitElements;
  const uint32_t extra = elements % kUnitElements;
  SweepPlan plan;
  plan.elements = elements;
  plan.drives = units;
  // The largest value in the plan is the highest ID (= elements); drive
  // priorities go up to units + 1 at most.
  plan.idBits = elements <= 0xFF ? 8 : 16;

  std::string& t = plan.text;
  t.reserve(static_cast<size_t>(elements) * 24 + 256);
  t += "// Sweep plan, shape " + std::string(shapeName(shape)) + ": " + std::to_string(elements) + " elements, " +
       std::to_string(units) + " drives (bench/make_sweep_plan).\n";
  t += shape == Shape::Path ? "// The active drive (ID 1) has the highest priority: a cycle walks one short path.\n"
                            : "// The active drive (ID 1) has the lowest priority: a cycle reads every drive's releaser.\n";
  t += "R C\n";
  // R I nAP nAPE nC nCE nD nA
  t += "R I " + std::to_string(units) + " " + std::to_string(2 * units) + " " + std::to_string(units) + " " +
       std::to_string(2 * units) + " " + std::to_string(units) + " " + std::to_string(3 * units + extra) + "\n";
  for (uint32_t u = 0; u < units; ++u) {
    const long b = static_cast<long>(u) * kUnitElements;
    const long d = b + 1, c = b + 2, ceGoal = b + 3, cePattern = b + 4, ap = b + 5, ape1 = b + 6, ape2 = b + 7,
               a1 = b + 8, a2 = b + 9, a3 = b + 10;
    const bool active = u == 0;
    // Priorities are distinct, so plan order never decides between drives.
    long priority;
    if (shape == Shape::Path) priority = active ? units : units - u;
    else priority = active ? 1 : units - u + 1;
    if (active) {
      line(t, 'D', {d, c, priority, 0, kActiveDriveSense, 2 /*GT*/, 0, 0, 0, 0, 0, 0});
    } else {
      // Three comparators, none of which the scenario's values release
      // (senses 1..3 stay 0).
      switch (u % 3) {
        case 0: line(t, 'D', {d, c, priority, 0, 1, 2 /*GT*/, 100, 0, 0, 0, 0, 0}); break;
        case 1: line(t, 'D', {d, c, priority, 0, 2, 3 /*LT*/, -100, 0, 0, 0, 0, 0}); break;
        default: line(t, 'D', {d, c, priority, 0, 3, 0 /*EQ*/, 1000, 0, 0, 0, 0, 0}); break;
      }
    }
    line(t, 'C', {c, 0});
    // The goal first: CE records then need no reordering when linked.
    line(t, 'E', {ceGoal, c, a3, 2, 0, active ? kGoalSense : kFillerCESense, 0 /*EQ*/, 1, 0, 0});
    line(t, 'E', {cePattern, c, ap, 1, 0, active ? kPatternSense : kFillerCESense, 0 /*EQ*/, 1, 0, 0});
    line(t, 'P', {ap});
    line(t, 'L', {ape1, ap, a1, 1});
    line(t, 'L', {ape2, ap, a2, 2});
    line(t, 'A', {a1, 1, static_cast<long>(u % 100)});
    line(t, 'A', {a2, 2, 0});
    line(t, 'A', {a3, 3, 0});
  }
  for (uint32_t i = 0; i < extra; ++i) line(t, 'A', {static_cast<long>(units * kUnitElements + i + 1), 4, 0});
  return plan;
}

std::string sweepScenarioText() {
  return "# Sweep scenario (bench/plan_gen.cpp), the same for every size and shape.\n"
         "# Filler drives read senses 1..3, which stay 0: never released.\n"
         "sense 1 0\n"
         "sense 2 0\n"
         "sense 3 0\n"
         "# The active drive is released; its pattern CE too, its goal not yet.\n"
         "sense 5 1\n"
         "sense 8 1\n"
         "sense 7 0\n"
         "cycle 6\n"
         "# The goal is released: the competence reaches it and succeeds.\n"
         "sense 7 1\n"
         "cycle 4\n"
         "# The goal is lost and an action stays in progress: the pattern holds.\n"
         "sense 7 0\n"
         "action 2 P\n"
         "cycle 3\n"
         "action 2 S\n"
         "cycle 3\n";
}

}  // namespace instinct::bench
