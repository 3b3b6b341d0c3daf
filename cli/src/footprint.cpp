#include "instinct/host/footprint.h"

#include "instinct/image.h"

namespace instinct::host {

size_t recordBytes(Kind k, int idBits) {
  return idBits == 8 ? RecordSize<uint8_t>::of(k) : RecordSize<uint16_t>::of(k);
}

Footprint footprint(const size_t (&n)[6], int idBits) {
  const size_t w = idBits == 8 ? 1 : 2;
  auto c = [&](Kind k) { return n[kindIndex(k)]; };
  Footprint f;
  size_t total = 0;
  for (uint8_t k = 0; k < kKinds; ++k) {
    f.records += n[k] * recordBytes(static_cast<Kind>(k), idBits);
    total += n[k];
  }
  // Mirrors Runtime<Id> with AVR packing: DriveRt (2 + 3w + 1) and the drive
  // order (w), CERt (1 + w), one current index per competence and pattern,
  // one bit per action.
  f.runtime = c(Kind::Drive) * (2 + 3 * w + 1 + w) + c(Kind::CompetenceElement) * (1 + w) +
              (c(Kind::Competence) + c(Kind::ActionPattern)) * w + (c(Kind::Action) + 7) / 8;
  f.counters = total * sizeof(ElementCounters);
  f.monitorFlags = total;
  f.imageHeader = kImageHeaderBytes;
  return f;
}

Footprint footprint(const PlanDesc& plan, int idBits) {
  size_t n[6] = {};
  for (const ElementDesc& e : plan.elements) ++n[kindIndex(e.kind)];
  return footprint(n, idBits);
}

}  // namespace instinct::host
