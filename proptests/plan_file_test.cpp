// Loading a plan file is all or nothing (SPEC §11, §12), through
// host::HostPlanner: after a plan loaded, a second file with one refused line
// fails to load, names that line, and leaves the first plan in place — it
// runs exactly as a fresh load of the first plan does.
#include <sstream>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#include "support/prop.h"
#include "support/observe.h"

namespace instinct::prop {
namespace {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

template <class Id>
std::vector<std::string> traceOf(host::HostPlanner<Id>& p, const host::Scenario& s) {
  std::vector<std::string> out;
  host::CoreTraceTarget<host::HostPlanner<Id>> target(p);
  host::TraceOptions o;
  o.events = true;
  host::runScenario(target, s, o, [&](const std::string& l) { out.push_back(l); });
  return out;
}

template <class Id>
void allOrNothing() {
  const int bits = IdTraits<Id>::kBits;
  checkProperty(
      [bits] {
        const Generated first = *genCase(bits);
        const Generated second = *genCase(bits);
        Case kase(first.plan, first.scenario);
        const char* rule = "A plan file loads as one unit (SPEC §11)";
        const std::string firstText = planText(first.plan);
        std::vector<std::string> lines = splitLines(planText(second.plan));
        // One line of the second file is refused: an unknown command, a field
        // out of range, a missing field, or an element ID used twice.
        const size_t at = 1 + *index(static_cast<uint32_t>(lines.size() - 1));  // after the comment line
        std::string bad;
        switch (*chooseIndex({1, 1, 1, 1})) {
          case 0: bad = "A X 1"; break;
          case 1: bad = "A A 1 1 40000"; break;
          case 2: bad = "A C 1"; break;
          default: bad = "A P 1\nA P 1"; break;  // the second line repeats the first's ID
        }
        lines[at] = bad;
        std::string secondText;
        for (const std::string& l : lines) secondText += l + "\n";
        const int badLine = static_cast<int>(at) + 1 + (bad.find('\n') != std::string::npos ? 1 : 0);

        host::HostPlanner<Id> p;
        host::Diagnostics d;
        PROP_CHECK(kase, "generator: the plan loads", p.loadText(firstText, "first.inst", false, d),
                   (d.empty() ? "" : d[0].str()));
        const host::PlanDesc before = p.desc();
        d.clear();
        const bool loaded = p.loadText(secondText, "second.inst", false, d);
        PROP_CHECK(kase, rule, !loaded, "a file with the refused line '" << bad << "' at line " << badLine
                                                                         << " loaded:\n" << secondText);
        bool named = false;
        for (const host::Diagnostic& x : d)
          named = named || (x.line >= static_cast<int>(at) + 1 && x.line <= badLine && x.file == "second.inst");
        PROP_CHECK(kase, rule, named,
                   "the refusal of line " << badLine << " is not listed; got " << (d.empty() ? "nothing" : d[0].str()));
        const host::PlanDesc& after = p.desc();
        bool same = after.elements.size() == before.elements.size();
        for (size_t i = 0; same && i < after.elements.size(); ++i)
          same = after.elements[i].kind == before.elements[i].kind && after.elements[i].fields == before.elements[i].fields;
        PROP_CHECK(kase, rule, same, "the failed load changed the plan description");
        host::Scenario s;
        std::string error;
        PROP_CHECK(kase, "generator: the scenario parses", parseScenarioSpec(first.plan, first.scenario, s, error), error);
        host::HostPlanner<Id> fresh;
        fresh.loadText(firstText, "first.inst", false, d);
        PROP_CHECK(kase, rule, traceOf(p, s) == traceOf(fresh, s),
                   "after the failed load the first plan runs differently from a fresh load of it");
      },
      // Default case count per ID width (README.md).
      1500);
}

}  // namespace

TEST(PlanFile8, LoadIsAllOrNothing) { allOrNothing<uint8_t>(); }
TEST(PlanFile16, LoadIsAllOrNothing) { allOrNothing<uint16_t>(); }

}  // namespace instinct::prop
