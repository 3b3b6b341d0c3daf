#include "instinct/world/experiment.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "instinct/world/snapshot.h"
#include "format.h"  // reports/tool: numbers and charts as the main report draws them
#include "svg.h"

namespace instinct::world {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

double orNone(const std::string& s) { return s.empty() ? -1 : std::atof(s.c_str()); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// (ours - recorded) / recorded, NaN when the value was not recorded.
double relative(double ours, double recorded) { return recorded > 0 ? (ours - recorded) / recorded : kNaN; }

std::string pct(double r) {
  if (std::isnan(r)) return "";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  o << (r >= 0 ? "+" : "") << 100 * r << " %";
  return o.str();
}

double minOf(const std::vector<Figures>& f, double Figures::*field) {
  double m = std::numeric_limits<double>::infinity();
  for (const Figures& x : f) m = std::min(m, x.*field);
  return m;
}
double maxOf(const std::vector<Figures>& f, double Figures::*field) {
  double m = -std::numeric_limits<double>::infinity();
  for (const Figures& x : f) m = std::max(m, x.*field);
  return m;
}

// "mean (min–max)", whole numbers as the GUI showed them.
std::string spread(const std::vector<Figures>& f, double Figures::*field) {
  if (f.empty() || maxOf(f, field) == 0) return "—";  // no mating: the GUI showed 0
  std::string s = report::fmtNum(mean(f, field));
  if (f.size() > 1) s += " (" + report::fmtNum(minOf(f, field)) + "–" + report::fmtNum(maxOf(f, field)) + ")";
  return s;
}

std::string recordedText(double v) { return v < 0 ? "N/A" : report::fmtNum(v); }

class ProgressBar {
 public:
  ProgressBar(size_t total, bool on) : total_(total), on_(on), start_(std::chrono::steady_clock::now()) {
    tty_ = isatty(2);
  }
  void step(size_t done) {
    if (!on_) return;
    std::lock_guard<std::mutex> lock(m_);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int width = 30, filled = static_cast<int>(width * done / std::max<size_t>(total_, 1));
    // A terminal gets one bar redrawn; a log one line per tenth.
    const size_t tenth = std::max<size_t>(1, total_ / 10);
    if (!tty_ && done % tenth != 0 && done != total_) return;
    std::cerr << (tty_ ? "\r" : "") << "experiment [" << std::string(static_cast<size_t>(filled), '#')
              << std::string(static_cast<size_t>(width - filled), '.') << "] " << done << "/" << total_ << " worlds, "
              << static_cast<long>(s) << " s" << (tty_ && done < total_ ? "" : "\n") << std::flush;
  }

 private:
  size_t total_;
  bool on_, tty_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex m_;
};

void writeCharts(const std::vector<ExperimentRow>& rows, const std::string& out) {
  auto chart = [&](const std::string& title, const std::string& y, double Figures::*field,
                   double RecordedRow::*rec, bool logY, const std::string& file) {
    report::LogLogChart c;
    c.title = title;
    c.xLabel = "robots (log scale)";
    c.yLabel = y;
    c.logY = logY;
    for (bool monitor : {false, true}) {
      report::LineSeries ours, recorded;
      ours.name = std::string("ours, ") + (monitor ? "monitor plan" : "no monitor");
      recorded.name = std::string("recorded, ") + (monitor ? "monitor plan" : "no monitor");
      recorded.line = false;
      for (const ExperimentRow& r : rows) {
        if (r.recorded.monitor != monitor) continue;
        const double m = mean(r.ours, field);
        if (m > 0) ours.points.push_back({static_cast<double>(r.recorded.robots), m});
        if (r.recorded.*rec > 0) recorded.points.push_back({static_cast<double>(r.recorded.robots), r.recorded.*rec});
      }
      c.series.push_back(ours);
      c.series.push_back(recorded);
    }
    std::ofstream(std::filesystem::path(out) / file) << report::logLogChartSvg(c);
  };
  chart("Moving robots per 1,000 robot-ticks", "Avg Moving/1000", &Figures::movingPer1000, &RecordedRow::moving, false,
        "robotworld-moving.svg");
  chart("Ticks per mating", "Avg Ticks/Mating (log scale)", &Figures::ticksPerMating, &RecordedRow::ticksPerMating,
        true, "robotworld-ticks-per-mating.svg");
}

std::string reportText(const std::vector<ExperimentRow>& rows, const ExperimentOptions& o, double seconds) {
  std::ostringstream m;
  m << "# The Instinct Robot World: recorded against ours\n\n"
    << "Written by `" << o.command << "` (" << o.seeds.size() << " seed" << (o.seeds.size() == 1 ? "" : "s")
    << " per row, T = the WORLD §16.2 horizons ×" << o.scale << ", " << o.jobs << " job" << (o.jobs == 1 ? "" : "s")
    << ", " << report::fmtNum(seconds) << " s). "
    << "The world is `../shared/WORLD.md` on the planner core (`cli/world/`); the recorded figures are "
       "`robotworld/recorded.csv`, each a single GUI reading after an unrecorded number of ticks. Ours are the "
       "figures the GUI would show after T ticks from tick 1 (§11.2, per mille): the mean over the seeds and, in "
       "brackets, their range. Δ is our mean against the recorded value. Tolerance (for N ≥ 3): moving within "
       "5 %, ticks per mating within 10 %, interventions within 15 %.\n\n"
    << "![moving per 1000](robotworld-moving.svg)\n![ticks per mating](robotworld-ticks-per-mating.svg)\n\n";
  std::vector<std::string> outside;
  for (bool monitor : {false, true}) {
    m << "## " << (monitor ? "With Monitor Plan" : "No Monitor Plan") << "\n\n"
      << "| N | T | moving: recorded | ours | Δ | ticks/mating: recorded | ours | Δ |"
      << (monitor ? " intervened: recorded | ours | Δ |" : "") << " within |\n"
      << "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |" << (monitor ? " ---: | ---: | ---: |" : "")
      << " --- |\n";
    for (const ExperimentRow& r : rows) {
      if (r.recorded.monitor != monitor) continue;
      const RowCheck c = checkRow(r);
      const bool compared = r.recorded.robots >= 3;
      m << "| " << r.recorded.robots << " | " << report::fmtNum(static_cast<double>(r.ticks)) << " | "
        << recordedText(r.recorded.moving) << " | " << spread(r.ours, &Figures::movingPer1000) << " | "
        << pct(c.moving) << " | " << recordedText(r.recorded.ticksPerMating) << " | "
        << spread(r.ours, &Figures::ticksPerMating) << " | " << pct(c.ticksPerMating) << " |";
      if (monitor)
        m << " " << recordedText(r.recorded.intervened) << " | " << spread(r.ours, &Figures::monitorIntervened) << " | "
          << pct(c.intervened) << " |";
      m << " " << (!compared ? "(N < 3)" : c.inside ? "yes" : "**no**") << " |\n";
      if (compared && !c.inside) {
        std::ostringstream w;
        w << "N = " << r.recorded.robots << (monitor ? ", monitor" : ", no monitor") << ":";
        if (std::abs(c.moving) > 0.05) w << " moving " << pct(c.moving);
        if (std::abs(c.ticksPerMating) > 0.10) w << " ticks/mating " << pct(c.ticksPerMating);
        if (std::abs(c.intervened) > 0.15) w << " intervened " << pct(c.intervened);
        // Whether the recorded reading is one our single runs also give.
        auto inRange = [&](double rec, double Figures::*field, const char* what) {
          if (rec < 0) return;
          const bool inside = rec >= minOf(r.ours, field) && rec <= maxOf(r.ours, field);
          w << "; the recorded " << what << " " << report::fmtNum(rec) << (inside ? " lies inside" : " lies outside")
            << " the range of our " << r.ours.size() << " runs (" << report::fmtNum(minOf(r.ours, field)) << "–"
            << report::fmtNum(maxOf(r.ours, field)) << ")";
        };
        if (std::abs(c.moving) > 0.05) inRange(r.recorded.moving, &Figures::movingPer1000, "moving");
        if (std::abs(c.ticksPerMating) > 0.10) inRange(r.recorded.ticksPerMating, &Figures::ticksPerMating, "ticks/mating");
        if (std::abs(c.intervened) > 0.15) inRange(r.recorded.intervened, &Figures::monitorIntervened, "intervened");
        outside.push_back(w.str());
      }
    }
    m << "\n";
  }
  bool sweepHeader = false;
  for (const ExperimentRow& r : rows) {
    if (r.sweepLow.empty()) continue;
    if (!sweepHeader) {
      m << "## The reading tick (WORLD §14.2)\n\n"
        << "With the monitor and many robots the figures move in waves; the lowest and highest value each "
           "figure took at any tick from "
        << report::fmtNum(static_cast<double>(kSweepFrom)) << " to T, over all seeds, against the recorded one:\n\n"
        << "| N | moving: recorded | readings | ticks/mating: recorded | readings | intervened: recorded | readings |\n"
        << "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
      sweepHeader = true;
    }
    auto range = [&](double rec, double Figures::*f) {
      const double lo = minOf(r.sweepLow, f), hi = maxOf(r.sweepHigh, f);
      return report::fmtNum(lo) + "–" + report::fmtNum(hi) + (rec >= lo && rec <= hi ? " (contains it)" : " (does not)");
    };
    m << "| " << r.recorded.robots << " | " << recordedText(r.recorded.moving) << " | "
      << range(r.recorded.moving, &Figures::movingPer1000) << " | " << recordedText(r.recorded.ticksPerMating) << " | "
      << range(r.recorded.ticksPerMating, &Figures::ticksPerMating) << " | " << recordedText(r.recorded.intervened)
      << " | " << range(r.recorded.intervened, &Figures::monitorIntervened) << " |\n";
  }
  if (sweepHeader) m << "\n";
  m << "## The world after " << report::fmtNum(static_cast<double>(kSnapshotTicks)) << " ticks\n\n"
    << "![snapshot](robotworld-snapshot.svg)\n\n"
    << kSnapshotRobots << " robots with the monitor plan, seed " << (o.seeds.empty() ? 1 : o.seeds.front())
    << " (`instinct world --robots " << kSnapshotRobots << " --ticks " << kSnapshotTicks << " --seed "
    << (o.seeds.empty() ? 1 : o.seeds.front()) << " --snapshot FILE.svg`): walls grey, each robot coloured by "
       "the drive its planner is running, a red ring where the monitor has halved its Mate priority ('!').\n\n";
  m << "## Outside the tolerance\n\n";
  if (outside.empty()) m << "None of the rows with N ≥ 3.\n\n";
  for (const std::string& s : outside) m << "- " << s << "\n";
  if (!outside.empty()) m << "\n";
  {
    // The moving fraction's small bias, row by row (N >= 3).
    int above = 0, compared = 0;
    double sum = 0;
    for (const ExperimentRow& r : rows) {
      const double d = checkRow(r).moving;
      if (r.recorded.robots < 3 || std::isnan(d)) continue;
      ++compared;
      above += d > 0;
      sum += d;
    }
    if (compared)
      m << "Our moving fraction is above the recorded one in " << above << " of " << compared
        << " rows with N ≥ 3 (by " << pct(sum / compared)
        << " on average): the small bias WORLD §16.2 reports, unexplained, for a faithful prototype of the world "
           "(0–3 % higher at every N).\n\n";
  }
  m << "Why rows differ (WORLD §14, §16.2): every recorded figure is one reading of one time-seeded run after an "
       "unrecorded number of ticks. With few robots the figures vary widely between runs (§14.1: with 2 robots a "
       "single reading of ticks per mating lies anywhere from about 2,000 to 20,000), so the N = 1 and N = 2 rows "
       "are single draws from a wide spread. With the monitor and many robots the population mates, is stopped "
       "and explores in waves 1,500–2,000 ticks apart (§14.2), so the cumulative figures depend by several per "
       "cent on the tick at which they are read; the table of reading ticks above shows whether the recorded "
       "readings for N ≥ 500 lie inside the range that readings from tick 5,000 on give. The single robot with the monitor plan (recorded moving 820) "
       "cannot be reproduced: the monitor never acts with one robot (no mating is ever recorded), so that row "
       "equals the one without the monitor (recorded 940).\n\n"
       "The main job (`.ci/main`) runs `instinct world experiment --seeds 1,2,3` (about 12 s on 2 cores); the "
       "full setting is `instinct world experiment --seeds 1,2,3,4,5,6,7,8,9,10` (README, \"Robot World\").\n";
  return m.str();
}

}  // namespace

bool readRecorded(const std::string& path, std::vector<RecordedRow>& rows, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read";
    return false;
  }
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() < 5 || f[0].empty()) continue;
    RecordedRow r;
    r.robots = static_cast<uint32_t>(std::atoi(f[0].c_str()));
    r.monitor = f[1] == "yes";
    r.moving = orNone(f[2]);
    r.ticksPerMating = orNone(f[3]);
    r.intervened = orNone(f[4]);
    rows.push_back(r);
  }
  if (rows.empty()) error = path + ": no rows";
  return !rows.empty();
}

uint64_t experimentTicks(uint32_t robots, double scale) {
  // Few robots mate rarely: their figures need long runs to settle.
  const uint64_t t = robots <= 1 ? 100000 : robots == 2 ? 200000 : robots <= 3 ? 150000 : robots <= 10 ? 100000
                     : robots <= 20 ? 50000 : robots <= 50 ? 40000 : robots <= 200 ? 20000 : 10000;
  return std::max<uint64_t>(1, static_cast<uint64_t>(static_cast<double>(t) * scale));
}

double mean(const std::vector<Figures>& f, double Figures::*field) {
  if (f.empty()) return kNaN;
  double s = 0;
  for (const Figures& x : f) s += x.*field;
  return s / static_cast<double>(f.size());
}

RowCheck checkRow(const ExperimentRow& row) {
  RowCheck c;
  c.moving = relative(mean(row.ours, &Figures::movingPer1000), row.recorded.moving);
  c.ticksPerMating = relative(mean(row.ours, &Figures::ticksPerMating), row.recorded.ticksPerMating);
  c.intervened = row.recorded.monitor ? relative(mean(row.ours, &Figures::monitorIntervened), row.recorded.intervened)
                                      : kNaN;
  auto within = [](double r, double tol) { return std::isnan(r) || std::abs(r) <= tol; };
  c.inside = within(c.moving, 0.05) && within(c.ticksPerMating, 0.10) && within(c.intervened, 0.15);
  return c;
}

int runExperiment(const Plans& robotOnly, const Plans& withMonitor, const ExperimentOptions& o) {
  std::vector<RecordedRow> recorded;
  std::string error;
  if (!readRecorded(o.recorded, recorded, error)) {
    std::cerr << "instinct world experiment: " << error << "\n";
    return 2;
  }
  std::vector<ExperimentRow> rows;
  for (const RecordedRow& r : recorded)
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), r.robots) != o.only.end()) {
      ExperimentRow row;
      row.recorded = r;
      row.ticks = experimentTicks(r.robots, o.scale);
      row.ours.resize(o.seeds.size());
      if (r.monitor && r.robots >= 500 && row.ticks > kSweepFrom) {
        row.sweepLow.resize(o.seeds.size());
        row.sweepHigh.resize(o.seeds.size());
      }
      rows.push_back(row);
    }
  // Every (row, seed) is a world of its own; the biggest first, so that the
  // last to finish are short. Results go to fixed slots: any job count
  // gives the same report.
  struct Job {
    size_t row, seed;
    double cost;
  };
  std::vector<Job> jobs;
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t s = 0; s < o.seeds.size(); ++s)
      jobs.push_back({i, s, static_cast<double>(rows[i].ticks) * rows[i].recorded.robots * (rows[i].recorded.monitor ? 2 : 1)});
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.cost > b.cost; });
  ProgressBar bar(jobs.size(), o.progress);
  std::atomic<size_t> next{0}, done{0};
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (size_t j; (j = next++) < jobs.size();) {
      ExperimentRow& row = rows[jobs[j].row];
      const size_t seed = jobs[j].seed;
      World w(row.recorded.monitor ? withMonitor : robotOnly, row.recorded.robots, o.seeds[seed]);
      if (row.sweepLow.empty()) {
        w.run(row.ticks);
      } else {
        // Every reading the GUI could have shown from kSweepFrom on.
        w.run(std::min(row.ticks, kSweepFrom - 1));
        Figures& lo = row.sweepLow[seed];
        Figures& hi = row.sweepHigh[seed];
        for (bool first = true; w.ticks() < row.ticks; first = false) {
          w.tick();
          const Figures f = w.figures();
          for (double Figures::*m : {&Figures::movingPer1000, &Figures::ticksPerMating, &Figures::monitorIntervened}) {
            lo.*m = first ? f.*m : std::min(lo.*m, f.*m);
            hi.*m = first ? f.*m : std::max(hi.*m, f.*m);
          }
        }
      }
      row.ours[seed] = w.figures();
      bar.step(++done);
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < std::max(1u, o.jobs); ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  writeCharts(rows, o.out);
  {
    // The picture the report shows: 200 robots after 5,000 ticks.
    World w(withMonitor, kSnapshotRobots, o.seeds.empty() ? 1 : o.seeds.front());
    w.run(kSnapshotTicks);
    writeSnapshot(w, (std::filesystem::path(o.out) / "robotworld-snapshot.svg").string(), o.seeds.empty() ? 1 : o.seeds.front());
  }
  const std::string md = reportText(rows, o, seconds);
  const std::string file = (std::filesystem::path(o.out) / "robotworld.md").string();
  std::ofstream(file) << md;
  std::cerr << "wrote " << file << " and its charts (" << report::fmtNum(seconds) << " s)\n";
  return 0;
}

}  // namespace instinct::world
