// The planner a robot holds: a plan built in RAM by the text commands, its
// runtime state and the engine, all in memory the caller provides.
//
// Usage: fill a PlannerConfig (buffer, callbacks), construct a Planner, feed
// it commands (commands.h) or call reserve()/add() directly, then call
// runPlan() and processTimers(). The plan is checked (SPEC §12) and linked
// before the first cycle after any change; a plan that is not well formed is
// never run.
#pragma once
#include "access.h"
#include "engine.h"

namespace instinct {

// Why a command or an add was refused. None means accepted.
enum class Refusal : uint8_t {
  None,
  UnknownCommand,
  MissingField,
  ExtraField,
  NotANumber,
  OutOfRange,
  DuplicateId,
  NoRoom,
  NotFound,
  ReadOnly,
};

template <class Id>
struct PlannerConfig {
  // Memory for the plan and its runtime state. `R I` needs
  // Planner::bytesFor(counts) of it; with `reserve` set, R I asks it for that
  // many bytes instead (return null to refuse; the old memory may be reused
  // once a new block is returned, because R I clears the plan).
  uint8_t* buffer = nullptr;
  size_t bufferSize = 0;
  uint8_t* (*reserve)(void* context, size_t bytes) = nullptr;
  void* context = nullptr;
  // Optional ID directory, IdTraits<Id>::kMax + 1 entries each, zeroed: makes
  // lookups by ID constant-time (hosts with large plans). Without it, lookups
  // scan the plan, which is fine for robot-sized plans.
  uint8_t* idKind = nullptr;  // kind + 1 of the element with that ID, 0 = none
  Id* idIndex = nullptr;
  Env env;
  ProblemSink problems;
};

template <class Id>
class Planner {
 public:
  using IdType = Id;
  using Traits = IdTraits<Id>;
  using View = PlanView<Id, RamMem>;
  static constexpr Id kMax = Traits::kMax;

  explicit Planner(const PlannerConfig<Id>& config) : cfg_(config), engine_(&view_, &rt_, &cfg_.env) {}
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // Bytes of buffer needed to reserve the given capacities.
  static size_t bytesFor(const Counts<Id>& cap) {
    return recordBytes(cap) + Runtime<Id>::bytesFor(cap);
  }
  static size_t recordBytes(const Counts<Id>& cap) {
    size_t n = 0;
    for (uint8_t k = 0; k < kKinds; ++k) n += static_cast<size_t>(cap.n[k]) * RecordSize<Id>::of(static_cast<Kind>(k));
    return alignUp(n, 2 * sizeof(void*));
  }

  // R I: clear the plan and reserve room for cap elements of each kind.
  // Refused with NoRoom, the plan unchanged, when the memory is too small.
  Refusal reserve(const Counts<Id>& cap) {
    const size_t need = bytesFor(cap);
    uint8_t* buf = cfg_.buffer;
    size_t size = cfg_.bufferSize;
    if (cfg_.reserve) {
      buf = cfg_.reserve(cfg_.context, need);
      size = buf ? need : 0;
    }
    if (!buf || need > size) return Refusal::NoRoom;
    clear();
    cap_ = cap;
    size_t at = 0;
    for (uint8_t k = 0; k < kKinds; ++k) {
      view_.base[k] = buf + at;
      at += static_cast<size_t>(cap.n[k]) * RecordSize<Id>::of(static_cast<Kind>(k));
    }
    rt_.carve(cap, buf + recordBytes(cap));
#if INSTINCT_MONITOR
    rt_.clearMonitorFlags(cap);
#endif
    return Refusal::None;
  }

  // R C: clear the plan and its room. Global monitor flags stay.
  void clear() {
    if (cfg_.idKind)
      for (uint8_t k = 0; k < kKinds; ++k)
        for (Id i = 0; i < view_.count.n[k]; ++i) cfg_.idKind[view_.idOf(static_cast<Kind>(k), i)] = 0;
    for (uint8_t k = 0; k < kKinds; ++k) {
      view_.count.n[k] = 0;
      cap_.n[k] = 0;
    }
#if INSTINCT_MONITOR
    rt_.flaggedElements = 0;
#endif
    linked_ = false;
    changed_ = true;
  }

  // A D/C/A/P/E/L: add one element (fields in command order, already range
  // checked by the parser, see fieldFits). Refused, the plan unchanged, when
  // the ID is taken or no room is left for that kind.
  Refusal add(const ElementFields& e) {
    const uint8_t k = kindIndex(e.kind);
    if (view_.count.n[k] >= cap_.n[k]) return Refusal::NoRoom;
    Kind ok = Kind::Action;
    Id oi = 0;
    if (find(static_cast<Id>(e.f[0]), ok, oi)) return Refusal::DuplicateId;
    if (linked_) unlink();
    const Id index = view_.count.n[k];
    uint8_t* p = const_cast<uint8_t*>(view_.record(e.kind, index));
    const char* spec = fieldSpec(e.kind);
    for (uint8_t i = 0; i < e.n; ++i) {
      const uint8_t w = fieldWidth<Id>(static_cast<char>(flashByte(spec + i)));
      p[0] = static_cast<uint8_t>(e.f[i]);
      if (w == 2) p[1] = static_cast<uint8_t>(e.f[i] >> 8);
      p += w;
    }
    if (e.kind == Kind::Competence || e.kind == Kind::ActionPattern)
      for (uint8_t i = 0; i < sizeof(Id); ++i) *p++ = 0;  // `first`, set by link
#if INSTINCT_MONITOR
    rt_.monitorFlags[k][index] = 0;
#endif
#if INSTINCT_COUNTERS
    rt_.counters[k][index] = ElementCounters{0, 0};  // D C before the first check
#endif
    ++view_.count.n[k];
    if (cfg_.idKind) {
      cfg_.idKind[e.f[0]] = static_cast<uint8_t>(k + 1);
      cfg_.idIndex[e.f[0]] = index;
    }
    changed_ = true;
    return Refusal::None;
  }

  bool find(Id id, Kind& kind, Id& index) const {
    if (cfg_.idKind) {
      if (!cfg_.idKind[id]) return false;
      kind = static_cast<Kind>(cfg_.idKind[id] - 1);
      index = cfg_.idIndex[id];
      return true;
    }
    return findElement(view_, id, kind, index);
  }

  void describe(Kind k, Id index, ElementFields& out) const { describeElement(view_, k, index, linked_, out); }
  Id highestId() const { return highestElementId(view_); }
  const Counts<Id>& counts() const { return view_.count; }
  const Counts<Id>& capacity() const { return cap_; }
  // Bytes the plan and its runtime state take for the elements it holds.
  size_t bytesUsed() const { return bytesFor(view_.count); }
  uint16_t planId() const { return planId_; }
  void setPlanId(uint16_t id) { planId_ = id; }
  bool readOnly() const { return false; }

#if INSTINCT_COUNTERS
  ElementCounters counters(Kind k, Id index) const { return rt_.counters[kindIndex(k)][index]; }
#endif
#if INSTINCT_MONITOR
  void setMonitorFlags(Kind k, Id index, uint8_t flags) { rt_.setMonitorFlags(k, index, flags); }
  uint8_t monitorFlags(Kind k, Id index) const { return rt_.monitorFlags[kindIndex(k)][index]; }
  void setGlobalMonitorFlags(uint8_t flags) { rt_.globalFlags = flags; }
  uint8_t globalMonitorFlags() const { return rt_.globalFlags; }
#endif
  void attachMonitor(const Monitor* m) { engine_.attachMonitor(m); }
  void setEnv(const Env& env) { cfg_.env = env; }
  void setProblemSink(const ProblemSink& sink) { cfg_.problems = sink; }

  // Checks SPEC §12 and links the plan if anything changed since the last
  // check, reporting each problem to config.problems. True when well formed
  // (the runtime state is then reset to its initial values).
  bool check() {
    if (!changed_) return wellFormed_;
    changed_ = false;
    wellFormed_ = false;
    if (linked_) unlink();
    if (!checkReferences()) return false;
    toLinked();
    depth_ = peelPlan(view_, rt_, cfg_.problems);
    if (!depth_) {
      unlink();
      return false;
    }
    rt_.reset(view_);
    wellFormed_ = true;
    return true;
  }

  // One plan cycle (SPEC §4). ERROR without running anything when the plan
  // is not well formed.
  Status runPlan() { return check() ? engine_.runPlan() : ERROR; }
  void processTimers(uint16_t t) {
    if (check()) engine_.processTimers(t);
  }

  // 1 + the most patterns and competences on one path from a drive; 0 until
  // the plan has been checked well formed.
  Id nestingLevels() const { return wellFormed_ ? depth_ : 0; }
  bool linked() const { return linked_; }

  // State inspection, by kind-local index (see find()). Valid once check()
  // returned true.
  const View& view() const { return view_; }
  const Runtime<Id>& runtime() const { return rt_; }
  Engine<Id, RamMem>& engine() { return engine_; }

 private:
  PlannerConfig<Id> cfg_;
  View view_;
  Runtime<Id> rt_;
  Engine<Id, RamMem> engine_;
  Counts<Id> cap_ = {};
  uint16_t planId_ = 0;
  Id depth_ = 0;
  bool linked_ = false;
  bool changed_ = true;
  bool wellFormed_ = false;

  uint8_t* rec(Kind k, Id i) { return const_cast<uint8_t*>(view_.record(k, i)); }
  // Field at byte offset `off` of a record, ID wide.
  Id getId(Kind k, Id i, uint8_t off) const {
    return static_cast<Id>(sizeof(Id) == 1 ? view_.record(k, i)[off] : RamMem::u16(view_.record(k, i) + off));
  }
  void setId(Kind k, Id i, uint8_t off, Id v) {
    uint8_t* p = rec(k, i) + off;
    p[0] = static_cast<uint8_t>(v);
    if (sizeof(Id) == 2) p[1] = static_cast<uint8_t>(v >> 8);
  }
  static constexpr uint8_t kParentOff = sizeof(Id);      // CE and APE
  static constexpr uint8_t kChildOff = 2 * sizeof(Id);   // CE and APE
  static constexpr uint8_t kDriveChildOff = sizeof(Id);  // Drive
  static constexpr uint8_t kSortKeyOff = 3 * sizeof(Id);  // CE priority, APE order

  uint8_t childOffset(Kind k) const { return k == Kind::Drive ? kDriveChildOff : kChildOff; }

  bool checkReferences() {
    bool ok = true;
    auto problem = [&](ProblemCode c, Kind k, Id i, uint8_t field, uint16_t ref) {
      cfg_.problems(Problem{c, k, view_.idOf(k, i), field, ref});
      ok = false;
    };
    if (view_.n(Kind::Drive) == 0) {
      cfg_.problems(Problem{ProblemCode::NoDrive, Kind::Drive, 0, 0, 0});
      ok = false;
    }
    Id* childrenOfC = rt_.competenceCurrent;  // scratch: children per parent
    Id* childrenOfP = rt_.patternCurrent;
    for (Id i = 0; i < view_.n(Kind::Competence); ++i) childrenOfC[i] = 0;
    for (Id i = 0; i < view_.n(Kind::ActionPattern); ++i) childrenOfP[i] = 0;
    const Kind withChild[3] = {Kind::Drive, Kind::CompetenceElement, Kind::ActionPatternElement};
    for (Kind k : withChild) {
      for (Id i = 0; i < view_.n(k); ++i) {
        const Id child = getId(k, i, childOffset(k));
        Kind ck = Kind::Action;
        Id ci = 0;
        if (!find(child, ck, ci))
          problem(ProblemCode::MissingChild, k, i, k == Kind::Drive ? 2 : 3, child);
        else if (ck != Kind::Action && ck != Kind::ActionPattern && ck != Kind::Competence)
          problem(ProblemCode::WrongChildKind, k, i, k == Kind::Drive ? 2 : 3, child);
        if (k == Kind::Drive) continue;
        const Kind want = k == Kind::CompetenceElement ? Kind::Competence : Kind::ActionPattern;
        const Id parent = getId(k, i, kParentOff);
        Kind pk = Kind::Action;
        Id pi = 0;
        if (!find(parent, pk, pi))
          problem(ProblemCode::MissingParent, k, i, 2, parent);
        else if (pk != want)
          problem(ProblemCode::WrongParentKind, k, i, 2, parent);
        else
          ++(want == Kind::Competence ? childrenOfC : childrenOfP)[pi];
      }
    }
    for (Id i = 0; i < view_.n(Kind::Competence); ++i)
      if (!childrenOfC[i]) problem(ProblemCode::EmptyCompetence, Kind::Competence, i, 0, 0);
    for (Id i = 0; i < view_.n(Kind::ActionPattern); ++i)
      if (!childrenOfP[i]) problem(ProblemCode::EmptyPattern, Kind::ActionPattern, i, 0, 0);
    return ok;
  }

  // Build form -> linked form (plan.h). References are known to resolve.
  void toLinked() {
    Kind k = Kind::Action;
    Id i = 0;
    const Kind parentKinds[2][2] = {{Kind::CompetenceElement, Kind::Competence},
                                    {Kind::ActionPatternElement, Kind::ActionPattern}};
    for (const auto& pk : parentKinds) {
      for (Id e = 0; e < view_.n(pk[0]); ++e) {
        find(getId(pk[0], e, kParentOff), k, i);
        setId(pk[0], e, kParentOff, i);
      }
      groupChildren(pk[0], pk[1]);
    }
    const Kind withChild[3] = {Kind::Drive, Kind::CompetenceElement, Kind::ActionPatternElement};
    for (Kind ek : withChild)
      for (Id e = 0; e < view_.n(ek); ++e) {
        find(getId(ek, e, childOffset(ek)), k, i);
        setId(ek, e, childOffset(ek), view_.handleOf(k, i));
      }
    linked_ = true;
  }

  // Linked form -> build form.
  void unlink() {
    const Kind withChild[3] = {Kind::Drive, Kind::CompetenceElement, Kind::ActionPatternElement};
    for (Kind ek : withChild)
      for (Id e = 0; e < view_.n(ek); ++e) {
        const Id h = getId(ek, e, childOffset(ek));
        setId(ek, e, childOffset(ek), view_.idOf(view_.childKind(h), view_.childIndex(h)));
        if (ek == Kind::Drive) continue;
        const Kind pk = ek == Kind::CompetenceElement ? Kind::Competence : Kind::ActionPattern;
        setId(ek, e, kParentOff, view_.idOf(pk, getId(ek, e, kParentOff)));
      }
    linked_ = false;
  }

  // Stable sort of CE (APE) records by parent index, then priority
  // descending (order ascending); plan order survives for equal keys. Then
  // each parent's `first`. Monitor flags move with their records.
  void groupChildren(Kind ek, Kind pk) {
    const Id n = view_.n(ek);
    const uint8_t size = RecordSize<Id>::of(ek);
    const bool descending = ek == Kind::CompetenceElement;
    auto before = [&](Id a, Id b) {  // strictly before
      const Id pa = getId(ek, a, kParentOff), pb = getId(ek, b, kParentOff);
      if (pa != pb) return pa < pb;
      const Id ka = getId(ek, a, kSortKeyOff), kb = getId(ek, b, kSortKeyOff);
      return descending ? ka > kb : ka < kb;
    };
    uint8_t tmp[32];  // larger than any record
    for (Id i = 1; i < n; ++i) {
      Id j = i;
      while (j > 0 && before(i, static_cast<Id>(j - 1))) --j;
      if (j == i) continue;
      copyBytes(tmp, rec(ek, i), size);
      for (Id m = i; m > j; --m) copyBytes(rec(ek, m), rec(ek, static_cast<Id>(m - 1)), size);
      copyBytes(rec(ek, j), tmp, size);
#if INSTINCT_MONITOR
      uint8_t* flags = rt_.monitorFlags[kindIndex(ek)];
      const uint8_t f = flags[i];
      for (Id m = i; m > j; --m) flags[m] = flags[m - 1];
      flags[j] = f;
#endif
    }
    for (Id e = n; e > 0; --e) setId(pk, getId(ek, static_cast<Id>(e - 1), kParentOff), sizeof(Id) + (pk == Kind::Competence), static_cast<Id>(e - 1));
    if (cfg_.idKind)
      for (Id e = 0; e < n; ++e) cfg_.idIndex[view_.idOf(ek, e)] = e;
  }
  static void copyBytes(uint8_t* to, const uint8_t* from, uint8_t n) {
    for (uint8_t i = 0; i < n; ++i) to[i] = from[i];
  }
};

}  // namespace instinct
