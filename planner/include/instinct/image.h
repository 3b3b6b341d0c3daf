// A linked plan as a compact binary image, for flash (PROGMEM) or EEPROM,
// and a planner that runs such an image with only its runtime state in RAM.
//
// Layout (little-endian): 'I' 'P', format version, ID width in bytes, six
// 16-bit element counts in Kind order, the 16-bit plan ID, the release of
// instinct that wrote it (major, minor, patch, a byte each) and a zero byte,
// then each kind's
// records in Kind order, in linked form, the nodes' firsts (plan.h), the
// nodes' nesting levels, and a CRC-32 of every byte before it.
//
// The levels are a certificate: each node's is above its child nodes', which
// proves the plan acyclic and bounds its nesting with one pass over the image
// and no scratch memory, so an image can be checked while another one runs.
#pragma once
#include "crc.h"
#include "planner.h"

// The release, from the generated instinct/version.h where the build made
// one (hosts, installed copies, the Arduino library); a build without it
// (the bench firmware) writes 0.0.0, "unknown".
#if defined(__has_include)
#if __has_include(<instinct/version.h>)
#include <instinct/version.h>
#endif
#endif

namespace instinct {

constexpr uint8_t kImageVersion = 4;
constexpr size_t kImageHeaderBytes = 22;
constexpr size_t kImageCrcBytes = 4;

// The release of instinct that wrote an image.
struct ImageRelease {
  uint8_t major = 0, minor = 0, patch = 0;
};
#ifdef INSTINCT_VERSION_MAJOR
constexpr ImageRelease kThisRelease{INSTINCT_VERSION_MAJOR, INSTINCT_VERSION_MINOR, INSTINCT_VERSION_PATCH};
#else
constexpr ImageRelease kThisRelease{};
#endif

// The release recorded in an image of this format, read through Mem; false
// when `image` does not start with such a header.
template <class Mem = RamMem>
bool imageRelease(const uint8_t* image, size_t size, ImageRelease& r) {
  if (size < kImageHeaderBytes || Mem::u8(image) != 'I' || Mem::u8(image + 1) != 'P' ||
      Mem::u8(image + 2) != kImageVersion)
    return false;
  r.major = Mem::u8(image + 18);
  r.minor = Mem::u8(image + 19);
  r.patch = Mem::u8(image + 20);
  return true;
}

template <class Id>
size_t imageBytes(const Counts<Id>& c) {
  size_t n = kImageHeaderBytes;
  for (uint8_t k = 0; k < kKinds; ++k) n += static_cast<size_t>(c.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
  const size_t nodes = static_cast<size_t>(c[Kind::ActionPattern]) + c[Kind::Competence];
  return n + 2 * nodes * sizeof(Id) + kImageCrcBytes;  // firsts, levels, CRC
}

// Writes the CRC of the first n - kImageCrcBytes bytes of an image of n
// bytes into its last four.
inline void sealImageBytes(uint8_t* image, size_t n) {
  storeCrc32(image + n - kImageCrcBytes, crc32Of<RamMem>(image, n - kImageCrcBytes));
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
  out[at++] = kThisRelease.major;
  out[at++] = kThisRelease.minor;
  out[at++] = kThisRelease.patch;
  out[at++] = 0;
  for (uint8_t k = 0; k < kKinds; ++k) {
    const size_t n = static_cast<size_t>(c.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
    const uint8_t* from = p.view().base[k];
    for (size_t i = 0; i < n; ++i) out[at++] = from[i];
  }
  const auto& v = p.view();
  const size_t firsts = v.nodes() * sizeof(Id);
  for (size_t i = 0; i < firsts; ++i) out[at++] = v.first[i];
  // Levels, 1 + the deepest child node's, by passes until none changes: the
  // plan is acyclic (it checked well formed), so that takes depth + 1 passes.
  uint8_t* const levels = out + at;
  for (size_t i = 0; i < firsts; ++i) levels[i] = 0;
  const Id nA = v.n(Kind::Action);
  for (bool changed = true; changed;) {
    changed = false;
    for (Wide<Id> j = 0; j < v.nodes(); ++j) {
      const Kind k = v.childKindOfNode(j);
      Id level = 1;
      for (Id e = v.nodeFirst(j), end = v.nodeEnd(j); e < end; ++e) {
        const Id h = v.childOf(k, e);
        if (h < nA) continue;
        const Id below = readId<Id, RamMem>(levels + (h - nA) * sizeof(Id));
        if (below >= level) level = static_cast<Id>(below + 1);
      }
      if (readId<Id, RamMem>(levels + j * sizeof(Id)) != level) {
        writeId<Id>(levels + j * sizeof(Id), level);
        changed = true;
      }
    }
  }
  at += firsts + kImageCrcBytes;
  sealImageBytes(out, at);
  return at;
}

template <class Id, class Mem = PgmMem>
class ImagePlanner {
 public:
  using IdType = Id;
  using View = PlanView<Id, Mem>;
  static constexpr Id kMax = IdTraits<Id>::kMax;

  constexpr explicit ImagePlanner(const Env& env) : engine_(env) {}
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

  // Checks an image (size bytes in Mem's space) as attach() does, without
  // touching any runtime state: the CRC, the structure the engine relies on
  // and the levels (SPEC §12 acyclicity, nesting within INSTINCT_MAX_DEPTH).
  // Reports a BadImage, Cycle or TooDeep problem when it is refused. Returns
  // the nesting levels (see Planner::nestingLevels), 0 when refused.
  static Id checkImage(const uint8_t* image, size_t size, const ProblemSink& problems = ProblemSink()) {
    View v;
    if (!viewOf(image, size, v)) {
      problems(Problem{ProblemCode::BadImage, Kind::Drive, 0, 0, 0});
      return 0;
    }
    return checkView(image, v, problems);
  }

  // Runs `image` (size bytes in Mem's space) with runtime state in rtBuffer.
  // Refused, with the problem checkImage() reports, when the image is not a
  // well-formed plan for this ID width or rtBuffer is too small; the previous
  // image then stays, running, and rtBuffer is not written (it may be the
  // running image's own).
  bool attach(const uint8_t* image, size_t size, uint8_t* rtBuffer, size_t rtSize,
              const ProblemSink& problems = ProblemSink()) {
    View v;
    if (!viewOf(image, size, v) || runtimeBytes(v.count) > rtSize) {
      problems(Problem{ProblemCode::BadImage, Kind::Drive, 0, 0, 0});
      return false;
    }
    if (!checkView(image, v, problems)) return false;
    const Counts<Id>& c = v.count;
    // rtBuffer: the linked state (aligned for Id), then counters and flags.
    Runtime<Id> rt;
    rt.carveLinked(c, rtBuffer);
    rt.carvePersistent(c, rtBuffer + Runtime<Id>::linkedBytes(c));
#if INSTINCT_MONITOR
    rt.globalFlags = engine_.rt_.globalFlags;
#endif
    engine_.plan_ = v;
    engine_.rt_ = rt;
    engine_.rt_.reset(engine_.plan_, true);  // carvePersistent just cleared the counters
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

  // The view of an image whose header and counts are sound.
  static bool viewOf(const uint8_t* image, size_t size, View& v) {
    if (!imageCounts(image, size, v.count)) return false;
    const uint8_t* at = image + kImageHeaderBytes;
    for (uint8_t k = 0; k < kKinds; ++k) {
      v.base[k] = at;
      at += static_cast<size_t>(v.count.n[k]) * RecordSize<Id>::at(static_cast<Kind>(k));
    }
    v.first = at;
    return true;
  }

  // checkImage() past the header: the CRC, the structure, the levels.
  static Id checkView(const uint8_t* image, const View& v, const ProblemSink& problems) {
    if (!crc32Follows<Mem>(image, imageBytes(v.count) - kImageCrcBytes) || !structureOk(v)) {
      problems(Problem{ProblemCode::BadImage, Kind::Drive, 0, 0, 0});
      return 0;
    }
    return levelsOk(v, problems);
  }

  // The levels after the firsts prove the plan acyclic when every node's is
  // above each child node's: a node whose is not is on a cycle (or its
  // image was edited) and is reported as one. Returns 1 + the deepest level
  // below any drive, 0 after reporting a Cycle or TooDeep problem.
  static Id levelsOk(const View& v, const ProblemSink& problems) {
    const uint8_t* const levels = v.first + v.nodes() * sizeof(Id);
    const Id nA = v.n(Kind::Action);
    auto level = [&](Wide<Id> j) { return readId<Id, Mem>(levels + j * sizeof(Id)); };
    for (Wide<Id> j = 0; j < v.nodes(); ++j) {
      const Kind k = v.childKindOfNode(j);
      const Id l = level(j);
      bool rises = l != 0;
      for (Id e = v.nodeFirst(j), end = v.nodeEnd(j); rises && e < end; ++e) {
        const Id h = v.childOf(k, e);
        if (h >= nA && level(h - nA) >= l) rises = false;
      }
      if (!rises) {
        const bool pattern = v.nodeIsPattern(j);
        problems(Problem{ProblemCode::Cycle, pattern ? Kind::ActionPattern : Kind::Competence, v.nodeId(j), 0, 0});
        return 0;
      }
    }
    Id deepest = 0;
    bool tooDeep = false;
    for (Id d = 0; d < v.n(Kind::Drive); ++d) {
      const Id h = v.childOf(Kind::Drive, d);
      const Id l = h >= nA ? level(h - nA) : 0;
      if (l > INSTINCT_MAX_DEPTH) {
        problems(Problem{ProblemCode::TooDeep, Kind::Drive, v.idOf(Kind::Drive, d), 2, l});
        tooDeep = true;
      }
      if (l > deepest) deepest = l;
    }
    return tooDeep ? 0 : static_cast<Id>(deepest + 1);
  }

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
