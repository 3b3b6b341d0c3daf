// SPEC §3 Releasers and latching (Flexible Sense Hysteresis).
#include "tree.h"

namespace instinct::model {

// `checkReleaser(r, drive)` decides whether releaser `r` (owned by `owner`, a
// Drive or a CE) releases, inside the subtree of `drive`.
Status Model::Impl::checkReleaser(Releaser& r, const Element& owner, const Drive& drive) {
  // 1. Comparator TR: latched = true, emit a sense event with value 0,
  //    return SUCCESS. No sense is read.
  if (r.comparator == CMP_TR) {
    r.latched = true;
    emitSense(owner, r, 0);
    return SUCCESS;
  }
  // 2. Comparator FL: latched = false, emit a sense event with value 0,
  //    return FAIL. No sense is read.
  if (r.comparator == CMP_FL) {
    r.latched = false;
    emitSense(owner, r, 0);
    return FAIL;
  }
  // 3. If drive.status == NOT_RUNNING, set latched = false first.
  if (drive.status == DriveStatus::NotRunning) r.latched = false;
  // 4. Read the sense once.
  const int16_t v = readSense(r.senseID);
  // 5. h = flexLatchHysteresis if the drive is INTERRUPTED, else hysteresis.
  const int64_t h = drive.status == DriveStatus::Interrupted ? r.flexLatchHysteresis : r.hysteresis;
  // 6. With t = senseValue (in at least 32 bits: no wrap near the limits).
  int64_t t = r.senseValue;
  bool released = false;
  bool badComparator = false;
  switch (r.comparator) {
    case CMP_EQ: released = v == t; break;
    case CMP_NE: released = v != t; break;
    case CMP_GT:
      if (r.latched) t = t - h;
      released = v > t;
      break;
    case CMP_LT:
      if (r.latched) t = t + h;
      released = v < t;
      break;
    default: badComparator = true; break;  // "the result is ERROR (not released)"
  }
  // 7. latched = released; emit a sense event with v; return.
  r.latched = released;
  emitSense(owner, r, v);
  if (badComparator) return ERROR;
  return released ? SUCCESS : FAIL;
}

}  // namespace instinct::model
