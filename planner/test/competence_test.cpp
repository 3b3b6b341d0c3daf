// SPEC §7: executing a Competence — entry, resume (Drive Execution
// Optimisation), what follows a CE's result, AND and OR groups, and the
// quirks of the "next CE" searches.
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

constexpr int AND = 0, OR = 1;

// Drive 1 (TR, senseID 99) -> Competence 20 (AND or OR) with the given CE
// (and other) lines; Actions 11..19 have actionIDs 1..9, value 0.
// CE lines read "A E id 20 child priority retryLimit releaser".
std::string competence(int useOR, const std::string& ces) {
  std::string s = "A D 1 20 1 0 99 4 0 0 0 0 0 0\nA C 20 " + std::to_string(useOR) + "\n" + ces;
  for (int k = 1; k <= 9; ++k) s += "A A " + std::to_string(10 + k) + " " + std::to_string(k) + " 0\n";
  return plan(s);
}

}  // namespace

// ---- Entry ----------------------------------------------------------------

TEST(Competence_Entry, StartsAtHighestReleasedCe) {
  const std::string p = competence(AND,
      "A E 21 20 13 3 0 3 0 1 0 0\n"   // priority 3, sense 3 EQ 1
      "A E 22 20 12 2 0 2 0 0 0 0\n"   // priority 2, sense 2 EQ 0
      "A E 23 20 11 1 0 1 0 0 0 0\n");  // priority 1, sense 1 EQ 0
  EXPECT_TRACE(trace(p, "cycle\n"), R"(
    cycle 1
    sense 3 0
    sense 2 0
    action 2 0 0 -> S
    result P
  )");
}

TEST(Competence_Entry, TieGoesToFirstInPlanOrder) {
  // Priority 2 holds CE 25 and CE 22, in that plan order; the priority-1 CEs
  // are below the entry point and never run.
  const std::string p = competence(AND,
      "A E 23 20 13 1 0 51 4 0 0 0\n"
      "A E 25 20 15 2 0 52 4 0 0 0\n"
      "A E 22 20 12 2 0 53 4 0 0 0\n"
      "A E 24 20 14 1 0 54 4 0 0 0\n");
  EXPECT_TRACE(trace(p, "cycle 3\n"), R"(
    cycle 1
    action 5 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> S
    result S
    cycle 3
    action 5 0 0 -> S
    result P
  )");
}

TEST(Competence_Entry, NoReleasedCeFails) {
  const std::string p = competence(AND,
      "A E 21 20 12 2 0 2 0 1 0 0\n"
      "A E 22 20 11 1 0 1 0 1 0 0\n");
  EXPECT_TRACE(trace(p, "cycle\n", true), R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    sense 2 0
    event sense 2 0
    sense 1 0
    event sense 1 0
    event fail 20
    event fail 1
    result F
  )");
}

TEST(Competence_Quirk, PriorityZeroCeNeverTaken) {
  // CE 22 (TR) and CE 23 (released) have priority 0: entry stops before
  // them; their releasers are not even checked. Same in the 16-bit build.
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 1 0 1 0 0\n"
      "A E 22 20 12 0 0 52 4 0 0 0\n"
      "A E 23 20 13 0 0 3 0 0 0 0\n");
  const char* expected = R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    sense 1 0
    event sense 1 0
    event fail 20
    event fail 1
    result F
  )";
  EXPECT_TRACE(trace(p, "cycle\n", true), expected);
  EXPECT_TRACE(trace<uint16_t>(p, "cycle\n", true), expected);
}

TEST(Competence_Quirk, PriorityZeroCeNeverFoundAfterSuccess) {
  // After the priority-1 CE succeeds, the AND search (priority >= 1) cannot
  // reach the priority-0 CE either: the goal has succeeded.
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 0 0 52 4 0 0 0\n");
  EXPECT_TRACE(trace(p, "cycle 2\n"), R"(
    cycle 1
    action 1 0 0 -> S
    result S
    cycle 2
    action 1 0 0 -> S
    result S
  )");
}

TEST(Competence_Entry, PrioritiesAreIdWide16Bit) {
  // 16-bit: 256 is above 255; the climb goes 1 -> 255 -> 256.
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 256 0 2 0 1 0 0\n"
      "A E 23 20 13 255 0 3 0 1 0 0\n");
  auto t = trace<uint16_t>(p, R"(
    cycle
    sense 3 1
    sense 2 1
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 2 0
    sense 3 0
    action 1 0 0 -> S
    result P
    cycle 2
    sense 3 1
    action 3 0 0 -> S
    result P
    cycle 3
    sense 2 1
    action 2 0 0 -> S
    result S
  )");
}

// ---- Resume ---------------------------------------------------------------

TEST(Competence_Resume, KeepsFocusOnCurrentIgnoringHigherCes) {
  // CE 22 runs; while it is IN_PROGRESS the higher CE 21 is released but
  // not looked at (sense 2 is not read) until the climb reaches it.
  const std::string p = competence(AND,
      "A E 21 20 12 2 0 2 0 1 0 0\n"
      "A E 22 20 11 1 0 1 0 0 0 0\n");
  auto t = trace(p, R"(
    action 1 P
    cycle
    sense 2 1
    cycle
    action 1 S
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 2 0
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 0
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 0
    action 1 0 1 -> S
    result P
    cycle 4
    sense 2 1
    action 2 0 0 -> S
    result S
  )");
}

TEST(Competence_AndGroup, ResumeFailsWhenCurrentNotReleased) {
  // AND: the current CE's releaser fails, so the competence fails, although
  // its sibling CE 22 (TR) would be released. Next cycle starts afresh.
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, R"(
    action 1 P
    cycle
    sense 1 1
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    result F
    cycle 3
    sense 1 1
    action 2 0 0 -> S
    result P
  )");
}

TEST(Competence_OrGroup, TriesSiblingInSameCycleWhenReleaserFails) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 2 0 0 0 0\n");
  auto t = trace(p, R"(
    action 1 P
    cycle
    sense 1 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    sense 2 0
    action 2 0 0 -> S
    result S
  )");
}

TEST(Competence_OrGroup, ResumeSiblingMayComeBeforeCurrentInPlanOrder) {
  // Entry: CE 21 not released, CE 22 runs. On resume the NOT_RELEASED CE 21
  // is set back to NOT_TESTED, and when CE 22 is no longer released, CE 21
  // (first in plan order) is tried before CE 23.
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 2 0 0 0 0\n"
      "A E 23 20 13 1 0 3 0 0 0 0\n");
  auto t = trace(p, R"(
    sense 1 1
    action 2 P
    cycle
    sense 1 0
    sense 2 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 1
    sense 2 0
    action 2 0 0 -> P
    result P
    cycle 2
    sense 2 1
    sense 1 0
    action 1 0 0 -> S
    result S
  )");
}

TEST(Competence_OrGroup, ResumeWalksSiblingsUntilOneReleases) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 2 0 0 0 0\n"
      "A E 23 20 13 1 0 3 0 0 0 0\n");
  auto t = trace(p, R"(
    action 1 P
    cycle
    sense 1 1
    sense 2 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    sense 2 1
    sense 3 0
    action 3 0 0 -> S
    result S
  )");
}

TEST(Competence_OrGroup, ResumeFailsWhenNoSiblingReleases) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 2 0 0 0 0\n");
  auto t = trace(p, R"(
    action 1 P
    cycle
    sense 1 1
    sense 2 1
    cycle
  )", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    sense 1 0
    event sense 1 0
    event executed 21
    event executed 11
    action 1 0 0 -> P
    event in-progress 11
    event in-progress 21
    event in-progress 20
    event in-progress 1
    result P
    cycle 2
    event sense 99 0
    event executed 1
    event executed 20
    sense 1 1
    event sense 1 1
    sense 2 1
    event sense 2 1
    event fail 20
    event fail 1
    result F
  )");
}

TEST(Competence_OrGroup, FailedSiblingNotRetriedOnResume) {
  // CE 21 fails, CE 22 becomes current; when CE 22 is not released on
  // resume, the FAILED CE 21 is not a candidate: the competence fails.
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 2 0 0 0 0\n");
  auto t = trace(p, R"(
    action 1 F
    cycle
    sense 2 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> F
    result P
    cycle 2
    sense 2 1
    result F
  )");
}

TEST(Competence_Resume, RunningPatternSkipsTheCesReleaser) {
  // CE 22's child is AP 30 (two steps). While the pattern runs (its current
  // is set) CE 22 is executed without checking its releaser (sense 1).
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 30 1 0 1 0 0 0 0\n"
      "A P 30\n"
      "A L 31 30 12 1\n"
      "A L 32 30 13 2\n");
  auto t = trace(p, R"(
    cycle 2
    sense 1 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> S
    result P
    cycle 2
    sense 1 0
    action 2 0 0 -> S
    result P
    cycle 3
    action 3 0 0 -> S
    result S
  )");
}

// ---- After a CE ran: AND ---------------------------------------------------

TEST(Competence_AndGroup, WholeGroupRunsOnePerCycleInPlanOrderThenGoal) {
  const std::string p = competence(AND,
      "A E 24 20 14 2 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n"
      "A E 23 20 13 1 0 53 4 0 0 0\n");
  Loaded<> l(p);
  auto t = l.run(R"(
    cycle 3
    sense 9 1
    cycle 2
  )");
  // Cycle 5: the goal succeeded, so the competence starts again at the top.
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 9 0
    action 1 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> S
    result P
    cycle 3
    action 3 0 0 -> S
    result P
    cycle 4
    sense 9 1
    action 4 0 0 -> S
    result S
    cycle 5
    sense 9 1
    action 4 0 0 -> S
    result S
  )");
  EXPECT_EQ(l.counters(20).executions, 5u);
  EXPECT_EQ(l.counters(20).successes, 2u);
}

TEST(Competence_AndGroup, UnreleasedEarlierSiblingRunsAfterTheEntryCe) {
  // Entry skips CE 21 (not released) and runs CE 22; the rest of the group
  // in plan order is CE 21 (NOT_RELEASED counts), tried next cycle.
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, R"(
    sense 1 1
    cycle
    sense 1 0
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 1
    action 2 0 0 -> S
    result P
    cycle 2
    sense 1 0
    action 1 0 0 -> S
    result S
  )");
}

TEST(Competence_AndGroup, FailEndsTheCompetence) {
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, "action 1 F\ncycle 2\n", true);
  const char* cycle = R"(
    event sense 99 0
    event executed 1
    event executed 20
    event sense 51 0
    event executed 21
    event executed 11
    action 1 0 0 -> F
    event fail 11
    event fail 21
    event fail 20
    event fail 1
    result F
  )";
  EXPECT_TRACE(t, std::string("cycle 1\n") + cycle + "cycle 2\n" + cycle);
}

TEST(Competence_AndGroup, ErrorEndsTheCompetenceWithError) {
  const std::string p = competence(AND,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, "action 1 E\ncycle\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    event sense 51 0
    event executed 21
    event executed 11
    action 1 0 0 -> E
    event error 11
    event error 21
    event error 20
    event error 1
    result E
  )");
}

// ---- After a CE ran: OR ----------------------------------------------------

TEST(Competence_OrGroup, OneSuccessSkipsTheRestOfTheGroup) {
  const std::string p = competence(OR,
      "A E 24 20 14 2 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, R"(
    cycle
    sense 9 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 9 0
    action 1 0 0 -> S
    result P
    cycle 2
    sense 9 1
    action 4 0 0 -> S
    result S
  )");
}

TEST(Competence_OrGroup, FailTriesSiblingOnTheNextCycle) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, "action 1 F\ncycle 2\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    event sense 51 0
    event executed 21
    event executed 11
    action 1 0 0 -> F
    event fail 11
    event fail 21
    event in-progress 20
    event in-progress 1
    result P
    cycle 2
    event sense 99 0
    event executed 1
    event executed 20
    event sense 52 0
    event executed 22
    event executed 12
    action 2 0 0 -> S
    event success 12
    event success 22
    event success 20
    event success 1
    result S
  )");
}

TEST(Competence_OrGroup, ErrorTriesSiblingOnTheNextCycle) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, "action 1 E\ncycle 2\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 99 0
    event executed 1
    event executed 20
    event sense 51 0
    event executed 21
    event executed 11
    action 1 0 0 -> E
    event error 11
    event error 21
    event in-progress 20
    event in-progress 1
    result P
    cycle 2
    event sense 99 0
    event executed 1
    event executed 20
    event sense 52 0
    event executed 22
    event executed 12
    action 2 0 0 -> S
    event success 12
    event success 22
    event success 20
    event success 1
    result S
  )");
}

TEST(Competence_OrGroup, FailsWhenEveryCeOfTheGroupFailed) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, "action 1 F\naction 2 F\ncycle 3\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> F
    result P
    cycle 2
    action 2 0 0 -> F
    result F
    cycle 3
    action 1 0 0 -> F
    result P
  )");
}

TEST(Competence_OrGroup, FailDoesNotClimbToAHigherGroup) {
  // The only other CE (the goal, NOT_RELEASED) has a higher priority: the
  // OR search after FAIL wants the same priority, so the result is FAIL.
  const std::string p = competence(OR,
      "A E 24 20 14 2 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n");
  EXPECT_TRACE(trace(p, "action 1 F\ncycle\n"), R"(
    cycle 1
    sense 9 0
    action 1 0 0 -> F
    result F
  )");
}

TEST(Competence_OrGroup, FailThenUnreleasedSiblingIsTriedNextCycle) {
  // After FAIL the OR search takes NOT_RELEASED CEs too: CE 21 was not
  // released on entry; after CE 22 fails it becomes current.
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 1 0 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, R"(
    sense 1 1
    action 2 F
    cycle
    sense 1 0
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 1
    action 2 0 0 -> F
    result P
    cycle 2
    sense 1 0
    action 1 0 0 -> S
    result S
  )");
}

TEST(Competence_InProgress, InProgressCeStaysCurrentAndResultPassesUp) {
  const std::string p = competence(OR,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n");
  auto t = trace(p, "action 1 P\ncycle 3\n");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> P
    result P
    cycle 2
    action 1 0 1 -> P
    result P
    cycle 3
    action 1 0 1 -> P
    result P
  )");
}

TEST(Competence_Nested, InnerCompetenceClimbsInsideOuterCe) {
  const std::string p = competence(AND,
      "A E 21 20 40 1 0 51 4 0 0 0\n"
      "A C 40 0\n"
      "A E 41 40 11 1 0 52 4 0 0 0\n"
      "A E 42 40 12 2 0 2 0 1 0 0\n");
  auto t = trace(p, R"(
    cycle
    sense 2 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 2 0
    action 1 0 0 -> S
    result P
    cycle 2
    sense 2 1
    action 2 0 0 -> S
    result S
  )");
}

// ---- Quirks of the "next CE" searches (priority MAX) -----------------------

TEST(Competence_Quirk, MaxPriorityCeNeverNextAfterSuccess8Bit) {
  // The goal at 255 is NOT_RELEASED; after CE 21 succeeds the search never
  // finds it, so the competence succeeds at once. It is reachable on entry.
  const std::string p = competence(AND,
      "A E 24 20 14 255 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n");
  auto t = trace(p, R"(
    cycle
    sense 9 1
    cycle
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 9 0
    action 1 0 0 -> S
    result S
    cycle 2
    sense 9 1
    action 4 0 0 -> S
    result S
  )");
  // The same in OR mode.
  const std::string orPlan = competence(OR,
      "A E 24 20 14 255 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n");
  EXPECT_TRACE(trace(orPlan, "cycle\n"), "cycle 1\nsense 9 0\naction 1 0 0 -> S\nresult S");
}

TEST(Competence_Quirk, MaxPriorityCeNeverNextAfterSuccess16Bit) {
  // In the 16-bit build 255 is an ordinary priority; 65535 is the quirk.
  const std::string p255 = competence(AND,
      "A E 24 20 14 255 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n");
  EXPECT_TRACE(trace<uint16_t>(p255, "cycle\nsense 9 1\ncycle\n"), R"(
    cycle 1
    sense 9 0
    action 1 0 0 -> S
    result P
    cycle 2
    sense 9 1
    action 4 0 0 -> S
    result S
  )");
  const std::string pMax = competence(AND,
      "A E 24 20 14 65535 0 9 0 1 0 0\n"
      "A E 21 20 11 1 0 51 4 0 0 0\n");
  EXPECT_TRACE(trace<uint16_t>(pMax, "cycle\n"), "cycle 1\nsense 9 0\naction 1 0 0 -> S\nresult S");
}

TEST(Competence_Quirk, MaxPriorityAndGroupSiblingNeverNext) {
  // An AND group at MAX: after the first succeeds the second is never found.
  const std::string p8 = competence(AND,
      "A E 21 20 11 255 0 51 4 0 0 0\n"
      "A E 22 20 12 255 0 52 4 0 0 0\n");
  EXPECT_TRACE(trace(p8, "cycle 2\n"), R"(
    cycle 1
    action 1 0 0 -> S
    result S
    cycle 2
    action 1 0 0 -> S
    result S
  )");
  const std::string p16 = competence(AND,
      "A E 21 20 11 65535 0 51 4 0 0 0\n"
      "A E 22 20 12 65535 0 52 4 0 0 0\n");
  EXPECT_TRACE(trace<uint16_t>(p16, "cycle\n"), "cycle 1\naction 1 0 0 -> S\nresult S");
  EXPECT_TRACE(trace<uint16_t>(p8, "cycle 2\n"), R"(
    cycle 1
    action 1 0 0 -> S
    result P
    cycle 2
    action 2 0 0 -> S
    result S
  )");
}

TEST(Competence_Quirk, MaxPriorityCeNeverSiblingAfterOrFail) {
  const std::string p8 = competence(OR,
      "A E 21 20 11 255 0 51 4 0 0 0\n"
      "A E 22 20 12 255 0 52 4 0 0 0\n");
  const char* failing = R"(
    cycle 1
    action 1 0 0 -> F
    result F
    cycle 2
    action 1 0 0 -> F
    result F
  )";
  EXPECT_TRACE(trace(p8, "action 1 F\ncycle 2\n"), failing);
  const std::string p16 = competence(OR,
      "A E 21 20 11 65535 0 51 4 0 0 0\n"
      "A E 22 20 12 65535 0 52 4 0 0 0\n");
  EXPECT_TRACE(trace<uint16_t>(p16, "action 1 F\ncycle 2\n"), failing);
  // 255 in the 16-bit build: the sibling is found.
  EXPECT_TRACE(trace<uint16_t>(p8, "action 1 F\ncycle 2\n"), R"(
    cycle 1
    action 1 0 0 -> F
    result P
    cycle 2
    action 2 0 0 -> S
    result S
  )");
}

TEST(Competence_Quirk, MaxPriorityCeNeverSiblingOnOrResume) {
  // CE 21 (MAX, reached on entry) returns IN_PROGRESS; on resume it is not
  // released and the OR search never finds its MAX sibling.
  const char* scenario = R"(
    action 1 P
    cycle
    sense 1 1
    cycle
  )";
  const char* failing = R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    result F
  )";
  const std::string p8 = competence(OR,
      "A E 21 20 11 255 0 1 0 0 0 0\n"
      "A E 22 20 12 255 0 52 4 0 0 0\n");
  EXPECT_TRACE(trace(p8, scenario), failing);
  const std::string p16 = competence(OR,
      "A E 21 20 11 65535 0 1 0 0 0 0\n"
      "A E 22 20 12 65535 0 52 4 0 0 0\n");
  EXPECT_TRACE(trace<uint16_t>(p16, scenario), failing);
  EXPECT_TRACE(trace<uint16_t>(p8, scenario), R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 1
    action 2 0 0 -> S
    result S
  )");
}

TEST(Competence_Quirk, MaxPriorityCurrentCeStillResumes) {
  // The quirk is about the searches only: a MAX CE reached on entry stays
  // current while IN_PROGRESS and is resumed directly.
  const char* scenario = "action 1 P\ncycle 2\naction 1 S\ncycle\n";
  const char* expected = R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> P
    result P
    cycle 2
    sense 1 0
    action 1 0 1 -> P
    result P
    cycle 3
    sense 1 0
    action 1 0 1 -> S
    result S
  )";
  EXPECT_TRACE(trace(competence(OR, "A E 21 20 11 255 0 1 0 0 0 0\n"), scenario), expected);
  EXPECT_TRACE(trace<uint16_t>(competence(AND, "A E 21 20 11 65535 0 1 0 0 0 0\n"), scenario), expected);
}

TEST(Competence_Quirk, BareInProgressAfterOrFailDropsData) {
  // OR: CE 21's action fails with data bits; the sibling becomes current and
  // the result is a bare IN_PROGRESS. In AND mode the FAIL passes up with
  // its data.
  for (int mode : {OR, AND}) {
    SCOPED_TRACE(mode);
    Loaded<> l(competence(mode,
        "A E 21 20 11 1 0 51 4 0 0 0\n"
        "A E 22 20 12 1 0 52 4 0 0 0\n"));
    ScriptWorld w;
    w.results[1] = withData(FAIL, 0x2A);
    l.core().setEnv(w.env());
    const Status r = l.core().runPlan();
    if (mode == OR)
      EXPECT_EQ(r, IN_PROGRESS);
    else
      EXPECT_EQ(r, withData(FAIL, 0x2A));
  }
}

TEST(Competence_Data, SuccessWithNextCeCarriesTheData) {
  // After SUCCESS with a next CE the result is IN_PROGRESS with r's data.
  Loaded<> l(competence(AND,
      "A E 21 20 11 1 0 51 4 0 0 0\n"
      "A E 22 20 12 1 0 52 4 0 0 0\n"));
  ScriptWorld w;
  w.results[1] = withData(SUCCESS, 0x15);
  w.results[2] = withData(SUCCESS, 0x33);
  l.core().setEnv(w.env());
  EXPECT_EQ(l.core().runPlan(), withData(IN_PROGRESS, 0x15));
  EXPECT_EQ(l.core().runPlan(), withData(SUCCESS, 0x33));
}
