// The AVR property: for every generated plan and scenario, the bench
// firmware in simavr writes the same SPEC §13 trace as the core on the host
// (which differential_test.cpp holds to the model). On the ATmega2560 with
// 8-bit IDs and the plan in RAM the drive loop is AVR assembly, and with the
// plan as a flash image the core reads it through PgmMem: code that the host
// runs never, and the bundled plans and scenarios reach only in part.
//
// The plan goes to the firmware as the robot receives it (its command lines,
// or its image), the world as the scenario's tables; each case runs with
// monitor events on (every element's emits) and off. Skipped, visibly, when
// the build has no bench firmware (avr-gcc) or no simavr harness.
#include <filesystem>
#include <memory>
#include <sstream>

#include "avr_harness.h"
#include "instinct/host/link.h"
#include "instinct/host/plan_file.h"
#include "instinct/image.h"
#include "support/harness.h"

#ifndef INSTINCT_FIRMWARE_DIR
#define INSTINCT_FIRMWARE_DIR ""
#endif

namespace instinct::prop {
namespace {

std::string firmwareElf(const std::string& mcu, const std::string& store, int bits) {
  return std::string(INSTINCT_FIRMWARE_DIR) + "/bench-" + store + "-id" + std::to_string(bits) + "-" + mcu + ".elf";
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// "line N: host '...' / avr '...'" with the lines before it.
std::string firstDifference(const std::vector<std::string>& host, const std::vector<std::string>& avr) {
  size_t i = 0;
  while (i < host.size() && i < avr.size() && host[i] == avr[i]) ++i;
  std::ostringstream s;
  s << "traces differ at line " << i + 1 << ":\n";
  for (size_t k = i > 8 ? i - 8 : 0; k < i; ++k) s << "      " << host[k] << "\n";
  s << "host > " << (i < host.size() ? host[i] : "<end of trace>") << "\n";
  s << "avr  > " << (i < avr.size() ? avr[i] : "<end of trace>");
  return s.str();
}

template <class Id>
std::vector<uint8_t> imageOf(host::HostPlanner<Id>& p) {
  std::vector<uint8_t> image(imageBytes(p.core().counts()));
  image.resize(writeImage(p.core(), image.data(), image.size()));
  return image;
}

template <class Id>
void avrAgreesWithHost(const std::string& mcu, const std::string& store, int defaultCases) {
  constexpr int bits = IdTraits<Id>::kBits;
  const std::string elf = firmwareElf(mcu, store, bits);
  if (!std::filesystem::exists(elf)) GTEST_SKIP() << "no bench firmware at " << elf << " (built with avr-gcc)";
  checkProperty(
      [&] {
        const Generated g = *genCase(bits);
        Case kase(g.plan, g.scenario);
        const std::string rule =
            "the AVR (" + mcu + ", " + store + ", " + std::to_string(bits) + "-bit IDs) writes the host's trace";
        std::string error;
        host::Scenario s;
        if (!parseScenarioSpec(g.plan, g.scenario, s, error)) kase.fail("generator: the scenario parses", error);
        const std::string text = planText(g.plan);
        host::HostPlanner<Id> hp;
        host::Diagnostics diags;
        if (!hp.loadText(text, "generated.inst", false, diags))
          kase.fail("generator: the plan loads", diags.empty() ? "" : diags[0].str());
        for (const bool events : {false, true}) {
          std::unique_ptr<LoadedCore> core = loadCore(g.plan, error);
          if (!core) kase.fail("generator: the plan loads", error);
          const Observation host = core->run(s, events);
          avrbench::Session session;
          session.mcu = mcu;
          session.elf = elf;
          avrbench::setScenario(session, s);
          session.idBits = bits;
          session.imageBuild = store == "image";
          if (session.imageBuild)
            session.image = imageOf(hp);
          else
            session.planLines = host::planCommandLines(text);
          session.events = events;
          const avrbench::Run r = avrbench::run(session);
          PROP_CHECK(kase, rule, r.error.empty(), "the firmware run failed: " << r.error);
          const std::vector<std::string> avr = linesOf(r.trace);
          PROP_CHECK(kase, rule, avr == host.trace,
                     "with events " << (events ? "on" : "off") << ", " << firstDifference(host.trace, avr));
        }
      },
      defaultCases);
}

}  // namespace

// Default case counts (README.md): each case is two simavr runs.
TEST(AvrDifferential8, RamPlanTraceEqualsTheHostCore) { avrAgreesWithHost<uint8_t>("atmega2560", "ram", 400); }
TEST(AvrDifferential8, FlashImageTraceEqualsTheHostCore) { avrAgreesWithHost<uint8_t>("atmega2560", "image", 200); }
TEST(AvrDifferential16, RamPlanTraceEqualsTheHostCore) { avrAgreesWithHost<uint16_t>("atmega2560", "ram", 200); }
TEST(AvrDifferential16, FlashImageTraceEqualsTheHostCore) { avrAgreesWithHost<uint16_t>("atmega2560", "image", 200); }
// The 328P build compiles the counters out (firmware/CMakeLists.txt).
TEST(AvrDifferential8, SmallPartRamPlanTraceEqualsTheHostCore) { avrAgreesWithHost<uint8_t>("atmega328p", "ram", 200); }

}  // namespace instinct::prop
