// Test helpers: run a plan (as .inst text) under a scenario and get its
// canonical trace, so each test states the calls it expects.
#pragma once
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"

namespace instinct::test {

// Non-blank lines of a text, each trimmed of leading spaces.
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    const size_t b = l.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    const size_t e = l.find_last_not_of(" \t\r");
    out.push_back(l.substr(b, e - b + 1));
  }
  return out;
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

// Loads `plan` (strict) into a fresh planner of the given ID width.
template <class Id>
bool load(host::HostPlanner<Id>& p, const std::string& plan, host::Diagnostics* out = nullptr, bool lenient = false) {
  host::Diagnostics d;
  const bool ok = p.loadText(plan, "test.inst", lenient, d);
  if (out) *out = d;
  return ok;
}

template <class Id>
std::vector<std::string> traceWith(host::HostPlanner<Id>& p, const std::string& scenario, bool events) {
  host::Scenario s;
  host::Diagnostics d;
  if (!host::parseScenario(scenario, "test.scenario", IdTraits<Id>::kBits, s, d)) {
    ADD_FAILURE() << "bad scenario: " << (d.empty() ? "" : d[0].str());
    return {};
  }
  std::vector<std::string> out;
  host::CoreTraceTarget<host::HostPlanner<Id>> target(p);
  host::TraceOptions o;
  o.events = events;
  host::runScenario(target, s, o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

// The trace of `plan` under `scenario`; a plan that does not load fails the test.
template <class Id = uint8_t>
std::vector<std::string> trace(const std::string& plan, const std::string& scenario, bool events = false) {
  host::HostPlanner<Id> p;
  host::Diagnostics d;
  if (!load(p, plan, &d)) {
    std::string msg;
    for (const auto& x : d) msg += x.str() + "\n";
    ADD_FAILURE() << "plan did not load:\n" << msg;
    return {};
  }
  return traceWith(p, scenario, events);
}

// Only the lines that start with one of the given words ("sense", "action"...).
inline std::vector<std::string> only(const std::vector<std::string>& t, std::initializer_list<const char*> words) {
  std::vector<std::string> out;
  for (const auto& l : t)
    for (const char* w : words)
      if (l.rfind(std::string(w) + " ", 0) == 0) {
        out.push_back(l);
        break;
      }
  return out;
}

}  // namespace instinct::test

#define EXPECT_TRACE(actual, expected) \
  EXPECT_EQ(::instinct::test::joined(actual), ::instinct::test::joined(::instinct::test::lines(expected)))
