// instinct-image: writes a plan's binary image (image.h) as a C++ header for
// a sketch to keep in flash, as the FlashPlan example does:
//
//   instinct-image PLAN.inst [--ids 8|16] [--name NAME] [-o OUT.h]
//
// The header defines `const uint8_t NAME[] INSTINCT_FLASH` (PROGMEM on
// AVR), and records the instinct version that wrote it, the image format
// and the ID width in a comment and in constants beside the array.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/host/plan_file.h"
#include "instinct/image.h"
#include "instinct/version.h"

namespace {

int usage() {
  std::cerr << "usage: instinct-image PLAN [--ids 8|16] [--name NAME] [-o OUT.h]\n";
  return 2;
}

template <class Id>
bool imageOf(const std::string& plan, std::vector<uint8_t>& image) {
  instinct::host::HostPlanner<Id> p;
  instinct::host::Diagnostics d;
  if (!p.loadFile(plan, false, d)) {
    for (const auto& x : d) std::cerr << x.str() << "\n";
    return false;
  }
  image.resize(instinct::imageBytes(p.core().counts()));
  if (instinct::writeImage(p.core(), image.data(), image.size()) != image.size()) {
    std::cerr << plan << ": the plan is not well formed; instinct check " << plan << " says why\n";
    return false;
  }
  return true;
}

bool validName(const std::string& s) {
  if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
  for (char c : s)
    if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string plan, out, name = "planImage";
  int ids = 8;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--ids" || a == "--name" || a == "-o") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--ids")
        ids = v == "16" ? 16 : v == "8" ? 8 : 0;
      else if (a == "--name")
        name = v;
      else
        out = v;
    } else if (a == "--version") {
      std::cout << "instinct-image " INSTINCT_VERSION_STRING "\n";
      return 0;
    } else if (plan.empty() && !a.empty() && a[0] != '-') {
      plan = a;
    } else {
      return usage();
    }
  }
  if (plan.empty() || ids == 0 || !validName(name)) return usage();
  std::vector<uint8_t> image;
  if (!(ids == 16 ? imageOf<uint16_t>(plan, image) : imageOf<uint8_t>(plan, image))) return 1;

  std::ostringstream h;
  h << "// The binary image of " << std::filesystem::path(plan).filename().string() << ": " << image.size() << " bytes, image format "
    << static_cast<int>(instinct::kImageVersion) << ", " << ids << "-bit IDs,\n"
    << "// written by instinct-image " INSTINCT_VERSION_STRING ". Do not edit: write it again from the plan.\n"
    << "#pragma once\n#include <instinct/port.h>\n\n"
    << "const uint8_t " << name << "IdBits = " << ids << ";\n"
    << "const char " << name << "Writer[] INSTINCT_FLASH = \"instinct " INSTINCT_VERSION_STRING "\";\n"
    << "const uint8_t " << name << "[] INSTINCT_FLASH = {";
  for (size_t i = 0; i < image.size(); ++i) {
    if (i % 12 == 0) h << "\n   ";
    char hex[8];
    std::snprintf(hex, sizeof hex, " 0x%02X,", image[i]);
    h << hex;
  }
  h << "\n};\n";
  if (out.empty()) {
    std::cout << h.str();
    return 0;
  }
  std::ofstream f(out);
  f << h.str();
  if (!f) {
    std::cerr << out << ": cannot write\n";
    return 1;
  }
  return 0;
}
