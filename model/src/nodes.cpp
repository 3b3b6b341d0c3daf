// SPEC §5 Executing a Drive, a CE or an APE, and §6 Executing an Action.
#include "tree.h"

namespace instinct::model {

// §5 step 3: "Execute the child (§6, §7, §8) with the same `drive` context."
// Step 2: "If there is none, emit *error* and return ERROR" — the caller
// emits; this returns ERROR for a missing child.
Status Model::Impl::executeChild(Element* child, const Drive& drive) {
  switch (child->kind) {
    case Kind::Action: return executeActionElement(static_cast<Action&>(*child));
    case Kind::ActionPattern: return executePattern(static_cast<ActionPattern&>(*child), drive);
    case Kind::Competence: return executeCompetence(static_cast<Competence&>(*child), drive);
    default: return ERROR;  // never: the model keeps only A, AP and C as children
  }
}

// §5 for a Drive: it only passes control to its child.
Status Model::Impl::executeDrive(Drive& d) {
  // 1. executions++, emit executed.
  d.executions++;
  emit(Event::Executed, d);
  // 2. Find the child; if there is none, emit error and return ERROR.
  if (d.child == nullptr) {
    emit(Event::Error, d);
    return ERROR;
  }
  // 3. Execute the child with this Drive as the context.
  const Status r = executeChild(d.child, d);
  // 4. Emit the event for the result (success also does successes++).
  emitResult(d, r);
  return r;
}

// §5 for a CE, with its retries at step 4.
Status Model::Impl::executeCE(CompetenceElement& ce, const Drive& drive) {
  ce.executions++;
  emit(Event::Executed, ce);
  if (ce.child == nullptr) {
    emit(Event::Error, ce);
    return ERROR;
  }
  const Status r = executeChild(ce.child, drive);
  switch (statusOf(r)) {
    case SUCCESS:
      // "on SUCCESS, retryCount = 0"
      ce.retryCount = 0;
      emitResult(ce, r);
      return r;
    case FAIL:
      // "if retryLimit > 0 and retryCount < retryLimit, then retryCount++,
      // emit in-progress, and return IN_PROGRESS (keeping the data bits)"
      if (ce.retryLimit > 0 && ce.retryCount < ce.retryLimit) {
        ce.retryCount++;
        emit(Event::InProgress, ce);
        return withStatus(r, IN_PROGRESS);
      }
      // "otherwise retryCount = 0, emit fail, return FAIL"
      ce.retryCount = 0;
      emit(Event::Fail, ce);
      return r;
    default:
      // "ERROR and IN_PROGRESS leave retryCount as it is."
      emitResult(ce, r);
      return r;
  }
}

// §5 for an APE (no releaser, no retries).
Status Model::Impl::executeAPE(ActionPatternElement& ape, const Drive& drive) {
  ape.executions++;
  emit(Event::Executed, ape);
  if (ape.child == nullptr) {
    emit(Event::Error, ape);
    return ERROR;
  }
  const Status r = executeChild(ape.child, drive);
  emitResult(ape, r);
  return r;
}

// §6: "executions++, emit executed, then r = executeAction(actionID,
// actionValue, checkForComplete). Afterwards checkForComplete = (status(r) ==
// IN_PROGRESS). Emit the event for r (SUCCESS also successes++) and return r."
Status Model::Impl::executeActionElement(Action& a) {
  a.executions++;
  emit(Event::Executed, a);
  const Status r = executeAction(a.actionID, a.actionValue, a.checkForComplete);
  a.checkForComplete = statusOf(r) == IN_PROGRESS;
  emitResult(a, r);
  return r;
}

}  // namespace instinct::model
