// The real 2016 plans (INSTINCT_SHARED_PLANS): every .inst file loads —
// names files as names, plans strictly where they can, 16-bit or leniently
// where they must — and runs 10,000 cycles of a generated scenario with the
// same trace on the core (plan in RAM) and the image engine, events on and
// off, at most one action per cycle, the same every time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "instinct/image.h"

using namespace instinct;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = INSTINCT_SHARED_PLANS;

#define REQUIRE_CORPUS()                                                                                     \
  do {                                                                                                       \
    if (!fs::is_directory(kCorpus))                                                                          \
      GTEST_SKIP() << "the plan corpus folder " << kCorpus.string() << " is absent: corpus tests skipped"; \
  } while (0)

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every .inst file under the corpus, recursively, in a stable order.
std::vector<fs::path> instFiles() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(kCorpus))
    if (e.is_regular_file() && e.path().extension() == ".inst") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string rel(const fs::path& p) { return fs::relative(p, kCorpus).string(); }

// True when every line that is not blank or a comment is a names line.
bool onlyNames(const std::string& text) {
  std::istringstream in(text);
  bool any = false;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find("//"));
    std::istringstream w(line);
    std::string first;
    if (!(w >> first)) continue;
    if (first == "PLAN" && !(w >> first)) continue;
    if (first != "PELEM" && first != "RACTION" && first != "RSENSE") return false;
    any = true;
  }
  return any;
}

// How a plan file loads: the narrowest ID width, strict if possible.
struct LoadMode {
  int bits = 8;
  bool lenient = false;
};

template <class Id>
bool loads(const fs::path& p, bool lenient, host::Diagnostics* out = nullptr) {
  host::HostPlanner<Id> planner;
  host::Diagnostics d;
  const bool ok = planner.loadFile(p.string(), lenient, d);
  if (out) *out = d;
  return ok;
}

bool modeOf(const fs::path& p, LoadMode& m) {
  if (loads<uint8_t>(p, false)) m = {8, false};
  else if (loads<uint16_t>(p, false)) m = {16, false};
  else if (loads<uint8_t>(p, true)) m = {8, true};
  else if (loads<uint16_t>(p, true)) m = {16, true};
  else return false;
  return true;
}

// Deterministic pseudo-random numbers (xorshift32).
class Rng {
 public:
  explicit Rng(uint32_t seed) : s_(seed ? seed : 1) {}
  uint32_t next() {
    s_ ^= s_ << 13;
    s_ ^= s_ >> 17;
    s_ ^= s_ << 5;
    return s_;
  }
  uint32_t below(uint32_t n) { return next() % n; }

 private:
  uint32_t s_;
};

int16_t clamp16(int64_t v) { return static_cast<int16_t>(std::max<int64_t>(-32768, std::min<int64_t>(32767, v))); }

// A scenario of `cycles` plan cycles over the plan's senses and actions:
// sense values around each releaser's threshold (± hysteresis ± 1) that
// change every few cycles, all four action outcomes, and timer ticks.
std::string generateScenario(const host::PlanDesc& plan, uint32_t seed, uint64_t cycles) {
  std::map<uint32_t, std::set<int16_t>> values;  // senseID -> interesting values
  auto addReleaser = [&](int senseID, int cmp, int t, int h, int fh) {
    std::set<int16_t>& v = values[static_cast<uint32_t>(senseID)];
    v.insert(0);
    if (cmp == CMP_TR || cmp == CMP_FL) return;
    for (int64_t d : {0, h, -h, fh, -fh})
      for (int64_t e : {-1, 0, 1}) v.insert(clamp16(int64_t{t} + d + e));
  };
  for (const auto& e : plan.elements) {
    if (e.kind == Kind::Drive)
      addReleaser(e[host::drive_field::senseID], e[host::drive_field::comparator], e[host::drive_field::senseValue],
                  e[host::drive_field::hysteresis], e[host::drive_field::flexHysteresis]);
    if (e.kind == Kind::CompetenceElement)
      addReleaser(e[host::ce_field::senseID], e[host::ce_field::comparator], e[host::ce_field::senseValue],
                  e[host::ce_field::hysteresis], e[host::ce_field::flexHysteresis]);
  }
  std::set<uint32_t> actionSet;
  for (const auto& e : plan.elements)
    if (e.kind == Kind::Action) actionSet.insert(static_cast<uint32_t>(e[host::action_field::actionID]));
  const std::vector<uint32_t> actions(actionSet.begin(), actionSet.end());
  std::vector<std::pair<uint32_t, std::vector<int16_t>>> senses;
  for (const auto& kv : values) senses.push_back({kv.first, std::vector<int16_t>(kv.second.begin(), kv.second.end())});

  Rng rng(seed);
  std::ostringstream s;
  s << "# generated, seed " << seed << "\n";
  const char outcomes[] = {'S', 'F', 'P', 'E'};
  const uint32_t ticks[] = {0, 1, 1, 1, 2, 3, 5, 10, 100};
  uint64_t done = 0;
  while (done < cycles) {
    const uint32_t changes = senses.empty() ? 0 : 1 + rng.below(2);
    for (uint32_t i = 0; i < changes; ++i) {
      const auto& sense = senses[rng.below(static_cast<uint32_t>(senses.size()))];
      s << "sense " << sense.first << " " << sense.second[rng.below(static_cast<uint32_t>(sense.second.size()))]
        << "\n";
    }
    if (!actions.empty() && rng.below(3) == 0)
      s << "action " << actions[rng.below(static_cast<uint32_t>(actions.size()))] << " " << outcomes[rng.below(4)]
        << "\n";
    if (rng.below(2) == 0) s << "timers " << ticks[rng.below(sizeof(ticks) / sizeof(ticks[0]))] << "\n";
    const uint64_t k = std::min<uint64_t>(cycles - done, 1 + rng.below(5));
    s << "cycle " << k << "\n";
    done += k;
  }
  return s.str();
}

using Trace = std::vector<std::string>;

template <class Id>
Trace coreTrace(const fs::path& p, const LoadMode& m, const host::Scenario& s, bool events) {
  host::HostPlanner<Id> planner;
  host::Diagnostics d;
  EXPECT_TRUE(planner.loadFile(p.string(), m.lenient, d));
  Trace out;
  host::CoreTraceTarget<host::HostPlanner<Id>> target(planner);
  host::TraceOptions o;
  o.events = events;
  host::runScenario(target, s, o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

template <class Id>
Trace imageTrace(const fs::path& p, const LoadMode& m, const host::Scenario& s, bool events) {
  host::HostPlanner<Id> planner;
  host::Diagnostics d;
  EXPECT_TRUE(planner.loadFile(p.string(), m.lenient, d));
  std::vector<uint8_t> image(imageBytes(planner.core().counts()));
  EXPECT_EQ(writeImage(planner.core(), image.data(), image.size()), image.size());
  std::vector<uint8_t> rt(ImagePlanner<Id, RamMem>::runtimeBytesFor(image.data(), image.size()));
  ImagePlanner<Id, RamMem> ip{Env()};
  EXPECT_TRUE(ip.attach(image.data(), image.size(), rt.data(), rt.size()));
  Trace out;
  host::CoreTraceTarget<ImagePlanner<Id, RamMem>> target(ip);
  host::TraceOptions o;
  o.events = events;
  host::runScenario(target, s, o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

// Where two traces first differ, for a readable failure.
std::string firstDifference(const Trace& a, const Trace& b) {
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return "line " + std::to_string(i + 1) + ": '" + a[i] + "' vs '" + b[i] + "'";
  if (a.size() != b.size()) return "lengths " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  return "identical";
}

Trace withoutEvents(const Trace& t) {
  Trace out;
  for (const auto& l : t)
    if (l.rfind("event ", 0) != 0) out.push_back(l);
  return out;
}

constexpr uint64_t kCycles = 10000;

template <class Id>
void checkPlan(const fs::path& p, const LoadMode& m) {
  host::HostPlanner<Id> planner;
  host::Diagnostics d;
  ASSERT_TRUE(planner.loadFile(p.string(), m.lenient, d));
  const uint32_t seed = 20161130u + static_cast<uint32_t>(planner.desc().elements.size());
  const std::string text = generateScenario(planner.desc(), seed, kCycles);
  ASSERT_EQ(text, generateScenario(planner.desc(), seed, kCycles)) << "the generator is not deterministic";
  host::Scenario s;
  host::Diagnostics sd;
  ASSERT_TRUE(host::parseScenario(text, "generated", IdTraits<Id>::kBits, s, sd)) << sd[0].str();
  ASSERT_EQ(s.cycles(), kCycles);

  const Trace core = coreTrace<Id>(p, m, s, false);
  const Trace coreEvents = coreTrace<Id>(p, m, s, true);
  const Trace image = imageTrace<Id>(p, m, s, false);
  const Trace imageEvents = imageTrace<Id>(p, m, s, true);
  EXPECT_TRUE(core == image) << "core and image differ without events, " << firstDifference(core, image);
  EXPECT_TRUE(coreEvents == imageEvents) << "core and image differ with events, "
                                         << firstDifference(coreEvents, imageEvents);
  // Watching changes nothing: the event trace minus its event lines is the
  // plain trace.
  const Trace stripped = withoutEvents(coreEvents);
  EXPECT_TRUE(stripped == core) << "events change the run, " << firstDifference(stripped, core);
  // The same run again gives the same trace.
  const Trace again = coreTrace<Id>(p, m, s, true);
  EXPECT_TRUE(again == coreEvents) << "the run is not deterministic, " << firstDifference(again, coreEvents);

  // Every cycle has its line and its result, and calls at most one action.
  uint64_t cycles = 0, results = 0, actionCycles = 0;
  int actionsThisCycle = 0;
  std::set<char> outcomes;
  for (const auto& l : core) {
    if (l.rfind("cycle ", 0) == 0) {
      ++cycles;
      EXPECT_EQ(l, "cycle " + std::to_string(cycles));
      actionsThisCycle = 0;
    } else if (l.rfind("action ", 0) == 0) {
      ++actionsThisCycle;
      if (actionsThisCycle == 1) ++actionCycles;
      EXPECT_LE(actionsThisCycle, 1) << "cycle " << cycles << " called a second action: " << l;
      outcomes.insert(l.back());
    } else if (l.rfind("result ", 0) == 0) {
      ++results;
    }
  }
  EXPECT_EQ(cycles, kCycles);
  EXPECT_EQ(results, kCycles);
  // The scenario exercised the plan: actions ran, with all four outcomes.
  EXPECT_GT(actionCycles, kCycles / 20) << "the generated scenario hardly runs the plan";
  EXPECT_EQ(outcomes, (std::set<char>{'S', 'F', 'P', 'E'}));
  std::cout << "[ corpus   ] " << rel(p) << ": " << kCycles << " cycles, " << actionCycles
            << " with an action, " << core.size() << " trace lines, " << coreEvents.size() << " with events ("
            << m.bits << "-bit IDs" << (m.lenient ? ", lenient" : "") << ")\n";
}

}  // namespace

// ------------------------------------------------------------------ loading

TEST(Corpus_Load, EveryInstFileLoads) {
  REQUIRE_CORPUS();
  const auto files = instFiles();
  ASSERT_FALSE(files.empty()) << "no .inst file under " << kCorpus.string();
  int plans = 0, namesFiles = 0;
  for (const fs::path& p : files) {
    SCOPED_TRACE(rel(p));
    if (onlyNames(readAll(p))) {
      ++namesFiles;
      host::Names names;
      host::Diagnostics d;
      EXPECT_TRUE(host::loadNamesFile(p.string(), 8, names, d)) << (d.empty() ? "" : d[0].str());
      EXPECT_FALSE(names.empty());
      // As a plan it has no drive.
      host::Diagnostics pd;
      EXPECT_FALSE(loads<uint8_t>(p, false, &pd));
      ASSERT_EQ(pd.size(), 1u);
      EXPECT_EQ(pd[0].message, "the plan has no drive");
      std::cout << "[ corpus   ] " << rel(p) << ": names file, " << names.elements.size() << " elements, "
                << names.actions.size() << " actions, " << names.senses.size() << " senses\n";
      continue;
    }
    ++plans;
    LoadMode m;
    ASSERT_TRUE(modeOf(p, m)) << "loads neither strictly nor leniently, with 8- or 16-bit IDs";
    std::cout << "[ corpus   ] " << rel(p) << ": loads with " << m.bits << "-bit IDs"
              << (m.lenient ? ", leniently" : ", strictly") << "\n";
  }
  EXPECT_GT(plans, 0);
  std::cout << "[ corpus   ] " << plans << " plans, " << namesFiles << " names files\n";
}

TEST(Corpus_Load, R5AndRobotWorldPlansLoadStrictlyWith8BitIds) {
  REQUIRE_CORPUS();
  for (const char* f : {"r5/Plan6.inst", "r5/Plan1.inst", "robotworld/DiaPlan3.inst"}) {
    const fs::path p = kCorpus / f;
    if (!fs::exists(p)) continue;
    host::Diagnostics d;
    EXPECT_TRUE(loads<uint8_t>(p, false, &d)) << f << ": " << (d.empty() ? "" : d[0].str());
    EXPECT_TRUE(d.empty()) << f;
  }
}

TEST(Corpus_Load, Plan6NamesNameElementsOfPlan6) {
  REQUIRE_CORPUS();
  const fs::path plan = kCorpus / "r5/Plan6.inst", namesFile = kCorpus / "r5/Plan6-Names.inst";
  if (!fs::exists(plan) || !fs::exists(namesFile)) GTEST_SKIP() << "r5/Plan6.inst or its names are absent";
  host::HostPlanner<uint8_t> p;
  host::Diagnostics d;
  ASSERT_TRUE(p.loadFile(plan.string(), false, d));
  host::Names names;
  ASSERT_TRUE(host::loadNamesFile(namesFile.string(), 8, names, d));
  EXPECT_EQ(names.elements.size(), p.desc().elements.size());
  for (const auto& kv : names.elements) EXPECT_NE(p.desc().find(kv.first), nullptr) << kv.second << "=" << kv.first;
}

TEST(Corpus_Load, MonitorPlanStrictLoadNamesItsStrayLines) {
  REQUIRE_CORPUS();
  const fs::path p = kCorpus / "robotworld/DiaMonitorPlan3.inst";
  if (!fs::exists(p)) GTEST_SKIP() << "robotworld/DiaMonitorPlan3.inst is absent";
  const std::string text = readAll(p);
  // The stray lines are those that start with "HighByte".
  std::vector<int> stray;
  {
    std::istringstream in(text);
    int n = 0;
    for (std::string l; std::getline(in, l);)
      if (++n, l.rfind("HighByte", 0) == 0) stray.push_back(n);
  }
  ASSERT_EQ(stray.size(), 3u);

  host::Diagnostics d16;
  EXPECT_FALSE(loads<uint16_t>(p, false, &d16));
  ASSERT_EQ(d16.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d16[i].file, p.string());
    EXPECT_EQ(d16[i].line, stray[i]);
    EXPECT_EQ(d16[i].column, 1);
    EXPECT_EQ(d16[i].message, "unknown command 'HighByte'");
    EXPECT_FALSE(d16[i].warning);
  }
  // With 8-bit IDs the drive's priority 600 is refused as well.
  host::Diagnostics d8;
  EXPECT_FALSE(loads<uint8_t>(p, false, &d8));
  bool priority = false;
  for (const auto& x : d8)
    if (x.message == "A D: priority 600 does not fit an 8-bit ID (0..255)") priority = true;
  EXPECT_TRUE(priority);
  // Leniently with 16-bit IDs it loads, the three lines skipped with warnings.
  host::Diagnostics dl;
  EXPECT_TRUE(loads<uint16_t>(p, true, &dl));
  ASSERT_EQ(dl.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(dl[i].warning);
    EXPECT_EQ(dl[i].line, stray[i]);
  }
  LoadMode m;
  ASSERT_TRUE(modeOf(p, m));
  EXPECT_EQ(m.bits, 16);
  EXPECT_TRUE(m.lenient);
}

// ------------------------------------------------------------------ running

TEST(Corpus_Run, CoreAndImageAgreeOnGeneratedScenarios) {
  REQUIRE_CORPUS();
  int ran = 0;
  for (const fs::path& p : instFiles()) {
    if (onlyNames(readAll(p))) continue;
    SCOPED_TRACE(rel(p));
    LoadMode m;
    ASSERT_TRUE(modeOf(p, m));
    if (m.bits == 8) checkPlan<uint8_t>(p, m);
    else checkPlan<uint16_t>(p, m);
    ++ran;
  }
  EXPECT_GT(ran, 0);
}
