// instinct bench --profile (AVR targets): the harness's per-function
// profiles (firmware/harness/avr_harness.h) as text tables and JSON arrays.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avr_harness.h"

namespace instinct::cli {

struct ProfilePhase {
  std::string key;    // JSON: the array's key ("profile", "profile_load", ...)
  std::string name;   // JSON: the phase's name in "profile_totals" ("plan", "load", ...)
  std::string title;  // text: the table's heading
  std::string per;    // what one entry of the phase is: "cycle" (a plan cycle) or "call"
  const avrbench::Profile* profile = nullptr;
  uint64_t netCycles = 0;  // the phase's net total from the marks, which the self cycles must add up to
};

// Adds the phase's array to `j` (and its totals to j["profile_totals"]) and
// its table to `text`.
void addProfile(nlohmann::ordered_json& j, std::vector<std::string>& text,
                const std::vector<avrbench::ElfFunction>& functions, const ProfilePhase& phase);

}  // namespace instinct::cli
