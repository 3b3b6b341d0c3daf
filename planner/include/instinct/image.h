// A linked plan as a compact binary image, for flash (PROGMEM) or EEPROM,
// and a planner that runs such an image with only its runtime state in RAM.
//
// Layout (little-endian): 'I' 'P', format version, ID width in bytes, six
// 16-bit element counts in Kind order, the 16-bit plan ID, then each kind's
// records in Kind order, in linked form, then the nodes' firsts (plan.h).
#pragma once
#include "planner.h"

namespace instinct {

constexpr uint8_t kImageVersion = 2;
constexpr size_t kImageHeaderBytes = 18;

template <class Id>
size_t imageBytes(const Counts<Id>& c) {
  size_t n = kImageHeaderBytes;
  for (uint8_t k = 0; k < kKinds; ++k) n += static_cast<size_t>(c.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
  return n + (static_cast<size_t>(c[Kind::ActionPattern]) + c[Kind::Competence]) * sizeof(Id);
}

// Writes the image of a well-formed plan. Returns the bytes written, 0 when
// the plan is not well formed or `size` is too small.
template <class Id>
size_t writeImage(Planner<Id>& p, uint8_t* out, size_t size) {
  if (!p.check()) return 0;
  const Counts<Id>& c = p.counts();
  const size_t need = imageBytes(c);
  if (size < need) return 0;
  size_t at = 0;
  out[at++] = 'I';
  out[at++] = 'P';
  out[at++] = kImageVersion;
  out[at++] = sizeof(Id);
  for (uint8_t k = 0; k < kKinds; ++k) {
    out[at++] = static_cast<uint8_t>(c.n[k]);
    out[at++] = static_cast<uint8_t>(c.n[k] >> 8);
  }
  out[at++] = static_cast<uint8_t>(p.planId());
  out[at++] = static_cast<uint8_t>(p.planId() >> 8);
  for (uint8_t k = 0; k < kKinds; ++k) {
    const size_t n = static_cast<size_t>(c.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
    const uint8_t* from = p.view().base[k];
    for (size_t i = 0; i < n; ++i) out[at++] = from[i];
  }
  const size_t firsts = p.view().nodes() * sizeof(Id);
  for (size_t i = 0; i < firsts; ++i) out[at++] = p.view().first[i];
  return at;
}

template <class Id, class Mem = PgmMem>
class ImagePlanner {
 public:
  using IdType = Id;
  using View = PlanView<Id, Mem>;
  static constexpr Id kMax = IdTraits<Id>::kMax;

  explicit ImagePlanner(const Env& env) : engine_(env) {}
  ImagePlanner(const ImagePlanner&) = delete;
  ImagePlanner& operator=(const ImagePlanner&) = delete;

  // Reads the counts of an image header (in Mem's address space); false
  // when it is not an image for this ID width.
  static bool imageCounts(const uint8_t* image, size_t size, Counts<Id>& c) {
    if (size < kImageHeaderBytes || Mem::u8(image) != 'I' || Mem::u8(image + 1) != 'P' ||
        Mem::u8(image + 2) != kImageVersion || Mem::u8(image + 3) != sizeof(Id))
      return false;
    for (uint8_t k = 0; k < kKinds; ++k) {
      const uint16_t n = Mem::u16(image + 4 + 2 * k);
      if (n > kMax) return false;
      c.n[k] = static_cast<Id>(n);
    }
    return imageBytes(c) <= size;
  }
  // RAM the runtime state of an image needs.
  static size_t runtimeBytesFor(const uint8_t* image, size_t size) {
    Counts<Id> c;
    return imageCounts(image, size, c) ? runtimeBytes(c) : 0;
  }
  static size_t runtimeBytes(const Counts<Id>& c) {
    return Runtime<Id>::linkedBytes(c) + Runtime<Id>::persistentBytes(c);
  }

  // Runs `image` (size bytes in Mem's space) with runtime state in rtBuffer.
  // Refused, with a BadImage or §12 problem reported, when the image is not
  // a well-formed plan for this ID width; the previous image then stays.
  bool attach(const uint8_t* image, size_t size, uint8_t* rtBuffer, size_t rtSize,
              const ProblemSink& problems = ProblemSink()) {
    View v;
    Counts<Id> c;
    // rtBuffer: the linked state (aligned for Id), then counters and flags.
    bool ok = imageCounts(image, size, c) && runtimeBytes(c) <= rtSize;
    Runtime<Id> rt;
    if (ok) {
      const uint8_t* at = image + kImageHeaderBytes;
      for (uint8_t k = 0; k < kKinds; ++k) {
        v.base[k] = at;
        at += static_cast<size_t>(c.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
      }
      v.first = at;
      v.count = c;
      rt.carveLinked(c, rtBuffer);
      rt.carvePersistent(c, rtBuffer + Runtime<Id>::linkedBytes(c));
      ok = structureOk(v);
    }
    if (!ok) {
      problems(Problem{ProblemCode::BadImage, Kind::Drive, 0, 0, 0});
      return false;
    }
    if (!peelPlan(v, rt, problems)) return false;
#if INSTINCT_MONITOR
    rt.globalFlags = engine_.rt_.globalFlags;
#endif
    engine_.plan_ = v;
    engine_.rt_ = rt;
    engine_.rt_.reset(engine_.plan_);
    planId_ = Mem::u16(image + 16);
    attached_ = true;
    return true;
  }

  Status runPlan() { return attached_ ? engine_.runPlan() : ERROR; }
  void processTimers(uint16_t t) {
    if (attached_) engine_.processTimers(t);
  }
  void attachMonitor(const Monitor* m) { engine_.attachMonitor(m); }
  void setEnv(const Env& env) { engine_.env_ = env; }

  // The command-interpreter target interface (commands.h): read-only.
  bool readOnly() const { return true; }
  Refusal reserve(const Counts<Id>&) { return Refusal::ReadOnly; }
  void clear() {}
  Refusal add(const ElementFields&) { return Refusal::ReadOnly; }
  Refusal addFields(Kind, const uint16_t*, uint8_t) { return Refusal::ReadOnly; }
  bool find(Id id, Kind& k, Id& i) const { return findElement(engine_.plan_, id, k, i); }
  void describe(Kind k, Id i, ElementFields& out) const { describeElement(engine_.plan_, k, i, true, nullptr, out); }
  Id highestId() const { return highestElementId(engine_.plan_); }
  const Counts<Id>& counts() const { return engine_.plan_.count; }
  size_t bytesUsed() const { return runtimeBytes(engine_.plan_.count); }
  uint16_t planId() const { return planId_; }
  void setPlanId(uint16_t id) { planId_ = id; }
#if INSTINCT_COUNTERS
  ElementCounters counters(Kind k, Id i) const { return engine_.rt_.counter(k, i); }
#endif
#if INSTINCT_MONITOR
  void setMonitorFlags(Kind k, Id i, uint8_t flags) { engine_.rt_.setMonitorFlags(k, i, flags); }
  void setGlobalMonitorFlags(uint8_t flags) { engine_.rt_.globalFlags = flags; }
#endif
  const View& view() const { return engine_.plan_; }
  const Runtime<Id>& runtime() const { return engine_.rt_; }
  Engine<Id, Mem>& engine() { return engine_; }

 private:
  Engine<Id, Mem> engine_;  // holds the image view and the runtime
  uint16_t planId_ = 0;
  bool attached_ = false;

  // What the engine relies on: every child handle in range, each node's
  // children one non-empty run right after the previous node's and sorted as
  // the SPEC searches them, at least one drive.
  static bool structureOk(const View& v) {
    const Wide<Id> handles = static_cast<Wide<Id>>(v.n(Kind::Action) + v.nodes());
    if (v.n(Kind::Drive) == 0 || handles > kMax) return false;
    for (Id d = 0; d < v.n(Kind::Drive); ++d)
      if (v.childOf(Kind::Drive, d) >= handles) return false;
    // Child elements with no node to sit under.
    if ((v.n(Kind::ActionPattern) == 0 && v.n(Kind::ActionPatternElement) != 0) ||
        (v.n(Kind::Competence) == 0 && v.n(Kind::CompetenceElement) != 0))
      return false;
    for (Wide<Id> j = 0; j < v.nodes(); ++j) {
      const bool pattern = v.nodeIsPattern(j);
      const Kind k = v.childKindOfNode(j);
      // Runs are back to back, so each is non-empty iff the firsts rise.
      const Wide<Id> first = v.nodeFirst(j), end = v.nodeEnd(j);
      if ((j == 0 || j == v.n(Kind::ActionPattern)) && first != 0) return false;
      if (end <= first || end > v.n(k)) return false;
      for (Wide<Id> e = first; e < end; ++e) {
        const Id i = static_cast<Id>(e);
        if (v.childOf(k, i) >= handles) return false;
        if (e > first) {
          const Id key = readId<Id, Mem>(v.record(k, i) + 2 * sizeof(Id));
          const Id prev = readId<Id, Mem>(v.record(k, static_cast<Id>(i - 1)) + 2 * sizeof(Id));
          if (pattern ? key < prev : key > prev) return false;
        }
      }
    }
    return true;
  }
};

}  // namespace instinct
