// instinct image: a plan's binary image (image.h) as a C++ header for a sketch
// to keep in flash, as the Arduino library's FlashPlan example does, or as the
// raw bytes (--binary) for an EEPROM or a file system.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "instinct/host/plan_file.h"
#include "instinct/image.h"
#include "instinct/version.h"

namespace instinct::cli {

namespace {

struct ImageOptions {
  std::string plan, out, name = "planImage";
  int ids = 0;  // 0: 8 when the plan fits 8-bit IDs, else 16 (idsFor)
  bool binary = false;
};

template <class Id>
bool imageOf(const std::string& plan, std::vector<uint8_t>& image) {
  host::HostPlanner<Id> p;
  host::Diagnostics d;
  if (!p.loadFile(plan, false, d)) {
    for (const auto& x : d) std::cerr << x.str() << "\n";
    return false;
  }
  image.resize(imageBytes(p.core().counts()));
  if (writeImage(p.core(), image.data(), image.size()) != image.size()) {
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

std::string header(const ImageOptions& o, const std::vector<uint8_t>& image) {
  std::ostringstream h;
  h << "// The binary image of " << std::filesystem::path(o.plan).filename().string() << ": " << image.size()
    << " bytes, image format " << static_cast<int>(kImageVersion) << ", " << o.ids << "-bit IDs,\n"
    << "// written by instinct " INSTINCT_VERSION_STRING " (instinct image). Do not edit: write it again from the plan.\n"
    << "#pragma once\n#include <instinct/port.h>\n\n"
    << "const uint8_t " << o.name << "IdBits = " << o.ids << ";\n"
    << "const char " << o.name << "Writer[] INSTINCT_FLASH = \"instinct " INSTINCT_VERSION_STRING "\";\n"
    << "const uint8_t " << o.name << "[] INSTINCT_FLASH = {";
  for (size_t i = 0; i < image.size(); ++i) {
    if (i % 12 == 0) h << "\n   ";
    char hex[8];
    std::snprintf(hex, sizeof hex, " 0x%02X,", image[i]);
    h << hex;
  }
  h << "\n};\n";
  return h.str();
}

int image(const ImageOptions& o) {
  if (!o.binary && !validName(o.name)) {
    std::cerr << "instinct image: --name " << o.name << ": not a C++ identifier\n";
    return 2;
  }
  std::vector<uint8_t> bytes;
  if (!(o.ids == 16 ? imageOf<uint16_t>(o.plan, bytes) : imageOf<uint8_t>(o.plan, bytes))) return 1;
  const std::string text = o.binary ? std::string(bytes.begin(), bytes.end()) : header(o, bytes);
  if (o.out.empty() || o.out == "-") {
    std::cout << text;
    return 0;
  }
  std::ofstream f(o.out, std::ios::binary);
  f << text;
  if (!f) {
    std::cerr << o.out << ": cannot write\n";
    return 1;
  }
  return 0;
}

}  // namespace

void addImage(CLI::App& app) {
  auto o = std::make_shared<ImageOptions>();
  CLI::App* cmd =
      app.add_subcommand("image", "Write a plan's binary image (image.h): a C++ header for flash (PROGMEM), or the bytes");
  cmd->add_option("plan", o->plan, "plan file (.inst)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--ids", o->ids, "element ID width: 8 or 16 (default: 8 when the plan fits, else 16)")->check(CLI::IsMember({8, 16}));
  cmd->add_option("--name", o->name, "name of the array in the header (default planImage)");
  cmd->add_flag("--binary", o->binary, "write the image's bytes instead of a header");
  cmd->add_option("-o,--output", o->out, "file to write (default: standard output)");
  cmd->callback([o] {
    o->ids = idsFor(o->plan, false, o->ids, "instinct image");
    setExitCode(image(*o));
  });
}

}  // namespace instinct::cli
