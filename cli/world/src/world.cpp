#include "instinct/world/world.h"

#include <algorithm>
#include <sstream>

#include "instinct/host/plan_file.h"

#ifndef INSTINCT_WORLD_PLANS
#define INSTINCT_WORLD_PLANS "../shared/plans/robotworld"
#endif

namespace instinct::world {

namespace {

// Unit steps of the eight headings, 0 = north, clockwise (§2.3).
constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDy[8] = {-1, -1, 0, 1, 1, 1, 0, -1};

int mod360(int a) { return ((a % 360) + 360) % 360; }

struct WallMap {
  bool cell[kHeight][kWidth] = {};
  WallMap() {
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        bool w = x == 0 || x == kWidth - 1 || y == 0 || y == kHeight - 1;
        for (int i = 1; i <= 14; ++i) w = w || (y == i && (x == i || x == i + 1));
        w = w || (x == 22 && y >= 10 && y <= 29);
        w = w || (y == 13 && x >= 30 && x <= 59);
        w = w || (x == 81 && y >= 20);
        cell[y][x] = w;
      }
  }
};
const WallMap& walls() {
  static const WallMap m;
  return m;
}

// The core's status with the world's data bits above it (§7).
Status withData(Status s, unsigned data) { return static_cast<Status>(s | (data << 2)); }

// Sleep(v) and MonitorSleep(v) (§7.6, §9.2) on their own counter: a fresh
// call sleeps v - 1 more calls, each poll one, then SUCCESS.
Status sleepStep(int& remaining, int v, bool check) {
  if (!check) {
    remaining = std::max(v - 1, 0);
    return remaining ? IN_PROGRESS : SUCCESS;
  }
  if (remaining == 0) return SUCCESS;
  --remaining;
  return IN_PROGRESS;
}

}  // namespace

bool isWall(int x, int y) {
  if (x < 0 || y < 0 || x >= kWidth || y >= kHeight) return true;
  return walls().cell[y][x];
}

int freeCells() {
  int n = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) n += !isWall(x, y);
  return n;
}

char robotChar(uint32_t i) {
  static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  return kChars[i % 62];
}

std::string defaultPlanDir() { return INSTINCT_WORLD_PLANS; }

bool SharedPlan::find(Id id, Kind& kind, Id& index) const {
  if (image.empty()) return false;
  Core c{Env()};
  std::vector<uint16_t> rt(runtimeBytes / 2 + 1);
  if (!c.attach(image.data(), image.size(), reinterpret_cast<uint8_t*>(rt.data()), rt.size() * 2)) return false;
  return c.find(id, kind, index);
}

bool loadWorldPlan(const std::string& path, SharedPlan& plan, host::Diagnostics& diags) {
  std::string text;
  if (!host::readFile(path, text, diags)) return false;
  // §3.1, line by line; unused lines stay as blank lines so that the
  // loader's diagnostics keep the file's line numbers.
  std::istringstream in(text);
  std::ostringstream used;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string first;
    words >> first;
    std::string upper = first;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (line.empty() || line.find("//") != std::string::npos)
      used << "\n";
    else if (upper == "PLAN")
      used << (line.size() > 5 ? line.substr(5) : std::string()) << "\n";
    else if (upper == "PELEM")
      used << line << "\n";
    else
      used << "\n";
  }
  host::HostPlanner<Id> hp;
  if (!hp.loadText(used.str(), path, false, diags)) return false;
  plan.path = path;
  plan.names = hp.names();
  plan.image.assign(imageBytes(hp.core().counts()), 0);
  if (writeImage(hp.core(), plan.image.data(), plan.image.size()) != plan.image.size()) {
    diags.push_back({path, 0, 0, "the plan could not be written as an image"});
    plan.image.clear();
    return false;
  }
  plan.runtimeBytes = Core::runtimeBytesFor(plan.image.data(), plan.image.size());
  return true;
}

bool loadPlans(const std::string& robotPath, const std::string& monitorPath, Plans& plans,
               host::Diagnostics& diags) {
  if (!loadWorldPlan(robotPath, plans.robot, diags)) return false;
  if (!monitorPath.empty() && monitorPath != "none" && !loadWorldPlan(monitorPath, plans.monitor, diags))
    return false;
  // The Drives named Mate and Explore (§3.2, §10.1 step 3).
  auto drive = [&](const char* name, Id& index, Id& priority) {
    for (const auto& [id, n] : plans.robot.names.elements) {
      Kind k;
      Id i;
      if (n != name || !plans.robot.find(static_cast<Id>(id), k, i) || k != Kind::Drive) continue;
      Core c{Env()};
      std::vector<uint16_t> rt(plans.robot.runtimeBytes / 2 + 1);
      c.attach(plans.robot.image.data(), plans.robot.image.size(), reinterpret_cast<uint8_t*>(rt.data()),
               rt.size() * 2);
      index = i;
      priority = static_cast<Id>(rd<RamMem>(c.view().drive(i)->priority));
      return true;
    }
    return false;
  };
  Id exploreIndex = 0;
  plans.hasMate = drive("Mate", plans.mateDrive, plans.matePriority);
  if (!drive("Explore", exploreIndex, plans.explorePriority)) plans.explorePriority = plans.matePriority;
  return true;
}

uint32_t Robot::averageInterval() const {
  uint64_t sum = 0;
  uint32_t n = 0;
  for (uint32_t v : intervals)
    if (v != kEmptyInterval) {  // quirk: a real 32767 counts as empty
      sum += v;
      ++n;
    }
  return n ? static_cast<uint32_t>(sum / n) : kEmptyInterval;
}

// ---------------------------------------------------------------------------

namespace {

struct Callbacks {
  static int16_t robotSense(void* c, uint16_t id) {
    Robot& r = *static_cast<Robot*>(c);
    return r.world->robotSense(r, id);
  }
  static Status robotAction(void* c, uint16_t id, int16_t v, bool check) {
    Robot& r = *static_cast<Robot*>(c);
    return r.world->robotAction(r, id, v, check);
  }
  static int16_t monitorSense(void* c, uint16_t id) {
    Robot& r = *static_cast<Robot*>(c);
    return r.world->monitorSense(r, id);
  }
  static Status monitorAction(void* c, uint16_t id, int16_t v, bool check) {
    Robot& r = *static_cast<Robot*>(c);
    return r.world->monitorAction(r, id, v, check);
  }
};

}  // namespace

World::World(const Plans& plans, uint32_t n, uint64_t seed, DrawSource* draws)
    : plans_(plans), draws_(draws), rng_(seed), cells_(static_cast<size_t>(kWidth) * kHeight, 0) {
  // One Id-aligned block for every planner's runtime, robot by robot.
  const size_t robotWords = (plans.robot.runtimeBytes + 1) / 2;
  const size_t monitorWords = plans.monitor.present() ? (plans.monitor.runtimeBytes + 1) / 2 : 0;
  runtime_.assign(static_cast<size_t>(n) * (robotWords + monitorWords), 0);
  robots_.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    auto r = std::make_unique<Robot>();
    Robot& robot = *r;
    robot.world = this;
    robot.index = i;
    robot.ch = robotChar(i);
    ++cells_[static_cast<size_t>(robot.y) * kWidth + robot.x];
    uint8_t* rt = reinterpret_cast<uint8_t*>(runtime_.data() + i * (robotWords + monitorWords));
    Env env;
    env.context = &robot;
    env.readSense = Callbacks::robotSense;
    env.executeAction = Callbacks::robotAction;
    robot.planner = std::make_unique<Core>(env);
    robot.planner->attach(plans.robot.image.data(), plans.robot.image.size(), rt, robotWords * 2);
    if (plans.monitor.present()) {
      Env menv;
      menv.context = &robot;
      menv.readSense = Callbacks::monitorSense;
      menv.executeAction = Callbacks::monitorAction;
      robot.monitor = std::make_unique<Core>(menv);
      robot.monitor->attach(plans.monitor.image.data(), plans.monitor.image.size(), rt + robotWords * 2,
                            monitorWords * 2);
    }
    robots_.push_back(std::move(r));
    // §10.1 step 3: the Mate Drive's runtime priority, base + 0..4.
    if (plans.hasMate) {
      Id p;
      if (draws_) {
        p = draws_->initialMatePriority(i);
      } else {
        const uint32_t spread = std::max<int>(1, plans.explorePriority - plans.matePriority);
        p = static_cast<Id>(plans.matePriority + ((draw() * spread) / 32767u) / 2u);
      }
      robot.planner->engine().setRuntimeDrivePriority(plans.mateDrive, p);
    }
    // Step 4: i turns through the action path (they count as actions).
    for (uint32_t k = 0; k < i % 8; ++k) robotAction(robot, 3, 45, false);
    robot.intervalCounter = i;
  }
}

World::~World() = default;

void World::attachRobotMonitor(uint32_t i, const Monitor* m) {
  robots_[i]->planner->attachMonitor(m);
  robots_[i]->planner->setGlobalMonitorFlags(m ? kAllEvents : 0);
}

void World::moveTo(Robot& r, int x, int y) {
  --cells_[static_cast<size_t>(r.y) * kWidth + r.x];
  r.x = x;
  r.y = y;
  ++cells_[static_cast<size_t>(y) * kWidth + x];
}

bool World::motion(Robot& r) {
  if (r.s == 0) return true;
  const int d = r.s > 0 ? 1 : -1;
  const int hi = r.h / 45;
  bool ok = true;
  for (int k = r.s > 0 ? r.s : -r.s; k; --k) {
    const int nx = r.x + d * kDx[hi], ny = r.y + d * kDy[hi];
    ok = !isWall(nx, ny);
    if (ok) moveTo(r, nx, ny);
  }
  return ok;
}

int World::probe(const Robot& r, int heading, int direction) const {
  const int hi = mod360(heading) / 45;
  int x = r.x, y = r.y, n = 0;
  while (n < 4) {
    x += direction * kDx[hi];
    y += direction * kDy[hi];
    if (isWall(x, y)) break;
    ++n;
  }
  return n;
}

int16_t World::robotSense(Robot& r, uint16_t id) {
  switch (id) {
    case 1: return static_cast<int16_t>(probe(r, r.h + 45, 1));   // FrontRight
    case 2: return static_cast<int16_t>(probe(r, r.h - 45, 1));   // FrontLeft
    case 3: return static_cast<int16_t>(probe(r, r.h - 45, -1));  // RearLeft (quirk: behind-right)
    case 4: return static_cast<int16_t>(probe(r, r.h + 45, -1));  // RearRight (quirk: behind-left)
    case 5: return static_cast<int16_t>(probe(r, r.h, 1));        // Front
    case 6: return static_cast<int16_t>(probe(r, r.h, -1));       // Rear
    case 7:
      if (draws_) return static_cast<int16_t>(draws_->randomSense(r.index));
      return static_cast<int16_t>(std::min(100u, 1u + (draw() * 100u) / 32767u));
    case 8: return 50;
    case 9: return occupancy(r.x, r.y) > 1 ? 1 : 0;  // SenseMate
    default: return 0;
  }
}

Status World::turn(Robot& r, int v, bool check, bool randomDirection) {
  if (v % 45 != 0) return ERROR;
  if (!check) r.turnInProgress = false;
  if (!r.turnInProgress) {
    bool plus = true;
    // The direction is drawn only when a new target is chosen (§7.3).
    if (randomDirection) plus = draws_ ? draws_->turnPositive(r.index) : draw() > 16383;
    r.target = mod360(r.h + (plus ? v : -v));
  }
  r.h = mod360(r.h + (v > 0 ? 45 : -45));  // quirk: the sign of v, not the target, turns
  const bool done = r.h == r.target;
  r.turnInProgress = !done;
  return withData(done ? SUCCESS : IN_PROGRESS, 3);
}

Status World::robotAction(Robot& r, uint16_t id, int16_t v, bool check) {
  Status st = FAIL;
  switch (id) {
    case 1:  // SetSpeed
      r.s = v;
      st = withData(SUCCESS, 1);
      break;
    case 2: {  // MoveBy
      if (!check) r.moveInProgress = false;
      if (!r.moveInProgress) r.moveRemaining = v;
      r.s = v > 0 ? 1 : v < 0 ? -1 : 0;
      if (motion(r)) {
        r.moveRemaining -= r.s;
        r.moveInProgress = r.moveRemaining != 0;
        st = withData(r.moveInProgress ? IN_PROGRESS : SUCCESS, 2);
      } else {
        r.moveInProgress = false;
        st = withData(FAIL, 2);
      }
      r.s = 0;
      break;
    }
    case 3: st = turn(r, v, check, false); break;
    case 4:  // Stop
      r.s = 0;
      r.turnInProgress = r.moveInProgress = false;
      st = withData(SUCCESS, 4);
      break;
    case 5:  // Sleep: only a fresh call stops the robot
      if (!check) {
        r.moveInProgress = r.turnInProgress = false;
        r.s = 0;
      }
      st = withData(sleepStep(r.sleepRemaining, v, check), 5);
      break;
    case 6: st = FAIL; break;
    case 7: st = SUCCESS; break;
    case 8: st = withData(occupancy(r.x, r.y) > 1 ? SUCCESS : FAIL, 8); break;  // Mate: the actor alone
    case 9: st = turn(r, v, check, true); break;  // RandomTurn
    default: st = FAIL; break;
  }
  noteAction(r, id, st);
  return st;
}

void World::noteAction(Robot& r, uint16_t id, Status st) {
  // §8: intervals count actions; a successful Mate closes one.
  if (id == 8 && statusOf(st) == SUCCESS) {
    ++r.matings;
    r.intervals[r.ringIndex] = r.intervalCounter;
    r.intervalCounter = 0;
    r.ringIndex = (r.ringIndex + 1) % kRing;
  } else {
    ++r.intervalCounter;
  }
}

int16_t World::monitorSense(Robot& r, uint16_t id) {
  // The core's senses are 16-bit: a mean above 32767 reads 32767, which
  // compares with the plan's 1000 and 1200 as the original's int did.
  if (id == 1) return static_cast<int16_t>(std::min<uint32_t>(r.averageInterval(), 32767));
  return 0;
}

Status World::monitorAction(Robot& r, uint16_t id, int16_t v, bool check) {
  auto& engine = r.planner->engine();
  switch (id) {
    case 1:  // SetMatePriority: halves the base priority only (§9.2)
      r.storedChar = r.ch;
      r.ch = '!';
      if (!plans_.hasMate) return withData(FAIL, 1);
      r.storedPriority = engine.rt_.drives[plans_.mateDrive].priority;
      engine.setDrivePriority(plans_.mateDrive, static_cast<Id>(r.storedPriority / 2));
      return withData(SUCCESS, 1);
    case 2:  // ResetMatePriority
      if (!plans_.hasMate) return withData(FAIL, 2);
      engine.setDrivePriority(plans_.mateDrive, r.storedPriority);
      r.ch = r.storedChar;
      for (uint32_t& s : r.intervals) s = kEmptyInterval;
      return withData(SUCCESS, 2);
    case 3: return withData(sleepStep(r.monitorSleep, v, check), 3);  // MonitorSleep: the robot keeps moving
    default: return FAIL;
  }
}

void World::tick() {
  ++ticks_;
  for (auto& rp : robots_) {
    Robot& r = *rp;
    r.planner->processTimers(1);
    r.planner->runPlan();
    ++planCycles_;
    if (r.monitor) {
      r.monitor->processTimers(1);
      r.monitor->runPlan();
      ++planCycles_;
    }
  }
  uint64_t moving = 0, marked = 0;
  for (auto& rp : robots_) {
    Robot& r = *rp;
    motion(r);
    moving += r.s != 0;
    marked += r.ch == '!';
  }
  robotTicks_ += robots_.size();
  movingTicks_ += moving;
  monitorTicks_ += marked;
}

Figures World::figures() const {
  Figures f;
  f.ticks = ticks_;
  f.robots = robots_.size();
  for (const auto& r : robots_) f.matings += r->matings;
  if (robotTicks_) {
    f.movingPer1000 = 1000.0 * static_cast<double>(movingTicks_) / static_cast<double>(robotTicks_);
    f.monitorIntervened = 1000.0 * static_cast<double>(monitorTicks_) / static_cast<double>(robotTicks_);
  }
  // Shown as 0 when there is no mating (§11.2).
  if (f.matings)
    f.ticksPerMating = static_cast<double>(ticks_) * static_cast<double>(f.robots) / static_cast<double>(f.matings);
  return f;
}

}  // namespace instinct::world
