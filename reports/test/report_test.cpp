// instinct_report's logic without the firmware: reading inputs (errors name
// the file and the field), the gate's comparison and budget rewrite, the
// exponent fit and the SVG charts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "format.h"
#include "gate.h"
#include "json_file.h"
#include "svg.h"

namespace fs = std::filesystem;
using namespace instinct::report;

namespace {

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/instinct_report_XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  // The message of the InputError f throws ("" if none).
  template <class F>
  static std::string errorOf(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* const kBudget = R"({
  "schema": "instinct-budget/1",
  "margin_percent": 2,
  "entries": [
    {"plan": "{shared}/r5/Plan6.inst", "scenarios": ["a.scn", "b.scn"], "target": "atmega2560",
     "engine": "core", "ids": 8,
     "budget": {"net_cycles_median": 1000, "net_cycles_max": 5000, "stack_bytes": 100,
                "plan_ram_bytes": 1300, "static_ram_bytes": 400, "flash_bytes": 13000,
                "trace_matches_host": true}},
    {"plan": "plans/latching.inst", "scenarios": ["plans/latching.scenario"], "target": "atmega328p",
     "engine": "image", "ids": 16, "budget": {"stack_bytes": 50}}
  ]
})";

json figures(double median, double stack, bool trace) {
  return {{"net_cycles_median", median}, {"net_cycles_max", 4000},     {"stack_bytes", stack},
          {"plan_ram_bytes", 1280},      {"static_ram_bytes", 369},    {"flash_bytes", 12984},
          {"trace_matches_host", trace}};
}

std::vector<EntryFigures> fresh(double median, double stack, bool trace, double latchingStack = 40) {
  EntryFigures a;
  a.label = "r5/Plan6 atmega2560 core ids8";
  a.ok = trace;
  a.values = figures(median, stack, trace);
  EntryFigures b;
  b.label = "plans/latching atmega328p image ids16";
  b.ok = true;
  b.values = figures(300, latchingStack, true);
  return {a, b};
}

// --- inputs -------------------------------------------------------------------------

TEST_F(Files, AMissingFileIsNamed) {
  const std::string p = (dir_ / "nothing.json").string();
  EXPECT_EQ(errorOf([&] { readJsonFile(p); }), p + ": cannot be read (missing?)");
}

TEST_F(Files, MalformedJsonIsNamed) {
  const std::string p = file("bad.json", "{\"schema\": ");
  const std::string e = errorOf([&] { readBudget(p); });
  EXPECT_EQ(e.rfind(p + ": not valid JSON", 0), 0u) << e;
}

TEST_F(Files, ABudgetFieldOfTheWrongTypeIsNamed) {
  std::string text = kBudget;
  text.replace(text.find("\"stack_bytes\": 100"), 18, "\"stack_bytes\": \"lots\"");
  const std::string p = file("b.json", text);
  EXPECT_EQ(errorOf([&] { readBudget(p); }),
            p + ": field 'entries[0].budget.stack_bytes': expected a number, got \"lots\"");
}

TEST_F(Files, BudgetMistakesAreNamed) {
  struct Case {
    std::string from, to, field, what;
  };
  const Case cases[] = {
      {"\"ids\": 8", "\"ids\": 12", "entries[0].ids", "expected 8 or 16"},
      {"\"target\": \"atmega2560\"", "\"target\": \"host\"", "entries[0].target", "host figures are wall-clock"},
      {"\"engine\": \"core\"", "\"engine\": \"rom\"", "entries[0].engine", "expected core or image"},
      {"\"trace_matches_host\": true", "\"trace_matches_host\": false", "entries[0].budget.trace_matches_host",
       "must be true"},
      {"\"flash_bytes\"", "\"flash_kb\"", "entries[0].budget.flash_kb", "not a figure the gate knows"},
      {"\"scenarios\": [\"a.scn\", \"b.scn\"]", "\"scenarios\": []", "entries[0].scenarios", "at least one"},
      {"\"plan\": \"plans/latching.inst\",", "", "entries[1].plan", "missing"},
      {"instinct-budget/1", "instinct-budget/0", "schema", "expected \"instinct-budget/1\""},
  };
  for (const Case& c : cases) {
    std::string text = kBudget;
    ASSERT_NE(text.find(c.from), std::string::npos) << c.from;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const std::string p = file("b.json", text);
    const std::string e = errorOf([&] { readBudget(p); });
    EXPECT_EQ(e.rfind(p + ": field '" + c.field + "': ", 0), 0u) << e;
    EXPECT_NE(e.find(c.what), std::string::npos) << e;
  }
}

TEST_F(Files, TwoEntriesOfOneRunNeedANAme) {
  std::string text = kBudget;
  text.replace(text.find("plans/latching.inst"), 19, "{shared}/r5/Plan6.inst");
  text.replace(text.find("atmega328p"), 10, "atmega2560");
  text.replace(text.find("\"image\", \"ids\": 16"), 18, "\"core\", \"ids\": 8");
  const std::string e = errorOf([&] { readBudget(file("b.json", text)); });
  EXPECT_NE(e.find("a second entry for r5/Plan6 atmega2560 core ids8"), std::string::npos) << e;
}

TEST_F(Files, PathsAndLabels) {
  const Budget b = readBudget(file("b.json", kBudget));
  ASSERT_EQ(b.entries.size(), 2u);
  EXPECT_EQ(b.entries[0].label, "r5/Plan6 atmega2560 core ids8");
  EXPECT_EQ(b.entries[1].label, "plans/latching atmega328p image ids16");
  const Roots roots{"/p", "/c"};
  const BenchSpec s = b.entries[0].spec(roots);
  EXPECT_EQ(s.plan, "/c/r5/Plan6.inst");
  EXPECT_EQ(s.scenarios, (std::vector<std::string>{"/p/a.scn", "/p/b.scn"}));
  EXPECT_EQ(s.command("instinct"),
            (std::vector<std::string>{"instinct", "bench", "/c/r5/Plan6.inst", "--scenario", "/p/a.scn", "--scenario",
                                      "/p/b.scn", "--target", "atmega2560", "--engine", "core", "--ids", "8",
                                      "--format", "json"}));
  EXPECT_TRUE(roots.inCorpus(b.entries[0].plan));
  EXPECT_FALSE(roots.inCorpus(b.entries[1].plan));
}

TEST_F(Files, FiguresFileErrorsAreNamed) {
  const std::string p = file("f.json", R"({"schema": "instinct-gate-figures/1", "entries": [{"label": "x"}]})");
  EXPECT_EQ(errorOf([&] { readFigures(p); }), p + ": field 'entries[0].skipped': missing");
}

// --- the gate -------------------------------------------------------------------------

TEST_F(Files, WithinTheBudgetPasses) {
  const Budget b = readBudget(file("b.json", kBudget));
  const GateResult r = compare(b, fresh(1000, 100, true));  // equal to the budget: within
  EXPECT_TRUE(r.passed());
  EXPECT_EQ(r.entries, 2u);
  EXPECT_EQ(r.figures, 8u);
  EXPECT_NE(gateText(r, b).find("gate: PASSED: 8 figures of 2 runs"), std::string::npos) << gateText(r, b);
}

TEST_F(Files, EachFigureOverTheBudgetIsPrintedWithBudgetAndValue) {
  const Budget b = readBudget(file("b.json", kBudget));
  const GateResult r = compare(b, fresh(1001, 120, true, 51));
  ASSERT_EQ(r.exceeded.size(), 3u);
  EXPECT_EQ(r.exceeded[0].line(), "r5/Plan6 atmega2560 core ids8: net_cycles_median, budget 1000, value 1001 (+0.1%)");
  EXPECT_EQ(r.exceeded[1].line(), "r5/Plan6 atmega2560 core ids8: stack_bytes, budget 100, value 120 (+20.0%)");
  EXPECT_EQ(r.exceeded[2].line(), "plans/latching atmega328p image ids16: stack_bytes, budget 50, value 51 (+2.0%)");
  const std::string text = gateText(r, b);
  EXPECT_NE(text.find("gate: FAILED: 3 figures over"), std::string::npos) << text;
  EXPECT_NE(text.find("(figure, budget, value)"), std::string::npos) << text;
}

TEST_F(Files, ATraceThatDiffersFails) {
  const Budget b = readBudget(file("b.json", kBudget));
  const GateResult r = compare(b, fresh(900, 90, false));
  ASSERT_EQ(r.exceeded.size(), 1u);
  EXPECT_EQ(r.exceeded[0].line(), "r5/Plan6 atmega2560 core ids8: trace_matches_host, budget true, value false");
}

TEST_F(Files, ARunThatFailsOrIsMissingFails) {
  const Budget b = readBudget(file("b.json", kBudget));
  std::vector<EntryFigures> f = fresh(900, 90, true);
  f[1].ok = false;
  f[1].values = gatedValues(nullptr);
  f[1].error = "the plan needs 1774 bytes of RAM";
  GateResult r = compare(b, f);
  ASSERT_EQ(r.exceeded.size(), 1u);
  EXPECT_EQ(r.exceeded[0].line(),
            "plans/latching atmega328p image ids16: run, budget \"succeeds\", value \"failed\" (the plan needs 1774 "
            "bytes of RAM)");
  f.pop_back();
  r = compare(b, f);
  ASSERT_EQ(r.exceeded.size(), 1u);
  EXPECT_NE(r.exceeded[0].line().find("no figures for this entry"), std::string::npos);
}

TEST_F(Files, AnEntryOfTheAbsentCorpusIsSkippedSayingSo) {
  const Budget b = readBudget(file("b.json", kBudget));
  std::vector<EntryFigures> f = fresh(5000, 500, true);
  f[0].skipped = true;
  f[0].error = "/c/r5/Plan6.inst is absent";
  const GateResult r = compare(b, f);
  EXPECT_TRUE(r.passed());
  EXPECT_NE(gateText(r, b).find("gate: skipped r5/Plan6 atmega2560 core ids8 (/c/r5/Plan6.inst is absent)"),
            std::string::npos);
}

TEST(Budget, MarginsRoundAwayFromTheValue) {
  EXPECT_EQ(applyMargin(100, 2), 102);
  EXPECT_EQ(applyMargin(1807, 2), 1844);  // 1843.14 up
  EXPECT_EQ(applyMargin(125, 2), 128);    // 127.5 up
  EXPECT_EQ(applyMargin(0, 2), 0);
  EXPECT_EQ(applyMargin(1807, -10), 1626);
  EXPECT_EQ(applyMargin(5, -1), 4);  // always below the value
}

TEST_F(Files, TheBudgetIsRewrittenFromTheFigures) {
  const Budget b = readBudget(file("b.json", kBudget));
  const json out = rewriteBudget(b, fresh(1807, 125, true), 2, "2025-01-01");
  EXPECT_EQ(out["updated"], "2025-01-01");
  EXPECT_EQ(out["entries"][0]["budget"]["net_cycles_median"], 1844);
  EXPECT_EQ(out["entries"][0]["budget"]["stack_bytes"], 128);
  EXPECT_EQ(out["entries"][0]["budget"]["trace_matches_host"], true);
  EXPECT_EQ(out["entries"][0]["measured"]["stack_bytes"], 125);
  EXPECT_EQ(out["entries"][1]["budget"]["flash_bytes"], 13244);  // every figure, also those left out before
  EXPECT_EQ(out["entries"][1]["plan"], "plans/latching.inst");
  // It reads back, and the figures it came from pass it.
  const Budget again = readBudget(file("again.json", out.dump(2)));
  EXPECT_TRUE(compare(again, fresh(1807, 125, true)).passed());
  // A lowered budget fails on every figure that is not 0.
  const json lowered = rewriteBudget(b, fresh(1807, 125, true), -10, "x");
  EXPECT_EQ(compare(readBudget(file("low.json", lowered.dump())), fresh(1807, 125, true)).exceeded.size(), 12u);
}

TEST_F(Files, ABudgetIsNeverSetFromAFailingRun) {
  const Budget b = readBudget(file("b.json", kBudget));
  const std::string e = errorOf([&] { rewriteBudget(b, fresh(1807, 125, false), 2, "x"); });
  EXPECT_NE(e.find("entry r5/Plan6 atmega2560 core ids8: its run failed"), std::string::npos) << e;
}

TEST(GatedValues, AreTakenFromTheBenchOutput) {
  const json bench = {{"net_cycles", {{"min", 1}, {"median", 1807}, {"max", 7707}}},
                      {"stack_bytes", 125},
                      {"plan_ram_bytes", 1280},
                      {"static_ram_bytes", 369},
                      {"flash_bytes", nullptr},
                      {"load_cycles", 315000},
                      {"trace_matches_host", true}};
  const json v = gatedValues(bench);
  EXPECT_EQ(v["net_cycles_median"], 1807);
  EXPECT_EQ(v["load_cycles"], 315000);
  EXPECT_EQ(v["net_cycles_max"], 7707);
  EXPECT_TRUE(v["flash_bytes"].is_null());
  EXPECT_EQ(v["trace_matches_host"], true);
  EXPECT_EQ(v.size(), gatedFigures().size());
}

// --- charts ---------------------------------------------------------------------------

TEST(Fit, TheExponentOfAPowerLaw) {
  std::vector<Point> p;
  for (double x : {11.0, 30.0, 100.0, 300.0, 1000.0, 6500.0}) p.push_back({x, 7 * x});
  EXPECT_NEAR(fitExponent(p), 1.0, 1e-9);
  for (Point& q : p) q.y = 60;
  EXPECT_NEAR(fitExponent(p), 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(fitExponent({{10, 5}})));
  EXPECT_TRUE(std::isnan(fitExponent({{10, 5}, {10, 6}})));
}

// A cost linear in drives with a fixed part, like the worst-case sweep: over
// every size it fits well under 1, from 100 drives near 1; a quadratic cost
// fits near 2 either way.
TEST(Fit, FromAMinimumLeavesOutTheFixedPart) {
  std::vector<Point> linear, quadratic;
  for (double x : {11.0, 30.0, 100.0, 300.0, 1000.0, 3000.0, 6500.0}) {
    linear.push_back({x, 30 + 3 * x});
    quadratic.push_back({x, 30 + 3 * x * x});
  }
  EXPECT_LT(fitExponent(linear), 0.93);
  EXPECT_NEAR(fitExponent(linear, 100), 1.0, 0.05);
  EXPECT_NEAR(fitExponent(quadratic, 100), 2.0, 0.05);
  EXPECT_TRUE(std::isnan(fitExponent(linear, 5000)));  // one point left
}

TEST(Ticks, AreRoundAndCoverTheMaximum) {
  EXPECT_EQ(niceTicks(7707), (std::vector<double>{0, 2000, 4000, 6000, 8000}));
  EXPECT_EQ(niceTicks(10), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(niceTicks(0).back(), 1);
}

TEST(Format, Numbers) {
  EXPECT_EQ(fmtNum(12984), "12,984");
  EXPECT_EQ(fmtNum(1807.46, 1), "1,807.5");
  EXPECT_EQ(fmtNum(-1234567), "-1,234,567");
  EXPECT_EQ(fmtNum(-0.01, 1), "0.0");
  EXPECT_EQ(fmtNum(std::nan("")), "-");
  EXPECT_EQ(fmtShort(65000), "65k");
  EXPECT_EQ(fmtShort(1500000), "1.5M");
  EXPECT_EQ(fmtShort(100), "100");
  EXPECT_EQ(xmlEscape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
}

TEST(Svg, ABarChartHasAxesBarsLegendAndTargetLines) {
  BarChart c;
  c.title = "cycles & more";
  c.yLabel = "cycles";
  c.categories = {"plans/a", "r5/Plan6"};
  c.series = {{"median", {100, 1807}}, {"max", {std::nan(""), 7707}}};
  c.lines = {{600, "target ≤ 600"}};
  const std::string s = barChartSvg(c);
  EXPECT_EQ(s.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  EXPECT_NE(s.find("cycles &amp; more"), std::string::npos);
  EXPECT_NE(s.find(">8,000</text>"), std::string::npos);  // the top tick
  EXPECT_NE(s.find("r5/Plan6, max: 7,707"), std::string::npos);
  EXPECT_EQ(s.find("plans/a, max"), std::string::npos);  // NaN: no bar
  EXPECT_NE(s.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(s.find(">target ≤ 600</text>"), std::string::npos);
  EXPECT_NE(s.find(">median</text>"), std::string::npos);  // the legend
}

TEST(Svg, ALogLogChartHasDecadeTicks) {
  LogLogChart c;
  c.title = "ns";
  c.xLabel = "elements";
  c.yLabel = "ns";
  c.series = {{"path", {{118, 63.7}, {65000, 60.3}}, true}, {"worst", {{118, 151}, {65000, 53475}}, true},
              {"2016", {{60000, 40000}}, false}};
  const std::string s = logLogChartSvg(c);
  for (const char* tick : {">100</text>", ">1k</text>", ">100k</text>", ">10</text>"})
    EXPECT_NE(s.find(tick), std::string::npos) << tick;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n') > 50, true);
  EXPECT_NE(s.find("<polyline"), std::string::npos);
  EXPECT_NE(s.find("worst: 65,000, 53,475.0"), std::string::npos);
}

}  // namespace
