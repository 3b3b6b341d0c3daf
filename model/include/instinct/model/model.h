// The reference model: an executable specification of SPEC.md, written for a
// reader, not for speed. It shares no execution code with planner/; it reads
// the parsed plan description (host::PlanDesc) and builds its own tree of
// objects. Each SPEC section is one function that reads like its text.
#pragma once
#include <memory>
#include <vector>

#include "instinct/engine.h"        // Env, Monitor, MonitorEvent (interfaces only)
#include "instinct/host/plan_desc.h"
#include "instinct/host/state.h"
#include "instinct/host/trace.h"

namespace instinct::model {

class Model {
 public:
  // The plan must be well formed (loaded by the host loader). idBits (8 or
  // 16) sets MAX for the quirks and saturations.
  explicit Model(const host::PlanDesc& plan);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  void setEnv(const Env& env);
  // The monitor receives events whose global or element flag is set (§10);
  // null detaches it.
  void attachMonitor(const Monitor* monitor);
  void setGlobalMonitorFlags(uint8_t flags);
  void setMonitorFlags(uint32_t elementId, uint8_t flags);
  uint8_t globalMonitorFlags() const;
  uint8_t monitorFlags(uint32_t elementId) const;  // 0 for an unknown ID

  Status runPlan();              // SPEC §4
  void processTimers(uint16_t t);  // SPEC §9
  void setDrivePriority(uint32_t driveId, uint32_t p);
  void setRuntimeDrivePriority(uint32_t driveId, uint32_t p);
  // Read them back (0 for an ID that is not a Drive).
  uint32_t drivePriority(uint32_t driveId) const;
  uint32_t runtimeDrivePriority(uint32_t driveId) const;

  host::PlanState state() const;

  // The runtime state of SPEC §2, copied out and back in (snapshot.cpp), so
  // that a caller can run a cycle, go back, and run it again another way
  // (instinct check --explore does). Element by element in plan order.
  struct Snapshot {
    // What a planner decision can read. Two models of one plan with equal
    // `state` make the same decisions from there on, whatever the world
    // does. Element by element in plan order: a Drive's status, priority,
    // runtimePriority, intervalCounter, rampCounter and latch (6 words); a
    // Competence's or an Action Pattern's current (its position among its
    // CEs or APEs plus one, 0 for none; 1 word); a CE's state, retryCount
    // and latch (3 words); an APE's state (1 word); an Action nothing.
    std::vector<uint16_t> state;
    // What only the world sees: each Action's checkForComplete (§6), passed
    // to executeAction and read by no decision. May be empty: restore() then
    // clears them.
    std::vector<uint16_t> world;
    // What no one reads: the executions and successes counters (§2) and the
    // per-cycle `checked` flags (§4 step 1 clears them). May be empty:
    // restore() then sets them to 0.
    std::vector<uint16_t> bookkeeping;
    bool operator==(const Snapshot& o) const {
      return state == o.state && world == o.world && bookkeeping == o.bookkeeping;
    }
  };
  Snapshot snapshot() const;
  void snapshot(Snapshot& into) const;  // the same, reusing into's memory
  // s must come from snapshot() of a Model built from the same plan. The
  // world, the monitor and the monitor flags are not part of it.
  void restore(const Snapshot& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs the model under a scenario (instinct run --engine model).
class ModelTraceTarget : public host::TraceTarget {
 public:
  explicit ModelTraceTarget(Model& m) : m_(m) {}
  void setEnv(const Env& env) override { m_.setEnv(env); }
  void setEventMonitor(const Monitor* monitor) override {
    m_.attachMonitor(monitor);
    m_.setGlobalMonitorFlags(monitor ? kAllEvents : 0);
  }
  Status runPlan() override { return m_.runPlan(); }
  void processTimers(uint16_t t) override { m_.processTimers(t); }

 private:
  Model& m_;
};

}  // namespace instinct::model
