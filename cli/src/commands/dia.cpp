// instinct import / export / draw: iVDL drawings (Dia) to plan text and
// back, and plan diagrams (Graphviz) with an optional coverage map.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "instinct/host/dia.h"
#include "instinct/host/draw.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/scenario.h"
#include "instinct/host/trace.h"

namespace instinct::cli {

namespace {

// Writes text to path through a temporary file beside it, so that a failure
// leaves no partial output; "" or "-" is standard output.
bool writeOutput(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    return static_cast<bool>(std::cout);
  }
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    std::ofstream out(path, std::ios::binary);  // a device or pipe: no temporary beside it
    out << text;
    return static_cast<bool>(out);
  }
  const std::string tmp = path + ".tmp-instinct";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      std::cerr << path << ": cannot write the file\n";
      std::remove(tmp.c_str());
      return false;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::cerr << path << ": cannot write the file (" << ec.message() << ")\n";
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

void printDiags(const host::Diagnostics& diags) {
  for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
}

struct ImportOptions {
  std::string drawing, out;
  bool lenient = false;
};

int runImport(const ImportOptions& o) {
  host::Diagnostics diags;
  std::string bytes, text;
  if (!host::readFile(o.drawing, bytes, diags)) {
    printDiags(diags);
    return 1;
  }
  const bool ok = host::importDia(bytes, o.drawing, o.lenient, text, diags);
  printDiags(diags);
  if (!ok) return 1;
  return writeOutput(o.out, text) ? 0 : 1;
}

struct ExportOptions {
  std::string plan, names, out;
  bool lenient = false;
};

// Loads a plan (16-bit IDs take every plan) and its names: the plan file's
// own names lines, then --names.
bool loadPlan(const std::string& plan, const std::string& namesFile, bool lenient, host::HostPlanner<uint16_t>& p,
              host::Names& names) {
  host::Diagnostics diags;
  bool ok = p.loadFile(plan, lenient, diags);
  names = p.names();
  if (ok && !namesFile.empty()) ok = host::loadNamesFile(namesFile, 16, names, diags);
  printDiags(diags);
  return ok;
}

int runExport(const ExportOptions& o) {
  host::HostPlanner<uint16_t> p;
  host::Names names;
  if (!loadPlan(o.plan, o.names, o.lenient, p, names)) return 1;
  std::string xml, error;
  if (!host::exportDia(p.desc(), names, xml, error)) {
    std::cerr << o.plan << ": " << error << "\n";
    return 1;
  }
  return writeOutput(o.out, xml) ? 0 : 1;
}

struct DrawOptions {
  std::string plan, names, out, run, log;
  bool lenient = false;
  int ids = 0;  // 0: 8-bit when the plan fits, else 16
};

// Runs the scenario on the plan with every monitor event on and counts them.
template <class Id>
bool coverageOf(const DrawOptions& o, host::Coverage& coverage) {
  host::HostPlanner<Id> p;
  host::Diagnostics diags;
  host::Scenario scenario;
  const bool ok = p.loadFile(o.plan, o.lenient, diags) &&
                  host::loadScenarioFile(o.run, IdTraits<Id>::kBits, scenario, diags);
  printDiags(diags);
  if (!ok) return false;
  host::CoreTraceTarget<host::HostPlanner<Id>> target(p);
  host::TraceOptions topt;
  topt.events = true;
  host::runScenario(target, scenario, topt, [&](const std::string& line) { coverage.addTraceLine(line); });
  return true;
}

// Counts the events of a monitor log (instinct link monitor --log): what the
// robot did, drawn as a run on the host is.
bool coverageOfLog(const std::string& path, host::Coverage& coverage) {
  coverage.scenario = std::filesystem::path(path).filename().string();
  uint64_t cycle = 0;
  bool any = false;
  std::string error;
  const bool read = readMonitorLog(path, [&](const nlohmann::json& j, int) {
    const uint64_t c = j["cycle"].get<uint64_t>();
    if (!any || c != cycle) coverage.addTraceLine("cycle " + std::to_string(c));
    any = true;
    cycle = c;
    const std::string ev = j["event"].get<std::string>();
    if (ev != "result" && ev != "dropped" && ev != "sense" && j.contains("id") && j["id"].is_number_unsigned())
      coverage.addTraceLine("event " + ev + " " + std::to_string(j["id"].get<uint32_t>()));
  }, error);
  if (!read) std::cerr << error << "\n";
  return read;
}

int runDraw(const DrawOptions& o) {
  std::string format = "dot";
  if (!o.out.empty() && o.out != "-") {
    format = std::filesystem::path(o.out).extension().string();
    if (!format.empty()) format = format.substr(1);
    if (format != "dot" && format != "svg" && format != "png") {
      std::cerr << o.out << ": the output must end in .svg, .dot or .png\n";
      return 1;
    }
  }
  host::HostPlanner<uint16_t> p;
  host::Names names;
  if (!loadPlan(o.plan, o.names, o.lenient, p, names)) return 1;
  host::Coverage coverage;
  host::DrawOptions dopt;
  dopt.title = std::filesystem::path(o.plan).filename().string();
  if (!o.run.empty()) {
    coverage.scenario = std::filesystem::path(o.run).filename().string();
    int bits = o.ids;
    if (!bits) {
      host::HostPlanner<uint8_t> narrow;
      host::Diagnostics ignored;
      bits = narrow.loadFile(o.plan, o.lenient, ignored) ? 8 : 16;
    }
    if (!(bits == 8 ? coverageOf<uint8_t>(o, coverage) : coverageOf<uint16_t>(o, coverage))) return 1;
    dopt.coverage = &coverage;
  } else if (!o.log.empty()) {
    if (!coverageOfLog(o.log, coverage)) return 1;
    dopt.coverage = &coverage;
  }
  std::string text = host::planDot(p.desc(), names, dopt);
  if (format != "dot") {
    std::string rendered, error;
    if (!host::renderDot(text, format, rendered, error)) {
      std::cerr << o.plan << ": " << error << "\n";
      return 1;
    }
    text = std::move(rendered);
  }
  return writeOutput(o.out, text) ? 0 : 1;
}

}  // namespace

void addDia(CLI::App& app) {
  auto im = std::make_shared<ImportOptions>();
  CLI::App* imp = app.add_subcommand("import", "Convert an iVDL drawing (Dia file) into plan text with its names");
  imp->add_option("drawing", im->drawing, "drawing (.dia, gzip-compressed or plain XML)")
      ->required()
      ->check(CLI::ExistingFile);
  imp->add_option("-o,--output", im->out, "plan file to write (default: standard output)");
  imp->add_flag("--lenient", im->lenient,
                "write what the 2016 Dia export wrote where the drawing is wrong, with a warning for each");
  imp->callback([im] { setExitCode(runImport(*im)); });

  auto ex = std::make_shared<ExportOptions>();
  CLI::App* exp = app.add_subcommand("export", "Write an iVDL drawing (Dia file) of a plan, laid out by Graphviz");
  exp->add_option("plan", ex->plan, "plan file (.inst or .dia)")->required()->check(CLI::ExistingFile);
  exp->add_option("--names", ex->names, "names file (PELEM/RACTION/RSENSE lines)")->check(CLI::ExistingFile);
  exp->add_option("-o,--output", ex->out, "drawing to write (.dia; default: standard output)")->required();
  exp->add_flag("--lenient", ex->lenient, "skip refused plan lines with a warning, as the 2016 robot did");
  exp->callback([ex] { setExitCode(runExport(*ex)); });

  auto dr = std::make_shared<DrawOptions>();
  CLI::App* draw = app.add_subcommand("draw", "Draw a plan's hierarchy with Graphviz, optionally as a coverage map of a run");
  draw->add_option("plan", dr->plan, "plan file (.inst or .dia)")->required()->check(CLI::ExistingFile);
  draw->add_option("--names", dr->names, "names file (PELEM/RACTION/RSENSE lines)")->check(CLI::ExistingFile);
  draw->add_option("-o,--output", dr->out, "OUT.svg, OUT.png or OUT.dot (default: DOT on standard output)");
  draw->add_option("--run", dr->run, "run this scenario first and colour each element by what it did")
      ->check(CLI::ExistingFile);
  draw->add_option("--ids", dr->ids, "element ID width for --run: 8 or 16 (default: 8 when the plan fits)")
      ->check(CLI::IsMember({8, 16}));
  draw->add_option("--log", dr->log, "colour each element by what it did in a monitor log (instinct link monitor --log)")
      ->check(CLI::ExistingFile)
      ->excludes("--run");
  draw->add_flag("--lenient", dr->lenient, "skip refused plan lines with a warning, as the 2016 robot did");
  draw->callback([dr] { setExitCode(runDraw(*dr)); });
}

}  // namespace instinct::cli
