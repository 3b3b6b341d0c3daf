// Reading a plan by element: lookup by ID, fields in command order, and the
// structural checks of a linked plan. Shared by the RAM planner and the
// image planner; none of it is on the plan-cycle path.
#pragma once
#include "fields.h"
#include "runtime.h"

namespace instinct {

// SPEC §12 problems. `field` is the 1-based position of the offending field
// in the element's `A` command (0 when the element as a whole is at fault);
// `ref` is the value of that field.
enum class ProblemCode : uint8_t {
  NoDrive,
  MissingChild,
  WrongChildKind,
  MissingParent,
  WrongParentKind,
  EmptyCompetence,
  EmptyPattern,
  Cycle,
  BadImage,
  TooDeep,  // more nested nodes on one path than INSTINCT_MAX_DEPTH; ref = how many
};

struct Problem {
  ProblemCode code;
  Kind kind;
  uint16_t id;
  uint8_t field;
  uint16_t ref;
};

struct ProblemSink {
  void* context = nullptr;
  void (*onProblem)(void* context, const Problem& p) = nullptr;
  void operator()(const Problem& p) const {
    if (onProblem) onProblem(context, p);
  }
};

// Index of the element with this ID among kind k's records, or count if
// none: one pointer stepping through the records (the loader's hot loop).
template <class Id, class Mem>
Id scanKind(const PlanView<Id, Mem>& v, Kind k, Id id) {
  const uint8_t* p = v.base[kindIndex(k)];
  const uint8_t stride = RecordSize<Id>::at(k);
  const Id n = v.n(k);
  Id i = 0;
  for (; i < n; ++i, p += stride)
    if (readId<Id, Mem>(p) == id) break;
  return i;
}

template <class Id, class Mem>
bool findElement(const PlanView<Id, Mem>& v, Id id, Kind& kind, Id& index) {
  for (uint8_t k = 0; k < kKinds; ++k) {
    const Kind kk = static_cast<Kind>(k);
    const Id i = scanKind(v, kk, id);
    if (i < v.n(kk)) {
      kind = kk;
      index = i;
      return true;
    }
  }
  return false;
}

template <class Id, class Mem>
Id highestElementId(const PlanView<Id, Mem>& v) {
  Id best = 0;
  for (uint8_t k = 0; k < kKinds; ++k)
    for (Id i = 0; i < v.count.n[k]; ++i) {
      const Id id = v.idOf(static_cast<Kind>(k), i);
      if (id > best) best = id;
    }
  return best;
}

// The ID of the node a linked CE or APE sits under.
template <class Id, class Mem>
Id parentIdOf(const PlanView<Id, Mem>& v, Kind k, Id index) {
  const bool ces = k == Kind::CompetenceElement;
  Wide<Id> j = ces ? v.n(Kind::ActionPattern) : 0;
  const Wide<Id> to = ces ? v.nodes() : v.n(Kind::ActionPattern);
  while (j + 1 < to && index >= v.nodeEnd(j)) ++j;
  return v.nodeId(j);
}

// Fields of one element in command order. In linked form references hold
// handles and the parent is implied; they are turned back into IDs here. In
// build form `buildParent` points at a CE's or APE's parent ID.
template <class Id, class Mem>
void describeElement(const PlanView<Id, Mem>& v, Kind k, Id index, bool linked, const uint8_t* buildParent,
                     ElementFields& out) {
  const char* spec = fieldSpec(k);
  const uint8_t* p = v.record(k, index);
  out.kind = k;
  out.n = 0;
  for (;;) {
    const char t = static_cast<char>(flashByte(spec + out.n));
    if (!t) break;
    uint16_t x;
    if (t == 'p') {
      x = buildParent ? readId<Id, RamMem>(buildParent) : parentIdOf(v, k, index);
    } else {
      const uint8_t w = fieldWidth<Id>(t);
      x = w == 1 ? Mem::u8(p) : Mem::u16(p);
      if (linked && t == 'r') x = v.idOf(v.childKind(static_cast<Id>(x)), v.childIndex(static_cast<Id>(x)));
      p += w;
    }
    out.f[out.n++] = x;
  }
}

// Acyclicity (SPEC §12) on a linked plan, by peeling: a node (pattern or
// competence) whose children are all actions or already peeled gets its
// nesting level, 1 + its deepest child's. If some node cannot be peeled, it
// lies on a cycle or leads into one: each that can reach itself is
// reported. The nodes' current-element slots serve as scratch, so the
// runtime must be reset afterwards. Returns 1 + the deepest level below any
// drive, or 0 if there is a cycle.
template <class Id, class Mem>
Id peelPlan(const PlanView<Id, Mem>& v, Runtime<Id>& rt, const ProblemSink& report) {
  const Wide<Id> nodes = v.nodes();
  const Id nA = v.n(Kind::Action);
  Id* level = rt.patternCurrent;  // one per node, patterns then competences
  for (Wide<Id> j = 0; j < nodes; ++j) level[j] = 0;
  // With `mark` 0: node j's level from its children, 0 while one is unknown.
  // With a mark: gives every unpeeled child that mark instead; returns
  // whether any was newly marked. Inline: its call, frame and saved
  // registers cost some 100 cycles a node on AVR (R5 Plan6 load -1.6k
  // cycles, +112 bytes of flash).
  auto visit = [&](Wide<Id> j, Id mark) __attribute__((always_inline)) -> Id {
    const Kind k = v.childKindOfNode(j);
    Id deepest = 0;
    bool marked = false;
    Id e = v.nodeFirst(j);
    const Id end = v.nodeEnd(j);
    if (e >= end) return mark ? 0 : 1;  // no children: no record to point at (a base may be null)
    // The children's records stepped through by one pointer: childOf's
    // multiply and call per child took 2/3 of the peel on AVR.
    const uint8_t stride = RecordSize<Id>::at(k);
    for (const uint8_t* c = v.record(k, e) + sizeof(Id); e < end; ++e, c += stride) {
      const Id h = readId<Id, Mem>(c);
      if (h < nA) continue;
      Id& l = level[h - nA];
      if (mark) {
        if (l == 0) {
          l = mark;
          marked = true;
        }
      } else if (l == 0 || l > deepest) {
        if (l == 0) return 0;
        deepest = l;
      }
    }
    return mark ? static_cast<Id>(marked) : static_cast<Id>(deepest + 1);
  };
  Wide<Id> left = nodes;
  for (bool changed = true; changed;) {
    changed = false;
    for (Wide<Id> j = 0; j < nodes; ++j)
      if (!level[j] && (level[j] = visit(j, 0)) != 0) {
        changed = true;
        --left;
      }
  }
  if (left == 0) {
    Id deepest = 0;
    bool tooDeep = false;
    for (Id d = 0; d < v.n(Kind::Drive); ++d) {
      const Id h = v.childOf(Kind::Drive, d);
      const Id l = h >= nA ? level[h - nA] : 0;
      if (l > INSTINCT_MAX_DEPTH) {
        report(Problem{ProblemCode::TooDeep, Kind::Drive, v.idOf(Kind::Drive, d), 2, l});
        tooDeep = true;
      }
      if (l > deepest) deepest = l;
    }
    return tooDeep ? 0 : static_cast<Id>(deepest + 1);
  }
  // What is left reaches a cycle. Node j is on one when the unpeeled nodes
  // it reaches include itself: mark them (levels stay below kMark: a level
  // counts distinct nodes, each with a child element of its own ID).
  const Id kMark = static_cast<Id>(IdTraits<Id>::kMax);
  for (Wide<Id> j = 0; j < nodes; ++j) {
    if (level[j]) continue;
    for (bool grew = visit(j, kMark) != 0; grew;) {
      grew = false;
      for (Wide<Id> m = 0; m < nodes; ++m)
        if (level[m] == kMark && visit(m, kMark)) grew = true;
    }
    const bool onCycle = level[j] == kMark;
    for (Wide<Id> m = 0; m < nodes; ++m)
      if (level[m] == kMark) level[m] = 0;
    if (onCycle) {
      const bool pattern = v.nodeIsPattern(j);
      report(Problem{ProblemCode::Cycle, pattern ? Kind::ActionPattern : Kind::Competence, v.nodeId(j), 0, 0});
    }
  }
  return 0;
}

}  // namespace instinct
