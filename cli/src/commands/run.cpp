// instinct run: the canonical trace (SPEC §13) of a plan under a scenario,
// or the same run for a person (--pretty).
#include <iostream>
#include <memory>

#include "commands.h"
#include "instinct/host/plan_file.h"
#include "instinct/image.h"
#include "instinct/host/trace.h"
#include "instinct/model/model.h"

namespace instinct::cli {

namespace {

struct RunOptions {
  std::string plan, scenario, names;
  int ids = 0;  // 0: 8 when the plan fits 8-bit IDs, else 16 (idsFor)
  bool events = false, lenient = false, pretty = false;
  std::string engine = "core";
};

const char* driveStatusName(DriveStatus s) {
  switch (s) {
    case DriveStatus::NotRunning: return "NOT_RUNNING";
    case DriveStatus::Running: return "RUNNING";
    case DriveStatus::Interrupted: return "INTERRUPTED";
  }
  return "?";
}

// Rewrites one canonical trace line for a person, names in place of IDs.
std::string prettyLine(const std::string& line, const host::Names& names) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  auto num = [](const std::string& s) { return static_cast<uint32_t>(std::stoul(s)); };
  auto status = [](const std::string& s) {
    return s == "S" ? "SUCCESS" : s == "F" ? "FAIL" : s == "P" ? "IN_PROGRESS" : "ERROR";
  };
  if (w[0] == "cycle") return "cycle " + w[1];
  if (w[0] == "result") return std::string("  result ") + status(w[1]);
  if (w[0] == "sense") return "  sense " + names.sense(num(w[1])) + " = " + w[2];
  if (w[0] == "action")
    return "  action " + names.action(num(w[1])) + " value " + w[2] + (w[3] == "1" ? " (poll)" : " (new)") +
           " -> " + status(w[5]);
  if (w[0] == "event" && w[1] == "sense") return "    . sense " + names.sense(num(w[2])) + " read " + w[3];
  if (w[0] == "event") return "    . " + w[1] + " " + names.element(num(w[2]));
  return line;
}

template <class Id>
int runWith(const RunOptions& o) {
  host::Diagnostics diags;
  host::HostPlanner<Id> planner;
  const bool loaded = planner.loadFile(o.plan, o.lenient, diags);
  host::Scenario scenario;
  const bool scenarioOk = host::loadScenarioFile(o.scenario, IdTraits<Id>::kBits, scenario, diags);
  for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
  if (!loaded && IdTraits<Id>::kBits == 8) {
    // A plan with values above 255 may be a 16-bit plan (the Robot World's are).
    host::HostPlanner<uint16_t> wide;
    host::Diagnostics ignored;
    if (wide.loadFile(o.plan, o.lenient, ignored))
      std::cerr << o.plan << ": note: the plan loads with 16-bit IDs; try --ids 16\n";
  }
  if (!loaded || !scenarioOk) return 1;
  host::Names names = planner.names();
  host::Diagnostics nameDiags;
  if (!o.names.empty() && !host::loadNamesFile(o.names, IdTraits<Id>::kBits, names, nameDiags)) {
    for (const host::Diagnostic& d : nameDiags) std::cerr << d.str() << "\n";
    return 1;
  }

  // The image engine runs the same plan from its binary image; the model
  // engine runs the reference model (model/) built from the plan's description.
  std::vector<uint8_t> image, rtBuffer;
  std::unique_ptr<ImagePlanner<Id, RamMem>> imagePlanner;
  std::unique_ptr<model::Model> modelPlanner;
  std::unique_ptr<host::TraceTarget> target;
  if (o.engine == "model") {
    modelPlanner = std::make_unique<model::Model>(planner.desc());
    target = std::make_unique<model::ModelTraceTarget>(*modelPlanner);
  } else if (o.engine == "image") {
    image.resize(imageBytes(planner.core().counts()));
    writeImage(planner.core(), image.data(), image.size());
    rtBuffer.resize(ImagePlanner<Id, RamMem>::runtimeBytesFor(image.data(), image.size()));
    imagePlanner = std::make_unique<ImagePlanner<Id, RamMem>>(Env());
    if (!imagePlanner->attach(image.data(), image.size(), rtBuffer.data(), rtBuffer.size())) {
      std::cerr << o.plan << ": the binary image of this plan was refused\n";
      return 1;
    }
    target = std::make_unique<host::CoreTraceTarget<ImagePlanner<Id, RamMem>>>(*imagePlanner);
  } else {
    target = std::make_unique<host::CoreTraceTarget<host::HostPlanner<Id>>>(planner);
  }

  host::TraceOptions topt;
  topt.events = o.events;
  if (o.pretty) {
    const auto& view = planner.core().view();
    topt.afterCycle = [&](uint64_t, Status) {
      if (o.engine == "model") {
        // The same line from the model's own state, drives in plan order.
        const host::PlanState st = modelPlanner->state();
        std::cout << "  drives:";
        for (const host::ElementDesc* d : planner.desc().ofKind(Kind::Drive)) {
          const host::ElementState& s = st.elements.at(d->id());
          std::cout << " " << names.element(s.id) << " " << driveStatusName(s.status) << " p" << s.runtimePriority
                    << (s.latched ? " latched" : "") << ";";
        }
        std::cout << "\n";
        return;
      }
      if (o.engine != "core") return;
      const auto& rt = planner.core().runtime();
      std::cout << "  drives:";
      for (Id d = 0; d < view.n(Kind::Drive); ++d) {
        const auto& s = rt.drives[d];
        std::cout << " " << names.element(view.idOf(Kind::Drive, d)) << " "
                  << driveStatusName(static_cast<DriveStatus>(s.flags & rtbits::kDriveStatus)) << " p"
                  << +s.runtimePriority << ((s.flags & rtbits::kDriveLatched) ? " latched" : "") << ";";
      }
      std::cout << "\n";
    };
  }
  host::runScenario(*target, scenario, topt, [&](const std::string& line) {
    std::cout << (o.pretty ? prettyLine(line, names) : line) << "\n";
  });
  return 0;
}

}  // namespace

void addRun(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run a plan under a scenario and print the canonical trace (SPEC §13)");
  run->add_option("plan", o->plan, "plan file (.inst)")->required()->check(CLI::ExistingFile);
  run->add_option("--scenario", o->scenario, "scenario file (sense/action/timers/cycle directives)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--ids", o->ids, "element ID width: 8 or 16 (default: 8 when the plan fits, else 16)")->check(CLI::IsMember({8, 16}));
  run->add_flag("--events", o->events, "attach a monitor with every global flag set; add the event lines");
  run->add_flag("--lenient", o->lenient, "skip refused plan lines with a warning, as the 2016 robot did");
  run->add_flag("--pretty", o->pretty, "print the run for a person: names, drive states");
  run->add_option("--names", o->names, "names file (PELEM/RACTION/RSENSE lines) for --pretty")
      ->check(CLI::ExistingFile);
  run->add_option("--engine", o->engine,
                  "what runs the plan: core (plan in RAM), image (binary image) or model (the reference model)")
      ->check(CLI::IsMember({"core", "image", "model"}));
  run->callback([o] {
    o->ids = idsFor(o->plan, o->lenient, o->ids, "instinct run");
    setExitCode(o->ids == 8 ? runWith<uint8_t>(*o) : runWith<uint16_t>(*o));
  });
}

}  // namespace instinct::cli
