// Helpers shared by the SPEC-section tests (releaser_test.cpp ... image_test.cpp):
// a loaded planner with state accessors, a scripted world that can return
// data bits, and a monitor that logs events in the trace's format.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "instinct/commands.h"
#include "instinct/image.h"
#include "trace_util.h"

namespace instinct::test {

// A plan body with room for 40 elements of each kind in front.
inline std::string plan(const std::string& body) { return "R I 40 40 40 40 40 40\n" + body; }

// A plan loaded (strictly) into a host planner, with state inspection by
// element ID. A plan that does not load fails the test.
template <class Id = uint8_t>
struct Loaded {
  host::HostPlanner<Id> host;
  bool ok = false;

  explicit Loaded(const std::string& text) {
    host::Diagnostics d;
    ok = load(host, text, &d);
    if (!ok) {
      std::string msg;
      for (const auto& x : d) msg += x.str() + "\n";
      ADD_FAILURE() << "plan did not load:\n" << msg;
    }
  }

  Planner<Id>& core() { return host.core(); }

  // The scenario's trace on this planner (cycle numbers restart at 1).
  std::vector<std::string> run(const std::string& scenario, bool events = false) {
    return traceWith(host, scenario, events);
  }

  Id index(uint16_t id, Kind want) {
    Kind k = Kind::Action;
    Id i = 0;
    const bool found = core().find(static_cast<Id>(id), k, i);
    EXPECT_TRUE(found) << "no element " << id;
    EXPECT_EQ(static_cast<int>(k), static_cast<int>(want)) << "element " << id << " has another kind";
    return i;
  }
  const DriveRt<Id>& drive(uint16_t id) { return core().runtime().drives[index(id, Kind::Drive)]; }
  DriveStatus driveStatus(uint16_t id) {
    return static_cast<DriveStatus>(drive(id).flags & rtbits::kDriveStatus);
  }
  bool driveLatched(uint16_t id) { return (drive(id).flags & rtbits::kDriveLatched) != 0; }
  unsigned runtimePriority(uint16_t id) { return drive(id).runtimePriority; }
  unsigned retryCount(uint16_t id) {
    return core().runtime().retry[index(id, Kind::CompetenceElement)];
  }
  void setRuntimePriority(uint16_t id, Id p) {
    core().engine().setRuntimeDrivePriority(index(id, Kind::Drive), p);
  }
  void setPriority(uint16_t id, Id p) { core().engine().setDrivePriority(index(id, Kind::Drive), p); }
  ElementCounters counters(uint16_t id) {
    Kind k = Kind::Action;
    Id i = 0;
    EXPECT_TRUE(core().find(static_cast<Id>(id), k, i));
    return core().counters(k, i);
  }

  // Runs one text command on the core and returns what it printed.
  std::string command(const std::string& line) {
    std::string printed;
    Output out;
    out.context = &printed;
    out.line = [](void* c, const char* t, uint8_t n) { static_cast<std::string*>(c)->assign(t, n); };
    const CommandResult r = runCommand(core(), line.data(), line.size(), &out);
    EXPECT_TRUE(r.ok()) << line;
    return printed;
  }
};

// A world whose senses and actions the test sets directly; action results
// may carry data bits. It logs calls (and, as a monitor, events) in the
// canonical trace's format.
struct ScriptWorld {
  std::map<uint16_t, int16_t> senses;
  std::map<uint16_t, Status> results;  // default SUCCESS
  std::vector<std::string> log;
  std::vector<MonitorEvent> events;

  Env env() {
    Env e;
    e.context = this;
    e.readSense = [](void* c, uint16_t id) -> int16_t {
      ScriptWorld& w = *static_cast<ScriptWorld*>(c);
      const auto it = w.senses.find(id);
      const int16_t v = it == w.senses.end() ? 0 : it->second;
      w.log.push_back("sense " + std::to_string(id) + " " + std::to_string(v));
      return v;
    };
    e.executeAction = [](void* c, uint16_t id, int16_t value, bool check) -> Status {
      ScriptWorld& w = *static_cast<ScriptWorld*>(c);
      const auto it = w.results.find(id);
      const Status r = it == w.results.end() ? SUCCESS : it->second;
      w.log.push_back("action " + std::to_string(id) + " " + std::to_string(value) + " " + (check ? "1" : "0") +
                      " -> " + host::statusLetter(r));
      return r;
    };
    return e;
  }
  Monitor monitor() {
    Monitor m;
    m.context = this;
    m.onEvent = [](void* c, const MonitorEvent& e) {
      ScriptWorld& w = *static_cast<ScriptWorld*>(c);
      w.events.push_back(e);
      if (e.event == Event::Sense)
        w.log.push_back("event sense " + std::to_string(e.senseID) + " " + std::to_string(e.value));
      else
        w.log.push_back(std::string("event ") + host::eventName(e.event) + " " + std::to_string(e.id));
    };
    return m;
  }
  std::vector<std::string> take() {
    std::vector<std::string> out;
    out.swap(log);
    return out;
  }
};

// A status with data bits above the two status bits.
constexpr Status withData(Status s, uint8_t data) { return static_cast<Status>((data << 2) | s); }

}  // namespace instinct::test
