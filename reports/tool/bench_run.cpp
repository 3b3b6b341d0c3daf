#include "bench_run.h"

#include "process.h"

namespace instinct::report {

std::vector<std::string> BenchSpec::command(const std::string& instinct) const {
  std::vector<std::string> c = {instinct, "bench", plan};
  for (const std::string& s : scenarios) {
    c.push_back("--scenario");
    c.push_back(s);
  }
  for (const std::string& a : {std::string("--target"), target, std::string("--engine"), engine,
                               std::string("--ids"), std::to_string(ids), std::string("--format"), std::string("json")})
    c.push_back(a);
  if (lenient) c.push_back("--lenient");
  return c;
}

std::string BenchSpec::key() const { return commandLine(command("instinct")); }

BenchRun runBench(const std::string& instinct, const BenchSpec& spec) {
  BenchRun r;
  r.command = spec.command(instinct);
  const ProcessResult p = runProcess(r.command);
  r.seconds = p.seconds;
  // The bench prints its JSON even when the traces differ (exit status 1),
  // so that the difference is reported rather than lost.
  try {
    if (!p.out.empty()) r.bench = json::parse(p.out);
  } catch (const json::parse_error&) {
    r.bench = nullptr;
  }
  std::string err = p.err;
  while (!err.empty() && err.back() == '\n') err.pop_back();
  if (p.status == 0 && r.bench.is_object()) {
    r.ok = true;
  } else if (r.bench.is_object() && r.bench.value("trace_matches_host", true) == false) {
    r.error = "the AVR trace differs from the host's";
  } else {
    r.error = err.empty() ? "exit status " + std::to_string(p.status) : err;
    r.bench = nullptr;
  }
  return r;
}

const std::vector<GatedFigure>& gatedFigures() {
  static const std::vector<GatedFigure> figures = {
      {"net_cycles_median", "CPU cycles per plan cycle, median, callbacks excluded"},
      {"net_cycles_max", "CPU cycles per plan cycle, max, callbacks excluded"},
      {"stack_bytes", "stack below runPlan's caller, callbacks excluded"},
      {"plan_ram_bytes", "the plan's RAM (S S, or the image's runtime state)"},
      {"static_ram_bytes", ".data + .bss of the bench firmware"},
      {"flash_bytes", "flash the core adds (bench ELF minus baseline ELF)"},
      {"load_cycles", "CPU cycles to load the plan: the text commands and check(), or the image's attach"},
      {"trace_matches_host", "the AVR's trace equals instinct run's (must be true)"},
  };
  return figures;
}

bool isGatedFigure(const std::string& name) {
  for (const GatedFigure& f : gatedFigures())
    if (name == f.name) return true;
  return false;
}

json gatedValues(const json& bench) {
  auto get = [&](const char* key, const char* sub = nullptr) -> json {
    if (!bench.is_object() || !bench.contains(key)) return nullptr;
    const json& v = bench[key];
    if (!sub) return v.is_number() || v.is_boolean() ? v : json(nullptr);
    return v.is_object() && v.contains(sub) && v[sub].is_number() ? v[sub] : json(nullptr);
  };
  json j;
  j["net_cycles_median"] = get("net_cycles", "median");
  j["net_cycles_max"] = get("net_cycles", "max");
  j["stack_bytes"] = get("stack_bytes");
  j["plan_ram_bytes"] = get("plan_ram_bytes");
  j["static_ram_bytes"] = get("static_ram_bytes");
  j["flash_bytes"] = get("flash_bytes");
  j["load_cycles"] = get("load_cycles");
  j["trace_matches_host"] = get("trace_matches_host");
  return j;
}

}  // namespace instinct::report
