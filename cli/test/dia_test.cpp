// iVDL drawings (Dia files): `instinct import` against the 2016 exports of
// the corpus drawings, its refusals (each naming the Dia object) and
// --lenient, and `.dia` files wherever a plan is read.
#include <gtest/gtest.h>

#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/host/dia.h"
#include "instinct/host/draw.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/scenario.h"
#include "instinct/host/trace.h"
#include "shell_run.h"

using namespace instinct;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = INSTINCT_SHARED_PLANS;
const fs::path kPlans = INSTINCT_PLANS;
const std::string kExe = INSTINCT_EXE;

#define REQUIRE_CORPUS()                                                                                     \
  do {                                                                                                       \
    if (!fs::is_directory(kCorpus))                                                                          \
      GTEST_SKIP() << "the plan corpus folder " << kCorpus.string() << " is absent: corpus tests skipped"; \
  } while (0)

// A small drawing, objects in the order they are added.
class Drawing {
 public:
  using Attrs = std::vector<std::pair<std::string, std::string>>;
  Drawing& cls(const std::string& id, const std::string& stereotype, const std::string& name, const Attrs& attrs = {},
               const std::string& comment = "", const std::vector<std::string>& attrComments = {}) {
    body_ += "    <dia:object type=\"UML - Class\" version=\"0\" id=\"" + id + "\">\n";
    body_ += str("name", name) + str("stereotype", stereotype) + str("comment", comment);
    body_ += "      <dia:attribute name=\"attributes\">\n";
    for (size_t i = 0; i < attrs.size(); ++i) {
      body_ += "        <dia:composite type=\"umlattribute\">\n";
      body_ += str("name", attrs[i].first) + str("value", attrs[i].second) +
               str("comment", i < attrComments.size() ? attrComments[i] : "");
      body_ += "        </dia:composite>\n";
    }
    body_ += "      </dia:attribute>\n    </dia:object>\n";
    return *this;
  }
  Drawing& link(const std::string& id, const std::string& from, const std::string& to) {
    body_ += "    <dia:object type=\"UML - Association\" version=\"2\" id=\"" + id + "\">\n      <dia:connections>\n";
    if (!from.empty()) body_ += "        <dia:connection handle=\"0\" to=\"" + from + "\" connection=\"6\"/>\n";
    if (!to.empty()) body_ += "        <dia:connection handle=\"1\" to=\"" + to + "\" connection=\"1\"/>\n";
    body_ += "      </dia:connections>\n    </dia:object>\n";
    return *this;
  }
  std::string xml() const {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
           "<dia:diagram xmlns:dia=\"http://www.lysator.liu.se/~alla/dia/\">\n"
           "  <dia:layer name=\"Background\" visible=\"true\" active=\"true\">\n" +
           body_ + "  </dia:layer>\n</dia:diagram>\n";
  }

 private:
  std::string body_;
  static std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) o += c == '<' ? "&lt;" : c == '&' ? "&amp;" : c == '>' ? "&gt;" : std::string(1, c);
    return o;
  }
  static std::string str(const std::string& n, const std::string& v) {
    return "      <dia:attribute name=\"" + n + "\"><dia:string>#" + esc(v) + "#</dia:string></dia:attribute>\n";
  }
};

// A well-formed little plan: Drive -> AP -> APE -> Action, senses and actions named.
Drawing goodDrawing() {
  Drawing d;
  d.cls("O0", "RobotSense", "Sonar", {{"SenseID", "7"}})
      .cls("O1", "RobotAction", "Beep", {{"ActionID", "3"}})
      .cls("O2", "Drive", "Main", {{"Priority", "10"}, {"Sense", "Sonar"}, {"Comparator", "LT"}, {"SenseValue", "50"}})
      .cls("O3", "ActionPattern", "Seq")
      .cls("O4", "ActionPatternElement", "Seq1", {{"Order", "1"}})
      .cls("O5", "Action", "BeepOnce", {{"Action", "Beep"}, {"ActionValue", "2"}})
      .link("O6", "O2", "O3")
      .link("O7", "O3", "O4")
      .link("O8", "O4", "O5");
  return d;
}

struct Imported {
  bool ok = false;
  std::string text;
  host::Diagnostics diags;
  std::string messages() const {
    std::string s;
    for (const auto& d : diags) s += d.str() + "\n";
    return s;
  }
  size_t count(bool warning) const {
    return static_cast<size_t>(
        std::count_if(diags.begin(), diags.end(), [&](const host::Diagnostic& d) { return d.warning == warning; }));
  }
};

Imported import(const std::string& xml, bool lenient = false) {
  Imported r;
  r.ok = host::importDia(xml, "t.dia", lenient, r.text, r.diags);
  return r;
}

// The command lines of one family ("PLAN A", names) of a plan text, with
// words single-spaced, as a sorted multiset.
std::multiset<std::string> linesStarting(const std::string& text, const std::vector<std::string>& prefixes) {
  std::multiset<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find("//"));
    std::istringstream w(line);
    std::string norm, x;
    while (w >> x) norm += (norm.empty() ? "" : " ") + x;
    for (const std::string& p : prefixes)
      if (norm.rfind(p, 0) == 0) out.insert(norm);
  }
  return out;
}
const std::vector<std::string> kElementLines = {"PLAN A ", "PLAN R I "};
const std::vector<std::string> kNamesLines = {"PELEM ", "RSENSE ", "RACTION "};

std::string gzip(const std::string& data) {
  z_stream zs{};
  EXPECT_EQ(deflateInit2(&zs, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&zs, data.size()) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(&out[0]);
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

}  // namespace

TEST(DiaImport, SmallDrawingGivesTheCommandsIdsInObjectOrderAndNames) {
  const Imported r = import(goodDrawing().xml());
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_EQ(r.count(true), 0u) << r.messages();
  // IDs from 1 in object order over the plan elements (senses and actions
  // are not elements); defaults where an attribute is absent.
  EXPECT_EQ(linesStarting(r.text, kElementLines),
            (std::multiset<std::string>{"PLAN R I 1 1 0 0 1 1", "PLAN A D 1 2 10 0 7 3 50 1 0 0 0 0", "PLAN A P 2",
                                        "PLAN A L 3 2 4 1", "PLAN A A 4 3 2"}));
  EXPECT_EQ(linesStarting(r.text, kNamesLines),
            (std::multiset<std::string>{"PELEM Main=1", "PELEM Seq=2", "PELEM Seq1=3", "PELEM BeepOnce=4",
                                        "RSENSE Sonar=7", "RACTION Beep=3"}));
  // The elements are written in object order.
  EXPECT_LT(r.text.find("PLAN A D 1"), r.text.find("PLAN A P 2"));
  EXPECT_LT(r.text.find("PLAN A L 3"), r.text.find("PLAN A A 4"));
  // And the text loads as a plan.
  host::HostPlanner<uint8_t> p;
  host::Diagnostics d;
  EXPECT_TRUE(p.loadText(r.text, "t.inst", false, d));
  EXPECT_EQ(p.desc().elements.size(), 4u);
  EXPECT_EQ(p.names().element(4), "BeepOnce(4)");
}

TEST(DiaImport, GzipAndPlainXmlGiveTheSameText) {
  const std::string xml = goodDrawing().xml();
  const Imported plain = import(xml), packed = import(gzip(xml));
  ASSERT_TRUE(plain.ok && packed.ok) << plain.messages() << packed.messages();
  EXPECT_EQ(plain.text, packed.text);
  EXPECT_TRUE(host::looksLikeDia(gzip(xml)));
  EXPECT_TRUE(host::looksLikeDia(xml));
  EXPECT_FALSE(host::looksLikeDia("PLAN R C\n"));
}

TEST(DiaImport, IdAttributesAreKeptAndTheOthersSkipThem) {
  Drawing d;
  d.cls("O0", "Drive", "D", {{"ID", "2"}, {"Priority", "5"}})
      .cls("O1", "Action", "A", {{"Action", "9"}})
      .cls("O2", "Action", "B", {{"ID", "1"}})
      .link("O3", "O0", "O1");
  const Imported r = import(d.xml());
  ASSERT_TRUE(r.ok) << r.messages();
  // O1 has no ID: 1 and 2 are taken, so it gets 3; a number as Action is the ID itself.
  EXPECT_EQ(linesStarting(r.text, {"PLAN A "}),
            (std::multiset<std::string>{"PLAN A D 2 3 5 0 0 2 1 1 0 0 0 0", "PLAN A A 3 9 1", "PLAN A A 1 0 1"}));
}

TEST(DiaImport, ABlankSenseIsNoMistakeWhereTheComparatorReadsNoSense) {
  Drawing d;
  d.cls("O0", "Drive", "Always", {{"Sense", ""}, {"Comparator", "TR"}})
      .cls("O1", "Action", "Go", {{"Action", "5"}})
      .link("O2", "O0", "O1");
  const Imported r = import(d.xml());
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_EQ(linesStarting(r.text, {"PLAN A D"}).count("PLAN A D 1 2 1 0 0 4 1 1 0 0 0 0"), 1u) << r.text;
  Drawing bad;
  bad.cls("O0", "Drive", "Blank", {{"Sense", ""}, {"Comparator", "GT"}})
      .cls("O1", "Action", "Go", {{"Action", "5"}})
      .link("O2", "O0", "O1");
  EXPECT_FALSE(import(bad.xml()).ok);
}

TEST(DiaImport, MultiLineCommentsStayComments) {
  Drawing d = goodDrawing();
  d.cls("O9", "Action", "Extra", {{"Action", "Beep"}, {"ActionValue", "0"}}, "first line\nsecond line\nthird",
        {"LoByte = ID\nHighByte = priority"});
  const Imported r = import(d.xml());
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_NE(r.text.find("// second line\n"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("HighByte = priority\n"), std::string::npos) << r.text;
  // Every line is blank, a comment or a command: no stray text (the 2016
  // export leaked the second line of a comment into the command stream).
  std::istringstream in(r.text);
  for (std::string line; std::getline(in, line);)
    EXPECT_TRUE(line.empty() || line.rfind("//", 0) == 0 || line.rfind("PLAN ", 0) == 0 ||
                line.rfind("PELEM ", 0) == 0 || line.rfind("RSENSE ", 0) == 0 || line.rfind("RACTION ", 0) == 0)
        << "stray line: " << line;
}

// Each refusal: strict import fails naming the Dia object (id and element
// name); --lenient writes what the 2016 export wrote, with a warning.
struct DiaRefusal {
  const char* what;
  Drawing drawing;
  std::string object;    // "O4 (ActionPatternElement Seq1)"
  std::string says;      // part of the message
  std::string lenientLine;  // a line --lenient writes
};

std::vector<DiaRefusal> refusals() {
  std::vector<DiaRefusal> v;
  {
    Drawing d;
    d.cls("O0", "RobotSense", "Sonar", {{"SenseID", "7"}})
        .cls("O1", "Drive", "Main", {{"Sense", "Sonr"}})
        .cls("O2", "Action", "Go", {{"Action", "3"}})
        .link("O3", "O1", "O2");
    v.push_back({"unknown sense", d, "O1 (Drive Main)", "Sense 'Sonr' is named by no RobotSense",
                 "PLAN A D 1 2 1 0 0 2 1 1 0 0 0 0"});
  }
  {
    Drawing d;
    d.cls("O0", "RobotAction", "Beep", {{"ActionID", "3"}})
        .cls("O1", "Drive", "Main")
        .cls("O2", "Action", "Go", {{"Action", "Bep"}, {"ActionValue", "4"}})
        .link("O3", "O1", "O2");
    v.push_back({"unknown action", d, "O2 (Action Go)", "Action 'Bep' is named by no RobotAction", "PLAN A A 2 0 4"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "Competence", "C")
        .cls("O2", "CompetenceElement", "Orphan")
        .cls("O3", "Action", "Go")
        .link("O4", "O0", "O1")
        .link("O5", "O2", "O3");
    v.push_back({"CE without a parent", d, "O2 (CompetenceElement Orphan)", "no parent", "PLAN A E 3 0 4 1 0 0 2 1 1 0"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "Competence", "C1")
        .cls("O2", "Competence", "C2")
        .cls("O3", "CompetenceElement", "Shared")
        .cls("O4", "Action", "Go")
        .link("O5", "O0", "O1")
        .link("O6", "O1", "O3")
        .link("O7", "O2", "O3")
        .link("O8", "O3", "O4");
    v.push_back({"CE with two parents", d, "O3 (CompetenceElement Shared)", "2 parents (C1, C2)",
                 "PLAN A E 4 0 5 1 0 0 2 1 1 0"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "ActionPattern", "P")
        .cls("O2", "ActionPatternElement", "Childless", {{"Order", "2"}})
        .link("O3", "O0", "O1")
        .link("O4", "O1", "O2");
    v.push_back({"APE without a child", d, "O2 (ActionPatternElement Childless)", "no child", "PLAN A L 3 2 0 2"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "ActionPattern", "P")
        .cls("O2", "ActionPatternElement", "Twice")
        .cls("O3", "Action", "A1")
        .cls("O4", "Action", "A2")
        .link("O5", "O0", "O1")
        .link("O6", "O1", "O2")
        .link("O7", "O2", "O3")
        .link("O8", "O2", "O4");
    v.push_back({"APE with two children", d, "O2 (ActionPatternElement Twice)", "2 children", "PLAN A L 3 2 0 1"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "Action", "Go")
        .cls("O2", "Action", "Go")
        .link("O3", "O0", "O1");
    v.push_back({"duplicate element name", d, "O2 (Action Go)", "the element name 'Go' is also O1's", "PELEM Go=3"});
  }
  {
    Drawing d;
    d.cls("O0", "RobotSense", "Sonar", {{"SenseID", "7"}})
        .cls("O1", "RobotSense", "Sonar", {{"SenseID", "8"}})
        .cls("O2", "Drive", "Main", {{"Sense", "Sonar"}})
        .cls("O3", "Action", "Go")
        .link("O4", "O2", "O3");
    v.push_back({"duplicate sense name", d, "O1 (RobotSense Sonar)", "the sense name 'Sonar' is also O0's",
                 "RSENSE Sonar=7"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "Competence", "C")
        .cls("O2", "CompetenceElement", "Leaf", {{"Priority", "3"}})
        .link("O3", "O0", "O1")
        .link("O4", "O1", "O2");
    v.push_back({"CE without a child", d, "O2 (CompetenceElement Leaf)", "no child", "PLAN A E 3 2 0 3 0 0 2 1 1 0"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main")
        .cls("O1", "ActionPattern", "P")
        .cls("O2", "ActionPatternElement", "Loose")
        .cls("O3", "Action", "Go")
        .link("O4", "O0", "O1")
        .link("O5", "O2", "O3");
    v.push_back({"APE without a parent", d, "O2 (ActionPatternElement Loose)", "no parent", "PLAN A L 3 0 4 1"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Idle", {{"Priority", "7"}}).cls("O1", "Action", "Go");
    v.push_back({"Drive without a child", d, "O0 (Drive Idle)", "no child", "PLAN A D 1 0 7 0 0 2 1 1 0 0 0 0"});
  }
  {
    Drawing d;
    d.cls("O0", "Drive", "Main Drive").cls("O1", "Action", "Go").link("O2", "O0", "O1");
    v.push_back({"name with a space", d, "O0 (Drive Main Drive)", "has a space", "PELEM Main Drive=1"});
  }
  {
    Drawing d;
    d.cls("O0", "RobotSense", "", {{"SenseID", "4"}}).cls("O1", "Drive", "Main").cls("O2", "Action", "Go").link("O3", "O1", "O2");
    v.push_back({"unnamed sense", d, "O0 (RobotSense)", "has no name", "PLAN A D 1 2"});
  }
  return v;
}

TEST(DiaImport, EachRefusalNamesTheObjectAndLenientWritesWhat2016Wrote) {
  for (const DiaRefusal& f : refusals()) {
    SCOPED_TRACE(f.what);
    const Imported strict = import(f.drawing.xml());
    EXPECT_FALSE(strict.ok);
    EXPECT_TRUE(strict.text.empty()) << "no partial output";
    ASSERT_EQ(strict.count(false), 1u) << strict.messages();
    const std::string m = strict.messages();
    EXPECT_NE(m.find("t.dia:"), std::string::npos) << m;
    EXPECT_NE(m.find("Dia object " + f.object), std::string::npos) << m;
    EXPECT_NE(m.find(f.says), std::string::npos) << m;

    const Imported lenient = import(f.drawing.xml(), true);
    ASSERT_TRUE(lenient.ok) << lenient.messages();
    EXPECT_EQ(lenient.count(false), 0u);
    EXPECT_EQ(lenient.count(true), 1u) << lenient.messages();
    EXPECT_NE(lenient.messages().find("Dia object " + f.object), std::string::npos) << lenient.messages();
    EXPECT_EQ(linesStarting(lenient.text, {f.lenientLine}).size(), 1u) << lenient.text;
  }
}

TEST(DiaImport, BrokenFilesAreRefused) {
  Imported r = import("<dia:diagram xmlns:dia=\"x\"><dia:layer>");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.messages().find("not XML"), std::string::npos) << r.messages();
  std::string packed = gzip(goodDrawing().xml());
  packed.resize(packed.size() / 2);
  r = import(packed);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.messages().find("gzip"), std::string::npos) << r.messages();
  r = import("<html/>");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.messages().find("not a Dia drawing"), std::string::npos) << r.messages();
}

// The CLI: a refused import writes no file; run takes a .dia.
TEST(DiaCli, RefusedImportWritesNothingAndRunTakesADrawing) {
  const fs::path dir = fs::temp_directory_path() / ("instinct_dia_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "bad.dia") << refusals()[0].drawing.xml();
    std::ofstream(dir / "good.dia") << goodDrawing().xml();
    std::ofstream(dir / "s.scn") << "sense 7 10\ncycle 3\nsense 7 90\ncycle 2\n";
  }
  using test::runShell;
  using test::shellQuote;
  const auto q = [&](const char* f) { return shellQuote((dir / f).string()); };
  auto r = runShell(shellQuote(kExe) + " import " + q("bad.dia") + " -o " + q("bad.inst"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("Dia object O1 (Drive Main)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad.inst"));
  EXPECT_FALSE(fs::exists(dir / "bad.inst.tmp-instinct"));
  r = runShell(shellQuote(kExe) + " import --lenient " + q("bad.dia") + " -o " + q("bad.inst"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "bad.inst"));

  r = runShell(shellQuote(kExe) + " import " + q("good.dia") + " -o " + q("good.inst"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = runShell(shellQuote(kExe) + " run " + q("good.dia") + " --scenario " + q("s.scn"));
  const auto b = runShell(shellQuote(kExe) + " run " + q("good.inst") + " --scenario " + q("s.scn"));
  EXPECT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(b.status, 0) << b.err;
  EXPECT_NE(a.out.find("action 3 2"), std::string::npos) << a.out;
  EXPECT_EQ(a.out, b.out);
  const auto info = runShell(shellQuote(kExe) + " info " + q("good.dia"));
  EXPECT_EQ(info.status, 0) << info.err;
  const auto check = runShell(shellQuote(kExe) + " check " + q("bad.dia"));
  EXPECT_NE(check.status, 0);
  EXPECT_NE((check.out + check.err).find("O1 (Drive Main)"), std::string::npos) << check.out << check.err;
  EXPECT_NE((check.out + check.err).find("E152 dia-bad-value"), std::string::npos) << check.out << check.err;
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// The corpus drawings against the .inst files the 2016 export wrote from them.

namespace {

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class Id>
std::string traceOf(host::HostPlanner<Id>& p, const fs::path& scenarioFile) {
  host::Scenario s;
  host::Diagnostics d;
  EXPECT_TRUE(host::loadScenarioFile(scenarioFile.string(), IdTraits<Id>::kBits, s, d)) << scenarioFile;
  host::CoreTraceTarget<host::HostPlanner<Id>> target(p);
  std::string out;
  host::runScenario(target, s, {}, [&](const std::string& l) { out += l + "\n"; });
  return out;
}

// Siblings whose run order plan order decides: CEs of one competence with
// equal priority, APEs of one pattern with equal order, drives of equal
// priority. Each as "A before B" for the plan's order, by name.
std::set<std::string> tieOrders(const host::PlanDesc& plan, const host::Names& names) {
  std::map<std::string, std::vector<const host::ElementDesc*>> groups;
  for (const host::ElementDesc& e : plan.elements) {
    if (e.kind == Kind::CompetenceElement)
      groups["C" + std::to_string(e[host::ce_field::parent]) + "/" + std::to_string(e[host::ce_field::priority])]
          .push_back(&e);
    if (e.kind == Kind::ActionPatternElement)
      groups["P" + std::to_string(e[host::ape_field::parent]) + "/" + std::to_string(e[host::ape_field::order])]
          .push_back(&e);
    if (e.kind == Kind::Drive) groups["D/" + std::to_string(e[host::drive_field::priority])].push_back(&e);
  }
  std::set<std::string> out;
  for (const auto& [key, v] : groups)
    for (size_t i = 0; i < v.size(); ++i)
      for (size_t j = i + 1; j < v.size(); ++j)
        out.insert(names.element(v[i]->id()) + " before " + names.element(v[j]->id()));
  return out;
}

struct CorpusDrawing {
  const char* drawing;
  const char* inst;
  const char* scenario;  // under firmware/scenarios
};
const CorpusDrawing kDrawings[] = {{"r5/Plan6.dia", "r5/Plan6.inst", "plan6.scn"},
                                   {"robotworld/DiaPlan3.dia", "robotworld/DiaPlan3.inst", "diaplan3.scn"}};

}  // namespace

TEST(DiaCorpus, ImportGivesThe2016ElementAndNamesLinesAsSortedSets) {
  REQUIRE_CORPUS();
  for (const CorpusDrawing& c : kDrawings) {
    SCOPED_TRACE(c.drawing);
    std::string text;
    host::Diagnostics d;
    ASSERT_TRUE(host::readPlanFile((kCorpus / c.drawing).string(), text, d)) << d.size();
    EXPECT_TRUE(d.empty());
    const std::string old = readAll(kCorpus / c.inst);
    const auto mine = linesStarting(text, kElementLines), theirs = linesStarting(old, kElementLines);
    EXPECT_GT(mine.size(), 20u);
    EXPECT_EQ(mine, theirs);
    const auto myNames = linesStarting(text, kNamesLines), theirNames = linesStarting(old, kNamesLines);
    EXPECT_GT(myNames.size(), 20u);
    EXPECT_EQ(myNames, theirNames);
  }
}

TEST(DiaCorpus, RunningTheDrawingAndTheImportedTextGiveTheSameTrace) {
  REQUIRE_CORPUS();
  for (const CorpusDrawing& c : kDrawings) {
    SCOPED_TRACE(c.drawing);
    host::Diagnostics d;
    host::HostPlanner<uint8_t> fromDrawing, fromText;
    ASSERT_TRUE(fromDrawing.loadFile((kCorpus / c.drawing).string(), false, d));
    std::string text;
    ASSERT_TRUE(host::readPlanFile((kCorpus / c.drawing).string(), text, d));
    ASSERT_TRUE(fromText.loadText(text, "imported.inst", false, d));
    const fs::path scn = fs::path(INSTINCT_SOURCE_DIR) / "firmware" / "scenarios" / c.scenario;
    const std::string a = traceOf(fromDrawing, scn), b = traceOf(fromText, scn);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, b);
  }
}

// The 2016 export wrote Plan6's elements in dictionary order; import writes
// them in object order. Six of its seven ties change order, and plan6.scn
// shows it: at cycle 76 ScanForHuman stops the horizontal scan (SFH5a, HScan)
// before the vertical one (SFH5b, VScan), where the 2016 plan did the reverse.
TEST(DiaCorpus, Plan6TiesThatObjectOrderDecidesDifferentlyFromThe2016Export) {
  REQUIRE_CORPUS();
  host::Diagnostics d;
  host::HostPlanner<uint8_t> drawn, old;
  ASSERT_TRUE(drawn.loadFile((kCorpus / "r5/Plan6.dia").string(), false, d));
  ASSERT_TRUE(old.loadFile((kCorpus / "r5/Plan6.inst").string(), false, d));
  const std::set<std::string> a = tieOrders(drawn.desc(), drawn.names()), b = tieOrders(old.desc(), drawn.names());
  std::set<std::string> changed;
  for (const std::string& t : a)
    if (!b.count(t)) changed.insert(t);
  EXPECT_EQ(changed, (std::set<std::string>{
                         "AheadBlocked(4) before NoScanning(44)", "TIN1(106) before TIN2(107)",
                         "SCAS2(25) before SCAS3(28)", "SAS2(35) before SAS3(37)", "SFH5a(100) before SFH5b(103)",
                         "SFH6a(84) before SFH6b(108)"}));
  EXPECT_EQ(a.size(), 7u);  // HumanPresent(89) before NoHumanPresent(90) in both
  const fs::path scn = fs::path(INSTINCT_SOURCE_DIR) / "firmware" / "scenarios" / "plan6.scn";
  const std::string ta = traceOf(drawn, scn), tb = traceOf(old, scn);
  EXPECT_NE(ta, tb);
  const auto cycle76 = [](const std::string& t) {
    const size_t at = t.find("cycle 76\n");
    return t.substr(at, t.find("cycle 77\n") - at);
  };
  EXPECT_NE(cycle76(ta).find("action 10 0 0 -> S"), std::string::npos) << cycle76(ta);
  EXPECT_NE(cycle76(tb).find("action 11 0 0 -> P"), std::string::npos) << cycle76(tb);
}

// ---------------------------------------------------------------------------
// export -> import gives back the same plan: every .inst under plans/ and the
// corpus (names-only files aside).

namespace {

std::vector<fs::path> planFiles() {
  std::vector<fs::path> out;
  for (const fs::path& dir : {kPlans, kCorpus}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".inst" &&
          readAll(e.path()).find("PLAN A ") != std::string::npos)
        out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string describe(const host::PlanDesc& p) {
  std::string s;
  for (const host::ElementDesc& e : p.elements) {
    s += host::kindCommand(e.kind);
    for (int32_t v : e.fields) s += " " + std::to_string(v);
    s += "\n";
  }
  return s;
}

}  // namespace

TEST(DiaRoundTrip, ExportThenImportGivesTheSamePlanForEveryBundledAndCorpusPlan) {
  const std::vector<fs::path> files = planFiles();
  ASSERT_GE(files.size(), fs::is_directory(kCorpus) ? 12u : 8u);  // plans/ has eight, the corpus four more
  if (!fs::is_directory(kCorpus))
    std::cout << "note: the corpus folder " << kCorpus << " is absent: only plans/ is round-tripped\n";
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    host::HostPlanner<uint16_t> original;
    host::Diagnostics d;
    bool lenient = false;
    if (!original.loadFile(f.string(), false, d)) {
      lenient = true;  // DiaMonitorPlan3's stray text lines
      d.clear();
      ASSERT_TRUE(original.loadFile(f.string(), true, d));
    }
    std::string xml, error, text;
    ASSERT_TRUE(host::exportDia(original.desc(), original.names(), xml, error)) << error;
    ASSERT_TRUE(host::importDia(xml, "exported.dia", false, text, d)) << d.back().str();
    host::HostPlanner<uint16_t> back;
    ASSERT_TRUE(back.loadText(text, "reimported.inst", false, d)) << text;
    EXPECT_EQ(describe(back.desc()), describe(original.desc()));
    EXPECT_EQ(back.desc().elements.size(), original.desc().elements.size());
    std::map<uint32_t, std::string> planNames;
    for (const auto& [id, name] : original.names().elements)
      if (original.desc().find(id)) planNames[id] = name;
    EXPECT_EQ(back.names().elements, planNames);
    EXPECT_EQ(back.names().senses, original.names().senses);
    EXPECT_EQ(back.names().actions, original.names().actions);
    (void)lenient;
  }
}

TEST(DiaRoundTrip, IdsThatAreNotOneToNAndUnnamedElementsAndSensesSurvive) {
  const std::string plan =
      "PLAN R I 0 0 1 2 1 1\n"
      "PLAN A A 200 42 -7\n"
      "PLAN A C 90 1\n"
      "PLAN A E 17 90 200 3 2 99 7 -5 4 1\n"
      "PLAN A E 18 90 200 3 0 5 2 1 0 0\n"
      "PLAN A D 5 90 9 100 5 1 -3 2 1 4 2 6\n"
      "PELEM Act=200\nRSENSE Touch=5\n";
  host::HostPlanner<uint8_t> original;
  host::Diagnostics d;
  ASSERT_TRUE(original.loadText(plan, "t.inst", false, d)) << (d.empty() ? "" : d[0].str());
  std::string xml, error, text;
  ASSERT_TRUE(host::exportDia(original.desc(), original.names(), xml, error)) << error;
  EXPECT_NE(xml.find("#99#"), std::string::npos);  // an unnamed sense is drawn as its number
  ASSERT_TRUE(host::importDia(xml, "e.dia", false, text, d)) << d.back().str();
  host::HostPlanner<uint8_t> back;
  ASSERT_TRUE(back.loadText(text, "r.inst", false, d)) << text;
  EXPECT_EQ(describe(back.desc()), describe(original.desc()));
  EXPECT_EQ(back.names().elements, original.names().elements);
  EXPECT_EQ(back.names().senses, original.names().senses);
}

// ---------------------------------------------------------------------------
// instinct draw: the diagram, and the coverage map of a run.

namespace {

const char* kDrawPlan =
    "PLAN R I 1 2 1 2 2 2\n"
    "PLAN A D 1 2 200 0 7 3 50 10 0 0 0 0\n"  // Main: Sonar < 50, h 10 -> Pick
    "PLAN A D 9 5 100 0 0 5 0 0 0 0 0 0\n"    // Never: FL -> Seq
    "PLAN A C 2 1\n"
    "PLAN A E 3 2 6 4 0 7 2 0 0 0\n"  // CE Far: sense 7 > 0 -> Beep
    "PLAN A E 4 2 6 4 0 7 1 3 0 0\n"  // CE Other: same priority group
    "PLAN A P 5\n"
    "PLAN A L 10 5 11 1\n"
    "PLAN A L 12 5 6 2\n"
    "PLAN A A 6 3 2\n"
    "PLAN A A 11 4 0\n"
    "PELEM Main=1\nPELEM Pick=2\nPELEM Far=3\nPELEM Never=9\nPELEM Beep=6\n"
    "RSENSE Sonar=7\nRACTION Buzz=3\n";

host::PlanDesc drawPlan(host::Names& names) {
  host::HostPlanner<uint8_t> p;
  host::Diagnostics d;
  EXPECT_TRUE(p.loadText(kDrawPlan, "draw.inst", false, d)) << (d.empty() ? "" : d[0].str());
  names = p.names();
  return p.desc();
}

}  // namespace

TEST(DiaDraw, DotShowsDrivesInPriorityOrderGroupsReleasersNamesAndIds) {
  host::Names names;
  const host::PlanDesc plan = drawPlan(names);
  const std::string dot = host::planDot(plan, names, {});
  // Drives side by side, highest priority first.
  EXPECT_NE(dot.find("{ rank=same; e1; e9; }"), std::string::npos) << dot;
  // Releasers on the elements, with names; TR/FL in words.
  EXPECT_NE(dot.find("Sonar &lt; 50, h 10"), std::string::npos) << dot;
  EXPECT_NE(dot.find("never"), std::string::npos);
  // The CE group of priority 4 in one row, OR shown; a CE without a name by its ID.
  EXPECT_NE(dot.find("p4</FONT></TD><TD PORT=\"e3\""), std::string::npos) << dot;
  EXPECT_NE(dot.find(">or<"), std::string::npos);
  EXPECT_NE(dot.find("CE 4"), std::string::npos) << dot;
  EXPECT_NE(dot.find("OR within a group"), std::string::npos);
  // The APEs in order, with edges from their cells to their children.
  EXPECT_LT(dot.find("PORT=\"e10\""), dot.find("PORT=\"e12\""));
  EXPECT_NE(dot.find("e5:e12 -> e6;"), std::string::npos) << dot;
  EXPECT_NE(dot.find("e2:e3 -> e6;"), std::string::npos) << dot;
  // Actions with their action's name, or its number.
  EXPECT_NE(dot.find("Buzz 2"), std::string::npos);
  EXPECT_NE(dot.find("action 4 0"), std::string::npos);
  EXPECT_EQ(dot.find("never ran"), std::string::npos);  // no coverage without a run
}

TEST(DiaDraw, RendersSvgAndPng) {
  host::Names names;
  const std::string dot = host::planDot(drawPlan(names), names, {});
  std::string svg, png, error;
  ASSERT_TRUE(host::renderDot(dot, "svg", svg, error)) << error;
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("Sonar &lt; 50, h 10"), std::string::npos);
  ASSERT_TRUE(host::renderDot(dot, "png", png, error)) << error;
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_FALSE(host::renderDot("digraph {", "svg", svg, error));
}

TEST(DiaDraw, CoverageCountsEachElementsEventsAndMarksWhatNeverRan) {
  host::Names names;
  const host::PlanDesc plan = drawPlan(names);
  host::HostPlanner<uint8_t> p;
  host::Diagnostics d;
  ASSERT_TRUE(p.loadText(kDrawPlan, "draw.inst", false, d));
  host::Scenario s;
  ASSERT_TRUE(host::parseScenario("sense 7 10\ncycle 3\nsense 7 90\ncycle 2\n", "t.scn", 8, s, d));
  host::CoreTraceTarget<host::HostPlanner<uint8_t>> target(p);
  host::Coverage cov;
  cov.scenario = "test.scn";
  host::TraceOptions topt;
  topt.events = true;
  host::runScenario(target, s, topt, [&](const std::string& l) { cov.addTraceLine(l); });
  EXPECT_EQ(cov.cycles, 5u);
  // Main is released for the first three cycles; its competence runs CE Far
  // (sense 7 > 0), whose action Buzz succeeds.
  EXPECT_EQ(cov.counts[1].executed, 3u);
  EXPECT_EQ(cov.counts[3].executed, 3u);
  EXPECT_EQ(cov.counts[3].success, 3u);
  EXPECT_EQ(cov.counts[6].executed, 3u);
  EXPECT_EQ(cov.counts.count(9), 0u);   // Never
  EXPECT_EQ(cov.counts.count(10), 0u);  // Seq's APEs
  host::DrawOptions o;
  o.coverage = &cov;
  const std::string dot = host::planDot(plan, names, o);
  EXPECT_NE(dot.find("coverage of test.scn (5 cycles)"), std::string::npos);
  // Never ran: grey, dashed, said so.
  const size_t never = dot.find("e9 [");
  ASSERT_NE(never, std::string::npos);
  const std::string neverLine = dot.substr(never, dot.find('\n', never) - never);
  EXPECT_NE(neverLine.find("dashed"), std::string::npos) << neverLine;
  EXPECT_NE(neverLine.find("#e6e6e6"), std::string::npos) << neverLine;
  EXPECT_NE(neverLine.find("never ran"), std::string::npos) << neverLine;
  const size_t beep = dot.find("e6 [");
  const std::string beepLine = dot.substr(beep, dot.find('\n', beep) - beep);
  EXPECT_NE(beepLine.find("ran 3, ok 3"), std::string::npos) << beepLine;
  EXPECT_EQ(beepLine.find("dashed"), std::string::npos) << beepLine;
  EXPECT_EQ(beepLine.find("#e6e6e6"), std::string::npos) << beepLine;
}

TEST(DiaCli, DrawWritesSvgWithCoverageAndRefusesUnknownFormats) {
  const fs::path dir = fs::temp_directory_path() / ("instinct_draw_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "p.inst") << kDrawPlan;
  std::ofstream(dir / "s.scn") << "sense 7 10\ncycle 3\n";
  using test::runShell;
  using test::shellQuote;
  const auto q = [&](const char* f) { return shellQuote((dir / f).string()); };
  auto r = runShell(shellQuote(kExe) + " draw " + q("p.inst") + " --run " + q("s.scn") + " -o " + q("p.svg"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = readAll(dir / "p.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("never ran"), std::string::npos);
  EXPECT_NE(svg.find("coverage of s.scn (3 cycles)"), std::string::npos);
  r = runShell(shellQuote(kExe) + " draw " + q("p.inst"));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("digraph plan {", 0), 0u) << r.out;
  r = runShell(shellQuote(kExe) + " draw " + q("p.inst") + " -o " + q("p.txt"));
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(dir / "p.txt"));
  r = runShell(shellQuote(kExe) + " export " + q("p.inst") + " -o " + q("p.dia"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = runShell(shellQuote(kExe) + " import " + q("p.dia"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(linesStarting(r.out, {"PLAN A "}), linesStarting(kDrawPlan, {"PLAN A "}));
  fs::remove_all(dir);
}

TEST(DiaImport, LoadErrorsOfADrawingPointAtItsObjects) {
  // Imported leniently, an APE without a child is written with child 0,
  // which the load refuses (SPEC §12): the error names the drawing's line
  // of that object, not a line of the imported text.
  Drawing d;
  d.cls("O0", "Drive", "Main").cls("O1", "ActionPattern", "P").cls("O2", "ActionPatternElement", "Childless")
      .link("O3", "O0", "O1").link("O4", "O1", "O2");
  const std::string xml = d.xml();
  const fs::path file = fs::temp_directory_path() / ("instinct_dia_lines_" + std::to_string(getpid()) + ".dia");
  std::ofstream(file) << xml;
  host::HostPlanner<uint8_t> p;
  host::Diagnostics diags;
  EXPECT_FALSE(p.loadFile(file.string(), true, diags));
  fs::remove(file);
  const size_t objectLine = 1 + static_cast<size_t>(std::count(xml.begin(), xml.begin() + xml.find("id=\"O2\""), '\n'));
  bool pointed = false;
  for (const host::Diagnostic& x : diags)
    if (!x.warning && x.line == static_cast<int>(objectLine)) pointed = true;
  std::string all;
  for (const host::Diagnostic& x : diags) all += x.str() + "\n";
  EXPECT_TRUE(pointed) << "object line " << objectLine << "\n" << all;
}

TEST(DiaCorpus, InstinctRunOnTheDrawingAndOnWhatImportWroteGiveIdenticalTraces) {
  REQUIRE_CORPUS();
  const fs::path out = fs::temp_directory_path() / ("instinct_plan6_" + std::to_string(getpid()) + ".inst");
  using test::runShell;
  using test::shellQuote;
  const std::string dia = shellQuote((kCorpus / "r5/Plan6.dia").string());
  const std::string scn =
      shellQuote((fs::path(INSTINCT_SOURCE_DIR) / "firmware" / "scenarios" / "plan6-random-1.scn").string());
  auto r = runShell(shellQuote(kExe) + " import " + dia + " -o " + shellQuote(out.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = runShell(shellQuote(kExe) + " run " + dia + " --events --scenario " + scn);
  const auto b = runShell(shellQuote(kExe) + " run " + shellQuote(out.string()) + " --events --scenario " + scn);
  fs::remove(out);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_GT(a.out.size(), 10000u);
  EXPECT_EQ(a.out, b.out);
}
