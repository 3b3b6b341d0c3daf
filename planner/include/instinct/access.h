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

template <class Id, class Mem>
bool findElement(const PlanView<Id, Mem>& v, Id id, Kind& kind, Id& index) {
  for (uint8_t k = 0; k < kKinds; ++k) {
    const Kind kk = static_cast<Kind>(k);
    const Id n = v.count.n[k];
    for (Id i = 0; i < n; ++i)
      if (v.idOf(kk, i) == id) {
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

// Fields of one element in command order. In linked form references hold
// indices and handles; they are turned back into IDs here.
template <class Id, class Mem>
void describeElement(const PlanView<Id, Mem>& v, Kind k, Id index, bool linked, ElementFields& out) {
  const char* spec = fieldSpec(k);
  const uint8_t* p = v.record(k, index);
  out.kind = k;
  out.n = 0;
  for (;;) {
    const char t = static_cast<char>(flashByte(spec + out.n));
    if (!t) break;
    const uint8_t w = fieldWidth<Id>(t);
    uint16_t x = w == 1 ? Mem::u8(p) : Mem::u16(p);
    if (linked && t == 'r') x = v.idOf(v.childKind(static_cast<Id>(x)), v.childIndex(static_cast<Id>(x)));
    if (linked && t == 'p')
      x = v.idOf(k == Kind::CompetenceElement ? Kind::Competence : Kind::ActionPattern, static_cast<Id>(x));
    out.f[out.n++] = x;
    p += w;
  }
}

// Acyclicity (SPEC §12) on a linked plan, by peeling: a pattern or competence
// whose children are all actions or already peeled gets its nesting level
// (1 + the deepest child's). Whatever cannot be peeled lies on a cycle or
// leads into one; a second, backward peel drops those that only lead into
// one, and each remaining element that can reach itself is reported. Uses the runtime's
// current-element slots as scratch, so the runtime must be reset afterwards.
// Returns the deepest nesting level over all drives, or 0 if there is a cycle.
template <class Id, class Mem>
Id peelPlan(const PlanView<Id, Mem>& v, Runtime<Id>& rt, const ProblemSink& report) {
  const Id nP = v.n(Kind::ActionPattern), nC = v.n(Kind::Competence);
  Id* slotP = rt.patternCurrent;
  Id* slotC = rt.competenceCurrent;
  for (Id i = 0; i < nP; ++i) slotP[i] = 0;
  for (Id i = 0; i < nC; ++i) slotC[i] = 0;
  auto slotOf = [&](Id h) -> Id* {
    const Kind k = v.childKind(h);
    return k == Kind::Action ? nullptr : k == Kind::ActionPattern ? &slotP[v.childIndex(h)] : &slotC[v.childIndex(h)];
  };
  // Level of a node from its children [first, end), or 0 if a child is unknown.
  auto levelOf = [&](bool pattern, Id node) -> Id {
    const Id first = pattern ? v.firstAPE(node) : v.firstCE(node);
    const Id end = pattern ? v.endAPE(node) : v.endCE(node);
    Id deepest = 0;
    for (Id e = first; e < end; ++e) {
      const Id h = static_cast<Id>(pattern ? rd<Mem>(v.ape(e)->child) : rd<Mem>(v.ce(e)->child));
      const Id* s = slotOf(h);
      if (!s) continue;
      if (*s == 0 || *s == IdTraits<Id>::kMax) return 0;
      if (*s > deepest) deepest = *s;
    }
    return static_cast<Id>(deepest + 1);
  };
  bool changed = true;
  uint32_t left = static_cast<uint32_t>(nP) + nC;
  while (changed) {
    changed = false;
    for (uint8_t pass = 0; pass < 2; ++pass) {
      const bool pattern = pass == 0;
      Id* slot = pattern ? slotP : slotC;
      for (Id i = 0; i < (pattern ? nP : nC); ++i) {
        if (slot[i]) continue;
        const Id level = levelOf(pattern, i);
        if (level) {
          slot[i] = level;
          changed = true;
          --left;
        }
      }
    }
  }
  if (left == 0) {
    Id deepest = 0;
    for (Id d = 0; d < v.n(Kind::Drive); ++d) {
      const Id* s = slotOf(static_cast<Id>(rd<Mem>(v.drive(d)->child)));
      const Id level = s ? *s : 0;
      if (level > deepest) deepest = level;
    }
    return static_cast<Id>(deepest + 1);
  }
  // Backward peel: an unresolved node that no unresolved node points at is
  // not on a cycle; mark it kMax (levels never reach kMax when a cycle exists).
  auto pointedAt = [&](Id* target) -> bool {
    for (uint8_t pass = 0; pass < 2; ++pass) {
      const bool pattern = pass == 0;
      const Id* slot = pattern ? slotP : slotC;
      for (Id i = 0; i < (pattern ? nP : nC); ++i) {
        if (slot[i] != 0) continue;
        const Id first = pattern ? v.firstAPE(i) : v.firstCE(i);
        const Id end = pattern ? v.endAPE(i) : v.endCE(i);
        for (Id e = first; e < end; ++e) {
          const Id h = static_cast<Id>(pattern ? rd<Mem>(v.ape(e)->child) : rd<Mem>(v.ce(e)->child));
          if (slotOf(h) == target) return true;
        }
      }
    }
    return false;
  };
  changed = true;
  while (changed) {
    changed = false;
    for (uint8_t pass = 0; pass < 2; ++pass) {
      const bool pattern = pass == 0;
      Id* slot = pattern ? slotP : slotC;
      for (Id i = 0; i < (pattern ? nP : nC); ++i)
        if (slot[i] == 0 && !pointedAt(&slot[i])) {
          slot[i] = IdTraits<Id>::kMax;
          changed = true;
        }
    }
  }
  // What is left lies on a cycle or between two cycles: report only the
  // elements that reach themselves. A search from each marks the left
  // elements it reaches with kMark (levels stay far below it: a level is at
  // most the number of patterns and competences, and each of those needs a
  // child element with an ID of its own, so there are fewer than kMax/2).
  const Id kMark = static_cast<Id>(IdTraits<Id>::kMax - 1);
  auto markChildren = [&](bool pattern, Id node) -> bool {
    bool marked = false;
    const Id first = pattern ? v.firstAPE(node) : v.firstCE(node);
    const Id end = pattern ? v.endAPE(node) : v.endCE(node);
    for (Id e = first; e < end; ++e) {
      Id* s = slotOf(static_cast<Id>(pattern ? rd<Mem>(v.ape(e)->child) : rd<Mem>(v.ce(e)->child)));
      if (s && *s == 0) {
        *s = kMark;
        marked = true;
      }
    }
    return marked;
  };
  for (uint8_t pass = 0; pass < 2; ++pass) {
    const bool pattern = pass == 0;
    const Kind k = pattern ? Kind::ActionPattern : Kind::Competence;
    const Id* slot = pattern ? slotP : slotC;
    for (Id i = 0; i < (pattern ? nP : nC); ++i) {
      if (slot[i] != 0) continue;
      for (bool grew = markChildren(pattern, i); grew;) {
        grew = false;
        for (uint8_t q = 0; q < 2; ++q)
          for (Id j = 0; j < (q == 0 ? nP : nC); ++j)
            if ((q == 0 ? slotP : slotC)[j] == kMark && markChildren(q == 0, j)) grew = true;
      }
      const bool onCycle = slot[i] == kMark;
      for (Id j = 0; j < nP; ++j)
        if (slotP[j] == kMark) slotP[j] = 0;
      for (Id j = 0; j < nC; ++j)
        if (slotC[j] == kMark) slotC[j] = 0;
      if (onCycle) report(Problem{ProblemCode::Cycle, k, v.idOf(k, i), 0, 0});
    }
  }
  return 0;
}

}  // namespace instinct
