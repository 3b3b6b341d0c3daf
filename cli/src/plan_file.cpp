#include "instinct/host/plan_file.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

namespace instinct::host {

namespace {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

// Words of a line up to a `//` comment, with their 1-based columns.
std::vector<std::pair<std::string, int>> words(const std::string& line) {
  std::vector<std::pair<std::string, int>> out;
  size_t i = 0;
  const size_t end = line.find("//");
  const size_t n = std::min(end, line.size());
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back({line.substr(start, i - start), static_cast<int>(start + 1)});
  }
  return out;
}

// The command words (after an optional PLAN) of a line, e.g. "A E".
std::vector<std::pair<std::string, int>> commandWords(const std::string& line) {
  auto w = words(line);
  if (!w.empty() && w[0].first == "PLAN") w.erase(w.begin());
  return w;
}

const char* commandFieldName(const std::string& group, const std::string& letter, size_t i) {
  static const char* kRI[] = {"nAP", "nAPE", "nC", "nCE", "nD", "nA"};
  static const char* kFlags[] = {"executed", "success", "inProgress", "fail", "error", "sense"};
  Kind k;
  if (group == "A" && letter.size() == 1 && kindOfLetter(letter[0], k)) return fieldName(k, i);
  if (group == "R" && letter == "I" && i < 6) return kRI[i];
  if (group == "M" && letter == "N") return i == 0 ? "id" : i <= 6 ? kFlags[i - 1] : "?";
  if (group == "M" && letter == "G" && i < 6) return kFlags[i];
  if (group == "I") return "planId";
  return "id";
}

std::string kindPhrase(Kind k) {
  switch (k) {
    case Kind::Action: return "an Action";
    case Kind::ActionPattern: return "an Action Pattern";
    case Kind::Competence: return "a Competence";
    case Kind::CompetenceElement: return "a Competence Element";
    case Kind::ActionPatternElement: return "an Action Pattern Element";
    case Kind::Drive: return "a Drive";
  }
  return "?";
}

// "Action Pattern" and so on, without the article.
std::string kindWords(Kind k) {
  const std::string p = kindPhrase(k);
  return p.substr(p.find(' ') + 1);
}

// The `instinct check` rule of each §12 problem (host/check.h).
const char* problemRule(ProblemCode c) {
  switch (c) {
    case ProblemCode::NoDrive: return "E111";
    case ProblemCode::MissingChild: return "E112";
    case ProblemCode::WrongChildKind: return "E113";
    case ProblemCode::MissingParent: return "E114";
    case ProblemCode::WrongParentKind: return "E115";
    case ProblemCode::EmptyCompetence: return "E116";
    case ProblemCode::EmptyPattern: return "E117";
    case ProblemCode::Cycle: return "E118";
    case ProblemCode::TooDeep: return "E119";
    case ProblemCode::BadImage: break;  // images only: never from a text plan
  }
  return "E101";
}

// The field a refusal names, as the line spells it: the command's letters,
// the field's name, its text and its type letter (fields.h).
struct RefusedField {
  std::string group, letter, name, token;
  char type = 'n';
};
RefusedField refusedField(const std::string& line, const CommandResult& r) {
  const auto w = commandWords(line);
  RefusedField f;
  f.group = w.size() > 0 ? w[0].first : "";
  f.letter = w.size() > 1 ? w[1].first : "";
  const size_t i = r.field ? r.field - 1u : 0u;
  f.name = commandFieldName(f.group, f.letter, i);
  f.token = r.field && w.size() > 1u + r.field ? w[1u + r.field].first : "";
  Kind kind;
  if (f.group == "A" && f.letter.size() == 1 && kindOfLetter(f.letter[0], kind))
    f.type = static_cast<char>(fieldSpec(kind)[i]);
  else if (f.group == "M" || (f.group == "R" && f.letter == "C"))
    f.type = i == 0 && f.letter == "N" ? 'r' : 'b';
  else if (f.group == "I")
    f.type = 'u';
  return f;
}

// The rule of a refused command line: a value too wide for the ID width has
// its own (its fix is --ids 16).
template <class Id>
const char* refusalRule(const CommandResult& r, const std::string& line) {
  switch (r.refusal) {
    case Refusal::DuplicateId: return "E104";
    case Refusal::NoRoom: return "E105";
    case Refusal::OutOfRange: {
      const RefusedField f = refusedField(line, r);
      const bool idWide = f.type == 'i' || f.type == 'p' || f.type == 'r' || f.type == 'n';
      const bool digits = !f.token.empty() && f.token.size() < 10 && f.token.find_first_not_of("0123456789") == std::string::npos;
      return idWide && digits && std::stoul(f.token) > IdTraits<Id>::kMax ? "E103" : "E102";
    }
    default: return "E101";
  }
}

// One SPEC §12 problem as a diagnostic at the line (and the column of the
// field) of the element at fault.
void pushProblem(const PlanDesc& desc, const std::vector<std::string>& lines, const std::string& file,
                 const Problem& p, Diagnostics& diags) {
  const ElementDesc* e = desc.find(p.id);
  const int lineNo = e ? e->line : 0;
  const int column = e && p.field && lineNo > 0 ? commandFieldColumn(lines[static_cast<size_t>(lineNo - 1)], p.field - 1u) : 0;
  std::ostringstream m;
  if (e) m << kindCommand(p.kind) << " " << p.id << ": ";
  const std::string field = p.field ? fieldName(p.kind, p.field - 1u) : "";
  const ElementDesc* target = desc.find(p.ref);
  switch (p.code) {
    case ProblemCode::NoDrive: m << "the plan has no drive"; break;
    case ProblemCode::MissingChild:
    case ProblemCode::MissingParent:
      if (p.ref == 0) m << field << " is 0 (none)";
      else m << field << " " << p.ref << " is not an element of the plan";
      break;
    case ProblemCode::WrongChildKind:
      m << "child " << p.ref << " is " << (target ? kindPhrase(target->kind) : std::string("?"))
        << "; a child must be an Action, an Action Pattern or a Competence";
      break;
    case ProblemCode::WrongParentKind:
      m << "parent " << p.ref << " is " << (target ? kindPhrase(target->kind) : std::string("?")) << ", not "
        << (p.kind == Kind::CompetenceElement ? "a Competence" : "an Action Pattern");
      break;
    case ProblemCode::EmptyCompetence: m << "the competence has no competence elements"; break;
    case ProblemCode::EmptyPattern: m << "the action pattern has no action pattern elements"; break;
    case ProblemCode::Cycle: m << "it can reach itself through its children (a cycle)"; break;
    case ProblemCode::BadImage: m << "not a valid plan image"; break;
    case ProblemCode::TooDeep:
      m << "its child nests " << p.ref << " patterns and competences on one path, more than this build's "
        << INSTINCT_MAX_DEPTH << " (INSTINCT_MAX_DEPTH)";
      break;
  }
  diags.push_back({file, lineNo, column, m.str(), false, problemRule(p.code)});
}

// Action Patterns, then Competences, in plan order, that reach themselves
// through the references that resolve to an element of the right kind.
std::vector<Problem> cyclesOf(const PlanDesc& desc) {
  std::map<uint32_t, Kind> kinds;
  for (const ElementDesc& e : desc.elements) kinds.emplace(e.id(), e.kind);
  auto is = [&](uint32_t id, Kind k) {
    auto it = kinds.find(id);
    return it != kinds.end() && it->second == k;
  };
  std::map<uint32_t, std::vector<uint32_t>> children;  // C or AP -> its C and AP children
  for (const ElementDesc& e : desc.elements) {
    if (e.kind != Kind::CompetenceElement && e.kind != Kind::ActionPatternElement) continue;
    const uint32_t parent = static_cast<uint32_t>(e[1]), child = static_cast<uint32_t>(e[2]);
    const Kind want = e.kind == Kind::CompetenceElement ? Kind::Competence : Kind::ActionPattern;
    if (is(parent, want) && (is(child, Kind::Competence) || is(child, Kind::ActionPattern)))
      children[parent].push_back(child);
  }
  std::vector<Problem> out;
  for (Kind k : {Kind::ActionPattern, Kind::Competence})
    for (const ElementDesc* e : desc.ofKind(k)) {
      std::set<uint32_t> seen;
      std::vector<uint32_t> todo = children[e->id()];
      bool cycle = false;
      while (!todo.empty() && !cycle) {
        const uint32_t id = todo.back();
        todo.pop_back();
        cycle = id == e->id();
        if (!seen.insert(id).second) continue;
        for (uint32_t c : children[id]) todo.push_back(c);
      }
      if (cycle) out.push_back(Problem{ProblemCode::Cycle, k, static_cast<uint16_t>(e->id()), 0, 0});
    }
  return out;
}

}  // namespace

int commandFieldColumn(const std::string& line, size_t field) {
  const auto w = commandWords(line);
  return w.size() > 2 + field ? w[2 + field].second : 0;
}

template <class Id>
std::string refusalMessage(const std::string& line, const CommandResult& r) {
  const auto w = commandWords(line);
  const RefusedField rf = refusedField(line, r);
  const std::string &group = rf.group, &letter = rf.letter, &field = rf.name, &token = rf.token;
  const char type = rf.type;
  const std::string cmd = group + " " + letter;
  Kind kind;
  const int bits = IdTraits<Id>::kBits;
  const std::string idWidth = std::string(bits == 8 ? "an " : "a ") + std::to_string(bits) + "-bit ID (0.." +
                              std::to_string(IdTraits<Id>::kMax) + ")";
  std::ostringstream m;
  switch (r.refusal) {
    case Refusal::None: return "";
    case Refusal::UnknownCommand: {
      m << "unknown command '" << (w.empty() ? "" : w[0].first) << (w.size() > 1 && w[0].first.size() == 1 ? " " + letter : "") << "'";
      const bool lower = (group.size() == 1 && group[0] >= 'a' && group[0] <= 'z') ||
                         (group.size() == 1 && letter.size() == 1 && letter[0] >= 'a' && letter[0] <= 'z');
      if (lower) m << " (command letters are upper case)";
      return m.str();
    }
    case Refusal::MissingField: m << cmd << ": missing field " << field; return m.str();
    case Refusal::ExtraField: m << cmd << ": too many fields (" << (r.field - 1) << " expected)"; return m.str();
    case Refusal::NotANumber: m << cmd << ": " << field << " '" << token << "' is not a decimal number"; return m.str();
    case Refusal::OutOfRange:
      m << cmd << ": " << field << " " << token;
      switch (type) {
        case 'i': m << " is not an element ID (1.." << +IdTraits<Id>::kMax << " with " << bits << "-bit IDs)"; break;
        case 'c': m << " is not a comparator code (0..255)"; break;
        case 'b': m << " must be 0 or 1"; break;
        case 'u': m << " does not fit 16 bits (0..65535)"; break;
        case 's': m << " does not fit a signed 16-bit number (-32768..32767)"; break;
        default: m << " does not fit " << idWidth; break;
      }
      return m.str();
    case Refusal::DuplicateId: m << cmd << ": id " << token << " is already used"; return m.str();
    case Refusal::NoRoom:
      if (group == "R") m << cmd << ": not enough memory for this reservation";
      else if (group == "A" && letter.size() == 1 && kindOfLetter(letter[0], kind))
        m << cmd << ": no room for another " << kindWords(kind);
      else m << cmd << ": no room for another element";
      return m.str();
    case Refusal::NotFound: m << cmd << ": no element with id " << token; return m.str();
    case Refusal::ReadOnly: m << cmd << ": the plan is a read-only image"; return m.str();
  }
  return "refused";
}

bool parseNamesLine(const std::string& line, int idBits, Names& names, int lineNo, std::string& error,
                    int* column) {
  auto w = words(line);
  if (!w.empty() && w[0].first == "PLAN") w.erase(w.begin());
  if (w.empty()) return true;
  const std::string& tag = w[0].first;
  std::map<uint32_t, std::string>* table = tag == "PELEM" ? &names.elements
                                           : tag == "RACTION" ? &names.actions
                                           : tag == "RSENSE" ? &names.senses
                                                               : nullptr;
  if (!table) return true;
  std::map<uint32_t, int>& lines = tag == "PELEM" ? names.elementLines : tag == "RACTION" ? names.actionLines : names.senseLines;
  const char* what = tag == "PELEM" ? "element" : tag == "RACTION" ? "action" : "sense";
  auto fail = [&](size_t word, const std::string& m) {
    error = tag + ": " + m;
    if (column) *column = w[std::min(word, w.size() - 1)].second;
    return false;
  };
  if (w.size() == 1) return fail(0, std::string("expected name=id after it (the name of an ") + what + " ID)");
  if (w.size() > 2) return fail(2, "expected one name=id, got more words ('" + w[2].first + "')");
  const std::string& nv = w[1].first;
  const size_t eq = nv.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == nv.size())
    return fail(1, "expected name=id, got '" + nv + "'");
  const std::string num = nv.substr(eq + 1);
  uint64_t v = 0;
  for (char c : num) {
    if (c < '0' || c > '9') return fail(1, "id '" + num + "' is not a decimal number");
    v = v * 10 + static_cast<uint64_t>(c - '0');
    if (v > 0xFFFFFFu) break;
  }
  const uint64_t max = idBits == 8 ? 0xFF : 0xFFFF;
  if (v > max)
    return fail(1, "id " + num + " does not fit " + (idBits == 8 ? "an " : "a ") + std::to_string(idBits) +
                       "-bit ID (0.." + std::to_string(max) + ")");
  (*table)[static_cast<uint32_t>(v)] = nv.substr(0, eq);
  lines[static_cast<uint32_t>(v)] = lineNo;
  if (column) *column = 0;
  return true;
}

bool loadNamesFile(const std::string& path, int idBits, Names& names, Diagnostics& diags) {
  std::string text;
  if (!readFile(path, text, diags)) return false;
  bool ok = true;
  int n = 0;
  for (const std::string& line : splitLines(text)) {
    ++n;
    std::string error;
    int column = 0;
    if (!parseNamesLine(line, idBits, names, n, error, &column)) {
      diags.push_back({path, n, column, error, false, "E106"});
      ok = false;
    }
  }
  return ok;
}

template <class Id>
struct HostPlanner<Id>::Store {
  std::vector<uint8_t> blocks[2];
  int current = 0;
  std::vector<uint8_t> idKind;
  std::vector<Id> idIndex;
  std::unique_ptr<Planner<Id>> planner;
  PlanDesc desc;
  Names names;
  std::vector<std::string> output;

  Store() : idKind(IdTraits<Id>::kMax + 1u, 0), idIndex(IdTraits<Id>::kMax + 1u, 0) {
    PlannerConfig<Id> cfg;
    cfg.reserve = [](void* ctx, size_t bytes) -> uint8_t* {
      Store* s = static_cast<Store*>(ctx);
      // Alternate two blocks: the old plan stays readable while R I clears it.
      s->current ^= 1;
      s->blocks[s->current].assign(bytes ? bytes : 1, 0);
      return s->blocks[s->current].data();
    };
    cfg.context = this;
    cfg.idKind = idKind.data();
    cfg.idIndex = idIndex.data();
    planner = std::make_unique<Planner<Id>>(cfg);
    desc.idBits = IdTraits<Id>::kBits;
  }
};

template <class Id>
HostPlanner<Id>::HostPlanner() : store_(std::make_unique<Store>()) {}
template <class Id>
HostPlanner<Id>::~HostPlanner() = default;
template <class Id>
Planner<Id>& HostPlanner<Id>::core() { return *store_->planner; }
template <class Id>
const Planner<Id>& HostPlanner<Id>::core() const { return *store_->planner; }
template <class Id>
const PlanDesc& HostPlanner<Id>::desc() const { return store_->desc; }
template <class Id>
const Names& HostPlanner<Id>::names() const { return store_->names; }
template <class Id>
const std::vector<std::string>& HostPlanner<Id>::output() const { return store_->output; }

template <class Id>
bool HostPlanner<Id>::loadFile(const std::string& path, bool lenient, Diagnostics& diags) {
  std::string text;
  std::vector<int> drawingLines;  // a .dia: where each imported line came from
  if (!readPlanFile(path, text, diags, lenient, &drawingLines)) return false;
  const size_t before = diags.size();
  const bool ok = loadText(text, path, lenient, diags);
  mapToDrawing(diags, before, path, drawingLines);
  return ok;
}

template <class Id>
bool HostPlanner<Id>::loadText(const std::string& text, const std::string& file, bool lenient, Diagnostics& diags) {
  auto fresh = std::make_unique<Store>();
  Store& s = *fresh;
  const size_t before = diags.size();
  Output out;
  out.context = &s;
  out.line = [](void* ctx, const char* t, uint8_t n) { static_cast<Store*>(ctx)->output.emplace_back(t, n); };
  const std::vector<std::string> lines = splitLines(text);
  std::map<uint32_t, int> lineOfId;
  int reservedAt = 0;  // line of the R I in force, 0 = none
  for (size_t i = 0; i < lines.size(); ++i) {
    const int lineNo = static_cast<int>(i + 1);
    const std::string& line = lines[i];
    ParsedCommand pc;
    CommandResult r = parseCommand<Id>(line.data(), line.size(), pc);
    if (r.ok() && pc.group == 0) {
      std::string error;
      int column = 0;
      if (!parseNamesLine(line, IdTraits<Id>::kBits, s.names, lineNo, error, &column))
        diags.push_back({file, lineNo, column, error + (lenient ? " (line skipped)" : ""), lenient, "E106"});
      continue;
    }
    if (r.ok()) r = executeCommand(*s.planner, pc, &out);
    if (!r.ok()) {
      std::string msg = refusalMessage<Id>(line, r);
      if (r.refusal == Refusal::DuplicateId) {
        auto it = lineOfId.find(pc.v[0]);
        const ElementDesc* other = s.desc.find(pc.v[0]);
        if (it != lineOfId.end() && other)
          msg += " (by the " + std::string(kindCommand(other->kind)) + " on line " + std::to_string(it->second) + ")";
      }
      if (r.refusal == Refusal::NoRoom && pc.group == 'A') {
        if (reservedAt == 0)
          msg += " (no R I before this line reserved room)";
        else
          msg += " (the R I on line " + std::to_string(reservedAt) + " reserved room for " +
                 std::to_string(+s.planner->capacity()[pc.kind]) + ")";
      }
      diags.push_back({file, lineNo, r.column, msg + (lenient ? " (line skipped)" : ""), lenient,
                       refusalRule<Id>(r, line)});
      continue;
    }
    if (pc.group == 'R') {
      s.desc.elements.clear();
      lineOfId.clear();
      reservedAt = pc.letter == 'I' ? lineNo : 0;
    } else if (pc.group == 'A') {
      ElementDesc e;
      e.kind = pc.kind;
      const char* spec = fieldSpec(e.kind);
      for (uint8_t f = 0; f < pc.n; ++f)
        e.fields.push_back(spec[f] == 's' ? static_cast<int16_t>(pc.v[f]) : static_cast<int32_t>(pc.v[f]));
      e.line = lineNo;
      lineOfId[e.id()] = lineNo;
      s.desc.elements.push_back(std::move(e));
    } else if (pc.group == 'I' && pc.letter == 'S') {
      s.desc.planId = pc.v[0];
    }
  }
  const bool refused = diags.size() > before && hasErrors(Diagnostics(diags.begin() + static_cast<long>(before), diags.end()));
  // SPEC §12 problems, each at the line of the element at fault.
  struct Ctx {
    Store* s;
    Diagnostics* diags;
    const std::string* file;
    const std::vector<std::string>* lines;
    bool cycles;
  } ctx{&s, &diags, &file, &lines, false};
  ProblemSink sink;
  sink.context = &ctx;
  sink.onProblem = [](void* c, const Problem& p) {
    Ctx& x = *static_cast<Ctx*>(c);
    if (p.code == ProblemCode::Cycle) x.cycles = true;
    pushProblem(x.s->desc, *x.lines, *x.file, p, *x.diags);
  };
  s.planner->setProblemSink(sink);
  const bool wellFormed = s.planner->check();
  s.planner->setProblemSink(ProblemSink());
  // The core looks for cycles only once every reference resolves; list the
  // cycles among the references that do resolve as well, so one load shows
  // every problem.
  if (!wellFormed && !ctx.cycles)
    for (const Problem& p : cyclesOf(s.desc)) pushProblem(s.desc, lines, file, p, diags);
  if (refused && !lenient) return false;
  if (!wellFormed) return false;
  s.desc.planId = s.planner->planId();
  store_ = std::move(fresh);
  applyContext();
  return true;
}

template <class Id>
void HostPlanner<Id>::applyContext() {
  Planner<Id>& p = *store_->planner;
  p.setEnv(env_);
  p.attachMonitor(monitor_);
  if (monitor_) p.setGlobalMonitorFlags(globalFlags_);
}
template <class Id>
void HostPlanner<Id>::setEnv(const Env& env) {
  env_ = env;
  applyContext();
}
template <class Id>
void HostPlanner<Id>::attachMonitor(const Monitor* monitor) {
  monitor_ = monitor;
  applyContext();
}
template <class Id>
void HostPlanner<Id>::setGlobalMonitorFlags(uint8_t flags) {
  globalFlags_ = flags;
  store_->planner->setGlobalMonitorFlags(flags);
}

template class HostPlanner<uint8_t>;
template class HostPlanner<uint16_t>;
template std::string refusalMessage<uint8_t>(const std::string&, const CommandResult&);
template std::string refusalMessage<uint16_t>(const std::string&, const CommandResult&);

}  // namespace instinct::host
