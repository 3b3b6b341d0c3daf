// Generated plans for the size sweep: the same plan structure at any size
// from 10 to 65,535 elements, in two shapes that differ only in which drive
// is released.
//
// Every plan is made of units of 10 elements: a Drive -> an AND Competence
// with two CEs (the goal, priority 2 -> an Action; priority 1 -> an Action
// Pattern of two APEs -> two Actions). Unit 0 is the active unit; the other
// units fill the plan and are never released. Elements left over after the
// last whole unit are unreferenced Actions.
//
//  - Shape::Path: the active drive has the highest priority, so a cycle
//    reads one drive releaser and walks a fixed path of a few elements,
//    whatever the plan's size.
//  - Shape::Worst: the active drive has the lowest priority, so a cycle reads
//    every other drive's releaser (all fail) before the active one runs.
//
// Both shapes run under the same scenario (sweepScenarioText).
#pragma once
#include <cstdint>
#include <string>

namespace instinct::bench {

enum class Shape { Path, Worst };

const char* shapeName(Shape s);  // "path", "worst"
bool parseShape(const std::string& name, Shape& out);

struct SweepPlan {
  std::string text;  // the .inst text (SPEC §11 commands)
  uint32_t elements = 0;
  uint32_t drives = 0;
  int idBits = 8;  // 8 when every value fits 8 bits, else 16
};

constexpr uint32_t kUnitElements = 10;
constexpr uint32_t kMinSweepElements = kUnitElements;
constexpr uint32_t kMaxSweepElements = 65535;  // the largest 16-bit ID

// The plan of `elements` elements (kMinSweepElements..kMaxSweepElements;
// a value out of range is clamped).
SweepPlan makeSweepPlan(Shape shape, uint32_t elements);

// The scenario (SPEC §13) both shapes run: 16 cycles in which the active
// competence climbs to its goal, succeeds, and waits on an action in
// progress, then finishes it. It never releases a filler drive.
std::string sweepScenarioText();

}  // namespace instinct::bench
