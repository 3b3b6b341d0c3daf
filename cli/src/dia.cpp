// Reading iVDL drawings (Dia files) into plan text: `instinct import`, and
// `.dia` files wherever a plan is read (readPlanFile).
#include "instinct/host/dia.h"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>
#include <vector>

namespace instinct::host {

namespace {

constexpr size_t kMaxInflated = 256u << 20;  // a drawing larger than this is refused

bool isGzip(const std::string& b) {
  return b.size() >= 2 && static_cast<unsigned char>(b[0]) == 0x1f && static_cast<unsigned char>(b[1]) == 0x8b;
}

// Inflates gzip data; false with a reason.
bool gunzip(const std::string& in, std::string& out, std::string& error) {
  z_stream zs{};
  if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) {
    error = "zlib could not start";
    return false;
  }
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  zs.avail_in = static_cast<uInt>(in.size());
  char buf[1 << 15];
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    rc = inflate(&zs, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) break;
    out.append(buf, sizeof buf - zs.avail_out);
    if (out.size() > kMaxInflated) {
      inflateEnd(&zs);
      error = "the drawing inflates to more than 256 MiB";
      return false;
    }
    if (rc == Z_OK && zs.avail_in == 0 && zs.avail_out != 0) {
      rc = Z_BUF_ERROR;  // input ended before the stream did
      break;
    }
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) {
    error = std::string("the gzip data is damaged (") + (zs.msg ? zs.msg : "truncated") + ")";
    return false;
  }
  return true;
}

// "dia:object" -> "object".
std::string localName(const pugi::xml_node& n) {
  std::string s = n.name();
  const size_t colon = s.find(':');
  return colon == std::string::npos ? s : s.substr(colon + 1);
}

// Dia writes strings as #text#.
std::string diaString(const pugi::xml_node& attribute) {
  for (pugi::xml_node c : attribute.children())
    if (localName(c) == "string") {
      std::string s = c.child_value();
      if (s.size() >= 2 && s.front() == '#' && s.back() == '#') s = s.substr(1, s.size() - 2);
      return s;
    }
  return "";
}

pugi::xml_node attributeNamed(const pugi::xml_node& n, const char* name) {
  for (pugi::xml_node c : n.children())
    if (localName(c) == "attribute" && std::string(c.attribute("name").value()) == name) return c;
  return {};
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> linesOf(const std::string& s) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  return out;
}

struct UmlAttribute {
  std::string name, value, comment;
};

struct DiaObject {
  std::string id, type;
  int line = 0;
  // UML - Class
  std::string name, stereotype, comment;
  std::vector<UmlAttribute> attributes;
  // UML - Association: the objects at its first and second handles ("" when loose)
  std::string from, to;

  const UmlAttribute* attribute(const std::string& n) const {
    for (const UmlAttribute& a : attributes)
      if (a.name == n) return &a;
    return nullptr;
  }
};

bool kindOfStereotype(const std::string& s, Kind& k) {
  static const std::map<std::string, Kind> kinds = {
      {"Drive", Kind::Drive},
      {"Competence", Kind::Competence},
      {"CompetenceElement", Kind::CompetenceElement},
      {"ActionPattern", Kind::ActionPattern},
      {"ActionPatternElement", Kind::ActionPatternElement},
      {"Action", Kind::Action}};
  auto it = kinds.find(s);
  if (it == kinds.end()) return false;
  k = it->second;
  return true;
}

// The drawn attributes of each kind, in the order of its `A` command after
// the id (and parent/child, which come from associations), with the 2016
// defaults. "Sense"/"Action" are names, "Comparator" a comparator word.
struct FieldSpec {
  const char* attribute;
  int32_t fallback;
};
const std::vector<FieldSpec>& fieldSpecs(Kind k) {
  static const std::vector<FieldSpec> drive = {
      {"Priority", 1},   {"Interval", 0},        {"Sense", 0},         {"Comparator", CMP_GT},
      {"SenseValue", 1}, {"SenseHysteresis", 1}, {"SenseFlexLatchHysteresis", 0},
      {"RampIncrement", 0}, {"UrgencyMultiplier", 0}, {"RampInterval", 0}};
  static const std::vector<FieldSpec> competence = {{"UseORWithinCEGroup", 0}};
  static const std::vector<FieldSpec> ce = {{"Priority", 1},   {"RetryLimit", 0},      {"Sense", 0},
                                            {"Comparator", CMP_GT}, {"SenseValue", 1}, {"SenseHysteresis", 1},
                                            {"SenseFlexLatchHysteresis", 0}};
  static const std::vector<FieldSpec> ape = {{"Order", 1}};
  static const std::vector<FieldSpec> action = {{"Action", 0}, {"ActionValue", 1}};
  static const std::vector<FieldSpec> none;
  switch (k) {
    case Kind::Drive: return drive;
    case Kind::Competence: return competence;
    case Kind::CompetenceElement: return ce;
    case Kind::ActionPatternElement: return ape;
    case Kind::Action: return action;
    case Kind::ActionPattern: return none;
  }
  return none;
}

const char* const kComparators[] = {"EQ", "NE", "GT", "LT", "TR", "FL"};

bool parseInt(const std::string& s, long long& v) {
  const std::string t = trim(s);
  if (t.empty() || t.size() > 12) return false;
  size_t i = (t[0] == '-' || t[0] == '+') ? 1 : 0;
  if (i == t.size()) return false;
  for (size_t j = i; j < t.size(); ++j)
    if (t[j] < '0' || t[j] > '9') return false;
  v = std::strtoll(t.c_str(), nullptr, 10);
  return true;
}

struct Element {
  const DiaObject* obj = nullptr;
  Kind kind = Kind::Action;
  uint32_t id = 0;
  std::vector<const DiaObject*> parents, children;
};

class Importer {
 public:
  Importer(const std::string& file, bool lenient, Diagnostics& diags)
      : file_(file), lenient_(lenient), diags_(diags) {}

  bool run(const std::string& bytes, std::string& text) {
    std::string xml;
    if (isGzip(bytes)) {
      std::string error;
      if (!gunzip(bytes, xml, error)) return fail(0, error);
    } else {
      xml = bytes;
    }
    pugi::xml_document doc;
    const pugi::xml_parse_result pr = doc.load_buffer(xml.data(), xml.size());
    if (!pr) return fail(lineAt(xml, static_cast<size_t>(pr.offset)), std::string("not XML: ") + pr.description());
    pugi::xml_node diagram = doc.document_element();
    if (localName(diagram) != "diagram") return fail(1, "not a Dia drawing (no dia:diagram element)");
    readObjects(xml, diagram);
    classify();
    numberElements();
    linkElements();
    std::string out = write();
    if (errors_) return false;
    text = std::move(out);
    return true;
  }

  // For each line of the imported text, the drawing's line of the object it
  // came from (0 for lines of no object).
  std::vector<int> sourceLines(const std::string& text) const {
    std::map<uint32_t, int> byId;
    std::map<std::string, int> byName[3];  // PELEM, RSENSE, RACTION
    for (const Element& e : elements_) {
      byId[e.id] = e.obj->line;
      byName[0].emplace(e.obj->name, e.obj->line);
    }
    for (const DiaObject* o : senses_) byName[1][o->name] = o->line;
    for (const DiaObject* o : actions_) byName[2][o->name] = o->line;
    std::vector<int> out;
    for (const std::string& line : linesOf(text)) {
      std::istringstream w(line);
      std::string a, b, c, d;
      w >> a >> b >> c >> d;
      int at = 0;
      long long id = 0;
      if (a == "PLAN" && b == "A" && parseInt(d, id)) {
        auto it = byId.find(static_cast<uint32_t>(id));
        if (it != byId.end()) at = it->second;
      }
      const int table = a == "PELEM" ? 0 : a == "RSENSE" ? 1 : a == "RACTION" ? 2 : -1;
      if (table >= 0) {
        const std::string name = b.substr(0, b.rfind('='));
        auto it = byName[table].find(name);
        if (it != byName[table].end()) at = it->second;
      }
      out.push_back(at);
    }
    return out;
  }

 private:
  std::string file_;
  bool lenient_;
  Diagnostics& diags_;
  int errors_ = 0;
  std::vector<DiaObject> objects_;
  std::map<std::string, size_t> byDiaId_;
  std::vector<Element> elements_;                // object order
  std::map<std::string, size_t> elementOf_;      // Dia id -> index in elements_
  std::vector<const DiaObject*> senses_, actions_;  // RobotSense / RobotAction, object order
  std::map<std::string, uint32_t> senseIds_, actionIds_;  // by name (the last drawn of a duplicate)
  std::map<const DiaObject*, uint32_t> ownId_;            // each RobotSense / RobotAction's own ID

  // Lines counted from the last offset asked for (objects come in document
  // order), so that a large drawing is read once.
  size_t lineOffset_ = 0;
  int lineCount_ = 1;
  int lineAt(const std::string& xml, size_t offset) {
    offset = std::min(offset, xml.size());
    if (offset < lineOffset_) lineOffset_ = 0, lineCount_ = 1;
    lineCount_ += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(lineOffset_),
                                              xml.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
    lineOffset_ = offset;
    return lineCount_;
  }

  bool fail(int line, const std::string& message) {
    diags_.push_back({file_, line, 0, message, false, "E150"});
    ++errors_;
    return false;
  }

  static std::string label(const DiaObject& o) {
    std::string s = "Dia object " + o.id + " (";
    s += o.stereotype.empty() ? o.type : o.stereotype;
    if (!o.name.empty()) s += " " + o.name;
    return s + ")";
  }

  // An object the 2016 export would have written wrongly: an error, or with
  // --lenient a warning saying what is written instead.
  void wrong(const DiaObject& o, const std::string& what, const std::string& lenientWrites, const char* rule) {
    if (lenient_) {
      diags_.push_back({file_, o.line, 0, label(o) + ": " + what + "; " + lenientWrites + ", as the 2016 export did",
                        true, rule});
    } else {
      diags_.push_back({file_, o.line, 0, label(o) + ": " + what, false, rule});
      ++errors_;
    }
  }
  void warn(const DiaObject& o, const std::string& what) {
    diags_.push_back({file_, o.line, 0, label(o) + ": " + what, true, "W260"});
  }

  void readObjects(const std::string& xml, const pugi::xml_node& diagram) {
    // Document order: layers in turn, groups' members where they stand.
    std::function<void(const pugi::xml_node&)> walk = [&, this](const pugi::xml_node& n) {
      for (pugi::xml_node c : n.children()) {
        const std::string ln = localName(c);
        if (ln == "object") {
          DiaObject o;
          o.id = c.attribute("id").value();
          o.type = c.attribute("type").value();
          o.line = lineAt(xml, static_cast<size_t>(std::max<ptrdiff_t>(0, c.offset_debug())));
          if (o.type == "UML - Class") readClass(c, o);
          if (o.type == "UML - Association") readAssociation(c, o);
          byDiaId_[o.id] = objects_.size();
          objects_.push_back(std::move(o));
        } else if (ln == "layer" || ln == "group") {
          walk(c);
        }
      }
    };
    walk(diagram);
  }

  static void readClass(const pugi::xml_node& n, DiaObject& o) {
    o.name = trim(diaString(attributeNamed(n, "name")));
    o.stereotype = trim(diaString(attributeNamed(n, "stereotype")));
    o.comment = diaString(attributeNamed(n, "comment"));
    for (pugi::xml_node c : attributeNamed(n, "attributes").children()) {
      if (localName(c) != "composite") continue;
      UmlAttribute a;
      a.name = trim(diaString(attributeNamed(c, "name")));
      a.value = trim(diaString(attributeNamed(c, "value")));
      a.comment = diaString(attributeNamed(c, "comment"));
      o.attributes.push_back(a);
    }
  }

  static void readAssociation(const pugi::xml_node& n, DiaObject& o) {
    for (pugi::xml_node c : n.children()) {
      if (localName(c) != "connections") continue;
      for (pugi::xml_node k : c.children()) {
        if (localName(k) != "connection") continue;
        const std::string handle = k.attribute("handle").value();
        if (handle == "0") o.from = k.attribute("to").value();
        if (handle == "1") o.to = k.attribute("to").value();
      }
    }
  }

  // Elements, senses and actions; duplicate names.
  void classify() {
    std::map<std::string, const DiaObject*> elementNames, senseNames, actionNames;
    for (const DiaObject& o : objects_) {
      if (o.type != "UML - Class") continue;
      Kind k;
      if ((kindOfStereotype(o.stereotype, k) || o.stereotype == "RobotSense" || o.stereotype == "RobotAction") &&
          o.name.find_first_of(" \t\r\n=/") != std::string::npos)
        wrong(o, "the name '" + o.name + "' has a space, '=' or '/', which a names line cannot carry",
              "it is written as it is", "E154");
      if (kindOfStereotype(o.stereotype, k)) {
        if (!o.name.empty()) {
          auto [it, fresh] = elementNames.emplace(o.name, &o);
          if (!fresh)
            wrong(o, "the element name '" + o.name + "' is also " + it->second->id + "'s",
                  "both are written", "E153");
        }
        Element e;
        e.obj = &o;
        e.kind = k;
        elementOf_[o.id] = elements_.size();
        elements_.push_back(e);
      } else if (o.stereotype == "RobotSense" || o.stereotype == "RobotAction") {
        const bool sense = o.stereotype == "RobotSense";
        const char* idName = sense ? "SenseID" : "ActionID";
        if (o.name.empty()) {
          wrong(o, std::string("the ") + o.stereotype + " has no name", "it names nothing", "E154");
          continue;
        }
        const UmlAttribute* a = o.attribute(idName);
        long long v = 0;
        if (!a || !parseInt(a->value, v) || v < 0 || v > 0xFFFF) {
          wrong(o, std::string("its ") + idName + " is " + (a ? "'" + a->value + "', not a number 0..65535" : "missing"),
                std::string(idName) + " 0 is written", "E152");
          v = 0;
        }
        auto& names = sense ? senseNames : actionNames;
        auto& ids = sense ? senseIds_ : actionIds_;
        auto [it, fresh] = names.emplace(o.name, &o);
        if (!fresh)
          wrong(o, std::string("the ") + (sense ? "sense" : "action") + " name '" + o.name + "' is also " +
                       it->second->id + "'s",
                "the last one drawn names it", "E153");
        ids[o.name] = static_cast<uint32_t>(v);
        ownId_[&o] = static_cast<uint32_t>(v);
        (sense ? senses_ : actions_).push_back(&o);
      } else if (!o.stereotype.empty()) {
        warn(o, "the stereotype '" + o.stereotype + "' is no iVDL kind: the class is not part of the plan");
      }
    }
  }

  // IDs from `ID` attributes, the others from 1 in object order.
  void numberElements() {
    std::set<uint32_t> taken;
    std::map<uint32_t, const DiaObject*> owner;
    for (Element& e : elements_) {
      const UmlAttribute* a = e.obj->attribute("ID");
      if (!a) continue;
      long long v = 0;
      if (!parseInt(a->value, v) || v < 1 || v > 0xFFFF) {
        wrong(*e.obj, "its ID '" + a->value + "' is not a number 1..65535", "it is numbered in object order",
              "E152");
        continue;
      }
      auto [it, fresh] = owner.emplace(static_cast<uint32_t>(v), e.obj);
      if (!fresh) {
        wrong(*e.obj, "its ID " + a->value + " is also " + it->second->id + "'s", "it is numbered in object order",
              "E153");
        continue;
      }
      e.id = static_cast<uint32_t>(v);
      taken.insert(e.id);
    }
    uint32_t next = 1;
    for (Element& e : elements_) {
      if (e.id) continue;
      while (taken.count(next)) ++next;
      e.id = next++;
    }
  }

  void linkElements() {
    for (const DiaObject& o : objects_) {
      if (o.type != "UML - Association") continue;
      if (o.from.empty() || o.to.empty()) {
        warn(o, "the association is not connected at both ends: ignored");
        continue;
      }
      auto p = elementOf_.find(o.from);
      auto c = elementOf_.find(o.to);
      if (p == elementOf_.end() || c == elementOf_.end()) {
        const std::string& other = p == elementOf_.end() ? o.from : o.to;
        auto it = byDiaId_.find(other);
        warn(o, "the association joins " + (it == byDiaId_.end() ? other : label(objects_[it->second])) +
                    ", which is no plan element: ignored");
        continue;
      }
      elements_[p->second].children.push_back(elements_[c->second].obj);
      elements_[c->second].parents.push_back(elements_[p->second].obj);
    }
  }

  uint32_t idOf(const DiaObject* o) const { return elements_[elementOf_.at(o->id)].id; }

  std::string nameList(const std::vector<const DiaObject*>& v) const {
    std::string s;
    for (const DiaObject* o : v) s += (s.empty() ? "" : ", ") + (o->name.empty() ? o->id : o->name);
    return s;
  }

  // The one parent or child: its ID, or 0 (with an error or warning) when
  // there is not exactly one.
  uint32_t exactlyOne(const Element& e, const std::vector<const DiaObject*>& v, const char* what) {
    if (v.size() == 1) return idOf(v[0]);
    wrong(*e.obj,
          std::string("it has ") + (v.empty() ? "no " + std::string(what)
                                              : std::to_string(v.size()) + " " +
                                                    (std::string(what) == "child" ? "children" : std::string(what) + "s") +
                                                    " (" + nameList(v) + ")") +
              ", and needs exactly one",
          std::string(what) + " 0 is written", "E151");
    return 0;
  }

  int32_t field(const Element& e, const FieldSpec& f) {
    const UmlAttribute* a = e.obj->attribute(f.attribute);
    if (!a) return f.fallback;
    const std::string attr = f.attribute;
    long long v = 0;
    if (attr == "Sense" || attr == "Action") {
      const bool sense = attr == "Sense";
      const auto& ids = sense ? senseIds_ : actionIds_;
      auto it = ids.find(a->value);
      if (it != ids.end()) return static_cast<int32_t>(it->second);
      if (sense && a->value.empty()) {
        // TR and FL read no sense: a blank Sense is no mistake there.
        const UmlAttribute* c = e.obj->attribute("Comparator");
        if (c && (c->value == "TR" || c->value == "FL" || c->value == "4" || c->value == "5")) return 0;
      }
      // A number is taken as the ID itself (what `instinct export` draws for
      // an ID with no name).
      if (parseInt(a->value, v) && v >= 0 && v <= 0xFFFF) return static_cast<int32_t>(v);
      wrong(*e.obj,
            std::string("its ") + f.attribute + " '" + a->value + "' is named by no " +
                (sense ? "RobotSense" : "RobotAction"),
            std::string(sense ? "senseID" : "actionID") + " 0 is written", "E152");
      return 0;
    }
    if (attr == "Comparator") {
      for (int i = 0; i < 6; ++i)
        if (a->value == kComparators[i]) return i;
      if (parseInt(a->value, v) && v >= 0 && v <= 255) return static_cast<int32_t>(v);
      wrong(*e.obj, "its Comparator '" + a->value + "' is none of EQ NE GT LT TR FL", "comparator 0 is written",
            "E152");
      return 0;
    }
    if (!parseInt(a->value, v) || v < -2147483647LL || v > 2147483647LL) {
      wrong(*e.obj, std::string("its ") + f.attribute + " '" + a->value + "' is not a number", "0 is written",
            "E152");
      return 0;
    }
    return static_cast<int32_t>(v);
  }

  static void comment(std::ostringstream& out, const std::string& text, const std::string& indent) {
    for (const std::string& l : linesOf(text))
      if (!trim(l).empty()) out << "//" << indent << l << "\n";
  }

  std::string write() {
    size_t n[kKinds] = {};
    for (const Element& e : elements_) ++n[kindIndex(e.kind)];
    const auto count = [&](Kind k) { return n[kindIndex(k)]; };
    std::ostringstream out;
    out << "// Instinct plan imported by `instinct import` from the iVDL drawing " << file_ << "\n";
    out << "PLAN R C\n";
    out << "// AP=" << count(Kind::ActionPattern) << " APE=" << count(Kind::ActionPatternElement)
        << " C=" << count(Kind::Competence) << " CE=" << count(Kind::CompetenceElement)
        << " D=" << count(Kind::Drive) << " A=" << count(Kind::Action) << "\n";
    out << "PLAN R I " << count(Kind::ActionPattern) << ' ' << count(Kind::ActionPatternElement) << ' '
        << count(Kind::Competence) << ' ' << count(Kind::CompetenceElement) << ' ' << count(Kind::Drive) << ' '
        << count(Kind::Action) << "\n";
    for (Element& e : elements_) {
      const DiaObject& o = *e.obj;
      out << "\n";
      comment(out, o.comment, " ");
      out << "// " << kindName(e.kind) << ' ' << (o.name.empty() ? "(no name)" : o.name) << ", Dia object " << o.id
          << "\n";
      if (!e.parents.empty()) out << "//   parents: " << nameList(e.parents) << "\n";
      if (!e.children.empty()) out << "//   children: " << nameList(e.children) << "\n";
      for (const UmlAttribute& a : o.attributes) {
        out << "//   " << a.name << '=' << a.value << "\n";
        comment(out, a.comment, "     ");
      }
      std::vector<int32_t> v{static_cast<int32_t>(e.id)};
      switch (e.kind) {
        case Kind::Drive: v.push_back(static_cast<int32_t>(exactlyOne(e, e.children, "child"))); break;
        case Kind::CompetenceElement:
        case Kind::ActionPatternElement:
          v.push_back(static_cast<int32_t>(exactlyOne(e, e.parents, "parent")));
          v.push_back(static_cast<int32_t>(exactlyOne(e, e.children, "child")));
          break;
        default: break;
      }
      for (const FieldSpec& f : fieldSpecs(e.kind)) v.push_back(field(e, f));
      out << "PLAN " << kindCommand(e.kind);
      for (int32_t x : v) out << ' ' << x;
      out << "\n";
    }
    out << "\n// Names: plan elements, senses, actions\n";
    for (const Element& e : elements_)
      if (!e.obj->name.empty()) out << "PELEM " << e.obj->name << '=' << e.id << "\n";
    for (const DiaObject* s : senses_) out << "RSENSE " << s->name << '=' << ownId_.at(s) << "\n";
    for (const DiaObject* a : actions_) out << "RACTION " << a->name << '=' << ownId_.at(a) << "\n";
    return out.str();
  }
};

}  // namespace

const char* importRuleName(const std::string& code) {
  static const std::map<std::string, const char*> names = {
      {"E150", "dia-unreadable"}, {"E151", "dia-link-count"}, {"E152", "dia-bad-value"},
      {"E153", "dia-duplicate"},  {"E154", "dia-bad-name"},   {"W260", "dia-ignored"}};
  auto it = names.find(code);
  return it == names.end() ? "?" : it->second;
}

bool looksLikeDia(const std::string& bytes) {
  if (isGzip(bytes)) return true;
  const size_t b = bytes.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  return b != std::string::npos && bytes[b] == '<';
}

bool importDia(const std::string& bytes, const std::string& file, bool lenient, std::string& text,
               Diagnostics& diags, std::vector<int>* sourceLines) {
  text.clear();
  Importer im(file, lenient, diags);
  if (!im.run(bytes, text)) return false;
  if (sourceLines) *sourceLines = im.sourceLines(text);
  return true;
}

bool readPlanFile(const std::string& path, std::string& text, Diagnostics& diags, bool lenient,
                  std::vector<int>* sourceLines) {
  std::string bytes;
  if (sourceLines) sourceLines->clear();
  if (!readFile(path, bytes, diags)) return false;
  if (!looksLikeDia(bytes)) {
    text = std::move(bytes);
    return true;
  }
  return importDia(bytes, path, lenient, text, diags, sourceLines);
}

void mapToDrawing(Diagnostics& diags, size_t from, const std::string& path, const std::vector<int>& sourceLines) {
  if (sourceLines.empty()) return;
  for (size_t i = from; i < diags.size(); ++i) {
    Diagnostic& d = diags[i];
    if (d.file != path || d.line <= 0) continue;
    const size_t at = static_cast<size_t>(d.line - 1);
    d.line = at < sourceLines.size() ? sourceLines[at] : 0;
    d.column = 0;
  }
}

}  // namespace instinct::host
