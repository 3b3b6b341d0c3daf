#include "bench_profile.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace instinct::cli {

namespace {

double tenth(double x) { return std::round(x * 10) / 10; }

}  // namespace

void addProfile(nlohmann::ordered_json& j, std::vector<std::string>& text,
                const std::vector<avrbench::ElfFunction>& functions, const ProfilePhase& phase) {
  using json = nlohmann::ordered_json;
  const avrbench::Profile& p = *phase.profile;
  // Every function the phase touched, the costliest first.
  std::vector<size_t> rows;
  for (size_t i = 0; i < p.functions.size(); ++i) {
    const avrbench::ProfileFunction& f = p.functions[i];
    if (f.self || f.calls || f.inclusive) rows.push_back(i);
  }
  auto name = [&](size_t i) { return i < functions.size() ? functions[i].name : std::string("(no symbol)"); };
  std::stable_sort(rows.begin(), rows.end(), [&](size_t a, size_t b) {
    const avrbench::ProfileFunction &x = p.functions[a], &y = p.functions[b];
    return x.self != y.self ? x.self > y.self : x.inclusive > y.inclusive;
  });
  const double total = static_cast<double>(p.cycles), entries = static_cast<double>(p.entries);
  auto percent = [&](uint64_t c) { return total > 0 ? tenth(100.0 * static_cast<double>(c) / total) : 0.0; };
  auto perEntry = [&](uint64_t c) { return entries > 0 ? tenth(static_cast<double>(c) / entries) : 0.0; };

  json list = json::array();
  for (size_t i : rows) {
    const avrbench::ProfileFunction& f = p.functions[i];
    json r;
    r["function"] = name(i);
    r["address"] = i < functions.size() ? json(functions[i].address) : json(nullptr);
    r["self_cycles"] = f.self;
    r["self_percent"] = percent(f.self);
    r["calls"] = f.calls;
    r["self_per_" + phase.per] = perEntry(f.self);
    r["inclusive_cycles"] = f.inclusive;
    r["inclusive_percent"] = percent(f.inclusive);
    r["stack_bytes"] = f.stack;
    list.push_back(r);
  }
  j[phase.key] = list;
  json t;
  t["calls"] = p.entries;
  t["net_cycles"] = phase.netCycles;
  t["profiled_cycles"] = p.cycles;
  j["profile_totals"][phase.name] = t;

  std::ostringstream h;
  h << "profile, " << phase.title << ": " << p.entries << " " << (phase.per == "cycle" ? "plan cycle" : "call")
    << (p.entries == 1 ? "" : "s") << ", " << p.cycles << " CPU cycles charged to functions (net total "
    << phase.netCycles << ")";
  text.push_back("");
  text.push_back(h.str());
  std::ostringstream c;
  c << std::setw(10) << "self" << std::setw(7) << "%" << std::setw(9) << "calls" << std::setw(11)
    << ("self/" + phase.per) << std::setw(11) << "inclusive" << std::setw(7) << "%" << std::setw(7) << "stack"
    << "  function";
  text.push_back(c.str());
  for (size_t i : rows) {
    const avrbench::ProfileFunction& f = p.functions[i];
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << std::setw(10) << f.self << std::setw(7) << percent(f.self)
      << std::setw(9) << f.calls << std::setw(11) << perEntry(f.self) << std::setw(11) << f.inclusive << std::setw(7)
      << percent(f.inclusive) << std::setw(7) << f.stack << "  " << name(i);
    text.push_back(o.str());
  }
  if (phase.name == "plan")
    text.push_back("  (self: cycles with the PC in the function, callbacks excluded; calls: CALL/RCALL/ICALL/EICALL "
                   "into it and jumps to its first address; inclusive: while on the shadow call stack; stack: deepest "
                   "bytes below the caller's SP with the PC in it)");
}

}  // namespace instinct::cli
