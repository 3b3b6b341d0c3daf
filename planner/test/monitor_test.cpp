// SPEC §10: monitoring — six events, per-element and global flags, the
// monitor's view of an event, and counters that count regardless of flags.
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Drive 1 (sense 1 GT -1000) -> Competence 20 (AND) -> CE 21 (sense 2 EQ 0)
// -> Action 10 (actionID 1). `monitorLines` follow the elements.
std::string monitored(const std::string& monitorLines) {
  return plan(
      "A D 1 20 1 0 1 2 -1000 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 0 2 0 0 0 0\n"
      "A A 10 1 0\n" + monitorLines);
}

// One cycle of that plan with every event shown; the action returns
// `result` (S F P E) with the given CHECK flag.
std::string cycleLog(const char* result, int check) {
  const std::string r = result;
  const std::string e = r == "S" ? "success" : r == "F" ? "fail" : r == "P" ? "in-progress" : "error";
  return "sense 1 0\n"
         "event sense 1 0\n"
         "event executed 1\n"
         "event executed 20\n"
         "sense 2 0\n"
         "event sense 2 0\n"
         "event executed 21\n"
         "event executed 10\n"
         "action 1 0 " + std::to_string(check) + " -> " + r + "\n"
         "event " + e + " 10\n"
         "event " + e + " 21\n"
         "event " + e + " 20\n"
         "event " + e + " 1\n";
}

// Runs four cycles (action S, F, P, E) with a monitor attached and returns
// the world's log.
template <class Id = uint8_t>
std::vector<std::string> runFour(Loaded<Id>& l, ScriptWorld& w, const Monitor* m) {
  l.core().setEnv(w.env());
  l.core().attachMonitor(m);
  for (Status s : {SUCCESS, FAIL, IN_PROGRESS, ERROR}) {
    w.results[1] = s;
    l.core().runPlan();
  }
  return w.take();
}

const char* const kEventNames[kEvents] = {"executed", "success", "in-progress", "fail", "error", "sense"};

}  // namespace

TEST(Monitor_Global, AllFlagsDeliverEveryEvent) {
  Loaded<> l(monitored("M G 1 1 1 1 1 1\n"));
  ScriptWorld w;
  const Monitor m = w.monitor();
  EXPECT_TRACE(runFour(l, w, &m), cycleLog("S", 0) + cycleLog("F", 0) + cycleLog("P", 0) + cycleLog("E", 1));
}

TEST(Monitor_Global, EachFlagDeliversOnlyItsEvent) {
  const std::vector<std::string> all =
      lines(cycleLog("S", 0) + cycleLog("F", 0) + cycleLog("P", 0) + cycleLog("E", 1));
  for (int flag = 0; flag < kEvents; ++flag) {
    SCOPED_TRACE(kEventNames[flag]);
    std::string bits;
    for (int i = 0; i < kEvents; ++i) bits += i == flag ? " 1" : " 0";
    Loaded<> l(monitored("M G" + bits + "\n"));
    ScriptWorld w;
    const Monitor m = w.monitor();
    std::vector<std::string> expected;
    for (const auto& line : all)
      if (line.rfind("event ", 0) != 0 || line.rfind(std::string("event ") + kEventNames[flag] + " ", 0) == 0)
        expected.push_back(line);
    EXPECT_EQ(joined(runFour(l, w, &m)), joined(expected));
  }
}

TEST(Monitor_Element, OneElementsFlagsDeliverOnlyItsEvents) {
  Loaded<> l(monitored("M N 21 1 1 1 1 1 1\n"));
  ScriptWorld w;
  const Monitor m = w.monitor();
  auto log = runFour(l, w, &m);
  EXPECT_TRACE(only(log, {"event"}), R"(
    event sense 2 0
    event executed 21
    event success 21
    event sense 2 0
    event executed 21
    event fail 21
    event sense 2 0
    event executed 21
    event in-progress 21
    event sense 2 0
    event executed 21
    event error 21
  )");
}

TEST(Monitor_Element, EachElementFlagSelectsItsEvent) {
  // CE 21 with only its fail flag; the action with only in-progress.
  Loaded<> l(monitored("M N 21 0 0 0 1 0 0\nM N 10 0 0 1 0 0 0\n"));
  ScriptWorld w;
  const Monitor m = w.monitor();
  EXPECT_TRACE(only(runFour(l, w, &m), {"event"}), R"(
    event fail 21
    event in-progress 10
  )");
}

TEST(Monitor_Element, SenseEventUsesTheFlagOfTheReleasersOwner) {
  // The drive's sense flag: its releaser's reads, not the CE's.
  Loaded<> l(monitored("M N 1 0 0 0 0 0 1\n"));
  ScriptWorld w;
  const Monitor m = w.monitor();
  EXPECT_TRACE(only(runFour(l, w, &m), {"event"}), R"(
    event sense 1 0
    event sense 1 0
    event sense 1 0
    event sense 1 0
  )");
}

TEST(Monitor_Element, GlobalOrElementFlag) {
  Loaded<> l(monitored("M G 1 0 0 0 0 0\nM N 20 0 1 0 0 0 0\n"));
  ScriptWorld w;
  const Monitor m = w.monitor();
  l.core().setEnv(w.env());
  l.core().attachMonitor(&m);
  l.core().runPlan();
  EXPECT_TRACE(only(w.take(), {"event"}), R"(
    event executed 1
    event executed 20
    event executed 21
    event executed 10
    event success 20
  )");
}

TEST(Monitor_Element, FlagsStayWithTheirElementWhenCesAreReordered) {
  // CE 22 (priority 1) is added before CE 21 (priority 2); the linked plan
  // holds CE 21 first. CE 21's flag (executed) and CE 22's (sense) must not
  // swap: CE 21 runs, its TR sense event is not shown, its executed is.
  const std::string p = plan(
      "A D 1 20 1 0 99 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 22 20 10 1 0 52 4 0 0 0\n"
      "A E 21 20 10 2 0 51 4 0 0 0\n"
      "A A 10 1 0\n"
      "M N 21 1 0 0 0 0 0\n"
      "M N 22 0 0 0 0 0 1\n");
  Loaded<> l(p);
  ScriptWorld w;
  const Monitor m = w.monitor();
  l.core().setEnv(w.env());
  l.core().attachMonitor(&m);
  l.core().runPlan();
  EXPECT_TRACE(only(w.take(), {"event"}), "event executed 21");
  // Set on the linked plan, the flag also lands on the right CE.
  l.command("M N 21 0 1 0 0 0 0");
  l.command("M N 22 0 0 0 0 0 0");
  l.core().runPlan();
  EXPECT_TRACE(only(w.take(), {"event"}), "event success 21");
}

TEST(Monitor_None, NothingDeliveredWithoutAMonitor) {
  Loaded<> l(monitored("M G 1 1 1 1 1 1\nM N 21 1 1 1 1 1 1\n"));
  ScriptWorld w;
  EXPECT_TRACE(runFour(l, w, nullptr), R"(
    sense 1 0
    sense 2 0
    action 1 0 0 -> S
    sense 1 0
    sense 2 0
    action 1 0 0 -> F
    sense 1 0
    sense 2 0
    action 1 0 0 -> P
    sense 1 0
    sense 2 0
    action 1 0 1 -> E
  )");
  // Attached, it gets the events; detached again, nothing.
  const Monitor m = w.monitor();
  l.core().attachMonitor(&m);
  w.results[1] = SUCCESS;
  l.core().runPlan();
  EXPECT_EQ(only(w.take(), {"event"}).size(), 10u);
  l.core().attachMonitor(nullptr);
  l.core().runPlan();
  EXPECT_TRUE(only(w.take(), {"event"}).empty());
  EXPECT_EQ(w.events.size(), 10u);
}

TEST(Monitor_None, NoFlagsNoEvents) {
  Loaded<> l(monitored(""));
  ScriptWorld w;
  const Monitor m = w.monitor();
  runFour(l, w, &m);
  EXPECT_TRUE(w.events.empty());
}

TEST(Monitor_Event, CarriesKindIdAndForSenseTheReleaserAndValue) {
  Loaded<> l(monitored("M G 1 1 1 1 1 1\n"));
  ScriptWorld w;
  w.senses[1] = 7;
  w.senses[2] = 0;
  const Monitor m = w.monitor();
  l.core().setEnv(w.env());
  l.core().attachMonitor(&m);
  l.core().runPlan();
  ASSERT_EQ(w.events.size(), 10u);
  const MonitorEvent& s1 = w.events[0];
  EXPECT_EQ(s1.event, Event::Sense);
  EXPECT_EQ(s1.kind, Kind::Drive);
  EXPECT_EQ(s1.id, 1u);
  EXPECT_EQ(s1.senseID, 1u);
  EXPECT_EQ(s1.value, 7);
  const MonitorEvent& s2 = w.events[3];
  EXPECT_EQ(s2.event, Event::Sense);
  EXPECT_EQ(s2.kind, Kind::CompetenceElement);
  EXPECT_EQ(s2.id, 21u);
  EXPECT_EQ(s2.senseID, 2u);
  EXPECT_EQ(s2.value, 0);
  struct Want {
    Event e;
    Kind k;
    uint16_t id;
  };
  const Want want[] = {
      {Event::Sense, Kind::Drive, 1},
      {Event::Executed, Kind::Drive, 1},
      {Event::Executed, Kind::Competence, 20},
      {Event::Sense, Kind::CompetenceElement, 21},
      {Event::Executed, Kind::CompetenceElement, 21},
      {Event::Executed, Kind::Action, 10},
      {Event::Success, Kind::Action, 10},
      {Event::Success, Kind::CompetenceElement, 21},
      {Event::Success, Kind::Competence, 20},
      {Event::Success, Kind::Drive, 1},
  };
  for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); ++i) {
    SCOPED_TRACE(i);
    const MonitorEvent& e = w.events[i];
    EXPECT_EQ(e.event, want[i].e);
    EXPECT_EQ(e.kind, want[i].k);
    EXPECT_EQ(e.id, want[i].id);
    // The index names the element, so the monitor can read its fields.
    ElementFields f;
    l.core().describe(e.kind, static_cast<uint8_t>(e.index), f);
    EXPECT_EQ(f.f[0], e.id);
  }
  ElementFields ce;
  l.core().describe(Kind::CompetenceElement, static_cast<uint8_t>(w.events[4].index), ce);
  EXPECT_EQ(ce.n, 10u);
  EXPECT_EQ(ce.f[1], 20u);  // parent
  EXPECT_EQ(ce.f[5], 2u);   // senseID
}

TEST(Monitor_Element, WorksWith16BitIds) {
  const std::string p = plan(
      "A D 1000 300 1 0 1 4 0 0 0 0 0 0\n"
      "A A 300 2000 0\n"
      "M N 300 1 1 0 0 0 0\n");
  Loaded<uint16_t> l(p);
  ScriptWorld w;
  const Monitor m = w.monitor();
  l.core().setEnv(w.env());
  l.core().attachMonitor(&m);
  l.core().runPlan();
  EXPECT_TRACE(w.take(), R"(
    event executed 300
    action 2000 0 0 -> S
    event success 300
  )");
}

TEST(Monitor_Counters, CountRegardlessOfFlags) {
  Loaded<> l(monitored(""));
  ScriptWorld w;
  runFour(l, w, nullptr);
  EXPECT_EQ(l.command("D C 1"), "1 4 1");
  EXPECT_EQ(l.command("D C 20"), "20 4 1");
  EXPECT_EQ(l.command("D C 21"), "21 4 1");
  EXPECT_EQ(l.command("D C 10"), "10 4 1");
  const ElementCounters c = l.counters(21);
  EXPECT_EQ(c.executions, 4u);
  EXPECT_EQ(c.successes, 1u);
}

TEST(Monitor_Counters, WrapAt16Bits) {
  Loaded<> l(plan("A D 1 10 1 0 1 4 0 0 0 0 0 0\nA A 10 1 0\n"));
  Env quiet;
  quiet.readSense = [](void*, uint16_t) -> int16_t { return 0; };
  quiet.executeAction = [](void*, uint16_t, int16_t, bool) -> Status { return SUCCESS; };
  l.core().setEnv(quiet);
  for (uint32_t i = 0; i < 65536u + 3u; ++i) l.core().runPlan();
  EXPECT_EQ(l.command("D C 10"), "10 3 3");
  EXPECT_EQ(l.command("D C 1"), "1 3 3");
}

#if INSTINCT_COUNTERS
// The 2016 planner counted an execution before its executed event and a
// success before its success event; a monitor that reads the counters (the
// Robot World's logs print them, WORLD §16.1) sees the event's own count.
TEST(Monitor_Counters, AnEventSeesItsOwnExecutionAndSuccessCounted) {
  Loaded<> l(monitored("M G 1 1 1 1 1 1\n"));
  ScriptWorld w;
  w.senses[1] = 7;
  w.senses[2] = 0;
  w.results[1] = SUCCESS;
  struct Seen {
    Planner<uint8_t>* planner;
    int cycle;
    int checked;
  } seen{&l.core(), 0, 0};
  Monitor m;
  m.context = &seen;
  m.onEvent = [](void* c, const MonitorEvent& e) {
    Seen& s = *static_cast<Seen*>(c);
    if (e.event == Event::Sense) return;
    const ElementCounters k = s.planner->counters(e.kind, static_cast<uint8_t>(e.index));
    EXPECT_EQ(k.executions, s.cycle) << "element " << e.id << ", event " << static_cast<int>(e.event);
    EXPECT_EQ(k.successes, e.event == Event::Executed ? s.cycle - 1 : s.cycle) << "element " << e.id;
    ++s.checked;
  };
  l.core().setEnv(w.env());
  l.core().attachMonitor(&m);
  for (seen.cycle = 1; seen.cycle <= 3; ++seen.cycle) EXPECT_EQ(statusOf(l.core().runPlan()), SUCCESS);
  EXPECT_EQ(seen.checked, 3 * 8);  // four elements, executed and success each
}
#endif
