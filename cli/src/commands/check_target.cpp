#include "check_target.h"

#include <algorithm>
#include <functional>
#include <set>
#include <sstream>

#include "commands.h"
#include "instinct/host/scenario.h"
#if INSTINCT_BENCH_AVR
#include "avr_harness.h"
#endif

namespace instinct::cli {

namespace {

// --- calibration plans ------------------------------------------------------
//
// Each series grows one kind of step (more drives tried, more CEs in a
// competence, a deeper nest...) while the rest of the cycle stays the same,
// and takes the path that does the most work per step: every releaser read
// and failing, latched drives, interrupted drives with flexible hysteresis,
// a resume that tries the whole OR group. A step's cost is then the most
// that one more step added anywhere in its series.

enum Cmp { EQ = 0, NE = 1, GT = 2, LT = 3, TR = 4, FL = 5 };

// A plan written element by element, as `A` command lines.
class CalPlan {
 public:
  uint32_t action(uint32_t actionId) {
    return add(nA_, "A A", {actionId, 0});
  }
  uint32_t drive(uint32_t child, uint32_t priority, int sense = 0, int cmp = TR, int value = 0, int h = 0,
                 int fh = 0, uint32_t interval = 0) {
    return add(nD_, "A D",
               {child, priority, interval, static_cast<uint32_t>(sense), static_cast<uint32_t>(cmp),
                static_cast<uint32_t>(value), static_cast<uint32_t>(h), static_cast<uint32_t>(fh), 0, 0, 0});
  }
  uint32_t competence(bool useOr) { return add(nC_, "A C", {useOr ? 1u : 0u}); }
  uint32_t ce(uint32_t parent, uint32_t child, uint32_t priority, int sense = 0, int cmp = TR, int value = 0,
              int h = 0, int fh = 0, uint32_t retries = 0) {
    return add(nCE_, "A E",
               {parent, child, priority, retries, static_cast<uint32_t>(sense), static_cast<uint32_t>(cmp),
                static_cast<uint32_t>(value), static_cast<uint32_t>(h), static_cast<uint32_t>(fh)});
  }
  uint32_t pattern() { return add(nAP_, "A P", {}); }
  uint32_t ape(uint32_t parent, uint32_t child, uint32_t order) { return add(nAPE_, "A L", {parent, child, order}); }
  std::vector<std::string> lines() const {
    std::vector<std::string> out = {"PLAN R C"};
    std::ostringstream room;
    room << "PLAN R I " << nAP_ << ' ' << nAPE_ << ' ' << nC_ << ' ' << nCE_ << ' ' << nD_ << ' ' << nA_;
    out.push_back(room.str());
    out.insert(out.end(), lines_.begin(), lines_.end());
    return out;
  }

 private:
  uint32_t add(int& count, const char* command, std::vector<uint32_t> fields) {
    const uint32_t id = next_++;
    ++count;
    std::ostringstream l;
    l << "PLAN " << command << ' ' << id;
    for (uint32_t f : fields) l << ' ' << static_cast<int32_t>(f);
    lines_.push_back(l.str());
    return id;
  }
  uint32_t next_ = 1;
  int nAP_ = 0, nAPE_ = 0, nC_ = 0, nCE_ = 0, nD_ = 0, nA_ = 0;
  std::vector<std::string> lines_;
};

struct CalCase {
  std::string series;
  size_t size = 0;
  std::vector<std::string> plan;
  std::string scenario;
  std::vector<std::pair<size_t, host::CycleWork>> measure;  // (cycle from 0, its step counts)
};

host::CycleWork work(uint64_t drives, uint64_t competences = 0, uint64_t ces = 0, uint64_t orPairs = 0,
                     uint64_t patterns = 0) {
  host::CycleWork w;
  w.drives = drives;
  w.competences = competences;
  w.ces = ces;
  w.orPairs = orPairs;
  w.patterns = patterns;
  return w;
}

// A case whose cycles [from, to) all do the same steps.
void addCase(std::vector<CalCase>& cases, const std::string& series, size_t size, const CalPlan& p,
             const std::string& scenario, size_t from, size_t to, const host::CycleWork& w) {
  CalCase c{series, size, p.lines(), scenario, {}};
  for (size_t k = from; k < to; ++k) c.measure.push_back({k, w});
  cases.push_back(c);
}

std::string repeat(const std::string& s, size_t n) {
  std::string out;
  for (size_t i = 0; i < n; ++i) out += s;
  return out;
}

std::vector<CalCase> calibrationCases() {
  std::vector<CalCase> cases;
  const uint32_t kWinAction = 1;  // the winner's action: SUCCESS (the world's default)
  // Drives tried and failing before the one that runs (priority 1, TR).
  enum class DriveWay { Gt, Fl, IntervalOpen, IntervalShut, Interrupted };
  const std::pair<DriveWay, const char*> ways[] = {{DriveWay::Gt, "drive/gt"},
                                                   {DriveWay::Fl, "drive/fl"},
                                                   {DriveWay::IntervalOpen, "drive/interval-open"},
                                                   {DriveWay::IntervalShut, "drive/interval-shut"},
                                                   {DriveWay::Interrupted, "drive/interrupted"}};
  for (const auto& way : ways) {
    for (size_t n = 1; n <= 8; ++n) {
      CalPlan p;
      const uint32_t win = p.action(kWinAction);
      p.drive(win, 1);
      CalCase c;
      c.series = way.second;
      c.size = n;
      std::ostringstream scn;
      for (size_t i = 1; i <= n; ++i) {
        const uint32_t prio = static_cast<uint32_t>(10 + i);
        const int sense = static_cast<int>(i);
        switch (way.first) {
          case DriveWay::Gt: p.drive(win, prio, sense, GT, 100); break;
          case DriveWay::Fl: p.drive(win, prio, 0, FL); break;
          case DriveWay::IntervalOpen: p.drive(win, prio, sense, GT, 100, 0, 0, 1); break;
          case DriveWay::IntervalShut: p.drive(win, prio, sense, GT, 100, 0, 0, 1000); break;
          case DriveWay::Interrupted: {
            const uint32_t act = p.action(static_cast<uint32_t>(10 + i));
            p.drive(act, prio, sense, GT, 100, 50, 60);
            scn << "action " << 10 + i << " P\n";
            break;
          }
        }
      }
      if (way.first == DriveWay::Interrupted) {
        // Each drive in turn starts and is interrupted by the next (all
        // latched), then every sense falls below both bands.
        for (size_t i = 1; i <= n; ++i) scn << "sense " << i << " 200\ncycle 1\n";
        for (size_t i = 1; i <= n; ++i) scn << "sense " << i << " 0\n";
        scn << "cycle 1\n";
        c.measure.push_back({n, work(n)});
      } else if (way.first == DriveWay::IntervalOpen) {
        scn << repeat("timers 1\ncycle 1\n", 3);
        c.measure.push_back({1, work(n)});
        c.measure.push_back({2, work(n)});
      } else {
        scn << "cycle 3\n";
        c.measure.push_back({1, work(n)});
        c.measure.push_back({2, work(n)});
      }
      c.plan = p.lines();
      c.scenario = scn.str();
      cases.push_back(c);
    }
  }
  // Re-sorting the drives: the first cycle sorts (insertion sort), from
  // plan order. Priorities falling in plan order are sorted already; rising
  // ones make every pair swap.
  for (int rising = 0; rising < 2; ++rising) {
    for (size_t n = 2; n <= 8; ++n) {
      CalPlan p;
      const uint32_t win = p.action(kWinAction);
      for (size_t i = 0; i < n; ++i) p.drive(win, static_cast<uint32_t>(rising ? 10 + i : 100 - i));
      CalCase c;
      c.series = rising ? "sort/rising" : "sort/falling";
      c.size = n;
      c.plan = p.lines();
      c.scenario = "cycle 2\n";
      host::CycleWork sorted = work(0);
      sorted.sortDrives = n;
      sorted.sortPairs = rising ? n * (n - 1) / 2 : 0;
      c.measure.push_back({0, sorted});
      c.measure.push_back({1, work(0)});
      cases.push_back(c);
    }
  }
  // A competence's entry: every CE tried, the last (lowest) releases; the
  // scans after it succeeded pass over all of them. Then the same with the
  // last failing too (FAIL, the competence cleared). The first m - 1 fail by
  // `fails` against `value` (the world's senses read 0).
  const auto entry = [&](const std::string& series, size_t m, bool useOr, Cmp fails, int value, Cmp last) {
    CalPlan p;
    const uint32_t win = p.action(kWinAction);
    const uint32_t comp = p.competence(useOr);
    for (size_t i = 1; i <= m; ++i) {
      const uint32_t prio = static_cast<uint32_t>(m + 1 - i);
      if (i < m)
        p.ce(comp, win, prio, 1, fails, value);
      else
        p.ce(comp, win, prio, 0, last);
    }
    p.drive(comp, 5);
    addCase(cases, series, m, p, "cycle 5\n", 1, 5, work(0, 1, m));
  };
  for (int useOr = 0; useOr < 2; ++useOr)
    for (int lastFails = 0; lastFails < 2; ++lastFails)
      for (size_t m = 1; m <= 10; ++m)
        entry(std::string("competence/") + (useOr ? "or" : "and") + (lastFails ? "-fails" : "-entry"), m, useOr != 0,
              GT, 100, lastFails ? FL : TR);
  // The same entry with the failing CEs' releasers of the other kinds that
  // read a sense, whose paths differ from GT's: EQ 100, NE 0, LT -100 fail.
  for (size_t m = 1; m <= 6; ++m) {
    entry("competence/and-entry-eq", m, false, EQ, 100, TR);
    entry("competence/and-entry-ne", m, false, NE, 0, TR);
    entry("competence/and-entry-lt", m, false, LT, -100, TR);
  }
  // An OR competence's resume over one priority group whose releasers all
  // fail: each failing CE scans for the next.
  for (size_t m = 1; m <= 8; ++m) {
    CalPlan p;
    const uint32_t act = p.action(2);
    const uint32_t comp = p.competence(true);
    for (size_t i = 0; i < m; ++i) p.ce(comp, act, 5, 1, GT, 100);
    p.drive(comp, 5);
    addCase(cases, "competence/or-resume", m, p, "action 2 P\nsense 1 200\ncycle 2\nsense 1 0\ncycle 1\n", 2, 3,
            work(0, 1, m, m * m));
  }
  // Nests: competences in competences, patterns in patterns. Their CEs
  // release by a sense read (GT) or without one (TR), and the action at the
  // bottom succeeds, stays in progress (the next cycles resume every level:
  // Drive Execution Optimisation) or fails (the failure climbs every level):
  // each way is a path of its own through the core, and a plan of TR CEs
  // over an action in progress measured 22 cycles a level above a bound
  // fitted on GT CEs over a success alone. Deep enough for any nest the
  // 328P build takes (INSTINCT_MAX_DEPTH 8 there).
  const std::pair<Cmp, const char*> nestReleasers[] = {{GT, "gt"}, {TR, "tr"}};
  // The action's results, cycle by cycle (cycles 1-3 are measured): each
  // level's costliest paths are a resume and the success, failure or error
  // that follows one.
  const std::pair<const char*, const char*> nestOutcomes[] = {
      {"cycle 4\n", "success"},
      {"action 1 P\ncycle 2\naction 1 S\ncycle 2\n", "in-progress-success"},
      {"action 1 P\ncycle 2\naction 1 F\ncycle 2\n", "in-progress-fail"},
      {"action 1 P\ncycle 2\naction 1 E\ncycle 2\n", "in-progress-error"},
      {"action 1 F\ncycle 4\n", "fail"}};
  static_assert(kWinAction == 1, "the outcomes' scenarios name action 1");
  for (const auto& rel : nestReleasers)
    for (const auto& out : nestOutcomes)
      for (size_t d = 1; d <= 8; ++d) {
        CalPlan p;
        uint32_t child = p.action(kWinAction);
        for (size_t k = 0; k < d; ++k) {
          const uint32_t comp = p.competence(false);
          p.ce(comp, child, 1, 1, rel.first, -1000);  // always released: the world's senses read 0
          child = comp;
        }
        p.drive(child, 5);
        addCase(cases, std::string("nest/competence-") + rel.second + "-" + out.second, d, p, out.first, 1, 4,
                work(0, d, d));
      }
  for (const auto& out : nestOutcomes)
    for (size_t d = 1; d <= 8; ++d) {
      CalPlan p;
      uint32_t child = p.action(kWinAction);
      for (size_t k = 0; k < d; ++k) {
        const uint32_t ap = p.pattern();
        p.ape(ap, child, 1);
        p.ape(ap, child, 2);
        child = ap;
      }
      p.drive(child, 5);
      addCase(cases, std::string("nest/pattern-") + out.second, d, p, out.first, 1, 4, work(0, 0, 0, 0, d));
    }
  // Paths that cost no more per step but may cost more once: retries, an
  // action pattern's ERROR (an element of order MAX), a drive interrupted
  // by another, a failing action under an OR competence.
  {
    CalPlan p;
    const uint32_t act = p.action(3);
    const uint32_t comp = p.competence(false);
    p.ce(comp, act, 1, 0, TR, 0, 0, 0, 3);
    p.drive(comp, 5);
    addCase(cases, "misc/retry", 1, p, "action 3 F\ncycle 6\n", 1, 6, work(0, 1, 1));
  }
  {
    CalPlan p;
    const uint32_t act = p.action(3);
    const uint32_t comp = p.competence(true);
    p.ce(comp, act, 2);
    p.ce(comp, act, 2);
    p.ce(comp, act, 1);
    p.drive(comp, 5);
    addCase(cases, "misc/or-fail", 3, p, "action 3 F\ncycle 6\n", 1, 6, work(0, 1, 3, 6));
  }
  {
    CalPlan p;
    const uint32_t act = p.action(3);
    const uint32_t ap = p.pattern();
    p.ape(ap, act, 255);
    p.drive(ap, 5);
    addCase(cases, "misc/pattern-error", 1, p, "cycle 3\n", 1, 3, work(0, 0, 0, 0, 1));
  }
  {
    CalPlan p;
    const uint32_t slow = p.action(4), quick = p.action(5);
    p.drive(slow, 1);
    p.drive(quick, 9, 1, GT, 100);
    addCase(cases, "misc/interrupt", 2, p, "action 4 P\ncycle 2\nsense 1 200\ncycle 2\nsense 1 0\ncycle 2\n", 1, 6, work(1));
  }
  return cases;
}

#if INSTINCT_BENCH_AVR
// A session of t's firmware running the plan of `text` (its command lines,
// or for the image engine its image) under scn.
avrbench::Session sessionFor(const TargetBounds& t, const std::string& text, const host::Scenario& scn, int ids) {
  avrbench::Session s;
  s.imageBuild = t.engine == "image";
  if (s.imageBuild)
    s.image = planImageOf(text, "plan", ids);
  else
    s.planLines = commandLines(text);
  s.mcu = t.target;
  s.elf = t.firmware;
  s.frequency = t.frequency;
  s.idBits = ids;
  avrbench::setScenario(s, scn);
  return s;
}
#endif

// --- from measurements to step costs -----------------------------------------

uint32_t ceilDiv(int64_t num, int64_t den) {
  if (num <= 0 || den <= 0) return 0;
  return static_cast<uint32_t>((num + den - 1) / den);
}

// The most one more step of a series added: over each pair of consecutive
// sizes, for each measured cycle, what the rest of the cycle does not
// explain (`known`) divided by the steps added.
uint32_t steepest(const std::vector<CalibrationPoint>& points, const std::string& prefix,
                  const std::function<uint64_t(const host::CycleWork&)>& steps,
                  const std::function<int64_t(const CalibrationPoint&)>& unexplained) {
  uint32_t best = 0;
  for (const CalibrationPoint& a : points) {
    if (a.series.compare(0, prefix.size(), prefix) != 0) continue;
    for (const CalibrationPoint& b : points)
      if (b.series == a.series && b.cycle == a.cycle && b.size == a.size + 1) {
        const int64_t ds = static_cast<int64_t>(steps(b.work)) - static_cast<int64_t>(steps(a.work));
        best = std::max(best, ceilDiv(unexplained(b) - unexplained(a), ds));
      }
  }
  return best;
}

host::StepCosts fitCosts(const std::vector<CalibrationPoint>& pts) {
  host::StepCosts c;
  const auto measured = [](const CalibrationPoint& p) { return static_cast<int64_t>(p.measured); };
  c.drive = steepest(pts, "drive/", [](const host::CycleWork& w) { return w.drives; }, measured);
  // Sorting: the sorting cycle less the next one (the same but for the sort).
  const auto sortOnly = [&](const CalibrationPoint& p) -> int64_t {
    if (p.cycle != 0) return 0;
    for (const CalibrationPoint& q : pts)
      if (q.series == p.series && q.size == p.size && q.cycle == 1)
        return static_cast<int64_t>(p.measured) - static_cast<int64_t>(q.measured);
    return 0;
  };
  c.sortDrive = steepest(pts, "sort/falling", [](const host::CycleWork& w) { return w.sortDrives; }, sortOnly);
  c.sortPair = steepest(pts, "sort/rising", [](const host::CycleWork& w) { return w.sortPairs; },
                        [&](const CalibrationPoint& p) {
                          return sortOnly(p) - static_cast<int64_t>(p.work.sortDrives * c.sortDrive);
                        });
  c.ce = steepest(pts, "competence/", [](const host::CycleWork& w) { return w.orPairs ? 0 : w.ces; }, measured);
  c.orPair = steepest(pts, "competence/or-resume", [](const host::CycleWork& w) { return w.orPairs; },
                      [&](const CalibrationPoint& p) { return measured(p) - static_cast<int64_t>(p.work.ces * c.ce); });
  c.competence = steepest(pts, "nest/competence", [](const host::CycleWork& w) { return w.competences; },
                          [&](const CalibrationPoint& p) { return measured(p) - static_cast<int64_t>(p.work.ces * c.ce); });
  c.pattern = steepest(pts, "nest/pattern", [](const host::CycleWork& w) { return w.patterns; }, measured);
  // The rest of a cycle: the most any calibration cycle left unexplained.
  uint32_t rest = 0;
  for (const CalibrationPoint& p : pts) {
    const uint64_t explained = p.work.cost(c);  // c.cycle is still 0
    if (p.measured > explained) rest = std::max(rest, static_cast<uint32_t>(p.measured - explained));
  }
  c.cycle = rest;
  return c;
}

}  // namespace

#if INSTINCT_BENCH_AVR

bool haveAvrTargets() { return true; }

TargetBounds targetBounds(const host::PlanDesc& plan, const std::string& target, const std::string& engine, int ids,
                          const std::string& firmwareDir) {
  TargetBounds t;
  t.target = target;
  t.engine = engine;
  t.firmware = firmwareDir + "/bench-" + (engine == "image" ? "image" : "ram") + "-id" + std::to_string(ids) + "-" +
               target + ".elf";
  // Parts with more than 128 KB of flash push a 3-byte return address.
  const uint32_t pcBytes = target == "atmega2560" ? 3 : 2;
  // runPlanOnce: the firmware's out-of-line call of runPlan. runPlan checks
  // a plan that changed since its last check (the load's work, not a plan
  // cycle's: the firmware checks once the plan is in).
  t.stack = host::worstStack(host::readStackGraph(t.firmware), "runPlanOnce", pcBytes, {"::checkNow("});

  const avrbench::ElfInfo info = avrbench::readElf(t.firmware);
  if (!info.error.empty()) {
    t.error = "no bench firmware for " + target + " (" + info.error + ")";
    return t;
  }
  for (const CalCase& c : calibrationCases()) {
    host::Diagnostics diags;
    host::Scenario scn;
    if (!host::parseScenario(c.scenario, c.series, ids, scn, diags)) {
      t.error = "calibration " + c.series + ": bad scenario";
      return t;
    }
    std::string text;
    for (const std::string& l : c.plan) text += l + "\n";
    const avrbench::Run r = avrbench::run(sessionFor(t, text, scn, ids));
    if (!r.error.empty()) {
      t.error = "calibration " + c.series + " " + std::to_string(c.size) + ": " + r.error;
      return t;
    }
    t.maxDepth = r.maxDepth;
    for (const auto& m : c.measure) {
      if (m.first >= r.net.size()) {
        t.error = "calibration " + c.series + ": cycle " + std::to_string(m.first) + " not run";
        return t;
      }
      t.calibration.push_back({c.series, c.size, m.first, m.second, r.net[m.first]});
    }
  }
  t.costs = fitCosts(t.calibration);
  t.costsKnown = true;
  t.cycles = host::worstCycleCost(plan, t.costs, &t.work);
  if (!t.stack.error.empty()) t.error = "stack: " + t.stack.error;
  return t;
}

void measureTarget(TargetBounds& t, const std::string& planText, int ids, const std::vector<host::Scenario>& scenarios) {
  for (size_t i = 0; i < scenarios.size(); ++i) {
    for (int events = 0; events < (i == 0 ? 2 : 1); ++events) {
      avrbench::Session s = sessionFor(t, planText, scenarios[i], ids);
      s.events = events != 0;
      const avrbench::Run r = avrbench::run(s);
      if (!r.error.empty()) {
        t.measureError = r.error;
        return;
      }
      for (uint32_t b : r.stack) t.maxStack = std::max(t.maxStack, b);
      if (events) continue;  // the monitor's own cycles are not in the cycle bound
      for (uint64_t c : r.net) t.maxCycles = std::max(t.maxCycles, c);
      t.measuredCycles += r.net.size();
    }
    ++t.measuredScenarios;
  }
}

#else

bool haveAvrTargets() { return false; }

void measureTarget(TargetBounds& t, const std::string&, int, const std::vector<host::Scenario>&) {
  t.measureError = "no simavr harness in this build";
}

TargetBounds targetBounds(const host::PlanDesc&, const std::string& target, const std::string&, int,
                          const std::string&) {
  TargetBounds t;
  t.target = target;
  t.error = "no simavr harness in this build (libsimavr-dev, libelf-dev)";
  return t;
}

#endif

}  // namespace instinct::cli
