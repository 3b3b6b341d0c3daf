// SPEC §13: the canonical trace and scenarios; and §2: data bits above the
// status travel up unchanged (seen through a trace target whose world adds
// data bits to every action result).
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Runs a scenario on a host planner, but the world's action results get
// data bits (data[actionID] << 2); every raw runPlan result is recorded.
template <class Id>
class DataBitsTarget : public host::TraceTarget {
 public:
  explicit DataBitsTarget(host::HostPlanner<Id>& p) : p_(p) {}
  std::map<uint16_t, uint8_t> data;
  std::vector<Status> results;

  void setEnv(const Env& env) override {
    inner_ = env;
    if (!env.executeAction) {
      p_.setEnv(env);
      return;
    }
    Env e;
    e.context = this;
    e.readSense = [](void* c, uint16_t id) -> int16_t {
      auto& t = *static_cast<DataBitsTarget*>(c);
      return t.inner_.readSense(t.inner_.context, id);
    };
    e.executeAction = [](void* c, uint16_t id, int16_t value, bool check) -> Status {
      auto& t = *static_cast<DataBitsTarget*>(c);
      const Status s = t.inner_.executeAction(t.inner_.context, id, value, check);
      const auto it = t.data.find(id);
      return it == t.data.end() ? s : withData(s, it->second);
    };
    p_.setEnv(e);
  }
  void setEventMonitor(const Monitor* m) override {
    p_.attachMonitor(m);
    p_.setGlobalMonitorFlags(m ? kAllEvents : 0);
  }
  Status runPlan() override {
    const Status r = p_.runPlan();
    results.push_back(r);
    return r;
  }
  void processTimers(uint16_t t) override { p_.processTimers(t); }

 private:
  host::HostPlanner<Id>& p_;
  Env inner_;
};

struct DataRun {
  std::vector<std::string> trace;
  std::vector<Status> results;
};

// The trace and raw results of `scenario` on `planText`, actions returning
// data bits as given.
DataRun runWithData(const std::string& planText, const std::string& scenario,
                    const std::map<uint16_t, uint8_t>& data) {
  DataRun out;
  Loaded<> l(planText);
  host::Scenario s;
  host::Diagnostics d;
  EXPECT_TRUE(host::parseScenario(scenario, "test.scenario", 8, s, d));
  DataBitsTarget<uint8_t> target(l.host);
  target.data = data;
  host::runScenario(target, s, host::TraceOptions(), [&](const std::string& x) { out.trace.push_back(x); });
  out.results = target.results;
  return out;
}

// Drive 1 (TR, senseID 99) -> `child`, and Actions 11..19 (actionIDs 1..9).
std::string withChild(const std::string& child, const std::string& body) {
  std::string s = "A D 1 " + child + " 1 0 99 4 0 0 0 0 0 0\n" + body;
  for (int k = 1; k <= 9; ++k) s += "A A " + std::to_string(10 + k) + " " + std::to_string(k) + " 0\n";
  return plan(s);
}

}  // namespace

// ---- Trace format ----------------------------------------------------------

TEST(Trace_Format, CycleSenseActionAndResultLines) {
  const std::string p = plan(
      "A D 1 10 1 0 4 2 -3 0 0 0 0 0\n"
      "A A 10 7 -12\n");
  auto t = trace(p, R"(
    sense 4 -2
    action 7 P
    cycle
    action 7 E
    cycle
    sense 4 -3
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 4 -2
    action 7 -12 0 -> P
    result P
    cycle 2
    sense 4 -2
    action 7 -12 1 -> E
    result E
    cycle 3
    sense 4 -3
    result F
  )");
}

TEST(Trace_Format, CyclesNumberedFromOneAcrossTheWholeScenario) {
  const std::string p = plan("A D 1 10 1 0 4 4 0 0 0 0 0 0\nA A 10 7 0\n");
  auto t = trace(p, R"(
    cycle 2     # two cycles
    cycle 0     # none
    timers 5
    cycle
    cycle 3
  )");
  EXPECT_TRACE(only(t, {"cycle"}), R"(
    cycle 1
    cycle 2
    cycle 3
    cycle 4
    cycle 5
    cycle 6
  )");
  EXPECT_EQ(t.size(), 6u * 3u);
}

TEST(Trace_Scenario, DefaultsAreSenseZeroAndActionSuccessAndDirectivesPersist) {
  // Drive 1 (TR) -> AP 30 (actions 1, 2, 3). Action 2 fails until told
  // otherwise; the others succeed by default.
  const std::string p = withChild("30",
      "A P 30\nA L 31 30 11 1\nA L 32 30 12 2\nA L 33 30 13 3\n");
  auto t2 = trace(p, R"(
    action 2 F
    cycle 3
    action 2 S
    cycle 2
  )");
  EXPECT_TRACE(t2, R"(
    cycle 1
    action 1 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> F
    result F
    cycle 3
    action 1 0 0 -> S
    result P
    cycle 4
    action 2 0 0 -> S
    result P
    cycle 5
    action 3 0 0 -> S
    result S
  )");
}

TEST(Trace_Scenario, TimersCallsProcessTimersWithoutALine) {
  // Interval 4: the drive runs again only after timers 4.
  const std::string p = plan("A D 1 10 1 4 4 4 0 0 0 0 0 0\nA A 10 7 0\n");
  auto t = trace(p, R"(
    cycle
    timers 3
    cycle
    timers 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 7 0 0 -> S
    result S
    cycle 2
    result F
    cycle 3
    action 7 0 0 -> S
    result S
  )");
}

TEST(Trace_Scenario, BadDirectiveIsReportedWithItsLineAndNothingRuns) {
  host::Scenario s;
  host::Diagnostics d;
  EXPECT_FALSE(host::parseScenario("cycle\n\n# fine\nsense 1\ncycle\n", "x.scenario", 8, s, d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].line, 4);
  host::Diagnostics d2;
  EXPECT_FALSE(host::parseScenario("action 1 X\n", "x.scenario", 8, s, d2));
  host::Diagnostics d3;
  EXPECT_FALSE(host::parseScenario("sense 300 1\n", "x.scenario", 8, s, d3));
  host::Diagnostics d4;
  EXPECT_TRUE(host::parseScenario("sense 300 1\n", "x.scenario", 16, s, d4));
}

TEST(Trace_Scenario, SixteenBitIds) {
  const std::string p = plan(
      "A D 40000 30000 1 0 1000 0 -5 0 0 0 0 0\n"
      "A A 30000 50000 5\n");
  auto t = trace<uint16_t>(p, R"(
    sense 1000 -5
    action 50000 P
    cycle 2
  )", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1000 -5
    event sense 1000 -5
    event executed 40000
    event executed 30000
    action 50000 5 0 -> P
    event in-progress 30000
    event in-progress 40000
    result P
    cycle 2
    sense 1000 -5
    event sense 1000 -5
    event executed 40000
    event executed 30000
    action 50000 5 1 -> P
    event in-progress 30000
    event in-progress 40000
    result P
  )");
}

// ---- Events ------------------------------------------------------------------

TEST(Trace_Events, NoEventLinesWhenEventsAreOff) {
  const std::string p = withChild("20", "A C 20 0\nA E 21 20 11 1 0 2 0 0 0 0\n");
  auto t = trace(p, "cycle\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 2 0
    action 1 0 0 -> S
    result S
  )");
}

TEST(Trace_Events, SenseEventRightAfterItsSenseLine) {
  const std::string p = withChild("20",
      "A C 20 0\n"
      "A E 21 20 11 2 0 2 0 5 0 0\n"
      "A E 22 20 12 1 0 3 1 5 0 0\n");
  auto t = trace(p, "sense 2 4\nsense 3 4\ncycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    sense 2 4
    event sense 2 4
    sense 3 4
    event sense 3 4
    event executed 22
    event executed 12
    action 2 0 0 -> S
    event success 12
    event success 22
    event in-progress 20
    event in-progress 1
    result P
  )");
}

TEST(Trace_Events, TrAndFlGiveASenseEventWithTheStoredIdAndNoSenseLine) {
  // The drive's releaser is TR on senseID 99; CE 21 is FL on senseID 77,
  // CE 22 TR on senseID 78 (values ignored).
  const std::string p = withChild("20",
      "A C 20 0\n"
      "A E 21 20 11 2 0 77 5 123 0 0\n"
      "A E 22 20 12 1 0 78 4 -9 0 0\n");
  auto t = trace(p, "sense 77 5\nsense 78 5\nsense 99 5\ncycle\n", true);
  EXPECT_TRACE(only(t, {"sense", "event sense"}), R"(
    event sense 99 0
    event sense 77 0
    event sense 78 0
  )");
}

TEST(Trace_Events, AllSixEventNames) {
  // One cycle each: success, fail, in-progress, error; sense and executed
  // in every cycle.
  const std::string p = plan("A D 1 10 1 0 1 1 5 0 0 0 0 0\nA A 10 2 0\n");
  auto t = trace(p, R"(
    cycle
    action 2 F
    cycle
    action 2 P
    cycle
    action 2 E
    cycle
  )", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    event sense 1 0
    event executed 1
    event executed 10
    action 2 0 0 -> S
    event success 10
    event success 1
    result S
    cycle 2
    sense 1 0
    event sense 1 0
    event executed 1
    event executed 10
    action 2 0 0 -> F
    event fail 10
    event fail 1
    result F
    cycle 3
    sense 1 0
    event sense 1 0
    event executed 1
    event executed 10
    action 2 0 0 -> P
    event in-progress 10
    event in-progress 1
    result P
    cycle 4
    sense 1 0
    event sense 1 0
    event executed 1
    event executed 10
    action 2 0 1 -> E
    event error 10
    event error 1
    result E
  )");
}

TEST(Trace_Events, EventsOnAndOffGiveTheSameCalls) {
  const std::string p = withChild("20",
      "A C 20 1\n"
      "A E 21 20 11 2 1 2 2 0 1 3\n"
      "A E 22 20 30 2 0 3 3 10 2 4\n"
      "A E 23 20 12 1 0 4 0 0 0 0\n"
      "A P 30\nA L 31 30 13 1\nA L 32 30 14 2\n");
  const char* scenario = R"(
    sense 2 1
    action 1 F
    cycle 3
    sense 2 0
    sense 3 5
    cycle 4
    action 3 P
    cycle 2
  )";
  auto off = trace(p, scenario);
  auto on = trace(p, scenario, true);
  std::vector<std::string> onWithoutEvents;
  for (const auto& l : on)
    if (l.rfind("event ", 0) != 0) onWithoutEvents.push_back(l);
  EXPECT_EQ(joined(off), joined(onWithoutEvents));
  EXPECT_GT(on.size(), off.size());
}

// ---- Data bits (§2) ------------------------------------------------------------

TEST(Trace_DataBits, ActionDataTravelsUpThroughTheDrive) {
  auto r = runWithData(withChild("11", ""), R"(
    cycle
    action 1 P
    cycle
    action 1 F
    cycle
    action 1 E
    cycle
  )", {{1, 0x3F}});
  // The trace letters show the status only.
  EXPECT_TRACE(only(r.trace, {"result"}), "result S\nresult P\nresult F\nresult E");
  ASSERT_EQ(r.results.size(), 4u);
  EXPECT_EQ(r.results[0], withData(SUCCESS, 0x3F));
  EXPECT_EQ(r.results[1], withData(IN_PROGRESS, 0x3F));
  EXPECT_EQ(r.results[2], withData(FAIL, 0x3F));
  EXPECT_EQ(r.results[3], withData(ERROR, 0x3F));
}

TEST(Trace_DataBits, CeRetryKeepsTheData) {
  // CE 21 has retry limit 1: its FAIL becomes IN_PROGRESS with the data.
  auto r = runWithData(withChild("20", "A C 20 0\nA E 21 20 11 1 1 5 4 0 0 0\n"),
                       "action 1 F\ncycle 2\n", {{1, 9}});
  EXPECT_TRACE(only(r.trace, {"result"}), "result P\nresult F");
  EXPECT_EQ(r.results[0], withData(IN_PROGRESS, 9));
  EXPECT_EQ(r.results[1], withData(FAIL, 9));
}

TEST(Trace_DataBits, CompetenceResultsCarryTheData) {
  // AND: CE 21 (priority 1) then CE 22 (priority 2, the goal).
  auto r = runWithData(withChild("20",
                           "A C 20 0\n"
                           "A E 22 20 12 2 0 6 0 1 0 0\n"
                           "A E 21 20 11 1 0 5 4 0 0 0\n"),
                       R"(
    action 1 S
    cycle
    sense 6 1
    action 2 P
    cycle
    action 2 S
    cycle
    sense 6 0
    action 1 F
    cycle
  )", {{1, 4}, {2, 12}});
  EXPECT_TRACE(only(r.trace, {"result"}), "result P\nresult P\nresult S\nresult F");
  EXPECT_EQ(r.results[0], withData(IN_PROGRESS, 4));   // SUCCESS, next CE: IN_PROGRESS with r's data
  EXPECT_EQ(r.results[1], withData(IN_PROGRESS, 12));  // IN_PROGRESS: r
  EXPECT_EQ(r.results[2], withData(SUCCESS, 12));      // the goal: r
  EXPECT_EQ(r.results[3], withData(FAIL, 4));          // AND FAIL: r
}

TEST(Trace_DataBits, PatternResultsCarryTheData) {
  auto r = runWithData(withChild("30", "A P 30\nA L 31 30 11 1\nA L 32 30 12 2\n"), R"(
    cycle 2
    action 1 E
    cycle
  )", {{1, 1}, {2, 2}});
  EXPECT_EQ(r.results[0], withData(IN_PROGRESS, 1));
  EXPECT_EQ(r.results[1], withData(SUCCESS, 2));
  EXPECT_EQ(r.results[2], withData(ERROR, 1));
}

TEST(Trace_DataBits, OrFailDropsTheDataQuirk) {
  // SPEC §7 quirk, seen through the trace target: the bare IN_PROGRESS.
  auto r = runWithData(withChild("20",
                           "A C 20 1\n"
                           "A E 21 20 11 1 0 5 4 0 0 0\n"
                           "A E 22 20 12 1 0 6 4 0 0 0\n"),
                       "action 1 F\ncycle 2\n", {{1, 7}, {2, 3}});
  EXPECT_EQ(r.results[0], IN_PROGRESS);
  EXPECT_EQ(r.results[1], withData(SUCCESS, 3));
}
