#include "instinct/host/footprint.h"

#include "instinct/image.h"

namespace instinct::host {

size_t recordBytes(Kind k, int idBits) {
  return idBits == 8 ? RecordSize<uint8_t>::of(k) : RecordSize<uint16_t>::of(k);
}

namespace {

template <class Id>
Footprint footprintFor(const size_t (&n)[6]) {
  Counts<Id> c;
  size_t total = 0;
  for (uint8_t k = 0; k < kKinds; ++k) {
    c.n[k] = static_cast<Id>(n[k]);
    total += n[k];
  }
  Footprint f;
  f.records = Planner<Id>::recordBytes(c);
  f.firsts = Planner<Id>::firstBytes(c);
  f.runtime = Runtime<Id>::linkedBytes(c);
  f.ramUnion = Planner<Id>::unionBytes(c);
  f.counters = total * sizeof(ElementCounters);
  f.monitorFlags = (total * 6 + 7) / 8;
  f.imageHeader = kImageHeaderBytes;
  f.imageCrc = kImageCrcBytes;
  f.image = imageBytes(c);
  return f;
}

}  // namespace

Footprint footprint(const size_t (&n)[6], int idBits) {
  return idBits == 8 ? footprintFor<uint8_t>(n) : footprintFor<uint16_t>(n);
}

Footprint footprint(const PlanDesc& plan, int idBits) {
  size_t n[6] = {};
  for (const ElementDesc& e : plan.elements) ++n[kindIndex(e.kind)];
  return footprint(n, idBits);
}

}  // namespace instinct::host
