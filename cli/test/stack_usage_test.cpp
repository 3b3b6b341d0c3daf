// host/stack_usage.h on small hand-written .s and .su files, and the worst
// plan cycle's step counts (worstCycleCost) on small plans.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "instinct/host/check.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/stack_usage.h"

using namespace instinct;
using namespace instinct::host;
namespace fs = std::filesystem;

namespace {

// One link-time unit: its assembly (functions and their calls) and its .su.
struct Unit {
  std::string s, su;
};

std::string writeElf(const std::string& name, const std::vector<Unit>& units) {
  const fs::path dir = fs::temp_directory_path() / ("instinct_su_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string elf = (dir / (name + ".elf")).string();
  for (size_t k = 0; k < units.size(); ++k) {
    std::ofstream(elf + ".ltrans" + std::to_string(k) + ".s") << units[k].s;
    std::ofstream(elf + ".ltrans" + std::to_string(k) + ".ltrans.su") << units[k].su;
  }
  return elf;
}

std::string fn(const std::string& label, const std::string& body) {
  return "\t.type\t" + label + ", @function\n" + label + ":\n" + body + "\t.size\t" + label + ", .-" + label + "\n";
}

// _Z3topv -> _Z3midv -> (icall); _Z3topv -> _Z4leafv; a naked gate.
const Unit kUnit = {fn("_Z3topv", "\tcall _Z3midv\n\trcall _Z4leafv\n\trjmp .L3\n") +
                        fn("gate", "\tcall _Z4leafv\n\tret\n") + fn("_Z3midv", "\teicall\n\tret\n") +
                        fn("_Z4leafv", "\tret\n"),
                    "a.cpp:1:6:top\t20\tstatic\na.cpp:5:6:mid\t9\tstatic\na.cpp:9:6:leaf\t3\tstatic\n"};

TEST(StackUsage, TheDeepestChainOfFramesWithAnIndirectCallAsItsReturnAddress) {
  const StackGraph g = readStackGraph(writeElf("chain", {kUnit}));
  ASSERT_TRUE(g.error.empty()) << g.error;
  EXPECT_EQ(g.functions.at("_Z3topv").bytes, 20u);
  EXPECT_FALSE(g.functions.at("gate").measured);  // naked: no .su line, matched past
  const StackBound b = worstStack(g, "top", 3);
  ASSERT_TRUE(b.error.empty()) << b.error;
  EXPECT_EQ(b.bytes, 20u + 9u + 3u);  // top, mid, the pointer call's return address
  ASSERT_EQ(b.chain.size(), 3u);
  EXPECT_EQ(b.chain.front(), "top 20");
  EXPECT_EQ(b.chain.back(), "(indirect call) 3");
  // Skipping mid leaves top -> leaf.
  EXPECT_EQ(worstStack(g, "top", 3, {"mid("}).bytes, 23u);
}

TEST(StackUsage, LibgccRoutinesAreCountedFromTheirCode) {
  const Unit u = {fn("_Z3topv", "\tcall __mulsi3\n"), "a.cpp:1:6:top\t10\tstatic\n"};
  const StackBound b = worstStack(readStackGraph(writeElf("lib", {u})), "top", 2);
  ASSERT_TRUE(b.error.empty()) << b.error;
  EXPECT_EQ(b.bytes, 10u + 3 * 2u + 2u);
}

// A link into fewer partitions than an earlier one leaves the earlier's
// extra units beside the ELF; the last link's .ltrans.out says which count.
TEST(StackUsage, OnlyThePartitionsTheLastLinkListedAreRead) {
  const Unit stale = {fn("_Z3topv", "\tcall _Z3topv\n"), "a.cpp:1:6:top\t99\tstatic\n"};
  const std::string elf = writeElf("stale", {kUnit, stale});
  {
    std::ofstream(elf + ".ltrans.out") << "stale.elf.ltrans0.o\n";
    const StackGraph g = readStackGraph(elf);
    ASSERT_TRUE(g.error.empty()) << g.error;
    EXPECT_EQ(g.functions.at("_Z3topv").bytes, 20u);  // the stale unit's top (99 B, recursive) would replace it
    EXPECT_EQ(worstStack(g, "top", 3).bytes, 32u);
  }
  // Without the list every unit found is read: the stale one too.
  fs::remove(elf + ".ltrans.out");
  EXPECT_EQ(readStackGraph(elf).functions.at("_Z3topv").bytes, 99u);
  // A listed unit that is missing is an error, not a smaller graph.
  std::ofstream(elf + ".ltrans.out") << "stale.elf.ltrans0.o\nstale.elf.ltrans1.o\nstale.elf.ltrans2.o\n";
  EXPECT_NE(readStackGraph(elf).error.find("ltrans2.s, which"), std::string::npos);
}

TEST(StackUsage, WhatCannotBeBoundedIsAnErrorNotAGuess) {
  // An unknown routine, recursion, a dynamic frame, a .su line of no function.
  EXPECT_NE(worstStack(readStackGraph(writeElf("ext", {{fn("_Z3topv", "\tcall __mystery\n"), "a.cpp:1:6:top\t4\tstatic\n"}})),
                       "top", 2)
                .error.find("no .s file defines"),
            std::string::npos);
  EXPECT_NE(worstStack(readStackGraph(writeElf("rec", {{fn("_Z3topv", "\tcall _Z3topv\n"), "a.cpp:1:6:top\t4\tstatic\n"}})),
                       "top", 2)
                .error.find("recursive"),
            std::string::npos);
  EXPECT_NE(worstStack(readStackGraph(writeElf("dyn", {{fn("_Z3topv", "\tret\n"), "a.cpp:1:6:top\t4\tdynamic\n"}})),
                       "top", 2)
                .error.find("dynamic"),
            std::string::npos);
  EXPECT_NE(readStackGraph(writeElf("odd", {{fn("_Z3topv", "\tret\n"), "a.cpp:1:6:other\t4\tstatic\n"}}))
                .error.find("matches no function"),
            std::string::npos);
  EXPECT_NE(readStackGraph((fs::temp_directory_path() / "no-such-firmware.elf").string()).error.find("-fstack-usage"),
            std::string::npos);
  // A bounded dynamic frame is bounded.
  EXPECT_TRUE(worstStack(readStackGraph(writeElf("dynb", {{fn("_Z3topv", "\tret\n"), "a.cpp:1:6:top\t4\tdynamic,bounded\n"}})),
                         "top", 2)
                  .error.empty());
}

PlanDesc planOf(const std::string& text) {
  HostPlanner<uint8_t> p;
  Diagnostics d;
  EXPECT_TRUE(p.loadText(text, "t.inst", false, d)) << (d.empty() ? "" : d[0].str());
  return p.desc();
}

TEST(WorstCycle, CountsEveryDriveTheCostliestPathAndTheSort) {
  // Two drives; one over an OR competence of three CEs (a group of two)
  // whose middle CE runs a pattern; the other over an action.
  const PlanDesc plan = planOf(
      "R I 1 1 1 3 2 2\nA A 1 1 0\nA A 2 2 0\nA P 40 \nA L 41 40 1 1\nA C 20 1\n"
      "A E 21 20 1 2 0 0 4 0 0 0\nA E 22 20 40 2 0 0 4 0 0 0\nA E 23 20 1 1 0 0 4 0 0 0\n"
      "A D 90 20 5 0 0 4 0 0 0 0 0 0\nA D 91 2 4 0 0 4 0 0 0 0 0 0\n");
  StepCosts c;
  c.cycle = 100;
  c.drive = 10;
  c.sortDrive = 1;
  c.sortPair = 2;
  c.competence = 50;
  c.ce = 5;
  c.orPair = 3;
  c.pattern = 7;
  CycleWork w;
  const uint64_t cost = worstCycleCost(plan, c, &w);
  EXPECT_EQ(w.drives, 1u);
  EXPECT_EQ(w.sortDrives, 2u);
  EXPECT_EQ(w.sortPairs, 1u);
  EXPECT_EQ(w.competences, 1u);
  EXPECT_EQ(w.ces, 3u);
  EXPECT_EQ(w.orPairs, 3u * 2u);
  EXPECT_EQ(w.patterns, 1u);
  EXPECT_EQ(cost, 100u + 10u + 2u + 2u + 50u + 15u + 18u + 7u);
  // As an AND competence, no OR pairs.
  const PlanDesc andPlan = planOf(
      "R I 1 1 1 3 2 2\nA A 1 1 0\nA A 2 2 0\nA P 40 \nA L 41 40 1 1\nA C 20 0\n"
      "A E 21 20 1 2 0 0 4 0 0 0\nA E 22 20 40 2 0 0 4 0 0 0\nA E 23 20 1 1 0 0 4 0 0 0\n"
      "A D 90 20 5 0 0 4 0 0 0 0 0 0\nA D 91 2 4 0 0 4 0 0 0 0 0 0\n");
  worstCycleCost(andPlan, c, &w);
  EXPECT_EQ(w.orPairs, 0u);
  // When drives cost more than any subtree, the worst cycle runs none.
  c.drive = 1000;
  c.competence = c.ce = c.orPair = c.pattern = 0;
  worstCycleCost(plan, c, &w);
  EXPECT_EQ(w.drives, 2u);
  EXPECT_EQ(w.competences, 0u);
}

}  // namespace
