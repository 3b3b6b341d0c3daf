// SPEC §10 Monitoring (transparency), and the two calls into the world.
#include "tree.h"

namespace instinct::model {

namespace {

// "An event is delivered to the monitor when its global flag or the
// element's flag is set ... Nothing is delivered when no monitor is
// attached."
bool delivered(const Monitor* monitor, uint8_t globalFlags, const Element& el, Event e) {
  if (monitor == nullptr || monitor->onEvent == nullptr) return false;
  return ((globalFlags | el.monitorFlags) & eventBit(e)) != 0;
}

}  // namespace

// "The monitor receives the element (kind, ID and fields)".
void Model::Impl::emit(Event e, const Element& el) const {
  if (!delivered(monitor, globalFlags, el, e)) return;
  MonitorEvent m{};
  m.event = e;
  m.kind = el.kind;
  m.id = static_cast<uint16_t>(el.id);
  m.index = 0;
  m.senseID = 0;
  m.value = 0;
  monitor->onEvent(monitor->context, m);
}

// "... or, for *sense*, the releaser and the value read"; "for *sense*, the
// flag of the element that owns the releaser".
void Model::Impl::emitSense(const Element& owner, const Releaser& r, int16_t value) const {
  if (!delivered(monitor, globalFlags, owner, Event::Sense)) return;
  MonitorEvent m{};
  m.event = Event::Sense;
  m.kind = owner.kind;
  m.id = static_cast<uint16_t>(owner.id);
  m.index = 0;
  m.senseID = static_cast<uint16_t>(r.senseID);
  m.value = value;
  monitor->onEvent(monitor->context, m);
}

// "Emit the event for the result (*success* also does `successes++`)" (§5,
// §6). "Counters count regardless of flags" (§10).
void Model::Impl::emitResult(Element& el, Status r) {
  switch (statusOf(r)) {
    case SUCCESS:
      el.successes++;
      emit(Event::Success, el);
      break;
    case IN_PROGRESS: emit(Event::InProgress, el); break;
    case FAIL: emit(Event::Fail, el); break;
    default: emit(Event::Error, el); break;
  }
}

// §3 step 4: `v = readSense(senseID)`. With no world attached every sense
// reads 0.
int16_t Model::Impl::readSense(uint32_t senseID) const {
  if (env.readSense == nullptr) return 0;
  return env.readSense(env.context, static_cast<uint16_t>(senseID));
}

// §6: `executeAction(actionID, actionValue, checkForComplete)`. With no world
// attached an action fails.
Status Model::Impl::executeAction(uint32_t actionID, int32_t actionValue, bool checkForComplete) const {
  if (env.executeAction == nullptr) return FAIL;
  return env.executeAction(env.context, static_cast<uint16_t>(actionID), static_cast<int16_t>(actionValue),
                           checkForComplete);
}

}  // namespace instinct::model
