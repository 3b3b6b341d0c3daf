// Loading `.inst` plan files and names files into a core planner (SPEC §11).
#pragma once
#include <memory>
#include <string>

#include "instinct/commands.h"
#include "instinct/host/dia.h"  // readPlanFile: .inst or .dia
#include "instinct/host/diagnostic.h"
#include "instinct/host/plan_desc.h"

namespace instinct::host {

// A core Planner with host-owned memory, its plan description and names.
// load*() builds the new plan aside and swaps it in only when the whole file
// loaded: a refused file leaves the previous plan (and its state) in place.
template <class Id>
class HostPlanner {
 public:
  HostPlanner();
  ~HostPlanner();
  HostPlanner(const HostPlanner&) = delete;
  HostPlanner& operator=(const HostPlanner&) = delete;

  // Strict: any refused line or §12 problem fails the load. Lenient: refused
  // lines are skipped with a warning (as the 2016 robot did), §12 still holds.
  bool loadFile(const std::string& path, bool lenient, Diagnostics& diags);
  bool loadText(const std::string& text, const std::string& fileName, bool lenient, Diagnostics& diags);

  Planner<Id>& core();
  const Planner<Id>& core() const;
  const PlanDesc& desc() const;
  const Names& names() const;
  // Lines the D, S and I commands of the last loaded file printed.
  const std::vector<std::string>& output() const;

  // Kept across loads: a newly loaded plan gets the same world and monitor.
  void setEnv(const Env& env);
  void attachMonitor(const Monitor* monitor);
  void setGlobalMonitorFlags(uint8_t flags);
  Status runPlan() { return core().runPlan(); }
  void processTimers(uint16_t t) { core().processTimers(t); }

 private:
  struct Store;
  std::unique_ptr<Store> store_;
  Env env_;
  const Monitor* monitor_ = nullptr;
  uint8_t globalFlags_ = 0;
  void applyContext();
};

// Reads names lines (PELEM/RACTION/RSENSE) from a file; other command lines
// are ignored. False when a names line is malformed.
bool loadNamesFile(const std::string& path, int idBits, Names& names, Diagnostics& diags);
// One line: true when it is no names line or a well-formed one (then added
// to names); false with the reason and the 1-based column at fault.
bool parseNamesLine(const std::string& line, int idBits, Names& names, int lineNo, std::string& error,
                    int* column = nullptr);

// The 1-based column of field `field` (0-based: 0 is the id of an `A`
// command) of the command on a line, after an optional PLAN; 0 when the
// line has no such field.
int commandFieldColumn(const std::string& line, size_t field);

// The message for a refused command line (without file and line).
template <class Id>
std::string refusalMessage(const std::string& line, const CommandResult& r);

}  // namespace instinct::host
