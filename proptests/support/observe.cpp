#include "support/observe.h"

#include <stdexcept>
#include <string>

#include <sstream>

#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"

namespace instinct::prop {

namespace hf = instinct::host;

PlanIndex::PlanIndex(const host::PlanDesc& desc) : desc_(&desc) {
  size_t count[kKinds] = {};
  for (const host::ElementDesc& e : desc.elements) {
    byId_[e.id()] = &e;
    position_[e.id()] = count[kindIndex(e.kind)]++;
    switch (e.kind) {
      case Kind::Drive: drives_.push_back(e.id()); break;
      case Kind::Competence:
        competences_.push_back(e.id());
        ces_[e.id()];
        break;
      case Kind::ActionPattern:
        patterns_.push_back(e.id());
        apes_[e.id()];
        break;
      case Kind::Action: actions_.push_back(e.id()); break;
      case Kind::CompetenceElement: allCes_.push_back(e.id()); break;
      case Kind::ActionPatternElement: break;
    }
  }
  for (const host::ElementDesc& e : desc.elements) {
    if (e.kind == Kind::CompetenceElement) ces_[static_cast<uint32_t>(e[hf::ce_field::parent])].push_back(e.id());
    if (e.kind == Kind::ActionPatternElement) apes_[static_cast<uint32_t>(e[hf::ape_field::parent])].push_back(e.id());
  }
}

uint32_t PlanIndex::parent(uint32_t id) const { return static_cast<uint32_t>(el(id)[1]); }
uint32_t PlanIndex::child(uint32_t id) const {
  return static_cast<uint32_t>(el(id)[kind(id) == Kind::Drive ? int{hf::drive_field::child} : 2]);
}
uint32_t PlanIndex::priority(uint32_t id) const {
  const int f = kind(id) == Kind::Drive ? int{hf::drive_field::priority} : int{hf::ce_field::priority};
  return static_cast<uint32_t>(el(id)[f]);
}
uint32_t PlanIndex::order(uint32_t ape) const { return static_cast<uint32_t>(el(ape)[hf::ape_field::order]); }
uint32_t PlanIndex::retryLimit(uint32_t ce) const { return static_cast<uint32_t>(el(ce)[hf::ce_field::retryLimit]); }
bool PlanIndex::useOR(uint32_t c) const { return el(c)[hf::competence_field::useOR] != 0; }
uint32_t PlanIndex::interval(uint32_t d) const { return static_cast<uint32_t>(el(d)[hf::drive_field::interval]); }
uint32_t PlanIndex::rampIncrement(uint32_t d) const {
  return static_cast<uint32_t>(el(d)[hf::drive_field::rampIncrement]);
}
uint32_t PlanIndex::urgencyMultiplier(uint32_t d) const {
  return static_cast<uint32_t>(el(d)[hf::drive_field::urgencyMultiplier]);
}
uint32_t PlanIndex::rampInterval(uint32_t d) const {
  return static_cast<uint32_t>(el(d)[hf::drive_field::rampInterval]);
}

Releaser PlanIndex::releaser(uint32_t id) const {
  const host::ElementDesc& e = el(id);
  Releaser r;
  if (e.kind == Kind::Drive) {
    namespace f = hf::drive_field;
    r = Releaser{static_cast<uint32_t>(e[f::senseID]), static_cast<uint32_t>(e[f::comparator]), e[f::senseValue],
                 e[f::hysteresis], e[f::flexHysteresis]};
  } else {
    namespace f = hf::ce_field;
    r = Releaser{static_cast<uint32_t>(e[f::senseID]), static_cast<uint32_t>(e[f::comparator]), e[f::senseValue],
                 e[f::hysteresis], e[f::flexHysteresis]};
  }
  return r;
}

std::string Observation::cycleText(const CycleObs& c) const {
  std::string s;
  for (size_t i = c.traceBegin; i < c.traceEnd && i < trace.size(); ++i) s += "    " + trace[i] + "\n";
  return s;
}

namespace {

// A trace target around the core that records, besides the trace lines
// runScenario writes, every call and event as a struct and the state around
// each cycle and timer call.
template <class Id>
class ObservingTarget : public host::TraceTarget {
 public:
  ObservingTarget(host::HostPlanner<Id>& p, Observation& obs, uint8_t flags) : p_(p), obs_(obs), flags_(flags) {
    env_.context = this;
    env_.readSense = [](void* c, uint16_t id) -> int16_t {
      auto* self = static_cast<ObservingTarget*>(c);
      const int16_t v = self->inner_.readSense(self->inner_.context, id);
      Ev e;
      e.type = Ev::Read;
      e.id = id;
      e.value = v;
      self->push(e);
      return v;
    };
    env_.executeAction = [](void* c, uint16_t id, int16_t value, bool check) -> Status {
      auto* self = static_cast<ObservingTarget*>(c);
      const Status r = self->inner_.executeAction(self->inner_.context, id, value, check);
      Ev e;
      e.type = Ev::Call;
      e.id = id;
      e.value = value;
      e.check = check;
      e.result = r;
      self->push(e);
      return r;
    };
    monitor_.context = this;
    monitor_.onEvent = [](void* c, const MonitorEvent& m) {
      auto* self = static_cast<ObservingTarget*>(c);
      Ev e;
      e.type = Ev::Monitor;
      e.m = m;
      self->push(e);
      if (self->innerMonitor_ && self->innerMonitor_->onEvent) self->innerMonitor_->onEvent(self->innerMonitor_->context, m);
    };
  }

  void setEnv(const Env& env) override {
    inner_ = env;
    p_.setEnv(env.readSense ? env_ : Env());
  }
  void setEventMonitor(const Monitor* m) override {
    innerMonitor_ = m;
    p_.attachMonitor(m ? &monitor_ : nullptr);
    p_.setGlobalMonitorFlags(m ? flags_ : 0);
  }
  Status runPlan() override {
    obs_.sequence.push_back({true, obs_.cycles.size()});
    obs_.cycles.emplace_back();
    CycleObs& c = obs_.cycles.back();
    c.number = obs_.cycles.size();
    c.traceBegin = obs_.trace.empty() ? 0 : obs_.trace.size() - 1;  // its `cycle N` line
    c.before = host::snapshot(p_.core());
    inCycle_ = true;
    c.result = p_.runPlan();
    inCycle_ = false;
    c.after = host::snapshot(p_.core());
    return c.result;
  }
  void processTimers(uint16_t t) override {
    obs_.sequence.push_back({false, obs_.timers.size()});
    TimersObs o;
    o.t = t;
    o.before = host::snapshot(p_.core());
    p_.processTimers(t);
    o.after = host::snapshot(p_.core());
    obs_.timers.push_back(std::move(o));
  }

 private:
  host::HostPlanner<Id>& p_;
  Observation& obs_;
  uint8_t flags_;
  Env inner_, env_;
  Monitor monitor_;
  const Monitor* innerMonitor_ = nullptr;
  bool inCycle_ = false;

  void push(const Ev& e) {
    if (!inCycle_) return;
    std::vector<Ev>& evs = obs_.cycles.back().evs;
    evs.push_back(e);
    // A cycle reads each releaser and runs each element at most once, a few
    // events each: far more means the core loops (a broken rule must fail
    // the property, not hang the suite).
    size_t elements = 0;
    for (uint8_t k = 0; k < kKinds; ++k) elements += p_.core().counts().n[k];
    if (evs.size() > 8 * elements + 64)
      throw std::runtime_error("cycle " + std::to_string(obs_.cycles.size()) + " made more than " +
                               std::to_string(8 * elements + 64) + " calls and events: the core loops");
  }
};

template <class Id>
class Loaded : public LoadedCore {
 public:
  bool load(const std::string& text, std::string& error) {
    host::Diagnostics d;
    if (p_.loadText(text, "generated.inst", false, d)) return true;
    for (const auto& x : d) error += x.str() + "\n";
    return false;
  }
  const host::PlanDesc& desc() const override { return p_.desc(); }
  Observation run(const host::Scenario& s, bool events, uint8_t globalFlags) override {
    Observation obs;
    ObservingTarget<Id> target(p_, obs, globalFlags);
    host::TraceOptions o;
    o.events = events;
    host::runScenario(target, s, o, [&](const std::string& l) { obs.trace.push_back(l); });
    for (size_t i = 0; i < obs.cycles.size(); ++i)
      obs.cycles[i].traceEnd = i + 1 < obs.cycles.size() ? obs.cycles[i + 1].traceBegin : obs.trace.size();
    return obs;
  }

 private:
  host::HostPlanner<Id> p_;
};

}  // namespace

std::unique_ptr<LoadedCore> loadCore(const PlanSpec& plan, std::string& error) {
  const std::string text = planText(plan);
  if (plan.bits == 16) {
    auto l = std::make_unique<Loaded<uint16_t>>();
    if (!l->load(text, error)) return nullptr;
    return l;
  }
  auto l = std::make_unique<Loaded<uint8_t>>();
  if (!l->load(text, error)) return nullptr;
  return l;
}

bool parseScenarioSpec(const PlanSpec& plan, const ScenarioSpec& s, host::Scenario& out, std::string& error) {
  host::Diagnostics d;
  if (host::parseScenario(scenarioText(plan, s), "generated.scenario", plan.bits, out, d)) return true;
  for (const auto& x : d) error += x.str() + "\n";
  return false;
}

}  // namespace instinct::prop
