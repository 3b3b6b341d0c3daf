// SPEC §12: what makes a plan well formed, one rule per test, and that a
// plan that is not well formed is never run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/commands.h"

using namespace instinct;

namespace {

const char* codeName(ProblemCode c) {
  switch (c) {
    case ProblemCode::NoDrive: return "NoDrive";
    case ProblemCode::MissingChild: return "MissingChild";
    case ProblemCode::WrongChildKind: return "WrongChildKind";
    case ProblemCode::MissingParent: return "MissingParent";
    case ProblemCode::WrongParentKind: return "WrongParentKind";
    case ProblemCode::EmptyCompetence: return "EmptyCompetence";
    case ProblemCode::EmptyPattern: return "EmptyPattern";
    case ProblemCode::Cycle: return "Cycle";
    case ProblemCode::BadImage: return "BadImage";
    case ProblemCode::TooDeep: return "TooDeep";
  }
  return "?";
}

const char* kindLetters(Kind k) {
  switch (k) {
    case Kind::Action: return "A";
    case Kind::ActionPattern: return "AP";
    case Kind::Competence: return "C";
    case Kind::CompetenceElement: return "CE";
    case Kind::ActionPatternElement: return "APE";
    case Kind::Drive: return "D";
  }
  return "?";
}

// "Code kind id [field N ref R]", as the tests below spell each problem.
std::string describe(const Problem& p) {
  std::ostringstream s;
  s << codeName(p.code);
  if (p.code != ProblemCode::NoDrive) s << " " << kindLetters(p.kind) << " " << p.id;
  if (p.field) s << " field " << +p.field << " ref " << p.ref;
  return s.str();
}

template <class Id>
class Rig {
 public:
  Rig() : buffer_(1u << 16, 0), planner_(config()) {
    monitor_.context = this;
    monitor_.onEvent = [](void* c, const MonitorEvent&) { ++static_cast<Rig*>(c)->events; };
  }

  Planner<Id>& planner() { return planner_; }

  void build(std::initializer_list<const char*> lines) {
    for (const char* l : lines) {
      const CommandResult r = runCommand(planner_, l, std::strlen(l));
      ASSERT_TRUE(r.ok()) << l;
    }
  }
  bool add(const char* l) { return runCommand(planner_, l, std::strlen(l)).ok(); }

  // The problems check() reports, sorted, one string each.
  std::vector<std::string> problems() {
    reported_.clear();
    planner_.check();
    std::vector<std::string> out = reported_;
    std::sort(out.begin(), out.end());
    return out;
  }
  bool check() {
    reported_.clear();
    return planner_.check();
  }
  // One plan cycle; the problems its check reports replace reported().
  Status runPlan() {
    reported_.clear();
    return planner_.runPlan();
  }
  std::vector<std::string> reportedSorted() const {
    std::vector<std::string> out = reported_;
    std::sort(out.begin(), out.end());
    return out;
  }
  const std::vector<std::string>& reported() const { return reported_; }

  void watchEverything() {
    planner_.attachMonitor(&monitor_);
    planner_.setGlobalMonitorFlags(kAllEvents);
  }

  int senseReads = 0;
  int events = 0;
  std::vector<uint16_t> actions;  // actionIDs called

 private:
  std::vector<uint8_t> buffer_;
  Planner<Id> planner_;
  std::vector<std::string> reported_;
  Monitor monitor_;

  PlannerConfig<Id> config() {
    PlannerConfig<Id> c;
    c.buffer = buffer_.data();
    c.bufferSize = buffer_.size();
    c.env.context = this;
    c.env.readSense = [](void* ctx, uint16_t) -> int16_t {
      ++static_cast<Rig*>(ctx)->senseReads;
      return 0;
    };
    c.env.executeAction = [](void* ctx, uint16_t id, int16_t, bool) -> Status {
      static_cast<Rig*>(ctx)->actions.push_back(id);
      return SUCCESS;
    };
    c.problems.context = this;
    c.problems.onProblem = [](void* ctx, const Problem& p) { static_cast<Rig*>(ctx)->reported_.push_back(describe(p)); };
    return c;
  }
};

using Problems = std::vector<std::string>;

// A drive that always releases (TR), with the given child, in 8 bits.
std::string drive(int id, int child, int priority = 10) {
  return "A D " + std::to_string(id) + " " + std::to_string(child) + " " + std::to_string(priority) +
         " 0 0 4 0 0 0 0 0 0";
}

}  // namespace

// ------------------------------------------------------------ well formed

TEST(Wellformed_Accepted, DriveWithAnAction) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 2 7 0", "A D 1 2 10 0 0 4 0 0 0 0 0 0"});
  EXPECT_TRUE(rig.check());
  EXPECT_TRUE(rig.reported().empty());
  EXPECT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.actions, std::vector<uint16_t>{7});
}

TEST(Wellformed_Accepted, ForwardReferencesResolveWhenThePlanIsComplete) {
  // Every reference points at an element added after it.
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1", "A D 1 2 10 0 0 4 0 0 0 0 0 0", "A E 3 2 4 5 0 0 4 0 0 0", "A C 2 0",
             "A L 5 4 6 1", "A P 4", "A A 6 9 0"});
  EXPECT_EQ(rig.problems(), Problems{});
  // D1 -> C2 -> CE3 -> AP4 -> APE5 -> A6 (actionID 9).
  EXPECT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.actions, std::vector<uint16_t>{9});
}

TEST(Wellformed_Accepted, SharedChildrenAreNotCycles) {
  // Two drives and two CEs of two competences all lead to one pattern.
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 2 2 2 1", "A P 10", "A L 11 10 12 1", "A A 12 3 0", "A C 20 0", "A C 21 0",
             "A E 22 20 10 1 0 0 4 0 0 0", "A E 23 21 20 1 0 0 4 0 0 0", "A D 1 21 5 0 0 4 0 0 0 0 0 0",
             "A D 2 20 6 0 0 4 0 0 0 0 0 0"});
  EXPECT_EQ(rig.problems(), Problems{});
}

TEST(Wellformed_Accepted, DeepChainIsAccepted) {
  // D -> C1 -> C2 -> ... -> C40 -> A: deep but acyclic.
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 40 40 1 1", "A A 200 1 0", "A D 250 1 10 0 0 4 0 0 0 0 0 0"});
  for (int c = 1; c <= 40; ++c) {
    const int child = c == 40 ? 200 : c + 1;
    ASSERT_TRUE(rig.add(("A C " + std::to_string(c) + " 0").c_str()));
    ASSERT_TRUE(rig.add(("A E " + std::to_string(100 + c) + " " + std::to_string(c) + " " + std::to_string(child) +
                         " 1 0 0 4 0 0 0")
                            .c_str()));
  }
  EXPECT_EQ(rig.problems(), Problems{});
  rig.planner().runPlan();
  EXPECT_EQ(rig.actions, std::vector<uint16_t>{1});
}

// D -> P1 -> P2 -> ... -> Pn -> A, as 16-bit commands.
void buildPatternChain(Rig<uint16_t>& rig, int n) {
  const std::string nodes = std::to_string(n);
  rig.build({("R I " + nodes + " " + nodes + " 0 0 1 1").c_str(), "A A 60000 1 0",
             "A D 60001 1 10 0 0 4 0 0 0 0 0 0"});
  for (int p = 1; p <= n; ++p) {
    const int child = p == n ? 60000 : p + 1;
    ASSERT_TRUE(rig.add(("A P " + std::to_string(p)).c_str()));
    ASSERT_TRUE(rig.add(("A L " + std::to_string(20000 + p) + " " + std::to_string(p) + " " +
                         std::to_string(child) + " 1")
                            .c_str()));
  }
}

TEST(Wellformed_Depth, ChainAtTheBuildsDepthLimitRuns) {
  // The engine keeps the path in a local array of INSTINCT_MAX_DEPTH nodes.
  Rig<uint16_t> rig;
  buildPatternChain(rig, INSTINCT_MAX_DEPTH);
  EXPECT_EQ(rig.problems(), Problems{});
  EXPECT_EQ(statusOf(rig.planner().runPlan()), SUCCESS);  // each pattern's one APE succeeded
  EXPECT_EQ(rig.actions, std::vector<uint16_t>{1});
}

TEST(Wellformed_Depth, ChainDeeperThanTheLimitIsRefusedAndNeverRun) {
  Rig<uint16_t> rig;
  buildPatternChain(rig, INSTINCT_MAX_DEPTH + 1);
  EXPECT_EQ(rig.problems(), Problems{"TooDeep D 60001 field 2 ref " + std::to_string(INSTINCT_MAX_DEPTH + 1)});
  EXPECT_EQ(rig.planner().runPlan(), ERROR);
  EXPECT_TRUE(rig.actions.empty());
}

// ------------------------------------------------------------- references

TEST(Wellformed_Child, UnresolvedDriveChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 2 7 0", drive(1, 99).c_str()});
  EXPECT_EQ(rig.problems(), Problems{"MissingChild D 1 field 2 ref 99"});
}

TEST(Wellformed_Child, DriveChildZeroIsUnresolved) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 0", drive(1, 0).c_str()});
  EXPECT_EQ(rig.problems(), Problems{"MissingChild D 1 field 2 ref 0"});
}

TEST(Wellformed_Child, UnresolvedCEChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 1 2 1 1", drive(1, 2).c_str(), "A C 2 0", "A E 3 2 98 1 0 0 4 0 0 0", "A E 4 2 0 2 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"MissingChild CE 3 field 3 ref 98", "MissingChild CE 4 field 3 ref 0"}));
}

TEST(Wellformed_Child, UnresolvedAPEChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 2 0 0 1 0", drive(1, 2).c_str(), "A P 2", "A L 3 2 97 1", "A L 4 2 0 2"});
  EXPECT_EQ(rig.problems(), (Problems{"MissingChild APE 3 field 3 ref 97", "MissingChild APE 4 field 3 ref 0"}));
}

TEST(Wellformed_Child, UnresolvedChild16Bit) {
  Rig<uint16_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 2 7 0", "A D 1 60000 600 0 0 4 0 0 0 0 0 0"});
  EXPECT_EQ(rig.problems(), Problems{"MissingChild D 1 field 2 ref 60000"});
}

TEST(Wellformed_ChildKind, ACompetenceElementIsNoChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1", drive(1, 3).c_str(), "A C 2 0", "A E 3 2 4 1 0 0 4 0 0 0", "A A 4 1 0", "A P 5",
             "A L 6 5 3 1"});
  EXPECT_EQ(rig.problems(), (Problems{"WrongChildKind APE 6 field 3 ref 3", "WrongChildKind D 1 field 2 ref 3"}));
}

TEST(Wellformed_ChildKind, ADriveIsNoChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 1 1 2 1", drive(1, 1).c_str(), drive(2, 3).c_str(), "A C 3 0", "A E 4 3 2 1 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"WrongChildKind CE 4 field 3 ref 2", "WrongChildKind D 1 field 2 ref 1"}));
}

TEST(Wellformed_ChildKind, AnActionPatternElementIsNoChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1", drive(1, 6).c_str(), "A C 2 0", "A E 3 2 6 1 0 0 4 0 0 0", "A A 4 1 0", "A P 5",
             "A L 6 5 4 1"});
  EXPECT_EQ(rig.problems(), (Problems{"WrongChildKind CE 3 field 3 ref 6", "WrongChildKind D 1 field 2 ref 6"}));
}

TEST(Wellformed_Parent, CEParentMustBeACompetence) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 5 1 1", drive(1, 2).c_str(), "A C 2 0", "A E 3 2 4 1 0 0 4 0 0 0", "A A 4 1 0", "A P 5",
             "A L 6 5 4 1",
             "A E 7 5 4 1 0 0 4 0 0 0",     // parent is an Action Pattern
             "A E 8 4 4 1 0 0 4 0 0 0",     // parent is an Action
             "A E 9 3 4 1 0 0 4 0 0 0",     // parent is a CE
             "A E 10 1 4 1 0 0 4 0 0 0"});  // parent is a Drive
  EXPECT_EQ(rig.problems(), (Problems{"WrongParentKind CE 10 field 2 ref 1", "WrongParentKind CE 7 field 2 ref 5",
                                      "WrongParentKind CE 8 field 2 ref 4", "WrongParentKind CE 9 field 2 ref 3"}));
}

TEST(Wellformed_Parent, CEParentMustResolve) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 1 3 1 1", drive(1, 2).c_str(), "A C 2 0", "A E 3 2 4 1 0 0 4 0 0 0", "A A 4 1 0",
             "A E 5 77 4 1 0 0 4 0 0 0", "A E 6 0 4 1 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"MissingParent CE 5 field 2 ref 77", "MissingParent CE 6 field 2 ref 0"}));
}

TEST(Wellformed_Parent, APEParentMustBeAnActionPattern) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 4 1 1 1 1", drive(1, 5).c_str(), "A C 2 0", "A E 3 2 4 1 0 0 4 0 0 0", "A A 4 1 0", "A P 5",
             "A L 6 5 4 1",
             "A L 7 2 4 1",    // parent is a Competence
             "A L 8 4 4 1",    // parent is an Action
             "A L 9 66 4 1"});  // parent is no element
  EXPECT_EQ(rig.problems(), (Problems{"MissingParent APE 9 field 2 ref 66", "WrongParentKind APE 7 field 2 ref 2",
                                      "WrongParentKind APE 8 field 2 ref 4"}));
}

// ---------------------------------------------------------------- content

TEST(Wellformed_Empty, CompetenceWithoutElements) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 2 1 1 1", drive(1, 2).c_str(), "A C 2 0", "A C 3 1", "A E 4 3 5 1 0 0 4 0 0 0", "A A 5 1 0"});
  EXPECT_EQ(rig.problems(), Problems{"EmptyCompetence C 2"});
}

TEST(Wellformed_Empty, PatternWithoutElements) {
  Rig<uint8_t> rig;
  rig.build({"R I 2 1 0 0 1 1", drive(1, 2).c_str(), "A P 2", "A P 3", "A L 4 3 5 1", "A A 5 1 0"});
  EXPECT_EQ(rig.problems(), Problems{"EmptyPattern AP 2"});
}

TEST(Wellformed_Empty, AnElementWithAWrongParentDoesNotFillIt) {
  // The only APE names the competence as its parent: the competence is
  // still empty and the pattern too.
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 0 1 1", drive(1, 2).c_str(), "A C 2 0", "A P 3", "A L 4 2 5 1", "A A 5 1 0"});
  EXPECT_EQ(rig.problems(),
            (Problems{"EmptyCompetence C 2", "EmptyPattern AP 3", "WrongParentKind APE 4 field 2 ref 2"}));
}

// The fields of the element with ID id, as `D N` gives them.
template <class Id>
std::vector<uint16_t> fieldsOf(Rig<Id>& rig, Id id) {
  Kind k = Kind::Action;
  Id i = 0;
  EXPECT_TRUE(rig.planner().find(id, k, i)) << id;
  ElementFields e;
  rig.planner().describe(k, i, e);
  return std::vector<uint16_t>(e.f, e.f + e.n);
}

// The check turns references into handles as it checks them: refused at
// the last reference, or at an empty pattern once every reference passed,
// it leaves each as it was built, and the plan, completed, is well formed.
template <class Id>
void refusedLateKeepsReferences(bool emptyPattern) {
  Rig<Id> rig;
  rig.build({"R I 2 3 1 1 1 2", "A D 1 2 10 0 0 4 0 0 0 0 0 0", "A C 2 0", "A E 3 2 6 1 0 0 4 0 0 0", "A A 4 1 0",
             "A A 5 2 0", "A P 6", "A L 7 6 4 1"});
  if (emptyPattern) {
    rig.build({"A L 8 6 5 2", "A P 9"});
    EXPECT_EQ(rig.problems(), Problems{"EmptyPattern AP 9"});
  } else {
    rig.build({"A L 8 9 5 2"});
    EXPECT_EQ(rig.problems(), Problems{"MissingParent APE 8 field 2 ref 9"});
  }
  const uint16_t parent8 = emptyPattern ? 6 : 9;
  EXPECT_EQ(fieldsOf(rig, Id(1)), (std::vector<uint16_t>{1, 2, 10, 0, 0, 4, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(fieldsOf(rig, Id(3)), (std::vector<uint16_t>{3, 2, 6, 1, 0, 0, 4, 0, 0, 0}));
  EXPECT_EQ(fieldsOf(rig, Id(7)), (std::vector<uint16_t>{7, 6, 4, 1}));
  EXPECT_EQ(fieldsOf(rig, Id(8)), (std::vector<uint16_t>{8, parent8, 5, 2}));
  ASSERT_TRUE(rig.add(emptyPattern ? "A L 10 9 4 1" : "A P 9"));
  EXPECT_TRUE(rig.check());
  EXPECT_TRUE(rig.reported().empty());
  EXPECT_EQ(fieldsOf(rig, Id(8)), (std::vector<uint16_t>{8, parent8, 5, 2}));
  EXPECT_NE(rig.planner().runPlan(), ERROR);
}

TEST(Wellformed_Refused, AtTheLastReferenceReferencesStayAsBuilt) {
  refusedLateKeepsReferences<uint8_t>(false);
  refusedLateKeepsReferences<uint16_t>(false);
}

TEST(Wellformed_Refused, AtAnEmptyPatternReferencesStayAsBuilt) {
  refusedLateKeepsReferences<uint8_t>(true);
  refusedLateKeepsReferences<uint16_t>(true);
}

TEST(Wellformed_Drive, PlanWithoutADrive) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 0 1", "A A 1 1 0"});
  EXPECT_EQ(rig.problems(), Problems{"NoDrive"});
  Rig<uint8_t> empty;
  EXPECT_EQ(empty.problems(), Problems{"NoDrive"});
  Rig<uint8_t> reserved;
  reserved.build({"R I 1 1 1 1 1 1"});
  EXPECT_EQ(reserved.problems(), Problems{"NoDrive"});
}

TEST(Wellformed_Ids, DuplicateIdsNeverEnterThePlan) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 0 0 0 1 2", "A A 2 7 0", drive(1, 2).c_str()});
  EXPECT_FALSE(rig.add("A A 2 8 0"));
  EXPECT_FALSE(rig.add("A P 1"));
  EXPECT_EQ(rig.problems(), Problems{});
  EXPECT_EQ(rig.planner().counts()[Kind::Action], 1);
}

// ----------------------------------------------------------------- cycles

TEST(Wellformed_Cycle, CompetenceIsItsOwnChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 1 1 1 0", drive(1, 2).c_str(), "A C 2 0", "A E 3 2 2 1 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), Problems{"Cycle C 2"});
}

TEST(Wellformed_Cycle, PatternIsItsOwnChild) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 2 0 0 1 1", drive(1, 2).c_str(), "A P 2", "A L 3 2 4 1", "A L 5 2 2 2", "A A 4 1 0"});
  EXPECT_EQ(rig.problems(), Problems{"Cycle AP 2"});
}

TEST(Wellformed_Cycle, ThroughSeveralCompetences) {
  // C10 -> C20 -> C30 -> C10; each competence also has a harmless CE.
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 3 6 1 1", drive(1, 10).c_str(), "A A 99 1 0", "A C 10 0", "A C 20 1", "A C 30 0",
             "A E 11 10 20 1 0 0 4 0 0 0", "A E 12 10 99 2 0 0 4 0 0 0", "A E 21 20 99 1 0 0 4 0 0 0",
             "A E 22 20 30 1 0 0 4 0 0 0", "A E 31 30 99 5 0 0 4 0 0 0", "A E 32 30 10 1 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"Cycle C 10", "Cycle C 20", "Cycle C 30"}));
}

TEST(Wellformed_Cycle, CompetenceReachesItselfThroughAPattern) {
  // C2 -> CE3 -> AP4 -> APE5 -> C2.
  Rig<uint8_t> rig;
  rig.build({"R I 1 2 1 1 1 1", drive(1, 2).c_str(), "A C 2 0", "A E 3 2 4 1 0 0 4 0 0 0", "A P 4", "A L 6 4 7 1",
             "A L 5 4 2 2", "A A 7 1 0"});
  EXPECT_EQ(rig.problems(), (Problems{"Cycle AP 4", "Cycle C 2"}));
}

TEST(Wellformed_Cycle, OnlyElementsOnACycleAreReported) {
  // C5 leads into the cycle C2 <-> C3 but is not on it; C3 also leads out
  // of the cycle to C4, which is not on it either.
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 4 5 1 1", drive(1, 5).c_str(), "A A 9 1 0", "A C 2 0", "A C 3 0", "A C 4 0", "A C 5 0",
             "A E 20 2 3 1 0 0 4 0 0 0", "A E 30 3 2 1 0 0 4 0 0 0", "A E 31 3 4 2 0 0 4 0 0 0",
             "A E 40 4 9 1 0 0 4 0 0 0", "A E 50 5 2 1 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"Cycle C 2", "Cycle C 3"}));
}

TEST(Wellformed_Cycle, ElementBetweenTwoCyclesIsNotOnACycle) {
  // C2 <-> C3 -> C4 -> C5 <-> C6: C4 lies between two cycles, on neither.
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 5 6 1 0", drive(1, 2).c_str(), "A C 2 0", "A C 3 0", "A C 4 0", "A C 5 0", "A C 6 0",
             "A E 20 2 3 1 0 0 4 0 0 0", "A E 30 3 2 1 0 0 4 0 0 0", "A E 31 3 4 2 0 0 4 0 0 0",
             "A E 40 4 5 1 0 0 4 0 0 0", "A E 50 5 6 1 0 0 4 0 0 0", "A E 60 6 5 1 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"Cycle C 2", "Cycle C 3", "Cycle C 5", "Cycle C 6"}));
}

TEST(Wellformed_Cycle, CycleNotReachableFromADriveIsStillRefused) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1", drive(1, 9).c_str(), "A A 9 1 0", "A C 2 0", "A E 3 2 4 1 0 0 4 0 0 0", "A P 4",
             "A L 5 4 2 1"});
  EXPECT_EQ(rig.problems(), (Problems{"Cycle AP 4", "Cycle C 2"}));
}

TEST(Wellformed_Cycle, CycleIn16BitPlan) {
  Rig<uint16_t> rig;
  rig.build({"R I 0 0 2 2 1 0", "A D 1 1000 600 0 0 4 0 0 0 0 0 0", "A C 1000 0", "A C 2000 1",
             "A E 1001 1000 2000 300 0 0 4 0 0 0", "A E 2001 2000 1000 300 0 0 4 0 0 0"});
  EXPECT_EQ(rig.problems(), (Problems{"Cycle C 1000", "Cycle C 2000"}));
}

// --------------------------------------------------------- all problems

TEST(Wellformed_AllProblems, ThreeProblemsReportThree) {
  // D1's child is missing, CE3's child is missing, AP4 is empty.
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1", drive(1, 50).c_str(), "A C 2 0", "A E 3 2 8 1 0 0 4 0 0 0", "A P 4", "A A 6 1 0"});
  EXPECT_EQ(rig.problems(),
            (Problems{"EmptyPattern AP 4", "MissingChild CE 3 field 3 ref 8", "MissingChild D 1 field 2 ref 50"}));
}

TEST(Wellformed_AllProblems, DifferentRulesAreAllReported) {
  // A missing child, a parent of the wrong kind (which leaves C2 empty), an
  // empty pattern, and a child of the wrong kind.
  Rig<uint8_t> rig;
  rig.build({"R I 2 1 1 1 2 1", drive(1, 50).c_str(), "A C 2 0", "A E 3 4 6 1 0 0 4 0 0 0", "A P 4", "A P 5",
             "A L 7 5 6 1", "A A 6 1 0", drive(8, 7).c_str()});
  EXPECT_EQ(rig.problems(), (Problems{"EmptyCompetence C 2", "EmptyPattern AP 4", "MissingChild D 1 field 2 ref 50",
                                      "WrongChildKind D 8 field 2 ref 7", "WrongParentKind CE 3 field 2 ref 4"}));
}

TEST(Wellformed_AllProblems, EachProblemIsReportedOnce) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 0 0 0 1 0", drive(1, 50).c_str(), "A P 4"});
  EXPECT_FALSE(rig.check());
  EXPECT_EQ(rig.reported().size(), 2u);
}

// -------------------------------------------------------------- never run

TEST(Wellformed_NeverRun, NotWellFormedPlanReturnsErrorAndCallsNothing) {
  Rig<uint8_t> rig;
  // The drive would read sense 3 and call action 7 if it ran.
  rig.build({"R I 1 0 0 0 1 1", "A A 2 7 0", "A D 1 2 10 0 3 2 -5 0 0 0 0 0", "A P 4"});
  rig.watchEverything();
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(rig.planner().runPlan(), ERROR);
    rig.planner().processTimers(10);
  }
  EXPECT_EQ(rig.senseReads, 0);
  EXPECT_TRUE(rig.actions.empty());
  EXPECT_EQ(rig.events, 0);
}

TEST(Wellformed_NeverRun, EachKindOfProblemStopsThePlan) {
  const std::vector<std::vector<const char*>> plans = {
      {"R I 0 0 0 0 0 1", "A A 2 7 0"},                                                       // no drive
      {"R I 0 0 0 0 1 1", "A A 2 7 0", "A D 1 3 10 0 0 4 0 0 0 0 0 0"},                      // missing child
      {"R I 1 1 0 0 2 1", "A A 2 7 0", "A D 1 4 10 0 0 4 0 0 0 0 0 0", "A P 4", "A L 3 4 2 1",
       "A D 9 3 20 0 0 4 0 0 0 0 0 0"},                                                      // child of a wrong kind
      {"R I 1 1 1 0 1 1", "A A 2 7 0", "A D 1 2 10 0 0 4 0 0 0 0 0 0", "A C 5 0"},          // empty competence
      {"R I 1 0 0 0 1 1", "A A 2 7 0", "A D 1 2 10 0 0 4 0 0 0 0 0 0", "A P 5"},            // empty pattern
      {"R I 1 2 0 0 1 1", "A A 2 7 0", "A D 1 2 10 0 0 4 0 0 0 0 0 0", "A P 5", "A L 6 5 5 1",
       "A L 8 2 2 1"},                                                                       // APE parent an action
      {"R I 1 2 0 0 1 1", "A A 2 7 0", "A D 1 2 10 0 0 4 0 0 0 0 0 0", "A P 5", "A L 6 5 5 1"},  // cycle
  };
  for (const auto& plan : plans) {
    Rig<uint8_t> rig;
    for (const char* l : plan) ASSERT_TRUE(rig.add(l)) << l;
    rig.watchEverything();
    EXPECT_EQ(rig.planner().runPlan(), ERROR) << plan.back();
    EXPECT_TRUE(rig.actions.empty()) << plan.back();
    EXPECT_EQ(rig.senseReads + rig.events, 0) << plan.back();
  }
}

// ---------------------------------------------------------------- re-check

TEST(Wellformed_Recheck, AddingToARunningPlanIsCheckedBeforeTheNextCycle) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 2 2", "A A 2 7 0", drive(1, 2, 10).c_str()});
  rig.watchEverything();
  ASSERT_EQ(rig.planner().runPlan(), SUCCESS);
  ASSERT_EQ(rig.actions, std::vector<uint16_t>{7});
  // A second drive whose child does not exist yet: the plan stops.
  ASSERT_TRUE(rig.add("A D 3 4 20 0 0 4 0 0 0 0 0 0"));
  rig.events = 0;
  EXPECT_EQ(rig.runPlan(), ERROR);
  EXPECT_EQ(rig.reportedSorted(), Problems{"MissingChild D 3 field 2 ref 4"});
  EXPECT_EQ(rig.actions.size(), 1u);
  EXPECT_EQ(rig.events, 0);
  // Its child arrives: the plan is whole again and the new, higher drive runs.
  ASSERT_TRUE(rig.add("A A 4 8 0"));
  EXPECT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.actions, (std::vector<uint16_t>{7, 8}));
  EXPECT_GT(rig.events, 0);
}

TEST(Wellformed_Recheck, AWellFormedAdditionRunsInTheNextCycle) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 2 2", "A A 2 7 0", drive(1, 2, 10).c_str()});
  ASSERT_EQ(rig.planner().runPlan(), SUCCESS);
  ASSERT_TRUE(rig.add("A A 4 8 0"));
  ASSERT_TRUE(rig.add(drive(3, 4, 30).c_str()));
  EXPECT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.actions, (std::vector<uint16_t>{7, 8}));
}

TEST(Wellformed_Recheck, ClearingThePlanStopsIt) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 2 7 0", drive(1, 2).c_str()});
  ASSERT_EQ(rig.planner().runPlan(), SUCCESS);
  ASSERT_TRUE(rig.add("R C"));
  EXPECT_EQ(rig.runPlan(), ERROR);
  EXPECT_EQ(rig.reportedSorted(), Problems{"NoDrive"});
  ASSERT_TRUE(rig.add("R I 0 0 0 0 1 1"));
  EXPECT_EQ(rig.planner().runPlan(), ERROR);
  rig.build({"A A 2 9 0", drive(1, 2).c_str()});
  EXPECT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.actions, (std::vector<uint16_t>{7, 9}));
}

// ------------------------------------------- 16-bit IDs: the check's table

// IDs above 255 whose low bytes, and so hash slots, collide: the check's
// 16-bit table (planner.h, Lookup) tells them apart, finds each kind, and
// the duplicate test tells an ID from others with its low byte.
TEST(Wellformed_Ids16, CollidingIdsResolve) {
  Rig<uint16_t> rig;
  rig.build({"R I 1 2 1 2 1 3", "A D 257 513 600 0 0 4 0 0 0 0 0 0", "A C 513 0", "A E 769 513 1025 300 0 0 4 0 0 0",
             "A E 1281 513 1537 200 0 0 4 0 0 0", "A A 1025 7 0", "A A 1537 8 0", "A P 1793", "A L 2049 1793 2305 1",
             "A L 2306 1793 1025 2", "A A 2305 9 0"});
  EXPECT_TRUE(rig.check());
  EXPECT_EQ(rig.reported(), Problems{});
  EXPECT_NE(rig.planner().runPlan(), ERROR);
  EXPECT_EQ(rig.actions, (std::vector<uint16_t>{7}));  // the higher CE's action
}

TEST(Wellformed_Ids16, ProblemsWithCollidingIdsAreReportedAsWith8Bits) {
  Rig<uint16_t> rig;
  rig.build({"R I 1 3 1 3 1 1", "A D 257 769 600 0 0 4 0 0 0 0 0 0",  // child is a CE
             "A C 513 0", "A E 769 513 1025 300 0 0 4 0 0 0",
             "A E 1281 1025 1025 200 0 0 4 0 0 0",  // parent is an Action
             "A E 1537 2049 1025 100 0 0 4 0 0 0",  // parent is no element (its low byte is in use)
             "A A 1025 7 0", "A P 1793",
             "A L 2305 1793 60001 1",  // child is no element
             "A L 2561 1793 1025 2", "A L 2817 513 1025 3"});  // parent is a Competence
  EXPECT_EQ(rig.problems(), (Problems{"MissingChild APE 2305 field 3 ref 60001", "MissingParent CE 1537 field 2 ref 2049",
                                      "WrongChildKind D 257 field 2 ref 769", "WrongParentKind APE 2817 field 2 ref 513",
                                      "WrongParentKind CE 1281 field 2 ref 1025"}));
}

TEST(Wellformed_Ids16, DuplicateIdsAboveAByteAreRefused) {
  Rig<uint16_t> rig;
  rig.build({"R I 0 0 0 0 1 4", "A A 1000 7 0", "A A 2000 8 0", "A D 3000 1000 600 0 0 4 0 0 0 0 0 0"});
  EXPECT_FALSE(rig.add("A A 2000 9 0"));      // below the highest, its low byte in use
  EXPECT_FALSE(rig.add("A P 1000"));          // another kind
  EXPECT_TRUE(rig.add("A A 1256 9 0"));       // 1000's low byte, but not in use
  EXPECT_FALSE(rig.add("A A 1256 9 0"));
  EXPECT_EQ(rig.planner().counts()[Kind::Action], 3);
  EXPECT_TRUE(rig.check());
  ASSERT_TRUE(rig.add("R C"));
  ASSERT_TRUE(rig.add("R I 0 0 0 0 1 1"));
  EXPECT_TRUE(rig.add("A A 2000 8 0"));  // R C forgot the IDs
}

// A plan with more elements than the table takes is checked by searching
// the plan, with the same outcome.
TEST(Wellformed_Ids16, APlanTooLargeForTheTableIsCheckedToo) {
  Rig<uint16_t> rig;
  const int n = INSTINCT_CHECK_SLOTS;  // more than 4/5 of the slots
  ASSERT_TRUE(rig.add(("R I 0 0 0 0 2 " + std::to_string(n)).c_str()));
  for (int i = 0; i < n; ++i) ASSERT_TRUE(rig.add(("A A " + std::to_string(300 + i) + " 7 0").c_str()));
  ASSERT_TRUE(rig.add("A D 1 300 600 0 0 4 0 0 0 0 0 0"));
  ASSERT_TRUE(rig.add("A D 2 299 500 0 0 4 0 0 0 0 0 0"));
  EXPECT_EQ(rig.problems(), Problems{"MissingChild D 2 field 2 ref 299"});
}
