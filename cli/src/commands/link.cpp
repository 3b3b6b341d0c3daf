// instinct link: upload, control and watch a planner running on a robot over
// a serial line (firmware/avr/robot.cpp), or on the robot firmware in simavr
// (--sim). The actions after the options run in the order given, on one
// connection:
//
//   instinct link --sim upload PLAN.inst monitor --seconds 5
//   instinct link --port /dev/ttyACM0 send "D N 12" run
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "commands.h"
#include "instinct/host/link.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"
#if INSTINCT_BENCH_AVR
#include "link_sim.h"
#endif

#ifndef INSTINCT_FIRMWARE_DIR
#define INSTINCT_FIRMWARE_DIR ""
#endif

namespace instinct::cli {

namespace {

volatile std::sig_atomic_t interrupted = 0;
void onInterrupt(int) { interrupted = 1; }

struct LinkOptions {
  std::string port;
  uint32_t baud = 115200;
  bool sim = false;
  std::string mcu = "atmega2560";
  int ids = 8;
  std::string firmware = INSTINCT_FIRMWARE_DIR;
  double timeout = 5;
  // Per action.
  std::string uploadPlan, sendLine, scenario, names, log, monScenario, monPlan;
  uint32_t stepCycles = 1;
  bool lenient = false;
  int rate = 0, scenarioRate = 100, monRate = 0;
  double seconds = 0;
  bool fast = false;
};

bool fail(const std::string& why) {
  std::cerr << "instinct link: " << why << "\n";
  setExitCode(1);
  return false;
}

// What the session knows of the plan on the robot: its elements (kinds) and names.
struct Session {
  std::unique_ptr<host::LinkTransport> transport;
  std::unique_ptr<host::LinkClient> client;
  host::PlanDesc plan;
#if INSTINCT_BENCH_AVR
  avrbench::SimRobot* sim = nullptr;
#endif
  host::Names names;
  std::map<uint32_t, Kind> kinds;  // asked with D N when the plan is not known here
  host::Scenario scenario, monScenario;
};

bool loadScenario(const std::string& file, int ids, host::Scenario& sc) {
  host::Diagnostics diags;
  if (host::loadScenarioFile(file, ids, sc, diags)) return true;
  for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
  return fail(file + ": the scenario does not load");
}

// The scenarios' world goes to the board before any upload (it takes it only then).
bool prepareWorld(const LinkOptions& o, Session& s) {
  std::vector<const host::Scenario*> all;
  if (!o.scenario.empty()) {
    if (!loadScenario(o.scenario, o.ids, s.scenario)) return false;
    all.push_back(&s.scenario);
  }
  if (!o.monScenario.empty()) {
    if (!loadScenario(o.monScenario, o.ids, s.monScenario)) return false;
    all.push_back(&s.monScenario);
  }
  std::string error;
  if (!all.empty() && !host::sendWorld(*s.client, all, error)) return fail("the robot's board takes no world: " + error);
  return true;
}

bool connect(const LinkOptions& o, Session& s) {
  std::string error;
  if (o.sim) {
#if INSTINCT_BENCH_AVR
    const std::string elf = avrbench::robotElf(o.firmware, o.mcu, o.ids);
    if (access(elf.c_str(), R_OK) != 0)
      return fail("no robot firmware " + elf + " (build the firmware, or give --firmware DIR)");
    auto sim = avrbench::SimRobot::start(o.mcu, elf, error);
    if (!sim) return fail(error);
    s.sim = sim.get();
    s.transport = std::move(sim);
#else
    return fail("--sim needs simavr (libsimavr-dev, libelf-dev) when instinct is built");
#endif
  } else {
    s.transport = host::openSerial(o.port, o.baud, error);
    if (!s.transport) return fail(error);
  }
  s.client = std::make_unique<host::LinkClient>(*s.transport);
  // A real board resets when the port opens; either way, wait for it to answer.
  host::LinkReply r;
  for (int i = 0; i < 3; ++i) {
    r = s.client->command("!hello", o.sim ? 1.0 : 2.0);
    if (r.ok) break;
  }
  if (!r.ok) return fail("no answer from " + s.transport->describe() + ": " + r.text);
  std::cerr << s.transport->describe() << ": " << r.text << "\n";
  return true;
}

bool expectOk(Session& s, const std::string& line, double timeout = 5) {
  const host::LinkReply r = s.client->command(line, timeout);
  if (!r.ok) return fail("'" + line + "': " + host::explainRefusal(r.text, ""));
  return true;
}

bool doUpload(const LinkOptions& o, Session& s) {
  host::Diagnostics diags;
  std::string text;
  if (!host::readPlanFile(o.uploadPlan, text, diags)) {
    for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
    return fail("cannot read " + o.uploadPlan);
  }
  const double t0 = s.transport->now();
  const host::UploadResult u = host::upload(*s.client, text, o.uploadPlan, o.ids, o.lenient);
  for (const std::string& w : u.skipped) std::cerr << o.uploadPlan << ": warning: line skipped: " << w << "\n";
  if (!u.ok) return fail(o.uploadPlan + ": " + u.error + " (the old plan is still the one on the robot)");
  std::cerr << o.uploadPlan << ": " << u.lines << " lines sent, " << u.elements
            << " elements read back identical, running from cycle " << u.fromCycle << " (" << std::fixed
            << std::setprecision(2) << s.transport->now() - t0 << " s)\n";
  // Kinds and names for the monitor.
  host::HostPlanner<uint16_t> hp;
  host::Diagnostics ignored;
  if (hp.loadText(text, o.uploadPlan, o.lenient, ignored)) {
    s.plan = hp.desc();
    s.names = hp.names();
  }
  return true;
}

bool doSend(Session& s, const std::string& line) {
  const host::LinkReply r = s.client->command(line, 5);
  if (r.timedOut) return fail(r.text);
  if (!r.ok) return fail("'" + line + "': " + host::explainRefusal(r.text, ""));
  std::cout << (r.text.empty() ? "OK" : r.text) << "\n";
  return true;
}

bool doScenario(const LinkOptions& o, Session& s) {
  const host::Scenario& sc = s.scenario;
  if (!expectOk(s, "!rate " + std::to_string(o.scenarioRate)) || !expectOk(s, "!mon 63")) return false;
  uint64_t first = 0, cycles = 0, events = 0, bytes = 0;
  s.client->onCycle = [&](const host::LinkCycle& c) {
    if (!first) first = c.cycle;
    ++cycles;
    events += c.events.size();
    bytes += c.lineBytes;
    if (c.dropped) std::cerr << "cycle " << c.cycle - first + 1 << ": " << c.droppedEvents << " events dropped\n";
    for (const std::string& l : host::traceLines(c, first)) std::cout << l << "\n";
  };
  std::string error;
  const bool ok = host::playScenario(*s.client, sc, error);
  s.client->onCycle = nullptr;
  if (!ok) return fail(o.scenario + ": " + error);
  const host::LinkCounters& n = s.client->counters();
  std::cerr << o.scenario << ": " << cycles << " cycles, " << events << " events, " << bytes
            << " bytes of cycle frames on the line (" << std::fixed << std::setprecision(1)
            << (cycles ? static_cast<double>(bytes) / static_cast<double>(cycles) : 0.0) << " a cycle)\n";
#if INSTINCT_BENCH_AVR
  if (s.sim && s.sim->timing().cycles) {
    const avrbench::SimRobot::Timing& t = s.sim->timing();
    std::cerr << "AVR cycles a plan cycle: runPlan mean " << t.planSum / t.cycles << " max " << t.planMax
              << ", the whole cycle (events packed, frame queued) mean " << t.wholeSum / t.cycles << " max "
              << t.wholeMax << "\n";
  }
#endif
  if (n.droppedEvents || n.lostFrames || n.badFrames)
    std::cerr << "instinct link: " << n.droppedEvents << " events dropped, " << n.lostFrames << " frames lost, "
              << n.badFrames << " bad frames\n";
  return true;
}

// --- the live view -------------------------------------------------------------------------

struct View {
  const Session* s = nullptr;
  std::string where;
  uint64_t cycle = 0, firstCycle = 0;
  double time = 0, firstTime = -1;
  Status result = FAIL;
  uint32_t drive = 0, competence = 0, element = 0;
  std::map<uint32_t, int32_t> senses;
  std::deque<std::pair<double, size_t>> recent;  // (time, events) of the last second's cycles
  std::deque<std::pair<double, size_t>> recentBytes;
  uint64_t bytes = 0, cycles = 0;
  std::map<uint32_t, uint64_t> runs;  // executions per element

  Kind kindOf(uint32_t id) const {
    if (const host::ElementDesc* e = s->plan.find(id)) return e->kind;
    auto it = s->kinds.find(id);
    return it == s->kinds.end() ? Kind::Action : it->second;
  }
  bool known(uint32_t id) const { return s->plan.find(id) || s->kinds.count(id); }

  void add(const host::LinkCycle& c) {
    if (firstTime < 0) {
      firstTime = c.time;
      firstCycle = c.cycle;
    }
    cycle = c.cycle;
    time = c.time;
    result = c.result;
    ++cycles;
    bytes += c.lineBytes;
    uint32_t d = 0, comp = 0, el = 0;
    for (const host::LinkEvent& e : c.events) {
      if (e.event == Event::Sense) {
        senses[e.id] = e.value;
        continue;
      }
      if (e.event != Event::Executed) continue;
      ++runs[e.id];
      switch (kindOf(e.id)) {
        case Kind::Drive: d = e.id; break;
        case Kind::Competence: comp = e.id; break;
        case Kind::Action:
        case Kind::ActionPattern: el = e.id; break;
        default: break;
      }
    }
    if (!c.dropped) {
      drive = d;
      competence = comp;
      element = el;
    }
    recent.emplace_back(c.time, c.events.size() + c.droppedEvents);
    recentBytes.emplace_back(c.time, c.lineBytes);
    while (!recent.empty() && recent.front().first < c.time - 1.0) recent.pop_front();
    while (!recentBytes.empty() && recentBytes.front().first < c.time - 1.0) recentBytes.pop_front();
  }

  std::string name(uint32_t id) const { return id ? s->names.element(id) : "-"; }

  std::string screen() const {
    const host::LinkCounters& n = s->client->counters();
    size_t events = 0, b = 0;
    for (const auto& r : recent) events += r.second;
    for (const auto& r : recentBytes) b += r.second;
    const double span = recent.size() > 1 ? recent.back().first - recent.front().first : 0;
    const double perCycle = recent.size() > 1 ? span / static_cast<double>(recent.size() - 1) : 0;
    std::ostringstream o;
    o << std::fixed;
    o << "instinct link -- " << where << "\n";
    o << "cycle " << cycle << "   t " << std::setprecision(2) << time << " s   plan rate "
      << std::setprecision(0) << (perCycle > 0 ? 1.0 / perCycle : 0) << " Hz   result " << host::statusLetter(result)
      << "\n\n";
    o << "  drive       " << name(drive) << "\n";
    o << "  competence  " << name(competence) << "\n";
    o << "  running     " << name(element) << "\n\n";
    o << "  senses (last value read)\n";
    size_t col = 0;
    for (const auto& kv : senses) {
      std::ostringstream cell;
      cell << s->names.sense(kv.first) << " = " << kv.second;
      o << (col % 2 ? "" : "    ") << std::left << std::setw(36) << cell.str() << std::right;
      if (++col % 2 == 0) o << "\n";
    }
    if (col % 2) o << "\n";
    o << "\n  events/s " << events << "   line " << b << " B/s (" << std::setprecision(1)
      << (recent.empty() ? 0.0 : static_cast<double>(b) / static_cast<double>(recent.size())) << " B/cycle)"
      << "   dropped " << n.droppedEvents << " events in " << n.droppedCycles << " cycles"
      << "   frames lost " << n.lostFrames << "   bad " << n.badFrames << "\n";
    // The elements that ran most in this session.
    std::vector<std::pair<uint64_t, uint32_t>> top;
    for (const auto& kv : runs) top.emplace_back(kv.second, kv.first);
    std::sort(top.rbegin(), top.rend());
    o << "  most run:";
    for (size_t i = 0; i < top.size() && i < 4; ++i) o << "  " << name(top[i].second) << " x" << top[i].first;
    o << "\n";
    return o.str();
  }
};

std::string jsonName(const host::Names& names, bool sense, uint32_t id) {
  const auto& m = sense ? names.senses : names.elements;
  auto it = m.find(id);
  return it == m.end() ? "" : it->second;
}

bool doMonitor(const LinkOptions& o, Session& s) {
  if (!o.names.empty()) {
    host::Diagnostics diags;
    if (!host::loadNamesFile(o.names, o.ids, s.names, diags)) {
      for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
      return fail("the names do not load");
    }
  }
  if (!o.monPlan.empty()) {
    host::HostPlanner<uint16_t> hp;
    host::Diagnostics diags;
    if (!hp.loadFile(o.monPlan, false, diags)) return fail(o.monPlan + ": the plan does not load");
    s.plan = hp.desc();
  }
  std::ofstream log;
  if (!o.log.empty()) {
    log.open(o.log);
    if (!log) return fail("cannot write " + o.log);
  }
  View v;
  v.s = &s;
  v.where = s.transport->describe();
  const bool tty = isatty(STDOUT_FILENO);
  double lastDraw = 0;
  auto draw = [&](bool force) {
    const double now = s.transport->now();
    if (!force && (!tty || now - lastDraw < 0.2)) return;
    lastDraw = now;
    std::cout << (tty ? "\x1b[H\x1b[2J" : "") << v.screen() << std::flush;
  };
  std::vector<uint32_t> unknown;
  s.client->onCycle = [&](const host::LinkCycle& c) {
    for (const host::LinkEvent& e : c.events)
      if (e.event == Event::Executed && !v.known(e.id)) unknown.push_back(e.id);
    v.add(c);
    if (log) {
      const double us = std::round(c.time * 1e6) / 1e6;  // the robot's clock has 4 us ticks
      for (const host::LinkEvent& e : c.events) {
        nlohmann::ordered_json j;
        const bool sense = e.event == Event::Sense;
        j["time"] = us;
        j["cycle"] = c.cycle;
        j["event"] = host::eventName(e.event);
        j["id"] = e.id;
        j["name"] = jsonName(s.names, sense, e.id);
        if (sense) j["value"] = e.value;
        log << j.dump() << "\n";
      }
      nlohmann::ordered_json j;
      j["time"] = us;
      j["cycle"] = c.cycle;
      j["event"] = c.dropped ? "dropped" : "result";
      j["value"] = c.dropped ? nlohmann::ordered_json(c.droppedEvents)
                             : nlohmann::ordered_json(std::string(1, host::statusLetter(c.result)));
      log << j.dump() << "\n";
    }
    draw(false);
  };
  // The kinds of elements this host does not know, from the robot itself.
  auto learn = [&] {
    while (!unknown.empty()) {
      const uint32_t id = unknown.back();
      unknown.pop_back();
      if (v.known(id)) continue;
      const host::LinkReply r = s.client->command("D N " + std::to_string(id), 2);
      Kind k = Kind::Action;
      if (r.ok && r.text.size() > 2 && kindOfLetter(r.text[2], k)) s.kinds[id] = k;
    }
  };
#if INSTINCT_BENCH_AVR
  if (s.sim) s.sim->setRealTime(!o.fast);
#endif
  std::signal(SIGINT, onInterrupt);
  bool ok = expectOk(s, "!mon 63") && (!o.monRate || expectOk(s, "!rate " + std::to_string(o.monRate)));
  if (ok && !o.monScenario.empty()) {
    std::string error;
    if (!host::playScenario(*s.client, s.monScenario, error)) ok = fail(o.monScenario + ": " + error);
  } else if (ok) {
    ok = expectOk(s, "!run");
    const double end = s.transport->now() + o.seconds;
    while (ok && !interrupted && (o.seconds <= 0 || s.transport->now() < end)) {
      if (!s.client->pump(0.05)) ok = fail("the link is gone");
      learn();
    }
    ok = expectOk(s, "!stop") && ok;
  }
  std::signal(SIGINT, SIG_DFL);
  learn();
  s.client->onCycle = nullptr;
  draw(true);
#if INSTINCT_BENCH_AVR
  if (s.sim) s.sim->setRealTime(false);
#endif
  return ok;
}

// instinct replay: a monitor log (JSON lines) as the run it records.
struct ReplayOptions {
  std::string log, names;
  bool trace = false;
  int ids = 8;
};

int replay(const ReplayOptions& o) {
  host::Names names;
  if (!o.names.empty()) {
    host::Diagnostics diags;
    if (!host::loadNamesFile(o.names, o.ids, names, diags)) {
      for (const host::Diagnostic& d : diags) std::cerr << d.str() << "\n";
      return 1;
    }
  }
  uint64_t first = 0, cycle = 0;
  std::string error;
  const bool read = readMonitorLog(o.log, [&](const nlohmann::json& j, int) {
    const uint64_t c = j["cycle"].get<uint64_t>();
    const std::string ev = j["event"].get<std::string>();
    if (!first) first = c;
    if (c != cycle) {
      cycle = c;
      if (o.trace)
        std::cout << "cycle " << c - first + 1 << "\n";
      else
        std::cout << "cycle " << c << "  t " << std::fixed << std::setprecision(4) << j.value("time", 0.0) << " s\n";
    }
    const uint32_t id = j.value("id", 0u);
    if (ev == "result") {
      std::cout << (o.trace ? "result " : "  result ") << j["value"].get<std::string>() << "\n";
    } else if (ev == "dropped") {
      std::cout << (o.trace ? "# " : "  ") << j["value"].get<uint64_t>() << " events dropped\n";
    } else if (ev == "sense") {
      const int32_t v = j.value("value", 0);
      if (o.trace)
        std::cout << "event sense " << id << " " << v << "\n";
      else
        std::cout << "    . sense " << names.sense(id) << " read " << v << "\n";
    } else if (o.trace) {
      std::cout << "event " << ev << " " << id << "\n";
    } else {
      std::cout << "    . " << ev << " " << names.element(id) << "\n";
    }
  }, error);
  if (!read) return fail(error), 1;
  return 0;
}

}  // namespace

bool readMonitorLog(const std::string& path, const std::function<void(const nlohmann::json&, int)>& each,
                    std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  int lineNo = 0;
  for (std::string line; std::getline(in, line);) {
    ++lineNo;
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("cycle") || !j["cycle"].is_number_unsigned() ||
        !j.contains("event") || !j["event"].is_string()) {
      error = path + ":" + std::to_string(lineNo) + ": not a line of a monitor log (a JSON object with cycle and event)";
      return false;
    }
    each(j, lineNo);
  }
  return true;
}

void addReplay(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* r = app.add_subcommand("replay", "Show a monitor log (instinct link monitor --log) as the run it records");
  r->add_option("log", o->log, "the log (JSON lines)")->required()->check(CLI::ExistingFile);
  r->add_option("--names", o->names, "names file (PELEM/RACTION/RSENSE lines)")->check(CLI::ExistingFile);
  r->add_flag("--trace", o->trace,
              "the lines of instinct run --events (less the world's), cycles numbered from the log's first");
  r->callback([o] { setExitCode(replay(*o)); });
}

void addLink(CLI::App& app) {
  auto o = std::make_shared<LinkOptions>();
  CLI::App* link = app.add_subcommand(
      "link", "Upload, control and watch a plan on a robot over a serial line (or on the robot firmware in simavr)");
  link->add_option("--port", o->port, "serial device of the robot (e.g. /dev/ttyACM0)");
  link->add_option("--baud", o->baud, "baud rate of the serial line (default 115200)");
  link->add_flag("--sim", o->sim, "run the robot firmware in simavr, in-process, instead of a serial port");
  link->add_option("--mcu", o->mcu, "--sim: the part (atmega2560 or atmega328p)")
      ->check(CLI::IsMember({"atmega2560", "atmega328p"}));
  link->add_option("--ids", o->ids, "element ID width of the robot's firmware: 8 or 16")->check(CLI::IsMember({8, 16}));
  link->add_option("--firmware", o->firmware, "--sim: folder of the robot firmware ELFs (robot-id<N>-<mcu>.elf)");
  link->require_subcommand(1, 0);
  link->fallthrough();

  CLI::App* up = link->add_subcommand("upload", "send a plan (.inst or .dia), read every element back, switch to it");
  up->add_option("plan", o->uploadPlan, "plan file")->required()->check(CLI::ExistingFile);
  up->add_flag("--lenient", o->lenient, "skip the lines the robot refuses, as the 2016 robot did");
  CLI::App* send = link->add_subcommand("send", "send one command line (SPEC §11, or a !control line), print the reply");
  send->add_option("command", o->sendLine, "the line, quoted")->required();
  link->add_subcommand("run", "run the plan at the plan rate");
  link->add_subcommand("stop", "stop after the plan cycle under way");
  CLI::App* step = link->add_subcommand("step", "run K plan cycles (default 1)");
  step->add_option("cycles", o->stepCycles, "K");
  CLI::App* rate = link->add_subcommand("rate", "set the plan rate");
  rate->add_option("hz", o->rate, "plan cycles a second")->required();
  link->add_subcommand("status", "the robot's cycle, rate, events sent and dropped");
  CLI::App* scn = link->add_subcommand(
      "scenario", "play a scenario on the simulated robot's world; print the trace the link carried");
  scn->add_option("file", o->scenario, "scenario (SPEC §13)")->required()->check(CLI::ExistingFile);
  scn->add_option("--rate", o->scenarioRate, "plan rate while it plays (default 100)");
  CLI::App* mon = link->add_subcommand("monitor", "live view of the running plan, and an event log");
  mon->add_option("--names", o->names, "names file (PELEM/RACTION/RSENSE lines)")->check(CLI::ExistingFile);
  mon->add_option("--plan", o->monPlan, "the plan on the robot, for element kinds (else asked with D N)")
      ->check(CLI::ExistingFile);
  mon->add_option("--log", o->log, "write every event as a JSON line (time, cycle, event, id, name, value)");
  mon->add_option("--seconds", o->seconds, "stop after this many seconds (robot time; default: Ctrl-C)");
  mon->add_option("--rate", o->monRate, "set the plan rate first");
  mon->add_option("--scenario", o->monScenario, "--sim: play this scenario instead of running freely")
      ->check(CLI::ExistingFile);
  mon->add_flag("--fast", o->fast, "--sim: run as fast as the host can, not at the wall clock's pace");

  link->callback([o, link] {
    if (o->sim == !o->port.empty()) {
      fail("give either --sim or --port DEVICE");
      return;
    }
    Session s;
    if (!connect(*o, s) || !prepareWorld(*o, s)) return;
    for (CLI::App* sub : link->get_subcommands()) {
      const std::string n = sub->get_name();
      bool ok = true;
      if (n == "upload") ok = doUpload(*o, s);
      else if (n == "send") ok = doSend(s, o->sendLine);
      else if (n == "run") ok = expectOk(s, "!run");
      else if (n == "stop") ok = expectOk(s, "!stop");
      else if (n == "step") {
        ok = expectOk(s, "!step " + std::to_string(o->stepCycles)) &&
             (s.client->waitNotice("stopped", 10 + o->stepCycles * 1.0) || fail("the steps did not finish"));
      } else if (n == "rate") ok = expectOk(s, "!rate " + std::to_string(o->rate));
      else if (n == "status") ok = doSend(s, "!status");
      else if (n == "scenario") ok = doScenario(*o, s);
      else if (n == "monitor") ok = doMonitor(*o, s);
      if (!ok) return;
    }
  });
}

}  // namespace instinct::cli
