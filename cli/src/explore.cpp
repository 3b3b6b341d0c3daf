// Part 4 of `instinct check`: exhaustive exploration on the reference model
// (host/explore.h).
//
// One step restores a state and runs one plan cycle with a world that
// answers from a choice vector: the first time the cycle reads a sense, or
// calls an action, it takes the next choice (a value class, an outcome) and
// records it as a branch point; later reads of that sense in the same cycle
// get the same value, as a scenario gives them. The step is run again from
// the same state for every combination of the choices it consulted, depth
// first (an odometer over the choice vector, as in stateless model
// checking). Two value classes of a sense that every releaser that read it
// in a subtree of the choices tells apart by none of its comparisons (plain,
// latched and interrupted) would run that subtree alike: only the first is
// run.
#include "instinct/host/explore.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "instinct/model/model.h"

namespace instinct::host {

namespace {

constexpr int32_t kLo = -32768, kHi = 32767;
int32_t clamp16(int64_t v) { return static_cast<int32_t>(std::max<int64_t>(kLo, std::min<int64_t>(kHi, v))); }

// A releaser as the plan gives it (SPEC §1, §3).
struct Releaser {
  uint32_t sense = 0, comparator = CMP_TR;
  int32_t t = 0, h = 0, fh = 0;
  bool reads() const { return comparator != CMP_TR && comparator != CMP_FL; }
  // The thresholds SPEC §3 step 6 may compare with: t, and when latched
  // t - h or t - fh (GT), t + h or t + fh (LT).
  std::vector<int64_t> thresholds() const {
    if (comparator == CMP_GT) return {t, int64_t(t) - h, int64_t(t) - fh};
    if (comparator == CMP_LT) return {t, int64_t(t) + h, int64_t(t) + fh};
    if (comparator == CMP_EQ || comparator == CMP_NE) return {t};
    return {};  // TR, FL and bad comparators: no value makes a difference
  }
  // The bits of every comparison it may make on v: equal bits, equal
  // behaviour whatever its latch and its drive's status.
  uint32_t signature(int16_t v) const {
    uint32_t bits = 0;
    for (int64_t x : thresholds()) {
      const bool b = comparator == CMP_GT ? v > x : comparator == CMP_LT ? v < x : v == x;
      bits = bits << 1 | (b ? 1u : 0u);
    }
    return bits;
  }
  // "The releaser holds": the comparison without hysteresis.
  bool holds(int16_t v) const {
    switch (comparator) {
      case CMP_EQ: return v == t;
      case CMP_NE: return v != t;
      case CMP_GT: return v > t;
      case CMP_LT: return v < t;
      case CMP_TR: return true;
      default: return false;
    }
  }
};

bool hasReleaser(Kind k) { return k == Kind::Drive || k == Kind::CompetenceElement; }

Releaser releaserOf(const ElementDesc& e) {
  const int base = e.kind == Kind::Drive ? static_cast<int>(drive_field::senseID) : static_cast<int>(ce_field::senseID);
  Releaser r;
  r.sense = static_cast<uint32_t>(e[base]);
  r.comparator = static_cast<uint32_t>(e[base + 1]);
  r.t = e[base + 2];
  r.h = e[base + 3];
  r.fh = e[base + 4];
  return r;
}

// Value classes from critical points: each point, one value strictly between
// neighbours when there is one, one below the lowest and one above the
// highest, all within int16.
std::vector<int16_t> classesOf(const std::set<int32_t>& points) {
  std::vector<int16_t> v;
  if (points.empty()) return {0};
  if (*points.begin() > kLo) v.push_back(static_cast<int16_t>(*points.begin() - 1));
  for (auto it = points.begin(); it != points.end(); ++it) {
    v.push_back(static_cast<int16_t>(*it));
    auto next = std::next(it);
    if (next == points.end() ? *it < kHi : *it + 1 < *next) v.push_back(static_cast<int16_t>(*it + 1));
  }
  return v;
}

bool compare(int32_t v, const std::string& op, int32_t x) {
  if (op == "<") return v < x;
  if (op == "<=") return v <= x;
  if (op == ">") return v > x;
  if (op == ">=") return v >= x;
  if (op == "!=") return v != x;
  return v == x;
}

const char* kindShort(Kind k) {
  static const char* kShort[] = {"Action", "AP", "Competence", "CE", "APE", "Drive"};
  return kShort[kindIndex(k)];
}

std::string slugOf(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (c == '<')
      s += "-lt-";
    else if (c == '>')
      s += "-gt-";
    else if (c == '=')
      s += "-eq-";
    else
      s += '-';
  }
  std::string out;
  for (char c : s)
    if (c != '-' || (!out.empty() && out.back() != '-')) out += c;
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.substr(0, 80);
}

// --- properties ------------------------------------------------------------

// Words of a property: operators (runs of < > = !) apart, commas dropped.
std::vector<std::string> wordsOf(const std::string& text) {
  std::vector<std::string> w;
  std::string cur;
  bool op = false;
  auto flush = [&] {
    if (!cur.empty()) w.push_back(cur);
    cur.clear();
  };
  for (char c : text) {
    const bool isOp = c == '<' || c == '>' || c == '=' || c == '!';
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
      flush();
      continue;
    }
    if (!cur.empty() && isOp != op) flush();
    op = isOp;
    cur += c;
  }
  flush();
  return w;
}

bool number(const std::string& s, int64_t& out) {
  if (s.empty() || s.size() > 12) return false;
  size_t i = s[0] == '-' ? 1 : 0;
  if (i == s.size()) return false;
  for (size_t k = i; k < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
  out = std::stoll(s);
  return true;
}

bool byName(const std::map<uint32_t, std::string>& m, const std::string& name, uint32_t& id) {
  for (const auto& [i, n] : m)
    if (n == name) {
      id = i;
      return true;
    }
  return false;
}

class PropertyParser {
 public:
  PropertyParser(const std::string& text, const PlanDesc& plan, const Names& names)
      : text_(text), plan_(plan), names_(names), w_(wordsOf(text)) {}

  bool parse(Property& p, std::string& error) {
    p = Property();
    p.text = text_;
    p.slug = slugOf(text_);
    if (w_.empty()) return fail(error, "it is empty; expected `drive X can run`, `action A never runs while sense S < V` "
                                       "or `whenever drive X's releaser holds for N cycles, X runs`");
    const std::string first = w_[0];
    static const std::map<std::string, int> kKinds = {
        {"drive", int(Kind::Drive)},          {"competence", int(Kind::Competence)},
        {"ce", int(Kind::CompetenceElement)}, {"pattern", int(Kind::ActionPattern)},
        {"ape", int(Kind::ActionPatternElement)}, {"action", int(Kind::Action)},
        {"element", -1}};
    if (kKinds.count(first) && (first != "action" || at(2) == "can")) {
      p.type = Property::CanRun;
      return element(1, kKinds.at(first), p.element, error) && keyword(2, "can", error) && keyword(3, "run", error) &&
             end(4, error);
    }
    if (first == "action") {
      p.type = Property::ActionNeverWhile;
      if (!action(1, p.actions, error) || !keyword(2, "never", error) || !keyword(3, "runs", error) ||
          !keyword(4, "while", error) || !keyword(5, "sense", error) || !sense(6, p.sense, error))
        return false;
      static const std::set<std::string> kOps = {"<", "<=", ">", ">=", "=", "==", "!="};
      if (!kOps.count(at(7))) return fail(error, "expected a comparison (< <= > >= = !=), found " + found(7));
      p.op = at(7) == "==" ? "=" : at(7);
      int64_t v = 0;
      if (!number(at(8), v) || v < kLo || v > kHi)
        return fail(error, "expected a sense value (-32768..32767), found " + found(8));
      p.value = static_cast<int32_t>(v);
      return end(9, error);
    }
    if (first == "whenever") {
      p.type = Property::DriveRunsWithin;
      if (!keyword(1, "drive", error)) return false;
      std::string x = at(2);
      if (x.size() < 3 || x.compare(x.size() - 2, 2, "'s") != 0)
        return fail(error, "expected `X's` (the drive, then 's), found " + found(2));
      w_[2] = x.substr(0, x.size() - 2);
      if (!drive(2, p.drive, error) || !keyword(3, "releaser", error) || !keyword(4, "holds", error) ||
          !keyword(5, "for", error))
        return false;
      int64_t n = 0;
      if (!number(at(6), n) || n < 1 || n > 100000)
        return fail(error, "expected a number of cycles (1..100000), found " + found(6));
      p.cycles = static_cast<uint32_t>(n);
      if (at(7) != "cycles" && at(7) != "cycle") return fail(error, "expected `cycles`, found " + found(7));
      uint32_t again = 0;
      if (!drive(8, again, error)) return false;
      if (again != p.drive) return fail(error, "expected the same drive again, found " + found(8));
      return keyword(9, "runs", error) && end(10, error);
    }
    return fail(error, "expected `drive`, `competence`, `ce`, `pattern`, `ape`, `action`, `element` or `whenever`, found " +
                           found(0));
  }

 private:
  const std::string& text_;
  const PlanDesc& plan_;
  const Names& names_;
  std::vector<std::string> w_;

  std::string at(size_t i) const { return i < w_.size() ? w_[i] : ""; }
  std::string found(size_t i) const { return i < w_.size() ? "`" + w_[i] + "`" : "the end"; }
  bool fail(std::string& error, const std::string& why) {
    error = "property \"" + text_ + "\": " + why;
    return false;
  }
  bool keyword(size_t i, const char* k, std::string& error) {
    return at(i) == k ? true : fail(error, std::string("expected `") + k + "`, found " + found(i));
  }
  bool end(size_t i, std::string& error) {
    return i >= w_.size() ? true : fail(error, "unexpected " + found(i) + " after the end of the property");
  }
  bool drive(size_t i, uint32_t& id, std::string& error) { return element(i, int(Kind::Drive), id, error); }
  // An element of the kind (-1: any) by its name or ID.
  bool element(size_t i, int kind, uint32_t& id, std::string& error) {
    const std::string& x = at(i);
    int64_t n = 0;
    id = 0;
    if (number(x, n) && n > 0 && n <= plan_.maxId()) id = static_cast<uint32_t>(n);
    else byName(names_.elements, x, id);
    const ElementDesc* e = id ? plan_.find(id) : nullptr;
    if (e && (kind < 0 || int(e->kind) == kind)) return true;
    const std::string what = kind < 0 ? "element" : kindName(static_cast<Kind>(kind));
    return fail(error, x.empty() ? "expected the " + what + ", found the end"
                                 : "`" + x + "` is no " + what + " of the plan (its name or element ID)");
  }
  bool action(size_t i, std::vector<uint32_t>& ids, std::string& error) {
    const std::string& x = at(i);
    int64_t n = 0;
    const bool isNumber = number(x, n) && n >= 0;
    uint32_t element = 0;
    if (isNumber && n <= plan_.maxId()) element = static_cast<uint32_t>(n);
    else if (!isNumber) byName(names_.elements, x, element);
    const ElementDesc* e = element ? plan_.find(element) : nullptr;
    if (e && e->kind == Kind::Action) {
      ids = {element};
      return true;
    }
    // An actionID: by its RACTION name, or its number.
    uint32_t actionID = 0;
    const bool known = isNumber ? (actionID = static_cast<uint32_t>(n), true) : byName(names_.actions, x, actionID);
    if (known)
      for (const ElementDesc* a : plan_.ofKind(Kind::Action))
        if (static_cast<uint32_t>((*a)[action_field::actionID]) == actionID) ids.push_back(a->id());
    if (!ids.empty()) return true;
    return fail(error, x.empty() ? std::string("expected an action, found the end")
                                 : "`" + x + "` is no action of the plan (an Action element's name or ID, or an "
                                             "RACTION name or actionID)");
  }
  bool sense(size_t i, uint32_t& id, std::string& error) {
    const std::string& x = at(i);
    int64_t n = 0;
    if (number(x, n) && n >= 0 && n <= plan_.maxId()) {
      id = static_cast<uint32_t>(n);
      return true;
    }
    if (byName(names_.senses, x, id)) return true;
    return fail(error, x.empty() ? std::string("expected a sense, found the end")
                                 : "`" + x + "` is no sense (an RSENSE name or a senseID)");
  }
};

// --- the explorer ------------------------------------------------------------

using Key = std::vector<uint16_t>;

// Every state found, once each: the keys side by side in one array (all of
// one length), an open-addressing hash table of their numbers, and each
// one's parent (the state it was first found from).
class StateSet {
 public:
  explicit StateSet(size_t words) : words_(words), table_(1u << 12, 0) {}
  size_t size() const { return parents_.size(); }
  size_t wordsPerKey() const { return words_; }
  // Valid until the next insert.
  const uint16_t* key(size_t i) const { return keys_.data() + i * words_; }
  uint32_t parent(size_t i) const { return parents_[i]; }
  // False when the key is there already.
  bool insert(const Key& k, uint32_t parent) {
    size_t slot = find(k.data());
    if (table_[slot] != 0) return false;
    keys_.insert(keys_.end(), k.begin(), k.end());
    parents_.push_back(parent);
    table_[slot] = static_cast<uint32_t>(parents_.size());
    if (parents_.size() * 2 > table_.size()) grow();  // at most half full
    return true;
  }
  bool contains(const Key& k) const { return table_[find(k.data())] != 0; }

 private:
  size_t words_;
  std::vector<uint16_t> keys_;
  std::vector<uint32_t> parents_;
  std::vector<uint32_t> table_;  // state number + 1, 0 for an empty slot

  size_t hash(const uint16_t* k) const {
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < words_; ++i) h = (h ^ k[i]) * 1099511628211ull;
    return static_cast<size_t>(h ^ (h >> 31));
  }
  // The slot holding k, or the empty slot where it would go.
  size_t find(const uint16_t* k) const {
    const size_t mask = table_.size() - 1;
    for (size_t slot = hash(k) & mask;; slot = (slot + 1) & mask) {
      if (table_[slot] == 0) return slot;
      if (std::equal(k, k + words_, key(table_[slot] - 1u))) return slot;
    }
  }
  void grow() {
    std::vector<uint32_t> old(table_.size() * 2, 0);
    old.swap(table_);
    const size_t mask = table_.size() - 1;
    for (uint32_t n : old) {
      if (n == 0) continue;
      size_t slot = hash(key(n - 1u)) & mask;
      while (table_[slot] != 0) slot = (slot + 1) & mask;
      table_[slot] = n;
    }
  }
};

const Status kOutcomes[4] = {SUCCESS, FAIL, IN_PROGRESS, ERROR};

class Explorer {
 public:
  Explorer(const PlanDesc& plan, const std::vector<Property>& properties, const ExploreOptions& options,
           const Names& names)
      : plan_(plan), options_(options), names_(names), model_(plan), index_(plan.maxId() + 1u, -1) {
    for (size_t i = 0; i < plan.elements.size(); ++i) index_[plan.elements[i].id()] = static_cast<int>(i);
    for (const Property& p : properties) {
      PropertyResult r;
      r.property = p;
      results_.push_back(r);
    }
    collectClasses();
    layOut();
    for (const ElementDesc& e : plan.elements) releasers_.push_back(hasReleaser(e.kind) ? releaserOf(e) : Releaser());
    for (const ElementDesc* d : plan.ofKind(Kind::Drive))
      if ((*d)[drive_field::interval] != 0 || (*d)[drive_field::rampInterval] != 0) timers_ = true;
    Env env;
    env.context = this;
    env.readSense = [](void* c, uint16_t id) { return static_cast<Explorer*>(c)->readSense(id); };
    env.executeAction = [](void* c, uint16_t id, int16_t, bool) { return static_cast<Explorer*>(c)->action(id); };
    model_.setEnv(env);
    monitor_.context = this;
    monitor_.onEvent = [](void* c, const MonitorEvent& e) { static_cast<Explorer*>(c)->event(e); };
    model_.attachMonitor(&monitor_);
    model_.setGlobalMonitorFlags(kAllEvents);
    for (size_t i = 0; i < results_.size(); ++i)
      if (results_[i].property.type == Property::DriveRunsWithin) {
        automata_.push_back(i);
        automatonReleasers_.push_back(releaserOf(*plan.find(results_[i].property.drive)));
      }
  }

  Exploration run() {
    const auto start = std::chrono::steady_clock::now();
    auto lastReport = start;
    executedEver_.assign(plan_.elements.size(), false);
    Key root = model_.snapshot().state;
    stateWords_ = root.size();
    root.resize(stateWords_ + automata_.size(), 0);
    states_ = StateSet(root.size());
    states_.insert(root, 0);
    bool full = false;
    size_t done = 0;
    // Breadth first: states [levelStart, levelEnd) are `level` cycles from
    // the start, and every path of `level` cycles has been checked once all
    // states of the levels before have been run from.
    size_t level = 0, levelEnd = 1;
    Key from;
    for (; done < states_.size() && !full; ++done) {
      if (done == levelEnd) {
        ++level;
        levelEnd = states_.size();
      }
      from.assign(states_.key(done), states_.key(done) + root.size());
      choices_.clear();
      do {
        runStep(from);
        ++cycles_;
        if (!afterStep(from, done)) {
          full = true;
          break;
        }
        if (options_.progress && (cycles_ & 255) == 0) {
          const auto now = std::chrono::steady_clock::now();
          if (now - lastReport >= std::chrono::milliseconds(250)) {
            lastReport = now;
            options_.progress({states_.size(), states_.size() - done, cycles_,
                               std::chrono::duration<double>(now - start).count()});
          }
        }
      } while (advance());
    }
    Exploration x;
    x.complete = !full;
    x.depthChecked = full ? level : 0;
    x.states = states_.size();
    x.cycles = cycles_;
    x.classes = classes_;
    for (size_t i = 0; i < results_.size(); ++i) {
      PropertyResult& r = results_[i];
      if (decided(r)) {
        r.path = pathTo(pending_[i].first);
        r.path.push_back(pending_[i].second);
        r.detail = "in cycle " + std::to_string(r.path.size()) + " " + r.detail;
        continue;
      }
      if (!x.complete) r.verdict = Verdict::Incomplete;
      else r.verdict = r.property.reachability() ? Verdict::Refuted : Verdict::Proved;
      if (x.complete && r.property.reachability())
        r.detail = "no reachable state runs " + label(r.property.element);
    }
    for (size_t i = 0; i < plan_.elements.size(); ++i)
      if (!executedEver_[i]) x.notSeen.push_back(plan_.elements[i].id());
    if (x.complete) x.neverRun = x.notSeen;
    x.results = results_;
    x.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return x;
  }

 private:
  // A branch point of one step.
  struct Choice {
    enum Type : uint8_t { Tick, Sense, Action } type = Tick;
    uint32_t id = 0;        // sense or action ID
    uint32_t pick = 0;      // the alternative taken
    uint32_t arity = 1;
    bool prunable = false;  // a sense a releaser reads first: equivalent classes are skipped
    std::vector<bool> tried;
    std::vector<int> readers;  // element indexes of the releasers that read it in this subtree
  };
  struct SenseNow {
    uint32_t id;
    int16_t value;
    int choice;  // its Choice, -1 for none
  };

  const PlanDesc& plan_;
  const ExploreOptions& options_;
  const Names& names_;
  model::Model model_;
  Monitor monitor_;
  std::vector<int> index_;  // element ID -> plan order index
  std::vector<PropertyResult> results_;
  std::vector<size_t> automata_;  // results_ indexes of DriveRunsWithin, in key order
  std::vector<Releaser> automatonReleasers_;  // their drives' releasers
  std::vector<Releaser> releasers_;           // per element in plan order (TR for none)
  std::map<uint32_t, std::vector<int16_t>> classes_;
  std::vector<uint32_t> propertySenses_;  // chosen before each cycle: a property reads them
  bool timers_ = false;
  size_t stateWords_ = 0;
  size_t cycles_ = 0;

  StateSet states_{1};
  Key next_;
  std::vector<bool> executedEver_;
  // Per decided property: the state its last cycle starts from, and that
  // cycle; the path is rebuilt at the end.
  std::map<size_t, std::pair<size_t, Step>> pending_;

  // The step being run.
  std::vector<Choice> choices_;
  size_t nextChoice_ = 0;
  bool tick_ = false;
  std::vector<SenseNow> senses_;
  std::vector<std::pair<uint32_t, Status>> actions_;
  std::vector<int> executed_;
  Status result_ = FAIL;
  bool actionError_ = false;
  size_t reads_ = 0, calls_ = 0;
  int depth_ = 0, maxDepth_ = 0;
  uint32_t firstError_ = 0;
  model::Model::Snapshot snap_, after_;

  void collectClasses() {
    std::map<uint32_t, std::set<int32_t>> points;
    for (const ElementDesc& e : plan_.elements) {
      if (!hasReleaser(e.kind)) continue;
      const Releaser r = releaserOf(e);
      if (!r.reads()) continue;
      std::set<int32_t>& p = points[r.sense];
      for (int64_t x : r.thresholds()) p.insert(clamp16(x));
    }
    std::set<uint32_t> chosenFirst;
    for (const PropertyResult& pr : results_) {
      const Property& p = pr.property;
      if (p.type == Property::ActionNeverWhile) {
        points[p.sense].insert(p.value);
        chosenFirst.insert(p.sense);
      }
      if (p.type == Property::DriveRunsWithin) {
        const Releaser r = releaserOf(*plan_.find(p.drive));
        if (r.reads()) {
          points[r.sense];  // its thresholds are there already
          chosenFirst.insert(r.sense);
        }
      }
    }
    for (const auto& [sense, p] : points) classes_[sense] = classesOf(p);
    propertySenses_.assign(chosenFirst.begin(), chosenFirst.end());
  }

  // --- the state key ---

  // Where each element's words start in Model::Snapshot::state (the layout
  // model.h documents), and what canonical() may forget.
  struct Word {
    size_t at;
    enum What { DriveLatch, CEState, CELatch, APEState } what;
    size_t parentWord = 0;  // CEState, APEState: the word of the parent's current
  };
  std::vector<Word> forgettable_;

  void layOut() {
    std::map<uint32_t, size_t> currentWord;
    size_t at = 0;
    std::vector<std::pair<const ElementDesc*, size_t>> starts;
    for (const ElementDesc& e : plan_.elements) {
      starts.push_back({&e, at});
      if (e.kind == Kind::Competence || e.kind == Kind::ActionPattern) currentWord[e.id()] = at;
      at += e.kind == Kind::Drive ? 6 : e.kind == Kind::CompetenceElement ? 3 : e.kind == Kind::Action ? 0 : 1;
    }
    for (const auto& [e, start] : starts) {
      if (hasReleaser(e->kind)) {
        // SPEC §3 step 6 reads the latch only for GT and LT, where it moves
        // the threshold by h or fh; §9 reads a drive's for its urgency.
        const Releaser r = releaserOf(*e);
        bool read = (r.comparator == CMP_GT || r.comparator == CMP_LT) && (r.h != 0 || r.fh != 0);
        if (e->kind == Kind::Drive)
          read = read || ((*e)[drive_field::rampInterval] != 0 && (*e)[drive_field::urgencyMultiplier] != 0);
        if (!read) forgettable_.push_back({start + (e->kind == Kind::Drive ? 5 : 2),
                                           e->kind == Kind::Drive ? Word::DriveLatch : Word::CELatch});
      }
      if (e->kind == Kind::CompetenceElement || e->kind == Kind::ActionPatternElement) {
        auto parent = currentWord.find(static_cast<uint32_t>((*e)[1]));
        if (parent != currentWord.end())
          forgettable_.push_back(
              {start, e->kind == Kind::CompetenceElement ? Word::CEState : Word::APEState, parent->second});
      }
    }
  }

  // The state as the decisions see it: what no decision will read is set to
  // a fixed value, so that states that differ only there are one state.
  // - A latch SPEC §3 and §9 never read (EQ, NE, TR, FL or no hysteresis).
  // - CE states SUCCEEDED, IN_PROGRESS, FAILED and ERRORED: §7 reads only
  //   NOT_TESTED and NOT_RELEASED.
  // - CE and APE states under a competence or pattern with no current: entry
  //   sets them all to NOT_TESTED before it reads one (§7, §8).
  void canonical(Key& k) const {
    for (const Word& w : forgettable_) {
      uint16_t& x = k[w.at];
      switch (w.what) {
        case Word::DriveLatch:
        case Word::CELatch: x = 0; break;
        case Word::CEState:
          if (k[w.parentWord] == 0) x = static_cast<uint16_t>(CEState::NotTested);
          else if (x != static_cast<uint16_t>(CEState::NotTested) && x != static_cast<uint16_t>(CEState::NotReleased))
            x = static_cast<uint16_t>(CEState::Succeeded);
          break;
        case Word::APEState:
          if (k[w.parentWord] == 0) x = static_cast<uint16_t>(APEState::NotTested);
          break;
      }
    }
  }

  const std::vector<int16_t>& classes(uint32_t sense) {
    auto it = classes_.find(sense);
    if (it == classes_.end()) it = classes_.emplace(sense, std::vector<int16_t>{0}).first;  // only bad comparators
    return it->second;
  }

  // The next choice of this step: the one the choice vector holds, or a new
  // branch point taking its first alternative.
  uint32_t consult(Choice::Type type, uint32_t id, size_t arity, bool prunable) {
    if (nextChoice_ < choices_.size()) {
      // The same choices so far, the same run so far: the model is
      // deterministic, so the run asks the same question here.
      const Choice& c = choices_[nextChoice_++];
      if (c.type != type || c.id != id) throw std::logic_error("explore: a re-run took another path");
      return c.pick;
    }
    Choice c;
    c.type = type;
    c.id = id;
    c.arity = static_cast<uint32_t>(arity);
    c.prunable = prunable;
    if (prunable) c.tried.assign(arity, false);
    choices_.push_back(std::move(c));
    ++nextChoice_;
    return 0;
  }

  int16_t readSense(uint16_t id) {
    ++reads_;
    for (const SenseNow& s : senses_)
      if (s.id == id) return s.value;
    const std::vector<int16_t>& v = classes(id);
    const int position = static_cast<int>(nextChoice_);
    const int16_t value = v[consult(Choice::Sense, id, v.size(), true)];
    senses_.push_back({id, value, position});
    return value;
  }

  Status action(uint16_t id) {
    ++calls_;
    Status s = SUCCESS;
    bool found = false;
    for (const auto& a : actions_)
      if (a.first == id) s = a.second, found = true;
    if (!found) {
      s = kOutcomes[consult(Choice::Action, id, 4, false)];
      actions_.push_back({id, s});
    }
    if (statusOf(s) == ERROR) actionError_ = true;
    return s;
  }

  void event(const MonitorEvent& e) {
    const bool nests = e.kind == Kind::Competence || e.kind == Kind::ActionPattern;
    switch (e.event) {
      case Event::Executed:
        executed_.push_back(index_[e.id]);
        if (nests) maxDepth_ = std::max(maxDepth_, ++depth_);
        break;
      case Event::Sense: {
        for (const SenseNow& s : senses_)
          if (s.id == e.senseID && s.choice >= 0) {
            std::vector<int>& readers = choices_[static_cast<size_t>(s.choice)].readers;
            const int who = index_[e.id];
            if (std::find(readers.begin(), readers.end(), who) == readers.end()) readers.push_back(who);
          }
        break;
      }
      default:
        if (e.event == Event::Error && e.kind != Kind::Action && firstError_ == 0) firstError_ = e.id;
        if (nests) --depth_;
        break;
    }
  }

  void runStep(const Key& from) {
    snap_.state.assign(from.begin(), from.begin() + static_cast<long>(stateWords_));
    model_.restore(snap_);
    nextChoice_ = 0;
    senses_.clear();
    actions_.clear();
    executed_.clear();
    actionError_ = false;
    reads_ = calls_ = 0;
    depth_ = maxDepth_ = 0;
    firstError_ = 0;
    tick_ = timers_ && consult(Choice::Tick, 0, 2, false) == 1;
    if (tick_) model_.processTimers(1);
    for (uint32_t s : propertySenses_) {
      const std::vector<int16_t>& v = classes(s);
      senses_.push_back({s, v[consult(Choice::Sense, s, v.size(), false)], -1});
    }
    result_ = model_.runPlan();
  }

  // The next combination of choices, depth first; false when every one has
  // been run.
  bool advance() {
    while (!choices_.empty()) {
      Choice& c = choices_.back();
      if (c.prunable && options_.pruneClasses) {
        // Every class no reader tells apart from the one just run ran alike.
        const std::vector<int16_t>& v = classes(c.id);
        auto alike = [&](int16_t a, int16_t b) {
          for (int r : c.readers) {
            const Releaser& rel = releasers_[static_cast<size_t>(r)];
            if (rel.signature(a) != rel.signature(b)) return false;
          }
          return true;
        };
        for (size_t j = 0; j < c.arity; ++j)
          if (!c.tried[j] && (j == c.pick || alike(v[j], v[c.pick]))) c.tried[j] = true;
        for (size_t j = 0; j < c.arity; ++j)
          if (!c.tried[j]) {
            c.pick = static_cast<uint32_t>(j);
            return true;
          }
      } else if (c.pick + 1u < c.arity) {
        ++c.pick;
        return true;
      }
      choices_.pop_back();
    }
    return false;
  }

  bool ran(int elementIndex) const {
    return std::find(executed_.begin(), executed_.end(), elementIndex) != executed_.end();
  }
  int16_t senseNow(uint32_t id) const {
    for (const SenseNow& s : senses_)
      if (s.id == id) return s.value;
    return 0;
  }
  static bool decided(const PropertyResult& r) { return r.verdict != Verdict::Incomplete; }
  std::string label(uint32_t id) const {
    const ElementDesc* e = plan_.find(id);
    return std::string(e ? kindShort(e->kind) : "element") + " " + names_.element(id);
  }

  Step currentStep() const {
    Step s;
    s.tick = tick_;
    for (const SenseNow& x : senses_) s.senses.push_back({x.id, x.value});
    s.actions = actions_;
    return s;
  }
  // The steps from the initial state to state n: each found again by
  // running its parent's step every way until one gives its key.
  std::vector<Step> pathTo(size_t n) {
    std::vector<size_t> chain;
    for (; n != 0; n = states_.parent(n)) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    std::vector<Step> path;
    size_t parent = 0;
    Key from, next, want;
    for (size_t child : chain) {
      from.assign(states_.key(parent), states_.key(parent) + states_.wordsPerKey());
      want.assign(states_.key(child), states_.key(child) + states_.wordsPerKey());
      choices_.clear();
      do {
        runStep(from);
        successor(from, next);
        if (next == want) break;
      } while (advance());
      path.push_back(currentStep());
      parent = child;
    }
    return path;
  }

  void conclude(size_t i, Verdict v, size_t from, std::string detail, uint32_t element = 0) {
    PropertyResult& r = results_[i];
    r.verdict = v;
    r.detail = std::move(detail);
    r.element = element;
    pending_[i] = {from, currentStep()};
  }

  // The key of the state the step just run ends in: the model's state as the
  // decisions see it, then each automaton's count of cycles in a row in
  // which its drive's releaser held and the drive did not run (at most N).
  void successor(const Key& from, Key& next) {
    model_.snapshot(after_);
    next.assign(after_.state.begin(), after_.state.end());
    if (options_.canonicalStates) canonical(next);
    next.resize(stateWords_ + automata_.size(), 0);
    for (size_t a = 0; a < automata_.size(); ++a) {
      const Property& p = results_[automata_[a]].property;
      const Releaser& rel = automatonReleasers_[a];
      const bool held = rel.holds(senseNow(rel.sense)) && !ran(index_[p.drive]);
      next[stateWords_ + a] = held ? static_cast<uint16_t>(std::min<uint32_t>(from[stateWords_ + a] + 1u, p.cycles)) : 0;
    }
  }

  // Checks the step just run from state `node` against every property and
  // keeps the state it ends in; false when the state limit is reached.
  bool afterStep(const Key& from, size_t node) {
    for (int i : executed_) executedEver_[static_cast<size_t>(i)] = true;
    successor(from, next_);
    for (size_t i = 0; i < results_.size(); ++i) {
      const PropertyResult& r = results_[i];
      if (decided(r)) continue;
      const Property& p = r.property;
      switch (p.type) {
        case Property::NoPlannerError:
          if (statusOf(result_) == ERROR && !actionError_)
            conclude(i, Verdict::Refuted, node,
                     "the plan returns ERROR and no action returned ERROR" +
                         (firstError_ ? " (the error starts at " + label(firstError_) + ")"
                                      : std::string()),
                     firstError_);
          break;
        case Property::SenseReadBound:
          if (reads_ > p.bound) conclude(i, Verdict::Refuted, node, "the plan reads " + std::to_string(reads_) + " senses");
          break;
        case Property::ActionCallBound:
          if (calls_ > p.bound) conclude(i, Verdict::Refuted, node, "the plan calls " + std::to_string(calls_) + " actions");
          break;
        case Property::NestingBound:
          if (static_cast<size_t>(maxDepth_) > p.bound)
            conclude(i, Verdict::Refuted, node,
                     "the plan nests " + std::to_string(maxDepth_) + " competences and patterns");
          break;
        case Property::CanRun:
          if (ran(index_[p.element])) conclude(i, Verdict::Proved, node, label(p.element) + " runs", p.element);
          break;
        case Property::ActionNeverWhile:
          for (uint32_t a : p.actions)
            if (ran(index_[a]) && compare(senseNow(p.sense), p.op, p.value)) {
              conclude(i, Verdict::Refuted, node,
                       label(a) + " runs while sense " + names_.sense(p.sense) + " = " +
                           std::to_string(senseNow(p.sense)),
                       a);
              break;
            }
          break;
        case Property::DriveRunsWithin:
          for (size_t a = 0; a < automata_.size(); ++a)
            if (automata_[a] == i && next_[stateWords_ + a] >= p.cycles)
              conclude(i, Verdict::Refuted, node,
                       "its releaser has held for " + std::to_string(p.cycles) +
                           " cycles in a row and the drive has not run",
                       p.drive);
          break;
      }
    }
    if (states_.contains(next_)) return true;
    if (states_.size() >= options_.maxStates) return false;
    states_.insert(next_, static_cast<uint32_t>(node));
    return true;
  }
};

}  // namespace

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Proved: return "proved";
    case Verdict::Refuted: return "refuted";
    case Verdict::Incomplete: return "incomplete";
  }
  return "?";
}

bool parseProperty(const std::string& text, const PlanDesc& plan, const Names& names, Property& out,
                   std::string& error) {
  return PropertyParser(text, plan, names).parse(out, error);
}

std::vector<Property> builtInProperties(const PlanDesc& plan) {
  const PlanBounds b = planBounds(plan);
  std::vector<Property> v(4);
  v[0].type = Property::NoPlannerError;
  v[0].text = "no ERROR from the planner's own logic";
  v[0].slug = "no-planner-error";
  v[1].type = Property::SenseReadBound;
  v[1].bound = b.senseReads;
  v[1].text = "no cycle reads more than " + std::to_string(b.senseReads) + " senses (part 3 bound)";
  v[1].slug = "sense-read-bound";
  v[2].type = Property::ActionCallBound;
  v[2].bound = b.actionCalls;
  v[2].text = "no cycle calls more than " + std::to_string(b.actionCalls) + " action" +
              (b.actionCalls == 1 ? "" : "s") + " (part 3 bound)";
  v[2].slug = "action-call-bound";
  v[3].type = Property::NestingBound;
  v[3].bound = b.nesting;
  v[3].text = "no cycle nests more than " + std::to_string(b.nesting) + " competences and patterns (part 3 bound)";
  v[3].slug = "nesting-bound";
  return v;
}

Exploration explore(const PlanDesc& plan, const std::vector<Property>& user, const ExploreOptions& options,
                    const Names& names) {
  std::vector<Property> all = builtInProperties(plan);
  all.insert(all.end(), user.begin(), user.end());
  return Explorer(plan, all, options, names).run();
}

std::string pathScenario(const PropertyResult& r, const std::string& planFile) {
  std::ostringstream s;
  const bool witness = r.verdict == Verdict::Proved;
  s << "# instinct check --explore: " << (witness ? "witness for" : "counterexample to") << " \"" << r.property.text
    << "\"\n";
  s << "# plan: " << planFile << "\n";
  s << "# " << r.path.size() << " cycle" << (r.path.size() == 1 ? "" : "s") << "; " << r.detail << "\n";
  s << "# replay: instinct run PLAN --scenario THIS [--engine core|model]\n";
  std::map<uint32_t, int16_t> senses;   // the world so far: 0 ...
  std::map<uint32_t, Status> actions;   // ... and SUCCESS until set
  size_t n = 0;
  for (const Step& step : r.path) {
    ++n;
    s << "# step " << n << "\n";
    for (const auto& [id, v] : step.senses) {
      const int16_t before = senses.count(id) ? senses[id] : 0;
      if (before != v) s << "sense " << id << " " << v << "\n";
      senses[id] = v;
    }
    for (const auto& [id, st] : step.actions) {
      const Status before = actions.count(id) ? actions[id] : SUCCESS;
      if (before != st) s << "action " << id << " " << statusLetter(st) << "\n";
      actions[id] = st;
    }
    if (step.tick) s << "timers 1\n";
    s << "cycle 1\n";
  }
  return s.str();
}

// --- instinct check --explore ------------------------------------------------

namespace {

template <class Id>
bool loadPlan(const ExploreRequest& rq, PlanDesc& plan, Names& names) {
  HostPlanner<Id> p;
  Diagnostics diags;
  if (!p.loadText(rq.planText, rq.planFile, rq.lenient, diags)) return false;
  plan = p.desc();
  names = p.names();
  return true;
}

}  // namespace

ExploreReport explorePlan(const ExploreRequest& rq) {
  ExploreReport out;
  PlanDesc plan;
  Names names;
  const bool loaded = rq.idBits == 16 ? loadPlan<uint16_t>(rq, plan, names) : loadPlan<uint8_t>(rq, plan, names);
  if (!loaded) return out;  // part 1 reports why
  if (!rq.namesFile.empty()) {
    std::istringstream in(rq.namesText);
    int n = 0;
    for (std::string line; std::getline(in, line);) {
      std::string error;
      parseNamesLine(line, rq.idBits, names, ++n, error);  // part 1 reports a bad line
    }
  }
  std::vector<std::string> lines;
  {
    std::istringstream in(rq.planText);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto finding = [&](const char* rule, uint32_t element, std::string message, std::string fix) -> Finding& {
    Finding f;
    f.rule = rule;
    f.severity = findCheckRule(rule) ? findCheckRule(rule)->severity : Severity::Error;
    f.file = rq.planFile;
    if (const ElementDesc* e = element ? plan.find(element) : nullptr) {
      f.line = e->line;
      if (e->line >= 1 && static_cast<size_t>(e->line) <= lines.size())
        f.column = commandFieldColumn(lines[static_cast<size_t>(e->line - 1)], 0);
      f.element = element;
      auto it = names.elements.find(element);
      if (it != names.elements.end()) f.elementName = it->second;
      message = std::string(kindShort(e->kind)) + " " + names.element(element) + ": " + message;
    }
    f.message = std::move(message);
    f.fix = std::move(fix);
    out.findings.push_back(std::move(f));
    return out.findings.back();
  };

  std::vector<Property> user;
  for (const std::string& text : rq.properties) {
    Property p;
    std::string error;
    if (parseProperty(text, plan, names, p, error)) {
      user.push_back(p);
    } else {
      finding("E304", 0, error, "write one of the forms `instinct check --help` lists").file = "--property";
    }
  }
  if (!out.findings.empty()) return out;

  out.ran = true;
  out.exploration = explore(plan, user, rq.options, names);
  Exploration& x = out.exploration;
  std::vector<std::string> open;
  for (PropertyResult& r : x.results) {
    if (!r.path.empty() && !rq.counterexampleDir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(rq.counterexampleDir, ec);
      const std::string file = (std::filesystem::path(rq.counterexampleDir) / (r.property.slug + ".scn")).string();
      std::ofstream f(file, std::ios::binary);
      f << pathScenario(r, rq.planFile);
      if (f) r.scenarioFile = file;
    }
    if (r.verdict == Verdict::Incomplete) open.push_back("\"" + r.property.text + "\"");
    if (r.verdict != Verdict::Refuted) continue;
    const std::string where =
        r.path.empty() ? std::string()
                       : "; counterexample: " + std::to_string(r.path.size()) + " cycle" +
                             (r.path.size() == 1 ? "" : "s") +
                             (r.scenarioFile.empty() ? std::string() : " in " + r.scenarioFile);
    switch (r.property.type) {
      case Property::NoPlannerError:
        finding("E301", r.element, "a reachable plan cycle returns ERROR from the planner's own logic: " + r.detail + where,
                "see the quirks of SPEC §7 and §8 (an action pattern whose first APE has the largest order)");
        break;
      case Property::SenseReadBound:
      case Property::ActionCallBound:
      case Property::NestingBound:
        finding("E302", 0, "\"" + r.property.text + "\" is refuted: " + r.detail + where,
                "report it: planBounds is meant to hold for any world");
        break;
      default:
        finding("E303", r.property.type == Property::CanRun ? r.property.element : r.element,
                "\"" + r.property.text + "\" is refuted: " + r.detail + where,
                r.path.empty() ? "see the W301 findings for what never runs" : "replay the counterexample with instinct run");
        break;
    }
  }
  if (!x.complete)
    finding("W302", 0,
            "the exploration stopped at its limit of " + std::to_string(rq.options.maxStates) + " states (" +
                std::to_string(x.cycles) + " cycles run); no element is proved dead" +
                (open.empty() ? std::string() : ", and these are open: " + [&] {
                  std::string s;
                  for (size_t i = 0; i < open.size(); ++i) s += (i ? ", " : "") + open[i];
                  return s;
                }()),
            "raise --max-states");
  for (uint32_t id : x.neverRun)
    finding("W301", id,
            "no reachable state runs it: the exploration of all " + std::to_string(x.states) +
                " reachable states never executes it (without host priority commands)",
            "see its part 2 findings for why, or remove it");
  std::stable_sort(out.findings.begin(), out.findings.end(), [](const Finding& a, const Finding& b) {
    return std::tie(a.line, a.rule) < std::tie(b.line, b.rule);
  });
  return out;
}

}  // namespace instinct::host
