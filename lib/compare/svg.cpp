#include "compare/svg.h"

#include "compare/format.h"
#include "compare/html.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace lightlab::compare {

ChartDecades chartDecades(const std::vector<ChartSeries>& series, double yZeroFloor) {
  double x0 = std::numeric_limits<double>::max(), x1 = 0, y0 = x0, y1 = 0;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      if (p.y > 0) {
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
    }
  ChartDecades d;
  if (x1 <= 0) return d;
  for (const auto& s : series)
    for (const auto& p : s.points)
      if (p.y <= 0) d.zeroRow = true;
  if (y1 <= 0) y0 = y1 = yZeroFloor;
  d.empty = false;
  d.x0 = std::floor(std::log10(x0));
  d.x1 = std::ceil(std::log10(x1) + 1e-9);
  d.y0 = std::floor(std::log10(y0)) - (d.zeroRow ? 1 : 0);
  d.y1 = std::ceil(std::log10(y1) + 1e-9);
  if (d.y1 <= d.y0) d.y1 = d.y0 + 1;
  return d;
}

namespace {

// Text extents in the chart's font (system-ui at 11 px, 9 px for the point labels): an
// overestimate of the average advance (0.6 em), so that boxes that do not collide on paper do
// not in the browser either.
double textWidth(const std::string& utf8, double size) {
  std::size_t chars = 0;
  for (unsigned char c : utf8) chars += (c & 0xC0) != 0x80;
  return double(chars) * size * 0.6;
}

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

}  // namespace

std::string logLogChart(const std::vector<ChartSeries>& series, const std::string& yLabel,
                        double yZeroFloor) {
  // The plot fills the page's width (the SVG scales to its container through its viewBox); the
  // legend goes under it, in as many columns as its longest name allows, names never cut.
  const double width = 1240, plotHeight = 420, left = 76, right = 24, top = 16, axis = 46;
  const ChartDecades d = chartDecades(series, yZeroFloor);
  if (d.empty) return "<p>(no points to chart)</p>";
  const double lx0 = d.x0, lx1 = d.x1, ly0 = d.y0, ly1 = d.y1;
  const double pw = width - left - right, ph = plotHeight - top - axis;
  double longest = textWidth("Pareto front", 11);
  for (const auto& s : series) longest = std::max(longest, textWidth(s.name, 11));
  const double column = longest + 48;
  const std::size_t entries = series.size() + 1;
  const std::size_t columns =
      std::clamp<std::size_t>(std::size_t(pw / column), 1, std::max<std::size_t>(entries, 1));
  const std::size_t legendRows = (entries + columns - 1) / columns;
  const double height = plotHeight + 10 + double(legendRows) * 16 + 6;
  auto X = [&](double v) { return left + (std::log10(v) - lx0) / std::max(lx1 - lx0, 1.0) * pw; };
  auto Y = [&](double v) {
    const double l = v > 0 ? std::log10(v) : ly0;
    return top + (ly1 - l) / std::max(ly1 - ly0, 1.0) * ph;
  };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' viewBox='0 0 " << width << " " << height
    << "' width='100%' style='max-width:" << width
    << "px' role='img' font-family='system-ui,sans-serif' font-size='11'>"
    << "<rect x='" << left << "' y='" << top << "' width='" << pw << "' height='" << ph
    << "' fill='#fff' stroke='#999'/>";
  for (double l = lx0; l <= lx1; ++l) {
    const double x = X(std::pow(10, l));
    o << "<line x1='" << x << "' y1='" << top << "' x2='" << x << "' y2='" << top + ph
      << "' stroke='#eee'/><text x='" << x << "' y='" << top + ph + 14 << "' text-anchor='middle'>"
      << formatNumber(std::pow(10, l) * 1e3) << "</text>";
  }
  for (double l = ly0; l <= ly1; ++l) {
    const double y = Y(std::pow(10, l));
    const bool zero = d.zeroRow && l == ly0;
    o << "<line x1='" << left << "' y1='" << y << "' x2='" << left + pw << "' y2='" << y
      << "' stroke='#eee'/><text x='" << left - 4 << "' y='" << y + 4 << "' text-anchor='end'>"
      << (zero ? "exact (0)" : "1e" + formatNumber(l)) << "</text>";
  }
  if (d.zeroRow) {
    // The axis is broken between the row of errors 0 (no logarithm) and the lowest decade.
    const double y = (Y(std::pow(10, ly0)) + Y(std::pow(10, ly0 + 1))) / 2;
    o << "<path d='M" << left - 6 << "," << y + 3 << " l12,-6 M" << left - 6 << "," << y + 7
      << " l12,-6' stroke='#999' fill='none'/>";
  }
  o << "<text x='" << left + pw / 2 << "' y='" << plotHeight - 8
    << "' text-anchor='middle'>run time (ms, median; log)</text><text transform='translate(14,"
    << top + ph / 2 << ") rotate(-90)' text-anchor='middle'>" << htmlEscape(yLabel)
    << " (log)</text>";
  // The Pareto front, over every series.
  std::vector<ChartPoint> front;
  for (const auto& s : series)
    for (const auto& p : s.points)
      if (p.pareto) front.push_back(p);
  std::sort(front.begin(), front.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  if (front.size() > 1) {
    o << "<polyline fill='none' stroke='#d33' stroke-width='1' stroke-dasharray='4 3' points='";
    for (std::size_t i = 0; i < front.size(); ++i) {
      if (i) o << X(front[i].x) << "," << Y(front[i - 1].y) << " ";
      o << X(front[i].x) << "," << Y(front[i].y) << " ";
    }
    o << "'/>";
  }
  // Point labels: each at the first of eight places around its point that collides with no
  // label placed before it and no point (then of eight further out); a label with no free place is
  // left out (the point's tooltip still says it).
  std::vector<Box> taken;
  for (const auto& s : series)
    for (const auto& p : s.points)
      taken.push_back({X(p.x) - 4, Y(p.y) - 4, X(p.x) + 4, Y(p.y) + 4});
  std::ostringstream labels;
  for (const auto& s : series) {
    if (s.line && s.points.size() > 1) {
      o << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='1.2'"
        << (s.dashed ? " stroke-dasharray='5 3'" : "") << " points='";
      for (const auto& p : s.points) o << X(p.x) << "," << Y(p.y) << " ";
      o << "'/>";
    }
    for (const auto& p : s.points) {
      const double x = X(p.x), y = Y(p.y);
      if (p.pareto)
        o << "<circle cx='" << x << "' cy='" << y << "' r='7' fill='none' stroke='#d33'/>";
      o << "<circle cx='" << x << "' cy='" << y << "' r='3.5' fill='"
        << (p.y > 0 ? s.colour : "#fff") << "' stroke='" << s.colour << "'><title>"
        << htmlEscape(p.tip) << "</title></circle>";
      if (p.label.empty()) continue;
      const double w = textWidth(p.label, 9), h = 9;
      // Nearest first, then a ring further out.
      const double places[][2] = {{6, -6},       {6, 12},      {-6 - w, -6},   {-6 - w, 12},
                                  {-w / 2, -10}, {-w / 2, 18}, {10, 3},        {-10 - w, 3},
                                  {16, -16},     {16, 22},     {-16 - w, -16}, {-16 - w, 22},
                                  {-w / 2, -22}, {-w / 2, 30}, {24, 3},        {-24 - w, 3}};
      for (const auto& pl : places) {
        const Box b{x + pl[0], y + pl[1] - h, x + pl[0] + w, y + pl[1]};
        if (b.x0 < left || b.x1 > left + pw || b.y0 < top || b.y1 > top + ph) continue;
        if (std::any_of(taken.begin(), taken.end(), [&](const Box& t) { return t.overlaps(b); }))
          continue;
        taken.push_back(b);
        labels << "<text x='" << b.x0 << "' y='" << b.y1 << "' font-size='9' fill='" << s.colour
               << "'>" << htmlEscape(p.label) << "</text>";
        break;
      }
    }
  }
  o << labels.str();
  // The legend, under the plot.
  for (std::size_t i = 0; i < entries; ++i) {
    const double lx = left + double(i % columns) * column;
    const double ly = plotHeight + 10 + double(i / columns) * 16 + 6;
    if (i < series.size()) {
      const ChartSeries& s = series[i];
      o << "<line x1='" << lx << "' y1='" << ly << "' x2='" << lx + 18 << "' y2='" << ly
        << "' stroke='" << s.colour << "' stroke-width='2'"
        << (s.dashed ? " stroke-dasharray='5 3'" : "") << "/><circle cx='" << lx + 9 << "' cy='"
        << ly << "' r='3' fill='" << s.colour << "'/><text x='" << lx + 23 << "' y='" << ly + 4
        << "'>" << htmlEscape(s.name) << "</text>";
    } else {
      o << "<circle cx='" << lx + 9 << "' cy='" << ly << "' r='7' fill='none' "
        << "stroke='#d33'/><text x='" << lx + 23 << "' y='" << ly + 4 << "'>Pareto front</text>";
    }
  }
  o << "</svg>";
  return o.str();
}

}  // namespace lightlab::compare
