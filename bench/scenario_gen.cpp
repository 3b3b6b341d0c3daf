#include "scenario_gen.h"

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "instinct/host/trace.h"

namespace instinct::bench {

namespace {

// splitmix64: tiny, and the same sequence everywhere (std distributions are
// not specified bit for bit).
struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }
};

int32_t clamp16(int64_t v) { return static_cast<int32_t>(std::clamp<int64_t>(v, -32768, 32767)); }

host::Directive directive(host::Directive::Type type, uint32_t a, int32_t b = 0) {
  host::Directive d;
  d.type = type;
  d.a = a;
  d.b = b;
  return d;
}

}  // namespace

host::Scenario randomScenario(const host::PlanDesc& plan, uint32_t cycles, uint64_t seed) {
  // Values worth reading for each sense: around every threshold that reads it.
  std::map<uint32_t, std::set<int32_t>> values;
  auto releaser = [&](int32_t senseID, int32_t cmp, int32_t t, int32_t h, int32_t flex) {
    if (cmp == CMP_TR || cmp == CMP_FL) return;  // reads no sense
    std::set<int32_t>& v = values[static_cast<uint32_t>(senseID)];
    for (int64_t band : {0, h, flex})
      for (int64_t x : {t - band - 1, t - band, t - band + 1, t + band - 1, t + band, t + band + 1})
        v.insert(clamp16(x));
  };
  std::set<uint32_t> actions;
  for (const host::ElementDesc& e : plan.elements) {
    using namespace host;
    if (e.kind == Kind::Drive)
      releaser(e[drive_field::senseID], e[drive_field::comparator], e[drive_field::senseValue],
               e[drive_field::hysteresis], e[drive_field::flexHysteresis]);
    else if (e.kind == Kind::CompetenceElement)
      releaser(e[ce_field::senseID], e[ce_field::comparator], e[ce_field::senseValue], e[ce_field::hysteresis],
               e[ce_field::flexHysteresis]);
    else if (e.kind == Kind::Action)
      actions.insert(static_cast<uint32_t>(e[action_field::actionID]));
  }
  std::vector<std::pair<uint32_t, std::vector<int32_t>>> senses;
  for (auto& [id, v] : values) senses.push_back({id, std::vector<int32_t>(v.begin(), v.end())});

  Rng rng{seed};
  host::Scenario s;
  auto setSense = [&](const std::pair<uint32_t, std::vector<int32_t>>& sense) {
    const auto& v = sense.second;
    s.directives.push_back(directive(host::Directive::Sense, sense.first, v[rng.below(static_cast<uint32_t>(v.size()))]));
  };
  // Mostly success: a plan whose actions always fail or wait never climbs.
  auto setAction = [&](uint32_t id) {
    const uint32_t r = rng.below(20);
    const Status st = r < 12 ? SUCCESS : r < 17 ? IN_PROGRESS : r < 19 ? FAIL : ERROR;
    s.directives.push_back(directive(host::Directive::Action, id, st));
  };
  for (const auto& sense : senses) setSense(sense);
  for (uint32_t c = 0; c < cycles; ++c) {
    if (c > 0) {
      for (const auto& sense : senses)
        if (rng.below(6) == 0) setSense(sense);
      for (uint32_t id : actions)
        if (rng.below(10) == 0) setAction(id);
      if (c % 4 == 0) s.directives.push_back(directive(host::Directive::Timers, 1));
    }
    s.directives.push_back(directive(host::Directive::Cycle, 1));
  }
  return s;
}

std::string scenarioText(const host::Scenario& s) {
  std::string out;
  for (const host::Directive& d : s.directives) {
    switch (d.type) {
      case host::Directive::Sense: out += "sense " + std::to_string(d.a) + " " + std::to_string(d.b); break;
      case host::Directive::Action:
        out += "action " + std::to_string(d.a) + " " + host::statusLetter(static_cast<Status>(d.b));
        break;
      case host::Directive::Timers: out += "timers " + std::to_string(d.a); break;
      case host::Directive::Cycle: out += "cycle " + std::to_string(d.a); break;
    }
    out += '\n';
  }
  return out;
}

host::Scenario repeated(const host::Scenario& s, uint32_t times) {
  // What a run leaves in the world must not leak into the next one.
  std::set<uint32_t> senses, actions;
  for (const host::Directive& d : s.directives) {
    if (d.type == host::Directive::Sense) senses.insert(d.a);
    if (d.type == host::Directive::Action) actions.insert(d.a);
  }
  host::Scenario out;
  for (uint32_t i = 0; i < times; ++i) {
    if (i > 0) {
      for (uint32_t id : senses) out.directives.push_back(directive(host::Directive::Sense, id, 0));
      for (uint32_t id : actions) out.directives.push_back(directive(host::Directive::Action, id, SUCCESS));
    }
    out.directives.insert(out.directives.end(), s.directives.begin(), s.directives.end());
  }
  return out;
}

host::Scenario truncated(const host::Scenario& s, uint64_t maxCycles) {
  host::Scenario out;
  uint64_t left = maxCycles;
  for (const host::Directive& d : s.directives) {
    if (d.type != host::Directive::Cycle) {
      out.directives.push_back(d);
      continue;
    }
    if (left == 0) break;
    host::Directive c = d;
    c.a = static_cast<uint32_t>(std::min<uint64_t>(d.a, left));
    left -= c.a;
    out.directives.push_back(c);
  }
  return out;
}

}  // namespace instinct::bench
