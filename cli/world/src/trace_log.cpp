#include "instinct/world/trace_log.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace instinct::world {

namespace {

const char* kindLetters(Kind k) {
  switch (k) {
    case Kind::ActionPattern: return "AP";
    case Kind::ActionPatternElement: return "APE";
    case Kind::Competence: return "C";
    case Kind::CompetenceElement: return "CE";
    case Kind::Drive: return "D";
    case Kind::Action: return "A";
  }
  return "?";
}

char eventLetter(Event e) {
  switch (e) {
    case Event::Executed: return 'E';
    case Event::Success: return 'S';
    case Event::InProgress: return 'P';
    case Event::Fail: return 'F';
    case Event::Error: return 'Z';
    case Event::Sense: return 'R';
  }
  return '?';
}

}  // namespace

LogTracer::LogTracer(const Core& core, const host::Names& names, std::function<void(const std::string&)> line)
    : core_(core), names_(names), line_(std::move(line)) {
  monitor_.context = this;
  monitor_.onEvent = onEvent;
  const auto& v = core.view();
  patternAtEntry_.assign(v.n(Kind::ActionPattern), 0);
  competenceAtEntry_.assign(v.n(Kind::Competence), 0);
  ceAtEntry_.assign(v.n(Kind::CompetenceElement), 0);
  checkAtEntry_.assign(v.n(Kind::Action), 0);
}

void LogTracer::onEvent(void* context, const MonitorEvent& e) {
  LogTracer& t = *static_cast<LogTracer*>(context);
  t.line_(t.format(e));
}

std::string LogTracer::format(const MonitorEvent& e) {
  const auto& v = core_.view();
  const auto& rt = core_.runtime();
  std::ostringstream o;
  const Id i = static_cast<Id>(e.index);
  if (e.event == Event::Sense) {
    // The releaser's fields as the plan holds them, its latch after the read.
    if (e.kind == Kind::Drive) {
      const DriveRec<Id>* d = v.drive(i);
      o << "R " << rd<RamMem>(d->senseID) << " " << +rd<RamMem>(d->comparator) << " "
        << static_cast<int16_t>(rd<RamMem>(d->senseValue)) << " " << static_cast<int16_t>(rd<RamMem>(d->hysteresis))
        << " " << static_cast<int16_t>(rd<RamMem>(d->flexHysteresis)) << " "
        << ((rt.drives[i].flags & rtbits::kDriveLatched) ? 1 : 0);
    } else {
      const CERec<Id>* c = v.ce(i);
      o << "R " << rd<RamMem>(c->senseID) << " " << +rd<RamMem>(c->comparator) << " "
        << static_cast<int16_t>(rd<RamMem>(c->senseValue)) << " " << rd<RamMem>(c->hysteresis) << " "
        << rd<RamMem>(c->flexHysteresis) << " " << (rt.ceLatched(i) ? 1 : 0);
    }
    o << " " << e.value;
    return o.str();
  }
  if (e.event == Event::Executed) {
    if (e.kind == Kind::ActionPattern) patternAtEntry_[i] = rt.patternCurrent[i];
    if (e.kind == Kind::Competence) competenceAtEntry_[i] = rt.competenceCurrent[i];
    if (e.kind == Kind::CompetenceElement) ceAtEntry_[i] = static_cast<uint8_t>(rt.ceState(i));
    if (e.kind == Kind::Action) checkAtEntry_[i] = rt.checkForCompleteOf(i);
  }
  auto it = names_.elements.find(e.id);
  const ElementCounters c = core_.counters(e.kind, i);
  o << eventLetter(e.event) << " " << kindLetters(e.kind) << " "
    << (it != names_.elements.end() ? it->second : std::to_string(e.id)) << " " << e.id << " " << c.executions << " "
    << c.successes << " ";
  switch (e.kind) {
    case Kind::Drive: {
      const DriveRt<Id>& d = rt.drives[i];
      o << d.rampCounter << " " << d.intervalCounter << " " << d.runtimePriority << " " << +(d.flags & rtbits::kDriveStatus);
      break;
    }
    case Kind::Competence: {
      // The new focus once it is in progress; on success or failure the
      // one it was entered with (the 2016 planner cleared it afterwards).
      const Id cur = e.event == Event::InProgress ? rt.competenceCurrent[i] : competenceAtEntry_[i];
      o << (cur ? v.idOf(Kind::CompetenceElement, static_cast<Id>(cur - 1)) : 0);
      break;
    }
    case Kind::ActionPattern: {
      const Id cur = patternAtEntry_[i];
      o << (cur ? v.idOf(Kind::ActionPatternElement, static_cast<Id>(cur - 1)) : 0);
      break;
    }
    case Kind::CompetenceElement: o << +ceAtEntry_[i]; break;
    // The APE that runs is always NOT_TESTED when entered: those before it
    // in its pattern are the ones that succeeded.
    case Kind::ActionPatternElement: o << 0; break;
    case Kind::Action: o << +checkAtEntry_[i]; break;
  }
  return o.str();
}

std::string logTime(uint64_t tick) {
  const uint64_t ms = tick * 125;  // 8 ticks a second
  const uint64_t sec = ms / 1000;
  char buf[64];
  std::snprintf(buf, sizeof buf, "2016-11-30 %02u:%02u:%02u %010llu", static_cast<unsigned>(sec / 3600 % 24),
                static_cast<unsigned>(sec / 60 % 60), static_cast<unsigned>(sec % 60),
                static_cast<unsigned long long>(ms % 10000000000ull));
  return buf;
}

std::string logFileName(uint32_t robot) {
  std::string letters;
  uint32_t n = robot;
  do {
    letters.insert(letters.begin(), static_cast<char>('a' + n % 26));
    n /= 26;
  } while (n);
  if (letters.size() < 2) letters.insert(letters.begin(), 'a');  // aa, ab, ... as the corpus names them
  return "RobLog-" + letters + ".txt";
}

std::string eventOf(const std::string& line) {
  size_t at = 0;
  for (int f = 0; f < 3 && at != std::string::npos; ++f) {
    at = line.find(' ', at);
    if (at != std::string::npos) ++at;
  }
  std::string e = at == std::string::npos ? std::string() : line.substr(at);
  while (!e.empty() && (e.back() == '\r' || e.back() == ' ')) e.pop_back();
  return e;
}

size_t LoggedRun::events() const {
  size_t n = 0;
  for (const auto& r : robots) n += r.size();
  return n;
}

bool readLoggedRuns(const std::vector<std::string>& files, std::vector<LoggedRun>& runs, std::string& error) {
  struct Part {
    size_t file;
    std::string first, last;  // "date time"
    std::vector<std::string> events;
  };
  std::vector<Part> parts;
  for (size_t f = 0; f < files.size(); ++f) {
    std::ifstream in(files[f]);
    if (!in) {
      error = files[f] + ": cannot be read";
      return false;
    }
    long long previous = -1;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      std::istringstream w(line);
      std::string date, time, elapsed;
      w >> date >> time >> elapsed;
      const long long ms = std::atoll(elapsed.c_str());
      if (ms < previous || parts.empty() || parts.back().file != f) parts.push_back({f, date + " " + time, "", {}});
      previous = ms;
      parts.back().last = date + " " + time;
      parts.back().events.push_back(eventOf(line));
    }
  }
  // Parts whose time spans overlap are one run (the times sort as text).
  std::vector<bool> used(parts.size(), false);
  for (size_t a = 0; a < parts.size(); ++a) {
    if (used[a]) continue;
    LoggedRun run;
    run.start = parts[a].first;
    std::string last = parts[a].last;
    std::vector<const Part*> members;
    for (size_t b = a; b < parts.size(); ++b)
      if (!used[b] && parts[b].first <= last && parts[b].last >= run.start) {
        used[b] = true;
        members.push_back(&parts[b]);
        if (parts[b].last > last) last = parts[b].last;
      }
    std::sort(members.begin(), members.end(), [](const Part* x, const Part* y) { return x->file < y->file; });
    for (const Part* p : members) {
      run.files.push_back(files[p->file]);
      run.robots.push_back(p->events);
    }
    runs.push_back(std::move(run));
  }
  std::sort(runs.begin(), runs.end(), [](const LoggedRun& x, const LoggedRun& y) { return x.start < y.start; });
  return true;
}

}  // namespace instinct::world
