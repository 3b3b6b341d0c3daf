// SPEC §2 runtime state, copied out of a model and back in (Model::Snapshot).
// Every value of §2 fits 16 bits: priorities, counters and retry counts are
// as wide as an ID at most, and a Drive's interval is 16-bit.
#include <stdexcept>

#include "tree.h"

namespace instinct::model {

namespace {

// Writes each field to the end of a tape.
struct Save {
  std::vector<uint16_t>& tape;
  template <class T>
  void operator()(T& field) {
    tape.push_back(static_cast<uint16_t>(field));
  }
};

// Reads each field back from a tape, in the same order; an empty tape reads
// 0 (for the bookkeeping, which may be left out).
struct Load {
  const std::vector<uint16_t>& tape;
  size_t next = 0;
  template <class T>
  void operator()(T& field) {
    if (tape.empty()) {
      field = T();
      return;
    }
    if (next >= tape.size()) throw std::invalid_argument("Model::restore: snapshot of another plan");
    field = static_cast<T>(tape[next++]);
  }
};

// A Competence's `current` CE or a pattern's `current` APE as its position
// in the parent's list plus one (0: none), so the tape holds no pointers.
template <class Tape, class E>
void link(Tape& tape, E*& current, const std::vector<E*>& elements) {
  uint16_t position = 0;
  for (size_t i = 0; i < elements.size(); ++i)
    if (elements[i] == current) position = static_cast<uint16_t>(i + 1);
  tape(position);
  current = position == 0 || position > elements.size() ? nullptr : elements[position - 1u];
}

}  // namespace

// One walk over the runtime state, element by element in plan order, for
// both directions: `decision` sees what a decision can read, `world` the
// checkForComplete flags, `books` the counters and per-cycle flags.
template <class Tape>
void Model::Impl::walkState(Tape& decision, Tape& world, Tape& books) {
  for (const auto& element : elements) {
    books(element->executions);
    books(element->successes);
    switch (element->kind) {
      case Kind::Drive: {
        auto& d = static_cast<Drive&>(*element);
        decision(d.status);
        decision(d.priority);
        decision(d.runtimePriority);
        decision(d.intervalCounter);
        decision(d.rampCounter);
        decision(d.releaser.latched);
        books(d.checked);
        break;
      }
      case Kind::Competence: {
        auto& c = static_cast<Competence&>(*element);
        link(decision, c.current, c.elements);
        break;
      }
      case Kind::CompetenceElement: {
        auto& ce = static_cast<CompetenceElement&>(*element);
        decision(ce.state);
        decision(ce.retryCount);
        decision(ce.releaser.latched);
        break;
      }
      case Kind::ActionPattern: {
        auto& ap = static_cast<ActionPattern&>(*element);
        link(decision, ap.current, ap.elements);
        break;
      }
      case Kind::ActionPatternElement: decision(static_cast<ActionPatternElement&>(*element).state); break;
      case Kind::Action: world(static_cast<Action&>(*element).checkForComplete); break;
    }
  }
}

Model::Snapshot Model::snapshot() const {
  Snapshot s;
  snapshot(s);
  return s;
}

void Model::snapshot(Snapshot& s) const {
  s.state.clear();
  s.world.clear();
  s.bookkeeping.clear();
  Save decision{s.state}, world{s.world}, books{s.bookkeeping};
  // walkState() serves both directions, so it takes the model as writable;
  // Save only reads it.
  const_cast<Impl&>(*impl_).walkState(decision, world, books);
}

void Model::restore(const Snapshot& s) {
  Load decision{s.state}, world{s.world}, books{s.bookkeeping};
  if (s.state.empty()) throw std::invalid_argument("Model::restore: empty snapshot");
  impl_->walkState(decision, world, books);
  if (decision.next != s.state.size() || (!s.world.empty() && world.next != s.world.size()) ||
      (!s.bookkeeping.empty() && books.next != s.bookkeeping.size()))
    throw std::invalid_argument("Model::restore: snapshot of another plan");
}

}  // namespace instinct::model
