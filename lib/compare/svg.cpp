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
  if (y1 <= 0) y0 = y1 = yZeroFloor;
  d.empty = false;
  d.x0 = std::floor(std::log10(x0));
  d.x1 = std::ceil(std::log10(x1) + 1e-9);
  d.y0 = std::floor(std::log10(y0)) - 1;
  d.y1 = std::ceil(std::log10(y1) + 1e-9);
  return d;
}

std::string logLogChart(const std::vector<ChartSeries>& series, const std::string& yLabel,
                        double yZeroFloor) {
  const double width = 820, height = 400, left = 70, right = 180, top = 16, bottom = 46;
  const ChartDecades d = chartDecades(series, yZeroFloor);
  if (d.empty) return "<p>(no points to chart)</p>";
  const double lx0 = d.x0, lx1 = d.x1, ly0 = d.y0, ly1 = d.y1;
  const double pw = width - left - right, ph = height - top - bottom;
  auto X = [&](double v) { return left + (std::log10(v) - lx0) / std::max(lx1 - lx0, 1.0) * pw; };
  auto Y = [&](double v) {
    const double l = v > 0 ? std::log10(v) : ly0;
    return top + (ly1 - l) / std::max(ly1 - ly0, 1.0) * ph;
  };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
    << "' role='img' font-family='system-ui,sans-serif' font-size='11'>"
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
    o << "<line x1='" << left << "' y1='" << y << "' x2='" << left + pw << "' y2='" << y
      << "' stroke='#eee'/><text x='" << left - 4 << "' y='" << y + 4 << "' text-anchor='end'>"
      << (l == ly0 ? "0" : "1e" + formatNumber(l)) << "</text>";
  }
  o << "<text x='" << left + pw / 2 << "' y='" << height - 8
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
  double ly = top + 6;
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
      if (!p.label.empty())
        o << "<text x='" << x + 5 << "' y='" << y - 5 << "' font-size='9' fill='" << s.colour
          << "'>" << htmlEscape(p.label) << "</text>";
    }
    o << "<line x1='" << width - right + 10 << "' y1='" << ly << "' x2='" << width - right + 28
      << "' y2='" << ly << "' stroke='" << s.colour << "' stroke-width='2'"
      << (s.dashed ? " stroke-dasharray='5 3'" : "") << "/><circle cx='" << width - right + 19
      << "' cy='" << ly << "' r='3' fill='" << s.colour << "'/><text x='" << width - right + 33
      << "' y='" << ly + 4 << "'>" << htmlEscape(s.name) << "</text>";
    ly += 15;
  }
  o << "<circle cx='" << width - right + 19 << "' cy='" << ly << "' r='7' fill='none' "
    << "stroke='#d33'/><text x='" << width - right + 33 << "' y='" << ly + 4
    << "'>Pareto front</text></svg>";
  return o.str();
}

}  // namespace lightlab::compare
