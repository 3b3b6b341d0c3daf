#include "svg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "format.h"

namespace instinct::report {

namespace {

const char* const kPalette[] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#b07aa1", "#9c755f"};
const char* color(size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

constexpr double kWidth = 760, kHeight = 460;

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

class Svg {
 public:
  Svg() {
    o_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
       << "\" viewBox=\"0 0 " << kWidth << " " << kHeight << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
       << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  }
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1,
            const std::string& dash = "") {
    o_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\"" << num(y2)
       << "\" stroke=\"" << stroke << "\" stroke-width=\"" << num(width) << "\""
       << (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") << "/>\n";
  }
  void rect(double x, double y, double w, double h, const std::string& fill, const std::string& title = "",
            const std::string& stroke = "") {
    o_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h)
       << "\" fill=\"" << fill << "\"" << (stroke.empty() ? "" : " stroke=\"" + stroke + "\"");
    if (title.empty())
      o_ << "/>\n";
    else
      o_ << "><title>" << xmlEscape(title) << "</title></rect>\n";
  }
  void circle(double x, double y, double r, const std::string& fill, const std::string& title) {
    o_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(r) << "\" fill=\"" << fill
       << "\"><title>" << xmlEscape(title) << "</title></circle>\n";
  }
  void polyline(const std::vector<Point>& p, const std::string& stroke) {
    o_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"2\" points=\"";
    for (const Point& q : p) o_ << num(q.x) << "," << num(q.y) << " ";
    o_ << "\"/>\n";
  }
  // anchor: start, middle or end; rotate in degrees about (x, y).
  void text(double x, double y, const std::string& t, const std::string& anchor = "start", double rotate = 0,
            const std::string& extra = "") {
    o_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" text-anchor=\"" << anchor << "\"";
    if (rotate != 0) o_ << " transform=\"rotate(" << num(rotate) << " " << num(x) << " " << num(y) << ")\"";
    if (!extra.empty()) o_ << " " << extra;
    o_ << ">" << xmlEscape(t) << "</text>\n";
  }
  std::string finish() {
    o_ << "</svg>\n";
    return o_.str();
  }

 private:
  std::ostringstream o_;
};

struct Area {
  double left, top, right, bottom;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

void titleAndYLabel(Svg& s, const Area& a, const std::string& title, const std::string& yLabel) {
  s.text(kWidth / 2, 24, title, "middle", 0, "font-size=\"15\" font-weight=\"bold\"");
  s.text(18, (a.top + a.bottom) / 2, yLabel, "middle", -90);
}

struct LegendItem {
  std::string name, color;
  bool dashed = false;  // a reference line, not a series
};

// The legend in rows under the title, outside the plot so that it never
// hides a bar or a point. Returns the y below it.
double legend(Svg& s, const std::vector<LegendItem>& items, double left, double right, double top) {
  double x = left, y = top;
  for (const LegendItem& it : items) {
    const double w = 30 + 6.6 * static_cast<double>(it.name.size()) + 18;
    if (x + w > right && x > left) {
      x = left;
      y += 18;
    }
    if (it.dashed)
      s.line(x, y + 5, x + 22, y + 5, it.color, 2, "6,4");
    else
      s.rect(x + 4, y, 14, 10, it.color);
    s.text(x + 28, y + 9, it.name);
    x += w;
  }
  return y + 24;
}

const char* const kLineColors[] = {"#c00", "#7b3294", "#333"};

}  // namespace

std::vector<double> niceTicks(double max, int about) {
  if (!(max > 0)) max = 1;
  const double raw = max / about;
  const double p = std::pow(10, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> t;
  for (double v = 0;; v += step) {
    t.push_back(v);
    if (v >= max - 1e-9 * max) break;
  }
  return t;
}

double fitExponent(const std::vector<Point>& points, double xFrom) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Point& p : points) {
    if (!(p.x > 0) || !(p.y > 0) || p.x < xFrom) continue;
    const double x = std::log(p.x), y = std::log(p.y);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double d = n * sxx - sx * sx;
  if (n < 2 || d == 0) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / d;
}

std::string barChartSvg(const BarChart& c) {
  Svg s;
  std::vector<LegendItem> items;
  for (size_t k = 0; k < c.series.size(); ++k) items.push_back({c.series[k].name, color(k), false});
  for (size_t k = 0; k < c.lines.size(); ++k) items.push_back({c.lines[k].label, kLineColors[k % 3], true});
  const double top = legend(s, items, 80, kWidth - 20, 40);
  const Area a{80, top, kWidth - 20, kHeight - 120};
  titleAndYLabel(s, a, c.title, c.yLabel);
  double max = 0;
  for (const BarSeries& sr : c.series)
    for (double v : sr.values)
      if (!std::isnan(v)) max = std::max(max, v);
  for (const RefLine& l : c.lines) max = std::max(max, l.y);
  const std::vector<double> ticks = niceTicks(max);
  auto y = [&](double v) { return a.bottom - v / ticks.back() * a.height(); };
  for (double t : ticks) {
    s.line(a.left, y(t), a.right, y(t), t == 0 ? "#333" : "#ddd");
    s.text(a.left - 6, y(t) + 4, fmtNum(t), "end");
  }
  s.line(a.left, a.top, a.left, a.bottom, "#333");
  const size_t nc = c.categories.size(), ns = c.series.size();
  const double group = nc ? a.width() / static_cast<double>(nc) : a.width();
  const double bar = ns ? group * 0.75 / static_cast<double>(ns) : 0;
  for (size_t i = 0; i < nc; ++i) {
    const double gx = a.left + group * static_cast<double>(i) + group * 0.125;
    for (size_t k = 0; k < ns; ++k) {
      const double v = i < c.series[k].values.size() ? c.series[k].values[i]
                                                     : std::numeric_limits<double>::quiet_NaN();
      if (std::isnan(v)) continue;
      s.rect(gx + bar * static_cast<double>(k), y(v), bar * 0.92, a.bottom - y(v), color(k),
             c.categories[i] + ", " + c.series[k].name + ": " + fmtNum(v, v < 100 ? 2 : 0));
    }
    const double cx = a.left + group * (static_cast<double>(i) + 0.5);
    s.line(cx, a.bottom, cx, a.bottom + 4, "#333");
    s.text(cx + 4, a.bottom + 14, c.categories[i], "end", -35);
  }
  for (size_t k = 0; k < c.lines.size(); ++k)
    s.line(a.left, y(c.lines[k].y), a.right, y(c.lines[k].y), kLineColors[k % 3], 1.5, "6,4");
  return s.finish();
}

std::string logLogChartSvg(const LogLogChart& c) {
  Svg s;
  std::vector<LegendItem> items;
  for (size_t k = 0; k < c.series.size(); ++k) items.push_back({c.series[k].name, color(k), false});
  const double top = legend(s, items, 80, kWidth - 20, 40);
  const Area a{80, top, kWidth - 20, kHeight - 60};
  titleAndYLabel(s, a, c.title, c.yLabel);
  s.text((a.left + a.right) / 2, kHeight - 18, c.xLabel, "middle");
  double x0 = std::numeric_limits<double>::infinity(), x1 = 0, y0 = x0, y1 = 0;
  for (const LineSeries& sr : c.series)
    for (const Point& p : sr.points)
      if (p.x > 0 && p.y > 0) {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
  if (!(x1 > 0)) x0 = x1 = y0 = y1 = 1;
  // Whole decades, one at least.
  const double lx0 = std::floor(std::log10(x0)), lx1 = std::max(lx0 + 1, std::ceil(std::log10(x1)));
  const double ly0 = std::floor(std::log10(y0)), ly1 = std::max(ly0 + 1, std::ceil(std::log10(y1)));
  const std::vector<double> linear = c.logY ? std::vector<double>() : niceTicks(y1);
  auto px = [&](double x) { return a.left + (std::log10(x) - lx0) / (lx1 - lx0) * a.width(); };
  auto py = [&](double y) {
    return c.logY ? a.bottom - (std::log10(y) - ly0) / (ly1 - ly0) * a.height()
                  : a.bottom - y / linear.back() * a.height();
  };
  for (double d = lx0; d <= lx1; ++d) {
    const double v = std::pow(10, d);
    s.line(px(v), a.top, px(v), a.bottom, "#ccc");
    s.line(px(v), a.bottom, px(v), a.bottom + 5, "#333");
    s.text(px(v), a.bottom + 18, fmtShort(v), "middle");
    if (d < lx1)
      for (int m = 2; m < 10; ++m) {
        s.line(px(m * v), a.top, px(m * v), a.bottom, "#f0f0f0");
        s.line(px(m * v), a.bottom, px(m * v), a.bottom + 3, "#333");
      }
  }
  for (double t : linear) {
    s.line(a.left, py(t), a.right, py(t), "#ddd");
    s.text(a.left - 8, py(t) + 4, fmtShort(t), "end");
  }
  for (double d = ly0; c.logY && d <= ly1; ++d) {
    const double v = std::pow(10, d);
    s.line(a.left, py(v), a.right, py(v), "#ccc");
    s.line(a.left - 5, py(v), a.left, py(v), "#333");
    s.text(a.left - 8, py(v) + 4, fmtShort(v), "end");
    if (d < ly1)
      for (int m = 2; m < 10; ++m) {
        s.line(a.left, py(m * v), a.right, py(m * v), "#f0f0f0");
        s.line(a.left - 3, py(m * v), a.left, py(m * v), "#333");
      }
  }
  s.line(a.left, a.bottom, a.right, a.bottom, "#333");
  s.line(a.left, a.top, a.left, a.bottom, "#333");
  for (size_t k = 0; k < c.series.size(); ++k) {
    const LineSeries& sr = c.series[k];
    std::vector<Point> shown, at;  // the points log axes can show, and where
    for (const Point& q : sr.points)
      if (q.x > 0 && q.y > 0) {
        shown.push_back(q);
        at.push_back({px(q.x), py(q.y)});
      }
    if (sr.line && at.size() > 1) s.polyline(at, color(k));
    for (size_t i = 0; i < at.size(); ++i)
      s.circle(at[i].x, at[i].y, sr.line ? 3.5 : 5, color(k),
               sr.name + ": " + fmtNum(shown[i].x) + ", " + fmtNum(shown[i].y, 1));
  }
  return s.finish();
}

}  // namespace instinct::report
