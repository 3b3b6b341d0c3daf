// A linked plan as a compact binary image, for flash (PROGMEM) or EEPROM,
// and a planner that runs such an image with only its runtime state in RAM.
//
// Layout (little-endian): 'I' 'P', format version, ID width in bytes, six
// 16-bit element counts in Kind order, the 16-bit plan ID, then each kind's
// records in Kind order, in linked form (plan.h).
#pragma once
#include "planner.h"

namespace instinct {

constexpr uint8_t kImageVersion = 1;
constexpr size_t kImageHeaderBytes = 18;

template <class Id>
size_t imageBytes(const Counts<Id>& c) {
  size_t n = kImageHeaderBytes;
  for (uint8_t k = 0; k < kKinds; ++k) n += static_cast<size_t>(c.n[k]) * RecordSize<Id>::of(static_cast<Kind>(k));
  return n;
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
    const size_t n = static_cast<size_t>(c.n[k]) * RecordSize<Id>::of(static_cast<Kind>(k));
    const uint8_t* from = p.view().base[k];
    for (size_t i = 0; i < n; ++i) out[at++] = from[i];
  }
  return at;
}

template <class Id, class Mem = PgmMem>
class ImagePlanner {
 public:
  using IdType = Id;
  using View = PlanView<Id, Mem>;
  static constexpr Id kMax = IdTraits<Id>::kMax;

  explicit ImagePlanner(const Env& env) : env_(env), engine_(&view_, &rt_, &env_) {}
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
    return imageCounts(image, size, c) ? Runtime<Id>::bytesFor(c) : 0;
  }

  // Runs `image` (size bytes in Mem's space) with runtime state in rtBuffer.
  // Refused, with a BadImage or §12 problem reported, when the image is not
  // a well-formed plan for this ID width; the previous image then stays.
  bool attach(const uint8_t* image, size_t size, uint8_t* rtBuffer, size_t rtSize,
              const ProblemSink& problems = ProblemSink()) {
    View v;
    Counts<Id> c;
    bool ok = imageCounts(image, size, c) && Runtime<Id>::bytesFor(c) <= rtSize;
    Runtime<Id> rt;
    if (ok) {
      const uint8_t* at = image + kImageHeaderBytes;
      for (uint8_t k = 0; k < kKinds; ++k) {
        v.base[k] = at;
        at += static_cast<size_t>(c.n[k]) * RecordSize<Id>::of(static_cast<Kind>(k));
      }
      v.count = c;
      rt.carve(c, rtBuffer);
      ok = structureOk(v);
    }
    if (!ok) {
      problems(Problem{ProblemCode::BadImage, Kind::Drive, 0, 0, 0});
      return false;
    }
    if (!peelPlan(v, rt, problems)) return false;
#if INSTINCT_MONITOR
    rt.globalFlags = rt_.globalFlags;
    rt.clearMonitorFlags(c);
#endif
    view_ = v;
    rt_ = rt;
    rt_.reset(view_);
    planId_ = Mem::u16(image + 16);
    attached_ = true;
    return true;
  }

  Status runPlan() { return attached_ ? engine_.runPlan() : ERROR; }
  void processTimers(uint16_t t) {
    if (attached_) engine_.processTimers(t);
  }
  void attachMonitor(const Monitor* m) { engine_.attachMonitor(m); }
  void setEnv(const Env& env) { env_ = env; }

  // The command-interpreter target interface (commands.h): read-only.
  bool readOnly() const { return true; }
  Refusal reserve(const Counts<Id>&) { return Refusal::ReadOnly; }
  void clear() {}
  Refusal add(const ElementFields&) { return Refusal::ReadOnly; }
  bool find(Id id, Kind& k, Id& i) const { return findElement(view_, id, k, i); }
  void describe(Kind k, Id i, ElementFields& out) const { describeElement(view_, k, i, true, out); }
  Id highestId() const { return highestElementId(view_); }
  const Counts<Id>& counts() const { return view_.count; }
  size_t bytesUsed() const { return Runtime<Id>::bytesFor(view_.count); }
  uint16_t planId() const { return planId_; }
  void setPlanId(uint16_t id) { planId_ = id; }
#if INSTINCT_COUNTERS
  ElementCounters counters(Kind k, Id i) const { return rt_.counters[kindIndex(k)][i]; }
#endif
#if INSTINCT_MONITOR
  void setMonitorFlags(Kind k, Id i, uint8_t flags) { rt_.setMonitorFlags(k, i, flags); }
  void setGlobalMonitorFlags(uint8_t flags) { rt_.globalFlags = flags; }
#endif
  const View& view() const { return view_; }
  const Runtime<Id>& runtime() const { return rt_; }
  Engine<Id, Mem>& engine() { return engine_; }

 private:
  Env env_;
  View view_;
  Runtime<Id> rt_;
  Engine<Id, Mem> engine_;
  uint16_t planId_ = 0;
  bool attached_ = false;

  // What the engine relies on: every reference in range, children grouped
  // under their parent and sorted as the SPEC searches them, no empty
  // competence or pattern, at least one drive.
  static bool structureOk(const View& v) {
    const uint32_t handles = static_cast<uint32_t>(v.n(Kind::Action)) + v.n(Kind::ActionPattern) + v.n(Kind::Competence);
    if (v.n(Kind::Drive) == 0 || handles > kMax) return false;
    for (Id d = 0; d < v.n(Kind::Drive); ++d)
      if (rd<Mem>(v.drive(d)->child) >= handles) return false;
    for (uint8_t pass = 0; pass < 2; ++pass) {
      const bool ces = pass == 0;
      const Id nParents = ces ? v.n(Kind::Competence) : v.n(Kind::ActionPattern);
      const Id nChildren = ces ? v.n(Kind::CompetenceElement) : v.n(Kind::ActionPatternElement);
      if (nParents == 0 && nChildren != 0) return false;
      for (Id p = 0; p < nParents; ++p) {
        const uint32_t first = ces ? rd<Mem>(v.competence(p)->first) : rd<Mem>(v.pattern(p)->first);
        if (first != (p == 0 ? 0u : static_cast<uint32_t>(ces ? v.endCE(static_cast<Id>(p - 1)) : v.endAPE(static_cast<Id>(p - 1)))))
          return false;
        const uint32_t end = ces ? v.endCE(p) : v.endAPE(p);
        if (end <= first || end > nChildren) return false;
        for (uint32_t e = first; e < end; ++e) {
          const Id i = static_cast<Id>(e);
          const uint32_t parent = ces ? rd<Mem>(v.ce(i)->parent) : rd<Mem>(v.ape(i)->parent);
          const uint32_t child = ces ? rd<Mem>(v.ce(i)->child) : rd<Mem>(v.ape(i)->child);
          if (parent != p || child >= handles) return false;
          if (e > first) {
            const uint32_t key = ces ? rd<Mem>(v.ce(i)->priority) : rd<Mem>(v.ape(i)->order);
            const uint32_t prev = ces ? rd<Mem>(v.ce(static_cast<Id>(i - 1))->priority) : rd<Mem>(v.ape(static_cast<Id>(i - 1))->order);
            if (ces ? key > prev : key < prev) return false;
          }
        }
      }
    }
    return true;
  }
};

}  // namespace instinct
