// The robot link under simavr: the robot firmware (../avr/robot.cpp) in
// SimRobot, driven through the host's LinkClient as `instinct link --sim`
// drives it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include <unistd.h>

#include "instinct/commands.h"
#include "instinct/host/check.h"
#include "instinct/host/link.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "link_sim.h"

using namespace instinct;
namespace fs = std::filesystem;

namespace {

const std::string kMcu = "atmega2560";

struct Robot {
  std::unique_ptr<avrbench::SimRobot> sim;
  std::unique_ptr<host::LinkClient> link;
  std::vector<host::LinkCycle> cycles;
};

// A fresh robot, answering; its cycles are collected.
void boot(Robot& r, int ids = 8, const std::string& mcu = kMcu) {
  std::string error;
  r.sim = avrbench::SimRobot::start(mcu, avrbench::robotElf(INSTINCT_FIRMWARE_DIR, mcu, ids), error);
  ASSERT_TRUE(r.sim) << error;
  r.link = std::make_unique<host::LinkClient>(*r.sim);
  r.link->onCycle = [&r](const host::LinkCycle& c) { r.cycles.push_back(c); };
  const host::LinkReply hello = r.link->command("!hello");
  ASSERT_TRUE(hello.ok) << hello.text;
  ASSERT_NE(hello.text.find("ids " + std::to_string(ids)), std::string::npos) << hello.text;
}

void ok(Robot& r, const std::string& line) {
  const host::LinkReply rep = r.link->command(line);
  ASSERT_TRUE(rep.ok) << line << ": " << rep.text;
}

// The lines of `instinct run --events` the link carries (cycle, event, result).
template <class Id>
std::vector<std::string> hostTrace(const std::string& text, const std::string& file, bool lenient,
                                   const host::Scenario& sc) {
  host::HostPlanner<Id> hp;
  host::Diagnostics d;
  EXPECT_TRUE(hp.loadText(text, file, lenient, d));
  host::CoreTraceTarget<host::HostPlanner<Id>> target(hp);
  host::TraceOptions o;
  o.events = true;
  std::vector<std::string> out;
  host::runScenario(target, sc, o, [&](const std::string& l) {
    if (l.compare(0, 6, "sense ") != 0 && l.compare(0, 7, "action ") != 0) out.push_back(l);
  });
  return out;
}

std::vector<std::string> linkTrace(const std::vector<host::LinkCycle>& cycles) {
  std::vector<std::string> out;
  for (const host::LinkCycle& c : cycles)
    for (const std::string& l : host::traceLines(c, cycles.front().cycle)) out.push_back(l);
  return out;
}

// How a plan file loads on the host: with which ID width, strictly or not.
struct PlanLoad {
  bool loads = false, lenient = false;
  int ids = 8;
  host::PlanDesc desc;
};
PlanLoad howItLoads(const std::string& text, const std::string& file) {
  PlanLoad p;
  for (bool lenient : {false, true}) {
    host::Diagnostics d;
    host::HostPlanner<uint8_t> p8;
    if (p8.loadText(text, file, lenient, d)) return {true, lenient, 8, p8.desc()};
    host::HostPlanner<uint16_t> p16;
    if (p16.loadText(text, file, lenient, d)) return {true, lenient, 16, p16.desc()};
  }
  return p;
}

std::vector<std::string> planFiles() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") out.push_back(e.path().string());
  if (!fs::exists(INSTINCT_SHARED_PLANS)) return out;
  for (const auto& e : fs::recursive_directory_iterator(INSTINCT_SHARED_PLANS))
    if (e.path().extension() == ".inst" || e.path().extension() == ".dia") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// Every bundled and corpus plan: uploaded, read back identical, 1,000 cycles
// of a random world of its own, and the events over the link exactly those
// of `instinct run --events`, none dropped.
TEST(RobotLink, EveryPlanUploadsReadsBackAndRunsAsOnTheHost) {
  if (!fs::exists(INSTINCT_SHARED_PLANS))
    std::printf("NOTE: %s is absent: only the bundled plans (plans/) are run over the link\n", INSTINCT_SHARED_PLANS);
  size_t ran = 0;
  for (const std::string& file : planFiles()) {
    SCOPED_TRACE(file);
    std::string text;
    host::Diagnostics d;
    ASSERT_TRUE(host::readPlanFile(file, text, d));
    const PlanLoad how = howItLoads(text, file);
    if (!how.loads) {
      std::printf("skipped %s: not a plan (no drive loads from it; a names file?)\n", file.c_str());
      continue;
    }
    host::Scenario sc;
    ASSERT_TRUE(host::parseScenario(host::randomWorld(how.desc, 7, 1000), "random", how.ids, sc, d));
    Robot r;
    ASSERT_NO_FATAL_FAILURE(boot(r, how.ids));
    std::string error;
    ASSERT_TRUE(host::sendWorld(*r.link, {&sc}, error)) << error;
    const host::UploadResult u = host::upload(*r.link, text, file, how.ids, how.lenient);
    ASSERT_TRUE(u.ok) << u.error;
    EXPECT_EQ(u.elements, how.desc.elements.size());
    ok(r, "!rate 100");
    ok(r, "!mon 63");
    ASSERT_TRUE(host::playScenario(*r.link, sc, error)) << error;
    ASSERT_EQ(r.cycles.size(), 1000u);
    const std::vector<std::string> want = how.ids == 8 ? hostTrace<uint8_t>(text, file, how.lenient, sc)
                                                       : hostTrace<uint16_t>(text, file, how.lenient, sc);
    const std::vector<std::string> got = linkTrace(r.cycles);
    const auto diff = std::mismatch(want.begin(), want.end(), got.begin(), got.end());
    EXPECT_TRUE(diff.first == want.end() && diff.second == got.end())
        << "first difference at line " << (diff.first - want.begin()) << ": host '"
        << (diff.first == want.end() ? "(end)" : *diff.first) << "', link '"
        << (diff.second == got.end() ? "(end)" : *diff.second) << "'";
    const host::LinkCounters& n = r.link->counters();
    EXPECT_EQ(n.droppedEvents, 0u);
    EXPECT_EQ(n.lostFrames, 0u);
    EXPECT_EQ(n.badFrames, 0u);
    std::printf("%s: %zu lines, %zu elements identical, 1000 cycles, %llu events, identical to the host%s\n",
                file.c_str(), u.lines, u.elements, static_cast<unsigned long long>(n.events),
                how.lenient ? " (lenient: " : "");
    if (how.lenient) std::printf("%zu lines skipped as the 2016 robot did)\n", u.skipped.size());
    ++ran;
  }
  EXPECT_GE(ran, 8u);
}

namespace {

// Two plans with nothing in common: every event of a cycle tells which ran.
const char* kPlanA =
    "R I 0 0 0 0 1 1\n"
    "A D 1 2 5 0 1 4 0 0 0 0 0 0\n"
    "A A 2 7 0\n";
const char* kPlanB =
    "R I 0 0 1 2 1 2\n"
    "A D 101 102 5 0 2 4 0 0 0 0 0 0\n"
    "A C 102 0\n"
    "A E 103 102 105 1 0 2 4 0 0 0\n"
    "A E 104 102 106 2 0 2 4 0 0 0\n"
    "A A 105 8 0\n"
    "A A 106 9 0\n";
// 'A', 'B', or '?' for a cycle with events of both (or none).
char planOf(const host::LinkCycle& c) {
  bool a = false, b = false;
  for (const host::LinkEvent& e : c.events) {
    const bool inB = e.event == Event::Sense ? e.id == 2 : e.id > 100;
    (inB ? b : a) = true;
  }
  return a && !b ? 'A' : b && !a ? 'B' : '?';
}

// A fresh robot running plan A at `rate`, every event on.
void runningA(Robot& r, int rate) {
  ASSERT_NO_FATAL_FAILURE(boot(r));
  ASSERT_TRUE(host::upload(*r.link, kPlanA, "a.inst", 8).ok);
  ok(r, "!rate " + std::to_string(rate));
  ok(r, "!mon 63");
  ok(r, "!run");
}

}  // namespace

TEST(RobotLink, APlanReplacedWhileRunningSwitchesBetweenCyclesNeverWithin) {
  Robot r;
  ASSERT_NO_FATAL_FAILURE(runningA(r, 500));
  r.link->pump(0.05);
  const size_t before = r.cycles.size();
  const host::UploadResult u = host::upload(*r.link, kPlanB, "b.inst", 8);
  ASSERT_TRUE(u.ok) << u.error;
  r.link->pump(0.05);
  ok(r, "!stop");
  r.link->pump(0.01);
  ASSERT_GT(before, 5u);
  size_t aDuringUpload = 0, b = 0;
  for (size_t i = 0; i < r.cycles.size(); ++i) {
    const host::LinkCycle& c = r.cycles[i];
    ASSERT_FALSE(c.dropped) << "cycle " << c.cycle;
    const char p = planOf(c);
    ASSERT_NE(p, '?') << "cycle " << c.cycle << " ran parts of both plans";
    EXPECT_EQ(p, c.cycle < u.fromCycle ? 'A' : 'B') << "cycle " << c.cycle << ", B from " << u.fromCycle;
    if (p == 'A' && i >= before) ++aDuringUpload;
    b += p == 'B';
    if (i) {
      EXPECT_EQ(c.cycle, r.cycles[i - 1].cycle + 1);
    }
  }
  // The old plan kept running while the new one came in, line by line.
  EXPECT_GT(aDuringUpload, 20u);
  EXPECT_GT(b, 10u);
  std::printf("plan A ran %zu cycles while plan B was uploaded and read back; B from cycle %llu on\n", aDuringUpload,
              static_cast<unsigned long long>(u.fromCycle));
}

TEST(RobotLink, ARefusedUploadLeavesTheOldPlanRunning) {
  Robot r;
  ASSERT_NO_FATAL_FAILURE(runningA(r, 200));
  // Not well formed (a drive whose child is not there): the host will not send it...
  const std::string notWellFormed = "R I 0 0 0 0 1 1\nA D 50 99 5 0 1 4 0 0 0 0 0 0\nA A 51 1 0\n";
  const host::UploadResult bad = host::upload(*r.link, notWellFormed, "bad.inst", 8);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("child 99 is not an element of the plan"), std::string::npos) << bad.error;
  // ... and sent line by line all the same, the robot refuses it at !commit.
  ok(r, "!upload");
  for (const std::string& l : host::planCommandLines(notWellFormed)) ok(r, l);
  const host::LinkReply refusedCommit = r.link->command("!commit");
  EXPECT_FALSE(refusedCommit.ok);
  EXPECT_EQ(host::explainRefusal(refusedCommit.text, ""), "not well formed: missing child, Drive 50 field 2 (99)");
  // A line the robot refuses (an ID too large for 8 bits): the upload stops there.
  const std::string tooBig = "R I 0 0 0 0 1 1\nA D 50 51 5 0 1 4 0 0 0 0 0 0\nA A 300 1 0\n";
  host::Diagnostics d;
  std::vector<std::string> lines = host::planCommandLines(tooBig);
  ok(r, "!upload");
  for (size_t i = 0; i < 2; ++i) ok(r, lines[i]);
  const host::LinkReply refused = r.link->command(lines[2]);
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(host::explainRefusal(refused.text, lines[2]).rfind("out of range (field 1", 0), 0u)
      << host::explainRefusal(refused.text, lines[2]);
  const host::LinkReply commit = r.link->command("!commit");
  EXPECT_FALSE(commit.ok);  // what did come in has no action 51
  // And the same plan A runs on, cycle after cycle.
  const size_t before = r.cycles.size();
  r.link->pump(0.1);
  ok(r, "!stop");
  ASSERT_GT(r.cycles.size(), before + 10);
  for (const host::LinkCycle& c : r.cycles) ASSERT_EQ(planOf(c), 'A') << "cycle " << c.cycle;
  const host::LinkReply drive = r.link->command("D N 1");
  EXPECT_TRUE(drive.ok);
  EXPECT_EQ(drive.text, "A D 1 2 5 0 1 4 0 0 0 0 0 0");
  // Plan edits outside an upload are refused: nothing reaches the running plan.
  EXPECT_FALSE(r.link->command("A A 3 1 0").ok);
  EXPECT_FALSE(r.link->command("R C").ok);
  EXPECT_EQ(r.link->command("S C").text, "0 0 0 0 1 1");
}

namespace {

// Plays a scenario while the robot runs freely at `rate`: world changes go
// in as the cycles come back, not between stopped steps, so the line gets
// no pause. What a robot with a changing world does.
struct FreeRun {
  uint64_t cycles = 0, events = 0, bytes = 0, dropped = 0, lostCycles = 0;
  double maxGap = 0;  // most time between two cycles' starts, per cycle apart, over the period
};
FreeRun runFree(Robot& r, const host::Scenario& sc, int rate) {
  FreeRun f;
  r.cycles.clear();
  EXPECT_TRUE(r.link->command("!rate " + std::to_string(rate)).ok);
  EXPECT_TRUE(r.link->command("!run").ok);
  uint64_t want = 0;
  const double deadline = r.sim->now() + 60;
  for (const host::Directive& d : sc.directives) {
    switch (d.type) {
      case host::Directive::Sense: r.link->command("!s " + std::to_string(d.a) + " " + std::to_string(d.b)); break;
      case host::Directive::Action: r.link->command("!a " + std::to_string(d.a) + " " + std::to_string(d.b)); break;
      case host::Directive::Timers: r.link->command("!tick " + std::to_string(d.a)); break;
      case host::Directive::Cycle:
        want += d.a;
        while (r.cycles.empty() || r.cycles.back().cycle - r.cycles.front().cycle + 1 < want)
          if (!r.link->pump(0.001) || r.sim->now() > deadline) {
            ADD_FAILURE() << "waiting for " << want << " cycles, " << r.cycles.size() << " came " << r.sim->error()
                          << " " << r.link->command("!status").text;
            return f;
          }
        break;
    }
  }
  EXPECT_TRUE(r.link->command("!stop").ok);
  r.link->pump(0.02);
  for (size_t i = 0; i < r.cycles.size(); ++i) {
    const host::LinkCycle& c = r.cycles[i];
    f.events += c.events.size();
    f.bytes += c.lineBytes;
    f.dropped += c.droppedEvents;
    if (i) {
      const uint64_t apart = c.cycle - r.cycles[i - 1].cycle;
      f.lostCycles += apart - 1;
      f.maxGap = std::max(f.maxGap, (c.time - r.cycles[i - 1].time) / static_cast<double>(apart) * rate);
    }
  }
  f.cycles = r.cycles.empty() ? 0 : r.cycles.back().cycle - r.cycles.front().cycle + 1;
  return f;
}

// The R5 plan on a fresh robot, in the world of its scripted minute, every event on.
void withPlan6(Robot& r, const std::string& plan, std::string& text, host::Scenario& sc) {
  host::Diagnostics d;
  ASSERT_TRUE(host::readPlanFile(plan, text, d));
  ASSERT_TRUE(host::loadScenarioFile(INSTINCT_FIRMWARE_SOURCE_DIR "/scenarios/plan6.scn", 8, sc, d));
  ASSERT_NO_FATAL_FAILURE(boot(r));
  std::string error;
  ASSERT_TRUE(host::sendWorld(*r.link, {&sc}, error)) << error;
  ASSERT_TRUE(host::upload(*r.link, text, plan, 8).ok);
  ok(r, "!mon 63");
}

}  // namespace

// The link's cost for the R5 plan with every event on, and the highest plan
// rate that 115200 baud carries with no event dropped, free running.
TEST(RobotLink, Plan6BytesPerCycleAndTheHighestRateWithNoDrops) {
  const std::string plan = std::string(INSTINCT_SHARED_PLANS) + "/r5/Plan6.inst";
  if (!fs::exists(plan)) GTEST_SKIP() << plan << " is absent";
  std::string text, error;
  host::Scenario sc;
  Robot r;
  ASSERT_NO_FATAL_FAILURE(withPlan6(r, plan, text, sc));
  // Bisection: `lo` carries every event, `hi` drops some.
  int lo = 50, hi = 2000;
  FreeRun atLo = runFree(r, sc, lo);
  ASSERT_EQ(atLo.dropped, 0u);
  ASSERT_GT(runFree(r, sc, hi).dropped, 0u);
  while (hi - lo > 5) {
    const int mid = (lo + hi) / 2;
    // A fresh plan state each time: the same cycles as the scripted minute.
    ASSERT_TRUE(host::upload(*r.link, text, plan, 8).ok);
    const FreeRun f = runFree(r, sc, mid);
    std::printf("  %d Hz: %llu cycles, %llu events, %llu dropped, %llu cycles lost\n", mid,
                static_cast<unsigned long long>(f.cycles), static_cast<unsigned long long>(f.events),
                static_cast<unsigned long long>(f.dropped), static_cast<unsigned long long>(f.lostCycles));
    if (f.dropped == 0 && f.lostCycles == 0) {
      lo = mid;
      atLo = f;
    } else {
      hi = mid;
    }
  }
  const double perCycle = static_cast<double>(atLo.bytes) / static_cast<double>(atLo.cycles);
  std::printf("r5/Plan6.inst, every event on, plan6.scn free running: %.1f events and %.1f bytes a plan cycle "
              "(frame, CRC and framing included); the highest rate with no event dropped at 115200 baud: %d Hz "
              "(%d Hz drops)\n",
              static_cast<double>(atLo.events) / static_cast<double>(atLo.cycles), perCycle, lo, hi);
  EXPECT_GE(lo, 300);
  EXPECT_LT(atLo.maxGap, 1.2);  // no cycle started late
}

// Past what the line carries, the firmware drops events, says how many,
// keeps its plan rate, and the plan does what it does on the host.
TEST(RobotLink, ASaturatedLineDropsEventsNotCyclesAndThePlanRunsAsOnTheHost) {
  const std::string plan = std::string(INSTINCT_SHARED_PLANS) + "/r5/Plan6.inst";
  if (!fs::exists(plan)) GTEST_SKIP() << plan << " is absent";
  std::string text, error;
  host::Scenario sc;
  Robot r;
  ASSERT_NO_FATAL_FAILURE(withPlan6(r, plan, text, sc));
  // 450 Hz: 2.2 ms a cycle, more than the longest Plan6 cycle with every
  // event on takes the CPU (2 ms), and more events than 115200 baud carries.
  constexpr double kPeriod = 1.0 / 450;
  ok(r, "!rate 450");
  // Long runs between the world's changes: 256 cycles a step, 8 KB of
  // events, more than the transmit ring holds.
  for (host::Directive& dir : sc.directives)
    if (dir.type == host::Directive::Cycle) dir.a *= 32;
  ASSERT_TRUE(host::playScenario(*r.link, sc, error)) << error;
  // Every cycle that came, with or without its events, as on the host.
  const std::vector<std::string> want = hostTrace<uint8_t>(text, plan, false, sc);
  std::vector<std::vector<std::string>> hostCycles;
  for (const std::string& l : want) {
    if (l.compare(0, 6, "cycle ") == 0) hostCycles.emplace_back();
    hostCycles.back().push_back(l);
  }
  const uint64_t first = r.cycles.front().cycle;
  uint64_t dropped = 0, whole = 0, lostEvents = 0, lost = 0;
  std::set<uint64_t> came;
  for (size_t i = 0; i < r.cycles.size(); ++i) {
    const host::LinkCycle& c = r.cycles[i];
    came.insert(c.cycle - first);
    const std::vector<std::string>& h = hostCycles.at(c.cycle - first);
    EXPECT_EQ(host::traceLines(c, first).back(), h.back()) << "cycle " << c.cycle;  // the result
    if (c.dropped) {
      EXPECT_EQ(c.droppedEvents, h.size() - 2) << "cycle " << c.cycle;
      dropped += c.droppedEvents;
    } else {
      EXPECT_EQ(host::traceLines(c, first), h) << "cycle " << c.cycle;
      ++whole;
    }
    // One period a cycle within a stepped run, however full the line (times in 64 us units).
    if (i && c.cycle == r.cycles[i - 1].cycle + 1 && c.time - r.cycles[i - 1].time < 2 * kPeriod) {
      EXPECT_GT(c.time - r.cycles[i - 1].time, kPeriod - 0.00015);
      EXPECT_LT(c.time - r.cycles[i - 1].time, kPeriod + 0.00015);
    }
  }
  for (uint64_t k = 0; k < hostCycles.size(); ++k)
    if (!came.count(k)) {
      ++lost;
      lostEvents += hostCycles[k].size() - 2;
    }
  const host::LinkReply status = r.link->command("!status");
  std::printf("at 450 Hz: %llu events dropped in %llu cycles, %llu cycles whole, %llu cycles lost outright; "
              "robot: %s\n",
              static_cast<unsigned long long>(dropped),
              static_cast<unsigned long long>(r.link->counters().droppedCycles),
              static_cast<unsigned long long>(whole), static_cast<unsigned long long>(lost), status.text.c_str());
  EXPECT_GT(dropped, 0u);
  EXPECT_GT(whole, 0u);
  // The robot's count is every event not sent: in the cycles that came without, and in those that did not come.
  EXPECT_NE(status.text.find(" dropped " + std::to_string(dropped + lostEvents) + " lost " + std::to_string(lost) +
                             " late 0 "),
            std::string::npos)
      << status.text;
}

// The ATmega328P runs the same firmware, with smaller plan slots.
TEST(RobotLink, The328PRunsASmallPlanOverTheLink) {
  Robot r;
  ASSERT_NO_FATAL_FAILURE(boot(r, 8, "atmega328p"));
  const std::string file = std::string(INSTINCT_PLANS) + "/or-group.inst";
  std::string text;
  host::Diagnostics d;
  ASSERT_TRUE(host::readPlanFile(file, text, d));
  host::Scenario sc;
  ASSERT_TRUE(host::loadScenarioFile(std::string(INSTINCT_PLANS) + "/or-group.scenario", 8, sc, d));
  std::string error;
  ASSERT_TRUE(host::sendWorld(*r.link, {&sc}, error)) << error;
  const host::UploadResult u = host::upload(*r.link, text, file, 8);
  ASSERT_TRUE(u.ok) << u.error;
  ok(r, "!mon 63");
  ASSERT_TRUE(host::playScenario(*r.link, sc, error)) << error;
  EXPECT_EQ(linkTrace(r.cycles), hostTrace<uint8_t>(text, file, false, sc));
}

// The command-line tool end to end: `instinct link --sim upload ... scenario
// ...` prints what `instinct run --events` prints, less the world's lines.
TEST(RobotLink, TheCommandLineToolPlaysAScenarioAsInstinctRunDoes) {
  const std::string plan = std::string(INSTINCT_PLANS) + "/retries.inst";
  const std::string scn = std::string(INSTINCT_PLANS) + "/retries.scenario";
  auto output = [](const std::string& cmd) {
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    char buf[4096];
    for (size_t n; p && (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    EXPECT_EQ(p ? pclose(p) : -1, 0) << cmd;
    return out;
  };
  const std::string exe = INSTINCT_EXE;
  const std::string link = output(exe + " link --sim --firmware " INSTINCT_FIRMWARE_DIR " upload " + plan +
                                  " scenario " + scn + " 2>/dev/null");
  const std::string run =
      output(exe + " run " + plan + " --scenario " + scn + " --events | grep -v '^sense \\|^action '");
  EXPECT_EQ(link, run);
  EXPECT_NE(link.find("event"), std::string::npos);
  const std::string status = output(exe + " link --sim --firmware " INSTINCT_FIRMWARE_DIR " upload " + plan +
                                    " step 3 status 2>/dev/null");
  EXPECT_EQ(status.rfind("cycle 3 running 0 rate 50", 0), 0u) << status;
  // The monitor's log holds every event: replayed, it is the same run again.
  const std::string log = (fs::temp_directory_path() / ("link-test-" + std::to_string(getpid()) + ".jsonl")).string();
  const std::string screen = output(exe + " link --sim --firmware " INSTINCT_FIRMWARE_DIR " upload " + plan +
                                    " monitor --fast --scenario " + scn + " --log " + log + " 2>/dev/null");
  EXPECT_NE(screen.find("dropped 0 events in 0 cycles"), std::string::npos) << screen;
  EXPECT_EQ(output(exe + " replay --trace " + log), run);
  // Drawn, the log colours the plan as the run on the host does; only the
  // legend's source differs.
  std::string drawnRun = output(exe + " draw " + plan + " --run " + scn);
  const std::string source = "coverage of retries.scenario";
  ASSERT_NE(drawnRun.find(source), std::string::npos);
  drawnRun.replace(drawnRun.find(source), source.size(), "coverage of " + fs::path(log).filename().string());
  EXPECT_EQ(output(exe + " draw " + plan + " --log " + log), drawnRun);
  fs::remove(log);
}

namespace {

// The reply a planner on the host gives to a line, as the robot words it:
// its output, or "refused REFUSAL FIELD COLUMN".
struct HostLoader {
  alignas(2) uint8_t memory[4096];
  Planner<uint8_t> planner{config()};
  std::string lines;
  PlannerConfig<uint8_t> config() {
    PlannerConfig<uint8_t> c;
    c.buffer = memory;
    c.bufferSize = sizeof memory;
    return c;
  }
  std::string reply(const std::string& line) {
    Output out;
    out.context = this;
    out.line = [](void* self, const char* text, uint8_t n) { static_cast<HostLoader*>(self)->lines.append(text, n); };
    lines.clear();
    const CommandResult r = runCommand(planner, line.data(), line.size(), &out);
    if (r.ok()) return lines;
    return "refused " + std::to_string(static_cast<int>(r.refusal)) + " " + std::to_string(+r.field) + " " +
           std::to_string(r.column);
  }
};

}  // namespace

// The robot loads its plan lines with hand-written AVR for 8-bit IDs
// (commands.h, PlainLineAsm), the host with the C++ it was written from.
// On plain lines and lines around the edges of what it takes (prefixes,
// blanks, ends, signs, values at their limits, field counts, room, IDs in
// use) both must refuse alike, with the same refusal, field and column, and
// read every element back alike.
TEST(RobotLink, PlanLinesLoadOnTheRobotAsOnTheHost) {
  Robot r;
  ASSERT_NO_FATAL_FAILURE(boot(r));
  ok(r, "!upload");
  HostLoader host;
  auto robotReply = [&](const std::string& line) {
    const host::LinkReply rep = r.link->command(line);
    EXPECT_FALSE(rep.timedOut) << line;
    if (rep.ok) return rep.text;
    int refusal = 0, field = 0, column = 0;
    if (std::sscanf(rep.text.c_str(), "refused %d %d %d", &refusal, &field, &column) != 3) return rep.text;
    return "refused " + std::to_string(refusal) + " " + std::to_string(field) + " " + std::to_string(column);
  };
  const char* kPrefix[] = {"A ", "PLAN A ", " A ", "A  ", "PLAN  A ", "A\t", "PLANA ", "PLAN "};
  const char* kSep[] = {" ", "  ", "\t"};
  const char* kEnd[] = {"", " ", "  ", "//c", " // c", "\t", "x", "?", "-"};
  const char* kValue[] = {"0",     "1",     "2",     "9",     "10",     "24",     "25",    "99",   "249",  "250",
                          "254",   "255",   "256",   "259",   "260",    "999",    "6399",  "6400", "6553", "6554",
                          "32767", "32768", "63999", "64000", "65535",  "65536",  "99999", "-1",   "-0",   "-255",
                          "-256",  "-32768", "-32769", "x",   "3x",     "007",    "-",     "--1"};
  const std::string kLetters = "APCELD";
  const char* setup[] = {"R I 9 9 9 9 9 9", "A A 5 7 -3", "A P 6", "A C 7 0"};
  uint32_t seed = 4242;
  auto next = [&](uint32_t n) {
    seed = seed * 1103515245u + 12345u;
    return (seed >> 8) % n;
  };
  int added = 0;
  for (int i = 0; i < 1500; ++i) {
    if (i % 60 == 0)
      for (const char* l : setup) {
        ASSERT_EQ(robotReply(l), "");
        ASSERT_EQ(host.reply(l), "");
      }
    const char letter = kLetters[next(6)];
    Kind kind = Kind::Action;
    ASSERT_TRUE(kindOfLetter(letter, kind));
    const uint8_t fields = static_cast<uint8_t>(std::strlen(fieldSpec(kind)));
    const uint8_t n = static_cast<uint8_t>(next(4) ? fields : next(2) ? fields + 1 : fields - 1);
    std::string line = kPrefix[next(4) ? next(2) : next(8)];
    line += letter;
    line += next(8) ? " " : kSep[next(3)];
    for (uint8_t f = 0; f < n; ++f) {
      if (f) line += next(8) ? " " : kSep[next(3)];
      if (f == 0 && next(4))
        line += std::to_string(10 + i % 200);
      else if (next(3))
        line += std::to_string(next(4) ? next(10) : next(300));
      else
        line += kValue[next(sizeof kValue / sizeof kValue[0])];
    }
    line += next(3) ? std::string() : kEnd[next(sizeof kEnd / sizeof kEnd[0])];
    SCOPED_TRACE("line " + std::to_string(i) + " '" + line + "'");
    const std::string want = host.reply(line);
    ASSERT_EQ(robotReply(line), want);
    if (want.empty()) ++added;
    std::vector<std::string> w;
    for (size_t a = 0, b; a < line.size(); a = b) {
      a = line.find_first_not_of(" \t", a);
      if (a == std::string::npos) break;
      b = std::min(line.find_first_of(" \t", a), line.size());
      w.push_back(line.substr(a, b - a));
    }
    const size_t at = w.size() > 1 && w[0] == "PLAN" ? 3 : 2;
    if (w.size() > at && w[at].size() < 4 && std::all_of(w[at].begin(), w[at].end(), ::isdigit)) {
      ASSERT_EQ(robotReply("D N " + w[at]), host.reply("D N " + w[at]));
    }
  }
  EXPECT_EQ(robotReply("S C"), host.reply("S C"));
  EXPECT_GT(added, 300);
  std::printf("%d of 1500 lines added, the rest refused, alike on the robot and the host\n", added);
}
