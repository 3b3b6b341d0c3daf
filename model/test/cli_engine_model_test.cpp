// `instinct run --engine model`: the reference model behind the command-line
// tool prints what the core prints — plain, with --events, with --pretty
// (drive states from Model::state()), with 16-bit IDs, leniently.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Output {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class EngineModel : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/instinct_model_cli_XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  Output instinct(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = quoted(INSTINCT_EXE) + " " + args + " > " + quoted(out.string()) + " 2> " +
                            quoted(err.string()) + " < /dev/null";
    const int rc = std::system(cmd.c_str());
    Output o;
    o.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    o.out = slurp(out);
    o.err = slurp(err);
    return o;
  }

  // The same command with --engine core and --engine model: same status,
  // same stdout, same stderr.
  void expectSameOnBoth(const std::string& args) {
    const Output core = instinct(args + " --engine core");
    const Output model = instinct(args + " --engine model");
    EXPECT_EQ(core.status, 0) << args << "\n" << core.err;
    EXPECT_EQ(model.status, core.status) << args;
    EXPECT_EQ(model.out, core.out) << args;
    EXPECT_EQ(model.err, core.err) << args;
    EXPECT_FALSE(model.out.empty()) << args;
  }

  fs::path dir_;
};

std::vector<fs::path> bundledPlans() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_F(EngineModel, BundledPlansPrintTheSameAsTheCore) {
  const auto plans = bundledPlans();
  ASSERT_FALSE(plans.empty());
  for (const fs::path& plan : plans) {
    fs::path scenario = plan;
    scenario.replace_extension(".scenario");
    const std::string base = "run " + quoted(plan.string()) + " --scenario " + quoted(scenario.string());
    for (const char* extra : {"", " --events", " --pretty", " --pretty --events", " --ids 16", " --ids 16 --events"})
      expectSameOnBoth(base + extra);
  }
}

TEST_F(EngineModel, PrettyShowsTheModelsDriveStates) {
  const fs::path plan = fs::path(INSTINCT_PLANS) / "interruption.inst";
  fs::path scenario = plan;
  scenario.replace_extension(".scenario");
  const Output r = instinct("run " + quoted(plan.string()) + " --scenario " + quoted(scenario.string()) +
                            " --pretty --engine model");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("  drives:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RUNNING"), std::string::npos) << r.out;
}

TEST_F(EngineModel, RealPlansPrintTheSameAsTheCore) {
  const fs::path corpus = INSTINCT_SHARED_PLANS;
  if (!fs::is_directory(corpus)) GTEST_SKIP() << "the plan folder " << corpus.string() << " is absent";
  const std::string s = write("s.scenario",
                              "cycle 5\nsense 1 100\nsense 2 30\ncycle 5\ntimers 3\naction 1 P\ncycle 5\n"
                              "sense 3 -4\naction 1 F\ncycle 10\ntimers 10\naction 2 E\ncycle 10\n");
  for (const char* p : {"r5/Plan6.inst", "r5/Plan1.inst", "robotworld/DiaPlan3.inst"}) {
    if (!fs::exists(corpus / p)) continue;
    for (const char* extra : {"", " --events"})
      expectSameOnBoth("run " + quoted((corpus / p).string()) + " --scenario " + quoted(s) + extra);
  }
  const fs::path monitor = corpus / "robotworld/DiaMonitorPlan3.inst";
  if (fs::exists(monitor)) {
    const std::string s2 = write("m.scenario", "sense 1 500\ncycle 4\ntimers 1\ncycle 3\n");
    for (const char* extra : {"", " --events"})
      expectSameOnBoth("run " + quoted(monitor.string()) + " --scenario " + quoted(s2) + " --ids 16 --lenient" + extra);
  }
}

TEST_F(EngineModel, HelpNamesTheModelEngine) {
  const Output r = instinct("run --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("model"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("image"), std::string::npos) << r.out;
}

TEST_F(EngineModel, APlanThatDoesNotLoadRunsNothing) {
  const std::string p = write("bad.inst", "R I 0 0 0 0 1 0\nA D 1 9 1 0 0 4 0 0 0 0 0 0\n");
  const std::string s = write("s.scenario", "cycle\n");
  const Output core = instinct("run " + quoted(p) + " --scenario " + quoted(s));
  const Output model = instinct("run " + quoted(p) + " --scenario " + quoted(s) + " --engine model");
  EXPECT_NE(model.status, 0);
  EXPECT_EQ(model.out, "");
  EXPECT_EQ(model.err, core.err);
}
