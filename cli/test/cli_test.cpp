// The `instinct` binary itself: what goes to stdout and stderr, exit codes,
// --help, --ids, --lenient, --engine and `instinct info`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "instinct/image.h"
#include "instinct/version.h"
#include "shell_run.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using instinct::test::shellQuote;

// A scratch folder for plan and scenario files, removed afterwards.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/instinct_cli_XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // Runs `instinct ARGS` in the scratch folder.
  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = "cd " + shellQuote(dir_.string()) + " && " + shellQuote(INSTINCT_EXE) + " " + args +
                            " > " + shellQuote(out.string()) + " 2> " + shellQuote(err.string()) + " < /dev/null";
    const int rc = std::system(cmd.c_str());
    Result r;
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = readAll(out);
    r.err = readAll(err);
    return r;
  }

  fs::path dir_;
};

const char* const kPlan =
    "// two actions, one drive\n"
    "R I 0 0 0 0 1 2\n"
    "A A 2 7 3\n"
    "A A 5 1 1\n"
    "A D 1 2 10 0 4 2 5 0 0 0 0 0\n"
    "PELEM Go=1\n"
    "RACTION Move=7\n"
    "RSENSE Light=4\n";

const char* const kScenario =
    "# the light comes on after one cycle\n"
    "cycle\n"
    "sense 4 6\n"
    "cycle\n"
    "action 7 P\n"
    "cycle\n";

const char* const kTrace =
    "cycle 1\n"
    "sense 4 0\n"
    "result F\n"
    "cycle 2\n"
    "sense 4 6\n"
    "action 7 3 0 -> S\n"
    "result S\n"
    "cycle 3\n"
    "sense 4 6\n"
    "action 7 3 0 -> P\n"
    "result P\n";

const char* const kEventTrace =
    "cycle 1\n"
    "sense 4 0\n"
    "event sense 4 0\n"
    "result F\n"
    "cycle 2\n"
    "sense 4 6\n"
    "event sense 4 6\n"
    "event executed 1\n"
    "event executed 2\n"
    "action 7 3 0 -> S\n"
    "event success 2\n"
    "event success 1\n"
    "result S\n"
    "cycle 3\n"
    "sense 4 6\n"
    "event sense 4 6\n"
    "event executed 1\n"
    "event executed 2\n"
    "action 7 3 0 -> P\n"
    "event in-progress 2\n"
    "event in-progress 1\n"
    "result P\n";

std::string corpus(const std::string& rel) { return std::string(INSTINCT_SHARED_PLANS) + "/" + rel; }

#define REQUIRE_CORPUS()                                                                                  \
  do {                                                                                                    \
    if (!fs::is_directory(INSTINCT_SHARED_PLANS))                                                         \
      GTEST_SKIP() << "the plan corpus folder " << INSTINCT_SHARED_PLANS << " is absent; skipping this test"; \
  } while (0)

}  // namespace

// ------------------------------------------------------------------- run

TEST_F(Cli, ScenarioOptionsTakeOneFileEachSoThePlanMayComeLast) {
  const std::string plan = file("p.inst", kPlan), scn = file("s.scn", "sense 4 9\ncycle 3\n");
  const Result b = run("bench --scenario " + shellQuote(scn) + " --scenario " + shellQuote(scn) +
                       " --target host --repeat 1 --format json " + shellQuote(plan));
  EXPECT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.out.find("\"cycles\": 6"), std::string::npos) << b.out;  // both scenarios ran
  const Result c = run("check --worlds 0 --scenario " + shellQuote(scn) + " " + shellQuote(plan));
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("in 1 world (3 plan cycles)"), std::string::npos) << c.out;
}

TEST_F(Cli, RunPrintsExactlyTheTraceOnStdout) {
  const Result r = run("run " + file("p.inst", kPlan) + " --scenario " + file("s.scenario", kScenario));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, kTrace);
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, RunWithEventsAddsTheEventLines) {
  const Result r = run("run " + file("p.inst", kPlan) + " --scenario " + file("s.scenario", kScenario) + " --events");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, kEventTrace);
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, RunWithSixteenBitIdsGivesTheSameTrace) {
  const Result r = run("run " + file("p.inst", kPlan) + " --scenario " + file("s.scenario", kScenario) + " --ids 16");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, kTrace);
}

TEST_F(Cli, RefusedPlanGoesToStderrAndPrintsNoTrace) {
  const std::string plan = file("bad.inst",
                                "R I 0 0 1 1 1 1\n"
                                "A C 2 0\n"
                                "A E 3 2 4 300 0 0 4 0 0 0\n"
                                "A A 4 1 0\n"
                                "A D 1 2 10 0 0 4 0 0 0 0 0 0\n");
  const Result r = run("run bad.inst --ids 8 --scenario " + file("s.scenario", kScenario));
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "bad.inst:3:11: A E: priority 300 does not fit an 8-bit ID (0..255)\n"
            "bad.inst:2: A C 2: the competence has no competence elements\n"
            "bad.inst: note: the plan loads with 16-bit IDs; try --ids 16\n");
  (void)plan;
}

// Without --ids, a plan that only 16-bit IDs hold runs with them, saying so,
// and gives the trace `--ids 16` gives.
TEST_F(Cli, WithoutIdsAPlanPast255RunsWithSixteenBitIds) {
  file("wide.inst",
       "R I 0 0 1 1 1 1\n"
       "A C 2 0\n"
       "A E 3 2 4 300 0 0 4 0 0 0\n"
       "A A 4 1 0\n"
       "A D 1 2 10 0 0 4 0 0 0 0 0 0\n");
  file("s.scenario", kScenario);
  const Result pick = run("run wide.inst --scenario s.scenario");
  const Result wide = run("run wide.inst --scenario s.scenario --ids 16");
  ASSERT_EQ(pick.status, 0) << pick.err;
  EXPECT_EQ(pick.out, wide.out);
  EXPECT_NE(pick.out.find("cycle"), std::string::npos);
  EXPECT_EQ(pick.err, "instinct run: wide.inst needs 16-bit IDs (highest ID 4, 4 elements): running it with --ids 16\n");
  const Result bench = run("bench wide.inst --scenario s.scenario --format json --repeat 1");
  ASSERT_EQ(bench.status, 0) << bench.err;
  EXPECT_NE(bench.out.find("\"ids\": 16"), std::string::npos) << bench.out;
  // A plan 8-bit IDs hold keeps them.
  const Result narrow = run("bench " + file("p.inst", kPlan) + " --scenario s.scenario --format json --repeat 1");
  ASSERT_EQ(narrow.status, 0) << narrow.err;
  EXPECT_NE(narrow.out.find("\"ids\": 8"), std::string::npos) << narrow.out;
  EXPECT_EQ(narrow.err, "");
}

TEST_F(Cli, NoSixteenBitHintWhenThatWouldFailToo) {
  file("worse.inst", "R I 0 0 0 0 1 1\nA A 4 1 0\nA D 1 5 10 0 0 4 0 0 0 0 0 0\n");
  const Result r = run("run worse.inst --scenario " + file("s.scenario", kScenario));
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.err.find("--ids 16"), std::string::npos) << r.err;
}

TEST_F(Cli, RefusedScenarioGoesToStderrAndRunsNothing) {
  file("p.inst", kPlan);
  file("bad.scenario", "cycle 2\nsense 4 40000\ncycle\nwait 3\n");
  const Result r = run("run p.inst --scenario bad.scenario");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "bad.scenario:2:9: sense: value 40000 does not fit a signed 16-bit number (-32768..32767)\n"
            "bad.scenario:4:1: unknown directive 'wait' (sense, action, timers, cycle)\n");
}

TEST_F(Cli, RefusedPlanAndScenarioAreBothReported) {
  file("bad.inst", "R I 0 0 0 0 1 1\nA A 2 7 x\nA D 1 2 10 0 0 4 0 0 0 0 0 0\n");
  file("bad.scenario", "cycle -3\n");
  const Result r = run("run bad.inst --scenario bad.scenario");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("bad.inst:2:9: A A: actionValue 'x' is not a decimal number"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.scenario:1:7: cycle: K -3 does not fit 32 bits (0..4294967295)"), std::string::npos)
      << r.err;
}

TEST_F(Cli, LenientRunWarnsOnStderrAndTracesOnStdout) {
  file("p.inst", std::string(kPlan) + "this line is no command\n");
  file("s.scenario", kScenario);
  const Result strict = run("run p.inst --scenario s.scenario");
  EXPECT_NE(strict.status, 0);
  EXPECT_EQ(strict.out, "");
  EXPECT_EQ(strict.err, "p.inst:9:1: unknown command 'this'\n");
  const Result r = run("run p.inst --scenario s.scenario --lenient");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, kTrace);
  EXPECT_EQ(r.err, "p.inst:9:1: warning: unknown command 'this' (line skipped)\n");
}

TEST_F(Cli, EngineImageGivesTheSameTrace) {
  file("p.inst", kPlan);
  file("s.scenario", kScenario);
  for (const char* extra : {"", " --events", " --ids 16", " --ids 16 --events"}) {
    const Result core = run(std::string("run p.inst --scenario s.scenario") + extra);
    const Result image = run(std::string("run p.inst --scenario s.scenario --engine image") + extra);
    EXPECT_EQ(core.status, 0) << extra;
    EXPECT_EQ(image.status, 0) << extra << image.err;
    EXPECT_EQ(image.out, core.out) << extra;
    EXPECT_EQ(image.err, "") << extra;
    const Result explicitCore = run(std::string("run p.inst --scenario s.scenario --engine core") + extra);
    EXPECT_EQ(explicitCore.out, core.out) << extra;
  }
}

TEST_F(Cli, EngineImageOnTheRealPlans) {
  REQUIRE_CORPUS();
  file("s.scenario",
       "cycle 5\nsense 1 100\nsense 2 30\ncycle 5\ntimers 3\naction 1 P\ncycle 5\nsense 3 -4\naction 1 F\n"
       "cycle 10\ntimers 10\naction 2 E\ncycle 10\n");
  for (const char* plan : {"r5/Plan6.inst", "r5/Plan1.inst", "robotworld/DiaPlan3.inst"}) {
    for (const char* extra : {"", " --events"}) {
      const std::string args = "run " + shellQuote(corpus(plan)) + " --scenario s.scenario" + extra;
      const Result core = run(args);
      const Result image = run(args + " --engine image");
      EXPECT_EQ(core.status, 0) << plan << core.err;
      EXPECT_EQ(image.out, core.out) << plan << extra;
      EXPECT_NE(core.out.find("cycle 35\n"), std::string::npos) << plan;
    }
  }
}

TEST_F(Cli, SixteenBitIdsForTheMonitorPlan) {
  REQUIRE_CORPUS();
  file("s.scenario", "sense 1 500\ncycle 4\n");
  const std::string plan = shellQuote(corpus("robotworld/DiaMonitorPlan3.inst"));
  const std::string shown = corpus("robotworld/DiaMonitorPlan3.inst");
  // 8-bit: the drive's priority 600 does not fit, even leniently.
  const Result r8 = run("run " + plan + " --scenario s.scenario --lenient --ids 8");
  EXPECT_NE(r8.status, 0);
  EXPECT_EQ(r8.out, "");
  EXPECT_NE(r8.err.find(shown + ":56:14: warning: A D: priority 600 does not fit an 8-bit ID (0..255) (line skipped)"),
            std::string::npos)
      << r8.err;
  EXPECT_NE(r8.err.find(shown + ": the plan has no drive"), std::string::npos) << r8.err;
  // 16-bit, strict: the three stray lines are refused.
  const Result strict = run("run " + plan + " --scenario s.scenario --ids 16");
  EXPECT_NE(strict.status, 0);
  EXPECT_EQ(strict.out, "");
  EXPECT_EQ(strict.err, shown + ":15:1: unknown command 'HighByte'\n" + shown + ":22:1: unknown command 'HighByte'\n" +
                            shown + ":113:1: unknown command 'HighByte'\n");
  // 16-bit, lenient: they are skipped and the plan runs.
  const Result r = run("run " + plan + " --scenario s.scenario --ids 16 --lenient");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, shown + ":15:1: warning: unknown command 'HighByte' (line skipped)\n" + shown +
                       ":22:1: warning: unknown command 'HighByte' (line skipped)\n" + shown +
                       ":113:1: warning: unknown command 'HighByte' (line skipped)\n");
  // The drive (LT 1000 on sense 1) releases and runs its pattern: action 1
  // (SetMatePriority, value 0), then action 3 (MonitorSleep, 1000), then 2.
  // Then its interval (1) keeps it off until timers run.
  EXPECT_EQ(r.out,
            "cycle 1\nsense 1 500\naction 1 0 0 -> S\nresult P\n"
            "cycle 2\nsense 1 500\naction 3 1000 0 -> S\nresult P\n"
            "cycle 3\nsense 1 500\naction 2 0 0 -> S\nresult S\n"
            "cycle 4\nresult F\n");
}

// ------------------------------------------------------------------ usage

TEST_F(Cli, HelpWorksOnEverySubcommand) {
  const Result top = run("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("run"), std::string::npos);
  EXPECT_NE(top.out.find("info"), std::string::npos);
  const Result runHelp = run("run --help");
  EXPECT_EQ(runHelp.status, 0);
  for (const char* opt : {"--scenario", "--ids", "--events", "--lenient", "--pretty", "--names", "--engine"})
    EXPECT_NE(runHelp.out.find(opt), std::string::npos) << opt;
  const Result infoHelp = run("info --help");
  EXPECT_EQ(infoHelp.status, 0);
  EXPECT_NE(infoHelp.out.find("--lenient"), std::string::npos);
  EXPECT_NE(infoHelp.out.find("plan"), std::string::npos);
  for (const char* h : {"-h", "run -h", "info -h"}) EXPECT_EQ(run(h).status, 0) << h;
}

TEST_F(Cli, BadUsageFailsWithAMessageOnStderr) {
  file("p.inst", kPlan);
  file("s.scenario", kScenario);
  for (const char* args : {"", "frobnicate", "run", "run p.inst", "run p.inst --scenario missing.scenario",
                           "run missing.inst --scenario s.scenario", "run p.inst --scenario s.scenario --ids 12",
                           "run p.inst --scenario s.scenario --engine fpga", "run p.inst --scenario s.scenario --bogus",
                           "info", "info missing.inst"}) {
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_NE(r.err, "") << args;
  }
}

// ----------------------------------------------------------------- names

TEST_F(Cli, PrettyRunUsesTheNames) {
  file("p.inst", kPlan);
  file("s.scenario", kScenario);
  const Result r = run("run p.inst --scenario s.scenario --pretty");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("action Move(7) value 3 (new) -> SUCCESS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sense Light(4) = 6"), std::string::npos) << r.out;
  // A names file adds to the names of the plan file.
  file("names.inst", "PELEM Move=2\nRSENSE Brightness=4\n");
  const Result n = run("run p.inst --scenario s.scenario --pretty --events --names names.inst");
  EXPECT_EQ(n.status, 0) << n.err;
  EXPECT_NE(n.out.find(". executed Move(2)"), std::string::npos) << n.out;
  EXPECT_NE(n.out.find("sense Brightness(4) = 6"), std::string::npos) << n.out;
}

TEST_F(Cli, MalformedNamesFileIsRefused) {
  file("p.inst", kPlan);
  file("s.scenario", kScenario);
  file("names.inst", "PELEM Move=2\nRSENSE Brightness\n");
  const Result r = run("run p.inst --scenario s.scenario --pretty --names names.inst");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "names.inst:2:8: RSENSE: expected name=id, got 'Brightness'\n");
}

// ------------------------------------------------------------------ info

TEST_F(Cli, InfoPrintsCountsHighestIdAndBytes) {
  file("p.inst", kPlan);
  const Result r = run("info p.inst");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("elements 3: D 1 C 0 CE 0 AP 0 APE 0 A 2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("highest ID 5\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8-bit IDs: fits\n"), std::string::npos) << r.out;
  // Plan records: a drive is 16 bytes with 8-bit IDs and 23 with 16-bit
  // IDs, an action 4 and 6: 16 + 2 * 4 = 24 and 23 + 2 * 6 = 35.
  std::istringstream in(r.out);
  bool found = false;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("plan records", 0) == 0) {
      std::istringstream w(line.substr(12));
      int a = 0, b = 0;
      std::string perElement;
      w >> a >> perElement >> perElement >> b;
      EXPECT_EQ(a, 24) << line;
      EXPECT_EQ(b, 35) << line;
      found = true;
    }
  EXPECT_TRUE(found) << r.out;
  EXPECT_NE(r.out.find("flash/EEPROM image"), std::string::npos);
}

// --format json (the reports read it): the plan's totals per layout and the
// bytes one element of each kind adds, which add up to the totals.
TEST_F(Cli, InfoAsJsonGivesTotalsAndBytesPerElementKind) {
  file("p.inst", kPlan);
  const Result r = run("info p.inst --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["elements"], 3);
  EXPECT_EQ(j["counts"]["drives"], 1);
  EXPECT_EQ(j["counts"]["actions"], 2);
  EXPECT_EQ(j["fits_8bit"], true);
  EXPECT_EQ(j["layouts"]["ids8"]["records"], 24);
  EXPECT_EQ(j["layouts"]["ids16"]["records"], 35);
  EXPECT_EQ(j["per_element"]["ids8"]["drive"]["records"], 16.0);
  EXPECT_EQ(j["per_element"]["ids16"]["action"]["records"], 6.0);
  for (const char* w : {"ids8", "ids16"}) {
    const nlohmann::json& t = j["layouts"][w];
    const nlohmann::json& d = j["per_element"][w]["drive"];
    const nlohmann::json& a = j["per_element"][w]["action"];
    EXPECT_EQ(t["records"].get<double>(), d["records"].get<double>() + 2 * a["records"].get<double>()) << w;
    EXPECT_EQ(t["counters"].get<double>(), d["counters"].get<double>() + 2 * a["counters"].get<double>()) << w;
    // Three arrays are packed below a byte per element (CE nibbles, an
    // action's checkForComplete bit, six monitor-flag bits): each rounds a
    // plan's total up to whole bytes, so it is less than 3 bytes over.
    const double perElement = d["ram_plan"]["with_counters"].get<double>() + 2 * a["ram_plan"]["with_counters"].get<double>();
    EXPECT_GE(t["ram_plan"]["with_counters"].get<double>(), perElement) << w;
    EXPECT_LT(t["ram_plan"]["with_counters"].get<double>(), perElement + 3) << w;
    // No patterns or competences: no firsts or levels between records and CRC.
    EXPECT_EQ(t["image"]["flash"].get<double>(),
              t["records"].get<double>() + t["image_header"].get<double>() + t["image_crc"].get<double>())
        << w;
    EXPECT_LT(t["image"]["ram_without_counters"].get<double>(), t["ram_plan"]["without_counters"].get<double>()) << w;
  }
}

TEST_F(Cli, InfoOnAPlanThatNeedsSixteenBits) {
  file("wide.inst", "R I 0 0 0 0 1 1\nA A 300 7 3\nA D 1 300 600 0 0 4 0 0 0 0 0 0\n");
  const Result r = run("info wide.inst");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("highest ID 300\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8-bit IDs: does not fit (needs --ids 16)"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoOnARefusedPlan) {
  file("bad.inst", "R I 0 0 0 0 1 1\nA A 2 7 3\nA D 1 2 10 0 0 4 0 0 0 0 0\n");
  const Result r = run("info bad.inst");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("bad.inst:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing field rampInterval"), std::string::npos) << r.err;
}

TEST_F(Cli, InfoOnTheMonitorPlanLeniently) {
  REQUIRE_CORPUS();
  const Result r = run("info --lenient " + shellQuote(corpus("robotworld/DiaMonitorPlan3.inst")));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("elements 8: D 1 C 0 CE 0 AP 1 APE 3 A 3\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("highest ID 8\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8-bit IDs: does not fit (needs --ids 16)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: unknown command 'HighByte'"), std::string::npos) << r.err;
}

// ------------------------------------------------------------- draw --log

// A monitor log (instinct link monitor --log) of kPlan's three cycles under
// kScenario, as the link writes it: drawn, it colours the plan as the same
// run on the host does; only the legend's source differs.
TEST_F(Cli, DrawLogColoursThePlanAsTheRunDoes) {
  file("p.inst", kPlan);
  file("s.scenario", kScenario);
  file("m.jsonl",
       "{\"time\":0.01,\"cycle\":41,\"event\":\"sense\",\"id\":4,\"name\":\"Light\",\"value\":0}\n"
       "{\"time\":0.01,\"cycle\":41,\"event\":\"result\",\"value\":\"F\"}\n"
       "\n"
       "{\"time\":0.02,\"cycle\":42,\"event\":\"sense\",\"id\":4,\"value\":6}\n"
       "{\"time\":0.02,\"cycle\":42,\"event\":\"executed\",\"id\":1}\n"
       "{\"time\":0.02,\"cycle\":42,\"event\":\"executed\",\"id\":2}\n"
       "{\"time\":0.02,\"cycle\":42,\"event\":\"success\",\"id\":2}\n"
       "{\"time\":0.02,\"cycle\":42,\"event\":\"success\",\"id\":1}\n"
       "{\"time\":0.02,\"cycle\":42,\"event\":\"result\",\"value\":\"S\"}\n"
       "{\"time\":0.03,\"cycle\":43,\"event\":\"sense\",\"id\":4,\"value\":6}\n"
       "{\"time\":0.03,\"cycle\":43,\"event\":\"executed\",\"id\":1}\n"
       "{\"time\":0.03,\"cycle\":43,\"event\":\"executed\",\"id\":2}\n"
       "{\"time\":0.03,\"cycle\":43,\"event\":\"in-progress\",\"id\":2}\n"
       "{\"time\":0.03,\"cycle\":43,\"event\":\"in-progress\",\"id\":1}\n"
       "{\"time\":0.03,\"cycle\":43,\"event\":\"result\",\"value\":\"P\"}\n");
  const Result fromLog = run("draw p.inst --log m.jsonl");
  const Result fromRun = run("draw p.inst --run s.scenario");
  ASSERT_EQ(fromLog.status, 0) << fromLog.err;
  ASSERT_EQ(fromRun.status, 0) << fromRun.err;
  EXPECT_NE(fromLog.out.find("coverage of m.jsonl (3 cycles)"), std::string::npos) << fromLog.out;
  std::string expected = fromRun.out;
  const std::string source = "coverage of s.scenario";
  ASSERT_NE(expected.find(source), std::string::npos);
  expected.replace(expected.find(source), source.size(), "coverage of m.jsonl");
  EXPECT_EQ(fromLog.out, expected);
  // The same log with no events drawn: nothing coloured as run.
  EXPECT_NE(run("draw p.inst").out, fromLog.out);
}

TEST_F(Cli, DrawLogRefusesALineThatIsNotOfALogNamingIt) {
  file("p.inst", kPlan);
  file("m.jsonl", "{\"cycle\":1,\"event\":\"executed\",\"id\":1}\n{\"event\":\"executed\"}\n");
  const Result r = run("draw p.inst --log m.jsonl -o out.svg");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("m.jsonl:2: not a line of a monitor log"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.svg"));
  EXPECT_NE(run("draw p.inst --log m.jsonl --run s.scenario").status, 0) << "--log and --run exclude each other";
}

// ------------------------------------------------------------------ image

// instinct image: the header's array is the image `run --engine image` runs,
// and --binary writes the same bytes raw.
TEST_F(Cli, ImageWritesAHeaderAndTheRawBytes) {
  file("p.inst", kPlan);
  const Result header = run("image p.inst --name myPlan -o plan_image.h");
  ASSERT_EQ(header.status, 0) << header.err;
  const std::string h = readAll(dir_ / "plan_image.h");
  EXPECT_NE(h.find("const uint8_t myPlan[] INSTINCT_FLASH = {"), std::string::npos) << h;
  EXPECT_NE(h.find("myPlanWriter[] INSTINCT_FLASH = \"instinct " INSTINCT_VERSION_STRING "\""), std::string::npos) << h;
  ASSERT_EQ(run("image p.inst --binary -o p.img").status, 0);
  const std::string bin = readAll(dir_ / "p.img");
  ASSERT_GE(bin.size(), instinct::kImageHeaderBytes);
  EXPECT_EQ(bin.substr(0, 2), "IP");
  EXPECT_EQ(static_cast<uint8_t>(bin[2]), instinct::kImageVersion);
  EXPECT_EQ(static_cast<uint8_t>(bin[18]), INSTINCT_VERSION_MAJOR);
  // Every byte of the raw image is in the header's array, in order.
  std::string hex;
  for (unsigned char c : bin) {
    char b[8];
    std::snprintf(b, sizeof b, "0x%02X,", c);
    hex += b;
  }
  std::string arrayBytes;
  for (size_t at = h.find("0x"); at != std::string::npos; at = h.find("0x", at + 5)) arrayBytes += h.substr(at, 5);
  EXPECT_EQ(arrayBytes, hex);
  const Result bad = run("image p.inst --name 9lives");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("not a C++ identifier"), std::string::npos) << bad.err;
}
