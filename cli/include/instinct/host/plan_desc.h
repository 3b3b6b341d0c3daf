// The host's description of a plan: every element with its fields, in plan
// order, as the text commands gave them. The reference model, the checks and
// the reports read this; the core never does.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "instinct/types.h"

namespace instinct::host {

// Field positions in each kind's `A` command.
namespace drive_field {
enum { id, child, priority, interval, senseID, comparator, senseValue, hysteresis, flexHysteresis,
       rampIncrement, urgencyMultiplier, rampInterval };
}
namespace competence_field {
enum { id, useOR };
}
namespace ce_field {
enum { id, parent, child, priority, retryLimit, senseID, comparator, senseValue, hysteresis,
       flexHysteresis };
}
namespace pattern_field {
enum { id };
}
namespace ape_field {
enum { id, parent, child, order };
}
namespace action_field {
enum { id, actionID, actionValue };
}

struct ElementDesc {
  Kind kind = Kind::Action;
  std::vector<int32_t> fields;  // command order; signed fields are signed
  int line = 0;                 // line of its `A` command, 0 when not from a file
  uint32_t id() const { return static_cast<uint32_t>(fields.at(0)); }
  int32_t operator[](int i) const { return fields.at(static_cast<size_t>(i)); }
};

struct PlanDesc {
  int idBits = 8;
  uint16_t planId = 0;
  std::vector<ElementDesc> elements;  // plan order

  uint32_t maxId() const { return idBits == 8 ? 0xFFu : 0xFFFFu; }
  const ElementDesc* find(uint32_t id) const;
  size_t count(Kind k) const;
  std::vector<const ElementDesc*> ofKind(Kind k) const;  // plan order
};

// Names from PELEM / RACTION / RSENSE lines (SPEC §11).
struct Names {
  std::map<uint32_t, std::string> elements, actions, senses;
  std::map<uint32_t, int> elementLines, actionLines, senseLines;  // where each was given
  bool empty() const { return elements.empty() && actions.empty() && senses.empty(); }
  // "name(id)" when known, else the number.
  std::string element(uint32_t id) const;
  std::string action(uint32_t id) const;
  std::string sense(uint32_t id) const;
};

const char* kindName(Kind k);            // "Drive", "Competence", ...
const char* kindCommand(Kind k);         // "A D", "A C", ...
const char* fieldName(Kind k, size_t i); // "priority", ...
size_t fieldCount(Kind k);

}  // namespace instinct::host
