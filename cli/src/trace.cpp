#include "instinct/host/trace.h"

#include <string>

namespace instinct::host {

int16_t ScenarioWorld::sense(uint16_t id) const {
  auto it = senses_.find(id);
  return it == senses_.end() ? 0 : it->second;
}

Status ScenarioWorld::action(uint16_t id) const {
  auto it = actions_.find(id);
  return it == actions_.end() ? SUCCESS : it->second;
}

void ScenarioWorld::apply(const Directive& d) {
  if (d.type == Directive::Sense) senses_[static_cast<uint16_t>(d.a)] = static_cast<int16_t>(d.b);
  if (d.type == Directive::Action) actions_[static_cast<uint16_t>(d.a)] = static_cast<Status>(d.b);
}

char statusLetter(Status s) { return "FSPE"[statusOf(s)]; }

const char* eventName(Event e) {
  switch (e) {
    case Event::Executed: return "executed";
    case Event::Success: return "success";
    case Event::InProgress: return "in-progress";
    case Event::Fail: return "fail";
    case Event::Error: return "error";
    case Event::Sense: return "sense";
  }
  return "?";
}

namespace {
struct Run {
  ScenarioWorld world;
  const std::function<void(const std::string&)>* line;
};
}  // namespace

void runScenario(TraceTarget& target, const Scenario& scenario, const TraceOptions& options,
                 const std::function<void(const std::string&)>& line) {
  Run run{ScenarioWorld(), &line};
  Env env;
  env.context = &run;
  env.readSense = [](void* c, uint16_t id) -> int16_t {
    Run& r = *static_cast<Run*>(c);
    const int16_t v = r.world.sense(id);
    (*r.line)("sense " + std::to_string(id) + " " + std::to_string(v));
    return v;
  };
  env.executeAction = [](void* c, uint16_t id, int16_t value, bool check) -> Status {
    Run& r = *static_cast<Run*>(c);
    const Status s = r.world.action(id);
    (*r.line)("action " + std::to_string(id) + " " + std::to_string(value) + " " + (check ? "1" : "0") + " -> " +
              statusLetter(s));
    return s;
  };
  Monitor monitor;
  monitor.context = &run;
  monitor.onEvent = [](void* c, const MonitorEvent& e) {
    Run& r = *static_cast<Run*>(c);
    if (e.event == Event::Sense)
      (*r.line)("event sense " + std::to_string(e.senseID) + " " + std::to_string(e.value));
    else
      (*r.line)(std::string("event ") + eventName(e.event) + " " + std::to_string(e.id));
  };
  target.setEnv(env);
  target.setEventMonitor(options.events ? &monitor : nullptr);
  uint64_t cycle = 0;
  for (const Directive& d : scenario.directives) {
    switch (d.type) {
      case Directive::Sense:
      case Directive::Action: run.world.apply(d); break;
      case Directive::Timers: target.processTimers(static_cast<uint16_t>(d.a)); break;
      case Directive::Cycle:
        for (uint32_t k = 0; k < d.a; ++k) {
          ++cycle;
          line("cycle " + std::to_string(cycle));
          const Status r = target.runPlan();
          line(std::string("result ") + statusLetter(r));
          if (options.afterCycle) options.afterCycle(cycle, r);
        }
        break;
    }
  }
  target.setEventMonitor(nullptr);
  target.setEnv(Env());
}

}  // namespace instinct::host
