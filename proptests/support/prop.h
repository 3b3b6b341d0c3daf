// Running a RapidCheck property as the current Google Test, with this
// suite's case budget, and reporting a failing case so it can be replayed.
//
// Budget: a property runs `defaultCases * percent / 100` cases, where percent
// is $INSTINCT_PROPTEST_PERCENT, else the build's INSTINCT_PROPTEST_PERCENT
// (100 in Release, smaller in sanitizer builds). RC_PARAMS="max_success=N"
// overrides both; RC_PARAMS="reproduce=..." replays a failure.
//
// Failures: Case::fail() writes the failing plan and scenario to
// <failure folder>/<Suite>.<Test>.inst / .scenario (the folder is
// $INSTINCT_PROPTEST_FAILURES, else <build>/proptests-failures) before it
// fails the case. RapidCheck's last failing run is the shrunk counterexample,
// so the files hold the smallest case found. The message names the rule,
// the files and the `instinct run` line that replays them.
#pragma once
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <sstream>
#include <string>
#include <unordered_map>

#include "gen/plan_gen.h"
#include "gen/scenario_gen.h"

namespace rc::detail {
// In librapidcheck, not in its installed headers: the text RC_PARAMS'
// reproduce= takes.
std::string reproduceMapToString(const std::unordered_map<std::string, Reproduce>& reproduceMap);
}  // namespace rc::detail

namespace instinct::prop {

int budget(int defaultCases);

// Coverage: a property calls cover("situation") when a case exercised the
// situation its rule is about; after a passing run, the share of cases that
// reached each is printed, so a run shows its rules were not vacuous.
void cover(const std::string& situation);
void beginCase();
void endCase();
std::string coverageReport(int cases);
bool rcParamsSet(const char* key);
std::string failureFolder();
// "Suite.Test" of the running Google Test.
std::string currentTestName();

template <class Testable>
void checkProperty(Testable&& testable, int defaultCases) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  rc::detail::TestMetadata md;
  md.id = std::string(info->test_suite_name()) + "/" + info->name();
  md.description = info->name();
  rc::detail::TestParams params = rc::detail::configuration().testParams;
  if (!rcParamsSet("max_success")) params.maxSuccess = budget(defaultCases);
  const auto result = rc::detail::checkTestable(std::forward<Testable>(testable), md, params);
  if (result.template is<rc::detail::SuccessResult>()) {
    const auto& s = result.template get<rc::detail::SuccessResult>();
    std::cout << "OK, passed " << s.numSuccess << " cases (max_size " << params.maxSize << ")" << std::endl;
    std::cout << coverageReport(s.numSuccess);
    if (!s.distribution.empty()) {
      rc::detail::printResultMessage(result, std::cout);
      std::cout << std::endl;
    }
    return;
  }
  std::ostringstream ss;
  rc::detail::printResultMessage(result, ss);
  if (result.template is<rc::detail::FailureResult>()) {
    std::unordered_map<std::string, rc::detail::Reproduce> m;
    m[md.id] = result.template get<rc::detail::FailureResult>().reproduce;
    ss << "\n\nreplay this case: RC_PARAMS=\"reproduce=" << rc::detail::reproduceMapToString(m)
       << "\" " << ::testing::internal::GetArgvs()[0] << " --gtest_filter=" << info->test_suite_name() << "."
       << info->name() << "\n";
  }
  FAIL() << ss.str();
}

// One generated case: what to write and say when a property breaks on it.
class Case {
 public:
  Case(const PlanSpec& plan, const ScenarioSpec& scenario) : plan_(plan), scenario_(scenario) {}
  // Writes the case's files and fails it: "<rule> broken: <detail>".
  [[noreturn]] void fail(const std::string& rule, const std::string& detail) const;
  const PlanSpec& plan() const { return plan_; }
  const ScenarioSpec& scenario() const { return scenario_; }

 private:
  const PlanSpec& plan_;
  const ScenarioSpec& scenario_;
};

// Checks a rule of a property: on failure, `detail` (an expression yielding
// something streamable, evaluated only then) is part of the message.
#define PROP_CHECK(kase, rule, cond, detail)   \
  do {                                         \
    if (!(cond)) {                             \
      std::ostringstream prop_detail_;         \
      prop_detail_ << detail;                  \
      (kase).fail((rule), prop_detail_.str()); \
    }                                          \
  } while (false)

}  // namespace instinct::prop
