// The AVR bounds of `instinct check --target` are sound: on every bundled
// plan, under its own scenarios and many random worlds, the bench firmware in
// simavr (`instinct bench`) never measures a plan cycle above the CPU-cycle
// bound, nor a stack above the stack bound, on either part. The tightness
// (bound against the largest measured value) is printed for each plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "instinct/host/check.h"
#include "instinct/host/plan_file.h"
#include "shell_run.h"

using namespace instinct;
using namespace instinct::host;
using instinct::test::runShell;
using instinct::test::shellQuote;
namespace fs = std::filesystem;

namespace {

const char* const kTargets[] = {"atmega2560", "atmega328p"};

std::string firmwareDir() { return INSTINCT_FIRMWARE_BUILD_DIR; }
bool haveFirmware() {
  return fs::exists(firmwareDir() + "/bench-ram-id8-atmega2560.elf") &&
         fs::exists(firmwareDir() + "/bench-ram-id8-atmega328p.elf");
}

struct BundledPlan {
  fs::path file;
  std::vector<fs::path> scenarios;  // its own
};

std::vector<BundledPlan> bundledPlans() {
  std::vector<BundledPlan> v;
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst" && e.path().stem().string().find("-Names") == std::string::npos) {
      BundledPlan p{e.path(), {}};
      fs::path scn = e.path();
      scn.replace_extension(".scenario");
      if (fs::exists(scn)) p.scenarios.push_back(scn);
      v.push_back(p);
    }
  if (fs::is_directory(INSTINCT_SHARED_PLANS))
    for (const auto& e : fs::recursive_directory_iterator(INSTINCT_SHARED_PLANS))
      if (e.path().extension() == ".inst" && e.path().stem().string().find("-Names") == std::string::npos) {
        BundledPlan p{e.path(), {}};
        const std::string stem = e.path().stem().string();
        const fs::path fw = fs::path(INSTINCT_SOURCE_DIR) / "firmware" / "scenarios";
        if (stem == "Plan6") {
          p.scenarios.push_back(fw / "plan6.scn");
          for (int i = 1; i <= 6; ++i) p.scenarios.push_back(fw / ("plan6-random-" + std::to_string(i) + ".scn"));
        }
        if (stem == "DiaPlan3") p.scenarios.push_back(fw / "diaplan3.scn");
        v.push_back(p);
      }
  std::sort(v.begin(), v.end(), [](const BundledPlan& a, const BundledPlan& b) { return a.file < b.file; });
  return v;
}

nlohmann::json runJson(const std::string& cmd) {
  const test::ShellResult r = runShell(cmd);
  if (r.status < 0 || r.out.empty()) return nullptr;
  try {
    nlohmann::json j = nlohmann::json::parse(r.out);
    j["_status"] = r.status;
    j["_stderr"] = r.err;
    return j;
  } catch (...) {
    return nullptr;
  }
}

TEST(CheckTarget, NoMeasuredCycleOrStackExceedsTheBoundsOnAnyBundledPlan) {
  if (!haveFirmware()) GTEST_SKIP() << "no bench firmware in " << firmwareDir() << " (built without avr-gcc)";
  if (!fs::is_directory(INSTINCT_SHARED_PLANS))
    std::cout << "[ note ] the plan corpus " << INSTINCT_SHARED_PLANS << " is absent: plans/ only\n";
  const fs::path tmp = fs::temp_directory_path() / ("instinct_check_target_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  const std::string exe = shellQuote(INSTINCT_EXE);
  size_t plansMeasured = 0;
  for (const BundledPlan& bp : bundledPlans()) {
    const std::string plan = bp.file.string();
    // The width the plan loads with, strictly (the bench does not skip lines).
    int ids = 8;
    HostPlanner<uint8_t> p8;
    HostPlanner<uint16_t> p16;
    Diagnostics d;
    PlanDesc desc;
    if (p8.loadFile(plan, false, d)) {
      desc = p8.desc();
    } else if (d.clear(), p16.loadFile(plan, false, d)) {
      ids = 16;
      desc = p16.desc();
    } else {
      std::cout << "[ note ] " << bp.file.filename().string()
                << ": not loaded without --lenient, so the bench cannot run it (checked in check_test)\n";
      continue;
    }
    std::vector<std::string> scenarios;
    for (const fs::path& s : bp.scenarios) scenarios.push_back(s.string());
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      const fs::path f = tmp / (bp.file.stem().string() + "-" + std::to_string(seed) + ".scn");
      // Not check's own worlds (seeds 1..8): others.
      std::ofstream(f) << randomWorld(desc, 1000u + seed, 300);
      scenarios.push_back(f.string());
    }
    std::string scnArgs;
    for (const std::string& s : scenarios) scnArgs += " --scenario " + shellQuote(s);
    // Each part at the plan's width, the plan built in RAM; on the 2560 the
    // plan's image in flash too, and the project's own plans with 16-bit IDs
    // (each its own firmware, its own calibration).
    struct Run {
      std::string target;
      int width;
      std::string engine;
    };
    std::vector<Run> runs = {{kTargets[0], ids, "core"}, {kTargets[1], ids, "core"}, {kTargets[0], ids, "image"}};
    if (ids == 8 && bp.file.parent_path() == fs::path(INSTINCT_PLANS)) runs.push_back({kTargets[0], 16, "core"});
    for (const auto& [target, width, engine] : runs) {
      const std::string common = " --target " + target + " --engine " + engine + " --ids " + std::to_string(width) +
                                 " --firmware " + shellQuote(firmwareDir()) + " --format json";
      const nlohmann::json check = runJson(exe + " check " + shellQuote(plan) + common);
      ASSERT_TRUE(check.is_object()) << plan << " " << target;
      ASSERT_TRUE(check["target"].is_object()) << plan << ": " << check.dump();
      const nlohmann::json& t = check["target"];
      ASSERT_TRUE(t["error"].is_null()) << plan << " " << target << ": " << t["error"];
      const uint64_t cycleBound = t["cycles"].get<uint64_t>();
      const uint32_t stackBound = t["stack_bytes"].get<uint32_t>();
      // Monitor off for the cycles (the bound's terms); events on too for
      // the stack, whose bound holds either way.
      const nlohmann::json bench = runJson(exe + " bench " + shellQuote(plan) + scnArgs + common);
      if (bench.is_object() && bench.value("_status", 1) != 0 &&
          bench["_stderr"].get<std::string>().find("bytes of RAM") != std::string::npos) {
        std::cout << "[ note ] " << bp.file.filename().string() << " does not fit " << target << "'s RAM\n";
        continue;
      }
      ASSERT_TRUE(bench.is_object()) << plan << " " << target;
      ASSERT_EQ(bench["_status"], 0) << plan << " " << target << ": " << bench["_stderr"];
      const nlohmann::json events =
          runJson(exe + " bench " + shellQuote(plan) + " --scenario " + shellQuote(scenarios.back()) + common + " --events");
      ASSERT_TRUE(events.is_object() && events["_status"] == 0) << plan << " " << target;
      const uint64_t maxCycles = bench["net_cycles"]["max"].get<uint64_t>();
      const uint32_t maxStack = std::max(bench["stack_bytes"].get<uint32_t>(), events["stack_bytes"].get<uint32_t>());
      EXPECT_LE(maxCycles, cycleBound) << plan << " on " << target;
      EXPECT_LE(maxStack, stackBound) << plan << " on " << target;
      std::ostringstream line;
      line.precision(2);
      line << std::fixed << "[ tight ] " << bp.file.filename().string() << " on " << target << " (" << engine << ", ids " << width
           << ", " << bench["cycles"] << " cycles of " << scenarios.size() << " scenarios): CPU cycles bound "
           << cycleBound << ", largest measured " << maxCycles << " (x"
           << static_cast<double>(cycleBound) / static_cast<double>(std::max<uint64_t>(maxCycles, 1))
           << "); stack bound " << stackBound << " B, largest measured " << maxStack << " B (x"
           << static_cast<double>(stackBound) / static_cast<double>(std::max<uint32_t>(maxStack, 1)) << ")\n";
      std::cout << line.str();
    }
    ++plansMeasured;
  }
  fs::remove_all(tmp);
  EXPECT_GE(plansMeasured, 8u);  // plans/ alone has eight
}

// Competences nested 8 deep (the most the 328P build takes), their CEs
// releasing with a sense read (GT) or without (TR), in worlds where the
// action at the bottom stays in progress and then succeeds, fails or errs:
// every level resumes and then climbs. A bound fitted on GT nests over a
// success alone was 2% short of such a plan (22 cycles a level).
TEST(CheckTarget, DeepNestsOfEveryReleaserAndOutcomeStayWithinTheBound) {
  if (!haveFirmware()) GTEST_SKIP() << "no bench firmware in " << firmwareDir() << " (built without avr-gcc)";
  const fs::path tmp = fs::temp_directory_path() / ("instinct_check_deep_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  const std::string exe = shellQuote(INSTINCT_EXE);
  const fs::path scn = tmp / "outcomes.scn";
  std::ofstream(scn) << "action 1 P\ncycle 2\naction 1 S\ncycle 1\naction 1 P\ncycle 2\naction 1 F\ncycle 1\n"
                        "action 1 P\ncycle 2\naction 1 E\ncycle 1\naction 1 S\ncycle 2\n";
  for (const char* cmp : {"2 -1000", "4 0"}) {  // GT -1000 (reads sense 3, which is 0), TR
    std::ostringstream plan;
    plan << "R I 0 0 8 8 1 1\nA D 1 100 10 0 0 4 0 0 0 0 0 0\nA A 200 1 0\n";
    for (int i = 0; i < 8; ++i) plan << "A C " << 100 + i << " 0\n";
    for (int i = 0; i < 8; ++i) plan << "A E " << 120 + i << " " << 100 + i << " " << (i < 7 ? 101 + i : 200) << " 1 0 3 " << cmp << " 0 0\n";
    const fs::path f = tmp / (std::string("deep8-") + (cmp[0] == '2' ? "gt" : "tr") + ".inst");
    std::ofstream(f) << plan.str();
    for (const char* target : kTargets) {
      SCOPED_TRACE(f.filename().string() + " on " + target);
      const std::string common =
          std::string(" --target ") + target + " --firmware " + shellQuote(firmwareDir()) + " --format json";
      const nlohmann::json check = runJson(exe + " check " + shellQuote(f.string()) + common);
      ASSERT_TRUE(check.is_object() && check["target"].is_object());
      ASSERT_TRUE(check["target"]["error"].is_null()) << check["target"]["error"];
      const nlohmann::json bench = runJson(exe + " bench " + shellQuote(f.string()) + " --scenario " +
                                           shellQuote(scn.string()) + common);
      ASSERT_TRUE(bench.is_object());
      ASSERT_EQ(bench["_status"], 0) << bench["_stderr"];
      EXPECT_LE(bench["net_cycles"]["max"].get<uint64_t>(), check["target"]["cycles"].get<uint64_t>());
    }
  }
  fs::remove_all(tmp);
}

// A plan nested deeper than a part's firmware keeps a path for (12 > 8 on
// the 328P) is an error for that part, with the reason, and none for the
// 2560 (16), whose firmware runs it.
TEST(CheckTarget, APlanTooDeepForThePartIsAnErrorThereOnly) {
  if (!haveFirmware()) GTEST_SKIP() << "no bench firmware in " << firmwareDir() << " (built without avr-gcc)";
  const std::string plan = std::string(INSTINCT_SOURCE_DIR) + "/firmware/plans/deep12.inst";
  for (const char* target : kTargets) {
    SCOPED_TRACE(target);
    const nlohmann::json j = runJson(shellQuote(INSTINCT_EXE) + " check " + shellQuote(plan) + " --target " + target +
                                     " --firmware " + shellQuote(firmwareDir()) + " --format json --worlds 0");
    ASSERT_TRUE(j.is_object());
    const bool deep = std::any_of(j["findings"].begin(), j["findings"].end(), [](const nlohmann::json& f) {
      return f["rule"] == "E119" && f["message"].get<std::string>().find("nests 12") != std::string::npos &&
             f["message"].get<std::string>().find("firmware's 8") != std::string::npos;
    });
    if (std::string(target) == "atmega328p") {
      EXPECT_TRUE(deep) << j["findings"].dump();
      EXPECT_EQ(j["_status"], 2);
    } else {
      EXPECT_FALSE(deep) << j["findings"].dump();
      EXPECT_EQ(j["_status"], 0);
    }
  }
}

TEST(CheckTarget, ABrokenStackFileIsRefusedNotGuessed) {
  if (!haveFirmware()) GTEST_SKIP() << "no bench firmware in " << firmwareDir() << " (built without avr-gcc)";
  // A firmware folder whose ELF has no .su beside it: the stack bound is
  // refused with the reason, and the check fails (exit 2).
  const fs::path tmp = fs::temp_directory_path() / ("instinct_check_target_nosu_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  fs::copy_file(firmwareDir() + "/bench-ram-id8-atmega2560.elf", tmp / "bench-ram-id8-atmega2560.elf");
  const test::ShellResult r =
      runShell(shellQuote(INSTINCT_EXE) + " check " + shellQuote(std::string(INSTINCT_PLANS) + "/latching.inst") +
               " --target atmega2560 --firmware " + shellQuote(tmp.string()));
  fs::remove_all(tmp);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("-fstack-usage"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("no stack bound"), std::string::npos) << r.out;
}

}  // namespace
