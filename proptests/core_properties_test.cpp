// Named properties of the core alone, each a rule of SPEC.md checked from
// outside: the trace, the monitor events (kind and ID) and the element state
// (host::snapshot) before and after every cycle and timer call. A failure
// names the rule that broke. None of them runs a second planner: where a rule
// says what comes next, the property reads the SPEC's choice off the plan and
// the observed state.
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "instinct/host/trace.h"
#include "support/harness.h"

namespace instinct::prop {
namespace {

using host::ElementState;
using host::PlanState;

bool lowerStateFree(CEState s) { return s == CEState::NotTested || s == CEState::NotReleased; }

// CE IDs of competence `c` with a monitor event in the cycle, in order of
// first appearance, counting only the given events.
std::vector<uint32_t> cesTouched(const Observed& o, const CycleObs& cy, uint32_t c, bool senses, bool executions) {
  std::vector<uint32_t> out;
  for (const Ev& e : cy.evs) {
    if (e.type != Ev::Monitor || e.m.kind != Kind::CompetenceElement) continue;
    if (!((senses && e.m.event == Event::Sense) || (executions && e.m.event == Event::Executed))) continue;
    if (o.ix.parent(e.m.id) != c) continue;
    if (std::find(out.begin(), out.end(), e.m.id) == out.end()) out.push_back(e.m.id);
  }
  return out;
}

size_t countEvents(const CycleObs& cy, Event ev, uint32_t id) {
  size_t n = 0;
  for (const Ev& e : cy.evs) n += isEvent(e, ev, id);
  return n;
}

// ---------------------------------------------------------------------------
// DEO resume (SPEC §7 Resume, §4 step 5): a Competence that ended a cycle
// IN_PROGRESS keeps `current`; when it next runs it re-enters there and looks
// at no CE of another priority (in AND mode at no other CE at all). A drive
// whose result is IN_PROGRESS is RUNNING, otherwise NOT_RUNNING.
void deoResume(const Observed& o) {
  const char* rule = "DEO resume (SPEC §7 Resume)";
  for (const CycleObs& cy : o.obs.cycles) {
    for (uint32_t c : o.ix.competences()) {
      if (!executedIn(cy, c)) continue;
      const int cr = resultOf(cy, c);
      PROP_CHECK(o.kase, rule, (st(cy.after, c).current != 0) == (cr == IN_PROGRESS),
                 "cycle " << cy.number << ": competence " << c << " ended " << statusName(cr)
                          << " but its stored CE is " << st(cy.after, c).current << "\n"
                          << o.obs.cycleText(cy));
      const uint32_t x = st(cy.before, c).current;
      if (!x) continue;
      const std::vector<uint32_t> touched = cesTouched(o, cy, c, true, true);
      PROP_CHECK(o.kase, rule, !touched.empty() && touched[0] == x,
                 "cycle " << cy.number << ": competence " << c << " stored CE " << x
                          << " but the first CE it looked at was " << (touched.empty() ? 0 : touched[0]) << "\n"
                          << o.obs.cycleText(cy));
      cover("a competence resumed at its stored CE");
      if (o.ix.useOR(c) && touched.size() > 1) cover("an OR resume tried a sibling in the same cycle");
      const uint32_t child = o.ix.child(x);
      const bool reflex = o.ix.kind(child) == Kind::ActionPattern && st(cy.before, child).current != 0;
      if (reflex) cover("a CE resumed its running pattern");
      if (reflex)
        PROP_CHECK(o.kase, rule, !sensedIn(cy, x) && executedIn(cy, x),
                   "cycle " << cy.number << ": CE " << x << " resumes a running pattern " << child
                            << " but its releaser was read or it did not run\n"
                            << o.obs.cycleText(cy));
      const uint32_t p = o.ix.priority(x);
      for (uint32_t y : touched) {
        PROP_CHECK(o.kase, rule, o.ix.priority(y) == p,
                   "cycle " << cy.number << ": competence " << c << " resumed at CE " << x << " (priority " << p
                            << ") but looked at CE " << y << " (priority " << o.ix.priority(y) << ")\n"
                            << o.obs.cycleText(cy));
        PROP_CHECK(o.kase, rule, o.ix.useOR(c) || y == x,
                   "cycle " << cy.number << ": AND competence " << c << " resumed at CE " << x
                            << " but looked at CE " << y << "\n"
                            << o.obs.cycleText(cy));
      }
    }
    const uint32_t d = driveRan(cy);
    if (d) {
      const DriveStatus want = statusOf(cy.result) == IN_PROGRESS ? DriveStatus::Running : DriveStatus::NotRunning;
      PROP_CHECK(o.kase, "Drive status after it ran (SPEC §4 step 5)", st(cy.after, d).status == want,
                 "cycle " << cy.number << ": drive " << d << " returned " << statusName(statusOf(cy.result))
                          << " but is " << host::driveStatusName(st(cy.after, d).status) << "\n"
                          << o.obs.cycleText(cy));
    }
  }
}

// ---------------------------------------------------------------------------
// AP reflex (SPEC §8): one APE per cycle, the stored one or else the lowest
// order (plan order on ties, order MAX never), the next by order after a
// success, the pattern ends at the first failure; while it runs the CE above
// it is not re-checked, the Drive's releaser still is.
void apReflex(const Observed& o) {
  const char* rule = "AP reflex (SPEC §8)";
  for (const CycleObs& cy : o.obs.cycles) {
    for (uint32_t p : o.ix.patterns()) {
      if (!executedIn(cy, p)) continue;
      std::vector<uint32_t> sorted;
      for (uint32_t e : o.ix.apesOf(p))
        if (o.ix.order(e) != o.ix.max()) sorted.push_back(e);
      std::stable_sort(sorted.begin(), sorted.end(),
                       [&](uint32_t a, uint32_t b) { return o.ix.order(a) < o.ix.order(b); });
      std::vector<uint32_t> ran;
      for (uint32_t e : o.ix.apesOf(p))
        if (executedIn(cy, e)) ran.push_back(e);
      const uint32_t cur = st(cy.before, p).current;
      const uint32_t expect = cur ? cur : sorted.empty() ? 0 : sorted[0];
      const int pr = resultOf(cy, p);
      if (!expect) {
        PROP_CHECK(o.kase, rule, ran.empty() && pr == ERROR && st(cy.after, p).current == 0,
                   "cycle " << cy.number << ": pattern " << p << " has no APE that can be found (all order MAX) "
                            << "but ran " << idList(ran) << " and ended " << statusName(pr) << "\n"
                            << o.obs.cycleText(cy));
        continue;
      }
      PROP_CHECK(o.kase, rule, ran.size() == 1 && ran[0] == expect,
                 "cycle " << cy.number << ": pattern " << p << " (stored APE " << cur << ", order "
                          << idList(sorted) << ") should run APE " << expect << " alone but ran " << idList(ran)
                          << "\n"
                          << o.obs.cycleText(cy));
      const int r = resultOf(cy, expect);
      const size_t k = static_cast<size_t>(std::find(sorted.begin(), sorted.end(), expect) - sorted.begin());
      if (cur) cover("a pattern resumed at its stored APE");
      if (r == SUCCESS && k + 1 < sorted.size()) cover("a pattern moved on to its next APE");
      if ((r == FAIL || r == ERROR) && k > 0) cover("a pattern ended at a failure after a success");
      PROP_CHECK(o.kase, rule, k < sorted.size(),
                 "cycle " << cy.number << ": pattern " << p << " stored APE " << expect << " of order MAX");
      uint32_t wantCurrent = 0;
      int want = r;
      if (r == SUCCESS && k + 1 < sorted.size()) {
        wantCurrent = sorted[k + 1];
        want = IN_PROGRESS;
      } else if (r == IN_PROGRESS) {
        wantCurrent = expect;
      }
      PROP_CHECK(o.kase, rule, pr == want && st(cy.after, p).current == wantCurrent,
                 "cycle " << cy.number << ": pattern " << p << " ran APE " << expect << " -> " << statusName(r)
                          << "; expected the pattern to end " << statusName(want) << " with stored APE "
                          << wantCurrent << ", got " << statusName(pr) << " with " << st(cy.after, p).current
                          << "\n"
                          << o.obs.cycleText(cy));
    }
    // The CE above a running pattern is not re-checked.
    for (uint32_t x : o.ix.ces()) {
      const uint32_t child = o.ix.child(x), c = o.ix.parent(x);
      if (o.ix.kind(child) != Kind::ActionPattern) continue;
      if (st(cy.before, c).current != x || st(cy.before, child).current == 0 || !executedIn(cy, c)) continue;
      cover("the CE above a running pattern ran again");
      PROP_CHECK(o.kase, rule, !sensedIn(cy, x) && executedIn(cy, x),
                 "cycle " << cy.number << ": CE " << x << " is above running pattern " << child
                          << " but its releaser was checked (or it did not run)\n"
                          << o.obs.cycleText(cy));
    }
    // ...but the Drive's releaser is checked every cycle it runs.
    if (const uint32_t d = driveRan(cy)) {
      bool sensed = false;
      for (const Ev& e : cy.evs) {
        if (isEvent(e, Event::Sense, d)) sensed = true;
        if (isEvent(e, Event::Executed, d)) break;
      }
      PROP_CHECK(o.kase, rule, sensed,
                 "cycle " << cy.number << ": drive " << d << " ran without its releaser being checked\n"
                          << o.obs.cycleText(cy));
    }
  }
}

// ---------------------------------------------------------------------------
// Competence AND/OR groups (SPEC §7): entry checks CEs from the highest
// priority down (plan order on ties, priority 0 never) and runs the first
// released; resume looks at `current` and, in OR mode, at its untried
// siblings of the same priority in the same cycle; after a CE ran, the next
// CE is the SPEC's "next CE" search; in AND mode a goal is reached only when
// every CE of every group from the entry group up has succeeded, group by
// group, the rest of a group in plan order.
struct Run {
  bool active = false;
  uint32_t entryCE = 0;
  std::vector<uint32_t> successes;
};

void competenceGroups(const Observed& o) {
  const char* rule = "Competence AND/OR groups (SPEC §7)";
  const uint32_t max = o.ix.max();
  std::map<uint32_t, Run> runs;
  for (const CycleObs& cy : o.obs.cycles) {
    for (uint32_t c : o.ix.competences()) {
      if (!executedIn(cy, c)) continue;
      const bool orMode = o.ix.useOR(c);
      const std::vector<uint32_t>& ces = o.ix.cesOf(c);
      const std::vector<uint32_t> ran = cesTouched(o, cy, c, false, true);
      const std::vector<uint32_t> checked = cesTouched(o, cy, c, true, false);
      PROP_CHECK(o.kase, rule, ran.size() <= 1,
                 "cycle " << cy.number << ": competence " << c << " ran CEs " << idList(ran) << "\n"
                          << o.obs.cycleText(cy));
      for (uint32_t y : checked)
        PROP_CHECK(o.kase, rule, countEvents(cy, Event::Sense, y) == 1,
                   "cycle " << cy.number << ": the releaser of CE " << y << " was checked "
                            << countEvents(cy, Event::Sense, y) << " times\n"
                            << o.obs.cycleText(cy));
      const uint32_t x = ran.empty() ? 0 : ran[0];
      const uint32_t cur = st(cy.before, c).current;
      const int cr = resultOf(cy, c);
      std::vector<uint32_t> expected;  // CEs it may look at, in order
      std::vector<uint32_t> candidates;  // NOT_TESTED or NOT_RELEASED after x ran
      if (!cur) {
        for (uint32_t y : ces)
          if (o.ix.priority(y) > 0) expected.push_back(y);
        std::stable_sort(expected.begin(), expected.end(),
                         [&](uint32_t a, uint32_t b) { return o.ix.priority(a) > o.ix.priority(b); });
        for (uint32_t y : ces)
          if (y != x) candidates.push_back(y);
        const size_t n = std::min(checked.size(), expected.size());
        PROP_CHECK(o.kase, rule,
                   checked.size() <= expected.size() && std::equal(checked.begin(), checked.begin() + n,
                                                                   expected.begin()),
                   "cycle " << cy.number << ": entering competence " << c << " checked " << idList(checked)
                            << "; the SPEC checks them in the order " << idList(expected) << "\n"
                            << o.obs.cycleText(cy));
        if (x)
          PROP_CHECK(o.kase, rule, !checked.empty() && checked.back() == x,
                     "cycle " << cy.number << ": entering competence " << c << " ran CE " << x
                              << " which was not the last released one checked " << idList(checked) << "\n"
                              << o.obs.cycleText(cy));
        else
          PROP_CHECK(o.kase, rule, checked.size() == expected.size() && cr == FAIL,
                     "cycle " << cy.number << ": entering competence " << c << " ran no CE after checking "
                              << idList(checked) << " of " << idList(expected) << " and ended "
                              << statusName(cr) << "\n"
                              << o.obs.cycleText(cy));
        if (checked.size() > 1) cover("entering a competence passed over an unreleased CE");
        runs[c] = Run{x != 0, x, {}};
      } else {
        const uint32_t p = o.ix.priority(cur);
        expected.push_back(cur);
        if (orMode && p != max)
          for (uint32_t y : ces)
            if (y != cur && o.ix.priority(y) == p && lowerStateFree(st(cy.before, y).ceState)) expected.push_back(y);
        const std::vector<uint32_t> touched = cesTouched(o, cy, c, true, true);
        const size_t n = std::min(touched.size(), expected.size());
        PROP_CHECK(o.kase, rule,
                   touched.size() <= expected.size() && std::equal(touched.begin(), touched.begin() + n,
                                                                   expected.begin()),
                   "cycle " << cy.number << ": resuming " << (orMode ? "OR" : "AND") << " competence " << c
                            << " at CE " << cur << " looked at " << idList(touched)
                            << "; the SPEC tries, in order, " << idList(expected) << "\n"
                            << o.obs.cycleText(cy));
        if (x)
          PROP_CHECK(o.kase, rule, touched.back() == x,
                     "cycle " << cy.number << ": resuming competence " << c << " ran CE " << x
                              << " after looking at " << idList(touched) << "\n"
                              << o.obs.cycleText(cy));
        else
          PROP_CHECK(o.kase, rule, touched.size() == expected.size() && cr == FAIL,
                     "cycle " << cy.number << ": resuming competence " << c << " ran no CE after "
                              << idList(touched) << " of " << idList(expected) << " and ended "
                              << statusName(cr) << "\n"
                              << o.obs.cycleText(cy));
        for (uint32_t y : ces)
          if (y != x && (y == cur || lowerStateFree(st(cy.before, y).ceState))) candidates.push_back(y);
      }

      if (x) {
        const int r = resultOf(cy, x);
        const uint32_t p = o.ix.priority(x);
        uint32_t next = 0;
        int want = r;
        auto better = [&](uint32_t a, uint32_t b) {  // lower priority, then plan order
          return !b || o.ix.priority(a) < o.ix.priority(b) ||
                 (o.ix.priority(a) == o.ix.priority(b) && o.ix.position(a) < o.ix.position(b));
        };
        if (r == SUCCESS) {
          for (uint32_t y : candidates) {
            const uint32_t q = o.ix.priority(y);
            if (q == max || (orMode ? q <= p : q < p)) continue;
            if (better(y, next)) next = y;
          }
          if (next) want = IN_PROGRESS;
        } else if (r == IN_PROGRESS) {
          next = x;
        } else if (orMode && p != max) {
          for (uint32_t y : candidates)
            if (o.ix.priority(y) == p && better(y, next)) next = y;
          if (next) want = IN_PROGRESS;
        }
        if (r == SUCCESS && next && o.ix.priority(next) > p) cover(orMode ? "an OR competence moved up a group after one success" : "an AND competence climbed to the next group");
        if (r == SUCCESS && next && o.ix.priority(next) == p) cover("an AND competence moved on within a group");
        if ((r == FAIL || r == ERROR) && orMode && next) cover("an OR competence moved to a sibling after a failure");
        PROP_CHECK(o.kase, rule, cr == want && st(cy.after, c).current == next,
                   "cycle " << cy.number << ": " << (orMode ? "OR" : "AND") << " competence " << c << " ran CE "
                            << x << " (priority " << p << ") -> " << statusName(r) << "; expected it to end "
                            << statusName(want) << " with next CE " << next << ", got " << statusName(cr)
                            << " with " << st(cy.after, c).current << "\n"
                            << o.obs.cycleText(cy));
      }
      if (cr != IN_PROGRESS)
        for (uint32_t y : ces)
          PROP_CHECK(o.kase, rule, st(cy.after, y).ceState == CEState::NotTested,
                     "cycle " << cy.number << ": competence " << c << " ended " << statusName(cr) << " but CE " << y
                              << " is " << host::ceStateName(st(cy.after, y).ceState) << "\n"
                              << o.obs.cycleText(cy));

      // AND mode over a whole run, entry to goal.
      Run& run = runs[c];
      if (!orMode && run.active && x && resultOf(cy, x) == SUCCESS) {
        if (!run.successes.empty()) {
          const uint32_t last = run.successes.back();
          const uint32_t pl = o.ix.priority(last), px = o.ix.priority(x);
          PROP_CHECK(o.kase, rule, px > pl || (px == pl && (last == run.entryCE || o.ix.position(x) > o.ix.position(last))),
                     "cycle " << cy.number << ": AND competence " << c << " ran CE " << x << " (priority " << px
                              << ") after CE " << last << " (priority " << pl
                              << "): groups go up, a group's CEs in plan order\n"
                              << o.obs.cycleText(cy));
        }
        run.successes.push_back(x);
      }
      if (!orMode && run.active && cr == SUCCESS) {
        const uint32_t pe = o.ix.priority(run.entryCE);
        std::vector<uint32_t> missing;
        for (uint32_t y : ces) {
          const uint32_t q = o.ix.priority(y);
          const bool due = y == run.entryCE || (q >= pe && q != max);
          if (due && std::count(run.successes.begin(), run.successes.end(), y) != 1) missing.push_back(y);
        }
        std::set<uint32_t> groups;
        for (uint32_t y : run.successes) groups.insert(o.ix.priority(y));
        if (groups.size() > 1) cover("an AND competence reached its goal through two or more groups");
        PROP_CHECK(o.kase, rule, missing.empty(),
                   "cycle " << cy.number << ": AND competence " << c << " reached its goal (entered at CE "
                            << run.entryCE << ") but CEs " << idList(missing)
                            << " did not each succeed once; successes " << idList(run.successes) << "\n"
                            << o.obs.cycleText(cy));
      }
      if (cr != IN_PROGRESS) run = Run{};
    }
  }
}

// ---------------------------------------------------------------------------
// Retries (SPEC §5): a CE with retry limit n turns up to n consecutive
// failures of its child into IN_PROGRESS; a success resets the count, so does
// giving up; errors and in-progress leave it; nothing else touches it.
void retries(const Observed& o) {
  const char* rule = "Retries (SPEC §5)";
  std::map<uint32_t, uint32_t> absorbed;  // consecutive failures absorbed so far
  for (uint32_t x : o.ix.ces()) absorbed[x] = 0;
  auto same = [&](const PlanState& s, const char* when, uint64_t n) {
    for (uint32_t x : o.ix.ces())
      PROP_CHECK(o.kase, rule, st(s, x).retryCount == absorbed[x],
                 when << " " << n << ": CE " << x << " has retryCount " << st(s, x).retryCount << " after "
                      << absorbed[x] << " consecutive absorbed failures");
  };
  for (const auto& [isCycle, i] : o.obs.sequence) {
    if (!isCycle) {
      same(o.obs.timers[i].after, "timer call", i + 1);
      continue;
    }
    const CycleObs& cy = o.obs.cycles[i];
    for (uint32_t x : o.ix.ces()) {
      if (!executedIn(cy, x)) continue;
      const int child = resultOf(cy, o.ix.child(x)), r = resultOf(cy, x);
      const uint32_t n = o.ix.retryLimit(x);
      int want = child;
      if (child == SUCCESS) {
        absorbed[x] = 0;
      } else if (child == FAIL) {
        if (n > 0 && absorbed[x] < n) {
          ++absorbed[x];
          want = IN_PROGRESS;
          cover("a CE absorbed a failure");
        } else {
          if (n > 0) cover("a CE gave up after its retries");
          absorbed[x] = 0;
        }
      }
      PROP_CHECK(o.kase, rule, r == want,
                 "cycle " << cy.number << ": CE " << x << " (retry limit " << n << ") child " << o.ix.child(x)
                          << " -> " << statusName(child) << " after " << (child == FAIL && want == FAIL ? n : absorbed[x])
                          << " absorbed failures; expected the CE to return " << statusName(want) << ", got "
                          << statusName(r) << "\n"
                          << o.obs.cycleText(cy));
      if (want == IN_PROGRESS && child == FAIL) {
        const uint32_t c = o.ix.parent(x);
        PROP_CHECK(o.kase, rule, st(cy.after, c).current == x,
                   "cycle " << cy.number << ": CE " << x << " absorbed a failure but competence " << c
                            << " moved to " << st(cy.after, c).current << "\n"
                            << o.obs.cycleText(cy));
      }
    }
    same(cy.after, "cycle", cy.number);
  }
}

// ---------------------------------------------------------------------------
// Latching (SPEC §3): GT/LT widen the threshold by the hysteresis only while
// latched; the flexible-latch hysteresis is used exactly when the drive is
// INTERRUPTED; a drive that is not running starts unlatched; EQ/NE ignore
// latching; TR always and FL never release, reading nothing; a bad
// comparator reads and never releases; afterwards latched == released. A
// drive that is not running is unlatched.
void latching(const Observed& o) {
  const char* rule = "Latching (SPEC §3)";
  auto unlatchedIdle = [&](const PlanState& s, const char* when, uint64_t n) {
    for (uint32_t d : o.ix.drives())
      PROP_CHECK(o.kase, "Latching: a drive that is not running is unlatched (SPEC §3, §4)",
                 st(s, d).status != DriveStatus::NotRunning || !st(s, d).latched,
                 "after " << when << " " << n << ": drive " << d << " is NOT_RUNNING and latched");
  };
  for (const auto& [isCycle, i] : o.obs.sequence) {
    if (!isCycle) {
      unlatchedIdle(o.obs.timers[i].after, "timer call", i + 1);
      continue;
    }
    const CycleObs& cy = o.obs.cycles[i];
    const uint32_t ran = driveRan(cy);
    size_t reads = 0, readingChecks = 0;
    std::set<uint32_t> checkedCEs;
    for (size_t k = 0; k < cy.evs.size(); ++k) {
      const Ev& e = cy.evs[k];
      if (e.type == Ev::Read) ++reads;
      if (e.type != Ev::Monitor || e.m.event != Event::Sense) continue;
      const uint32_t owner = e.m.id;
      const bool isDrive = e.m.kind == Kind::Drive;
      const uint32_t drive = isDrive ? owner : ran;
      PROP_CHECK(o.kase, rule, drive != 0,
                 "cycle " << cy.number << ": releaser of CE " << owner << " checked while no drive ran\n"
                          << o.obs.cycleText(cy));
      if (!isDrive) checkedCEs.insert(owner);
      const Releaser rel = o.ix.releaser(owner);
      PROP_CHECK(o.kase, rule, e.m.senseID == rel.senseID,
                 "cycle " << cy.number << ": sense event of " << owner << " names sense " << e.m.senseID
                          << ", the releaser's is " << rel.senseID);
      const bool fixed = rel.comparator == CMP_TR || rel.comparator == CMP_FL;
      if (fixed) {
        PROP_CHECK(o.kase, rule, e.m.value == 0,
                   "cycle " << cy.number << ": TR/FL sense event of " << owner << " has value " << e.m.value);
      } else {
        ++readingChecks;
        const bool readFirst = k > 0 && cy.evs[k - 1].type == Ev::Read && cy.evs[k - 1].id == rel.senseID &&
                               cy.evs[k - 1].value == e.m.value;
        PROP_CHECK(o.kase, "Latching: a releaser reads its sense once, right before its event (SPEC §3 step 4)",
                   readFirst,
                   "cycle " << cy.number << ": sense event of " << owner << " (sense " << rel.senseID << " = "
                            << e.m.value << ") does not follow its read\n"
                            << o.obs.cycleText(cy));
      }
      const DriveStatus status = st(cy.before, drive).status;
      const bool latchedBefore = st(cy.before, owner).latched;
      const bool latched = status != DriveStatus::NotRunning && latchedBefore;
      const bool interrupted = status == DriveStatus::Interrupted;
      const int64_t h = interrupted ? rel.flexHysteresis : rel.hysteresis;
      const int64_t v = e.m.value, t = rel.value;
      bool want = false;
      std::string why;
      switch (rel.comparator) {
        case CMP_TR: want = true; why = "TR"; break;
        case CMP_FL: want = false; why = "FL"; break;
        case CMP_EQ: want = v == t; why = "EQ " + std::to_string(t) + " (no hysteresis)"; break;
        case CMP_NE: want = v != t; why = "NE " + std::to_string(t) + " (no hysteresis)"; break;
        case CMP_GT:
          want = v > (latched ? t - h : t);
          why = "GT, threshold " + std::to_string(latched ? t - h : t);
          break;
        case CMP_LT:
          want = v < (latched ? t + h : t);
          why = "LT, threshold " + std::to_string(latched ? t + h : t);
          break;
        default: want = false; why = "bad comparator " + std::to_string(rel.comparator); break;
      }
      if (rel.comparator == CMP_GT || rel.comparator == CMP_LT) {
        why += latched ? std::string(" (latched: t=") + std::to_string(t) + (interrupted ? " widened by flexLatchHysteresis " : " widened by hysteresis ") + std::to_string(h) + ")"
                       : latchedBefore ? " (drive NOT_RUNNING: starts unlatched, t as is)" : " (unlatched: t as is)";
      }
      const bool released = executedIn(cy, owner);
      if (rel.comparator == CMP_GT || rel.comparator == CMP_LT) {
        const bool plain = rel.comparator == CMP_GT ? v > t : v < t;
        const bool widened = rel.comparator == CMP_GT ? v > t - h : v < t + h;
        if (latched && plain != widened)
          cover(interrupted ? "flexLatchHysteresis decided a check under an INTERRUPTED drive"
                            : "hysteresis decided a check of a latched releaser");
        if (latchedBefore && !latched && plain != widened) cover("a NOT_RUNNING drive started unlatched");
      }
      PROP_CHECK(o.kase, rule, released == want,
                 "cycle " << cy.number << ": releaser of " << host::kindName(e.m.kind) << " " << owner << " read "
                          << v << " under drive " << drive << " (" << host::driveStatusName(status) << "), " << why
                          << ": expected " << (want ? "released" : "not released") << ", it "
                          << (released ? "ran" : "did not run") << "\n"
                          << o.obs.cycleText(cy));
      const bool latchAfter = st(cy.after, owner).latched;
      const bool wantLatch = isDrive ? released && statusOf(cy.result) == IN_PROGRESS : released;
      PROP_CHECK(o.kase, rule, latchAfter == wantLatch,
                 "cycle " << cy.number << ": releaser of " << owner << " " << (released ? "released" : "did not release")
                          << " but is " << (latchAfter ? "latched" : "unlatched") << " after the cycle\n"
                          << o.obs.cycleText(cy));
    }
    PROP_CHECK(o.kase, "Latching: TR and FL read nothing, other releasers read once (SPEC §3)",
               reads == readingChecks,
               "cycle " << cy.number << ": " << reads << " sense reads for " << readingChecks
                        << " reading releaser checks\n"
                        << o.obs.cycleText(cy));
    for (uint32_t x : o.ix.ces())
      if (!checkedCEs.count(x))
        PROP_CHECK(o.kase, rule, st(cy.after, x).latched == st(cy.before, x).latched,
                   "cycle " << cy.number << ": CE " << x << " changed its latch without being checked");
    unlatchedIdle(cy.after, "cycle", cy.number);
  }
}

// ---------------------------------------------------------------------------
// Ramping and frequency (SPEC §9, §4 step 3): processTimers(t) counts the
// interval down (to 0), counts the ramp down and, when it reaches 0,
// restarts it and adds the ramp increment, then the urgency share when
// latched, saturating at MAX; it touches nothing else. A ramping drive's
// runtime priority goes back to its priority when it succeeds and changes
// at no other time. A drive with interval k is entered at most once per k
// timer units unless it is RUNNING, and its counter restarts at k each time
// it is entered so.
void rampingAndFrequency(const Observed& o) {
  const char* ramp = "Ramping (SPEC §9)";
  const char* freq = "Frequency (SPEC §4 step 3, §9)";
  const uint32_t max = o.ix.max();
  std::map<uint32_t, uint64_t> sinceEntry;  // timer units since the last counter-gated entry
  std::map<uint32_t, bool> entered;
  for (const auto& [isCycle, i] : o.obs.sequence) {
    if (!isCycle) {
      const TimersObs& tm = o.obs.timers[i];
      for (auto& [d, u] : sinceEntry) u += tm.t;
      for (uint32_t d : o.ix.drives()) {
        const ElementState &b = st(tm.before, d), &a = st(tm.after, d);
        const uint32_t k = o.ix.interval(d), ri = o.ix.rampInterval(d);
        const uint32_t ic = k ? (b.intervalCounter > tm.t ? b.intervalCounter - tm.t : 0) : b.intervalCounter;
        PROP_CHECK(o.kase, freq, a.intervalCounter == ic,
                   "timers " << tm.t << ": drive " << d << " (interval " << k << ") counter " << b.intervalCounter
                             << " -> " << a.intervalCounter << ", expected " << ic);
        uint32_t rc = b.rampCounter, rp = b.runtimePriority;
        std::string how = "no ramp interval: unchanged";
        if (ri) {
          rc = b.rampCounter > tm.t ? b.rampCounter - tm.t : 0;
          how = "ramp counter " + std::to_string(b.rampCounter) + " - " + std::to_string(tm.t) + " > 0: unchanged";
          if (rc == 0) {
            rc = ri;
            uint64_t p = std::min<uint64_t>(max, uint64_t{b.runtimePriority} + o.ix.rampIncrement(d));
            how = "ramp: " + std::to_string(b.runtimePriority) + " + " + std::to_string(o.ix.rampIncrement(d));
            const uint32_t urg = o.ix.urgencyMultiplier(d);
            cover("a drive ramped");
            if (uint64_t{b.runtimePriority} + o.ix.rampIncrement(d) > max) cover("ramping saturated at MAX");
            if (b.latched && urg) {
              if (p * urg / 32) cover("urgency added to a latched drive's priority");
              p = std::min<uint64_t>(max, p + p * urg / 32);
              how += ", latched: + p*" + std::to_string(urg) + "/32";
            }
            how += ", at most " + std::to_string(max);
            rp = static_cast<uint32_t>(p);
          }
        }
        PROP_CHECK(o.kase, ramp, a.rampCounter == rc && a.runtimePriority == rp,
                   "timers " << tm.t << ": drive " << d << " (ramp interval " << ri << ") " << how << ": expected "
                             << "runtimePriority " << rp << " ramp counter " << rc << ", got " << a.runtimePriority
                             << " and " << a.rampCounter);
        PROP_CHECK(o.kase, ramp, a.runtimePriority >= b.runtimePriority,
                   "timers " << tm.t << ": drive " << d << " runtime priority fell " << b.runtimePriority << " -> "
                             << a.runtimePriority);
      }
      // Nothing but the drive timers and runtime priorities changes.
      for (const auto& [id, b] : tm.before.elements) {
        ElementState a = st(tm.after, id), bb = b;
        a.intervalCounter = bb.intervalCounter = 0;
        a.rampCounter = bb.rampCounter = 0;
        a.runtimePriority = bb.runtimePriority = 0;
        PROP_CHECK(o.kase, "processTimers touches only drive timers and priorities (SPEC §9)", a == bb,
                   "timers " << tm.t << ": " << b.str() << " became " << st(tm.after, id).str());
      }
      continue;
    }
    const CycleObs& cy = o.obs.cycles[i];
    const uint32_t ran = driveRan(cy);
    for (uint32_t d : o.ix.drives()) {
      const ElementState &b = st(cy.before, d), &a = st(cy.after, d);
      const uint32_t k = o.ix.interval(d);
      const bool running = b.status == DriveStatus::Running;
      const bool checked = sensedIn(cy, d);
      if (!running && b.intervalCounter != 0 && o.ix.interval(d)) cover("a drive waited for its interval");
      if (!running && b.intervalCounter != 0)
        PROP_CHECK(o.kase, freq, !checked && !executedIn(cy, d),
                   "cycle " << cy.number << ": drive " << d << " is " << host::driveStatusName(b.status)
                            << " with interval counter " << b.intervalCounter << " but was entered\n"
                            << o.obs.cycleText(cy));
      if (checked && !running && k) {
        PROP_CHECK(o.kase, freq, !entered[d] || sinceEntry[d] >= k,
                   "cycle " << cy.number << ": drive " << d << " (interval " << k << ") entered again after "
                            << sinceEntry[d] << " timer units\n"
                            << o.obs.cycleText(cy));
        if (entered[d]) cover("a drive with an interval entered again");
        entered[d] = true;
        sinceEntry[d] = 0;
      }
      const uint32_t wantCounter = checked && !running ? k : b.intervalCounter;
      PROP_CHECK(o.kase, freq, a.intervalCounter == wantCounter,
                 "cycle " << cy.number << ": drive " << d << " (interval " << k << ", "
                          << (checked ? "entered" : "not entered") << " while "
                          << host::driveStatusName(b.status) << ") counter " << b.intervalCounter << " -> "
                          << a.intervalCounter << ", expected " << wantCounter << "\n"
                          << o.obs.cycleText(cy));
      const bool reset = d == ran && statusOf(cy.result) == SUCCESS && o.ix.rampInterval(d) != 0;
      const uint32_t wantPriority = reset ? b.priority : b.runtimePriority;
      if (reset && b.priority != b.runtimePriority) cover("a ramped drive went back to its priority on success");
      PROP_CHECK(o.kase, ramp, a.runtimePriority == wantPriority && a.rampCounter == b.rampCounter,
                 "cycle " << cy.number << ": drive " << d << (reset ? " succeeded with a ramp: runtime priority "
                                                                    : " runtime priority ")
                          << b.runtimePriority << " -> " << a.runtimePriority << ", expected " << wantPriority << "\n"
                          << o.obs.cycleText(cy));
    }
  }
}

// ---------------------------------------------------------------------------
// Action calls (SPEC §4, §6): a plan cycle calls at most one action; the call
// carries the Action element's actionID and actionValue; CHECK is 1 exactly
// when that element's previous call returned IN_PROGRESS; the element returns
// what the call returned.
void actionCalls(const Observed& o) {
  const char* rule = "One action per cycle (SPEC §4, §6)";
  std::map<uint32_t, bool> lastInProgress;
  for (const CycleObs& cy : o.obs.cycles) {
    size_t calls = 0;
    std::set<std::pair<int, uint32_t>> read;  // releasers read this cycle, by owner
    for (size_t k = 0; k < cy.evs.size(); ++k) {
      const Ev& e = cy.evs[k];
      if (e.type == Ev::Monitor && e.m.event == Event::Sense) {
        const bool first = read.insert({static_cast<int>(e.m.kind), e.m.id}).second;
        PROP_CHECK(o.kase, "Each releaser is read at most once per cycle (SPEC §4, §7)", first,
                   "cycle " << cy.number << ": the releaser of " << host::kindName(e.m.kind) << " " << e.m.id
                            << " was read twice\n"
                            << o.obs.cycleText(cy));
      }
      if (e.type != Ev::Call) continue;
      ++calls;
      PROP_CHECK(o.kase, rule, calls == 1,
                 "cycle " << cy.number << " called " << calls << " actions\n" << o.obs.cycleText(cy));
      const bool after = k > 0 && cy.evs[k - 1].type == Ev::Monitor && cy.evs[k - 1].m.event == Event::Executed &&
                         cy.evs[k - 1].m.kind == Kind::Action;
      PROP_CHECK(o.kase, rule, after,
                 "cycle " << cy.number << ": action " << e.id << " called without an Action element executing\n"
                          << o.obs.cycleText(cy));
      const uint32_t a = cy.evs[k - 1].m.id;
      const host::ElementDesc& el = o.ix.el(a);
      PROP_CHECK(o.kase, rule,
                 e.id == static_cast<uint32_t>(el[host::action_field::actionID]) &&
                     e.value == el[host::action_field::actionValue],
                 "cycle " << cy.number << ": Action " << a << " called action " << e.id << " " << e.value
                          << "\n"
                          << o.obs.cycleText(cy));
      PROP_CHECK(o.kase, "checkForComplete (SPEC §6)", e.check == lastInProgress[a],
                 "cycle " << cy.number << ": Action " << a << " called with CHECK " << e.check
                          << " but its previous call " << (lastInProgress[a] ? "was" : "was not") << " in progress\n"
                          << o.obs.cycleText(cy));
      if (e.check) cover("an action was polled with CHECK 1");
      lastInProgress[a] = statusOf(e.result) == IN_PROGRESS;
      PROP_CHECK(o.kase, rule, resultOf(cy, a) == statusOf(e.result),
                 "cycle " << cy.number << ": Action " << a << " returned " << statusName(resultOf(cy, a))
                          << " for a call answered " << statusName(statusOf(e.result)) << "\n"
                          << o.obs.cycleText(cy));
    }
    for (uint32_t a : o.ix.actions())
      PROP_CHECK(o.kase, "checkForComplete (SPEC §6)", st(cy.after, a).checkForComplete == lastInProgress[a],
                 "cycle " << cy.number << ": Action " << a << " checkForComplete " << st(cy.after, a).checkForComplete);
  }
}

// ---------------------------------------------------------------------------
// Drive selection (SPEC §4): drives are entered from the highest runtime
// priority down (plan order on ties, priority 0 never); one passed over was
// gated out by its interval; the cycle runs the first released one and returns
// its result, or FAIL; every drive looked at and not run (gated out or not
// released) becomes NOT_RUNNING; the running drive interrupts one that was
// RUNNING.
void driveSelection(const Observed& o) {
  const char* rule = "Drive selection (SPEC §4)";
  for (const CycleObs& cy : o.obs.cycles) {
    std::vector<uint32_t> rank = o.ix.drives();
    std::stable_sort(rank.begin(), rank.end(), [&](uint32_t a, uint32_t b) {
      return st(cy.before, a).runtimePriority > st(cy.before, b).runtimePriority;
    });
    std::vector<uint32_t> checked;
    for (const Ev& e : cy.evs)
      if (e.type == Ev::Monitor && e.m.event == Event::Sense && e.m.kind == Kind::Drive) checked.push_back(e.m.id);
    const uint32_t ran = driveRan(cy);
    // Every drive ranked above the last one entered (all of them when none
    // ran) with runtime priority > 0 was entered, in rank order, or gated out.
    size_t at = 0;
    std::set<uint32_t> examined;  // selection looked at it (step 2): it ran or is NOT_RUNNING now
    for (uint32_t d : rank) {
      if (st(cy.before, d).runtimePriority == 0) break;
      examined.insert(d);
      if (at < checked.size() && checked[at] == d) {
        if (d == ran) {
          ++at;
          break;
        }
        ++at;
        continue;
      }
      const ElementState& b = st(cy.before, d);
      cover("selection passed over a drive waiting for its interval");
      PROP_CHECK(o.kase, rule, b.status != DriveStatus::Running && b.intervalCounter != 0,
                 "cycle " << cy.number << ": drive " << d << " (runtime priority " << b.runtimePriority << ", "
                          << host::driveStatusName(b.status) << ", interval counter " << b.intervalCounter
                          << ") was passed over; rank " << idList(rank) << ", entered " << idList(checked) << "\n"
                          << o.obs.cycleText(cy));
    }
    PROP_CHECK(o.kase, rule, at == checked.size(),
               "cycle " << cy.number << ": drives entered " << idList(checked) << " out of rank order "
                        << idList(rank) << " (or after the one that ran)\n"
                        << o.obs.cycleText(cy));
    if (ran)
      PROP_CHECK(o.kase, rule, !checked.empty() && checked.back() == ran && resultOf(cy, ran) == statusOf(cy.result),
                 "cycle " << cy.number << ": drive " << ran << " ran, entered " << idList(checked)
                          << ", cycle result " << statusName(statusOf(cy.result)) << "\n"
                          << o.obs.cycleText(cy));
    else
      PROP_CHECK(o.kase, rule, cy.result == FAIL,
                 "cycle " << cy.number << ": no drive ran but the cycle returned " << statusName(statusOf(cy.result))
                          << "\n"
                          << o.obs.cycleText(cy));
    size_t runningAfter = 0;
    for (uint32_t d : o.ix.drives()) {
      const DriveStatus b = st(cy.before, d).status, a = st(cy.after, d).status;
      runningAfter += a == DriveStatus::Running;
      DriveStatus want = b;
      if (d == ran)
        want = statusOf(cy.result) == IN_PROGRESS ? DriveStatus::Running : DriveStatus::NotRunning;
      else if (examined.count(d))
        want = DriveStatus::NotRunning;  // gated out or not released (step 6)
      else if (ran && b == DriveStatus::Running)
        want = DriveStatus::Interrupted;
      if (want == DriveStatus::Interrupted && b == DriveStatus::Running) cover("a RUNNING drive was interrupted");
      PROP_CHECK(o.kase, rule, a == want,
                 "cycle " << cy.number << ": drive " << d << " went " << host::driveStatusName(b) << " -> "
                          << host::driveStatusName(a) << ", expected " << host::driveStatusName(want) << "\n"
                          << o.obs.cycleText(cy));
    }
    PROP_CHECK(o.kase, rule, runningAfter <= 1, "cycle " << cy.number << ": " << runningAfter << " drives RUNNING");
  }
}

// ---------------------------------------------------------------------------
// Determinism (SPEC §13): the same plan and scenario give the same trace and
// states, on a fresh load too; and with events off the trace is the events-on
// trace without its event lines (the monitor changes nothing).
void determinism(const Observed& o) {
  const char* rule = "Determinism (SPEC §13)";
  std::string error;
  std::unique_ptr<LoadedCore> again = loadCore(o.kase.plan(), error);
  PROP_CHECK(o.kase, rule, again != nullptr, "the plan did not load a second time: " << error);
  const Observation second = again->run(o.scenario, true);
  PROP_CHECK(o.kase, rule, second.trace == o.obs.trace,
             "a fresh load of the same plan gave another trace (" << second.trace.size() << " lines vs "
                                                                 << o.obs.trace.size() << ")");
  for (size_t i = 0; i < o.obs.cycles.size(); ++i)
    PROP_CHECK(o.kase, rule, second.cycles[i].after == o.obs.cycles[i].after,
               "cycle " << i + 1 << ": states differ on a fresh load\n"
                        << o.obs.cycles[i].after.diff(second.cycles[i].after, "first", "second"));
  std::unique_ptr<LoadedCore> third = loadCore(o.kase.plan(), error);
  const Observation off = third->run(o.scenario, false);
  std::vector<std::string> filtered;
  for (const std::string& l : o.obs.trace)
    if (l.compare(0, 6, "event ") != 0) filtered.push_back(l);
  size_t diff = 0;
  while (diff < filtered.size() && diff < off.trace.size() && filtered[diff] == off.trace[diff]) ++diff;
  PROP_CHECK(o.kase, "Determinism: the monitor changes nothing (SPEC §10, §13)", off.trace == filtered,
             "with events off the trace differs at line " << diff + 1 << ": '"
                                                         << (diff < off.trace.size() ? off.trace[diff] : "<end>")
                                                         << "' vs '"
                                                         << (diff < filtered.size() ? filtered[diff] : "<end>") << "'");
  for (size_t i = 0; i < o.obs.cycles.size(); ++i)
    PROP_CHECK(o.kase, "Determinism: the monitor changes nothing (SPEC §10, §13)",
               off.cycles[i].after == o.obs.cycles[i].after,
               "cycle " << i + 1 << ": states differ with events off\n"
                        << o.obs.cycles[i].after.diff(off.cycles[i].after, "events on", "events off"));
}

// ---------------------------------------------------------------------------
// Monitor flags (SPEC §10): with some global flags and the plan's `M N`
// element flags, the monitor receives exactly the events of the all-flags
// run whose global or element flag is set (for sense: the releaser owner's),
// in the same order; the calls and the state, counters included, are the
// same.
void monitorFlags(const Observed& o) {
  const char* rule = "Monitor flags (SPEC §10)";
  const uint8_t global = static_cast<uint8_t>(*uniform(0, 63));
  std::map<uint32_t, uint8_t> flags;  // from the plan's M N lines, the last one winning
  {
    std::istringstream in(planText(o.kase.plan()));
    for (std::string line; std::getline(in, line);) {
      std::istringstream w(line);
      std::vector<std::string> t;
      for (std::string x; w >> x;) t.push_back(x);
      if (!t.empty() && t[0] == "PLAN") t.erase(t.begin());
      if (t.size() != 9 || t[0] != "M" || t[1] != "N") continue;
      uint8_t f = 0;
      for (int b = 0; b < 6; ++b) f = static_cast<uint8_t>(f | ((t[3 + static_cast<size_t>(b)] == "1") << b));
      flags[static_cast<uint32_t>(std::stoul(t[2]))] = f;
    }
  }
  std::string error;
  std::unique_ptr<LoadedCore> again = loadCore(o.kase.plan(), error);
  PROP_CHECK(o.kase, rule, again != nullptr, error);
  const Observation part = again->run(o.scenario, true, global);
  PROP_CHECK(o.kase, rule, part.cycles.size() == o.obs.cycles.size(), "cycle counts differ");
  auto text = [](const Ev& e) {
    std::ostringstream s;
    if (e.type == Ev::Read) s << "read " << e.id << " " << e.value;
    if (e.type == Ev::Call) s << "call " << e.id << " " << e.value << " " << e.check;
    if (e.type == Ev::Monitor)
      s << "event " << host::eventName(e.m.event) << " " << host::kindName(e.m.kind) << " " << e.m.id << " "
        << e.m.senseID << " " << e.m.value;
    return s.str();
  };
  for (size_t i = 0; i < part.cycles.size(); ++i) {
    std::vector<std::string> want, got;
    for (const Ev& e : o.obs.cycles[i].evs) {
      if (e.type == Ev::Monitor) {
        auto it = flags.find(e.m.id);
        const uint8_t f = static_cast<uint8_t>(global | (it == flags.end() ? 0 : it->second));
        if (!(f & eventBit(e.m.event))) continue;
      }
      want.push_back(text(e));
    }
    for (const Ev& e : part.cycles[i].evs) got.push_back(text(e));
    if (want.size() < o.obs.cycles[i].evs.size()) cover("some events were not delivered");
    if (!flags.empty() && global != kAllEvents) cover("element flags delivered events");
    size_t k = 0;
    while (k < want.size() && k < got.size() && want[k] == got[k]) ++k;
    PROP_CHECK(o.kase, rule, want == got,
               "cycle " << i + 1 << " with global flags " << int{global} << ": expected '"
                        << (k < want.size() ? want[k] : "<nothing>") << "', got '"
                        << (k < got.size() ? got[k] : "<nothing>") << "' (entry " << k + 1 << ")\n"
                        << o.obs.cycleText(o.obs.cycles[i]));
    PROP_CHECK(o.kase, "Monitor flags: counters count regardless of flags (SPEC §10)",
               part.cycles[i].after == o.obs.cycles[i].after,
               "cycle " << i + 1 << ": states differ\n" << o.obs.cycles[i].after.diff(part.cycles[i].after, "all flags", "some flags"));
  }
}

}  // namespace

// Default case counts (per ID width) for the Release budget; see README.md.
#define INSTINCT_CORE_PROPERTY(Name, checker, cases)                                   \
  TEST(CoreProperty8, Name) { runCoreProperty(8, checker, cases); }                    \
  TEST(CoreProperty16, Name) { runCoreProperty(16, checker, cases); }

INSTINCT_CORE_PROPERTY(DeoResume, deoResume, 6000)
INSTINCT_CORE_PROPERTY(ApReflex, apReflex, 6000)
INSTINCT_CORE_PROPERTY(CompetenceAndOrGroups, competenceGroups, 6000)
INSTINCT_CORE_PROPERTY(Retries, retries, 6000)
INSTINCT_CORE_PROPERTY(Latching, latching, 6000)
// The same rules on the one plan shape where a drive is interrupted and
// resumed with latched releasers (flexible-latch hysteresis).
TEST(CoreProperty8, LatchingUnderInterruption) { runCoreProperty(8, latching, 2000, genInterruptionCase); }
TEST(CoreProperty16, LatchingUnderInterruption) { runCoreProperty(16, latching, 2000, genInterruptionCase); }
INSTINCT_CORE_PROPERTY(RampingAndFrequency, rampingAndFrequency, 6000)
INSTINCT_CORE_PROPERTY(OneActionPerCycle, actionCalls, 6000)
INSTINCT_CORE_PROPERTY(DriveSelection, driveSelection, 6000)
INSTINCT_CORE_PROPERTY(Determinism, determinism, 3000)
INSTINCT_CORE_PROPERTY(MonitorFlags, monitorFlags, 3000)

}  // namespace instinct::prop
