// SPEC §9 Timers and Dynamic Drive Reprioritisation (`processTimers(t)`).
#include <algorithm>

#include "tree.h"

namespace instinct::model {

namespace {

// max(0, counter - t)
uint32_t countDown(uint32_t counter, uint32_t t) { return counter > t ? counter - t : 0; }

}  // namespace

void Model::Impl::processTimers(uint16_t t) {
  // "For every Drive, in plan order:"
  for (Drive* d : drives) {
    // 1. "If interval != 0: intervalCounter = max(0, intervalCounter - t)."
    if (d->interval != 0) d->intervalCounter = countDown(d->intervalCounter, t);
    // 2. "If rampInterval != 0: rampCounter = max(0, rampCounter - t); when
    //    it is 0, ..."
    if (d->rampInterval != 0) {
      d->rampCounter = countDown(d->rampCounter, t);
      if (d->rampCounter == 0) {
        // "rampCounter = rampInterval"
        d->rampCounter = d->rampInterval;
        // "then runtimePriority = min(MAX, runtimePriority + rampIncrement)"
        d->runtimePriority = std::min(MAX, d->runtimePriority + d->rampIncrement);
        // "then, if the Drive's releaser is latched and urgencyMultiplier !=
        // 0, runtimePriority = min(MAX, runtimePriority + runtimePriority *
        // urgencyMultiplier / 32) (integer division, computed in unsigned 32
        // bits)"
        if (d->releaser.latched && d->urgencyMultiplier != 0) {
          const uint32_t rp = d->runtimePriority;
          d->runtimePriority = std::min(MAX, rp + rp * d->urgencyMultiplier / 32u);
        }
      }
    }
  }
}

}  // namespace instinct::model
