#include "instinct/host/check.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"

namespace instinct::host {

namespace {

const std::vector<CheckRule> kRules = {
    {"E100", "unreadable-file", Severity::Error, "The plan or names file cannot be read."},
    {"E101", "bad-command", Severity::Error,
     "A line is not a valid command of SPEC §11: unknown letters, a missing or extra field, a field that is not a "
     "number, or an element that does not exist."},
    {"E102", "value-out-of-range", Severity::Error, "A field holds a value outside its range (SPEC §1)."},
    {"E103", "id-width", Severity::Error, "A value does not fit the chosen ID width; 16-bit IDs would hold it."},
    {"E104", "duplicate-id", Severity::Error, "Two elements have the same ID (SPEC §12)."},
    {"E105", "no-room", Severity::Error, "An element is added beyond the room that R I reserved (SPEC §11)."},
    {"E106", "bad-names-line", Severity::Error, "A PELEM, RACTION or RSENSE line is malformed (SPEC §11)."},
    {"E111", "no-drive", Severity::Error, "The plan has no drive (SPEC §12)."},
    {"E112", "missing-child", Severity::Error, "A child field names no element of the plan (SPEC §12)."},
    {"E113", "wrong-child-kind", Severity::Error,
     "A child is not an Action, an Action Pattern or a Competence (SPEC §12)."},
    {"E114", "missing-parent", Severity::Error, "A parent field names no element of the plan (SPEC §12)."},
    {"E115", "wrong-parent-kind", Severity::Error,
     "A CE's parent is not a Competence, or an APE's not an Action Pattern (SPEC §12)."},
    {"E116", "empty-competence", Severity::Error, "A Competence has no CE (SPEC §12)."},
    {"E117", "empty-pattern", Severity::Error, "An Action Pattern has no APE (SPEC §12)."},
    {"E118", "cycle", Severity::Error, "An element can reach itself through its children (SPEC §12)."},
    {"E119", "too-deep", Severity::Error, "More nested patterns and competences on one path than the build allows."},
    {"W201", "drive-priority-zero", Severity::Warning,
     "A drive of priority 0 never runs (quirk, SPEC §4) unless ramping raises it."},
    {"W202", "ce-priority-zero", Severity::Warning, "A CE of priority 0 is never taken (quirk, SPEC §7)."},
    {"W203", "ce-max-priority", Severity::Warning,
     "A CE of the largest priority is only reached on entry: no search after a CE ran finds it (quirk, SPEC §7)."},
    {"W204", "ape-max-order", Severity::Warning, "An APE of the largest order never runs (quirk, SPEC §8)."},
    {"W210", "unreachable", Severity::Warning,
     "No drive reaches the element, or it is reached only through elements that never run."},
    {"W211", "never-releases", Severity::Warning,
     "A releaser never releases (comparator FL, or a code beyond 5): its element never runs (SPEC §3)."},
    {"W220", "name-without-element", Severity::Warning, "A PELEM line names an ID that is no element of the plan."},
    {"W221", "unnamed-element", Severity::Warning, "The names give no PELEM name to an element of the plan."},
    {"W222", "duplicate-name", Severity::Warning, "One name is given to two IDs, or one ID two names."},
    {"W230", "hysteresis-without-effect", Severity::Warning,
     "Hysteresis on an EQ, NE, TR or FL releaser has no effect (SPEC §3)."},
    {"W231", "flex-without-hysteresis", Severity::Warning,
     "flexLatchHysteresis without hysteresis: a band only while the drive is interrupted, none while it runs."},
    {"W232", "ramp-without-interval", Severity::Warning,
     "A ramp increment or urgency multiplier has no effect with rampInterval 0 (SPEC §9)."},
    {"W233", "ramp-interval-without-ramp", Severity::Warning,
     "A rampInterval with neither a ramp increment nor an urgency multiplier only resets the priority (SPEC §9)."},
    {"W240", "drive-tie", Severity::Warning, "Drives of equal priority: plan order decides which runs (SPEC §4)."},
    {"W241", "ce-tie", Severity::Warning,
     "CEs of equal priority in one competence: plan order decides which runs first (SPEC §7)."},
    {"W242", "ape-tie", Severity::Warning,
     "APEs of equal order in one action pattern: plan order decides which runs first (SPEC §8)."},
    {"W250", "contradictory-guard", Severity::Warning,
     "A CE whose releaser cannot hold while the releasers above it hold, on every path: it never runs."},
    {"W251", "shadowed-sibling", Severity::Warning,
     "An OR-group CE whose releaser implies an earlier sibling's: it runs only after that sibling has failed."},
    {"W259", "guard-analysis-incomplete", Severity::Warning,
     "The plan has too many paths for the guard analysis; W250 and W251 were not checked."},
    // Part 4, `--explore` (host/explore.h).
    {"E301", "planner-error", Severity::Error,
     "A reachable plan cycle returns ERROR although no action returned ERROR: the planner's own logic fails "
     "(exhaustive exploration; the counterexample is a scenario)."},
    {"E302", "bound-exceeded", Severity::Error,
     "A reachable plan cycle reads more senses, calls more actions or nests deeper than the part 3 bounds."},
    {"E303", "property-refuted", Severity::Error,
     "A --property does not hold: the exploration found a counterexample (a scenario), or no witness at all."},
    {"E304", "bad-property", Severity::Error, "A --property is not in one of the forms the check knows."},
    {"W301", "proved-dead", Severity::Warning,
     "No reachable state runs the element: the complete exploration never executes it."},
    {"W302", "exploration-incomplete", Severity::Warning,
     "The exploration reached --max-states before it saw every reachable state: what it did not decide is open."},
};

// ---------------------------------------------------------------------------
// Sets of sense values: sorted, disjoint, closed intervals of int16 values.

constexpr int32_t kLo = -32768, kHi = 32767;
using Interval = std::pair<int32_t, int32_t>;
using ValueSet = std::vector<Interval>;

ValueSet everyValue() { return {{kLo, kHi}}; }
ValueSet range(int32_t lo, int32_t hi) {
  lo = std::max(lo, kLo);
  hi = std::min(hi, kHi);
  return lo <= hi ? ValueSet{{lo, hi}} : ValueSet{};
}
ValueSet intersect(const ValueSet& a, const ValueSet& b) {
  ValueSet out;
  for (const Interval& x : a)
    for (const Interval& y : b) {
      const int32_t lo = std::max(x.first, y.first), hi = std::min(x.second, y.second);
      if (lo <= hi) out.push_back({lo, hi});
    }
  return out;  // sorted: both inputs are
}
bool subsetOf(const ValueSet& a, const ValueSet& b) { return intersect(a, b) == a; }

std::string describe(const ValueSet& s) {
  if (s.empty()) return "no value";
  std::ostringstream o;
  for (size_t i = 0; i < s.size(); ++i) {
    const Interval& x = s[i];
    if (i) o << " or ";
    if (x.first == x.second) o << "= " << x.first;
    else if (x.first == kLo && x.second == kHi) o << "any value";
    else if (x.first == kLo) o << "< " << x.second + 1;
    else if (x.second == kHi) o << "> " << x.first - 1;
    else o << x.first << ".." << x.second;
  }
  return o.str();
}

// A releaser (SPEC §3) as the plan gives it.
struct Releaser {
  uint32_t sense = 0;
  int comparator = 0;
  int32_t value = 0, hysteresis = 0, flex = 0;
  bool readsSense() const { return comparator != CMP_TR && comparator != CMP_FL; }
  bool neverReleases() const { return possible().empty(); }  // FL, a bad code, or a threshold past the range
  // The values for which it may release (band0 = widest band) or surely
  // releases (band0 = narrowest), whatever its latch and its drive's status.
  ValueSet values(int32_t band) const {
    switch (comparator) {
      case CMP_EQ: return range(value, value);
      case CMP_NE: {
        ValueSet s;
        if (value > kLo) s.push_back({kLo, value - 1});
        if (value < kHi) s.push_back({value + 1, kHi});
        return s;
      }
      case CMP_GT: return range(value - band + 1, kHi);
      case CMP_LT: return range(kLo, value + band - 1);
      case CMP_TR: return everyValue();
      default: return {};
    }
  }
  ValueSet possible() const { return values(std::max({0, hysteresis, flex})); }
  ValueSet certain() const { return values(std::min({0, hysteresis, flex})); }
  std::string text(const Names& names) const {
    static const char* kCmp[] = {"==", "!=", ">", "<"};
    if (comparator == CMP_TR) return "TR";
    if (comparator == CMP_FL) return "FL";
    std::ostringstream o;
    o << "sense " << names.sense(sense) << " ";
    if (comparator <= CMP_LT) o << kCmp[comparator] << " " << value;
    else o << "comparator " << comparator;
    if ((comparator == CMP_GT || comparator == CMP_LT) && (hysteresis || flex))
      o << " (hysteresis " << hysteresis << ", flexible " << flex << ")";
    return o.str();
  }
};

// Where a drive's or a CE's releaser starts among its fields: senseID, then
// comparator, senseValue, hysteresis, flexHysteresis.
int releaserField(Kind k) {
  return k == Kind::Drive ? static_cast<int>(drive_field::senseID) : static_cast<int>(ce_field::senseID);
}

Releaser releaserOf(const ElementDesc& e) {
  const int base = releaserField(e.kind);
  Releaser r;
  r.sense = static_cast<uint32_t>(e[base]);
  r.comparator = e[base + 1];
  r.value = e[base + 2];
  r.hysteresis = e[base + 3];
  r.flex = e[base + 4];
  return r;
}

// What the guards above an element require, per sense, and which elements
// required it (for the message).
struct Guard {
  ValueSet values;
  std::vector<uint32_t> by;
};
using Conditions = std::map<uint32_t, Guard>;

std::string keyOf(uint32_t id, const Conditions& c) {
  std::ostringstream o;
  o << id;
  for (const auto& [sense, g] : c) {
    o << '|' << sense << ':';
    for (const Interval& x : g.values) o << x.first << ',' << x.second << ';';
  }
  return o.str();
}

// Elements by ID, and each competence's CEs and pattern's APEs in the order
// the core keeps them: CEs highest priority first, APEs lowest order first,
// plan order on a tie (a stable sort).
struct PlanIndex {
  std::map<uint32_t, const ElementDesc*> byId_;
  std::map<uint32_t, std::vector<const ElementDesc*>> ces_, apes_;
  explicit PlanIndex(const PlanDesc& plan) {
    for (const ElementDesc& e : plan.elements) {
      byId_[e.id()] = &e;
      if (e.kind == Kind::CompetenceElement) ces_[static_cast<uint32_t>(e[ce_field::parent])].push_back(&e);
      if (e.kind == Kind::ActionPatternElement) apes_[static_cast<uint32_t>(e[ape_field::parent])].push_back(&e);
    }
    for (auto& [c, v] : ces_)
      std::stable_sort(v.begin(), v.end(), [](const ElementDesc* a, const ElementDesc* b) {
        return (*a)[ce_field::priority] > (*b)[ce_field::priority];
      });
    for (auto& [p, v] : apes_)
      std::stable_sort(v.begin(), v.end(), [](const ElementDesc* a, const ElementDesc* b) {
        return (*a)[ape_field::order] < (*b)[ape_field::order];
      });
  }
};

// A sorted child list cut into runs of equal `field` (priority or order):
// the priority groups of a competence, the steps of equal order of a pattern.
std::vector<std::vector<const ElementDesc*>> runsOf(const std::vector<const ElementDesc*>& v, int field) {
  std::vector<std::vector<const ElementDesc*>> runs;
  for (const ElementDesc* e : v) {
    if (runs.empty() || (*runs.back().front())[field] != (*e)[field]) runs.emplace_back();
    runs.back().push_back(e);
  }
  return runs;
}

class Analysis : PlanIndex {
 public:
  explicit Analysis(const CheckInput& in) : PlanIndex(*in.plan), in_(in), plan_(*in.plan) {
    maxValue_ = plan_.maxId();
    for (const NameEntry& n : in.names) {
      if (n.table == NameEntry::Element) names_.elements.emplace(n.id, n.name);
      if (n.table == NameEntry::Action) names_.actions.emplace(n.id, n.name);
      if (n.table == NameEntry::Sense) names_.senses.emplace(n.id, n.name);
    }
  }

  std::vector<Finding> run() {
    quirks();
    settings();
    ties();
    namesRules();
    guards();
    std::stable_sort(out_.begin(), out_.end(), [](const Finding& a, const Finding& b) {
      return std::tie(a.file, a.line, a.rule) < std::tie(b.file, b.line, b.rule);
    });
    return out_;
  }

 private:
  const CheckInput& in_;
  const PlanDesc& plan_;
  uint32_t maxValue_ = 255;
  Names names_;
  std::vector<Finding> out_;
  std::set<uint32_t> explained_;  // never run, for a reason a rule of its own gives

  // --- naming ---------------------------------------------------------------

  // The element's name: its PELEM name, else the name in the comment the
  // 2016 export wrote above it ("// CompetenceElement: NoScanning").
  std::string nameOf(const ElementDesc& e) const {
    auto it = names_.elements.find(e.id());
    if (it != names_.elements.end()) return it->second;
    const std::string tag = std::string("// ") + kindName(e.kind) + ": ";
    for (int l = e.line - 1; l >= 1 && static_cast<size_t>(l) <= in_.planLines.size(); --l) {
      std::string t = in_.planLines[static_cast<size_t>(l - 1)];
      t.erase(0, t.find_first_not_of(" \t"));
      if (t.rfind("//", 0) != 0) break;
      if (t.rfind(tag, 0) == 0) {
        std::string n = t.substr(tag.size());
        n.erase(n.find_last_not_of(" \t\r") + 1);
        if (!n.empty() && n.find(' ') == std::string::npos) return n;
      }
    }
    return "";
  }
  std::string label(const ElementDesc& e) const {
    static const char* kShort[] = {"Action", "AP", "Competence", "CE", "APE", "Drive"};
    const std::string n = nameOf(e);
    return std::string(kShort[kindIndex(e.kind)]) + " " + (n.empty() ? std::to_string(e.id()) : n + "(" + std::to_string(e.id()) + ")");
  }
  std::string label(uint32_t id) const {
    auto it = byId_.find(id);
    return it == byId_.end() ? std::to_string(id) : label(*it->second);
  }
  std::string list(const std::vector<const ElementDesc*>& v) const {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? (i + 1 == v.size() ? " and " : ", ") : "") + label(*v[i]);
    return s;
  }

  // The 1-based column of field f of the element's command, 0 if unknown.
  int columnOf(const ElementDesc& e, int f) const {
    if (f < 0 || e.line < 1 || static_cast<size_t>(e.line) > in_.planLines.size()) return 0;
    return commandFieldColumn(in_.planLines[static_cast<size_t>(e.line - 1)], static_cast<size_t>(f));
  }

  void report(const char* rule, const ElementDesc& e, int field, std::string message, std::string fix) {
    Finding& f = add(rule, in_.planFile, e.line, label(e) + ": " + message, std::move(fix));
    f.column = columnOf(e, field);
    f.element = e.id();
    f.elementName = nameOf(e);
  }
  Finding& add(const char* rule, const std::string& file, int line, std::string message, std::string fix) {
    Finding f;
    f.rule = rule;
    f.severity = findCheckRule(rule)->severity;
    f.file = file;
    f.line = line;
    f.message = std::move(message);
    f.fix = std::move(fix);
    out_.push_back(std::move(f));
    return out_.back();
  }

  // --- part 2 rules --------------------------------------------------------

  bool driveCanRamp(const ElementDesc& d) const {
    return d[drive_field::rampInterval] != 0 && d[drive_field::rampIncrement] != 0;
  }

  void quirks() {
    for (const ElementDesc& e : plan_.elements) {
      if (e.kind == Kind::Drive && e[drive_field::priority] == 0) {
        if (driveCanRamp(e)) {
          report("W201", e, drive_field::priority,
                 "priority 0: it cannot run until processTimers ramps its runtime priority above 0 (rampIncrement " +
                     std::to_string(e[drive_field::rampIncrement]) + " every rampInterval " +
                     std::to_string(e[drive_field::rampInterval]) + "), and each SUCCESS sets it back to 0",
                 "give it a priority above 0");
        } else {
          report("W201", e, drive_field::priority,
                 "priority 0: it never runs (quirk, SPEC §4: a runtime priority of 0 is never taken) unless the host "
                 "raises it",
                 "give it a priority above 0, or remove it");
          explained_.insert(e.id());
        }
      }
      if (e.kind == Kind::CompetenceElement) {
        const int32_t p = e[ce_field::priority];
        if (p == 0) {
          report("W202", e, ce_field::priority, "priority 0: it is never taken (quirk, SPEC §7)",
                 "give it a priority above 0, or remove it");
          explained_.insert(e.id());
        } else if (static_cast<uint32_t>(p) == maxValue_) {
          report("W203", e, ce_field::priority,
                 "priority " + std::to_string(p) +
                     " (the largest): it runs only on entry to its competence; no search after a CE ran finds it "
                     "(quirk, SPEC §7)",
                 "use a priority below " + std::to_string(maxValue_));
        }
      }
      if (e.kind == Kind::ActionPatternElement && static_cast<uint32_t>(e[ape_field::order]) == maxValue_) {
        const auto& v = apes_[static_cast<uint32_t>(e[ape_field::parent])];
        const bool first = !v.empty() && static_cast<uint32_t>((*v.front())[ape_field::order]) == maxValue_;
        report("W204", e, ape_field::order,
               "order " + std::to_string(maxValue_) + " (the largest): it never runs (quirk, SPEC §8)" +
                   (first ? std::string("; its pattern has no other order, so it returns ERROR every time") : ""),
               "use an order below " + std::to_string(maxValue_));
        explained_.insert(e.id());
      }
      if (e.kind == Kind::Drive || e.kind == Kind::CompetenceElement) {
        const Releaser r = releaserOf(e);
        const int cmpField = releaserField(e.kind) + 1;
        if (r.neverReleases()) {
          report("W211", e, cmpField,
                 r.comparator == CMP_FL ? std::string("its releaser is FL: it never releases, so the element never runs")
                 : r.comparator > CMP_FL
                     ? "comparator " + std::to_string(r.comparator) +
                           " is no comparator (0..5): the releaser never releases, so the element never runs (SPEC §3)"
                     : "its releaser (" + r.text(names_) +
                           ") holds for no value a sense can return (-32768..32767), so the element never runs",
                 r.comparator > CMP_FL ? "use EQ 0, NE 1, GT 2, LT 3, TR 4 or FL 5"
                                       : "remove the element, or give it a releaser that can hold");
          explained_.insert(e.id());
        }
      }
    }
  }

  void settings() {
    for (const ElementDesc& e : plan_.elements) {
      if (e.kind == Kind::Drive || e.kind == Kind::CompetenceElement) {
        const Releaser r = releaserOf(e);
        const int hField = releaserField(e.kind) + 3;
        const bool band = r.comparator == CMP_GT || r.comparator == CMP_LT;
        if (!band && !r.neverReleases() && (r.hysteresis || r.flex)) {
          static const char* kCmp[] = {"EQ", "NE", "GT", "LT", "TR", "FL"};
          report("W230", e, r.hysteresis ? hField : hField + 1,
                 std::string("hysteresis ") + std::to_string(r.hysteresis) + " and flexLatchHysteresis " +
                     std::to_string(r.flex) + " have no effect on a " + kCmp[r.comparator] + " releaser",
                 "set both to 0, or use GT or LT");
        }
        if (band && r.hysteresis == 0 && r.flex != 0)
          report("W231", e, hField + 1,
                 "flexLatchHysteresis " + std::to_string(r.flex) +
                     " without hysteresis: the band applies only while its drive is interrupted, none while it runs",
                 "give it a hysteresis too, or set flexLatchHysteresis to 0");
      }
      if (e.kind == Kind::Drive) {
        const int32_t inc = e[drive_field::rampIncrement], urg = e[drive_field::urgencyMultiplier],
                      iv = e[drive_field::rampInterval];
        if (iv == 0 && (inc || urg))
          report("W232", e, inc ? drive_field::rampIncrement : drive_field::urgencyMultiplier,
                 "rampIncrement " + std::to_string(inc) + " and urgencyMultiplier " + std::to_string(urg) +
                     " have no effect: rampInterval is 0, so the drive never ramps",
                 "set a rampInterval, or set both to 0");
        if (iv != 0 && inc == 0 && urg == 0)
          report("W233", e, drive_field::rampInterval,
                 "rampInterval " + std::to_string(iv) +
                     " with neither rampIncrement nor urgencyMultiplier: the priority never rises",
                 "set a rampIncrement or an urgencyMultiplier, or set rampInterval to 0");
      }
    }
  }

  void ties() {
    // Drives, by initial priority (0 never runs: W201 says so).
    std::map<int32_t, std::vector<const ElementDesc*>> drives;
    for (const ElementDesc* d : plan_.ofKind(Kind::Drive))
      if ((*d)[drive_field::priority] > 0) drives[(*d)[drive_field::priority]].push_back(d);
    for (const auto& [p, v] : drives)
      if (v.size() > 1)
        report("W240", *v[1], drive_field::priority,
               list(v) + " have priority " + std::to_string(p) + ": when more than one is released, plan order runs " +
                   label(*v[0]) + " first (SPEC §4)",
               "give them different priorities if the order matters");
    for (const auto& [c, v] : ces_) {
      const ElementDesc* comp = byId_.count(c) ? byId_.at(c) : nullptr;
      const bool orMode = comp && comp->kind == Kind::Competence && (*comp)[competence_field::useOR] != 0;
      for (const auto& group : runsOf(v, ce_field::priority)) {
        const int32_t priority = (*group[0])[ce_field::priority];
        if (group.size() > 1 && priority > 0)
          report("W241", *group[1], ce_field::priority,
                 list(group) + " of " + (comp ? label(*comp) : std::to_string(c)) + " have priority " +
                     std::to_string(priority) + ": plan order tries " + label(*group[0]) + " first" +
                     (orMode ? std::string(" (OR: the others only when it is not released or fails)")
                             : std::string(" (AND: each must succeed, in this order)")),
                 "give them different priorities if the order matters");
      }
    }
    for (const auto& [p, v] : apes_)
      for (const auto& group : runsOf(v, ape_field::order)) {
        const int32_t order = (*group[0])[ape_field::order];
        if (group.size() > 1 && static_cast<uint32_t>(order) != maxValue_)
          report("W242", *group[1], ape_field::order,
                 list(group) + " of " + label(p) + " have order " + std::to_string(order) +
                     ": plan order runs them in this order",
                 "give them different orders if the order matters");
      }
  }

  void namesRules() {
    bool anyElementName = false;
    std::map<std::pair<int, std::string>, const NameEntry*> byName;
    std::map<std::pair<int, uint32_t>, const NameEntry*> byIdName;
    for (const NameEntry& n : in_.names) {
      auto at = [&](const char* rule, std::string message, std::string fix, uint32_t element) {
        Finding& f = add(rule, n.file, n.line, std::move(message), std::move(fix));
        f.element = element;
        f.elementName = n.name;
      };
      static const char* kTag[] = {"PELEM", "RACTION", "RSENSE"};
      const std::string given = std::string(kTag[n.table]) + " " + n.name + "=" + std::to_string(n.id);
      if (n.table == NameEntry::Element) {
        anyElementName = true;
        if (!byId_.count(n.id))
          at("W220", given + " names no element: the plan has no element " + std::to_string(n.id),
             "correct the ID, or remove the line", 0);
      }
      auto [it, fresh] = byName.emplace(std::make_pair(static_cast<int>(n.table), n.name), &n);
      if (!fresh && it->second->id != n.id)
        at("W222",
           given + ": the name is also given to " + std::to_string(it->second->id) + " (" + it->second->file + ":" +
               std::to_string(it->second->line) + ")",
           "give each ID its own name", n.table == NameEntry::Element ? n.id : 0);
      auto [jt, freshId] = byIdName.emplace(std::make_pair(static_cast<int>(n.table), n.id), &n);
      if (!freshId && jt->second->name != n.name)
        at("W222",
           given + ": " + std::to_string(n.id) + " is also named " + jt->second->name + " (" + jt->second->file +
               ":" + std::to_string(jt->second->line) + ")",
           "keep one name per ID", n.table == NameEntry::Element ? n.id : 0);
    }
    if (!anyElementName && !in_.namesFile) return;
    for (const ElementDesc& e : plan_.elements)
      if (!names_.elements.count(e.id()))
        report("W221", e, -1, "the names give it no name (no PELEM line for " + std::to_string(e.id()) + ")",
               "add `PELEM name=" + std::to_string(e.id()) + "` to the names");
  }

  // --- reachability and guards ---------------------------------------------

  struct Walk {
    bool useGuards = true;
    size_t limit = 0, visits = 0;
    bool incomplete = false;
    std::set<uint32_t> alive;       // some path runs it
    std::set<std::string> seen;
    std::map<uint32_t, std::pair<Conditions, ValueSet>> conflict;  // CE -> one contradicting path
  };

  void walk(Walk& w, uint32_t id, const Conditions& c) {
    if (w.incomplete) return;
    if (++w.visits > w.limit) {
      w.incomplete = true;
      return;
    }
    if (!w.seen.insert(keyOf(id, c)).second) return;
    auto it = byId_.find(id);
    if (it == byId_.end()) return;
    const ElementDesc& e = *it->second;
    w.alive.insert(id);
    if (e.kind == Kind::ActionPattern) {
      for (const ElementDesc* a : apes_[id]) {
        if (static_cast<uint32_t>((*a)[ape_field::order]) == maxValue_) break;
        w.alive.insert(a->id());
        walk(w, static_cast<uint32_t>((*a)[ape_field::child]), c);
      }
    } else if (e.kind == Kind::Competence) {
      for (const ElementDesc* ce : ces_[id]) {
        if ((*ce)[ce_field::priority] == 0) continue;
        const Releaser r = releaserOf(*ce);
        if (r.neverReleases()) continue;
        const uint32_t child = static_cast<uint32_t>((*ce)[ce_field::child]);
        const bool childIsPattern = byId_.count(child) && byId_.at(child)->kind == Kind::ActionPattern;
        Conditions below = c;
        if (w.useGuards && r.readsSense()) {
          Guard& g = below[r.sense];
          const ValueSet before = c.count(r.sense) ? c.at(r.sense).values : everyValue();
          g.values = intersect(before, r.possible());
          if (g.values.empty()) {
            if (!w.conflict.count(ce->id())) w.conflict[ce->id()] = {c, before};
            continue;
          }
          g.by.push_back(ce->id());
        }
        w.alive.insert(ce->id());
        // A running pattern below is a reflex: the CE above it is not
        // re-checked while it runs (SPEC §8), so its guard does not hold below.
        walk(w, child, childIsPattern ? c : below);
      }
    }
  }

  Walk walkFromDrives(bool useGuards) {
    Walk w;
    w.useGuards = useGuards;
    w.limit = in_.pathLimit;
    for (const ElementDesc* d : plan_.ofKind(Kind::Drive)) {
      if (explained_.count(d->id())) continue;
      const Releaser r = releaserOf(*d);
      Conditions c;
      if (useGuards && r.readsSense()) c[r.sense] = Guard{r.possible(), {d->id()}};
      w.alive.insert(d->id());
      walk(w, static_cast<uint32_t>((*d)[drive_field::child]), c);
    }
    return w;
  }

  // Elements reachable from the drives through children, ignoring whether
  // anything on the way can run.
  std::set<uint32_t> structurallyReachable() {
    std::set<uint32_t> r;
    std::vector<uint32_t> todo;
    for (const ElementDesc* d : plan_.ofKind(Kind::Drive)) todo.push_back(d->id());
    while (!todo.empty()) {
      const uint32_t id = todo.back();
      todo.pop_back();
      if (!byId_.count(id) || !r.insert(id).second) continue;
      const ElementDesc& e = *byId_.at(id);
      if (e.kind == Kind::Drive) todo.push_back(static_cast<uint32_t>(e[drive_field::child]));
      for (const ElementDesc* x : e.kind == Kind::Competence ? ces_[id] : e.kind == Kind::ActionPattern ? apes_[id]
                                                                                                         : std::vector<const ElementDesc*>{})
        todo.push_back(x->id());
      if (e.kind == Kind::CompetenceElement) todo.push_back(static_cast<uint32_t>(e[ce_field::child]));
      if (e.kind == Kind::ActionPatternElement) todo.push_back(static_cast<uint32_t>(e[ape_field::child]));
    }
    return r;
  }

  // The elements that name id as their child or (for a CE or APE) its parent.
  std::vector<const ElementDesc*> referrers(const ElementDesc& x) const {
    std::vector<const ElementDesc*> v;
    if (x.kind == Kind::CompetenceElement || x.kind == Kind::ActionPatternElement) {
      auto it = byId_.find(static_cast<uint32_t>(x[1]));
      if (it != byId_.end()) v.push_back(it->second);
      return v;
    }
    for (const ElementDesc& e : plan_.elements) {
      const int childField = e.kind == Kind::Drive ? drive_field::child
                             : e.kind == Kind::CompetenceElement ? ce_field::child
                             : e.kind == Kind::ActionPatternElement ? ape_field::child
                                                                      : -1;
      if (childField >= 0 && static_cast<uint32_t>(e[childField]) == x.id()) v.push_back(&e);
    }
    return v;
  }

  void guards() {
    Walk w = walkFromDrives(true);
    if (w.incomplete) {
      add("W259", in_.planFile, 0,
          "the guard analysis stopped after " + std::to_string(in_.pathLimit) +
              " paths; contradictory and shadowed guards (W250, W251) were not checked",
          "none needed; W210 below counts only the quirks");
      w = walkFromDrives(false);
    } else {
      for (const auto& [ce, why] : w.conflict) {
        if (w.alive.count(ce)) continue;
        const ElementDesc& e = *byId_.at(ce);
        const Releaser r = releaserOf(e);
        std::vector<const ElementDesc*> by;
        for (uint32_t id : why.first.at(r.sense).by) by.push_back(byId_.at(id));
        report("W250", e, ce_field::senseID,
               "its releaser (" + r.text(names_) + ") cannot hold on any path to it: on the path through " +
                   list(by) + ", sense " + names_.sense(r.sense) + " must be " + describe(why.second) +
                   " for the releasers above it to hold; it never runs",
               "correct the threshold or the comparator, or remove the CE");
        explained_.insert(ce);
      }
      shadowed(w);
    }
    const std::set<uint32_t> reachable = structurallyReachable();
    auto dead = [&](uint32_t id) { return !w.alive.count(id) && !explained_.count(id); };
    for (const ElementDesc& e : plan_.elements) {
      if (e.kind == Kind::Drive || !dead(e.id())) continue;
      const std::vector<const ElementDesc*> refs = referrers(e);
      if (std::any_of(refs.begin(), refs.end(), [&](const ElementDesc* r) { return dead(r->id()); })) continue;
      if (!reachable.count(e.id())) {
        report("W210", e, -1,
               refs.empty() ? "no drive reaches it: nothing names it as a child"
                            : "no drive reaches it: only " + list(refs) + " name it, and no drive reaches them",
               "make it a child of a reachable element, or remove it");
      } else {
        std::vector<const ElementDesc*> by;
        for (const ElementDesc* r : refs)
          if (!w.alive.count(r->id())) by.push_back(r);
        report("W210", e, -1,
               "it is reached only through " + list(by) + (by.size() == 1 ? ", which never runs" : ", which never run"),
               "see the findings on " + list(by));
      }
    }
  }

  void shadowed(const Walk& w) {
    for (const auto& [c, v] : ces_) {
      const ElementDesc* comp = byId_.count(c) ? byId_.at(c) : nullptr;
      if (!comp || comp->kind != Kind::Competence || (*comp)[competence_field::useOR] == 0) continue;
      for (size_t i = 0; i < v.size(); ++i) {
        const ElementDesc& s = *v[i];
        if (!w.alive.count(s.id())) continue;
        const Releaser rs = releaserOf(s);
        for (size_t j = 0; j < i; ++j) {
          const ElementDesc& e = *v[j];
          if (e[ce_field::priority] != s[ce_field::priority] || !w.alive.count(e.id())) continue;
          const Releaser re = releaserOf(e);
          const bool implied = re.comparator == CMP_TR ||
                               (rs.readsSense() && re.readsSense() && rs.sense == re.sense &&
                                subsetOf(rs.possible(), re.certain()));
          if (!implied) continue;
          report("W251", s, ce_field::senseID,
                 "whenever its releaser (" + rs.text(names_) + ") holds, so does that of " + label(e) + " (" +
                     re.text(names_) + "), which comes first in its OR group: it runs only after " + label(e) +
                     " has run and failed",
                 "give it a releaser " + label(e) + "'s does not cover, or a different priority");
          break;
        }
      }
    }
  }
};

}  // namespace

const std::vector<CheckRule>& checkRules() { return kRules; }

const CheckRule* findCheckRule(const std::string& code) {
  for (const CheckRule& r : kRules)
    if (code == r.code) return &r;
  return nullptr;
}

std::vector<Finding> analysePlan(const CheckInput& in) { return Analysis(in).run(); }

std::vector<Finding> findingsOf(const Diagnostics& diags) {
  std::vector<Finding> out;
  for (const Diagnostic& d : diags) {
    Finding f;
    f.rule = d.rule.empty() ? "E101" : d.rule;
    f.file = d.file;
    f.line = d.line;
    f.column = d.column;
    f.message = d.message;
    f.severity = d.warning ? Severity::Warning : Severity::Error;
    out.push_back(std::move(f));
  }
  return out;
}

bool collectNames(const std::string& text, const std::string& file, int idBits, std::vector<NameEntry>& out,
                  Diagnostics& diags) {
  bool ok = true;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    Names one;
    std::string error;
    int column = 0;
    if (!parseNamesLine(line, idBits, one, n, error, &column)) {
      diags.push_back({file, n, column, error, false, "E106"});
      ok = false;
      continue;
    }
    auto add = [&](const std::map<uint32_t, std::string>& m, NameEntry::Table t) {
      for (const auto& [id, name] : m) out.push_back(NameEntry{t, id, name, file, n});
    };
    add(one.elements, NameEntry::Element);
    add(one.actions, NameEntry::Action);
    add(one.senses, NameEntry::Sense);
  }
  return ok;
}

namespace {

// The bounds of one element's subtree for one cycle (SPEC §5-§8).
struct SubtreeBound {
  size_t nesting = 0, reads = 0, actions = 0;
};

class BoundWalk : PlanIndex {
 public:
  explicit BoundWalk(const PlanDesc& plan) : PlanIndex(plan) {}
  // Memoised: a shared subtree is walked once (the plan is acyclic).
  SubtreeBound of(uint32_t id) {
    auto m = memo_.find(id);
    if (m != memo_.end()) return m->second;
    SubtreeBound b;
    const ElementDesc& e = *byId_.at(id);
    if (e.kind == Kind::Action) {
      b.actions = 1;
    } else if (e.kind == Kind::ActionPattern) {
      // One APE a cycle, and no releaser.
      for (const ElementDesc* a : apes_[id]) max(b, of(static_cast<uint32_t>((*a)[ape_field::child])));
      b.nesting += 1;
    } else {
      // Entry tries CEs highest first until one releases; resume tries the
      // current CE's priority group. Either way the CE that runs comes after
      // every CE tried, and nothing after it reads a sense.
      const auto& v = ces_[id];
      size_t tried = 0;
      for (size_t i = 0; i < v.size(); ++i) {
        if ((*v[i])[ce_field::priority] == 0) break;  // entry never takes these
        tried += reads(*v[i]);
        SubtreeBound k = of(static_cast<uint32_t>((*v[i])[ce_field::child]));
        k.reads += tried;
        max(b, k);
      }
      for (const auto& group : runsOf(v, ce_field::priority)) {
        size_t groupReads = 0;
        for (const ElementDesc* ce : group) groupReads += reads(*ce);
        for (const ElementDesc* ce : group) {
          SubtreeBound x = of(static_cast<uint32_t>((*ce)[ce_field::child]));
          x.reads += groupReads;
          max(b, x);
        }
      }
      b.nesting += 1;
    }
    return memo_[id] = b;
  }
  static size_t reads(const ElementDesc& e) { return releaserOf(e).readsSense() ? 1 : 0; }

 private:
  static void max(SubtreeBound& a, const SubtreeBound& b) {
    a.nesting = std::max(a.nesting, b.nesting);
    a.reads = std::max(a.reads, b.reads);
    a.actions = std::max(a.actions, b.actions);
  }
  std::map<uint32_t, SubtreeBound> memo_;
};

}  // namespace

PlanBounds planBounds(const PlanDesc& plan) {
  BoundWalk w(plan);
  PlanBounds b;
  b.known = true;
  size_t driveReads = 0, subtreeReads = 0;
  for (const ElementDesc* d : plan.ofKind(Kind::Drive)) {
    // Any drive may be checked before the one that runs: runtime priorities
    // move with ramping and with the host.
    driveReads += BoundWalk::reads(*d);
    const SubtreeBound s = w.of(static_cast<uint32_t>((*d)[drive_field::child]));
    b.nesting = std::max(b.nesting, s.nesting);
    subtreeReads = std::max(subtreeReads, s.reads);
    b.actionCalls = std::max(b.actionCalls, s.actions);
  }
  b.senseReads = driveReads + subtreeReads;
  return b;
}

uint64_t CycleWork::cost(const StepCosts& c) const {
  return c.cycle + drives * c.drive + sortDrives * c.sortDrive + sortPairs * c.sortPair +
         competences * c.competence + ces * c.ce + orPairs * c.orPair + patterns * c.pattern;
}

namespace {

// The costliest path below each element (SPEC §5-§8, as the core walks it:
// engine.h), memoised like BoundWalk.
class CostWalk : PlanIndex {
 public:
  CostWalk(const PlanDesc& plan, const StepCosts& costs) : PlanIndex(plan), costs_(costs) {}
  CycleWork of(uint32_t id) {
    auto m = memo_.find(id);
    if (m != memo_.end()) return m->second;
    CycleWork w;
    const ElementDesc& e = *byId_.at(id);
    if (e.kind == Kind::ActionPattern) {
      for (const ElementDesc* a : apes_[id]) keepCostlier(w, of(static_cast<uint32_t>((*a)[ape_field::child])));
      w.patterns += 1;
    } else if (e.kind == Kind::Competence) {
      const auto& v = ces_[id];
      for (const ElementDesc* ce : v) keepCostlier(w, of(static_cast<uint32_t>((*ce)[ce_field::child])));
      // Entry reads each releaser; the scans after a CE ran (findNextCE,
      // clearCompetence) pass over each CE; an OR competence's resume runs
      // a scan for each CE of the group that fails.
      size_t group = 0;
      for (const auto& g : runsOf(v, ce_field::priority)) group = std::max(group, g.size());
      w.competences += 1;
      w.ces += v.size();
      if (e[competence_field::useOR] != 0) w.orPairs += v.size() * group;
    }
    return memo_[id] = w;
  }
  void keepCostlier(CycleWork& into, const CycleWork& w) const {
    if (w.cost(costs_) - costs_.cycle > into.cost(costs_) - costs_.cycle) into = w;
  }

 private:
  const StepCosts& costs_;
  std::map<uint32_t, CycleWork> memo_;
};

}  // namespace

uint64_t worstCycleCost(const PlanDesc& plan, const StepCosts& costs, CycleWork* work) {
  CostWalk walk(plan, costs);
  const std::vector<const ElementDesc*> drives = plan.ofKind(Kind::Drive);
  const uint64_t n = drives.size();
  CycleWork below;  // the costliest subtree of any drive
  for (const ElementDesc* d : drives) walk.keepCostlier(below, walk.of(static_cast<uint32_t>((*d)[drive_field::child])));
  // Either one drive runs after all the others were tried, or none runs.
  CycleWork runs = below, none;
  runs.drives = n ? n - 1 : 0;
  none.drives = n;
  CycleWork w = runs.cost(costs) >= none.cost(costs) ? runs : none;
  // Any cycle may start by re-sorting (the first, and any after a priority
  // changed); insertion sort swaps each pair at most once.
  w.sortDrives = n;
  w.sortPairs = n * (n ? n - 1 : 0) / 2;
  if (work) *work = w;
  return w.cost(costs);
}

namespace {
template <class Id>
std::vector<Finding> checkWith(const CheckRequest& rq, PlanBounds* bounds, PlanDesc* plan) {
  Diagnostics diags;
  HostPlanner<Id> planner;
  const bool loaded = planner.loadText(rq.planText, rq.planFile, rq.lenient, diags);
  CheckInput in;
  in.planFile = rq.planFile;
  in.pathLimit = rq.pathLimit;
  std::istringstream text(rq.planText);
  for (std::string l; std::getline(text, l);) in.planLines.push_back(l);
  Diagnostics reported;  // the plan's own names lines: the load reported them
  collectNames(rq.planText, rq.planFile, IdTraits<Id>::kBits, in.names, reported);
  if (!rq.namesFile.empty()) {
    collectNames(rq.namesText, rq.namesFile, IdTraits<Id>::kBits, in.names, diags);
    in.namesFile = true;
  }
  std::vector<Finding> out = findingsOf(diags);
  if (!loaded) return out;  // the analysis needs a well-formed plan
  in.plan = &planner.desc();
  for (Finding& f : analysePlan(in)) out.push_back(std::move(f));
  if (bounds) *bounds = planBounds(planner.desc());
  if (plan) *plan = planner.desc();
  return out;
}
}  // namespace

std::vector<Finding> checkPlan(const CheckRequest& rq, PlanBounds* bounds, PlanDesc* plan) {
  if (bounds) *bounds = PlanBounds();
  return rq.idBits == 16 ? checkWith<uint16_t>(rq, bounds, plan) : checkWith<uint8_t>(rq, bounds, plan);
}

std::string randomWorld(const PlanDesc& plan, uint32_t seed, int cycles) {
  std::set<int> cuts = {0};
  std::set<uint32_t> senses, actions;
  for (const ElementDesc& e : plan.elements) {
    if (e.kind == Kind::Action) actions.insert(static_cast<uint32_t>(e[action_field::actionID]));
    if (e.kind != Kind::Drive && e.kind != Kind::CompetenceElement) continue;
    const Releaser r = releaserOf(e);
    if (!r.readsSense()) continue;
    senses.insert(r.sense);
    for (int edge : {r.value, r.value - r.hysteresis, r.value + r.hysteresis, r.value - r.flex, r.value + r.flex})
      for (int d : {-1, 0, 1}) cuts.insert(std::clamp(edge + d, -32768, 32767));
  }
  const std::vector<int> values(cuts.begin(), cuts.end());
  const std::vector<uint32_t> s(senses.begin(), senses.end()), a(actions.begin(), actions.end());
  // A fixed generator (not std::mt19937's distributions, whose output the
  // standard leaves to the library): the same text everywhere.
  uint32_t x = seed * 2654435761u + 1u;
  auto next = [&x]() {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return x;
  };
  std::ostringstream out;
  out << "# random world " << seed << " (instinct check)\n";
  static const char kOutcome[] = {'S', 'F', 'P', 'E'};
  for (int c = 0; c < cycles; ++c) {
    const uint32_t changes = next() % (seed % 3 == 0 ? 8 : 3);
    for (uint32_t k = 0; k < changes && !s.empty(); ++k) {
      const uint32_t id = s[next() % s.size()];
      out << "sense " << id << ' ' << values[next() % values.size()] << "\n";
    }
    if (!a.empty() && next() % 3 == 0) {
      const uint32_t id = a[next() % a.size()];
      out << "action " << id << ' ' << kOutcome[next() % 4] << "\n";
    }
    if (next() % 4 == 0) out << "timers " << 1 + next() % 2 << "\n";
    out << "cycle 1\n";
  }
  return out.str();
}

namespace {
template <class Id>
MeasuredCycles measureWith(const CheckRequest& rq, const std::vector<Scenario>& scenarios) {
  MeasuredCycles m;
  for (const Scenario& sc : scenarios) {
    HostPlanner<Id> p;
    Diagnostics diags;
    if (!p.loadText(rq.planText, rq.planFile, rq.lenient, diags)) return m;
    CoreTraceTarget<HostPlanner<Id>> target(p);
    size_t reads = 0, actions = 0;
    const auto endCycle = [&] {
      m.senseReads = std::max(m.senseReads, reads);
      m.actionCalls = std::max(m.actionCalls, actions);
      reads = actions = 0;
    };
    runScenario(target, sc, TraceOptions(), [&](const std::string& line) {
      if (line.compare(0, 6, "cycle ") == 0) endCycle();
      if (line.compare(0, 6, "sense ") == 0) ++reads;
      if (line.compare(0, 7, "action ") == 0) ++actions;
    });
    endCycle();
    ++m.scenarios;
    m.cycles += sc.cycles();
  }
  return m;
}
}  // namespace

MeasuredCycles measureOnHost(const CheckRequest& rq, const std::vector<Scenario>& scenarios) {
  return rq.idBits == 16 ? measureWith<uint16_t>(rq, scenarios) : measureWith<uint8_t>(rq, scenarios);
}

int checkExitStatus(const std::vector<Finding>& findings, bool strict) {
  int status = 0;
  for (const Finding& f : findings) status = std::max(status, f.severity == Severity::Error ? 2 : strict ? 1 : 0);
  return status;
}

}  // namespace instinct::host
