// SVG charts for the report pages (the study's error against run time).
#pragma once

#include <string>
#include <vector>

namespace lightlab::compare {

struct ChartPoint {
  double x = 0, y = 0;
  std::string label, tip;  // beside the point; its tooltip
  bool pareto = false;     // on the Pareto front: ringed, and joined by the front's step line
};
struct ChartSeries {
  std::string name, colour;
  bool dashed = false, line = false;  // line: the points joined in their order
  std::vector<ChartPoint> points;
};

// The decades (powers of ten, as exponents) a log–log chart spans: x from floor(log10) of the
// smallest x to ceil(log10) of the largest; y the same over the points with y > 0, with one
// decade more below where some point has y = 0 (the row where those are drawn, labelled
// "exact (0)"; yZeroFloor stands in when no point has y > 0). Gridlines and tick labels fall on
// each decade from x0 to x1 and from y0 to y1.
struct ChartDecades {
  bool empty = true;     // no point with x > 0
  bool zeroRow = false;  // some point has y = 0: y0 is its row
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};
ChartDecades chartDecades(const std::vector<ChartSeries>& series, double yZeroFloor);

// A log–log scatter, 1240 wide (in its viewBox; the SVG scales to the page's width): x time (s,
// shown in ms), y error; y = 0 is drawn hollow on the bottom row "exact (0)", below a break in
// the axis. The Pareto front: ringed points joined by a step line. Point labels are placed
// where they collide with no other label or point, else left out (the tooltip has them). The
// legend under the plot, in columns as wide as the longest name. With no points, a paragraph
// saying so.
std::string logLogChart(const std::vector<ChartSeries>& series, const std::string& yLabel,
                        double yZeroFloor);

}  // namespace lightlab::compare
