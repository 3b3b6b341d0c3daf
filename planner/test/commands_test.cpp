// SPEC §11: the text command set, as the core's interpreter (commands.h)
// takes it line by line: every command, every refusal, and the syntax.
// Each refusal is checked to change nothing: the element counts, the bytes
// used, the highest ID, the plan ID, the room, every element read back with
// D N and D C, and the monitor flags are the same before and after.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/commands.h"
#include "instinct/image.h"

using namespace instinct;

namespace {

const char* refusalName(Refusal r) {
  switch (r) {
    case Refusal::None: return "None";
    case Refusal::UnknownCommand: return "UnknownCommand";
    case Refusal::MissingField: return "MissingField";
    case Refusal::ExtraField: return "ExtraField";
    case Refusal::NotANumber: return "NotANumber";
    case Refusal::OutOfRange: return "OutOfRange";
    case Refusal::DuplicateId: return "DuplicateId";
    case Refusal::NoRoom: return "NoRoom";
    case Refusal::NotFound: return "NotFound";
    case Refusal::ReadOnly: return "ReadOnly";
  }
  return "?";
}

// 1-based column of the n-th (1-based) word of a line, words separated by
// spaces or tabs; one past the end when the line has fewer words.
int wordColumn(const std::string& line, int n) {
  int seen = 0;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    if (++seen == n) return static_cast<int>(i + 1);
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
  }
  return static_cast<int>(line.size() + 1);
}

// 1-based column where field `field` (1-based; 0: the command) of a command
// line starts, worked out from the words of the line: an optional PLAN, two
// command letters, then the fields. A missing field is at the end of the
// line, before any comment.
int fieldColumn(const std::string& line, int field) {
  size_t end = std::min(line.find("//"), line.find_first_of("\r\n"));
  if (end == std::string::npos) end = line.size();
  const std::string body = line.substr(0, end);
  int first = 1;
  const size_t b = body.find_first_not_of(" \t");
  if (b != std::string::npos && body.compare(b, 4, "PLAN") == 0 &&
      (b + 4 == body.size() || body[b + 4] == ' ' || body[b + 4] == '\t'))
    first = 2;
  const int word = field == 0 ? first : first + 1 + field;
  const int c = wordColumn(body, word);
  return c;
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

std::string joinWords(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : " ") + x;
  return s;
}

// A core planner on a zeroed buffer, a world that records what it is asked,
// and the reply lines of the last command.
template <class Id>
class Rig {
 public:
  explicit Rig(size_t bufferBytes = 1u << 16) : buffer_(bufferBytes, 0), planner_(config()) {
    output_.context = this;
    output_.line = [](void* ctx, const char* t, uint8_t n) { static_cast<Rig*>(ctx)->replies_.emplace_back(t, n); };
  }

  Planner<Id>& planner() { return planner_; }

  CommandResult cmd(const std::string& line) {
    replies_.clear();
    return runCommand(planner_, line.data(), line.size(), &output_);
  }
  // The same by parseCommand and executeCommand, the way of any target,
  // without runCommand's own ways for a Planner.
  CommandResult parsedCmd(const std::string& line) {
    replies_.clear();
    ParsedCommand pc;
    const CommandResult r = parseCommand<Id>(line.data(), line.size(), pc);
    return r.ok() ? executeCommand(planner_, pc, &output_) : r;
  }
  const std::vector<std::string>& replies() const { return replies_; }

  // Runs a command that must be accepted and print exactly one line.
  std::string ask(const std::string& line) {
    const CommandResult r = cmd(line);
    EXPECT_TRUE(r.ok()) << line << ": " << refusalName(r.refusal);
    EXPECT_EQ(replies_.size(), 1u) << line;
    return replies_.empty() ? std::string("<nothing>") : replies_[0];
  }

  // Runs commands that must all be accepted.
  void build(std::initializer_list<const char*> lines) {
    for (const char* l : lines) {
      const CommandResult r = cmd(l);
      ASSERT_TRUE(r.ok()) << l << ": " << refusalName(r.refusal) << " field " << +r.field;
    }
  }

  // Everything a command could change, as the commands themselves show it.
  std::string snapshot() {
    std::ostringstream s;
    s << "S C " << ask("S C") << "\nS S " << ask("S S") << "\nD H " << ask("D H") << "\nI R " << ask("I R") << "\n";
    s << "room";
    for (uint8_t k = 0; k < kKinds; ++k) s << " " << +planner_.capacity().n[k];
    s << "\n";
#if INSTINCT_MONITOR
    s << "global flags " << +planner_.globalMonitorFlags() << "\n";
#endif
    for (uint32_t id : scanIds()) {
      const std::string n = std::to_string(id);
      if (!cmd("D N " + n).ok()) continue;
      s << replies_.at(0) << " | ";
      cmd("D C " + n);
      s << replies_.at(0);
#if INSTINCT_MONITOR
      Kind k;
      Id i;
      if (planner_.find(static_cast<Id>(id), k, i)) s << " | flags " << +planner_.monitorFlags(k, i);
#endif
      s << "\n";
    }
    replies_.clear();
    return s.str();
  }

  int senseReads = 0;
  int actionCalls = 0;
  Status actionResult = SUCCESS;
  int16_t senseValue = 0;

 private:
  std::vector<uint8_t> buffer_;
  Planner<Id> planner_;
  std::vector<std::string> replies_;
  Output output_;

  PlannerConfig<Id> config() {
    PlannerConfig<Id> c;
    c.buffer = buffer_.data();
    c.bufferSize = buffer_.size();
    c.env.context = this;
    c.env.readSense = [](void* ctx, uint16_t) -> int16_t {
      Rig* r = static_cast<Rig*>(ctx);
      ++r->senseReads;
      return r->senseValue;
    };
    c.env.executeAction = [](void* ctx, uint16_t, int16_t, bool) -> Status {
      Rig* r = static_cast<Rig*>(ctx);
      ++r->actionCalls;
      return r->actionResult;
    };
    return c;
  }

  // Every 8-bit ID; with 16-bit IDs the low ones and the top ones.
  static std::vector<uint32_t> scanIds() {
    std::vector<uint32_t> ids;
    const uint32_t max = IdTraits<Id>::kMax;
    for (uint32_t i = 1; i <= std::min<uint32_t>(max, 300); ++i) ids.push_back(i);
    if (max > 300)
      for (uint32_t i = max - 5; i <= max; ++i) ids.push_back(i);
    return ids;
  }
};

// The command is refused for `why`, names `field` at `column`, prints
// nothing and changes nothing.
template <class Id>
void expectRefused(Rig<Id>& rig, const std::string& line, Refusal why, int field, int column = -1) {
  SCOPED_TRACE("command '" + line + "'");
  if (column < 0) column = fieldColumn(line, field);
  const std::string before = rig.snapshot();
  const CommandResult r = rig.cmd(line);
  EXPECT_STREQ(refusalName(r.refusal), refusalName(why));
  EXPECT_EQ(+r.field, field);
  EXPECT_EQ(+r.column, column);
  EXPECT_TRUE(rig.replies().empty());
  EXPECT_EQ(rig.snapshot(), before);
}

// A plan with every kind, and room for one more of each.
template <class Id>
void buildBase(Rig<Id>& rig) {
  rig.build({"R I 2 2 2 2 2 3",
             "A A 10 7 -3",
             "A A 11 8 100",
             "A P 20",
             "A L 21 20 10 1",
             "A C 30 0",
             "A E 31 30 11 5 0 1 2 -7 3 4",
             "A D 40 30 9 500 2 3 -100 -5 6 1 2 3"});
}

}  // namespace

// ---------------------------------------------------------------- commands

TEST(Commands_Add, EveryKindReadsBackWithDN) {
  Rig<uint8_t> rig;
  buildBase(rig);
  EXPECT_EQ(rig.ask("D N 10"), "A A 10 7 -3");
  EXPECT_EQ(rig.ask("D N 11"), "A A 11 8 100");
  EXPECT_EQ(rig.ask("D N 20"), "A P 20");
  EXPECT_EQ(rig.ask("D N 21"), "A L 21 20 10 1");
  EXPECT_EQ(rig.ask("D N 30"), "A C 30 0");
  EXPECT_EQ(rig.ask("D N 31"), "A E 31 30 11 5 0 1 2 -7 3 4");
  EXPECT_EQ(rig.ask("D N 40"), "A D 40 30 9 500 2 3 -100 -5 6 1 2 3");
}

TEST(Commands_Add, SignedAndExtremeFieldsReadBackExactly8Bit) {
  Rig<uint8_t> rig;
  const char* lines[] = {
      "A D 5 6 255 65535 255 255 -32768 32767 -1 255 255 255",
      "A D 7 0 0 0 0 0 32767 -32768 0 0 0 0",
      "A E 9 0 0 255 255 255 255 -32768 255 255",
      "A E 8 255 255 0 0 0 0 32767 0 0",
      "A A 11 255 -32768",
      "A A 12 0 32767",
      "A L 13 255 255 255",
      "A L 14 0 0 0",
      "A C 15 1",
      "A C 16 0",
      "A P 255",
      "A P 1",
  };
  rig.build({"R I 2 2 2 2 2 2"});
  for (const char* l : lines) ASSERT_TRUE(rig.cmd(l).ok()) << l;
  for (const char* l : lines) EXPECT_EQ(rig.ask("D N " + split(l)[2]), l);
}

TEST(Commands_Add, SignedAndExtremeFieldsReadBackExactly16Bit) {
  Rig<uint16_t> rig;
  const char* lines[] = {
      "A D 5 6 65535 65535 65535 255 -32768 32767 -1 65535 65535 65535",
      "A D 7 0 0 0 0 0 32767 -32768 0 0 0 0",
      "A E 9 0 0 65535 65535 65535 255 -32768 65535 65535",
      "A E 8 65535 65535 0 0 0 0 32767 0 0",
      "A A 11 65535 -32768",
      "A A 12 0 32767",
      "A L 13 65535 65535 65535",
      "A L 14 0 0 0",
      "A C 15 1",
      "A C 300 0",
      "A P 65535",
      "A P 1",
  };
  rig.build({"R I 2 2 2 2 2 2"});
  for (const char* l : lines) ASSERT_TRUE(rig.cmd(l).ok()) << l;
  for (const char* l : lines) EXPECT_EQ(rig.ask("D N " + split(l)[2]), l);
}

TEST(Commands_Add, ReadsBackTheSameOnceThePlanHasRun) {
  // Two CEs and two APEs added against their run order, so linking reorders
  // their records; D N still shows each exactly as it was added.
  Rig<uint8_t> rig;
  const char* lines[] = {
      "A D 1 2 10 0 0 4 0 0 0 0 0 0",
      "A C 2 0",
      "A E 3 2 6 1 0 0 4 -9 0 0",
      "A E 4 2 5 9 2 0 4 9 1 2",
      "A P 5",
      "A L 7 5 8 3",
      "A L 9 5 8 1",
      "A A 8 3 -1",
      "A A 6 4 1",
  };
  rig.build({"R I 1 2 1 2 1 3"});
  for (const char* l : lines) ASSERT_TRUE(rig.cmd(l).ok()) << l;
  EXPECT_NE(rig.planner().runPlan(), ERROR);
  EXPECT_EQ(rig.actionCalls, 1);
  for (const char* l : lines) EXPECT_EQ(rig.ask("D N " + split(l)[2]), l);
  // Adding to a plan that has run keeps every element as it was added.
  ASSERT_TRUE(rig.cmd("A A 10 5 5").ok());
  for (const char* l : lines) EXPECT_EQ(rig.ask("D N " + split(l)[2]), l);
  EXPECT_EQ(rig.ask("D N 10"), "A A 10 5 5");
}

TEST(Commands_Reset, RCClearsThePlanAndItsRoom) {
  Rig<uint8_t> rig;
  buildBase(rig);
  ASSERT_TRUE(rig.cmd("R C").ok());
  EXPECT_TRUE(rig.replies().empty());
  EXPECT_EQ(rig.ask("S C"), "0 0 0 0 0 0");
  EXPECT_EQ(rig.ask("D H"), "0");
  EXPECT_EQ(rig.cmd("D N 10").refusal, Refusal::NotFound);
  // The room went with the plan.
  expectRefused(rig, "A P 1", Refusal::NoRoom, 0, 1);
}

TEST(Commands_Reset, RIClearsAndReservesRoomPerKindInItsOrder) {
  Rig<uint8_t> rig;
  buildBase(rig);
  // nAP nAPE nC nCE nD nA
  ASSERT_TRUE(rig.cmd("R I 1 2 3 4 5 6").ok());
  EXPECT_EQ(rig.ask("S C"), "0 0 0 0 0 0");
  EXPECT_EQ(rig.cmd("D N 40").refusal, Refusal::NotFound);
  const Counts<uint8_t>& room = rig.planner().capacity();
  EXPECT_EQ(room[Kind::ActionPattern], 1);
  EXPECT_EQ(room[Kind::ActionPatternElement], 2);
  EXPECT_EQ(room[Kind::Competence], 3);
  EXPECT_EQ(room[Kind::CompetenceElement], 4);
  EXPECT_EQ(room[Kind::Drive], 5);
  EXPECT_EQ(room[Kind::Action], 6);
  // Exactly that many of each kind fit.
  const char letters[] = {'P', 'L', 'C', 'E', 'D', 'A'};
  const char* tails[] = {"", " 0 0 0", " 0", " 0 0 0 0 0 0 0 0 0", " 0 0 0 0 0 0 0 0 0 0 0", " 0 0"};
  int id = 1;
  for (int k = 0; k < 6; ++k) {
    for (int n = 0; n <= k; ++n, ++id) {
      const std::string l = std::string("A ") + letters[k] + " " + std::to_string(id) + tails[k];
      EXPECT_TRUE(rig.cmd(l).ok()) << l;
    }
    expectRefused(rig, std::string("A ") + letters[k] + " 200" + tails[k], Refusal::NoRoom, 0, 1);
  }
  EXPECT_EQ(rig.ask("S C"), "1 2 3 4 5 6");
}

TEST(Commands_Reset, RIAcceptsZeroAndMaxCounts) {
  Rig<uint8_t> rig(Planner<uint8_t>::bytesFor(Counts<uint8_t>{{255, 255, 255, 255, 255, 255}}));
  EXPECT_TRUE(rig.cmd("R I 0 0 0 0 0 0").ok());
  EXPECT_TRUE(rig.cmd("R I 255 255 255 255 255 255").ok());
  EXPECT_EQ(rig.planner().capacity()[Kind::Drive], 255);
}

TEST(Commands_Monitor, MNSetsOneElementsFlagsInCommandOrder) {
  Rig<uint8_t> rig;
  buildBase(rig);
  ASSERT_TRUE(rig.cmd("M N 31 1 0 1 0 0 1").ok());
  EXPECT_TRUE(rig.replies().empty());
  Kind k;
  uint8_t i;
  ASSERT_TRUE(rig.planner().find(31, k, i));
  // executed, success, inProgress, fail, error, sense = bits 0..5
  EXPECT_EQ(rig.planner().monitorFlags(k, i),
            eventBit(Event::Executed) | eventBit(Event::InProgress) | eventBit(Event::Sense));
  ASSERT_TRUE(rig.cmd("M N 31 0 1 0 1 1 0").ok());
  EXPECT_EQ(rig.planner().monitorFlags(k, i), eventBit(Event::Success) | eventBit(Event::Fail) | eventBit(Event::Error));
  // Other elements keep theirs.
  ASSERT_TRUE(rig.planner().find(40, k, i));
  EXPECT_EQ(rig.planner().monitorFlags(k, i), 0);
  EXPECT_EQ(rig.planner().globalMonitorFlags(), 0);
}

TEST(Commands_Monitor, MGSetsTheGlobalFlags) {
  Rig<uint8_t> rig;
  buildBase(rig);
  ASSERT_TRUE(rig.cmd("M G 1 1 1 1 1 1").ok());
  EXPECT_EQ(rig.planner().globalMonitorFlags(), kAllEvents);
  ASSERT_TRUE(rig.cmd("M G 0 0 0 0 0 1").ok());
  EXPECT_EQ(rig.planner().globalMonitorFlags(), eventBit(Event::Sense));
  // M G needs no plan.
  Rig<uint8_t> empty;
  EXPECT_TRUE(empty.cmd("M G 1 0 0 0 0 0").ok());
  EXPECT_EQ(empty.planner().globalMonitorFlags(), eventBit(Event::Executed));
}

TEST(Commands_Display, DHShowsTheHighestId) {
  Rig<uint8_t> rig;
  EXPECT_EQ(rig.ask("D H"), "0");
  rig.build({"R I 3 0 0 0 0 0", "A P 5", "A P 200", "A P 17"});
  EXPECT_EQ(rig.ask("D H"), "200");
  Rig<uint16_t> wide;
  wide.build({"R I 2 0 0 0 0 0", "A P 65535", "A P 3"});
  EXPECT_EQ(wide.ask("D H"), "65535");
}

TEST(Commands_Display, DCShowsIdExecutionsAndSuccesses) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 1 7 0", "A D 2 1 5 0 0 4 0 0 0 0 0 0"});
  EXPECT_EQ(rig.ask("D C 1"), "1 0 0");
  EXPECT_EQ(rig.ask("D C 2"), "2 0 0");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.ask("D C 1"), "1 3 3");
  EXPECT_EQ(rig.ask("D C 2"), "2 3 3");
  rig.actionResult = FAIL;
  EXPECT_EQ(rig.planner().runPlan(), FAIL);
  EXPECT_EQ(rig.ask("D C 1"), "1 4 3");
  EXPECT_EQ(rig.ask("D C 2"), "2 4 3");
}

TEST(Commands_Display, DCOfANewPlanIsZeroEvenInReusedMemory) {
  // §2: counters start at 0. R I reuses the same buffer; the counters of
  // the new plan's elements must not show the old plan's.
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 1 7 0", "A D 2 1 5 0 0 4 0 0 0 0 0 0"});
  for (int i = 0; i < 3; ++i) rig.planner().runPlan();
  ASSERT_EQ(rig.ask("D C 1"), "1 3 3");
  rig.build({"R I 0 0 0 0 1 1", "A A 1 7 0", "A D 2 1 5 0 0 4 0 0 0 0 0 0"});
  EXPECT_EQ(rig.ask("D C 1"), "1 0 0");
  EXPECT_EQ(rig.ask("D C 2"), "2 0 0");
}

TEST(Commands_Status, SCCountsEachKindInRIOrder) {
  Rig<uint8_t> rig;
  EXPECT_EQ(rig.ask("S C"), "0 0 0 0 0 0");
  buildBase(rig);
  // AP APE C CE D A
  EXPECT_EQ(rig.ask("S C"), "1 1 1 1 1 2");
  rig.build({"A A 12 1 1", "A P 22"});
  EXPECT_EQ(rig.ask("S C"), "2 1 1 1 1 3");
}

TEST(Commands_Status, SSGrowsWithEachElementAndIgnoresUnusedRoom) {
  Rig<uint8_t> rig;
  rig.build({"R I 2 2 2 2 2 3"});
  const long empty = std::stol(rig.ask("S S"));
  long last = empty;
  for (const char* l : {"A A 10 7 -3", "A P 20", "A L 21 20 10 1", "A C 30 0", "A E 31 30 11 5 0 1 2 -7 3 4",
                        "A D 40 30 9 500 2 3 -100 -5 6 1 2 3"}) {
    ASSERT_TRUE(rig.cmd(l).ok());
    const long now = std::stol(rig.ask("S S"));
    EXPECT_GT(now, last) << l;
    last = now;
    EXPECT_EQ(static_cast<size_t>(now), Planner<uint8_t>::bytesFor(rig.planner().counts()));
  }
  // The same elements with far more room reserved use the same bytes.
  Rig<uint8_t> roomy;
  roomy.build({"R I 9 9 9 9 9 9", "A A 10 7 -3", "A P 20", "A L 21 20 10 1", "A C 30 0",
               "A E 31 30 11 5 0 1 2 -7 3 4", "A D 40 30 9 500 2 3 -100 -5 6 1 2 3"});
  EXPECT_EQ(std::stol(roomy.ask("S S")), last);
}

TEST(Commands_Status, SSIsLargerWith16BitIds) {
  Rig<uint8_t> narrow;
  Rig<uint16_t> wide;
  for (const char* l : {"R I 1 1 1 1 1 1", "A A 10 7 -3", "A P 20", "A L 21 20 10 1", "A C 30 0",
                        "A E 31 30 11 5 0 1 2 -7 3 4", "A D 40 30 9 500 2 3 -100 -5 6 1 2 3"}) {
    ASSERT_TRUE(narrow.cmd(l).ok());
    ASSERT_TRUE(wide.cmd(l).ok());
  }
  EXPECT_GT(std::stol(wide.ask("S S")), std::stol(narrow.ask("S S")));
}

TEST(Commands_PlanId, ISSetsAndIRReads) {
  Rig<uint8_t> rig;
  EXPECT_EQ(rig.ask("I R"), "0");
  ASSERT_TRUE(rig.cmd("I S 1234").ok());
  EXPECT_TRUE(rig.replies().empty());
  EXPECT_EQ(rig.ask("I R"), "1234");
  // The plan ID is 16 bits wide even with 8-bit element IDs.
  ASSERT_TRUE(rig.cmd("I S 65535").ok());
  EXPECT_EQ(rig.ask("I R"), "65535");
  ASSERT_TRUE(rig.cmd("I S 0").ok());
  EXPECT_EQ(rig.ask("I R"), "0");
}

TEST(Commands_Output, RepliesNeedNoOutput) {
  Rig<uint8_t> rig;
  buildBase(rig);
  Planner<uint8_t>& p = rig.planner();
  for (const char* l : {"D H", "D N 10", "D C 10", "S C", "S S", "I R"})
    EXPECT_TRUE(runCommand(p, l, std::strlen(l)).ok()) << l;
}

TEST(Commands_Parse, SplitsFieldsWithTheirColumns) {
  ParsedCommand pc;
  const std::string l = "PLAN A E 31 30\t11 5 0 1 2 -7 3 4 // comment";
  const CommandResult r = parseCommand<uint8_t>(l.data(), l.size(), pc);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(pc.group, 'A');
  EXPECT_EQ(pc.letter, 'E');
  ASSERT_EQ(pc.n, 10);
  const int want[] = {31, 30, 11, 5, 0, 1, 2, -7, 3, 4};
  for (int f = 0; f < 10; ++f) {
    EXPECT_EQ(static_cast<int16_t>(pc.v[f]), want[f]) << "field " << f + 1;
    EXPECT_EQ(pc.col[f], wordColumn(l, f + 4)) << "field " << f + 1;
  }
  EXPECT_EQ(pc.commandColumn, 6);
}

TEST(Commands_Parse, LengthBoundsTheLine) {
  Rig<uint8_t> rig;
  rig.build({"R I 2 0 0 0 0 0"});
  const char* l = "A P 5 6";
  // Only the first 5 characters are the command: "A P 5".
  ASSERT_TRUE(runCommand(rig.planner(), l, 5).ok());
  EXPECT_EQ(rig.ask("D N 5"), "A P 5");
}

// ------------------------------------------------------------------ syntax

TEST(Commands_Syntax, CommentsAnywhere) {
  Rig<uint8_t> rig;
  rig.build({"R I 4 0 0 0 0 1 // room", "// a whole line of comment", "   // indented comment", "A P 5 // five",
             "A P 6// six, no space", "A P 7 //", "//A P 8", "A A 9 1 -2//x"});
  EXPECT_EQ(rig.ask("S C"), "3 0 0 0 0 1");
  EXPECT_EQ(rig.cmd("D N 8").refusal, Refusal::NotFound);
  EXPECT_EQ(rig.ask("D N 6"), "A P 6");
  EXPECT_EQ(rig.ask("D N 9"), "A A 9 1 -2");
  EXPECT_EQ(rig.ask("D H // highest"), "9");
  // A single slash is not a comment.
  expectRefused(rig, "A A 10 1 2/3", Refusal::NotANumber, 3, 10);
}

TEST(Commands_Syntax, CrLfEndings) {
  Rig<uint8_t> rig;
  rig.build({"R I 3 0 0 0 0 1\r\n", "A P 5\r\n", "A P 6\r", "\r\n", "A A 7 1 -4\r\n", "A P 8 // c\r\n"});
  EXPECT_EQ(rig.ask("S C\r\n"), "3 0 0 0 0 1");
  EXPECT_EQ(rig.ask("D N 7\r\n"), "A A 7 1 -4");
}

TEST(Commands_Syntax, TabsAndSpacesSeparateWords) {
  Rig<uint8_t> rig;
  rig.build({"R\tI\t1 0 0 0 0 1", "\tA\tP\t5\t", "  A   A \t 7  1\t\t-4  "});
  EXPECT_EQ(rig.ask("D N 5"), "A P 5");
  EXPECT_EQ(rig.ask("D N 7"), "A A 7 1 -4");
}

TEST(Commands_Syntax, PlanPrefix) {
  Rig<uint8_t> rig;
  rig.build({"PLAN R I 2 0 0 0 0 0", "PLAN A P 5", "PLAN\tA P 6"});
  EXPECT_EQ(rig.ask("PLAN S C"), "2 0 0 0 0 0");
  EXPECT_EQ(rig.ask("PLAN D N 5"), "A P 5");
  EXPECT_EQ(rig.ask("PLAN D N 6"), "A P 6");
  // The column of a refused command is that of its first letter after PLAN.
  expectRefused(rig, "  PLAN   A P 7", Refusal::NoRoom, 0, 10);
  // PLAN must be a word of its own.
  expectRefused(rig, "PLANA P 8", Refusal::UnknownCommand, 0, 1);
  expectRefused(rig, "plan A P 8", Refusal::UnknownCommand, 0, 1);
}

TEST(Commands_Syntax, LeadingMinusAndLeadingZeros) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 0 0 0 0 3", "A A 1 2 -1", "A A 2 2 -0", "A A 003 007 -00042"});
  EXPECT_EQ(rig.ask("D N 1"), "A A 1 2 -1");
  EXPECT_EQ(rig.ask("D N 2"), "A A 2 2 0");
  EXPECT_EQ(rig.ask("D N 3"), "A A 3 7 -42");
  // A minus sign makes a number: an unsigned field then refuses it as out
  // of range, not as "not a number".
  expectRefused(rig, "A P -5", Refusal::OutOfRange, 1, 5);
  expectRefused(rig, "A P -0", Refusal::OutOfRange, 1, 5);
}

TEST(Commands_Syntax, NamesLinesAreIgnored) {
  Rig<uint8_t> rig;
  buildBase(rig);
  const std::string before = rig.snapshot();
  for (const char* l : {"PELEM Explore=40", "RACTION SetSpeed=7", "RSENSE Sonar=1", "PLAN PELEM x=1",
                        "  RSENSE\tLight=3 // comment", "PELEM"}) {
    const CommandResult r = rig.cmd(l);
    EXPECT_TRUE(r.ok()) << l;
    EXPECT_TRUE(rig.replies().empty()) << l;
  }
  EXPECT_EQ(rig.snapshot(), before);
}

TEST(Commands_Syntax, BlankLinesDoNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  const std::string before = rig.snapshot();
  for (const char* l : {"", " ", "\t \t", "\r\n", "PLAN", "PLAN // nothing"}) EXPECT_TRUE(rig.cmd(l).ok()) << l;
  EXPECT_EQ(rig.snapshot(), before);
}

// ---------------------------------------------------------------- refusals

TEST(Commands_Refusal, MissingFieldChangesNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  expectRefused(rig, "A P", Refusal::MissingField, 1);
  expectRefused(rig, "A A 12 1", Refusal::MissingField, 3);
  expectRefused(rig, "A C 32", Refusal::MissingField, 2);
  expectRefused(rig, "A L 22 20 10", Refusal::MissingField, 4);
  expectRefused(rig, "A E 32 30 11 5 0 1 2 -7 3", Refusal::MissingField, 10);
  expectRefused(rig, "A D 41 30 9 500 2 3 -100 -5 6 1 2", Refusal::MissingField, 12);
  expectRefused(rig, "R I 1 2 3 4 5", Refusal::MissingField, 6);
  expectRefused(rig, "M N 10 1 1 1 1 1", Refusal::MissingField, 7);
  expectRefused(rig, "M G 1 1 1 1 1", Refusal::MissingField, 6);
  expectRefused(rig, "D N", Refusal::MissingField, 1);
  expectRefused(rig, "D C", Refusal::MissingField, 1);
  expectRefused(rig, "I S", Refusal::MissingField, 1);
  // A comment is not a field.
  expectRefused(rig, "A P // 5", Refusal::MissingField, 1, 5);
}

TEST(Commands_Refusal, ExtraFieldChangesNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  expectRefused(rig, "A P 22 1", Refusal::ExtraField, 2);
  expectRefused(rig, "A A 12 1 2 3", Refusal::ExtraField, 4);
  expectRefused(rig, "A C 32 0 0", Refusal::ExtraField, 3);
  expectRefused(rig, "A L 22 20 10 2 9", Refusal::ExtraField, 5);
  expectRefused(rig, "A E 32 30 11 5 0 1 2 -7 3 4 5", Refusal::ExtraField, 11);
  expectRefused(rig, "A D 41 30 9 500 2 3 -100 -5 6 1 2 3 4", Refusal::ExtraField, 13);
  expectRefused(rig, "R C 1", Refusal::ExtraField, 1);
  expectRefused(rig, "R I 1 2 3 4 5 6 7", Refusal::ExtraField, 7);
  expectRefused(rig, "M N 10 1 1 1 1 1 1 1", Refusal::ExtraField, 8);
  expectRefused(rig, "M G 1 1 1 1 1 1 1", Refusal::ExtraField, 7);
  expectRefused(rig, "D N 10 11", Refusal::ExtraField, 2);
  expectRefused(rig, "D C 10 x", Refusal::ExtraField, 2);
  expectRefused(rig, "D H 1", Refusal::ExtraField, 1);
  expectRefused(rig, "S C 1", Refusal::ExtraField, 1);
  expectRefused(rig, "S S 1", Refusal::ExtraField, 1);
  expectRefused(rig, "I S 1 2", Refusal::ExtraField, 2);
  expectRefused(rig, "I R 1", Refusal::ExtraField, 1);
}

TEST(Commands_Refusal, UnknownLettersChangeNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  for (const char* l : {"X C", "A Z 5", "A X", "A", "R", "R X", "R CC", "M X 1", "D X 1", "S X", "I X 1", "Q R",
                        "AP 22", "RC", "A PP 22", "AA A 12 1 1"})
    expectRefused(rig, l, Refusal::UnknownCommand, 0);
  // The column is that of the command's first letter.
  expectRefused(rig, "   A Z 5", Refusal::UnknownCommand, 0, 4);
  expectRefused(rig, "PLAN A Z 5", Refusal::UnknownCommand, 0, 6);
}

TEST(Commands_Refusal, LowerCaseLettersChangeNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  for (const char* l : {"a p 22", "A p 22", "a P 22", "r c", "R c", "r I 1 1 1 1 1 1", "d h", "D h", "s c",
                        "S c", "i r", "m g 1 1 1 1 1 1", "M n 10 1 1 1 1 1 1"})
    expectRefused(rig, l, Refusal::UnknownCommand, 0);
}

TEST(Commands_Refusal, NotANumberChangesNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  expectRefused(rig, "A P x", Refusal::NotANumber, 1);
  expectRefused(rig, "A P 2x", Refusal::NotANumber, 1);
  expectRefused(rig, "A P -", Refusal::NotANumber, 1);
  expectRefused(rig, "A P --2", Refusal::NotANumber, 1);
  expectRefused(rig, "A P +2", Refusal::NotANumber, 1);
  expectRefused(rig, "A P 2-", Refusal::NotANumber, 1);
  expectRefused(rig, "A P 0x10", Refusal::NotANumber, 1);
  expectRefused(rig, "A A 12 1 1.5", Refusal::NotANumber, 3);
  expectRefused(rig, "A D 41 30 9 500 2 3 -100 -5 6 1 2 three", Refusal::NotANumber, 12);
  expectRefused(rig, "R I 1 1 one 1 1 1", Refusal::NotANumber, 3);
  expectRefused(rig, "M G 1 1 y 1 1 1", Refusal::NotANumber, 3);
  expectRefused(rig, "D N ten", Refusal::NotANumber, 1);
  expectRefused(rig, "I S 1e3", Refusal::NotANumber, 1);
  // The first bad field is the one named.
  expectRefused(rig, "A A x y z", Refusal::NotANumber, 1);
}

TEST(Commands_Refusal, DuplicateIdChangesNothing) {
  Rig<uint8_t> rig;
  buildBase(rig);
  // IDs are unique across all six kinds.
  expectRefused(rig, "A A 10 1 1", Refusal::DuplicateId, 1);
  expectRefused(rig, "A P 10", Refusal::DuplicateId, 1);
  expectRefused(rig, "A C 20 1", Refusal::DuplicateId, 1);
  expectRefused(rig, "A L 31 20 10 2", Refusal::DuplicateId, 1);
  expectRefused(rig, "A E 40 30 11 5 0 1 2 -7 3 4", Refusal::DuplicateId, 1);
  expectRefused(rig, "PLAN A D  21 30 9 500 2 3 -100 -5 6 1 2 3", Refusal::DuplicateId, 1, 11);
  EXPECT_EQ(rig.ask("D N 10"), "A A 10 7 -3");
}

TEST(Commands_Refusal, DuplicateIdChangesNothing16Bit) {
  Rig<uint16_t> rig;
  rig.build({"R I 2 0 0 0 0 2", "A P 65535", "A A 300 1 1"});
  expectRefused(rig, "A A 65535 1 1", Refusal::DuplicateId, 1);
  expectRefused(rig, "A P 300", Refusal::DuplicateId, 1);
}

TEST(Commands_Refusal, NoRoomWithoutRI) {
  Rig<uint8_t> rig;
  for (const char* l : {"A P 1", "A A 1 1 1", "A C 1 0", "A L 1 2 3 4", "A E 1 2 3 4 5 6 0 7 8 9",
                        "A D 1 2 3 4 5 0 6 7 8 9 10 11"})
    expectRefused(rig, l, Refusal::NoRoom, 0);
  expectRefused(rig, "PLAN A P 1", Refusal::NoRoom, 0, 6);
  // R I with all zeros gives no room either.
  ASSERT_TRUE(rig.cmd("R I 0 0 0 0 0 0").ok());
  expectRefused(rig, "A P 1", Refusal::NoRoom, 0);
}

TEST(Commands_Refusal, NoRoomWhenAKindIsExhausted) {
  Rig<uint8_t> rig;
  buildBase(rig);  // room for one more of each kind
  rig.build({"A A 12 1 1", "A P 22", "A L 23 20 10 2", "A C 32 1", "A E 33 30 10 6 0 1 2 0 0 0",
             "A D 41 30 8 0 1 4 0 0 0 0 0 0"});
  for (const char* l : {"A A 50 1 1", "A P 51", "A L 52 20 10 2", "A C 53 1", "A E 54 30 10 6 0 1 2 0 0 0",
                        "A D 55 30 8 0 1 4 0 0 0 0 0 0"})
    expectRefused(rig, l, Refusal::NoRoom, 0);
  // No room is reported before a duplicate ID.
  expectRefused(rig, "A P 20", Refusal::NoRoom, 0);
}

TEST(Commands_Refusal, RIRefusedWhenMemoryIsTooSmall) {
  // Counts are indexed by Kind (A AP C CE APE D); R I lists AP APE C CE D A.
  const Counts<uint8_t> fits = {{3, 2, 1, 2, 2, 1}};
  const size_t bytes = Planner<uint8_t>::bytesFor(fits);
  Rig<uint8_t> rig(bytes);
  // Exactly the bytes R I needs: accepted.
  rig.build({"R I 2 2 1 2 1 3"});
  rig.build({"A A 10 7 -3", "A A 11 8 100", "A P 20", "A L 21 20 10 1", "A C 30 0", "A E 31 30 11 5 0 1 2 -7 3 4",
             "A D 40 30 9 500 2 3 -100 -5 6 1 2 3"});
  // One more element of any kind no longer fits: refused, plan kept.
  for (const char* l : {"R I 3 2 1 2 1 3", "R I 2 3 1 2 1 3", "R I 2 2 2 2 1 3", "R I 2 2 1 3 1 3", "R I 2 2 1 2 2 3",
                        "R I 2 2 1 2 1 4", "R I 255 255 255 255 255 255"})
    expectRefused(rig, l, Refusal::NoRoom, 0, 1);
  // The plan still runs: its drive's releaser (LT -100) reads its sense and
  // does not release.
  EXPECT_EQ(rig.planner().runPlan(), FAIL);
  EXPECT_EQ(rig.senseReads, 1);
  // A buffer one byte short refuses the reservation that fits the one above.
  Rig<uint8_t> tight(bytes - 1);
  expectRefused(tight, "R I 2 2 1 2 1 3", Refusal::NoRoom, 0, 1);
  EXPECT_TRUE(tight.cmd("R I 2 2 1 2 1 2").ok());
}

TEST(Commands_Refusal, RIRefusedWhenTheAllocatorRefuses) {
  std::vector<uint8_t> memory(4096, 0);
  struct Pool {
    std::vector<uint8_t>* memory;
    size_t asked = 0;
  } pool{&memory};
  PlannerConfig<uint8_t> c;
  c.context = &pool;
  c.reserve = [](void* ctx, size_t bytes) -> uint8_t* {
    Pool* p = static_cast<Pool*>(ctx);
    p->asked = bytes;
    return bytes <= p->memory->size() ? p->memory->data() : nullptr;
  };
  Planner<uint8_t> p(c);
  auto run = [&](const char* l) { return runCommand(p, l, std::strlen(l)); };
  ASSERT_TRUE(run("R I 1 0 0 0 0 0").ok());
  EXPECT_EQ(pool.asked, Planner<uint8_t>::bytesFor(p.capacity()));
  ASSERT_TRUE(run("A P 1").ok());
  const CommandResult r = run("R I 200 200 200 200 200 200");
  EXPECT_EQ(r.refusal, Refusal::NoRoom);
  EXPECT_EQ(r.field, 0);
  EXPECT_EQ(r.column, 1);
  EXPECT_EQ(p.counts()[Kind::ActionPattern], 1);
  EXPECT_EQ(p.capacity()[Kind::ActionPattern], 1);
}

TEST(Commands_Refusal, DisplayAndMonitorOfUnknownIds) {
  Rig<uint8_t> rig;
  buildBase(rig);
  expectRefused(rig, "D N 99", Refusal::NotFound, 1);
  expectRefused(rig, "D C 99", Refusal::NotFound, 1);
  expectRefused(rig, "D N 0", Refusal::NotFound, 1);
  expectRefused(rig, "M N 99 1 1 1 1 1 1", Refusal::NotFound, 1);
  expectRefused(rig, "M N 0 1 1 1 1 1 1", Refusal::NotFound, 1);
  expectRefused(rig, "PLAN  D N   99", Refusal::NotFound, 1, 13);
  Rig<uint8_t> empty;
  expectRefused(empty, "D N 1", Refusal::NotFound, 1);
  expectRefused(empty, "M N 1 0 0 0 0 0 0", Refusal::NotFound, 1);
}

TEST(Commands_Refusal, RefusalOnARunningPlanKeepsItsState) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 2", "A A 1 7 0", "A D 2 1 5 0 0 4 0 0 0 0 0 0"});
  for (int i = 0; i < 3; ++i) ASSERT_EQ(rig.planner().runPlan(), SUCCESS);
  expectRefused(rig, "A A 1 7 0", Refusal::DuplicateId, 1);
  expectRefused(rig, "A D 3 1 5 0 0 4 0 0 0 0 0 0", Refusal::NoRoom, 0);
  // The refusals did not make the planner re-check (and so reset) the plan:
  // the counters carry on.
  ASSERT_EQ(rig.planner().runPlan(), SUCCESS);
  EXPECT_EQ(rig.ask("D C 1"), "1 4 4");
  EXPECT_EQ(rig.ask("D C 2"), "2 4 4");
}

TEST(Commands_Refusal, ImagePlanRefusesChangesAndAnswersQueries) {
  Rig<uint8_t> rig;
  buildBase(rig);
  ASSERT_TRUE(rig.cmd("I S 77").ok());
  std::vector<uint8_t> image(imageBytes(rig.planner().counts()));
  ASSERT_EQ(writeImage(rig.planner(), image.data(), image.size()), image.size());
  std::vector<uint8_t> rt(ImagePlanner<uint8_t, RamMem>::runtimeBytesFor(image.data(), image.size()));
  ImagePlanner<uint8_t, RamMem> ip{Env()};
  ASSERT_TRUE(ip.attach(image.data(), image.size(), rt.data(), rt.size()));
  std::vector<std::string> replies;
  Output out;
  out.context = &replies;
  out.line = [](void* c, const char* t, uint8_t n) { static_cast<std::vector<std::string>*>(c)->emplace_back(t, n); };
  auto cmd = [&](const std::string& l) {
    replies.clear();
    return runCommand(ip, l.data(), l.size(), &out);
  };
  // What an image holds cannot change.
  for (const char* l : {"R C", "R I 1 1 1 1 1 1", "A P 99", "A A 98 1 1", "PLAN A D 97 10 1 0 0 4 0 0 0 0 0 0"}) {
    const CommandResult r = cmd(l);
    EXPECT_STREQ(refusalName(r.refusal), "ReadOnly") << l;
    EXPECT_EQ(r.field, 0) << l;
    EXPECT_EQ(r.column, fieldColumn(l, 0)) << l;
  }
  // It answers as the plan it was made from.
  for (const char* l : {"S C", "D H", "I R", "D N 10", "D N 11", "D N 20", "D N 21", "D N 30", "D N 31", "D N 40"}) {
    ASSERT_TRUE(cmd(l).ok()) << l;
    ASSERT_EQ(replies.size(), 1u) << l;
    EXPECT_EQ(replies[0], rig.ask(l)) << l;
  }
  EXPECT_STREQ(refusalName(cmd("D N 99").refusal), "NotFound");
  EXPECT_TRUE(cmd("M N 10 1 1 1 1 1 1").ok());
  EXPECT_TRUE(cmd("M G 1 1 1 1 1 1").ok());
  EXPECT_STREQ(refusalName(cmd("M N 99 1 1 1 1 1 1").refusal), "NotFound");
}

// ------------------------------------------------------------------ ranges

namespace {

struct Range {
  int64_t lo, hi;
};

// Field ranges from SPEC §1 and §11, for each field type and ID width.
Range rangeOf(char type, int bits) {
  const int64_t max = bits == 8 ? 255 : 65535;
  switch (type) {
    case 'i': return {1, max};           // own ID
    case 'r': return {0, max};           // reference (child, parent)
    case 'n': return {0, max};           // unsigned, ID wide
    case 'u': return {0, 65535};         // interval
    case 's': return {-32768, 32767};    // signed 16-bit
    case 'c': return {0, 255};           // comparator
    case 'b': return {0, 1};             // useOR
  }
  return {0, 0};
}

struct KindCase {
  const char* base;   // a valid line
  const char* types;  // field types, SPEC §1
};

const KindCase kKindCases[] = {
    {"A A 5 7 -3", "ins"},
    {"A P 5", "i"},
    {"A C 5 1", "ib"},
    {"A E 5 6 7 8 9 10 2 -11 12 13", "irrnnncsnn"},
    {"A L 5 6 7 8", "irrn"},
    {"A D 5 6 7 8 9 2 -10 -11 -12 13 14 15", "irnuncsssnnn"},
};

template <class Id>
void checkFieldRanges() {
  const int bits = IdTraits<Id>::kBits;
  for (const KindCase& kc : kKindCases) {
    const std::vector<std::string> base = split(kc.base);
    const size_t nFields = std::strlen(kc.types);
    ASSERT_EQ(base.size(), nFields + 2) << kc.base;
    for (size_t f = 0; f < nFields; ++f) {
      const Range r = rangeOf(kc.types[f], bits);
      const int64_t values[] = {r.lo - 1, r.lo, r.hi, r.hi + 1};
      for (int64_t v : values) {
        std::vector<std::string> w = base;
        w[f + 2] = std::to_string(v);
        const std::string line = joinWords(w);
        Rig<Id> rig;
        rig.build({"R I 1 1 1 1 1 1"});
        if (v >= r.lo && v <= r.hi) {
          EXPECT_TRUE(rig.cmd(line).ok()) << line;
          EXPECT_EQ(rig.ask("D N " + w[2]), line);
        } else {
          expectRefused(rig, line, Refusal::OutOfRange, static_cast<int>(f + 1),
                        wordColumn(line, static_cast<int>(f + 3)));
        }
      }
      // Far out of range, both ways, and not numbers.
      const std::pair<const char*, Refusal> bads[] = {{"99999999999999999999", Refusal::OutOfRange},
                                                      {"-99999999999999999999", Refusal::OutOfRange},
                                                      {"x", Refusal::NotANumber},
                                                      {"1x", Refusal::NotANumber},
                                                      {"-", Refusal::NotANumber}};
      for (const auto& bad : bads) {
        std::vector<std::string> w = base;
        w[f + 2] = bad.first;
        const std::string line = joinWords(w);
        Rig<Id> rig;
        rig.build({"R I 1 1 1 1 1 1"});
        expectRefused(rig, line, bad.second, static_cast<int>(f + 1), wordColumn(line, static_cast<int>(f + 3)));
      }
    }
  }
}

}  // namespace

TEST(Commands_Range, EveryFieldAtAndBeyondItsLimits8Bit) { checkFieldRanges<uint8_t>(); }
TEST(Commands_Range, EveryFieldAtAndBeyondItsLimits16Bit) { checkFieldRanges<uint16_t>(); }

TEST(Commands_Range, IdZeroIsRefused) {
  Rig<uint8_t> r8;
  r8.build({"R I 1 1 1 1 1 1"});
  expectRefused(r8, "A P 0", Refusal::OutOfRange, 1);
  expectRefused(r8, "A D 0 1 1 0 0 4 0 0 0 0 0 0", Refusal::OutOfRange, 1);
  Rig<uint16_t> r16;
  r16.build({"R I 1 1 1 1 1 1"});
  expectRefused(r16, "A A 0 1 1", Refusal::OutOfRange, 1);
}

TEST(Commands_Range, IdMaxPlusOneIsRefused) {
  Rig<uint8_t> r8;
  r8.build({"R I 1 1 1 1 1 1"});
  expectRefused(r8, "A P 256", Refusal::OutOfRange, 1);
  EXPECT_TRUE(r8.cmd("A P 255").ok());
  Rig<uint16_t> r16;
  r16.build({"R I 1 1 1 1 1 1"});
  expectRefused(r16, "A P 65536", Refusal::OutOfRange, 1);
  EXPECT_TRUE(r16.cmd("A P 65535").ok());
  // Reference fields are as wide as an ID too.
  expectRefused(r8, "A L 7 256 1 1", Refusal::OutOfRange, 2);
  expectRefused(r8, "A D 7 256 1 0 0 4 0 0 0 0 0 0", Refusal::OutOfRange, 2);
  expectRefused(r16, "A E 7 1 65536 1 0 0 4 0 0 0", Refusal::OutOfRange, 3);
}

TEST(Commands_Range, Comparator256IsRefused) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1"});
  expectRefused(rig, "A D 7 1 1 0 0 256 0 0 0 0 0 0", Refusal::OutOfRange, 6);
  expectRefused(rig, "A E 7 1 1 1 0 0 256 0 0 0", Refusal::OutOfRange, 7);
  // Codes 6..255 load (they take the bad-comparator path when run).
  EXPECT_TRUE(rig.cmd("A D 7 1 1 0 0 255 0 0 0 0 0 0").ok());
  EXPECT_TRUE(rig.cmd("A E 8 1 1 1 0 0 6 0 0 0").ok());
  Rig<uint16_t> wide;
  wide.build({"R I 1 1 1 1 1 1"});
  expectRefused(wide, "A D 7 1 1 0 0 256 0 0 0 0 0 0", Refusal::OutOfRange, 6);
}

TEST(Commands_Range, UseOR2IsRefused) {
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1"});
  expectRefused(rig, "A C 7 2", Refusal::OutOfRange, 2);
  expectRefused(rig, "A C 7 -1", Refusal::OutOfRange, 2);
  EXPECT_TRUE(rig.cmd("A C 7 1").ok());
}

TEST(Commands_Range, SenseValueBeyondSigned16BitIsRefused) {
  for (const char* v : {"32768", "-32769"}) {
    Rig<uint8_t> rig;
    rig.build({"R I 1 1 1 1 1 1"});
    const std::string d = std::string("A D 7 1 1 0 0 2 ") + v + " 0 0 0 0 0";
    expectRefused(rig, d, Refusal::OutOfRange, 7);
    const std::string e = std::string("A E 8 1 1 1 0 0 2 ") + v + " 0 0";
    expectRefused(rig, e, Refusal::OutOfRange, 8);
    const std::string a = std::string("A A 9 1 ") + v;
    expectRefused(rig, a, Refusal::OutOfRange, 3);
  }
  // The Drive's hysteresis values are signed 16-bit as well.
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1"});
  expectRefused(rig, "A D 7 1 1 0 0 2 0 32768 0 0 0 0", Refusal::OutOfRange, 8);
  expectRefused(rig, "A D 7 1 1 0 0 2 0 0 -32769 0 0 0", Refusal::OutOfRange, 9);
}

TEST(Commands_Range, Interval65536IsRefused) {
  for (int bits : {8, 16}) {
    const std::string line = "A D 7 1 1 65536 0 2 0 0 0 0 0 0";
    if (bits == 8) {
      Rig<uint8_t> rig;
      rig.build({"R I 1 1 1 1 1 1"});
      expectRefused(rig, line, Refusal::OutOfRange, 4);
      expectRefused(rig, "A D 7 1 1 -1 0 2 0 0 0 0 0 0", Refusal::OutOfRange, 4);
      EXPECT_TRUE(rig.cmd("A D 7 1 1 65535 0 2 0 0 0 0 0 0").ok());
    } else {
      Rig<uint16_t> rig;
      rig.build({"R I 1 1 1 1 1 1"});
      expectRefused(rig, line, Refusal::OutOfRange, 4);
    }
  }
}

TEST(Commands_Range, Priority256IsRefusedIn8BitOnly) {
  Rig<uint8_t> r8;
  r8.build({"R I 1 1 1 1 1 1"});
  expectRefused(r8, "A D 7 1 256 0 0 2 0 0 0 0 0 0", Refusal::OutOfRange, 3);
  expectRefused(r8, "A E 8 1 1 256 0 0 2 0 0 0", Refusal::OutOfRange, 4);
  expectRefused(r8, "A L 9 1 1 256", Refusal::OutOfRange, 4);
  Rig<uint16_t> r16;
  r16.build({"R I 1 1 1 1 1 1"});
  EXPECT_TRUE(r16.cmd("A D 7 1 256 0 0 2 0 0 0 0 0 0").ok());
  EXPECT_TRUE(r16.cmd("A E 8 1 1 600 0 0 2 0 0 0").ok());
  expectRefused(r16, "A L 9 1 1 65536", Refusal::OutOfRange, 4);
}

TEST(Commands_Range, NarrowUnsignedFieldsAreRefusedNotNarrowed) {
  // rampInterval and a CE's hystereses are as wide as an ID; the 2016
  // parser narrowed them silently, here they are refused.
  Rig<uint8_t> rig;
  rig.build({"R I 1 1 1 1 1 1"});
  expectRefused(rig, "A D 7 1 1 0 0 2 0 0 0 0 0 256", Refusal::OutOfRange, 12);
  expectRefused(rig, "A D 7 1 1 0 0 2 0 0 0 256 0 0", Refusal::OutOfRange, 10);
  expectRefused(rig, "A D 7 1 1 0 0 2 0 0 0 0 256 0", Refusal::OutOfRange, 11);
  expectRefused(rig, "A E 8 1 1 1 0 0 2 0 256 0", Refusal::OutOfRange, 9);
  expectRefused(rig, "A E 8 1 1 1 0 0 2 0 0 256", Refusal::OutOfRange, 10);
  expectRefused(rig, "A E 8 1 1 1 256 0 2 0 0 0", Refusal::OutOfRange, 5);
  expectRefused(rig, "A E 8 1 1 1 0 256 2 0 0 0", Refusal::OutOfRange, 6);
  expectRefused(rig, "A A 9 256 0", Refusal::OutOfRange, 2);
}

TEST(Commands_Range, ReservationCountsAreIdWide) {
  Rig<uint8_t> r8;
  buildBase(r8);
  expectRefused(r8, "R I 256 0 0 0 0 0", Refusal::OutOfRange, 1);
  expectRefused(r8, "R I 0 0 0 0 0 256", Refusal::OutOfRange, 6);
  expectRefused(r8, "R I 0 0 -1 0 0 0", Refusal::OutOfRange, 3);
  Rig<uint16_t> r16;
  expectRefused(r16, "R I 65536 0 0 0 0 0", Refusal::OutOfRange, 1);
  EXPECT_TRUE(r16.cmd("R I 256 0 0 0 0 0").ok());
}

TEST(Commands_Range, MonitorFlagsAreZeroOrOne) {
  Rig<uint8_t> rig;
  buildBase(rig);
  expectRefused(rig, "M N 10 1 1 2 1 1 1", Refusal::OutOfRange, 4);
  expectRefused(rig, "M N 10 1 1 1 1 1 -1", Refusal::OutOfRange, 7);
  expectRefused(rig, "M G 0 0 0 0 0 2", Refusal::OutOfRange, 6);
  expectRefused(rig, "M N 256 1 1 1 1 1 1", Refusal::OutOfRange, 1);
}

TEST(Commands_Range, PlanIdIs16Bit) {
  Rig<uint8_t> rig;
  expectRefused(rig, "I S 65536", Refusal::OutOfRange, 1);
  expectRefused(rig, "I S -1", Refusal::OutOfRange, 1);
}

TEST(Commands_Range, DisplayIdsAreIdWide) {
  Rig<uint8_t> rig;
  buildBase(rig);
  expectRefused(rig, "D N 256", Refusal::OutOfRange, 1);
  expectRefused(rig, "D C -1", Refusal::OutOfRange, 1);
  Rig<uint16_t> wide;
  expectRefused(wide, "D N 65536", Refusal::OutOfRange, 1);
  expectRefused(wide, "D N 65535", Refusal::NotFound, 1);
}

// ------------------------------------------------------------------ check

// Every ID from 1 to 255 in use, in scrambled order across the kinds, each
// reference pointing forward or back: with 8-bit IDs check() finds references
// by their rank in the bitmap of IDs in use (every byte of it, and the last
// ID), with 16-bit IDs by a scan. Both must link the plan the same way, so
// that every element reads back as the command that added it.
std::vector<std::string> fullIdPlan() {
  const int nA = 100, nP = 20, nL = 100, nC = 10, nE = 20, nD = 5;
  int next = 0;
  auto id = [&]() { return (next++ * 97) % 255 + 1; };  // 97 is prime to 255: a permutation
  std::vector<int> a, p, l, c, e, d;
  for (int i = 0; i < nA; ++i) a.push_back(id());
  for (int i = 0; i < nP; ++i) p.push_back(id());
  for (int i = 0; i < nL; ++i) l.push_back(id());
  for (int i = 0; i < nC; ++i) c.push_back(id());
  for (int i = 0; i < nE; ++i) e.push_back(id());
  for (int i = 0; i < nD; ++i) d.push_back(id());
  std::vector<std::string> lines{"R I " + std::to_string(nP) + " " + std::to_string(nL) + " " + std::to_string(nC) +
                                 " " + std::to_string(nE) + " " + std::to_string(nD) + " " + std::to_string(nA)};
  auto s = [](int v) { return std::to_string(v); };
  for (int i = 0; i < nD; ++i) lines.push_back("A D " + s(d[i]) + " " + s(c[i * 2]) + " " + s(i + 1) + " 0 1 2 0 0 0 0 0 0");
  for (int i = 0; i < nE; ++i)
    lines.push_back("A E " + s(e[i]) + " " + s(c[i / 2]) + " " + s(p[i]) + " " + s(i % 3) + " 0 1 2 0 0 0");
  for (int i = 0; i < nL; ++i) lines.push_back("A L " + s(l[i]) + " " + s(p[i % nP]) + " " + s(a[i]) + " " + s(i / nP));
  for (int i = 0; i < nC; ++i) lines.push_back("A C " + s(c[i]) + " " + s(i % 2));
  for (int i = 0; i < nP; ++i) lines.push_back("A P " + s(p[i]));
  for (int i = 0; i < nA; ++i) lines.push_back("A A " + s(a[i]) + " " + s(i) + " " + s(-i));
  return lines;
}

template <class Id>
void expectFullIdPlanLinks() {
  Rig<Id> rig;
  const std::vector<std::string> lines = fullIdPlan();
  for (const std::string& l : lines) ASSERT_TRUE(rig.cmd(l).ok()) << l;
  ASSERT_TRUE(rig.planner().check());
  EXPECT_EQ(rig.ask("D H"), "255");
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> w = split(lines[i]);
    EXPECT_EQ(rig.ask("D N " + w[2]), lines[i]);
  }
}

TEST(Commands_Check, EveryIdUpTo255LinksWith8BitIds) { expectFullIdPlanLinks<uint8_t>(); }
TEST(Commands_Check, EveryIdUpTo255LinksWith16BitIds) { expectFullIdPlanLinks<uint16_t>(); }

// A bad reference among 255 IDs is told apart as the scan tells it apart:
// no such ID (0, the one ID never in use), or the wrong kind.
TEST(Commands_Check, BadReferencesAmongEveryIdAreClassified) {
  for (int variant = 0; variant < 3; ++variant) {
    Rig<uint8_t> narrow;
    Rig<uint16_t> wide;
    std::vector<std::string> lines = fullIdPlan();
    // The first CE line: A E id parent child ...
    size_t ce = 0;
    while (lines[ce].compare(0, 3, "A E") != 0) ++ce;
    std::vector<std::string> w = split(lines[ce]);
    const std::string actionId = split(lines.back())[2];
    if (variant == 0) w[3] = "0";       // parent: missing
    if (variant == 1) w[3] = actionId;  // parent: an action
    if (variant == 2) w[4] = w[2];      // child: itself, a CE
    lines[ce] = joinWords(w);
    for (const std::string& l : lines) {
      ASSERT_TRUE(narrow.cmd(l).ok()) << l;
      ASSERT_TRUE(wide.cmd(l).ok()) << l;
    }
    std::vector<std::string> narrowProblems, wideProblems;
    auto sinkInto = [](std::vector<std::string>& out) {
      ProblemSink sink;
      sink.context = &out;
      sink.onProblem = [](void* ctx, const Problem& p) {
        static_cast<std::vector<std::string>*>(ctx)->push_back(std::to_string(static_cast<int>(p.code)) + " " +
                                                               std::to_string(p.id) + " field " +
                                                               std::to_string(p.field) + " ref " + std::to_string(p.ref));
      };
      return sink;
    };
    narrow.planner().setProblemSink(sinkInto(narrowProblems));
    wide.planner().setProblemSink(sinkInto(wideProblems));
    EXPECT_FALSE(narrow.planner().check()) << variant;
    EXPECT_FALSE(wide.planner().check()) << variant;
    const ProblemCode want[] = {ProblemCode::MissingParent, ProblemCode::WrongParentKind, ProblemCode::WrongChildKind};
    const uint8_t field = variant == 2 ? 3 : 2;
    const std::string ref = variant == 2 ? w[2] : w[3];
    EXPECT_EQ(narrowProblems, (std::vector<std::string>{std::to_string(static_cast<int>(want[variant])) + " " + w[2] +
                                                        " field " + std::to_string(field) + " ref " + ref}))
        << variant;
    EXPECT_EQ(narrowProblems, wideProblems) << variant;
    // Refused, both still in build form: every element reads back as added.
    for (size_t i = 1; i < lines.size(); ++i) {
      const std::string id = split(lines[i])[2];
      EXPECT_EQ(narrow.ask("D N " + id), lines[i]) << variant;
      EXPECT_EQ(wide.ask("D N " + id), lines[i]) << variant;
    }
  }
}

// ------------------------------------------------- parsing into the record

// runCommand parses an `A` command's fields straight into the kind's next
// free record: a command refused at a late field has written its first
// fields there, which must stay invisible, and the next accepted command
// must fill the record alone.
TEST(Commands_Record, ARefusalAfterSomeFieldsLeavesTheNextRecordUnused) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 2", "A A 5 7 -3", "A D 1 5 1 0 0 0 0 0 0 0 0 0"});
  expectRefused(rig, "A A 6 8 x", Refusal::NotANumber, 3);
  expectRefused(rig, "A A 6 8 40000", Refusal::OutOfRange, 3);
  expectRefused(rig, "A A 6 8 -3 4", Refusal::ExtraField, 4);
  expectRefused(rig, "A A 5 9 9", Refusal::DuplicateId, 1);
  ASSERT_TRUE(rig.planner().check());
  ASSERT_TRUE(rig.cmd("A A 9 1 2").ok());
  EXPECT_EQ(rig.ask("D N 9"), "A A 9 1 2");
  EXPECT_FALSE(rig.cmd("D N 6").ok());
  EXPECT_EQ(rig.ask("S C"), "0 0 0 0 1 2");
}

// With the kind full, the fields still go somewhere (the parsed command),
// are checked first, and the command is then refused for want of room.
TEST(Commands_Record, AFullKindStillChecksTheFieldsFirst) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 5 7 -3", "A D 1 5 1 0 0 0 0 0 0 0 0 0"});
  expectRefused(rig, "A A 6 8 x", Refusal::NotANumber, 3);
  expectRefused(rig, "A A 6 8 -40000", Refusal::OutOfRange, 3);
  expectRefused(rig, "A A 6 8 9", Refusal::NoRoom, 0);
  expectRefused(rig, "A A 5 8 9", Refusal::NoRoom, 0);  // room is checked before the ID
}

// A CE's and an APE's parent is no record field: it is kept aside when the
// command is accepted, also while the plan is linked, whose state shares
// that memory.
TEST(Commands_Record, ParentsOfLaterElementsAreKeptWhileLinked) {
  Rig<uint16_t> rig;
  rig.build({"R I 1 2 1 2 1 2", "A A 1 7 -3", "A A 2 8 4", "A P 3", "A L 4 3 1 0", "A C 5 0",
             "A E 6 5 2 1 0 1 2 300 4 5", "A D 7 5 1 0 0 0 0 0 0 0 0 0"});
  ASSERT_TRUE(rig.planner().check());
  rig.planner().runPlan();
  ASSERT_TRUE(rig.planner().linked());
  rig.build({"A L 8 3 2 1", "A E 9 5 3 2 0 4 0 0 0 0"});
  ASSERT_TRUE(rig.planner().check());
  EXPECT_EQ(rig.ask("D N 8"), "A L 8 3 2 1");
  EXPECT_EQ(rig.ask("D N 9"), "A E 9 5 3 2 0 4 0 0 0 0");
  EXPECT_EQ(rig.ask("D N 6"), "A E 6 5 2 1 0 1 2 300 4 5");
}

// The check finds an 8-bit ID in a table as long as the IDs in use reach
// (to the end of the bitmap byte of the highest): an ID above it, one below
// it that no element has, and ones at the table's edges.
TEST(Commands_Check, ReferencesAroundTheEndOfTheIdTable) {
  struct Case {
    const char* child;
    bool ok;
  };
  // IDs in use: 1..7 and the drive's; the table ends after ID 15 or 255.
  for (const char* drive : {"15", "8", "255"}) {
    for (const Case& c : {Case{"7", true}, Case{"6", false}, Case{"16", false}, Case{"254", false}, Case{"0", false}}) {
      Rig<uint8_t> rig;
      rig.build({"R I 0 0 1 1 1 2", "A A 1 7 -3", "A A 7 8 4", "A C 3 0", "A E 2 3 1 1 0 4 0 0 0 0"});
      const std::string d = std::string("A D ") + drive + " " + c.child + " 1 0 0 0 0 0 0 0 0 0";
      ASSERT_TRUE(rig.cmd(d).ok()) << d;
      EXPECT_EQ(rig.planner().check(), c.ok) << d;
    }
  }
  // The highest ID, 255, as a reference.
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 1 1", "A A 255 7 -3", "A D 1 255 1 0 0 0 0 0 0 0 0 0"});
  EXPECT_TRUE(rig.planner().check());
}

// kindOfLetter and letterOfKind (which reads a flash table) agree: every
// letter of an `A` command names its kind, and no other character names one.
TEST(Commands_Record, KindLettersAndNoOthers) {
  int kinds = 0;
  for (int c = -128; c < 128; ++c) {
    Kind k = Kind::Action;
    if (!kindOfLetter(static_cast<char>(c), k)) continue;
    ++kinds;
    EXPECT_EQ(letterOfKind(k), static_cast<char>(c));
    EXPECT_NE(std::strchr("APCELD", c), nullptr) << c;
  }
  EXPECT_EQ(kinds, 6);
}

// The scanner passes the one blank after a field as it ends the number: a
// refusal of that field still names the field's own column, whatever ends it.
TEST(Commands_Record, ARefusedFieldNamesItsColumnWhateverEndsIt) {
  Rig<uint8_t> rig;
  rig.build({"R I 0 0 0 0 0 2"});
  expectRefused(rig, "A A 6 300 7", Refusal::OutOfRange, 2, 7);
  expectRefused(rig, "A A 6 300", Refusal::OutOfRange, 2, 7);
  expectRefused(rig, "A A 6 300  7", Refusal::OutOfRange, 2, 7);
  expectRefused(rig, "A A 6 300\t7", Refusal::OutOfRange, 2, 7);
  expectRefused(rig, "A A 6 300// 7", Refusal::OutOfRange, 2, 7);
  expectRefused(rig, "A A 6 -1 7", Refusal::OutOfRange, 2, 7);
  expectRefused(rig, "A A 6 7 40000 ", Refusal::OutOfRange, 3, 9);
  expectRefused(rig, "A A 6 3x 7", Refusal::NotANumber, 2, 7);
  expectRefused(rig, "A A 6 - 7", Refusal::NotANumber, 2, 7);
  expectRefused(rig, "A A 0 7 1", Refusal::OutOfRange, 1, 5);
  ASSERT_TRUE(rig.cmd("A A 6 7 -8 ").ok());
  EXPECT_EQ(rig.ask("D N 6"), "A A 6 7 -8");
}

// runCommand on a Planner adds the plain `A` lines a plan file holds by a
// way of its own (loadLine), and leaves every other line to the scanner:
// on lines at and around the edges of what it takes (prefixes, blanks,
// ends, signs, values at their limits, field counts, room, duplicates) it
// must do what parseCommand and executeCommand do, refusal, field, column
// and plan alike.
template <class Id>
void checkLoadLineAgainstParse() {
  const char* kPrefix[] = {"A ", "PLAN A ", " A ", "A  ", "PLAN  A ", "A\t", "PLANA "};
  const char* kSep[] = {" ", "  ", "\t"};
  const char* kEnd[] = {"", " ", "  ", "//c", " // c", "\r\n", "\n", "\t", "x", "?"};
  const char* kValue[] = {"0",    "1",     "2",     "9",     "10",    "99",    "254",   "255",  "256",
                          "6399", "6400",  "6553",  "6554",  "32767", "32768", "63999", "64000", "65535",
                          "65536", "99999", "-1",   "-0",    "-32768", "-32769", "x",    "3x",   "007"};
  const std::string kLetters = "APCELD";
  std::vector<std::string> ends;
  for (const char* e : kEnd) ends.emplace_back(e);
  ends.back() = std::string("\0 9", 3);  // a NUL ends the text too
  Rig<Id> fast, parsed;
  const char* setup[] = {"R I 9 9 9 9 9 9", "A A 5 7 -3", "A P 6", "A C 7 0"};
  for (const char* l : setup) {
    ASSERT_TRUE(fast.cmd(l).ok());
    ASSERT_TRUE(parsed.parsedCmd(l).ok());
  }
  int added = 0;
  uint32_t seed = 12345;
  auto next = [&](uint32_t n) {
    seed = seed * 1103515245u + 12345u;
    return (seed >> 8) % n;
  };
  for (int i = 0; i < 6000; ++i) {
    const char letter = kLetters[next(6)];
    Kind kind = Kind::Action;
    ASSERT_TRUE(kindOfLetter(letter, kind));
    const uint8_t fields = static_cast<uint8_t>(std::strlen(fieldSpec(kind)));
    const uint8_t n = static_cast<uint8_t>(next(4) ? fields : next(2) ? fields + 1 : fields - 1);
    std::string line = kPrefix[next(4) ? 0 : next(7)];
    line += letter;
    line += next(8) ? " " : kSep[next(3)];
    for (uint8_t f = 0; f < n; ++f) {
      if (f) line += next(8) ? " " : kSep[next(3)];
      // Mostly small plain values, as plan files have, so that most lines
      // are added; IDs are new most of the time.
      if (f == 0 && next(4))
        line += std::to_string(10 + i % 200);
      else if (next(3))
        line += std::to_string(next(4) ? next(10) : next(300));
      else
        line += kValue[next(sizeof kValue / sizeof kValue[0])];
    }
    line += next(3) ? std::string() : ends[next(static_cast<uint32_t>(ends.size()))];
    SCOPED_TRACE("line '" + line + "'");
    const CommandResult a = fast.cmd(line), b = parsed.parsedCmd(line);
    ASSERT_STREQ(refusalName(a.refusal), refusalName(b.refusal));
    ASSERT_EQ(+a.field, +b.field);
    ASSERT_EQ(+a.column, +b.column);
    ASSERT_EQ(fast.ask("S C"), parsed.ask("S C"));
    if (a.ok()) ++added;
    // The element the line names, if any, reads back the same.
    const std::vector<std::string> w = split(line);
    const size_t at = w.size() > 1 && w[0] == "PLAN" ? 3 : 2;
    if (w.size() > at && std::all_of(w[at].begin(), w[at].end(), ::isdigit) && w[at].size() < 6) {
      const std::string dn = "D N " + w[at];
      const CommandResult fa = fast.cmd(dn);
      const std::vector<std::string> ra = fast.replies();
      const CommandResult fb = parsed.cmd(dn);
      ASSERT_EQ(fa.ok(), fb.ok());
      ASSERT_EQ(ra, parsed.replies());
    }
    // Room runs out now and then: start again.
    if (i % 60 == 59) {
      for (const char* l : setup) {
        ASSERT_TRUE(fast.cmd(l).ok());
        ASSERT_TRUE(parsed.parsedCmd(l).ok());
      }
    }
  }
  EXPECT_EQ(fast.snapshot(), parsed.snapshot());
  EXPECT_GT(added, 1200);  // the lines the way of its own takes are among them
}
TEST(Commands_Record, PlainPlanLinesAsTheScannerTakesThem8Bit) { checkLoadLineAgainstParse<uint8_t>(); }
TEST(Commands_Record, PlainPlanLinesAsTheScannerTakesThem16Bit) { checkLoadLineAgainstParse<uint16_t>(); }
