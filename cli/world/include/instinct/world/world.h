// The Instinct Robot World (../shared/WORLD.md), headless: a 90 x 40 grid
// of walls in which N robots, each with a robot planner and a monitor
// planner on the core, wander, avoid walls and mate.
//
// Each plan is loaded once (through host::HostPlanner) and written as a
// binary image (image.h); every robot runs ImagePlanners over those shared,
// read-only images with its own runtime state, so a thousand robots cost a
// thousand runtime buffers and no plan copies.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "instinct/host/diagnostic.h"
#include "instinct/host/plan_desc.h"
#include "instinct/image.h"

namespace instinct::world {

// 16-bit IDs: the monitor plan has priority 600 (WORLD §1, §14.5).
using Id = uint16_t;
using Core = ImagePlanner<Id, RamMem>;

constexpr int kWidth = 90, kHeight = 40;
constexpr uint32_t kEmptyInterval = 32767;  // an empty slot of the interval ring (§8)
constexpr int kRing = 3;

// WORLD §2.2.
bool isWall(int x, int y);
int freeCells();

// One plan, loaded once: its image and names. Robots attach to `image`.
struct SharedPlan {
  std::string path;
  std::vector<uint8_t> image;
  host::Names names;
  size_t runtimeBytes = 0;
  bool present() const { return !image.empty(); }
  // Kind-local index of the element with this ID (drives keep plan order).
  bool find(Id id, Kind& kind, Id& index) const;
};

// Loads a plan file as the original does (WORLD §3.1): only lines without
// `//` are used; PLAN lines (the text after the first five characters) go
// to the planner and PELEM lines to the names; everything else is ignored.
bool loadWorldPlan(const std::string& path, SharedPlan& plan, host::Diagnostics& diags);

// Both plans and what the world looks up in them by name (§3.2).
struct Plans {
  SharedPlan robot, monitor;  // monitor absent: no monitor planner (§3.3)
  bool hasMate = false;
  Id mateDrive = 0;  // kind-local drive index
  Id matePriority = 0, explorePriority = 0;
};
// The robot plan and, unless monitorPath is empty or "none", the monitor plan.
bool loadPlans(const std::string& robotPath, const std::string& monitorPath, Plans& plans,
               host::Diagnostics& diags);
// ../shared/plans/robotworld as the build was configured.
std::string defaultPlanDir();

// A seeded stream of uniform integers 0..32767 (§13): SplitMix64, the top
// 15 bits of each output. The same seed gives the same stream everywhere.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint16_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<uint16_t>(z >> 49);
  }

 private:
  uint64_t s_;
};

// Where a replay takes the random draws from instead of the stream
// (WORLD §16.1): the logged Random values, a searched RandomTurn direction,
// the logged initial priority.
class DrawSource {
 public:
  virtual ~DrawSource() = default;
  virtual int randomSense(uint32_t robot) = 0;          // 1..100
  virtual bool turnPositive(uint32_t robot) = 0;        // RandomTurn: +v?
  virtual Id initialMatePriority(uint32_t robot) = 0;   // runtime priority after setup
};

class World;

struct Robot {
  World* world = nullptr;
  uint32_t index = 0;
  // World state (§5.1).
  int x = kWidth / 2, y = kHeight / 2;
  int h = 0, s = 0, target = 0;
  bool turnInProgress = false, moveInProgress = false;
  int moveRemaining = 0, sleepRemaining = 0;
  char ch = 'a';
  // Bookkeeping (§5.2).
  uint64_t matings = 0;
  uint32_t intervalCounter = 0;
  uint32_t intervals[kRing] = {kEmptyInterval, kEmptyInterval, kEmptyInterval};
  int ringIndex = 0;
  // Monitor state (§9.2).
  Id storedPriority = 0;
  char storedChar = '*';
  int monitorSleep = 0;
  // The planners: over the shared images, runtime in the world's buffers.
  std::unique_ptr<Core> planner, monitor;

  uint32_t averageInterval() const;  // the AvgMatingInterval sense (§8)
};

// What the GUI showed (§11.2), exactly (per mille, not rounded).
struct Figures {
  uint64_t ticks = 0, robots = 0, matings = 0;
  double movingPer1000 = 0, ticksPerMating = 0, monitorIntervened = 0;
};

class World {
 public:
  // Adds N robots in one batch (§10.1), drawing from the seeded stream or
  // from `draws` when given (a replay; it must outlive the world).
  World(const Plans& plans, uint32_t robots, uint64_t seed, DrawSource* draws = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One tick (§10.2): every robot's two plan cycles in creation order, the
  // move phase, the statistics.
  void tick();
  void run(uint64_t ticks) {
    for (uint64_t t = 0; t < ticks; ++t) tick();
  }

  Figures figures() const;
  uint64_t ticks() const { return ticks_; }
  uint64_t planCycles() const { return planCycles_; }
  uint32_t size() const { return static_cast<uint32_t>(robots_.size()); }
  const Robot& robot(uint32_t i) const { return *robots_[i]; }
  Robot& robot(uint32_t i) { return *robots_[i]; }
  const Plans& plans() const { return plans_; }
  // Robots on a cell (§2.4: any number may share one).
  uint32_t occupancy(int x, int y) const { return cells_[static_cast<size_t>(y) * kWidth + x]; }

  // Monitor events of robot i's robot planner (all six global flags set);
  // null detaches.
  void attachRobotMonitor(uint32_t i, const Monitor* m);

  // The senses and actions (§6, §7, §9); public for the tests.
  int16_t robotSense(Robot& r, uint16_t id);
  Status robotAction(Robot& r, uint16_t id, int16_t value, bool check);
  int16_t monitorSense(Robot& r, uint16_t id);
  Status monitorAction(Robot& r, uint16_t id, int16_t value, bool check);
  int probe(const Robot& r, int heading, int direction) const;
  bool motion(Robot& r);  // §5.3; true when the last step succeeded

 private:
  const Plans& plans_;
  DrawSource* draws_;
  Rng rng_;
  std::vector<std::unique_ptr<Robot>> robots_;
  std::vector<uint16_t> runtime_;  // every planner's runtime state, Id-aligned
  std::vector<uint32_t> cells_;    // robots per cell
  uint64_t ticks_ = 0, robotTicks_ = 0, movingTicks_ = 0, monitorTicks_ = 0, planCycles_ = 0;

  uint16_t draw() { return rng_.next(); }
  Status turn(Robot& r, int v, bool check, bool randomDirection);
  void moveTo(Robot& r, int x, int y);
  void noteAction(Robot& r, uint16_t id, Status st);
};

// The display character of robot i (§10.1): a..z, A..Z, 0..9, cyclically.
char robotChar(uint32_t i);

}  // namespace instinct::world
