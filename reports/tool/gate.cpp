#include "gate.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

namespace instinct::report {

namespace fs = std::filesystem;

namespace {
constexpr const char* kSharedPrefix = "{shared}/";

bool startsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

std::string valueText(const json& v) {
  if (v.is_null()) return "missing";
  if (v.is_number_float()) {
    std::ostringstream s;
    s << v.get<double>();
    return s.str();
  }
  return v.dump();
}
}  // namespace

bool Roots::inCorpus(const std::string& ref) const { return startsWith(ref, kSharedPrefix); }

std::string Roots::resolve(const std::string& ref) const {
  if (inCorpus(ref)) return (fs::path(shared) / ref.substr(std::string(kSharedPrefix).size())).string();
  if (fs::path(ref).is_absolute()) return ref;
  return (fs::path(root) / ref).string();
}

std::string planLabel(const std::string& ref) {
  std::string s = startsWith(ref, kSharedPrefix) ? ref.substr(std::string(kSharedPrefix).size()) : ref;
  if (s.size() > 5 && s.compare(s.size() - 5, 5, ".inst") == 0) s.resize(s.size() - 5);
  return s;
}

BenchSpec BudgetEntry::spec(const Roots& roots) const {
  BenchSpec s;
  s.plan = roots.resolve(plan);
  for (const std::string& sc : scenarios) s.scenarios.push_back(roots.resolve(sc));
  s.target = target;
  s.engine = engine;
  s.ids = ids;
  return s;
}

Budget readBudget(const std::string& file) {
  Budget b;
  b.file = file;
  b.raw = readJsonFile(file);
  const Field top(b.raw, file);
  if (top["schema"].string() != kBudgetSchema)
    top["schema"].fail(std::string("expected \"") + kBudgetSchema + "\"");
  if (top.has("margin_percent")) b.marginPercent = top["margin_percent"].number();
  const Field entries = top["entries"];
  std::set<std::string> labels;
  for (size_t i = 0; i < entries.size(); ++i) {
    const Field e = entries.at(i);
    BudgetEntry x;
    x.plan = e["plan"].string();
    const Field scs = e["scenarios"];
    if (scs.size() == 0) scs.fail("expected at least one scenario");
    for (size_t k = 0; k < scs.size(); ++k) x.scenarios.push_back(scs.at(k).string());
    x.target = e["target"].string();
    if (x.target == "host") e["target"].fail("host figures are wall-clock times, which are reported, never gated");
    if (x.target != "atmega2560" && x.target != "atmega328p") e["target"].fail("expected atmega2560 or atmega328p");
    x.engine = e["engine"].string();
    if (x.engine != "core" && x.engine != "image") e["engine"].fail("expected core or image");
    x.ids = static_cast<int>(e["ids"].integer());
    if (x.ids != 8 && x.ids != 16) e["ids"].fail("expected 8 or 16");
    if (e.has("name")) x.name = e["name"].string();
    x.label = x.name.empty() ? planLabel(x.plan) + " " + x.target + " " + x.engine + " ids" + std::to_string(x.ids)
                             : x.name;
    if (!labels.insert(x.label).second)
      e.fail("a second entry for " + x.label + "; give one of them a \"name\"");
    const Field limits = e["budget"];
    if (!limits.raw().is_object()) limits.fail("expected an object of figure: limit");
    for (auto it = limits.raw().begin(); it != limits.raw().end(); ++it) {
      const Field f = limits[it.key().c_str()];
      if (!isGatedFigure(it.key())) f.fail("not a figure the gate knows (see reports/SCHEMA.md)");
      if (it.key() == "trace_matches_host") {
        if (!f.boolean()) f.fail("must be true: a release whose AVR trace differs never passes");
      } else if (f.number() < 0) {
        f.fail("expected a count >= 0");
      }
    }
    x.limits = limits.raw();
    x.measured = e.has("measured") ? e["measured"].raw() : json(nullptr);
    b.entries.push_back(std::move(x));
  }
  return b;
}

std::vector<EntryFigures> measure(const Budget& budget, const Roots& roots, const BenchRunner& run,
                                  Progress& progress) {
  std::vector<EntryFigures> out;
  for (const BudgetEntry& e : budget.entries) {
    EntryFigures f;
    f.label = e.label;
    const BenchSpec spec = e.spec(roots);
    if (roots.inCorpus(e.plan) && !fs::exists(spec.plan)) {
      f.skipped = true;
      f.error = spec.plan + " is absent (the corpus, INSTINCT_SHARED_PLANS)";
      progress.step("gate: " + e.label + ": SKIPPED, " + f.error);
      out.push_back(f);
      continue;
    }
    const BenchRun r = run(spec);
    f.command = r.command;
    f.ok = r.ok;
    f.error = r.error;
    f.values = gatedValues(r.bench);
    progress.step("gate: " + e.label + (r.ok ? "" : ": FAILED: " + r.error));
    out.push_back(f);
  }
  return out;
}

json figuresJson(const std::vector<EntryFigures>& figures) {
  json j;
  j["schema"] = kFiguresSchema;
  j["entries"] = json::array();
  for (const EntryFigures& f : figures) {
    json e;
    e["label"] = f.label;
    e["skipped"] = f.skipped;
    e["ok"] = f.ok;
    e["error"] = f.error.empty() ? json(nullptr) : json(f.error);
    e["figures"] = f.values.is_null() ? json::object() : f.values;
    e["command"] = f.command;
    j["entries"].push_back(e);
  }
  return j;
}

std::vector<EntryFigures> readFigures(const std::string& file) {
  const json raw = readJsonFile(file);
  const Field top(raw, file);
  if (top["schema"].string() != kFiguresSchema) top["schema"].fail(std::string("expected \"") + kFiguresSchema + "\"");
  std::vector<EntryFigures> out;
  const Field entries = top["entries"];
  for (size_t i = 0; i < entries.size(); ++i) {
    const Field e = entries.at(i);
    EntryFigures f;
    f.label = e["label"].string();
    f.skipped = e["skipped"].boolean();
    f.ok = e["ok"].boolean();
    if (!e["error"].isNull()) f.error = e["error"].string();
    const Field values = e["figures"];
    if (!values.raw().is_object()) values.fail("expected an object of figure: value");
    f.values = values.raw();
    out.push_back(f);
  }
  return out;
}

std::string Excess::line() const {
  std::ostringstream s;
  s << label << ": " << figure << ", budget " << valueText(budget) << ", value " << valueText(value);
  if (budget.is_number() && value.is_number() && budget.get<double>() > 0)
    s << " (" << std::showpos << std::fixed << std::setprecision(1)
      << 100 * (value.get<double>() / budget.get<double>() - 1) << "%)";
  if (!note.empty()) s << " (" << note << ")";
  return s.str();
}

GateResult compare(const Budget& budget, const std::vector<EntryFigures>& figures) {
  GateResult r;
  for (const BudgetEntry& e : budget.entries) {
    const EntryFigures* f = nullptr;
    for (const EntryFigures& x : figures)
      if (x.label == e.label) f = &x;
    if (!f) {
      r.exceeded.push_back({e.label, "run", "measured", nullptr, "no figures for this entry"});
      continue;
    }
    if (f->skipped) {
      r.skipped.push_back(e.label + " (" + f->error + ")");
      continue;
    }
    ++r.entries;
    if (!f->ok && f->values.value("trace_matches_host", json(nullptr)).is_null()) {
      r.exceeded.push_back({e.label, "run", "succeeds", "failed", f->error});
      continue;
    }
    for (const GatedFigure& g : gatedFigures()) {
      if (!e.limits.contains(g.name)) continue;
      ++r.figures;
      const json& limit = e.limits[g.name];
      const json value = f->values.contains(g.name) ? f->values[g.name] : json(nullptr);
      const bool within = limit.is_boolean() ? value.is_boolean() && value.get<bool>() == limit.get<bool>()
                                             : value.is_number() && value.get<double>() <= limit.get<double>();
      if (!within) r.exceeded.push_back({e.label, g.name, limit, value, ""});
    }
  }
  return r;
}

std::string gateText(const GateResult& r, const Budget& budget) {
  std::ostringstream s;
  for (const std::string& k : r.skipped) s << "gate: skipped " << k << "\n";
  if (r.passed()) {
    s << "gate: PASSED: " << r.figures << " figures of " << r.entries << " runs within " << budget.file << "\n";
    return s.str();
  }
  s << "gate: FAILED: " << r.exceeded.size() << " figure" << (r.exceeded.size() == 1 ? "" : "s") << " over "
    << budget.file << " (figure, budget, value):\n";
  for (const Excess& x : r.exceeded) s << "  " << x.line() << "\n";
  s << "A slower, larger or different release: fix it, or if the change is meant, raise the budget\n"
       "(reports/README.md, \"Updating the budget\").\n";
  return s.str();
}

int64_t applyMargin(int64_t value, double marginPercent) {
  const double x = static_cast<double>(value) * (1 + marginPercent / 100);
  // Rounded so that the limit is on the margin's side of the value; the
  // small epsilon keeps 100 * 1.02 at 102, not 103.
  int64_t limit = marginPercent >= 0 ? static_cast<int64_t>(std::ceil(x - 1e-9)) : static_cast<int64_t>(std::floor(x + 1e-9));
  if (marginPercent < 0 && limit >= value && value > 0) limit = value - 1;
  return limit < 0 ? 0 : limit;
}

json rewriteBudget(const Budget& budget, const std::vector<EntryFigures>& figures, double marginPercent,
                   const std::string& stamp) {
  json out = budget.raw;
  out["margin_percent"] = marginPercent;
  out["updated"] = stamp;
  for (size_t i = 0; i < budget.entries.size(); ++i) {
    const BudgetEntry& e = budget.entries[i];
    const EntryFigures* f = nullptr;
    for (const EntryFigures& x : figures)
      if (x.label == e.label) f = &x;
    if (!f) throw InputError(budget.file + ": entry " + e.label + ": no figures were measured for it");
    if (f->skipped) continue;  // kept as it is: the corpus is absent here
    if (!f->ok) throw InputError(budget.file + ": entry " + e.label + ": its run failed (" + f->error +
                                 "); a budget is set only from runs that pass");
    json limits, measured;
    for (const GatedFigure& g : gatedFigures()) {
      const json& v = f->values.contains(g.name) ? f->values[g.name] : json(nullptr);
      if (v.is_boolean()) {
        limits[g.name] = true;
        measured[g.name] = v;
      } else if (v.is_number()) {
        const int64_t n = static_cast<int64_t>(std::llround(v.get<double>()));
        limits[g.name] = applyMargin(n, marginPercent);
        measured[g.name] = n;
      }
    }
    out["entries"][i]["budget"] = limits;
    out["entries"][i]["measured"] = measured;
  }
  return out;
}

}  // namespace instinct::report
