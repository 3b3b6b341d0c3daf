// SPEC §4 One plan cycle (`runPlan`).
#include "tree.h"

namespace instinct::model {

namespace {

// Step 2: "Among Drives with checked == false, take the one with the highest
// runtimePriority, the first in plan order on a tie. Only a priority greater
// than 0 can be taken."
Drive* highestUncheckedDrive(const std::vector<Drive*>& drives) {
  Drive* best = nullptr;
  for (Drive* d : drives) {  // plan order
    if (d->checked || d->runtimePriority == 0) continue;
    if (best == nullptr || d->runtimePriority > best->runtimePriority) best = d;
  }
  return best;
}

// Step 3: the frequency gate.
bool frequencyGatePasses(Drive& d) {
  // "it passes if status == RUNNING"
  if (d.status == DriveStatus::Running) return true;
  // "otherwise it passes iff intervalCounter == 0, and then intervalCounter =
  // interval (quirk: the counter restarts even when the releaser then fails)"
  if (d.intervalCounter != 0) return false;
  d.intervalCounter = d.interval;
  return true;
}

}  // namespace

Status Model::Impl::runPlan() {
  // 1. Clear `checked` on every Drive.
  for (Drive* d : drives) d->checked = false;
  for (;;) {
    // 2. "If none is left, the cycle returns FAIL (0): no Drive ran."
    Drive* drive = highestUncheckedDrive(drives);
    if (drive == nullptr) return FAIL;
    // 3. and 4. "If the gate failed the releaser is not read."
    const bool gate = frequencyGatePasses(*drive);
    const bool released =
        gate && statusOf(checkReleaser(drive->releaser, *drive, *drive)) == SUCCESS;
    if (gate && released) {
      // 5. The Drive runs.
      // "every other Drive whose status is RUNNING becomes INTERRUPTED"
      for (Drive* other : drives)
        if (other != drive && other->status == DriveStatus::Running) other->status = DriveStatus::Interrupted;
      // "execute the Drive (§5) — its own status is still what it was before
      // this cycle while its subtree runs"
      const Status r = executeDrive(*drive);
      if (statusOf(r) == IN_PROGRESS) {
        drive->status = DriveStatus::Running;
      } else {
        drive->status = DriveStatus::NotRunning;
        drive->releaser.latched = false;
        if (drive->rampInterval != 0 && statusOf(r) == SUCCESS) drive->runtimePriority = drive->priority;
      }
      // "the cycle returns the Drive's result. At most one Drive runs per cycle."
      return r;
    }
    // 6. "Otherwise the Drive becomes NOT_RUNNING, its releaser's latched =
    // false, checked = true, and selection continues at step 2."
    drive->status = DriveStatus::NotRunning;
    drive->releaser.latched = false;
    drive->checked = true;
  }
}

}  // namespace instinct::model
