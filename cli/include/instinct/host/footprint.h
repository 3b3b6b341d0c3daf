// Bytes a plan takes in each layout: the figures `instinct info` and the
// reports print. The core's structures are packed, so these are the same on
// AVR and on the host; they come from the core's own size functions.
#pragma once
#include <cstddef>

#include "instinct/host/plan_desc.h"

namespace instinct::host {

struct Footprint {
  size_t records = 0;       // the plan's element records
  size_t firsts = 0;        // where each pattern's and competence's children start
  size_t runtime = 0;       // linked runtime state, counters and flags excluded
  size_t ramUnion = 0;      // RAM planner: firsts + the larger of runtime and build-time parent IDs
  size_t counters = 0;      // executions/successes, 4 bytes per element
  size_t monitorFlags = 0;  // six bits per element
  size_t imageHeader = 0;   // binary image header
  size_t imageCrc = 0;      // its CRC-32 trailer
  size_t image = 0;         // the whole image: header, records, firsts, levels, CRC (instinct::imageBytes)
  // Plan built in RAM by the text commands: everything in RAM.
  size_t ramLayout(bool withCounters) const {
    return records + ramUnion + (withCounters ? counters + monitorFlags : 0);
  }
  // Plan as an image in flash or EEPROM: only the runtime state in RAM.
  size_t imageBytes() const { return image; }
  size_t imageRam(bool withCounters) const { return runtime + (withCounters ? counters + monitorFlags : 0); }
};

// Counts per kind, indexed by Kind.
Footprint footprint(const size_t (&count)[6], int idBits);
Footprint footprint(const PlanDesc& plan, int idBits);
size_t recordBytes(Kind k, int idBits);

}  // namespace instinct::host
