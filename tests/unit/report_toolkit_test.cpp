// The report toolkit of lib/compare, one set for every page: HTML escaping and the page head,
// the number formats, the log–log chart's decades and ticks, the known-deviation list reader.
#include "compare/expected.h"
#include "compare/format.h"
#include "compare/html.h"
#include "compare/report.h"
#include "compare/svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lightlab::compare {
namespace {

TEST(ReportHtml, EscapesTheFiveCharactersAndNothingElse) {
  EXPECT_EQ(htmlEscape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(htmlEscape("plain text, §2.14 — κ"), "plain text, §2.14 — κ");
  EXPECT_EQ(htmlEscape("&amp;"), "&amp;amp;");  // escaped once more, never taken as an entity
  EXPECT_EQ(htmlEscape(""), "");
}

TEST(ReportHtml, TheHeadEscapesItsTitleAndAddsThePagesStyle) {
  const std::string head = htmlHead("a <b> page", "tr.deviation{background:#fdd}");
  EXPECT_EQ(head.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(head.find("<title>a &lt;b&gt; page</title>"), std::string::npos);
  // The page's own style comes after the shared one, so that it wins.
  const std::size_t shared = head.find(".prov th{text-align:left}");
  const std::size_t own = head.find("tr.deviation{background:#fdd}");
  ASSERT_NE(shared, std::string::npos);
  ASSERT_NE(own, std::string::npos);
  EXPECT_LT(shared, own);
  EXPECT_LT(own, head.find("</style>"));
  EXPECT_EQ(htmlFoot(), "</body></html>\n");
}

TEST(ReportFormat, NumbersAsThePagesShowThem) {
  EXPECT_EQ(formatNumber(0.00123), "0.00123");
  EXPECT_EQ(formatNumber(1.5e-7), "1.5e-07");
  EXPECT_EQ(formatNumber(42.0), "42");
  EXPECT_EQ(formatNumber(3.14159, 4), "3.142");
  EXPECT_EQ(formatMs(0.0123), "12.3 ms");
  EXPECT_EQ(formatMs(2.0), "2000.0 ms");
  EXPECT_EQ(formatSeconds(3.24), "3.2 s");
  EXPECT_EQ(formatSeconds(42.4), "42 s");
  EXPECT_EQ(formatScientific(1.234e-5), "1.23e-05");
  EXPECT_EQ(formatScientific(0.5, 9), "5.00000000e-01");
  EXPECT_EQ(formatScientific(std::nan("")), "nan");
  EXPECT_EQ(formatScientific(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(ReportFormat, JsonNumbersSpellOutWhatJsonCannotHold) {
  EXPECT_EQ(jsonNumber(0.5), nlohmann::json(0.5));
  EXPECT_TRUE(jsonNumber(0.5).is_number());
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity()), nlohmann::json("inf"));
  EXPECT_EQ(jsonNumber(std::nan("")), nlohmann::json("nan"));
}

ChartSeries series(std::vector<std::pair<double, double>> points, bool pareto = false) {
  ChartSeries s;
  s.name = "s";
  s.colour = "#123456";
  for (const auto& p : points) s.points.push_back({p.first, p.second, "", "tip", pareto});
  return s;
}

TEST(ReportSvgChart, TheDecadesSpanThePointsWithOneMoreBelowForZero) {
  // x 1.2 ms … 34 ms: decades 10^-3 … 10^-1; y 3e-7 … 2e-3 (and a 0): 10^-8 … 10^-2.
  const ChartDecades d =
      chartDecades({series({{0.0012, 3e-7}, {0.034, 2e-3}, {0.01, 0.0}})}, 1e-20);
  EXPECT_FALSE(d.empty);
  EXPECT_EQ(d.x0, -3);
  EXPECT_EQ(d.x1, -1);
  EXPECT_EQ(d.y0, -8);
  EXPECT_EQ(d.y1, -2);
  EXPECT_TRUE(d.zeroRow);
  // A largest value on a decade gets the decade above it too (the point is not on the edge);
  // no point at 0, no row for 0 below the smallest decade.
  const ChartDecades onDecade = chartDecades({series({{0.001, 1e-4}, {0.01, 1e-3}})}, 1e-20);
  EXPECT_EQ(onDecade.x0, -3);
  EXPECT_EQ(onDecade.x1, -1);
  EXPECT_EQ(onDecade.y0, -4);
  EXPECT_EQ(onDecade.y1, -2);
  EXPECT_FALSE(onDecade.zeroRow);
}

TEST(ReportSvgChart, NoErrorAboveZeroUsesTheFloorAndNoPointsNoChart) {
  const ChartDecades d = chartDecades({series({{0.5, 0.0}, {2.0, 0.0}})}, 1e-3);
  EXPECT_EQ(d.x0, -1);
  EXPECT_EQ(d.x1, 1);
  EXPECT_EQ(d.y0, -4);
  EXPECT_EQ(d.y1, -2);
  EXPECT_TRUE(chartDecades({}, 1e-3).empty);
  EXPECT_TRUE(chartDecades({series({})}, 1e-3).empty);
  EXPECT_EQ(logLogChart({}, "error", 1e-3), "<p>(no points to chart)</p>");
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ReportSvgChart, TicksOnEveryDecadeInMillisecondsAndTheFrontJoined) {
  ChartSeries a = series({{0.0012, 3e-7}, {0.034, 2e-3}}, true);
  a.name = "a <float>";
  ChartSeries b = series({{0.01, 0.0}});
  const std::string svg = logLogChart({a, b}, "max |error|", 1e-20);
  // As wide as the page: the viewBox scales to it.
  EXPECT_EQ(svg.rfind("<svg xmlns='http://www.w3.org/2000/svg' viewBox='0 0 1240 ", 0), 0u);
  EXPECT_NE(svg.find("width='100%'"), std::string::npos);
  // x: 10^-3 … 10^-1 s, labelled in ms; y: 10^-8 … 10^-2, the lowest the row of exact points.
  EXPECT_NE(svg.find("text-anchor='middle'>1</text>"), std::string::npos);
  EXPECT_NE(svg.find("text-anchor='middle'>10</text>"), std::string::npos);
  EXPECT_NE(svg.find("text-anchor='middle'>100</text>"), std::string::npos);
  EXPECT_NE(svg.find("text-anchor='end'>exact (0)</text>"), std::string::npos);
  EXPECT_EQ(svg.find("text-anchor='end'>0</text>"), std::string::npos);
  for (int l = -7; l <= -2; ++l)
    EXPECT_NE(svg.find("text-anchor='end'>1e" + std::to_string(l) + "</text>"), std::string::npos)
        << l;
  EXPECT_EQ(svg.find("text-anchor='end'>1e-8</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "stroke='#eee'"), 3u + 7u);  // the gridlines: 3 decades of x, 7 of y
  EXPECT_EQ(count(svg, "r='7' fill='none' stroke='#d33'"), 2u + 1u);  // two rings, the legend's
  EXPECT_EQ(count(svg, "stroke-dasharray='4 3'"), 1u);                // the front's step line
  EXPECT_NE(svg.find("max |error| (log)"), std::string::npos);
  EXPECT_NE(svg.find("a &lt;float&gt;"), std::string::npos);  // names are escaped
  EXPECT_EQ(svg.substr(svg.size() - 6), "</svg>");
  // Without a point at 0 there is no row for it.
  EXPECT_EQ(logLogChart({a}, "e", 1e-20).find("exact (0)"), std::string::npos);
}

// Every <text …>content</text> of an SVG with its x and y.
struct SvgText {
  double x, y;
  std::string text;
};
std::vector<SvgText> texts(const std::string& svg) {
  std::vector<SvgText> out;
  for (std::size_t at = svg.find("<text x='"); at != std::string::npos;
       at = svg.find("<text x='", at + 1)) {
    const double x = std::stod(svg.substr(at + 9));
    const std::size_t yAt = svg.find("y='", at);
    const double y = std::stod(svg.substr(yAt + 3));
    const std::size_t open = svg.find('>', at) + 1;
    out.push_back({x, y, svg.substr(open, svg.find("</text>", open) - open)});
  }
  return out;
}

TEST(ReportSvgChart, LegendNamesWholeAndPointLabelsApart) {
  // Two names alike for their first 28 characters (the study's "reference float (specialized
  // …)"): both legend entries whole. Three labelled points on one spot (the 8/16/32-slice
  // clusters): their labels never share a place.
  ChartSeries a = series({{0.001, 1e-3}, {0.00101, 1.01e-3}, {0.00102, 1.02e-3}});
  a.name = "reference float (specialized, 8 lanes)";
  a.points[0].label = "8";
  a.points[1].label = "16";
  a.points[2].label = "32";
  ChartSeries b = series({{0.01, 1e-4}});
  b.name = "reference float (specialized)";
  const std::string svg = logLogChart({a, b}, "e", 1e-20);
  EXPECT_NE(svg.find(">reference float (specialized, 8 lanes)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">reference float (specialized)</text>"), std::string::npos);
  // Inside the chart's 1240 units (11 px text, 0.6 em a character at most): not cut by its edge.
  for (const SvgText& t : texts(svg))
    if (t.text.starts_with("reference float")) {
      EXPECT_LE(t.x + 6.6 * double(t.text.size()), 1240.0) << t.text;
    }
  std::vector<SvgText> labels;
  for (const SvgText& t : texts(svg))
    if (t.text == "8" || t.text == "16" || t.text == "32") labels.push_back(t);
  ASSERT_EQ(labels.size(), 3u);
  // 9 px text, 0.6 em a character at most: boxes [x, x + 5.4·n] × [y − 9, y].
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (std::size_t j = i + 1; j < labels.size(); ++j) {
      const auto& p = labels[i];
      const auto& q = labels[j];
      const bool apart = p.x + 5.4 * double(p.text.size()) <= q.x ||
                         q.x + 5.4 * double(q.text.size()) <= p.x || p.y <= q.y - 9 ||
                         q.y <= p.y - 9;
      EXPECT_TRUE(apart) << p.text << " at " << p.x << "," << p.y << " and " << q.text << " at "
                         << q.x << "," << q.y;
    }
}

TEST(ReportExpectedList, BothListsReadByOneReader) {
  std::vector<std::vector<std::string>> rows;
  std::string error;
  ASSERT_TRUE(parseDeviationList(
      R"({"deviations": [{"case": "c1", "what": "w", "why": "y", "reproduction": "r"}]})",
      "list.json", {"case", "what", "why", "reproduction"}, rows, error))
      << error;
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"c1", "w", "y", "r"}));
  rows.clear();
  // The bare array too.
  ASSERT_TRUE(parseDeviationList(R"([{"scene": "s", "level": "l"}, {"scene": "t", "level": "m"}])",
                                 "x.json", {"scene", "level"}, rows, error));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], "t");

  std::vector<ExpectedDeviation> conform;
  ASSERT_TRUE(parseExpected(
      R"({"deviations": [{"scene": "s", "level": "probe-softpipe", "what": "w", "why": "y",
          "reproduction": "r"}]})",
      "e.json", conform, error));
  ASSERT_EQ(conform.size(), 1u);
  EXPECT_EQ(conform[0].level, "probe-softpipe");
  EXPECT_EQ(conform[0].reproduction, "r");
}

TEST(ReportExpectedList, ErrorsNameTheFileAndTheEntry) {
  std::vector<std::vector<std::string>> rows;
  std::string error;
  EXPECT_FALSE(parseDeviationList(R"({"deviations": [{"case": "a", "why": "b"}, {"case": "c"}]})",
                                  "k.json", {"case", "why"}, rows, error));
  EXPECT_EQ(error, "k.json: deviations[1]: missing string 'why'");
  EXPECT_FALSE(parseDeviationList(R"({"deviations": [3]})", "k.json", {"case"}, rows, error));
  EXPECT_EQ(error, "k.json: deviations[0]: expected an object");
  EXPECT_FALSE(parseDeviationList(R"({"other": 1})", "k.json", {"case"}, rows, error));
  EXPECT_EQ(error, "k.json: expected a JSON array of deviations (or {\"deviations\": [...]})");
  EXPECT_FALSE(parseDeviationList("{", "k.json", {"case"}, rows, error));
  EXPECT_EQ(error.rfind("k.json: ", 0), 0u);
}

}  // namespace
}  // namespace lightlab::compare
