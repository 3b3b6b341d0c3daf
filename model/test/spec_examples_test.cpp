// SPEC examples on the model alone: small plans whose traces were worked out
// by hand from the SPEC text (the comments give the reasoning, clause by
// clause), so the model is checked on its own and not only against the core.
#include "model_test_util.h"

using namespace instinct;
using namespace instinct::modeltest;

namespace {

// Room for 9 of each kind, then the body.
std::string plan(const std::string& body) { return "R I 9 9 9 9 9 9\n" + body; }

host::PlanDesc descOf(const std::string& text, int idBits = 8) {
  host::Diagnostics d;
  if (idBits == 8) {
    host::HostPlanner<uint8_t> p;
    EXPECT_TRUE(p.loadText(text, "example.inst", false, d)) << (d.empty() ? "" : d[0].str());
    return p.desc();
  }
  host::HostPlanner<uint16_t> p;
  EXPECT_TRUE(p.loadText(text, "example.inst", false, d)) << (d.empty() ? "" : d[0].str());
  return p.desc();
}

void expectTrace(const std::string& planText, const std::string& scenario, const std::string& expected,
                 bool events = false, int idBits = 8) {
  const Trace actual = modelTrace(planText, scenario, events, idBits);
  const Trace want = linesOf(expected);
  EXPECT_TRUE(actual == want) << firstDifference(want, actual, "SPEC", "model");
}

}  // namespace

// §3 steps 3-7 and §4 step 5: a GT releaser latches, then holds down to
// senseValue - hysteresis while its Drive is RUNNING; when it lets go the
// Drive stops and unlatches, so the full threshold applies again. §6: the
// action's checkForComplete stays set after the Drive is abandoned.
TEST(Model_SpecExamples, Sec3_LatchingHoldsDownToTheHysteresis) {
  const std::string p = plan(
      "A D 1 10 1 0 1 2 10 3 0 0 0 0\n"  // sense 1 GT 10, hysteresis 3
      "A A 10 7 0\n");
  expectTrace(p,
              "action 7 P\n"
              "sense 1 11\ncycle\n"   // not latched: 11 > 10 releases, latches
              "sense 1 8\ncycle\n"    // latched: 8 > 10 - 3; a poll (CHECK 1)
              "sense 1 7\ncycle\n"    // 7 > 7 is false: the Drive stops, unlatches
              "sense 1 8\ncycle\n"    // NOT_RUNNING: the full threshold, 8 > 10 false
              "sense 1 11\ncycle\n",  // runs again; the flag is still set (§6)
              R"(cycle 1
                 sense 1 11
                 action 7 0 0 -> P
                 result P
                 cycle 2
                 sense 1 8
                 action 7 0 1 -> P
                 result P
                 cycle 3
                 sense 1 7
                 result F
                 cycle 4
                 sense 1 8
                 result F
                 cycle 5
                 sense 1 11
                 action 7 0 1 -> P
                 result P)");
}

// §3 step 5 and §4 step 5: a RUNNING Drive interrupted by a higher one
// keeps its latch and, while INTERRUPTED, uses flexLatchHysteresis.
TEST(Model_SpecExamples, Sec3_InterruptedDriveUsesTheFlexLatchHysteresis) {
  const std::string p = plan(
      "A D 2 20 2 0 2 0 1 0 0 0 0 0\n"  // Drive 2: sense 2 EQ 1, priority 2
      "A D 1 10 1 0 1 3 5 1 4 0 0 0\n"  // Drive 1: sense 1 LT 5, hysteresis 1, flex 4
      "A A 10 1 0\n"
      "A A 20 2 0\n");
  expectTrace(p,
              "action 1 P\n"
              "sense 1 4\ncycle\n"               // Drive 2 not released; Drive 1 runs
              "sense 2 1\ncycle\n"               // Drive 2 runs: Drive 1 INTERRUPTED
              "sense 2 0\nsense 1 8\ncycle\n"    // latched, INTERRUPTED: 8 < 5 + 4
              "cycle\n",                         // RUNNING again: 8 < 5 + 1 is false
              R"(cycle 1
                 sense 2 0
                 sense 1 4
                 action 1 0 0 -> P
                 result P
                 cycle 2
                 sense 2 1
                 action 2 0 0 -> S
                 result S
                 cycle 3
                 sense 2 0
                 sense 1 8
                 action 1 0 1 -> P
                 result P
                 cycle 4
                 sense 2 0
                 sense 1 8
                 result F)");
}

// §3: TR and FL read nothing and emit a sense event with value 0 (no sense
// line); a bad comparator (6..255) reads its sense, emits the event, and
// counts as not released.
TEST(Model_SpecExamples, Sec3_TrueFalseAndBadComparators) {
  const std::string p = plan(
      "A D 1 10 3 0 8 5 0 0 0 0 0 0\n"   // FL on sense 8: never runs
      "A D 2 10 2 0 9 6 0 0 0 0 0 0\n"   // comparator 6 on sense 9: ERROR, not released
      "A D 3 10 1 0 7 4 0 0 0 0 0 0\n"   // TR on sense 7
      "A A 10 1 0\n");
  expectTrace(p, "sense 9 5\ncycle\n",
              R"(cycle 1
                 event sense 8 0
                 sense 9 5
                 event sense 9 5
                 event sense 7 0
                 event executed 3
                 event executed 10
                 action 1 0 0 -> S
                 event success 10
                 event success 3
                 result S)",
              true);
}

// §4 step 3: the frequency gate restarts the interval even when the
// releaser then fails, and a closed gate does not read the releaser.
TEST(Model_SpecExamples, Sec4_FrequencyGateRestartsEvenWhenTheReleaserFails) {
  const std::string p = plan(
      "A D 1 10 1 3 1 0 1 0 0 0 0 0\n"  // interval 3, sense 1 EQ 1
      "A A 10 1 0\n");
  expectTrace(p,
              "sense 1 0\ncycle\n"  // gate opens (counter 0 -> 3); released? no
              "sense 1 1\ncycle\n"  // counter 3: closed, nothing read
              "timers 2\ncycle\n"   // counter 1: closed
              "timers 1\ncycle\n",  // counter 0: open, released, runs
              R"(cycle 1
                 sense 1 0
                 result F
                 cycle 2
                 result F
                 cycle 3
                 result F
                 cycle 4
                 sense 1 1
                 action 1 0 0 -> S
                 result S)");
}

// §4 step 2: ties go by plan order (not by ID); runtime priority 0 never
// runs. §9: the first processTimers ramps at once, even with t = 0; after a
// SUCCESS a ramping Drive drops back to its priority (§4 step 5).
TEST(Model_SpecExamples, Sec4_PlanOrderBreaksTiesAndPriorityZeroNeverRuns) {
  const std::string p = plan(
      "A D 3 30 3 0 0 4 0 0 0 0 0 0\n"   // priority 3, first in plan order
      "A D 2 20 3 0 0 4 0 0 0 0 0 0\n"   // priority 3
      "A D 1 10 0 0 0 4 0 0 0 5 0 10\n"  // priority 0, ramps by 5 every 10
      "A A 10 1 0\nA A 20 2 0\nA A 30 3 0\n");
  expectTrace(p, "cycle\ntimers 0\ncycle\ncycle\n",
              R"(cycle 1
                 action 3 0 0 -> S
                 result S
                 cycle 2
                 action 1 0 0 -> S
                 result S
                 cycle 3
                 action 3 0 0 -> S
                 result S)");
}

// §4: no Drive can run: the cycle returns FAIL.
TEST(Model_SpecExamples, Sec4_NoDriveRunsTheCycleFails) {
  const std::string p = plan("A D 1 10 1 0 1 0 1 0 0 0 0 0\nA A 10 1 0\n");
  expectTrace(p, "cycle 2\n", "cycle 1\nsense 1 0\nresult F\ncycle 2\nsense 1 0\nresult F\n");
}

// §5: a CE's retries turn a FAIL into IN_PROGRESS (emitting in-progress)
// until the limit; then FAIL and retryCount back to 0.
TEST(Model_SpecExamples, Sec5_RetriesThenFail) {
  const std::string p = plan(
      "A D 1 10 1 0 5 4 0 0 0 0 0 0\n"
      "A C 10 0\n"
      "A E 11 10 21 1 2 6 4 0 0 0\n"  // retryLimit 2, TR on sense 6
      "A A 21 1 0\n");
  const std::string cycleEvents = R"(event sense 5 0
                                     event executed 1
                                     event executed 10
                                     event sense 6 0
                                     event executed 11
                                     event executed 21
                                     action 1 0 0 -> F
                                     event fail 21)";
  expectTrace(p, "action 1 F\ncycle 3\n",
              "cycle 1\n" + cycleEvents +
                  "\nevent in-progress 11\nevent in-progress 10\nevent in-progress 1\nresult P\n"
                  "cycle 2\n" +
                  cycleEvents +
                  "\nevent in-progress 11\nevent in-progress 10\nevent in-progress 1\nresult P\n"
                  "cycle 3\n" +
                  cycleEvents + "\nevent fail 11\nevent fail 10\nevent fail 1\nresult F\n",
              true);
}

// §7 AND mode: entry runs the highest released CE (lower groups are not
// looked at), then the rest of its group, one per cycle, in plan order; a
// releaser failing inside the group fails the Competence; the goal ends it.
TEST(Model_SpecExamples, Sec7_AndGroupsClimbToTheGoal) {
  const std::string p = plan(
      "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
      "A C 10 0\n"
      "A E 11 10 21 1 0 0 4 0 0 0\n"  // priority 1, TR
      "A E 12 10 22 2 0 0 4 0 0 0\n"  // priority 2, TR
      "A E 13 10 23 2 0 1 0 1 0 0\n"  // priority 2, sense 1 EQ 1
      "A E 14 10 24 3 0 2 0 1 0 0\n"  // priority 3 (the goal), sense 2 EQ 1
      "A A 21 1 0\nA A 22 2 0\nA A 23 3 0\nA A 24 4 0\n");
  expectTrace(p,
              "cycle\n"              // 14 not released; 12 runs; next: 13
              "cycle\n"              // 13 not released: AND fails
              "sense 1 1\ncycle\n"   // entry again: 12; next 13
              "cycle\n"              // 13 runs; next: 14 (NOT_RELEASED, priority 3)
              "sense 2 1\ncycle\n"   // 14 released (reset to NOT_TESTED), goal: SUCCESS
              "cycle\n",             // entry: 14 at once
              R"(cycle 1
                 sense 2 0
                 action 2 0 0 -> S
                 result P
                 cycle 2
                 sense 1 0
                 result F
                 cycle 3
                 sense 2 0
                 action 2 0 0 -> S
                 result P
                 cycle 4
                 sense 1 1
                 action 3 0 0 -> S
                 result P
                 cycle 5
                 sense 2 1
                 action 4 0 0 -> S
                 result S
                 cycle 6
                 sense 2 1
                 action 4 0 0 -> S
                 result S)");
}

// §7 OR mode: after a CE fails, the focus moves to another of its group
// (bare IN_PROGRESS); on resume the group's not-released CEs are tried again
// within the same cycle; one success moves on to the next group.
TEST(Model_SpecExamples, Sec7_OrGroupsTryTheOthers) {
  const std::string p = plan(
      "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
      "A C 10 1\n"
      "A E 11 10 21 1 0 1 0 1 0 0\n"  // priority 1, sense 1 EQ 1
      "A E 12 10 22 1 0 2 0 1 0 0\n"  // priority 1, sense 2 EQ 1
      "A E 13 10 23 1 0 0 4 0 0 0\n"  // priority 1, TR
      "A E 14 10 24 2 0 3 0 1 0 0\n"  // priority 2 (the goal), sense 3 EQ 1
      "A A 21 1 0\nA A 22 2 0\nA A 23 3 0\nA A 24 4 0\n");
  expectTrace(p,
              "action 3 F\n"
              "cycle\n"             // 14, 11, 12 not released; 13 fails: focus 11
              "cycle\n"             // 11, 12 again not released; none left: FAIL
              "sense 2 1\ncycle\n"  // 12 succeeds: focus 14
              "sense 3 1\ncycle\n", // the goal
              R"(cycle 1
                 sense 3 0
                 sense 1 0
                 sense 2 0
                 action 3 0 0 -> F
                 result P
                 cycle 2
                 sense 1 0
                 sense 2 0
                 result F
                 cycle 3
                 sense 3 0
                 sense 1 0
                 sense 2 1
                 action 2 0 0 -> S
                 result P
                 cycle 4
                 sense 3 1
                 action 4 0 0 -> S
                 result S)");
}

// §7 quirks: a priority-0 CE is never taken; a CE at priority MAX (255) is
// reached only on entry, never by the "next CE" search.
TEST(Model_SpecExamples, Sec7_PriorityZeroAndMaxQuirks) {
  const std::string p = plan(
      "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
      "A C 10 0\n"
      "A E 11 10 21 1 0 0 4 0 0 0\n"    // priority 1, TR
      "A E 12 10 22 255 0 1 0 1 0 0\n"  // priority 255, sense 1 EQ 1
      "A E 13 10 23 0 0 0 4 0 0 0\n"    // priority 0, TR: dead
      "A A 21 1 0\nA A 22 2 0\nA A 23 3 0\n");
  expectTrace(p, "cycle\nsense 1 1\ncycle\n",
              R"(cycle 1
                 sense 1 0
                 action 1 0 0 -> S
                 result S
                 cycle 2
                 sense 1 1
                 action 2 0 0 -> S
                 result S)");
}

// §8: one APE per cycle by order (plan order on a tie); the CE above is not
// re-checked while the pattern runs; an APE of order 255 is never found.
TEST(Model_SpecExamples, Sec8_PatternRunsAsAReflex) {
  const std::string p = plan(
      "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
      "A C 10 0\n"
      "A E 11 10 30 1 0 1 0 1 0 0\n"  // sense 1 EQ 1, child the pattern
      "A P 30\n"
      "A L 31 30 21 1\n"
      "A L 32 30 22 2\n"
      "A L 33 30 23 2\n"
      "A L 34 30 24 255\n"
      "A A 21 1 0\nA A 22 2 0\nA A 23 3 0\nA A 24 4 0\n");
  expectTrace(p, "sense 1 1\ncycle\nsense 1 0\ncycle 3\n",
              R"(cycle 1
                 sense 1 1
                 action 1 0 0 -> S
                 result P
                 cycle 2
                 action 2 0 0 -> S
                 result P
                 cycle 3
                 action 3 0 0 -> S
                 result S
                 cycle 4
                 sense 1 0
                 result F)");
}

// §8: a pattern with no APE it can find (every order 255) is an error.
TEST(Model_SpecExamples, Sec8_PatternWithNothingToRunIsAnError) {
  const std::string p = plan(
      "A D 5 40 1 0 0 4 0 0 0 0 0 0\n"
      "A P 40\n"
      "A L 41 40 21 255\n"
      "A A 21 1 0\n");
  expectTrace(p, "cycle\n",
              R"(cycle 1
                 event sense 0 0
                 event executed 5
                 event executed 40
                 event error 40
                 event error 5
                 result E)",
              true);
}

// §9: ramping, the urgency multiplier while latched, saturation at MAX.
TEST(Model_SpecExamples, Sec9_RampingAndUrgency) {
  model::Model m(descOf(plan(
      "A D 1 10 10 0 1 2 0 0 0 4 16 5\n"  // priority 10, +4 every 5, urgency 16/32
      "A A 10 1 0\n")));
  struct World {
    Status result = IN_PROGRESS;
  } world;
  Env env;
  env.context = &world;
  env.readSense = [](void*, uint16_t) -> int16_t { return 1; };
  env.executeAction = [](void* c, uint16_t, int16_t, bool) -> Status { return static_cast<World*>(c)->result; };
  m.setEnv(env);
  auto drive = [&] { return m.state().elements.at(1); };

  m.processTimers(0);  // the first call ramps at once: 10 + 4, not latched
  EXPECT_EQ(drive().runtimePriority, 14u);
  EXPECT_EQ(drive().rampCounter, 5u);
  m.processTimers(3);  // counter 2: no ramp
  EXPECT_EQ(drive().runtimePriority, 14u);
  EXPECT_EQ(drive().rampCounter, 2u);
  EXPECT_EQ(m.runPlan(), IN_PROGRESS);  // released (1 > 0): latched, RUNNING
  EXPECT_TRUE(drive().latched);
  m.processTimers(100);  // 14 + 4 = 18, latched: 18 + 18 * 16 / 32 = 27
  EXPECT_EQ(drive().runtimePriority, 27u);
  m.processTimers(5);  // 27 + 4 = 31; 31 + 31 * 16 / 32 = 46
  EXPECT_EQ(drive().runtimePriority, 46u);
  world.result = SUCCESS;
  EXPECT_EQ(m.runPlan(), SUCCESS);  // stops: unlatched, back to priority
  EXPECT_EQ(drive().runtimePriority, 10u);
  EXPECT_FALSE(drive().latched);
  EXPECT_EQ(drive().status, DriveStatus::NotRunning);

  m.setRuntimeDrivePriority(1, 250);
  m.processTimers(5);
  EXPECT_EQ(drive().runtimePriority, 254u);
  m.processTimers(5);  // min(MAX, 258)
  EXPECT_EQ(drive().runtimePriority, 255u);
  m.setDrivePriority(1, 7);  // leaves runtimePriority alone (§11)
  EXPECT_EQ(drive().priority, 7u);
  EXPECT_EQ(drive().runtimePriority, 255u);
  EXPECT_EQ(m.drivePriority(1), 7u);
  EXPECT_EQ(m.runtimeDrivePriority(1), 255u);
}

// §9 in the 16-bit build: MAX is 65535 and the urgency product is computed
// in unsigned 32 bits.
TEST(Model_SpecExamples, Sec9_SaturatesAt65535With16BitIds) {
  model::Model m(descOf(plan("A D 1 10 60000 0 1 4 0 0 0 1000 255 1\nA A 10 1 0\n"), 16));
  Env env;
  env.readSense = [](void*, uint16_t) -> int16_t { return 0; };
  env.executeAction = [](void*, uint16_t, int16_t, bool) -> Status { return IN_PROGRESS; };
  m.setEnv(env);
  EXPECT_EQ(m.runPlan(), IN_PROGRESS);  // TR: latched
  m.processTimers(1);                   // 61000 + 61000 * 255 / 32: saturates
  EXPECT_EQ(m.state().elements.at(1).runtimePriority, 65535u);
}

// §10: with no global flag, only the element's own flags deliver; nothing
// is delivered without a monitor; counters count regardless (§2: they wrap
// at 16 bits).
TEST(Model_SpecExamples, Sec10_ElementFlagsAndCounters) {
  model::Model m(descOf(plan("A D 1 10 1 0 3 4 0 0 0 0 0 0\nA A 10 1 0\n")));
  Trace events;
  Monitor mon;
  mon.context = &events;
  mon.onEvent = [](void* c, const MonitorEvent& e) {
    static_cast<Trace*>(c)->push_back(std::string(host::eventName(e.event)) + " " + host::kindName(e.kind) + " " +
                                      std::to_string(e.id) + " " + std::to_string(e.senseID) + " " +
                                      std::to_string(e.value));
  };
  Env env;
  env.executeAction = [](void*, uint16_t, int16_t, bool) -> Status { return SUCCESS; };
  m.setEnv(env);
  m.setMonitorFlags(10, eventBit(Event::Success));
  m.setMonitorFlags(1, eventBit(Event::Sense));
  EXPECT_EQ(m.monitorFlags(10), eventBit(Event::Success));
  EXPECT_EQ(m.runPlan(), SUCCESS);  // no monitor yet
  EXPECT_TRUE(events.empty());
  m.attachMonitor(&mon);
  EXPECT_EQ(m.runPlan(), SUCCESS);
  EXPECT_EQ(events, (Trace{"sense Drive 1 3 0", "success Action 10 0 0"}));
  m.setGlobalMonitorFlags(eventBit(Event::Executed));
  events.clear();
  EXPECT_EQ(m.runPlan(), SUCCESS);
  EXPECT_EQ(events, (Trace{"sense Drive 1 3 0", "executed Drive 1 0 0", "executed Action 10 0 0",
                           "success Action 10 0 0"}));
  m.attachMonitor(nullptr);
  for (int i = 0; i < 65536 - 3 + 2; ++i) m.runPlan();
  const host::PlanState s = m.state();
  EXPECT_EQ(s.elements.at(1).executions, 2u);  // 65538 wraps to 2
  EXPECT_EQ(s.elements.at(1).successes, 2u);
  EXPECT_EQ(s.elements.at(10).executions, 2u);
}

// §2, §5, §7, §8: data bits travel up unchanged, except the bare
// IN_PROGRESS of an OR group moving on after a failure.
TEST(Model_SpecExamples, Sec2_DataBitsTravelUp) {
  struct World {
    std::map<uint16_t, Status> results;
    std::map<uint16_t, int16_t> senses;
  } world;
  Env env;
  env.context = &world;
  env.readSense = [](void* c, uint16_t id) -> int16_t { return static_cast<World*>(c)->senses[id]; };
  env.executeAction = [](void* c, uint16_t id, int16_t, bool) -> Status {
    return static_cast<World*>(c)->results[id];
  };
  const Status data = 0x28;  // data bits, status FAIL

  // Action → Drive: unchanged.
  {
    model::Model m(descOf(plan("A D 1 10 1 0 0 4 0 0 0 0 0 0\nA A 10 1 0\n")));
    m.setEnv(env);
    world.results[1] = data | SUCCESS;
    EXPECT_EQ(m.runPlan(), data | SUCCESS);
  }
  // A CE's retry keeps them; an AND success with a next CE keeps them; an
  // OR failure moving on is bare.
  {
    model::Model m(descOf(plan(
        "A D 1 10 1 0 0 4 0 0 0 0 0 0\n"
        "A C 10 1\n"
        "A E 11 10 21 1 1 0 4 0 0 0\n"  // retryLimit 1
        "A E 12 10 22 1 0 0 4 0 0 0\n"
        "A A 21 1 0\nA A 22 2 0\n")));
    m.setEnv(env);
    world.results[1] = data | FAIL;
    EXPECT_EQ(m.runPlan(), data | IN_PROGRESS);  // the retry
    EXPECT_EQ(m.runPlan(), IN_PROGRESS);         // fails for good: bare, focus 12
    EXPECT_EQ(m.state().elements.at(10).current, 12u);
  }
  {
    model::Model m(descOf(plan(
        "A D 1 30 1 0 0 4 0 0 0 0 0 0\n"
        "A P 30\nA L 31 30 21 1\nA L 32 30 22 2\n"
        "A A 21 1 0\nA A 22 2 0\n")));
    m.setEnv(env);
    world.results[1] = data | SUCCESS;
    world.results[2] = data | SUCCESS;
    EXPECT_EQ(m.runPlan(), data | IN_PROGRESS);  // §8: next APE, r's data
    EXPECT_EQ(m.state().elements.at(31).apeState, APEState::Succeeded);
    EXPECT_EQ(m.state().elements.at(30).current, 32u);
    EXPECT_EQ(m.runPlan(), data | SUCCESS);
    EXPECT_EQ(m.state().elements.at(31).apeState, APEState::NotTested);
    EXPECT_EQ(m.state().elements.at(30).current, 0u);
  }
}

// §5: retryCount survives the end of its Competence: a CE abandoned after
// using some retries has fewer left when it next runs.
TEST(Model_SpecExamples, Sec5_RetryCountSurvivesTheCompetence) {
  const std::string p = plan(
      "A D 1 10 1 0 1 0 1 0 0 0 0 0\n"  // sense 1 EQ 1
      "A C 10 0\n"
      "A E 11 10 21 1 2 0 4 0 0 0\n"  // retryLimit 2
      "A A 21 1 0\n");
  model::Model m(descOf(p));
  int16_t sense = 1;
  Env env;
  env.context = &sense;
  env.readSense = [](void* c, uint16_t) -> int16_t { return *static_cast<int16_t*>(c); };
  env.executeAction = [](void*, uint16_t, int16_t, bool) -> Status { return FAIL; };
  m.setEnv(env);
  EXPECT_EQ(m.runPlan(), IN_PROGRESS);  // retry 1
  EXPECT_EQ(m.state().elements.at(11).retryCount, 1u);
  sense = 0;
  EXPECT_EQ(m.runPlan(), FAIL);  // the Drive stops; the CE keeps its count
  EXPECT_EQ(m.state().elements.at(11).retryCount, 1u);
  EXPECT_EQ(m.state().elements.at(10).current, 11u);  // and the Competence its focus
  sense = 1;
  EXPECT_EQ(m.runPlan(), IN_PROGRESS);  // retry 2: the last
  EXPECT_EQ(m.runPlan(), FAIL);
  EXPECT_EQ(m.state().elements.at(11).retryCount, 0u);
  EXPECT_EQ(m.state().elements.at(10).current, 0u);
}
