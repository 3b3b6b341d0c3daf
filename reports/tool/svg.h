// Hand-written SVG charts for REPORT.md: grouped bars on a linear axis, and
// lines on log-log (or log-x, linear-y) axes. Axes, ticks, labels and a legend; nothing else.
#pragma once
#include <string>
#include <vector>

namespace instinct::report {

struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category; NaN leaves a gap
};

struct RefLine {
  double y;
  std::string label;
};

struct BarChart {
  std::string title, yLabel;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  std::vector<RefLine> lines;  // dashed horizontal lines (targets)
};

struct Point {
  double x, y;
};

struct LineSeries {
  std::string name;
  std::vector<Point> points;
  bool line = true;  // false: markers only (a single measured point)
};

struct LogLogChart {
  std::string title, xLabel, yLabel;
  std::vector<LineSeries> series;
  bool logY = true;  // false: a linear y axis from 0 (log x only)
};

std::string barChartSvg(const BarChart& c);
std::string logLogChartSvg(const LogLogChart& c);

// 0 and round steps (1, 2 or 5 times a power of ten) up to at least max.
std::vector<double> niceTicks(double max, int about = 6);
// The least-squares slope of log y against log x: the exponent k of y ~ x^k,
// over the points with x >= xFrom. NaN with fewer than two usable points
// (x, y > 0). A cost a + b*x fits below 1 over a range where a still counts:
// xFrom leaves out the sizes where the fixed part dominates.
double fitExponent(const std::vector<Point>& points, double xFrom = 0);

}  // namespace instinct::report
