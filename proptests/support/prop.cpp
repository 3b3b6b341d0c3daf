#include "support/prop.h"

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#ifndef INSTINCT_PROPTEST_PERCENT
#define INSTINCT_PROPTEST_PERCENT 100
#endif
#ifndef INSTINCT_PROPTEST_FAILURES
#define INSTINCT_PROPTEST_FAILURES "proptests-failures"
#endif
#ifndef INSTINCT_EXE_PATH
#define INSTINCT_EXE_PATH "instinct"
#endif

namespace instinct::prop {

bool rcParamsSet(const char* key) {
  const char* p = std::getenv("RC_PARAMS");
  return p && std::string(p).find(key) != std::string::npos;
}

int budget(int defaultCases) {
  long percent = INSTINCT_PROPTEST_PERCENT;
  if (const char* e = std::getenv("INSTINCT_PROPTEST_PERCENT")) percent = std::strtol(e, nullptr, 10);
  const long n = static_cast<long>(defaultCases) * percent / 100;
  return static_cast<int>(n < 1 ? 1 : n);
}

std::string failureFolder() {
  if (const char* e = std::getenv("INSTINCT_PROPTEST_FAILURES")) return e;
  return INSTINCT_PROPTEST_FAILURES;
}

std::string currentTestName() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("property");
}

namespace {
std::set<std::string>& caseSituations() {
  static std::set<std::string> s;
  return s;
}
std::map<std::string, int>& coverage() {
  static std::map<std::string, int> c;
  return c;
}
}  // namespace

void cover(const std::string& situation) { caseSituations().insert(situation); }
void beginCase() { caseSituations().clear(); }
void endCase() {
  for (const std::string& s : caseSituations()) ++coverage()[s];
  caseSituations().clear();
}

std::string coverageReport(int cases) {
  std::ostringstream s;
  for (const auto& [what, n] : coverage())
    s << "  covered in " << 100.0 * std::min(n, cases) / std::max(cases, 1) << "% of cases: " << what << "\n";
  coverage().clear();
  return s.str();
}

void Case::fail(const std::string& rule, const std::string& detail) const {
  const std::string folder = failureFolder();
  const std::string base = folder + "/" + currentTestName();
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  {
    std::ofstream(base + ".inst") << planText(plan_);
    std::ofstream(base + ".scenario") << scenarioText(plan_, scenario_);
  }
  std::ostringstream m;
  m << rule << " broken: " << detail << "\n  plan and scenario written to " << base << ".inst / .scenario"
    << "\n  replay: " << INSTINCT_EXE_PATH << " run " << base << ".inst --scenario " << base << ".scenario --events"
    << (plan_.bits == 16 ? " --ids 16" : "");
  RC_FAIL(m.str());
}

}  // namespace instinct::prop
