// The text command interpreter (SPEC §11) against a model of the plan store,
// with rc::state: random sequences of valid and invalid commands on a
// Planner<Id> with a fixed buffer (with and without the ID directory). The
// model is the SPEC's table: a map ID -> (kind, fields), capacities per kind,
// the plan ID. After every command:
//   - acceptance and the refusal reason (and the field at fault) are the
//     SPEC's (wrong number of fields, unknown letter, number out of range,
//     duplicate ID, no reserved room, no such element);
//   - a refused command changes nothing: S C, S S, D H, I R and D N / D C of
//     every element read the same before and after;
//   - D N reads back exactly what was added, S C and D H match the model.
#include <rapidcheck/state.h>

#include <cstring>
#include <functional>

#include <map>
#include <memory>
#include <sstream>

#include "instinct/commands.h"
#include "support/prop.h"

namespace instinct::prop {
namespace {

// Field types of each command, from SPEC §1 and §11 (independent of the
// core's own tables): i own ID 1..MAX, r reference/ID 0..MAX, n unsigned ID
// wide, c comparator 0..255, b 0/1, u unsigned 16-bit, s signed 16-bit.
const char* kindFields(Kind k) {
  switch (k) {
    case Kind::Drive: return "irnuncsssnnn";
    case Kind::Competence: return "ib";
    case Kind::CompetenceElement: return "irrnnncsnn";
    case Kind::ActionPattern: return "i";
    case Kind::ActionPatternElement: return "irrn";
    case Kind::Action: return "irs";
  }
  return "";
}
const char kLetters[] = "APCELD";  // by Kind index
const Kind kRiOrder[6] = {Kind::ActionPattern, Kind::ActionPatternElement, Kind::Competence,
                          Kind::CompetenceElement, Kind::Drive, Kind::Action};

bool fits(char type, int64_t v, uint32_t max) {
  switch (type) {
    case 'i': return v >= 1 && v <= max;
    case 'c': return v >= 0 && v <= 255;
    case 'b': return v == 0 || v == 1;
    case 'u': return v >= 0 && v <= 65535;
    case 's': return v >= -32768 && v <= 32767;
    default: return v >= 0 && v <= max;
  }
}

struct Elem {
  Kind kind = Kind::Action;
  std::vector<int64_t> fields;
};

struct StoreModel {
  int bits = 8;
  bool directory = false;
  size_t bufferSize = 0;
  uint32_t cap[6] = {};  // by Kind index; all 0 until R I
  std::vector<std::pair<uint32_t, Elem>> elements;  // plan order
  uint16_t planId = 0;
  bool ran = false;  // a cycle ran: counters are no longer all 0

  uint32_t max() const { return bits == 8 ? 0xFFu : 0xFFFFu; }
  const Elem* find(uint32_t id) const {
    for (const auto& e : elements)
      if (e.first == id) return &e.second;
    return nullptr;
  }
  uint32_t count(Kind k) const {
    uint32_t n = 0;
    for (const auto& e : elements) n += e.second.kind == k;
    return n;
  }
  uint32_t highest() const {
    uint32_t h = 0;
    for (const auto& e : elements) h = std::max(h, e.first);
    return h;
  }
};

std::string describe(Kind k, const std::vector<int64_t>& f) {
  std::string s = std::string("A ") + kLetters[kindIndex(k)];
  for (int64_t v : f) s += " " + std::to_string(v);
  return s;
}

// What the SPEC says a line does on the store.
struct Expect {
  bool accepted = true;
  std::vector<Refusal> reasons;  // acceptable refusals (several may apply)
  uint8_t field = 0;             // field at fault for parse refusals, 0 = do not check
  std::vector<std::string> output;  // exact reply lines; "*" matches any one line
  bool checkOutput = true;
  std::function<void(StoreModel&)> change;
};

size_t bytesFor(const StoreModel& m, const uint32_t (&cap)[6]) {
  if (m.bits == 8) {
    Counts<uint8_t> c;
    for (int k = 0; k < 6; ++k) c.n[k] = static_cast<uint8_t>(cap[k]);
    return Planner<uint8_t>::bytesFor(c);
  }
  Counts<uint16_t> c;
  for (int k = 0; k < 6; ++k) c.n[k] = static_cast<uint16_t>(cap[k]);
  return Planner<uint16_t>::bytesFor(c);
}

bool parseNumber(const std::string& t, int64_t& v) {
  size_t i = t[0] == '-' ? 1 : 0;
  if (i == t.size()) return false;
  int64_t x = 0;
  for (; i < t.size(); ++i) {
    if (t[i] < '0' || t[i] > '9') return false;
    if (x < (int64_t{1} << 40)) x = x * 10 + (t[i] - '0');
  }
  v = t[0] == '-' ? -x : x;
  return true;
}

Expect expect(const StoreModel& m, const std::string& raw) {
  Expect e;
  auto refuse = [&](Refusal r, uint8_t field = 0) {
    e.accepted = false;
    e.reasons = {r};
    e.field = field;
    return e;
  };
  std::string line = raw.substr(0, raw.find("//"));
  if (!line.empty() && line.back() == '\n') line.pop_back();
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> w;
  {
    std::string cur;
    for (char ch : line + " ") {
      if (ch == ' ' || ch == '\t') {
        if (!cur.empty()) w.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
  }
  if (!w.empty() && w[0] == "PLAN") w.erase(w.begin());
  if (w.empty() || w[0] == "PELEM" || w[0] == "RACTION" || w[0] == "RSENSE") return e;  // nothing to do
  if (w[0].size() != 1 || w.size() < 2 || w[1].size() != 1) return refuse(Refusal::UnknownCommand);
  const char g = w[0][0], l = w[1][0];
  std::string spec;
  Kind kind = Kind::Action;
  bool isAdd = false;
  if (g == 'A') {
    const char* at = std::strchr(kLetters, l);
    if (!at || !l) return refuse(Refusal::UnknownCommand);
    kind = static_cast<Kind>(at - kLetters);
    spec = kindFields(kind);
    isAdd = true;
  } else if (g == 'R' && l == 'C') {
    spec = "";
  } else if (g == 'R' && l == 'I') {
    spec = "nnnnnn";
  } else if (g == 'M' && l == 'N') {
    spec = "rbbbbbb";
  } else if (g == 'M' && l == 'G') {
    spec = "bbbbbb";
  } else if (g == 'D' && (l == 'N' || l == 'C')) {
    spec = "r";
  } else if ((g == 'D' && l == 'H') || (g == 'S' && (l == 'C' || l == 'S')) || (g == 'I' && l == 'R')) {
    spec = "";
  } else if (g == 'I' && l == 'S') {
    spec = "u";
  } else {
    return refuse(Refusal::UnknownCommand);
  }
  std::vector<int64_t> v;
  for (size_t f = 0; f < spec.size(); ++f) {
    const uint8_t field = static_cast<uint8_t>(f + 1);
    if (2 + f >= w.size()) return refuse(Refusal::MissingField, field);
    int64_t x = 0;
    if (!parseNumber(w[2 + f], x)) return refuse(Refusal::NotANumber, field);
    if (!fits(spec[f], x, m.max())) return refuse(Refusal::OutOfRange, field);
    v.push_back(x);
  }
  if (w.size() > 2 + spec.size()) return refuse(Refusal::ExtraField, static_cast<uint8_t>(spec.size() + 1));

  if (isAdd) {
    const uint32_t id = static_cast<uint32_t>(v[0]);
    std::vector<Refusal> reasons;
    if (m.count(kind) >= m.cap[kindIndex(kind)]) reasons.push_back(Refusal::NoRoom);
    if (m.find(id)) reasons.push_back(Refusal::DuplicateId);
    if (!reasons.empty()) {
      e.accepted = false;
      e.reasons = reasons;
      return e;
    }
    e.change = [id, kind, v](StoreModel& s) { s.elements.push_back({id, Elem{kind, v}}); };
    return e;
  }
  switch (g) {
    case 'R':
      if (l == 'C') {
        e.change = [](StoreModel& s) {
          s.elements.clear();
          for (uint32_t& c : s.cap) c = 0;
        };
      } else {
        uint32_t cap[6] = {};
        for (int i = 0; i < 6; ++i) cap[kindIndex(kRiOrder[i])] = static_cast<uint32_t>(v[static_cast<size_t>(i)]);
        if (bytesFor(m, cap) > m.bufferSize) return refuse(Refusal::NoRoom);
        e.change = [cap](StoreModel& s) {
          s.elements.clear();
          for (int k = 0; k < 6; ++k) s.cap[k] = cap[k];
        };
      }
      return e;
    case 'M':
      if (l == 'N' && !m.find(static_cast<uint32_t>(v[0]))) return refuse(Refusal::NotFound, 1);
      return e;
    case 'D':
      if (l == 'H') {
        e.output = {std::to_string(m.highest())};
        return e;
      } else {
        const Elem* el = m.find(static_cast<uint32_t>(v[0]));
        if (!el) return refuse(Refusal::NotFound, 1);
        if (l == 'N') {
          e.output = {describe(el->kind, el->fields)};
        } else if (!m.ran) {
          e.output = {std::to_string(v[0]) + " 0 0"};
        } else {
          e.checkOutput = false;
        }
        return e;
      }
    case 'S':
      if (l == 'C') {
        std::string s;
        for (int i = 0; i < 6; ++i) s += (i ? " " : "") + std::to_string(m.count(kRiOrder[i]));
        e.output = {s};
      } else {
        e.output = {"*"};
      }
      return e;
    default:  // I
      if (l == 'S') {
        const uint16_t id = static_cast<uint16_t>(v[0]);
        e.change = [id](StoreModel& s) { s.planId = id; };
      } else {
        e.output = {std::to_string(m.planId)};
      }
      return e;
  }
}

// The system under test: a planner on a fixed buffer.
struct StoreSut {
  virtual ~StoreSut() = default;
  virtual CommandResult send(const std::string& line, std::vector<std::string>& out) = 0;
  virtual void cycle() = 0;
};

template <class Id>
struct PlannerSut : StoreSut {
  std::vector<uint8_t> buffer, idKind;
  std::vector<Id> idIndex;
  std::unique_ptr<Planner<Id>> planner;
  PlannerSut(size_t bufferSize, bool directory) : buffer(bufferSize, 0xA5) {  // the planner must not rely on a cleared buffer
    PlannerConfig<Id> cfg;
    cfg.buffer = buffer.data();
    cfg.bufferSize = buffer.size();
    if (directory) {
      idKind.assign(IdTraits<Id>::kMax + 1u, 0);
      idIndex.assign(IdTraits<Id>::kMax + 1u, 0);
      cfg.idKind = idKind.data();
      cfg.idIndex = idIndex.data();
    }
    cfg.env.readSense = [](void*, uint16_t) -> int16_t { return 0; };
    cfg.env.executeAction = [](void*, uint16_t, int16_t, bool) -> Status { return SUCCESS; };
    planner = std::make_unique<Planner<Id>>(cfg);
  }
  CommandResult send(const std::string& line, std::vector<std::string>& out) override {
    out.clear();
    Output o;
    o.context = &out;
    o.line = [](void* c, const char* t, uint8_t n) { static_cast<std::vector<std::string>*>(c)->emplace_back(t, n); };
    return runCommand(*planner, line.data(), line.size(), &o);
  }
  void cycle() override { planner->runPlan(); }
};

// Everything the commands can read back, for "a refused command changes
// nothing".
std::vector<std::string> observe(const StoreModel& m, StoreSut& sut) {
  std::vector<std::string> all, out;
  for (const char* q : {"S C", "S S", "D H", "I R"}) {
    sut.send(q, out);
    all.insert(all.end(), out.begin(), out.end());
  }
  for (const auto& el : m.elements)
    for (const char* q : {"D N ", "D C "}) {
      sut.send(q + std::to_string(el.first), out);
      all.push_back(q + std::to_string(el.first) + ": " + (out.empty() ? "<none>" : out[0]));
    }
  return all;
}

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

using Cmd = rc::state::Command<StoreModel, StoreSut>;

// A command line sent to the interpreter.
struct LineCmd : Cmd {
  std::string line;
  void apply(StoreModel& m) const override {
    const Expect e = expect(m, line);
    if (e.accepted && e.change) e.change(m);
  }
  void run(const StoreModel& m, StoreSut& sut) const override {
    const Expect e = expect(m, line);
    const std::vector<std::string> before = observe(m, sut);
    std::vector<std::string> out;
    const CommandResult r = sut.send(line, out);
    RC_ASSERT(r.ok() == e.accepted);
    if (!e.accepted) {
      const bool known = std::find(e.reasons.begin(), e.reasons.end(), r.refusal) != e.reasons.end();
      if (!known) RC_FAIL(std::string("refused as ") + refusalName(r.refusal) + ", the SPEC says " + refusalName(e.reasons[0]));
      if (e.field) RC_ASSERT(r.field == e.field);
      RC_ASSERT(out.empty());
      const std::vector<std::string> after = observe(m, sut);
      RC_ASSERT(after == before);  // a refused command changes nothing
      return;
    }
    if (e.checkOutput) {
      RC_ASSERT(out.size() == e.output.size());
      for (size_t i = 0; i < out.size(); ++i)
        if (e.output[i] != "*") RC_ASSERT(out[i] == e.output[i]);
    } else {
      RC_ASSERT(out.size() == 1u);
    }
    // The store now reads as the model says.
    StoreModel next = m;
    if (e.change) e.change(next);
    std::vector<std::string> o;
    sut.send("S C", o);
    std::string counts;
    for (int i = 0; i < 6; ++i) counts += (i ? " " : "") + std::to_string(next.count(kRiOrder[i]));
    RC_ASSERT(o == std::vector<std::string>{counts});
    sut.send("D H", o);
    RC_ASSERT(o == std::vector<std::string>{std::to_string(next.highest())});
    sut.send("I R", o);
    RC_ASSERT(o == std::vector<std::string>{std::to_string(next.planId)});
    for (const auto& el : next.elements) {
      sut.send("D N " + std::to_string(el.first), o);
      RC_ASSERT(o == std::vector<std::string>{describe(el.second.kind, el.second.fields)});  // D N reads back
    }
  }
  void show(std::ostream& os) const override { os << "'" << line << "'"; }
};

// Numbers for a field of a type: mostly in range, sometimes out of it or no
// number at all.
std::string fieldToken(char type, uint32_t max, const std::vector<uint32_t>& ids, bool wild) {
  if (wild) {
    switch (*chooseIndex({3, 2, 2, 1, 1, 1})) {
      case 0: return type == 's' ? "40000" : type == 'u' ? "65536" : type == 'c' ? "256" : type == 'b' ? "2"
                                                                                                         : std::to_string(max + 1u);
      case 1: return "-1";
      case 2: return std::string(*rc::gen::element("x", "1a", "+1", "-", "--1", "0x1", "1.5"));
      case 3: return "99999999999999";
      case 4: return "-0";
      default: return type == 'i' ? "0" : "-32769";
    }
  }
  switch (type) {
    case 'i':
    case 'r':
      if (!ids.empty() && *chooseIndex({1, 1}) == 0) return std::to_string(ids[*index(static_cast<uint32_t>(ids.size()))]);
      return std::to_string(*choose<int32_t>({{6, uniform(1, 6)}, {1, rc::gen::just(static_cast<int32_t>(max))},
                                              {1, uniform(1, static_cast<int32_t>(max))}}));
    case 'n':
      return std::to_string(*choose<int32_t>({{6, uniform(0, 4)}, {1, rc::gen::just(static_cast<int32_t>(max))},
                                              {1, uniform(0, static_cast<int32_t>(max))}}));
    case 'c': return std::to_string(*uniform(0, 255));
    case 'b': return std::to_string(*uniform(0, 1));
    case 'u': return std::to_string(*choose<int32_t>({{3, uniform(0, 10)}, {1, uniform(0, 65535)}}));
    default:
      return std::to_string(*choose<int32_t>({{3, uniform(-5, 5)}, {1, rc::gen::just(-32768)},
                                              {1, rc::gen::just(32767)}, {1, uniform(-32768, 32767)}}));
  }
}

std::string fieldsLine(const std::string& head, const std::string& spec, uint32_t max,
                       const std::vector<uint32_t>& ids, bool allValid) {
  // Sometimes one field is bad, one missing or one too many.
  const uint32_t mode = allValid ? 0 : *chooseIndex({4, 2, 1, 1});
  const size_t bad = spec.empty() ? 0 : *index(static_cast<uint32_t>(spec.size()));
  std::string s = head;
  size_t n = spec.size();
  if (mode == 2 && n) --n;
  for (size_t f = 0; f < n; ++f) s += " " + fieldToken(spec[f], max, ids, mode == 1 && f == bad);
  if (mode == 3) s += " 1";
  return s;
}

std::vector<uint32_t> idsOf(const StoreModel& m) {
  std::vector<uint32_t> ids;
  for (const auto& e : m.elements) ids.push_back(e.first);
  return ids;
}

// A fresh ID when one is free, to make accepted adds likely.
std::string freshId(const StoreModel& m) {
  for (int tries = 0; tries < 8; ++tries) {
    const uint32_t id = static_cast<uint32_t>(*choose<int32_t>({{4, uniform(1, 12)}, {1, uniform(1, static_cast<int32_t>(m.max()))}}));
    if (!m.find(id)) return std::to_string(id);
  }
  return "1";
}

struct AddValid : LineCmd {
  explicit AddValid(const StoreModel& m) {
    std::vector<uint32_t> room;
    for (uint32_t k = 0; k < 6; ++k)
      if (m.count(static_cast<Kind>(k)) < m.cap[k]) room.push_back(k);
    const Kind k = static_cast<Kind>(room.empty() ? *index(6) : room[*index(static_cast<uint32_t>(room.size()))]);
    const std::string spec = kindFields(k);
    line = std::string("A ") + kLetters[kindIndex(k)] + " " + freshId(m);
    if (*chooseIndex({5, 1}) == 1) line = "PLAN " + line;  // the prefix the server sends
    line = fieldsLine(line, spec.substr(1), m.max(), idsOf(m), true);
  }
};

struct AddAny : LineCmd {
  explicit AddAny(const StoreModel& m) {
    const Kind k = static_cast<Kind>(*index(6));
    line = fieldsLine(std::string("A ") + kLetters[kindIndex(k)], kindFields(k), m.max(), idsOf(m), false);
  }
};

struct Reserve : LineCmd {
  explicit Reserve(const StoreModel& m) {
    line = "R I";
    const bool bad = *chooseIndex({6, 1}) == 1;
    for (int i = 0; i < 6; ++i)
      line += " " + std::to_string(*choose<int32_t>({{8, uniform(0, 4)},
                                                     {1, uniform(0, static_cast<int32_t>(m.max()))},
                                                     {1, rc::gen::just(static_cast<int32_t>(m.max()))}}));
    if (bad) line = fieldsLine("R I", "nnnnnn", m.max(), {}, false);
  }
};

struct Reset : LineCmd {
  Reset() { line = "R C"; }
};

struct Monitor : LineCmd {
  explicit Monitor(const StoreModel& m) {
    if (*chooseIndex({2, 1}) == 0)
      line = fieldsLine("M N", "rbbbbbb", m.max(), idsOf(m), *chooseIndex({3, 1}) == 0);
    else
      line = fieldsLine("M G", "bbbbbb", m.max(), {}, *chooseIndex({3, 1}) == 0);
  }
};

struct Show : LineCmd {
  explicit Show(const StoreModel& m) {
    switch (*chooseIndex({3, 2, 1, 1, 1})) {
      case 0: line = fieldsLine("D N", "r", m.max(), idsOf(m), *chooseIndex({4, 1}) == 0); break;
      case 1: line = fieldsLine("D C", "r", m.max(), idsOf(m), *chooseIndex({4, 1}) == 0); break;
      case 2: line = "D H"; break;
      case 3: line = "S C"; break;
      default: line = "S S"; break;
    }
  }
};

struct PlanId : LineCmd {
  explicit PlanId(const StoreModel& m) {
    line = *chooseIndex({1, 1}) == 0 ? fieldsLine("I S", "u", m.max(), {}, *chooseIndex({3, 1}) == 0) : "I R";
  }
};

struct Garbage : LineCmd {
  explicit Garbage(const StoreModel&) {
    switch (*chooseIndex({2, 2, 2, 1, 1, 1, 1})) {
      case 0:
        line = *rc::gen::element<std::string>("a d 1", "r c", "X Y", "A", "R", "AD 1", "A Q 1", "RC", "D", "S X",
                                               "I", "M X 1", "PLANR C", "PELEMx=1", "Z Z Z");
        break;
      case 1:
        line = *rc::gen::element<std::string>("", "   ", "\t", "// only a comment", "PLAN", "PELEM name=3",
                                               "RACTION move=1", "RSENSE sonar=2", "PLAN // nothing");
        break;
      case 2: {  // near-miss characters
        const std::string alphabet = "ARMDSICNHEPLG 0123456789-xy\t/";
        const int n = *uniform(1, 12);
        for (int i = 0; i < n; ++i) line += alphabet[static_cast<size_t>(*uniform(0, static_cast<int32_t>(alphabet.size() - 1)))];
        break;
      }
      case 3: line = "S C\r"; break;  // CR LF ending
      case 4: line = "D\tH  // highest"; break;
      case 5: line = "R C // clear"; break;
      default: line = "I S 7//comment"; break;
    }
  }
};

struct Cycle : Cmd {
  void apply(StoreModel& m) const override { m.ran = true; }
  void run(const StoreModel& m, StoreSut& sut) const override {
    // Linking a plan for a cycle (and unlinking it for the next add) keeps
    // what D N reads back.
    sut.cycle();
    std::vector<std::string> o;
    for (const auto& el : m.elements) {
      sut.send("D N " + std::to_string(el.first), o);
      RC_ASSERT(o == std::vector<std::string>{describe(el.second.kind, el.second.fields)});
    }
  }
  void show(std::ostream& os) const override { os << "<one plan cycle>"; }
};

void commandsAgainstStore(int bits) {
  checkProperty(
      [bits] {
        StoreModel m;
        m.bits = bits;
        m.directory = *chooseIndex({1, 1}) == 1;
        m.bufferSize = static_cast<size_t>(*choose<int32_t>({{3, uniform(256, 2048)}, {1, uniform(0, 256)}}));
        std::unique_ptr<StoreSut> sut;
        if (bits == 8)
          sut = std::make_unique<PlannerSut<uint8_t>>(m.bufferSize, m.directory);
        else
          sut = std::make_unique<PlannerSut<uint16_t>>(m.bufferSize, m.directory);
        rc::state::check(m, *sut,
                         rc::state::gen::execOneOfWithArgs<AddValid, AddValid, AddValid, AddAny, Reserve, Reserve,
                                                           Reset, Monitor, Show, Show, PlanId, Garbage, Cycle>());
      },
      // Default case count per ID width (README.md).
      8000);
}

}  // namespace

TEST(CommandInterpreter8, AgainstPlanStoreModel) { commandsAgainstStore(8); }
TEST(CommandInterpreter16, AgainstPlanStoreModel) { commandsAgainstStore(16); }

}  // namespace instinct::prop
