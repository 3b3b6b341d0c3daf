// Writes the seeds of the image fuzz harness (planner/fuzz/image_fuzz.cpp):
// the binary image of every plan under the folders given, with 8- and 16-bit
// IDs, the 16-bit ones behind mode byte 0x01 as the harness reads them, and
// each again behind the mode bit that has the harness reseal its CRC.
//
//   image_seeds OUT_DIR PLAN_FOLDER...
#include <filesystem>
#include <fstream>
#include <iostream>

#include "instinct/host/plan_file.h"
#include "instinct/image.h"

namespace fs = std::filesystem;
using namespace instinct;

template <class Id>
bool write(const fs::path& plan, const fs::path& out, const char* suffix, uint8_t mode) {
  host::HostPlanner<Id> p;
  host::Diagnostics d;
  if (!p.loadFile(plan.string(), true, d)) return false;
  std::vector<uint8_t> image(1u << 20);
  image.resize(writeImage(p.core(), image.data(), image.size()));
  if (image.empty()) return false;
  std::ofstream f(out / (plan.stem().string() + suffix), std::ios::binary);
  if (mode) f.put(static_cast<char>(mode));
  f.write(reinterpret_cast<const char*>(image.data()), static_cast<std::streamsize>(image.size()));
  return static_cast<bool>(f);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: image_seeds OUT_DIR PLAN_FOLDER...\n";
    return 2;
  }
  const fs::path out(argv[1]);
  fs::create_directories(out);
  int written = 0;
  for (int i = 2; i < argc; ++i) {
    if (!fs::is_directory(argv[i])) {
      std::cout << "image_seeds: " << argv[i] << " is not there, skipped\n";
      continue;
    }
    for (const auto& e : fs::recursive_directory_iterator(argv[i])) {
      const fs::path& p = e.path();
      if (!e.is_regular_file() || (p.extension() != ".inst" && p.extension() != ".dia")) continue;
      written += write<uint8_t>(p, out, "-id8.img", 0);
      written += write<uint16_t>(p, out, "-id16.img", 1);
      written += write<uint8_t>(p, out, "-id8-resealed.img", 2);
      written += write<uint16_t>(p, out, "-id16-resealed.img", 3);
    }
  }
  std::cout << "image_seeds: " << written << " images in " << out.string() << "\n";
  return written ? 0 : 1;
}
