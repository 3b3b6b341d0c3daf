// `instinct draw`: the plan hierarchy as Graphviz DOT, and its rendering.
#include "instinct/host/draw.h"

#include "graphviz_context.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace instinct::host {

namespace {

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// The element's name where known, else its kind and ID.
std::string title(const Names& names, const ElementDesc& e) {
  auto it = names.elements.find(e.id());
  if (it != names.elements.end()) return it->second;
  static const char* const shortKind[] = {"Action", "AP", "Competence", "CE", "APE", "Drive"};
  return std::string(shortKind[kindIndex(e.kind)]) + " " + std::to_string(e.id());
}

std::string hex(double r, double g, double b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(r * 255)),
                static_cast<int>(std::lround(g * 255)), static_cast<int>(std::lround(b * 255)));
  return buf;
}

std::string hsv(double h, double s, double v) {
  const double c = v * s, hh = h * 6, x = c * (1 - std::fabs(std::fmod(hh, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (hh < 1) r = c, g = x;
  else if (hh < 2) r = x, g = c;
  else if (hh < 3) g = c, b = x;
  else if (hh < 4) g = x, b = c;
  else if (hh < 5) r = x, b = c;
  else r = c, b = x;
  return hex(r + m, g + m, b + m);
}

const char* kindFill(Kind k) {
  switch (k) {
    case Kind::Drive: return "#fde9a9";
    case Kind::Competence: return "#d5ecc2";
    case Kind::CompetenceElement: return "#eef7e6";
    case Kind::ActionPattern: return "#cfe2f3";
    case Kind::ActionPatternElement: return "#eaf2fa";
    case Kind::Action: return "#f9d5d5";
  }
  return "#ffffff";
}

const char* kNeverFill = "#e6e6e6";

class Drawer {
 public:
  Drawer(const PlanDesc& plan, const Names& names, const DrawOptions& o) : plan_(plan), names_(names), o_(o) {
    if (o_.coverage)
      for (const auto& [id, c] : o_.coverage->counts) maxRuns_ = std::max(maxRuns_, c.executed);
  }

  std::string dot() {
    out_ << "digraph plan {\n"
         << "  graph [rankdir=TB, nodesep=0.25, ranksep=0.5, fontname=\"Helvetica\", fontsize=12, labelloc=t";
    std::string label = o_.title;
    if (o_.coverage)
      label += (label.empty() ? "" : "\n") + std::string("coverage of ") + o_.coverage->scenario + " (" +
               std::to_string(o_.coverage->cycles) + " cycles)";
    if (!label.empty()) out_ << ", label=\"" << escapeDot(label) << "\"";
    out_ << "];\n  node [fontname=\"Helvetica\", fontsize=10];\n  edge [color=\"#555555\", arrowsize=0.7];\n";
    drives();
    for (const ElementDesc* c : plan_.ofKind(Kind::Competence)) competence(*c);
    for (const ElementDesc* p : plan_.ofKind(Kind::ActionPattern)) pattern(*p);
    for (const ElementDesc* a : plan_.ofKind(Kind::Action)) action(*a);
    if (o_.coverage) legend();
    out_ << "}\n";
    return out_.str();
  }

 private:
  const PlanDesc& plan_;
  const Names& names_;
  const DrawOptions& o_;
  uint64_t maxRuns_ = 0;
  std::ostringstream out_;

  static std::string escapeDot(const std::string& s) {
    std::string o;
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      o += c == '\n' ? std::string("\\n") : std::string(1, c);
    }
    return o;
  }

  static std::string node(uint32_t id) { return "e" + std::to_string(id); }

  const ElementCounts* counts(uint32_t id) const {
    if (!o_.coverage) return nullptr;
    auto it = o_.coverage->counts.find(id);
    return it == o_.coverage->counts.end() || it->second.executed == 0 ? nullptr : &it->second;
  }
  bool neverRan(uint32_t id) const { return o_.coverage && !counts(id); }

  // Coverage colour: hue from red (all failed) to green (all succeeded),
  // amber when nothing finished (in progress only); paler the less it ran.
  std::string fill(const ElementDesc& e) const {
    if (!o_.coverage) return kindFill(e.kind);
    const ElementCounts* c = counts(e.id());
    if (!c) return kNeverFill;
    const uint64_t done = c->success + c->fail + c->error;
    const double hue = done ? 0.33 * static_cast<double>(c->success) / static_cast<double>(done) : 0.12;
    const double often = maxRuns_ > 1 ? std::log1p(static_cast<double>(c->executed)) / std::log1p(static_cast<double>(maxRuns_)) : 1.0;
    return hsv(hue, 0.15 + 0.55 * often, 1.0);
  }

  // The run counts line of an element, or "" without coverage.
  std::string countsLine(uint32_t id) const {
    if (!o_.coverage) return "";
    const ElementCounts* c = counts(id);
    if (!c) return "<BR/><I>never ran</I>";
    std::string s = "<BR/><FONT POINT-SIZE=\"8\">ran " + std::to_string(c->executed) + ", ok " + std::to_string(c->success);
    if (c->inProgress) s += ", busy " + std::to_string(c->inProgress);
    if (c->fail) s += ", fail " + std::to_string(c->fail);
    if (c->error) s += ", error " + std::to_string(c->error);
    return s + "</FONT>";
  }

  std::string small(const std::string& s) const { return "<BR/><FONT POINT-SIZE=\"9\">" + html(s) + "</FONT>"; }

  std::string styleOf(uint32_t id, const std::string& base) const {
    return neverRan(id) ? base + ",dashed" : base;
  }

  void drives() {
    std::vector<const ElementDesc*> ds = plan_.ofKind(Kind::Drive);
    std::stable_sort(ds.begin(), ds.end(), [](const ElementDesc* a, const ElementDesc* b) {
      return (*a)[drive_field::priority] > (*b)[drive_field::priority];
    });
    for (const ElementDesc* d : ds) {
      const ElementDesc& e = *d;
      std::string extra = "priority " + std::to_string(e[drive_field::priority]);
      if (e[drive_field::interval]) extra += ", every " + std::to_string(e[drive_field::interval]);
      std::string label = "<B>" + html(title(names_, e)) + "</B>" + small(extra) +
                          small(releaserText(names_, e[drive_field::senseID], e[drive_field::comparator],
                                             e[drive_field::senseValue], e[drive_field::hysteresis],
                                             e[drive_field::flexHysteresis]));
      if (e[drive_field::rampIncrement] || e[drive_field::urgencyMultiplier])
        label += small("ramp +" + std::to_string(e[drive_field::rampIncrement]) + " every " +
                       std::to_string(e[drive_field::rampInterval]) + ", urgency x" +
                       std::to_string(e[drive_field::urgencyMultiplier]));
      label += countsLine(e.id());
      out_ << "  " << node(e.id()) << " [shape=box, style=\"" << styleOf(e.id(), "rounded,filled,bold")
           << "\", fillcolor=\"" << fill(e) << "\", label=<" << label << ">];\n";
      childEdge(node(e.id()), e[drive_field::child]);
    }
    // Drives side by side, highest priority on the left.
    if (ds.size() > 1) {
      out_ << "  { rank=same;";
      for (const ElementDesc* d : ds) out_ << ' ' << node(d->id()) << ';';
      out_ << " }\n";
      for (size_t i = 1; i < ds.size(); ++i)
        out_ << "  " << node(ds[i - 1]->id()) << " -> " << node(ds[i]->id()) << " [style=invis];\n";
    }
  }

  void childEdge(const std::string& from, int32_t child) {
    if (child > 0 && plan_.find(static_cast<uint32_t>(child)))
      out_ << "  " << from << " -> " << node(static_cast<uint32_t>(child)) << ";\n";
  }

  std::string cellStyle(const ElementDesc& e) const {
    std::string s = " BGCOLOR=\"" + fill(e) + "\"";
    if (neverRan(e.id())) s += " STYLE=\"dashed\"";
    return s;
  }

  void competence(const ElementDesc& c) {
    std::vector<const ElementDesc*> ces;
    for (const ElementDesc* e : plan_.ofKind(Kind::CompetenceElement))
      if (static_cast<uint32_t>((*e)[ce_field::parent]) == c.id()) ces.push_back(e);
    std::stable_sort(ces.begin(), ces.end(), [](const ElementDesc* a, const ElementDesc* b) {
      return (*a)[ce_field::priority] > (*b)[ce_field::priority];
    });
    const bool orMode = c[competence_field::useOR] != 0;
    // Priority groups, highest (the goal) first.
    std::vector<std::vector<const ElementDesc*>> groups;
    for (const ElementDesc* e : ces) {
      if (groups.empty() || (*groups.back()[0])[ce_field::priority] != (*e)[ce_field::priority]) groups.emplace_back();
      groups.back().push_back(e);
    }
    size_t widest = 1;
    for (const auto& g : groups) widest = std::max(widest, 2 * g.size() - 1);
    std::ostringstream t;
    t << "<TABLE BORDER=\"1\" CELLBORDER=\"1\" CELLSPACING=\"0\" CELLPADDING=\"3\">";
    t << "<TR><TD COLSPAN=\"" << widest + 1 << "\"" << cellStyle(c) << "><B>" << html(title(names_, c))
      << "</B>" << small(std::string("competence, ") + (orMode ? "OR" : "AND") + " within a group")
      << countsLine(c.id()) << "</TD></TR>";
    for (const auto& g : groups) {
      t << "<TR><TD BGCOLOR=\"#ffffff\"><FONT POINT-SIZE=\"9\">p" << (*g[0])[ce_field::priority] << "</FONT></TD>";
      for (size_t i = 0; i < g.size(); ++i) {
        const ElementDesc& e = *g[i];
        if (i) t << "<TD BORDER=\"0\"><FONT POINT-SIZE=\"8\">" << (orMode ? "or" : "and") << "</FONT></TD>";
        std::string text = releaserText(names_, e[ce_field::senseID], e[ce_field::comparator], e[ce_field::senseValue],
                                        e[ce_field::hysteresis], e[ce_field::flexHysteresis]);
        if (e[ce_field::retryLimit]) text += ", retry " + std::to_string(e[ce_field::retryLimit]);
        t << "<TD PORT=\"" << node(e.id()) << "\"" << cellStyle(e) << ">" << html(title(names_, e)) << small(text)
          << countsLine(e.id()) << "</TD>";
      }
      const size_t used = 2 * g.size() - 1;
      if (used < widest) t << "<TD BORDER=\"0\" COLSPAN=\"" << widest - used << "\"></TD>";
      t << "</TR>";
    }
    t << "</TABLE>";
    out_ << "  " << node(c.id()) << " [shape=plain, label=<" << t.str() << ">];\n";
    for (const ElementDesc* e : ces) childEdge(node(c.id()) + ":" + node(e->id()), (*e)[ce_field::child]);
  }

  void pattern(const ElementDesc& p) {
    std::vector<const ElementDesc*> apes;
    for (const ElementDesc* e : plan_.ofKind(Kind::ActionPatternElement))
      if (static_cast<uint32_t>((*e)[ape_field::parent]) == p.id()) apes.push_back(e);
    std::stable_sort(apes.begin(), apes.end(), [](const ElementDesc* a, const ElementDesc* b) {
      return (*a)[ape_field::order] < (*b)[ape_field::order];
    });
    std::ostringstream t;
    t << "<TABLE BORDER=\"1\" CELLBORDER=\"1\" CELLSPACING=\"0\" CELLPADDING=\"3\">";
    t << "<TR><TD COLSPAN=\"2\"" << cellStyle(p) << "><B>" << html(title(names_, p)) << "</B>"
      << small("action pattern") << countsLine(p.id()) << "</TD></TR>";
    for (const ElementDesc* e : apes)
      t << "<TR><TD BGCOLOR=\"#ffffff\"><FONT POINT-SIZE=\"9\">" << (*e)[ape_field::order] << "</FONT></TD><TD PORT=\""
        << node(e->id()) << "\"" << cellStyle(*e) << ">" << html(title(names_, *e)) << countsLine(e->id())
        << "</TD></TR>";
    t << "</TABLE>";
    out_ << "  " << node(p.id()) << " [shape=plain, label=<" << t.str() << ">];\n";
    for (const ElementDesc* e : apes) childEdge(node(p.id()) + ":" + node(e->id()), (*e)[ape_field::child]);
  }

  void action(const ElementDesc& a) {
    const std::string what = names_.actions.count(static_cast<uint32_t>(a[action_field::actionID]))
                                 ? names_.actions.at(static_cast<uint32_t>(a[action_field::actionID]))
                                 : "action " + std::to_string(a[action_field::actionID]);
    out_ << "  " << node(a.id()) << " [shape=box, style=\"" << styleOf(a.id(), "filled") << "\", fillcolor=\""
         << fill(a) << "\", label=<" << html(title(names_, a)) << small(what + " " + std::to_string(a[action_field::actionValue]))
         << countsLine(a.id()) << ">];\n";
  }

  void legend() {
    out_ << "  legend [shape=plain, label=<<TABLE BORDER=\"0\" CELLSPACING=\"2\" CELLPADDING=\"3\">"
         << "<TR><TD COLSPAN=\"4\"><B>coverage</B>: colour = share of finished runs that succeeded; paler = ran "
            "less often</TD></TR><TR>"
         << "<TD BGCOLOR=\"" << hsv(0.33, 0.7, 1) << "\">all succeeded</TD>"
         << "<TD BGCOLOR=\"" << hsv(0.0, 0.7, 1) << "\">all failed</TD>"
         << "<TD BGCOLOR=\"" << hsv(0.12, 0.7, 1) << "\">only in progress</TD>"
         << "<TD BGCOLOR=\"" << kNeverFill << "\" STYLE=\"dashed\" BORDER=\"1\"><I>never ran</I></TD></TR></TABLE>>];\n";
  }
};

}  // namespace

GVC_t* graphvizContext() {
  static GVC_t* const gvc = gvContext();
  return gvc;
}

std::string releaserText(const Names& names, int32_t senseID, int32_t comparator, int32_t value, int32_t hysteresis,
                         int32_t flex) {
  if (comparator == CMP_TR) return "always";
  if (comparator == CMP_FL) return "never";
  const std::string sense = names.senses.count(static_cast<uint32_t>(senseID))
                                ? names.senses.at(static_cast<uint32_t>(senseID))
                                : "sense " + std::to_string(senseID);
  static const char* const ops[] = {"=", "!=", ">", "<"};
  std::string s = comparator >= 0 && comparator < 4
                      ? sense + " " + ops[comparator] + " " + std::to_string(value)
                      : sense + " (bad comparator " + std::to_string(comparator) + ")";
  if (hysteresis) s += ", h " + std::to_string(hysteresis);
  if (flex) s += ", flex " + std::to_string(flex);
  return s;
}

void Coverage::addTraceLine(const std::string& line) {
  std::istringstream in(line);
  std::string word, what;
  uint32_t id = 0;
  if (!(in >> word) ) return;
  if (word == "cycle") {
    ++cycles;
    return;
  }
  if (word != "event" || !(in >> what) || what == "sense" || !(in >> id)) return;
  ElementCounts& c = counts[id];
  if (what == "executed") ++c.executed;
  if (what == "success") ++c.success;
  if (what == "in-progress") ++c.inProgress;
  if (what == "fail") ++c.fail;
  if (what == "error") ++c.error;
}

std::string planDot(const PlanDesc& plan, const Names& names, const DrawOptions& options) {
  Drawer d(plan, names, options);
  return d.dot();
}

bool renderDot(const std::string& dot, const std::string& format, std::string& out, std::string& error) {
  Agraph_t* g = agmemread(dot.c_str());
  if (!g) {
    error = "Graphviz could not read the DOT text";
    return false;
  }
  GVC_t* gvc = graphvizContext();
  bool ok = false;
  if (gvLayout(gvc, g, "dot") != 0) {
    error = "Graphviz could not lay the plan out";
  } else {
    char* data = nullptr;
    unsigned int length = 0;
    if (gvRenderData(gvc, g, format.c_str(), &data, &length) == 0 && data) {
      out.assign(data, length);
      ok = true;
    } else {
      error = "Graphviz cannot render " + format;
    }
    if (data) gvFreeRenderData(data);
    gvFreeLayout(gvc, g);
  }
  agclose(g);
  return ok;
}

}  // namespace instinct::host

#if defined(__SANITIZE_ADDRESS__)
// Under ASan: Graphviz, fontconfig, Pango and GLib keep caches they never
// free; LeakSanitizer is told not to report what they allocate.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libgvc.so\nleak:libcgraph.so\nleak:libcdt.so\nleak:libgvplugin_\nleak:libfontconfig.so\n"
         "leak:libpango\nleak:libglib-2.0.so\nleak:libgobject-2.0.so\nleak:libcairo.so\nleak:libharfbuzz.so\n";
}
#endif
