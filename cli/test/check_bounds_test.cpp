// The bounds of `instinct check` (planBounds) are sound: on every bundled
// plan, under many random worlds, no plan cycle of the core reads more senses
// or calls more actions than the bound, and the nesting equals the core's.
// The largest measured values are printed, so the tightness shows in the log.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "instinct/host/check.h"
#include "instinct/host/plan_file.h"

using namespace instinct;
using namespace instinct::host;
namespace fs = std::filesystem;

namespace {

struct World {
  std::mt19937 rng;
  std::vector<int16_t> values;  // each sense's choice: the plan's thresholds and their neighbours
  std::map<uint16_t, int16_t> sense;
  std::map<uint16_t, Status> outcome;
  size_t reads = 0, actions = 0;
};

int16_t readSense(void* c, uint16_t id) {
  World& w = *static_cast<World*>(c);
  ++w.reads;
  return w.sense.count(id) ? w.sense[id] : 0;
}
Status executeAction(void* c, uint16_t id, int16_t, bool) {
  World& w = *static_cast<World*>(c);
  ++w.actions;
  return w.outcome.count(id) ? w.outcome[id] : SUCCESS;
}

std::vector<fs::path> bundledPlans() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(INSTINCT_PLANS))
    if (e.path().extension() == ".inst") v.push_back(e.path());
  if (fs::is_directory(INSTINCT_SHARED_PLANS))
    for (const auto& e : fs::recursive_directory_iterator(INSTINCT_SHARED_PLANS))
      if (e.path().extension() == ".inst" && e.path().stem().string().find("-Names") == std::string::npos)
        v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

TEST(CheckBounds, NoCycleExceedsTheBoundsOnAnyBundledPlan) {
  if (!fs::is_directory(INSTINCT_SHARED_PLANS))
    std::cout << "[ note ] the plan corpus " << INSTINCT_SHARED_PLANS << " is absent: plans/ only\n";
  for (const fs::path& file : bundledPlans()) {
    HostPlanner<uint16_t> p;
    Diagnostics diags;
    ASSERT_TRUE(p.loadFile(file.string(), /*lenient=*/true, diags)) << file;
    const PlanBounds b = planBounds(p.desc());
    ASSERT_TRUE(b.known);
    EXPECT_EQ(b.nesting + 1, p.core().nestingLevels()) << file;
    // The plan's thresholds, one either side, and the bands' edges.
    std::set<int> cuts = {0};
    std::set<uint16_t> senses, actionIds;
    for (const ElementDesc& e : p.desc().elements) {
      if (e.kind == Kind::Action) actionIds.insert(static_cast<uint16_t>(e[action_field::actionID]));
      if (e.kind != Kind::Drive && e.kind != Kind::CompetenceElement) continue;
      const int base = e.kind == Kind::Drive ? static_cast<int>(drive_field::senseID) : static_cast<int>(ce_field::senseID);
      senses.insert(static_cast<uint16_t>(e[base]));
      for (int edge : {e[base + 2], e[base + 2] - e[base + 3], e[base + 2] + e[base + 3], e[base + 2] - e[base + 4],
                       e[base + 2] + e[base + 4]})
        for (int d : {-1, 0, 1}) cuts.insert(std::clamp(edge + d, -32768, 32767));
    }
    World w;
    for (int v : cuts) w.values.push_back(static_cast<int16_t>(v));
    Env env;
    env.context = &w;
    env.readSense = readSense;
    env.executeAction = executeAction;
    size_t maxReads = 0, maxActions = 0;
    for (uint32_t seed = 1; seed <= 40; ++seed) {
      HostPlanner<uint16_t> fresh;
      ASSERT_TRUE(fresh.loadFile(file.string(), true, diags));
      fresh.setEnv(env);
      w.rng.seed(seed);
      for (int cycle = 0; cycle < 500; ++cycle) {
        // A world that changes a little or a lot between cycles.
        const int changes = static_cast<int>(w.rng() % (seed % 4 == 0 ? 8 : 2));
        for (int k = 0; k < changes && !senses.empty(); ++k) {
          auto it = senses.begin();
          std::advance(it, static_cast<long>(w.rng() % senses.size()));
          w.sense[*it] = w.values[w.rng() % w.values.size()];
        }
        if (!actionIds.empty() && w.rng() % 3 == 0) {
          auto it = actionIds.begin();
          std::advance(it, static_cast<long>(w.rng() % actionIds.size()));
          w.outcome[*it] = static_cast<Status>(w.rng() % 4);
        }
        if (w.rng() % 5 == 0) fresh.processTimers(static_cast<uint16_t>(w.rng() % 3));
        w.reads = w.actions = 0;
        fresh.runPlan();
        ASSERT_LE(w.reads, b.senseReads) << file << " seed " << seed << " cycle " << cycle;
        ASSERT_LE(w.actions, b.actionCalls) << file << " seed " << seed << " cycle " << cycle;
        maxReads = std::max(maxReads, w.reads);
        maxActions = std::max(maxActions, w.actions);
      }
    }
    std::cout << "[ bound ] " << file.filename().string() << ": sense reads bound " << b.senseReads << ", largest seen "
              << maxReads << "; action calls bound " << b.actionCalls << ", largest seen " << maxActions << "\n";
  }
}

TEST(CheckBounds, EntryTriesEveryReleasedCeAboveTheOneThatRuns) {
  // Drive (sense 1) -> competence of three CEs that read senses, the last
  // one over a second competence of two: at worst 1 + 3 + 2 reads.
  const std::string plan =
      "R I 0 0 2 5 1 2\nA A 1 1 0\nA A 2 2 0\nA C 20 0\nA C 30 1\n"
      "A E 21 20 1 3 0 2 2 5 0 0\nA E 22 20 2 2 0 3 2 5 0 0\nA E 23 20 30 1 0 4 2 5 0 0\n"
      "A E 31 30 1 1 0 5 2 5 0 0\nA E 32 30 2 1 0 6 2 5 0 0\n"
      "A D 90 20 5 0 1 2 0 0 0 0 0 0\n";
  HostPlanner<uint8_t> p;
  Diagnostics d;
  ASSERT_TRUE(p.loadText(plan, "t.inst", false, d));
  const PlanBounds b = planBounds(p.desc());
  EXPECT_EQ(b.senseReads, 6u);
  EXPECT_EQ(b.nesting, 2u);
  EXPECT_EQ(b.actionCalls, 1u);
  // TR releasers read nothing: 0 reads all the way down.
  std::string tr = plan;
  for (size_t at; (at = tr.find(" 2 5 0 0\n")) != std::string::npos;) tr.replace(at, 9, " 4 0 0 0\n");
  for (size_t at; (at = tr.find("1 2 0 0 0 0 0 0")) != std::string::npos;) tr.replace(at, 15, "1 4 0 0 0 0 0 0");
  HostPlanner<uint8_t> q;
  ASSERT_TRUE(q.loadText(tr, "t.inst", false, d)) << tr;
  EXPECT_EQ(planBounds(q.desc()).senseReads, 0u);
}

}  // namespace
