#include "instinct/world/snapshot.h"

#include <fstream>
#include <string>
#include <map>
#include <sstream>

namespace instinct::world {

namespace {

constexpr int kCell = 10;  // pixels a cell
constexpr int kTop = 40, kLegend = 60;

const char* colour(Activity a) {
  switch (a) {
    case Activity::Mating: return "#e15759";     // Mate: stopped, mating or sleeping after it
    case Activity::Avoiding: return "#f28e2b";   // EmergencyAvoid: reversing and turning
    case Activity::Exploring: return "#4e79a7";  // Explore: wandering at speed 1
    case Activity::Idle: return "#9c9c9c";       // stopped, no drive running
  }
  return "#000";
}
const char* label(Activity a) {
  switch (a) {
    case Activity::Mating: return "Mate (stopped: mating, sleeping)";
    case Activity::Avoiding: return "EmergencyAvoid (reversing, turning)";
    case Activity::Exploring: return "Explore (wandering)";
    case Activity::Idle: return "stopped, no drive";
  }
  return "?";
}

}  // namespace

Activity activityOf(const World& w, const Robot& r) {
  const Id running = r.planner->runtime().running;
  // No drive left running by the last cycle: Explore ends its drive every
  // few ticks (a finished turn, CE4's releaser failing) and the robot drives
  // on; a robot stopped then has just finished its mating's sleep.
  if (!running) return r.s != 0 ? Activity::Exploring : Activity::Idle;
  const Id id = r.planner->view().idOf(Kind::Drive, static_cast<Id>(running - 1));
  auto it = w.plans().robot.names.elements.find(id);
  const std::string name = it == w.plans().robot.names.elements.end() ? "" : it->second;
  if (name == "Mate") return Activity::Mating;
  if (name == "EmergencyAvoid") return Activity::Avoiding;
  return Activity::Exploring;
}

std::string snapshotSvg(const World& w, uint64_t seed) {
  const int width = kWidth * kCell, height = kTop + kHeight * kCell + kLegend;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  uint32_t marked = 0;
  std::map<Activity, uint32_t> counts;
  for (uint32_t i = 0; i < w.size(); ++i) {
    ++counts[activityOf(w, w.robot(i))];
    marked += w.robot(i).ch == '!';
  }
  const Figures f = w.figures();
  o << "<text x=\"8\" y=\"16\" font-size=\"14\" font-weight=\"bold\">Instinct Robot World: " << w.size()
    << " robots after " << w.ticks() << " ticks (seed " << seed << ", monitor plan "
    << (w.plans().monitor.present() ? "on" : "off") << ")</text>\n"
    << "<text x=\"8\" y=\"32\">moving " << static_cast<int>(f.movingPer1000) << "/1000, ticks per mating "
    << static_cast<int>(f.ticksPerMating) << ", monitor intervened " << static_cast<int>(f.monitorIntervened)
    << "/1000; " << marked << " robots now '!' (Mate priority halved by the monitor)</text>\n";
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if (isWall(x, y))
        o << "<rect x=\"" << x * kCell << "\" y=\"" << kTop + y * kCell << "\" width=\"" << kCell << "\" height=\""
          << kCell << "\" fill=\"#444\"/>\n";
  // One mark per occupied cell, in the colour of the first robot there
  // (creation order), bigger with more robots; a red ring where any of them
  // is under the monitor's intervention.
  std::map<std::pair<int, int>, std::vector<const Robot*>> at;
  for (uint32_t i = 0; i < w.size(); ++i) at[{w.robot(i).x, w.robot(i).y}].push_back(&w.robot(i));
  for (const auto& [cell, here] : at) {
    const double cx = cell.first * kCell + kCell / 2.0, cy = kTop + cell.second * kCell + kCell / 2.0;
    bool ring = false;
    std::map<Activity, int> mix;
    for (const Robot* r : here) {
      ring = ring || r->ch == '!';
      ++mix[activityOf(w, *r)];
    }
    Activity main = activityOf(w, *here.front());
    for (const auto& [a, n] : mix)
      if (n > mix[main]) main = a;
    const double radius = here.size() == 1 ? 3.2 : here.size() < 4 ? 4.2 : 5;
    o << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << radius << "\" fill=\"" << colour(main) << "\"";
    if (ring) o << " stroke=\"#d00\" stroke-width=\"2\"";
    o << "><title>" << here.size() << " robot" << (here.size() == 1 ? "" : "s") << " at (" << cell.first << ", "
      << cell.second << ")</title></circle>\n";
    if (here.size() > 1)
      o << "<text x=\"" << cx << "\" y=\"" << cy + 3 << "\" text-anchor=\"middle\" font-size=\"8\" fill=\"white\">"
        << here.size() << "</text>\n";
  }
  double lx = 8;
  const double ly = kTop + kHeight * kCell + 20;
  for (Activity a : {Activity::Exploring, Activity::Avoiding, Activity::Mating, Activity::Idle}) {
    o << "<circle cx=\"" << lx + 5 << "\" cy=\"" << ly - 4 << "\" r=\"5\" fill=\"" << colour(a) << "\"/>\n"
      << "<text x=\"" << lx + 14 << "\" y=\"" << ly << "\">" << label(a) << " (" << counts[a] << ")</text>\n";
    lx += 40 + 6.2 * (std::string(label(a)).size() + 5);
  }
  o << "<circle cx=\"13\" cy=\"" << ly + 20 << "\" r=\"5\" fill=\"white\" stroke=\"#d00\" stroke-width=\"2\"/>\n"
    << "<text x=\"22\" y=\"" << ly + 24 << "\">monitor intervened: '!', its Mate drive's priority halved (" << marked
    << ")</text>\n"
    << "<text x=\"" << width - 8 << "\" y=\"" << ly + 24
    << "\" text-anchor=\"end\">a number: robots sharing the cell (colour: most of them)</text>\n"
    << "</svg>\n";
  return o.str();
}

bool writeSnapshot(const World& w, const std::string& path, uint64_t seed) {
  std::ofstream out(path);
  out << snapshotSvg(w, seed);
  return static_cast<bool>(out);
}

}  // namespace instinct::world
