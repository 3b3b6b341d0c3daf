// The Robot World (WORLD.md) on the core: the grid, senses and actions with
// their quirks, setup, determinism, the statistics, the replay of the
// original's logs (all 12,130 events) and the log writer read back.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "instinct/world/experiment.h"
#include "instinct/world/replay.h"
#include "instinct/world/snapshot.h"
#include "instinct/world/trace_log.h"
#include "instinct/world/world.h"

namespace fs = std::filesystem;
using namespace instinct;
using namespace instinct::world;

namespace {

const std::string kDir = std::string(INSTINCT_SHARED_PLANS) + "/robotworld";

// Both plans, or the robot plan alone, loaded once for the whole suite.
const Plans* plans(bool monitor) {
  static std::unique_ptr<Plans> both, alone;
  std::unique_ptr<Plans>& p = monitor ? both : alone;
  if (!p && fs::exists(kDir + "/DiaPlan3.inst")) {
    p = std::make_unique<Plans>();
    host::Diagnostics d;
    if (!loadPlans(kDir + "/DiaPlan3.inst", monitor ? kDir + "/DiaMonitorPlan3.inst" : "none", *p, d)) p.reset();
  }
  return p.get();
}

#define NEED_PLANS(monitor)                                                                               \
  const Plans* P = plans(monitor);                                                                        \
  if (!P) GTEST_SKIP() << "the Robot World plans (" << kDir << ") are absent; skipping this test"

}  // namespace

TEST(WorldGrid, WallsAsListed) {
  EXPECT_EQ(freeCells(), 3247);
  EXPECT_TRUE(isWall(0, 5) && isWall(89, 5) && isWall(5, 0) && isWall(5, 39));
  EXPECT_TRUE(isWall(1, 1) && isWall(2, 1) && isWall(14, 14) && isWall(15, 14));
  EXPECT_FALSE(isWall(3, 1));
  EXPECT_TRUE(isWall(22, 10) && isWall(22, 29));
  EXPECT_FALSE(isWall(22, 9) || isWall(22, 30));
  EXPECT_TRUE(isWall(30, 13) && isWall(59, 13));
  EXPECT_FALSE(isWall(60, 13));
  EXPECT_TRUE(isWall(81, 20) && isWall(81, 38));
  EXPECT_FALSE(isWall(81, 19));
  EXPECT_FALSE(isWall(45, 20));
}

TEST(WorldPlans, LoadLikeTheOriginal) {
  NEED_PLANS(true);
  EXPECT_TRUE(P->hasMate);
  EXPECT_EQ(P->matePriority, 230);
  EXPECT_EQ(P->explorePriority, 240);
  EXPECT_TRUE(P->monitor.present());
  // The monitor plan's stray "HighByte = New Priority" lines are ignored, its priority 600 kept.
  Kind k;
  Id i;
  ASSERT_TRUE(P->monitor.find(1, k, i));
  EXPECT_EQ(k, Kind::Drive);
}

TEST(WorldPlans, LineWithCommentIsSkippedWhole) {
  // §3.1: a command followed by a // comment is dropped, so this plan has
  // no drive and does not load.
  const fs::path f = fs::temp_directory_path() / "world_comment_plan.inst";
  std::ofstream(f) << "PLAN R I 0 0 0 0 1 1\nPLAN A A 2 1 1\nPLAN A D 1 2 10 1 1 4 0 0 0 0 0 0 // the drive\n";
  SharedPlan p;
  host::Diagnostics d;
  EXPECT_FALSE(loadWorldPlan(f.string(), p, d));
  fs::remove(f);
}

TEST(WorldSetup, BatchOfRobots) {
  NEED_PLANS(true);
  World w(*P, 10, 7);
  for (uint32_t i = 0; i < 10; ++i) {
    const Robot& r = w.robot(i);
    EXPECT_EQ(r.x, 45);
    EXPECT_EQ(r.y, 20);
    EXPECT_EQ(r.h, static_cast<int>(45 * i % 360));
    EXPECT_EQ(r.intervalCounter, i);  // the setup turns count as actions
    EXPECT_EQ(r.ch, robotChar(i));
    const auto& d = r.planner->runtime().drives[P->mateDrive];
    EXPECT_EQ(d.priority, 230);
    EXPECT_GE(d.runtimePriority, 230);
    EXPECT_LE(d.runtimePriority, 235);
  }
  EXPECT_EQ(w.occupancy(45, 20), 10u);
  EXPECT_EQ(robotChar(26), 'A');
  EXPECT_EQ(robotChar(61), '9');
  EXPECT_EQ(robotChar(62), 'a');
}

TEST(WorldActions, QuirksKept) {
  NEED_PLANS(false);
  World w(*P, 2, 1);
  Robot& r = w.robot(0);
  // Turn(45) completes in one call; Turn(0) spins -45 a call for 8 calls.
  EXPECT_EQ(statusOf(w.robotAction(r, 3, 45, false)), SUCCESS);
  EXPECT_EQ(r.h, 45);
  int calls = 1;
  for (bool check = false; statusOf(w.robotAction(r, 3, 0, check)) == IN_PROGRESS; check = true) ++calls;
  EXPECT_EQ(calls, 8);
  EXPECT_EQ(r.h, 45);
  EXPECT_EQ(statusOf(w.robotAction(r, 3, 30, false)), ERROR);
  // RandomTurn(90) always turns clockwise: 2 calls to +90 or 6 to -90.
  for (int trial = 0; trial < 20; ++trial) {
    const int from = r.h;
    int n = 1;
    for (bool check = false; statusOf(w.robotAction(r, 9, 90, check)) == IN_PROGRESS; check = true) ++n;
    EXPECT_TRUE((n == 2 && r.h == (from + 90) % 360) || (n == 6 && r.h == (from + 270) % 360)) << n;
  }
  // Sleep(200) is IN_PROGRESS on 200 calls and SUCCESS on the next; only the first stops the robot.
  r.s = 1;
  EXPECT_EQ(statusOf(w.robotAction(r, 5, 200, false)), IN_PROGRESS);
  EXPECT_EQ(r.s, 0);
  r.s = 1;
  int sleeping = 1;
  while (statusOf(w.robotAction(r, 5, 200, true)) == IN_PROGRESS) ++sleeping;
  EXPECT_EQ(sleeping, 200);
  EXPECT_EQ(r.s, 1);
  // Driving into a wall keeps the speed; motion fails and the robot stays.
  r.x = 1;
  r.y = 20;
  r.h = 270;
  r.s = 1;
  EXPECT_FALSE(w.motion(r));
  EXPECT_EQ(r.x, 1);
  EXPECT_EQ(r.s, 1);
  // MoveBy always stops the robot.
  r.h = 90;
  EXPECT_EQ(statusOf(w.robotAction(r, 2, -1, false)), FAIL);
  EXPECT_EQ(r.s, 0);
  EXPECT_EQ(statusOf(w.robotAction(r, 2, 1, false)), SUCCESS);
  EXPECT_EQ(r.x, 2);
  // Unknown actions fail and still count as actions.
  const uint32_t before = r.intervalCounter;
  EXPECT_EQ(statusOf(w.robotAction(r, 42, 0, false)), FAIL);
  EXPECT_EQ(r.intervalCounter, before + 1);
}

TEST(WorldSenses, ProbesAndMates) {
  NEED_PLANS(false);
  World w(*P, 2, 1);
  Robot& r = w.robot(0);
  Robot& other = w.robot(1);
  EXPECT_EQ(w.robotSense(r, 9), 1);  // both on (45, 20)
  EXPECT_EQ(statusOf(w.robotAction(r, 8, 0, false)), SUCCESS);
  EXPECT_EQ(r.matings, 1u);
  EXPECT_EQ(r.intervals[0], 0u);  // robot 0 made no action before it (no setup turns)
  EXPECT_EQ(r.intervalCounter, 0u);
  EXPECT_EQ(other.matings, 0u);   // the partner is not told
  other.s = 1;
  w.motion(other);  // other heads 45: to (46, 19)
  EXPECT_EQ(w.robotSense(r, 9), 0);
  EXPECT_EQ(statusOf(w.robotAction(r, 8, 0, false)), FAIL);
  // Next to the west border, heading north-west (315) and west (270).
  r.x = 2;
  r.y = 20;
  r.h = 270;
  EXPECT_EQ(w.robotSense(r, 5), 1);  // Front: one free cell, then the border
  EXPECT_EQ(w.robotSense(r, 6), 4);  // Rear
  r.h = 0;
  EXPECT_EQ(w.robotSense(r, 2), 1);  // FrontLeft: (1, 19) free, (0, 18) the border
  EXPECT_EQ(w.robotSense(r, 4), 1);  // RearRight points behind-left: (1, 21)
  EXPECT_EQ(w.robotSense(r, 3), 4);  // RearLeft points behind-right: (3, 21) ...
  EXPECT_EQ(w.robotSense(r, 8), 50);
  for (int k = 0; k < 200; ++k) {
    const int v = w.robotSense(r, 7);
    EXPECT_GE(v, 1);
    EXPECT_LE(v, 100);
  }
}

TEST(WorldRing, AverageAndClear) {
  Robot r;
  EXPECT_EQ(r.averageInterval(), kEmptyInterval);
  r.intervals[0] = 100;
  r.intervals[2] = 301;
  EXPECT_EQ(r.averageInterval(), 200u);
  r.intervals[1] = kEmptyInterval;  // quirk: a real 32767 counts as empty
  EXPECT_EQ(r.averageInterval(), 200u);
}

TEST(WorldRun, SameSeedSameRun) {
  NEED_PLANS(true);
  World a(*P, 30, 11), b(*P, 30, 11), c(*P, 30, 12);
  a.run(1500);
  b.run(1500);
  c.run(1500);
  const Figures fa = a.figures(), fb = b.figures(), fc = c.figures();
  EXPECT_EQ(fa.matings, fb.matings);
  EXPECT_EQ(fa.movingPer1000, fb.movingPer1000);
  EXPECT_EQ(fa.monitorIntervened, fb.monitorIntervened);
  for (uint32_t i = 0; i < 30; ++i) EXPECT_EQ(a.robot(i).x * 100 + a.robot(i).y, b.robot(i).x * 100 + b.robot(i).y);
  EXPECT_TRUE(fa.matings != fc.matings || fa.movingPer1000 != fc.movingPer1000);
  EXPECT_EQ(a.planCycles(), 2u * 30 * 1500);
}

TEST(WorldRun, LoneRobotMovesMostTicks) {
  NEED_PLANS(true);
  // §15.3: about 94.5 %; the monitor cannot act with one robot.
  World w(*P, 1, 3);
  w.run(20000);
  const Figures f = w.figures();
  EXPECT_GT(f.movingPer1000, 930);
  EXPECT_LT(f.movingPer1000, 960);
  EXPECT_EQ(f.matings, 0u);
  EXPECT_EQ(f.ticksPerMating, 0);
  EXPECT_EQ(f.monitorIntervened, 0);
}

TEST(WorldRun, MonitorSlowsMating) {
  NEED_PLANS(true);
  const Plans* alone = plans(false);
  ASSERT_NE(alone, nullptr);
  World with(*P, 50, 5), without(*alone, 50, 5);
  with.run(4000);
  without.run(4000);
  const Figures fw = with.figures(), fo = without.figures();
  // §12, §16.2: the monitor roughly doubles ticks per mating and keeps robots moving.
  EXPECT_GT(fw.ticksPerMating, 1.5 * fo.ticksPerMating);
  EXPECT_GT(fw.movingPer1000, fo.movingPer1000 + 150);
  EXPECT_GT(fw.monitorIntervened, 200);
  EXPECT_EQ(fo.monitorIntervened, 0);
  // A halved base priority is restored by ResetMatePriority: only 115 or 230.
  for (uint32_t i = 0; i < with.size(); ++i) {
    const auto p = with.robot(i).planner->runtime().drives[P->mateDrive].priority;
    EXPECT_TRUE(p == 230 || p == 115) << p;
    EXPECT_EQ(p == 115, with.robot(i).ch == '!');
  }
}

// The original's logs as runs; empty when the corpus is absent.
std::vector<LoggedRun> originalRuns() {
  const std::vector<std::string> files = defaultLogFiles();
  std::vector<LoggedRun> runs;
  std::string error;
  if (files.size() == 6) {
    EXPECT_TRUE(readLoggedRuns(files, runs, error)) << error;
  }
  return runs;
}

TEST(WorldReplay, OriginalLogsEveryEvent) {
  NEED_PLANS(true);
  const std::vector<LoggedRun> runs = originalRuns();
  if (runs.empty()) GTEST_SKIP() << "the original's logs are absent; skipping this test";
  ASSERT_EQ(runs.size(), 4u);
  const uint64_t ticks[4] = {57, 59, 18, 25};
  const size_t robots[4] = {6, 6, 1, 6};
  size_t events = 0, reproduced = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    const ReplayResult r = replayRun(*P, runs[i]);
    EXPECT_TRUE(r.ok()) << r.difference;
    EXPECT_EQ(r.robots, robots[i]);
    EXPECT_EQ(r.ticks, ticks[i]);
    events += r.events;
    reproduced += r.reproduced;
  }
  EXPECT_EQ(events, 12130u);
  EXPECT_EQ(reproduced, 12130u);
}

TEST(WorldReplay, ADifferentWorldIsCaught) {
  NEED_PLANS(true);
  const std::vector<LoggedRun> runs = originalRuns();
  if (runs.size() != 4) GTEST_SKIP() << "the original's logs are absent; skipping this test";
  // One logged event changed: the replay must stop there.
  LoggedRun run = runs[2];
  run.robots[0][100] += "7";
  const ReplayResult r = replayRun(*P, run);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.reproduced, 100u);
  EXPECT_NE(r.difference.find("event 101"), std::string::npos) << r.difference;
}

TEST(WorldLog, WrittenLogsReplay) {
  NEED_PLANS(true);
  // A seeded world's own logs, read back as the original's are, replay
  // event for event (Random values from the log, directions by search).
  const fs::path dir = fs::temp_directory_path() / "instinct_world_log_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    World w(*P, 3, 21);
    std::vector<std::unique_ptr<std::ofstream>> out;
    std::vector<std::unique_ptr<LogTracer>> tracers;
    for (uint32_t i = 0; i < 3; ++i) {
      out.push_back(std::make_unique<std::ofstream>(dir / logFileName(i)));
      std::ofstream* o = out.back().get();
      tracers.push_back(std::make_unique<LogTracer>(*w.robot(i).planner, P->robot.names,
                                                    [o, &w](const std::string& l) { *o << logTime(w.ticks()) << " " << l << "\n"; }));
      w.attachRobotMonitor(i, tracers.back()->monitor());
    }
    w.run(40);
  }
  EXPECT_EQ(logFileName(0), "RobLog-aa.txt");
  EXPECT_EQ(logFileName(27), "RobLog-bb.txt");
  std::vector<std::string> files;
  for (uint32_t i = 0; i < 3; ++i) files.push_back((dir / logFileName(i)).string());
  std::vector<LoggedRun> runs;
  std::string error;
  ASSERT_TRUE(readLoggedRuns(files, runs, error)) << error;
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_GT(runs[0].events(), 1000u);
  const ReplayResult r = replayRun(*P, runs[0]);
  EXPECT_TRUE(r.ok()) << r.difference;
  EXPECT_EQ(r.ticks, 40u);
  fs::remove_all(dir);
}

TEST(WorldSnapshot, DrawsEveryRobot) {
  NEED_PLANS(true);
  World w(*P, 40, 2);
  w.run(300);
  const std::string svg = snapshotSvg(w, 2);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("40 robots after 300 ticks"), std::string::npos);
  // The legend's counts add up to the robots.
  int counted = 0;
  for (Activity a : {Activity::Mating, Activity::Avoiding, Activity::Exploring, Activity::Idle})
    for (uint32_t i = 0; i < w.size(); ++i) counted += activityOf(w, w.robot(i)) == a;
  EXPECT_EQ(counted, 40);
}

TEST(WorldExperiment, TolerancesAndRecordedTable) {
  ExperimentRow row;
  row.recorded.robots = 100;
  row.recorded.monitor = true;
  row.recorded.moving = 740;
  row.recorded.ticksPerMating = 965;
  row.recorded.intervened = 520;
  Figures f;
  f.movingPer1000 = 770;  // +4.1 %
  f.ticksPerMating = 1050;  // +8.8 %
  f.monitorIntervened = 590;  // +13.5 %
  row.ours = {f};
  EXPECT_TRUE(checkRow(row).inside);
  row.ours[0].movingPer1000 = 780;  // +5.4 %
  EXPECT_FALSE(checkRow(row).inside);
  EXPECT_EQ(experimentTicks(1000, 1), 10000u);
  EXPECT_EQ(experimentTicks(2, 0.1), 20000u);
  const std::string csv = kDir + "/recorded.csv";
  if (!fs::exists(csv)) GTEST_SKIP() << "recorded.csv is absent";
  std::vector<RecordedRow> rows;
  std::string error;
  ASSERT_TRUE(readRecorded(csv, rows, error)) << error;
  ASSERT_EQ(rows.size(), 22u);
  EXPECT_EQ(rows[0].robots, 1u);
  EXPECT_LT(rows[0].ticksPerMating, 0);  // N/A
  EXPECT_EQ(rows[21].robots, 1000u);
  EXPECT_TRUE(rows[21].monitor);
  EXPECT_EQ(rows[21].intervened, 570);
}

TEST(WorldCli, JsonFigures) {
  if (!plans(true)) GTEST_SKIP() << "the Robot World plans are absent";
  const std::string cmd = std::string(INSTINCT_EXE) + " world --robots 20 --ticks 500 --seed 4 --format json";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  EXPECT_EQ(pclose(p), 0);
  for (const char* key : {"\"robots\": 20", "\"ticks\": 500", "\"seed\": 4", "\"moving_per_1000\"", "\"ticks_per_mating\"",
                          "\"monitor_intervened\""})
    EXPECT_NE(out.find(key), std::string::npos) << key << " in " << out;
}

TEST(WorldCli, ExperimentWritesTheReport) {
  if (!plans(true) || !fs::exists(kDir + "/recorded.csv")) GTEST_SKIP() << "the Robot World plans are absent";
  const fs::path out = fs::temp_directory_path() / "instinct_world_experiment_test";
  fs::remove_all(out);
  // Two rows' robot counts, one seed, short horizons: the whole path, quickly.
  const std::string cmd = std::string(INSTINCT_EXE) + " world experiment --robots 10,1000 --seeds 1 --scale 0.05 --no-progress --out " +
                          out.string() + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out / "robotworld.md");
  std::stringstream md;
  md << in.rdbuf();
  const std::string text = md.str();
  EXPECT_NE(text.find("## No Monitor Plan"), std::string::npos);
  EXPECT_NE(text.find("## With Monitor Plan"), std::string::npos);
  EXPECT_NE(text.find("| 10 | 5,000 | 680 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| 1000 | 500 | 720 |"), std::string::npos) << text;
  EXPECT_EQ(text.find("| 5 |"), std::string::npos);  // rows not asked for are left out
  for (const char* f : {"robotworld-moving.svg", "robotworld-ticks-per-mating.svg", "robotworld-snapshot.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  fs::remove_all(out);
}
