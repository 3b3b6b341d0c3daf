// Helpers of the model's tests: loading plans, scenarios made up from a
// plan, and running the core and the model side by side under a scenario,
// comparing their traces and their state after every cycle.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "instinct/model/model.h"

namespace instinct::modeltest {

namespace fs = std::filesystem;
using Trace = std::vector<std::string>;

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Deterministic pseudo-random numbers (a 64-bit linear congruential
// generator; the high half is the output).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed * 2862933555777941757ull + 3037000493ull) {}
  uint32_t next() {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state_ >> 32);
  }
  uint32_t below(uint32_t n) { return n == 0 ? 0 : next() % n; }
  bool chance(uint32_t percent) { return below(100) < percent; }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(static_cast<uint32_t>(v.size()))]; }

 private:
  uint64_t state_;
};

inline int16_t toInt16(int64_t v) {
  return static_cast<int16_t>(std::max<int64_t>(INT16_MIN, std::min<int64_t>(INT16_MAX, v)));
}

// The senses a plan reads, each with the values worth trying: 0, and around
// every threshold that reads it, at the threshold and one off it, with and
// without either hysteresis.
inline std::map<uint32_t, std::vector<int16_t>> interestingSenseValues(const host::PlanDesc& plan) {
  std::map<uint32_t, std::set<int16_t>> values;
  auto add = [&](int32_t senseID, int32_t comparator, int32_t t, int32_t h, int32_t fh) {
    std::set<int16_t>& v = values[static_cast<uint32_t>(senseID)];
    v.insert(0);
    if (comparator == CMP_TR || comparator == CMP_FL) return;
    for (int64_t shift : {int64_t{0}, int64_t{h}, -int64_t{h}, int64_t{fh}, -int64_t{fh}})
      for (int64_t off : {-1, 0, 1}) v.insert(toInt16(int64_t{t} + shift + off));
  };
  for (const host::ElementDesc& e : plan.elements) {
    using namespace host;
    if (e.kind == Kind::Drive)
      add(e[drive_field::senseID], e[drive_field::comparator], e[drive_field::senseValue], e[drive_field::hysteresis],
          e[drive_field::flexHysteresis]);
    if (e.kind == Kind::CompetenceElement)
      add(e[ce_field::senseID], e[ce_field::comparator], e[ce_field::senseValue], e[ce_field::hysteresis],
          e[ce_field::flexHysteresis]);
  }
  std::map<uint32_t, std::vector<int16_t>> out;
  for (const auto& [id, set] : values) out[id] = std::vector<int16_t>(set.begin(), set.end());
  return out;
}

// A scenario (SPEC §13) of exactly `cycles` plan cycles for this plan: sense
// values around its thresholds that change every few cycles, all four
// outcomes for its actions, and timer ticks (0 included).
inline std::string makeScenario(const host::PlanDesc& plan, uint64_t seed, uint64_t cycles) {
  const auto senses = interestingSenseValues(plan);
  std::vector<uint32_t> senseIds;
  for (const auto& kv : senses) senseIds.push_back(kv.first);
  std::set<uint32_t> actionSet;
  for (const host::ElementDesc& e : plan.elements)
    if (e.kind == Kind::Action) actionSet.insert(static_cast<uint32_t>(e[host::action_field::actionID]));
  const std::vector<uint32_t> actions(actionSet.begin(), actionSet.end());
  const std::vector<uint32_t> ticks = {0, 1, 1, 1, 2, 4, 7, 30, 1000};
  const std::vector<char> outcomes = {'S', 'S', 'F', 'P', 'P', 'E'};

  Random rnd(seed);
  std::ostringstream s;
  s << "# made up by makeScenario, seed " << seed << "\n";
  uint64_t done = 0;
  while (done < cycles) {
    if (!senseIds.empty()) {
      const uint32_t n = rnd.below(3);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t id = rnd.pick(senseIds);
        s << "sense " << id << " " << rnd.pick(senses.at(id)) << "\n";
      }
    }
    if (!actions.empty() && rnd.chance(40)) s << "action " << rnd.pick(actions) << " " << rnd.pick(outcomes) << "\n";
    if (rnd.chance(40)) s << "timers " << rnd.pick(ticks) << "\n";
    const uint64_t k = std::min<uint64_t>(cycles - done, 1 + rnd.below(4));
    s << "cycle " << k << "\n";
    done += k;
  }
  return s.str();
}

inline host::Scenario parseOrFail(const std::string& text, int idBits) {
  host::Scenario s;
  host::Diagnostics d;
  EXPECT_TRUE(host::parseScenario(text, "scenario", idBits, s, d)) << (d.empty() ? "" : d[0].str());
  return s;
}

// Where two traces first differ, with a few lines of context before it.
inline std::string firstDifference(const Trace& a, const Trace& b, const char* aName = "core",
                                   const char* bName = "model") {
  const size_t n = std::min(a.size(), b.size());
  size_t i = 0;
  while (i < n && a[i] == b[i]) ++i;
  if (i == n && a.size() == b.size()) return "identical";
  std::ostringstream s;
  s << "first difference at line " << i + 1 << "\n";
  for (size_t j = i > 8 ? i - 8 : 0; j < i; ++j) s << "    " << a[j] << "\n";
  s << "  " << aName << ": " << (i < a.size() ? a[i] : "<end>") << "\n";
  s << "  " << bName << ": " << (i < b.size() ? b[i] : "<end>") << "\n";
  return s.str();
}

// The result of running one plan under one scenario on the core and on the
// model: both traces, and the first cycle after which their states differ.
struct SideBySide {
  Trace core, model;
  uint64_t cycles = 0;
  uint64_t stateMismatchCycle = 0;  // 0: the states agreed after every cycle
  std::string stateDiff;
};

// Runs the scenario on the core planner (loaded from `text`) and on a Model
// built from its description, with events off or on; compares the state
// after every cycle.
template <class Id>
SideBySide runSideBySide(const std::string& text, bool lenient, const host::Scenario& scenario, bool events) {
  SideBySide out;
  host::HostPlanner<Id> core;
  host::Diagnostics d;
  if (!core.loadText(text, "plan.inst", lenient, d)) {
    ADD_FAILURE() << "the plan does not load: " << (d.empty() ? "" : d[0].str());
    return out;
  }
  model::Model m(core.desc());
  std::vector<host::PlanState> coreStates;

  host::CoreTraceTarget<host::HostPlanner<Id>> coreTarget(core);
  host::TraceOptions copt;
  copt.events = events;
  copt.afterCycle = [&](uint64_t, Status) { coreStates.push_back(host::snapshot(core.core())); };
  host::runScenario(coreTarget, scenario, copt, [&](const std::string& l) { out.core.push_back(l); });

  model::ModelTraceTarget modelTarget(m);
  host::TraceOptions mopt;
  mopt.events = events;
  mopt.afterCycle = [&](uint64_t cycle, Status) {
    ++out.cycles;
    if (out.stateMismatchCycle != 0 || cycle > coreStates.size()) return;
    const host::PlanState ms = m.state();
    if (!(coreStates[cycle - 1] == ms)) {
      out.stateMismatchCycle = cycle;
      out.stateDiff = coreStates[cycle - 1].diff(ms);
    }
  };
  host::runScenario(modelTarget, scenario, mopt, [&](const std::string& l) { out.model.push_back(l); });
  return out;
}

// Expects the core and the model to agree on the plan under the scenario:
// the same trace with events off and on, the same state after every cycle.
template <class Id>
void expectAgreement(const std::string& text, bool lenient, const host::Scenario& scenario,
                     const std::string& what) {
  for (bool events : {false, true}) {
    SCOPED_TRACE(what + (events ? ", events on" : ", events off"));
    const SideBySide r = runSideBySide<Id>(text, lenient, scenario, events);
    EXPECT_EQ(r.cycles, scenario.cycles());
    EXPECT_TRUE(r.core == r.model) << "the traces differ: " << firstDifference(r.core, r.model);
    EXPECT_EQ(r.stateMismatchCycle, 0u) << "the states differ after cycle " << r.stateMismatchCycle << ":\n"
                                        << r.stateDiff;
    if (events) {
      size_t actions = 0, events = 0;
      for (const std::string& l : r.model) {
        actions += l.rfind("action ", 0) == 0;
        events += l.rfind("event ", 0) == 0;
      }
      std::cout << "[ model    ] " << what << ": " << r.cycles << " cycles, " << actions << " actions, " << events
                << " events, " << r.model.size() << " trace lines\n";
    }
  }
}

// The trace of a plan (as .inst text) under a scenario on the model alone.
inline Trace modelTrace(const std::string& planText, const std::string& scenarioText, bool events = false,
                        int idBits = 8) {
  host::Diagnostics d;
  host::PlanDesc desc;
  bool ok = false;
  if (idBits == 8) {
    host::HostPlanner<uint8_t> p;
    ok = p.loadText(planText, "example.inst", false, d);
    desc = p.desc();
  } else {
    host::HostPlanner<uint16_t> p;
    ok = p.loadText(planText, "example.inst", false, d);
    desc = p.desc();
  }
  if (!ok) {
    std::string msg;
    for (const auto& x : d) msg += x.str() + "\n";
    ADD_FAILURE() << "the example plan does not load:\n" << msg;
    return {};
  }
  model::Model m(desc);
  model::ModelTraceTarget target(m);
  host::TraceOptions o;
  o.events = events;
  Trace out;
  host::runScenario(target, parseOrFail(scenarioText, idBits), o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

// Non-blank lines of a text, trimmed.
inline Trace linesOf(const std::string& text) {
  Trace out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    const size_t b = l.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    out.push_back(l.substr(b, l.find_last_not_of(" \t\r") - b + 1));
  }
  return out;
}

}  // namespace instinct::modeltest
