// instinct info: element counts, highest ID and bytes per layout.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "instinct/host/footprint.h"
#include "instinct/host/plan_file.h"

namespace instinct::cli {

namespace {
int exitCode_ = 0;

struct InfoOptions {
  std::string plan;
  bool lenient = false;
  std::string format = "text";
};

template <class Id>
bool load(const InfoOptions& o, host::HostPlanner<Id>& p, host::Diagnostics& diags) {
  return p.loadFile(o.plan, o.lenient, diags);
}

// One layout's figures, as JSON. The per-element figures are fractional (an
// action's runtime state is one bit), the plan's totals whole bytes.
nlohmann::ordered_json layoutJson(const host::Footprint& f, size_t per) {
  auto v = [per](size_t bytes) {
    return per == 1 ? nlohmann::ordered_json(bytes) : nlohmann::ordered_json(static_cast<double>(bytes) / per);
  };
  nlohmann::ordered_json j;
  j["records"] = v(f.records);
  j["runtime"] = v(f.runtime);
  j["counters"] = v(f.counters);
  j["monitor_flags"] = v(f.monitorFlags);
  j["ram_plan"] = {{"without_counters", v(f.ramLayout(false))}, {"with_counters", v(f.ramLayout(true))}};
  // The header is per image, not per element: left out of the per-element figure.
  j["image"] = {{"flash", per == 1 ? v(f.imageBytes()) : v(f.records)},
                {"ram_without_counters", v(f.imageRam(false))},
                {"ram_with_counters", v(f.imageRam(true))}};
  return j;
}

// `--format json`: the kv figures plus the bytes one element of each kind
// adds, for the reports (reports/SCHEMA.md). Every figure comes from
// host::footprint, the one place that knows the layout: per kind, the
// footprint of 200 elements of that kind alone, divided by 200 (200 fits an
// 8-bit plan, and its bit and nibble arrays come out in whole bytes).
int infoJson(const InfoOptions& o, const host::PlanDesc& plan, uint16_t highestId, bool fits8) {
  const char* keys[] = {"actions", "patterns", "competences", "competence_elements", "pattern_elements", "drives"};
  const char* kinds[] = {"action", "action_pattern", "competence", "competence_element", "action_pattern_element", "drive"};
  nlohmann::ordered_json j;
  j["plan"] = o.plan;
  j["lenient"] = o.lenient;
  j["elements"] = plan.elements.size();
  for (uint8_t k = 0; k < kKinds; ++k) j["counts"][keys[k]] = plan.count(static_cast<Kind>(k));
  j["highest_id"] = highestId;
  j["fits_8bit"] = fits8;
  for (int bits : {8, 16}) {
    const std::string w = "ids" + std::to_string(bits);
    j["layouts"][w] = layoutJson(host::footprint(plan, bits), 1);
    j["layouts"][w]["image_header"] = host::footprint(plan, bits).imageHeader;
    j["layouts"][w]["image_crc"] = host::footprint(plan, bits).imageCrc;
  }
  constexpr size_t kMany = 200;
  for (int bits : {8, 16})
    for (uint8_t k = 0; k < kKinds; ++k) {
      size_t n[6] = {};
      n[k] = kMany;
      j["per_element"]["ids" + std::to_string(bits)][kinds[k]] = layoutJson(host::footprint(n, bits), kMany);
    }
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

int idsFor(const std::string& plan, bool lenient, int given, const char* who) {
  if (given) return given;
  host::HostPlanner<uint8_t> narrow;
  host::Diagnostics ignored;
  if (narrow.loadFile(plan, lenient, ignored)) return 8;
  host::HostPlanner<uint16_t> wide;
  if (!wide.loadFile(plan, lenient, ignored)) return 8;  // refused either way: the 8-bit load says why
  std::cerr << who << ": " << plan << " needs 16-bit IDs (highest ID " << wide.core().highestId() << ", "
            << Runtime<uint16_t>::total(wide.core().counts()) << " elements): running it with --ids 16\n";
  return 16;
}

namespace {

int info(const InfoOptions& o) {
  // Load with 16-bit IDs, which holds every plan; say whether 8 bits would.
  host::Diagnostics diags16, diags8;
  host::HostPlanner<uint16_t> p16;
  if (!load(o, p16, diags16)) {
    for (const auto& d : diags16) std::cerr << d.str() << "\n";
    return 1;
  }
  host::HostPlanner<uint8_t> p8;
  const bool fits8 = load(o, p8, diags8);
  for (const auto& d : diags16)
    if (d.warning) std::cerr << d.str() << "\n";
  const host::PlanDesc& plan = p16.desc();
  const host::Footprint f8 = host::footprint(plan, 8), f16 = host::footprint(plan, 16);
  if (o.format == "json") return infoJson(o, plan, p16.core().highestId(), fits8);
  if (o.format == "kv") {
    // One key=value a line, for scripts.
    std::cout << "plan=" << o.plan << "\nelements=" << plan.elements.size() << "\n";
    const char* keys[] = {"actions", "patterns", "competences", "competence_elements", "pattern_elements", "drives"};
    for (uint8_t k = 0; k < kKinds; ++k) std::cout << keys[k] << "=" << plan.count(static_cast<Kind>(k)) << "\n";
    std::cout << "highest_id=" << p16.core().highestId() << "\nfits_8bit=" << (fits8 ? 1 : 0) << "\n";
    for (int bits : {8, 16}) {
      const host::Footprint& f = bits == 8 ? f8 : f16;
      const std::string b = std::to_string(bits);
      std::cout << "records_" << b << "=" << f.records << "\nruntime_" << b << "=" << f.runtime << "\n"
                << "ram_layout_" << b << "=" << f.ramLayout(false) << "\nram_layout_counters_" << b << "="
                << f.ramLayout(true) << "\nimage_" << b << "=" << f.imageBytes() << "\nimage_ram_" << b << "="
                << f.imageRam(false) << "\nimage_ram_counters_" << b << "=" << f.imageRam(true) << "\n";
    }
    return 0;
  }
  std::cout << "plan " << o.plan << "\n";
  std::cout << "elements " << plan.elements.size() << ":";
  const Kind order[] = {Kind::Drive, Kind::Competence, Kind::CompetenceElement, Kind::ActionPattern,
                        Kind::ActionPatternElement, Kind::Action};
  const char* abbrev[] = {"D", "C", "CE", "AP", "APE", "A"};
  for (size_t i = 0; i < 6; ++i) std::cout << " " << abbrev[i] << " " << plan.count(order[i]);
  std::cout << "\n";
  std::cout << "highest ID " << p16.core().highestId() << "\n";
  std::cout << "8-bit IDs: " << (fits8 ? "fits" : "does not fit (needs --ids 16)") << "\n";
  std::cout << "nesting " << (p16.core().nestingLevels() - 1) << " competence/pattern levels below a drive\n\n";
  std::cout << "bytes (AVR layout)          8-bit IDs   16-bit IDs\n";
  const double n = static_cast<double>(plan.elements.size());
  auto row = [&](const char* what, size_t a, size_t b) {
    std::cout << std::left << std::setw(26) << what << std::right << std::setw(8) << a << " (" << std::fixed
              << std::setprecision(1) << std::setw(4) << a / n << "/el)" << std::setw(8) << b << " (" << std::setw(4)
              << b / n << "/el)\n";
  };
  row("plan records", f8.records, f16.records);
  row("runtime state", f8.runtime, f16.runtime);
  row("counters + monitor flags", f8.counters + f8.monitorFlags, f16.counters + f16.monitorFlags);
  std::cout << "RAM layout (plan built by text commands):\n";
  row("  RAM, no counters", f8.ramLayout(false), f16.ramLayout(false));
  row("  RAM, with counters", f8.ramLayout(true), f16.ramLayout(true));
  std::cout << "image layout (plan in flash or EEPROM):\n";
  row("  flash/EEPROM image", f8.imageBytes(), f16.imageBytes());
  row("  RAM, no counters", f8.imageRam(false), f16.imageRam(false));
  row("  RAM, with counters", f8.imageRam(true), f16.imageRam(true));
  return 0;
}
}  // namespace

int exitCode() { return exitCode_; }
void setExitCode(int c) { exitCode_ = c; }

void addInfo(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Element counts, highest ID and the bytes the plan takes per layout");
  cmd->add_option("plan", o->plan, "plan file (.inst)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--lenient", o->lenient, "skip refused plan lines with a warning");
  cmd->add_option("--format", o->format, "text (for a person), kv (key=value lines, for scripts) or json (with bytes per element kind)")
      ->check(CLI::IsMember({"text", "kv", "json"}));
  cmd->callback([o] { setExitCode(info(*o)); });
}

}  // namespace instinct::cli
