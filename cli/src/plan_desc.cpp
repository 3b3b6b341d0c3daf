#include "instinct/host/plan_desc.h"

#include "instinct/host/diagnostic.h"

#include <fstream>
#include <sstream>

namespace instinct::host {

const ElementDesc* PlanDesc::find(uint32_t id) const {
  for (const ElementDesc& e : elements)
    if (e.id() == id) return &e;
  return nullptr;
}

size_t PlanDesc::count(Kind k) const {
  size_t n = 0;
  for (const ElementDesc& e : elements) n += e.kind == k;
  return n;
}

std::vector<const ElementDesc*> PlanDesc::ofKind(Kind k) const {
  std::vector<const ElementDesc*> out;
  for (const ElementDesc& e : elements)
    if (e.kind == k) out.push_back(&e);
  return out;
}

namespace {
std::string named(const std::map<uint32_t, std::string>& m, uint32_t id) {
  auto it = m.find(id);
  return it == m.end() ? std::to_string(id) : it->second + "(" + std::to_string(id) + ")";
}
}  // namespace

std::string Names::element(uint32_t id) const { return named(elements, id); }
std::string Names::action(uint32_t id) const { return named(actions, id); }
std::string Names::sense(uint32_t id) const { return named(senses, id); }

const char* kindName(Kind k) {
  switch (k) {
    case Kind::Action: return "Action";
    case Kind::ActionPattern: return "ActionPattern";
    case Kind::Competence: return "Competence";
    case Kind::CompetenceElement: return "CompetenceElement";
    case Kind::ActionPatternElement: return "ActionPatternElement";
    case Kind::Drive: return "Drive";
  }
  return "?";
}

const char* kindCommand(Kind k) {
  switch (k) {
    case Kind::Action: return "A A";
    case Kind::ActionPattern: return "A P";
    case Kind::Competence: return "A C";
    case Kind::CompetenceElement: return "A E";
    case Kind::ActionPatternElement: return "A L";
    case Kind::Drive: return "A D";
  }
  return "?";
}

namespace {
const std::vector<const char*>& fieldsOf(Kind k) {
  static const std::vector<const char*> d = {"id", "child", "priority", "interval", "senseID", "comparator",
                                             "senseValue", "hysteresis", "flexHysteresis", "rampIncrement",
                                             "urgencyMultiplier", "rampInterval"};
  static const std::vector<const char*> c = {"id", "useOR"};
  static const std::vector<const char*> e = {"id", "parent", "child", "priority", "retryLimit", "senseID",
                                             "comparator", "senseValue", "hysteresis", "flexHysteresis"};
  static const std::vector<const char*> p = {"id"};
  static const std::vector<const char*> l = {"id", "parent", "child", "order"};
  static const std::vector<const char*> a = {"id", "actionID", "actionValue"};
  switch (k) {
    case Kind::Action: return a;
    case Kind::ActionPattern: return p;
    case Kind::Competence: return c;
    case Kind::CompetenceElement: return e;
    case Kind::ActionPatternElement: return l;
    case Kind::Drive: return d;
  }
  return d;
}
}  // namespace

const char* fieldName(Kind k, size_t i) {
  const auto& f = fieldsOf(k);
  return i < f.size() ? f[i] : "?";
}
size_t fieldCount(Kind k) { return fieldsOf(k).size(); }

std::string Diagnostic::str() const {
  std::ostringstream s;
  s << file;
  if (line) s << ':' << line;
  if (line && column) s << ':' << column;
  s << ": " << (warning ? "warning: " : "") << message;
  return s.str();
}

bool hasErrors(const Diagnostics& d) {
  for (const Diagnostic& x : d)
    if (!x.warning) return true;
  return false;
}

bool readFile(const std::string& path, std::string& text, Diagnostics& diags) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diags.push_back({path, 0, 0, "cannot read the file", false, "E100"});
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

}  // namespace instinct::host
