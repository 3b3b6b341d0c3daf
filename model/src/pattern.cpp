// SPEC §8 Executing an Action Pattern (reflex).
#include "tree.h"

namespace instinct::model {

namespace {

// "the NOT_TESTED APE with the lowest order [>= from] (first in plan order on
// a tie)". Quirk: "an APE whose order is the largest value (255 or 65535) is
// never found, neither first nor next."
ActionPatternElement* lowestNotTested(const ActionPattern& ap, uint32_t from, uint32_t MAX) {
  ActionPatternElement* best = nullptr;
  for (ActionPatternElement* ape : ap.elements) {  // plan order
    if (ape->state != APEState::NotTested) continue;
    if (ape->order == MAX || ape->order < from) continue;
    if (best == nullptr || ape->order < best->order) best = ape;
  }
  return best;
}

// "clear current and the APE states"
void clearPattern(ActionPattern& ap) {
  ap.current = nullptr;
  for (ActionPatternElement* ape : ap.elements) ape->state = APEState::NotTested;
}

}  // namespace

Status Model::Impl::executePattern(ActionPattern& ap, const Drive& drive) {
  // "executions++, emit executed."
  ap.executions++;
  emit(Event::Executed, ap);
  // "If current is set, take it; otherwise set every APE of this pattern to
  // NOT_TESTED and take the NOT_TESTED APE with the lowest order."
  ActionPatternElement* ape = ap.current;
  if (ape == nullptr) {
    for (ActionPatternElement* x : ap.elements) x->state = APEState::NotTested;
    ape = lowestNotTested(ap, 0, MAX);
  }
  // "If there is none, emit error, clear the pattern's state and return ERROR."
  if (ape == nullptr) {
    emit(Event::Error, ap);
    clearPattern(ap);
    return ERROR;
  }
  // "Execute that APE (§5) giving r"
  const Status r = executeAPE(*ape, drive);
  switch (statusOf(r)) {
    case SUCCESS: {
      // "mark it SUCCEEDED; the next APE is the NOT_TESTED one with the
      // lowest order >= its order (first in plan order)."
      ape->state = APEState::Succeeded;
      ActionPatternElement* next = lowestNotTested(ap, ape->order, MAX);
      if (next != nullptr) {
        // "current = it, emit in-progress, return IN_PROGRESS with r's data"
        ap.current = next;
        emit(Event::InProgress, ap);
        return withStatus(r, IN_PROGRESS);
      }
      // "emit success, successes++, clear current and the APE states, return r"
      ap.successes++;
      emit(Event::Success, ap);
      clearPattern(ap);
      return r;
    }
    case IN_PROGRESS:
      // "current = it, emit in-progress, return r"
      ap.current = ape;
      emit(Event::InProgress, ap);
      return r;
    default:
      // "FAIL or ERROR: emit fail or error, clear current and the APE states,
      // return r"
      emit(statusOf(r) == FAIL ? Event::Fail : Event::Error, ap);
      clearPattern(ap);
      return r;
  }
}

}  // namespace instinct::model
