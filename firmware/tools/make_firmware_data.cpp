// make_firmware_data: turns a plan (.inst) and a scenario into the C++ header
// the AVR firmware is built with (firmware/avr/main_ram.cpp, main_image.cpp):
//
//   - the plan's command lines, comments and blank lines dropped, as one
//     string in flash (the RAM firmware feeds them to the command interpreter
//     one line at a time, as the R5 robot received its plan);
//   - the binary image of the same plan (instinct/image.h), 8-bit IDs;
//   - the scenario's directives as a table, and the sorted sense and action
//     IDs it names (the firmware keeps one reading / one status for each).
//
// The plan is loaded strictly, as `instinct run` loads it: a refused line or
// a plan that is not well formed fails the tool (and the build), with the
// same messages.
//
//   make_firmware_data --plan P.inst --scenario S.scn --out data.h
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "instinct/host/plan_file.h"
#include "instinct/host/scenario.h"
#include "instinct/image.h"

namespace {

using namespace instinct;

struct Options {
  std::string plan, scenario, out;
};

int usage(const char* why) {
  std::cerr << "make_firmware_data: " << why << "\n"
            << "usage: make_firmware_data --plan PLAN.inst --scenario SCENARIO --out HEADER.h\n";
  return 2;
}

// The lines of a plan file the planner is sent: `//` comments cut, blank
// lines dropped, surrounding spaces, tabs and CR trimmed.
std::vector<std::string> commandLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t comment = line.find("//");
    if (comment != std::string::npos) line.erase(comment);
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const size_t last = line.find_last_not_of(" \t\r");
    out.push_back(line.substr(first, last - first + 1));
  }
  return out;
}

// A C string literal of one line plus its '\n'.
std::string cLiteral(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c >= 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\\n\"";
}

void writeBytes(std::ostream& o, const std::vector<uint8_t>& bytes) {
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (i % 16 == 0) o << "\n   ";
    char buf[8];
    std::snprintf(buf, sizeof buf, " 0x%02X,", bytes[i]);
    o << buf;
  }
  o << "\n";
}

void writeIds(std::ostream& o, const char* array, const char* count, const std::set<uint32_t>& ids) {
  o << "constexpr uint16_t " << count << " = " << ids.size() << ";\n";
  o << "const uint16_t " << array << "[] PROGMEM = {";
  if (ids.empty()) o << "0";  // no empty arrays in C++; the count is 0
  bool first = true;
  for (uint32_t id : ids) {
    o << (first ? "" : ", ") << id;
    first = false;
  }
  o << "};\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    if (a == "--plan") {
      if (!value(opt.plan)) return usage("--plan needs a file");
    } else if (a == "--scenario") {
      if (!value(opt.scenario)) return usage("--scenario needs a file");
    } else if (a == "--out") {
      if (!value(opt.out)) return usage("--out needs a file");
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if (opt.plan.empty() || opt.scenario.empty() || opt.out.empty()) return usage("--plan, --scenario and --out are required");

  host::Diagnostics diags;
  std::string text;
  if (!host::readFile(opt.plan, text, diags)) {
    for (const auto& d : diags) std::cerr << d.str() << "\n";
    return 1;
  }
  host::HostPlanner<uint8_t> planner;
  const bool loaded = planner.loadText(text, opt.plan, false, diags);
  host::Scenario scenario;
  const bool scenarioOk = host::loadScenarioFile(opt.scenario, 8, scenario, diags);
  for (const auto& d : diags) std::cerr << d.str() << "\n";
  if (!loaded || !scenarioOk) return 1;

  // The image, from the very planner the text built.
  Planner<uint8_t>& core = planner.core();
  std::vector<uint8_t> image(imageBytes(core.counts()));
  if (writeImage(core, image.data(), image.size()) != image.size()) {
    std::cerr << opt.plan << ": the plan has no binary image\n";
    return 1;
  }
  if (image.size() > 0x7FFF) {
    std::cerr << opt.plan << ": the image (" << image.size() << " bytes) is too large for the firmware\n";
    return 1;
  }

  const std::vector<std::string> lines = commandLines(text);
  size_t longest = 0, textBytes = 0;
  for (const std::string& l : lines) {
    longest = std::max(longest, l.size());
    textBytes += l.size() + 1;
  }
  // The firmware copies a line into a stack buffer indexed by uint8_t.
  if (longest > 200) {
    std::cerr << opt.plan << ": a command line of " << longest << " characters is too long for the firmware (200)\n";
    return 1;
  }
  if (lines.size() > 0xFFFF || textBytes > 0x7FFF) {
    std::cerr << opt.plan << ": the command text is too large for the firmware\n";
    return 1;
  }

  std::set<uint32_t> senses, actions;
  uint64_t cycles = 0;
  for (const host::Directive& d : scenario.directives) {
    if (d.type == host::Directive::Sense) senses.insert(d.a);
    if (d.type == host::Directive::Action) actions.insert(d.a);
    if (d.type == host::Directive::Cycle) cycles += d.a;
  }
  if (scenario.directives.size() > 0xFFFF) {
    std::cerr << opt.scenario << ": too many directives for the firmware (65535)\n";
    return 1;
  }
  // The firmware numbers cycles in 32 bits.
  if (cycles > std::numeric_limits<uint32_t>::max()) {
    std::cerr << opt.scenario << ": " << cycles << " cycles do not fit the firmware's 32-bit cycle counter\n";
    return 1;
  }

  std::ostringstream o;
  const Counts<uint8_t>& c = core.counts();
  o << "// Generated by make_firmware_data from\n"
    << "//   plan     " << opt.plan << "\n"
    << "//   scenario " << opt.scenario << "\n"
    << "// Do not edit: the build writes it again when either changes.\n"
    << "#pragma once\n"
    << "#include <avr/pgmspace.h>\n"
    << "#include <stddef.h>\n"
    << "#include <stdint.h>\n\n"
    << "#include \"fw/scenario.h\"\n\n"
    << "namespace fwdata {\n\n"
    << "// Elements: " << +c[Kind::Action] << " A, " << +c[Kind::ActionPattern] << " AP, " << +c[Kind::Competence]
    << " C, " << +c[Kind::CompetenceElement] << " CE, " << +c[Kind::ActionPatternElement] << " APE, "
    << +c[Kind::Drive] << " D.\n\n"
    << "// The plan as the command stream: " << lines.size() << " lines, " << textBytes << " bytes.\n"
    << "constexpr uint16_t kPlanLines = " << lines.size() << ";\n"
    << "constexpr uint8_t kPlanLineMax = " << longest << ";\n"
    << "const char kPlanText[] PROGMEM =";
  for (const std::string& l : lines) o << "\n    " << cLiteral(l);
  if (lines.empty()) o << " \"\"";
  o << ";\n\n"
    << "// The plan as a binary image (8-bit IDs, linked form).\n"
    << "constexpr size_t kImageBytes = " << image.size() << ";\n"
    << "const uint8_t kImage[] PROGMEM = {";
  writeBytes(o, image);
  o << "};\n\n"
    << "// The scenario: " << scenario.directives.size() << " directives, " << cycles << " plan cycles.\n"
    << "constexpr uint32_t kCycles = " << cycles << "u;\n"
    << "constexpr uint16_t kStepCount = " << scenario.directives.size() << ";\n"
    << "const fw::Step kSteps[] PROGMEM = {";
  if (scenario.directives.empty()) o << "{fw::kStepCycle, 0, 0u}";
  for (const host::Directive& d : scenario.directives) {
    const char* kind = d.type == host::Directive::Sense    ? "fw::kStepSense"
                       : d.type == host::Directive::Action ? "fw::kStepAction"
                       : d.type == host::Directive::Timers ? "fw::kStepTimers"
                                                           : "fw::kStepCycle";
    o << "\n    {" << kind << ", " << d.b << ", " << d.a << "u},  // line " << d.line;
  }
  o << "\n};\n\n";
  writeIds(o, "kSenseIds", "kSenseCount", senses);
  writeIds(o, "kActionIds", "kActionCount", actions);
  o << "\n}  // namespace fwdata\n";

  // Write only when it changed, so that the firmware is not rebuilt for nothing.
  std::string old;
  {
    std::ifstream in(opt.out, std::ios::binary);
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      old = ss.str();
    }
  }
  if (old != o.str()) {
    const std::string tmp = opt.out + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary);
      out << o.str();
      if (!out) {
        std::cerr << "make_firmware_data: cannot write " << tmp << "\n";
        return 1;
      }
    }
    if (std::rename(tmp.c_str(), opt.out.c_str()) != 0) {
      std::cerr << "make_firmware_data: cannot write " << opt.out << "\n";
      return 1;
    }
  }
  return 0;
}
