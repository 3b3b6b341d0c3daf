#include "instinct/world/replay.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <sstream>

namespace instinct::world {

namespace {

// The last field of a logged sense line: the value read.
int lastValue(const std::string& event) { return std::atoi(event.substr(event.rfind(' ') + 1).c_str()); }

bool isSense(const std::string& event, int senseId) {
  return event.rfind("R " + std::to_string(senseId) + " ", 0) == 0;
}

class Replay : public DrawSource {
 public:
  struct Robot {
    std::vector<int> randoms;   // the logged Random values, in order
    std::vector<bool> turns;    // RandomTurn directions: settled, then being tried
    std::vector<Id> priorities; // initial Mate priorities still to try, the current first
    // Per world run:
    size_t nextRandom = 0, nextTurn = 0;
    std::vector<size_t> turnAt;  // the event count when each direction was drawn
    std::vector<std::string> traced;
    size_t firstDifference = SIZE_MAX;
    uint64_t differenceTick = 0;
  };

  Replay(const Plans& plans, const LoggedRun& run) : plans_(plans), run_(run), robots_(run.robots.size()) {
    for (size_t k = 0; k < robots_.size(); ++k) {
      bool readsMate = false;
      for (const std::string& e : run.robots[k]) {
        if (isSense(e, 7)) robots_[k].randoms.push_back(lastValue(e));
        readsMate = readsMate || isSense(e, 9);
      }
      // 234 reaches Explore's 240 on tick 51, the last of these runs' ticks
      // at which a Mate read can first be logged; 230 never within them.
      // The others follow if the search needs them.
      const Id first = readsMate ? 234 : 230;
      robots_[k].priorities.push_back(first);
      for (Id p = 230; p <= 234; ++p)
        if (p != first) robots_[k].priorities.push_back(p);
    }
  }

  int randomSense(uint32_t k) override {
    Robot& r = robots_[k];
    return r.nextRandom < r.randoms.size() ? r.randoms[r.nextRandom++] : 50;
  }
  bool turnPositive(uint32_t k) override {
    Robot& r = robots_[k];
    r.turnAt.push_back(r.traced.size());
    if (r.nextTurn == r.turns.size()) r.turns.push_back(true);  // a new draw: + first
    return r.turns[r.nextTurn++];
  }
  Id initialMatePriority(uint32_t k) override { return robots_[k].priorities.front(); }

  // One world run with the current choices; true when every event matched.
  bool runOnce(ReplayResult& result) {
    for (Robot& r : robots_) {
      r.nextRandom = r.nextTurn = 0;
      r.turnAt.clear();
      r.traced.clear();
      r.firstDifference = SIZE_MAX;
    }
    World w(plans_, static_cast<uint32_t>(robots_.size()), 0, this);
    std::vector<std::unique_ptr<LogTracer>> tracers;
    for (uint32_t k = 0; k < robots_.size(); ++k) {
      tracers.push_back(std::make_unique<LogTracer>(*w.robot(k).planner, plans_.robot.names, [this, k, &w](const std::string& line) {
        Robot& r = robots_[k];
        const std::vector<std::string>& want = run_.robots[k];
        const size_t n = r.traced.size();
        if (r.firstDifference == SIZE_MAX && (n >= want.size() || want[n] != line)) {
          r.firstDifference = n;
          r.differenceTick = w.ticks();
        }
        r.traced.push_back(line);
      }));
      w.attachRobotMonitor(k, tracers.back()->monitor());
    }
    // Until every robot has traced its log (a generous bound on ticks).
    size_t longest = 0;
    for (const auto& e : run_.robots) longest = std::max(longest, e.size());
    for (size_t t = 0; t < longest; ++t) {
      bool done = true;
      for (size_t k = 0; k < robots_.size(); ++k) done = done && robots_[k].traced.size() >= run_.robots[k].size();
      if (done) break;
      w.tick();
    }
    result.ticks = w.ticks();
    bool all = true;
    for (size_t k = 0; k < robots_.size(); ++k) {
      Robot& r = robots_[k];
      if (r.firstDifference == SIZE_MAX && r.traced.size() < run_.robots[k].size()) {
        r.firstDifference = r.traced.size();
        r.differenceTick = w.ticks();
      }
      all = all && r.firstDifference == SIZE_MAX;
    }
    return all;
  }

  // Changes the choices after a failed run: the robot that went wrong
  // first tries the other direction of its last draw that came before the
  // difference and has not been tried both ways, forgetting its later
  // draws; with none left, its next initial priority. False when nothing
  // is left to try.
  bool nextChoice() {
    size_t worst = SIZE_MAX;
    for (size_t k = 0; k < robots_.size(); ++k)
      if (robots_[k].firstDifference != SIZE_MAX &&
          (worst == SIZE_MAX || robots_[k].differenceTick < robots_[worst].differenceTick))
        worst = k;
    if (worst == SIZE_MAX) return false;
    Robot& r = robots_[worst];
    size_t before = 0;
    while (before < r.turnAt.size() && r.turnAt[before] <= r.firstDifference) ++before;
    before = std::min(before, r.turns.size());
    for (size_t j = before; j-- > 0;)
      if (r.turns[j]) {
        r.turns[j] = false;
        r.turns.resize(j + 1);
        return true;
      }
    if (r.priorities.size() <= 1) return false;
    r.priorities.erase(r.priorities.begin());
    r.turns.clear();
    return true;
  }

  void describe(ReplayResult& result) const {
    result.reproduced = 0;
    result.turnDraws = 0;
    for (size_t k = 0; k < robots_.size(); ++k) {
      const Robot& r = robots_[k];
      const size_t good = std::min(r.firstDifference, run_.robots[k].size());
      result.reproduced += good;
      result.turnDraws += r.turns.size();
      if (good < run_.robots[k].size() && result.difference.empty()) {
        std::ostringstream o;
        o << run_.files[k] << ": robot " << k << ", event " << good + 1 << " (tick " << r.differenceTick
          << "): logged '" << run_.robots[k][good] << "', the world traced '"
          << (good < r.traced.size() ? r.traced[good] : std::string("nothing")) << "'";
        result.difference = o.str();
      }
    }
  }

 private:
  const Plans& plans_;
  const LoggedRun& run_;
  std::vector<Robot> robots_;
};

}  // namespace

ReplayResult replayRun(const Plans& plans, const LoggedRun& run) {
  ReplayResult result;
  result.robots = run.robots.size();
  result.events = run.events();
  Replay replay(plans, run);
  // Each failed run settles or rules out one choice; the bound only stops
  // a search that cannot succeed.
  constexpr size_t kMaxTries = 20000;
  bool ok = false;
  while (!ok && result.tries < kMaxTries) {
    ++result.tries;
    ok = replay.runOnce(result);
    if (!ok && !replay.nextChoice()) break;
  }
  replay.describe(result);
  return result;
}

std::vector<std::string> defaultLogFiles() {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  const fs::path dir = fs::path(defaultPlanDir()) / "logs";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".txt") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace instinct::world
