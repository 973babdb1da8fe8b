#include "compare/report.h"

#include "compare/expected.h"
#include "compare/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace lightlab::compare {

bool SceneResult::pass() const {
  if (!error.empty()) return false;
  for (const auto& l : levels)
    if (!l.comparison.pass) return false;
  return true;
}

std::size_t SceneStability::unexpectedDeviations() const {
  std::size_t n = 0;
  for (const auto& c : checks) n += c.verdict == "deviation" && !c.known;
  return n;
}

bool SceneResult::explained() const {
  if (!error.empty() || stability.unexpectedDeviations() > 0) return false;
  for (const auto& l : levels)
    if (!l.comparison.pass && l.expected.empty()) return false;
  return true;
}

nlohmann::json toJson(const Comparison& c) {
  using nlohmann::json;
  auto metrics = [](const Metrics& m) {
    json j = {{"pixels", m.pixels},
              {"max_abs", m.maxAbs},
              {"mean_abs", m.meanAbs},
              {"rms", m.rms},
              {"psnr_db", std::isfinite(m.psnr) ? json(m.psnr) : json("inf")},
              {"values_over_threshold", m.valuesOverThreshold},
              {"exact_pixels", m.exactPixels},
              {"within_1_unit_pixels", m.within1Pixels}};
    if (m.worstX >= 0)
      j["worst"] = {{"x", m.worstX},
                    {"y", m.worstY},
                    {"channel", "RGB"[m.worstChannel]},
                    {"gl", m.worstGl},
                    {"reference", m.worstReference}};
    j["ulp_histogram"] = m.ulpHistogram;
    return j;
  };
  json parts = json::array();
  for (const auto& p : c.tolerance.parts)
    parts.push_back({{"name", p.name}, {"value", p.value}, {"derivation", p.derivation}});
  json classes;
  for (int k = 0; k < kPixelClassCount; ++k)
    classes[name(PixelClass(k))] = c.classCounts[std::size_t(k)];
  return {{"verdict", c.verdict},
          {"pass", c.pass},
          {"size", {c.width, c.height}},
          {"classes", classes},
          {"interior", metrics(c.interior)},
          {"edge", metrics(c.edge)},
          {"unstable", metrics(c.unstable)},
          {"tolerance",
           {{"unit", c.tolerance.unit},
            {"threshold", c.tolerance.threshold()},
            {"fail_fraction", c.tolerance.failFraction},
            {"parts", parts}}}};
}

nlohmann::json toJson(const SceneStability& s) {
  if (!s.run) return nullptr;
  nlohmann::json cases = nlohmann::json::array();
  std::map<std::string, int> counts;
  for (const auto& c : s.checks) {
    ++counts[c.verdict];
    cases.push_back({{"case", c.name},
                     {"family", c.family},
                     {"what", c.what},
                     {"verdict", c.verdict},
                     {"why", c.why},
                     {"worst_gl_error_over_allowance", c.worstRatio},
                     {"known_deviation", c.known}});
  }
  return {{"features", s.features},
          {"counts", counts},
          {"unexpected_deviations", s.unexpectedDeviations()},
          {"error", s.error},
          {"cases", cases}};
}

namespace {

// "12 ok, 2 deviation (2 known), 3 refused": the verdicts in the suite's order.
std::string stabilityCounts(const SceneStability& s) {
  std::ostringstream line;
  bool first = true;
  for (const char* v : {"ok", "deviation", "undefined", "refused"}) {
    std::size_t n = 0, known = 0;
    for (const auto& c : s.checks) {
      n += c.verdict == v;
      known += c.verdict == v && c.known;
    }
    if (n == 0) continue;
    line << (first ? "" : ", ") << n << " " << v;
    if (std::string(v) == "deviation") line << " (" << known << " known)";
    first = false;
  }
  return first ? "none" : line.str();
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out.empty() ? "no optional feature" : out;
}

}  // namespace

nlohmann::json toJson(const SceneResult& r) {
  nlohmann::json levels = nlohmann::json::array();
  for (const auto& l : r.levels) {
    nlohmann::json j = toJson(l.comparison);
    j["level"] = l.level;
    j["what"] = l.what;
    j["gl_seconds"] = l.glSeconds;
    j["reference_seconds"] = l.referenceSeconds;
    j["images"] = l.images;
    j["heatmap_scale"] = l.heatmapScale;
    if (!l.expected.empty()) j["expected_deviation"] = l.expected;
    levels.push_back(j);
  }
  return {{"scene", r.scene},
          {"title", r.title},
          {"scene_hash", r.sceneHash},
          {"pass", r.pass()},
          {"explained", r.explained()},
          {"error", r.error},
          {"coverage_mismatches", r.coverageMismatches},
          {"probe_spread_llvmpipe_softpipe", r.probeSpread},
          {"levels", levels},
          {"stability", toJson(r.stability)},
          {"provenance", r.provenance.fields}};
}

std::string summary(const SceneResult& r) {
  std::ostringstream s;
  if (!r.error.empty()) {
    s << r.scene << ": ERROR: " << r.error << "\n";
    return s.str();
  }
  s << r.scene << ": "
    << (r.pass()        ? "PASS"
        : r.explained() ? "FAIL (expected)"
                        : "FAIL")
    << "  (coverage mismatches: " << r.coverageMismatches;
  if (r.probeSpread >= 0) s << "; probe spread llvmpipe–softpipe: " << r.probeSpread;
  s << ")\n";
  for (const auto& l : r.levels) {
    const auto& m = l.comparison.interior;
    char line[512];
    std::snprintf(line, sizeof line,
                  "  %-14s %-4s interior %zu px: max %.3g (threshold %.3g %s), mean %.3g, "
                  "exact %.2f%%, over %zu",
                  l.level.c_str(), l.comparison.pass ? "PASS" : "FAIL", m.pixels, m.maxAbs,
                  l.comparison.tolerance.threshold(), l.comparison.tolerance.unit.c_str(),
                  m.meanAbs, m.pixels ? 100.0 * double(m.exactPixels) / double(m.pixels) : 100.0,
                  m.valuesOverThreshold);
    s << line;
    if (m.worstX >= 0)
      s << "; worst (" << m.worstX << ", " << m.worstY << ") "
        << "RGB"[m.worstChannel] << " GL " << m.worstGl << " reference " << m.worstReference;
    if (!l.expected.empty()) s << " [expected: " << l.expected << "]";
    s << "\n";
  }
  if (r.stability.run) {
    s << "  stability      " << r.stability.checks.size() << " cases concern this scene ("
      << joined(r.stability.features) << "): " << stabilityCounts(r.stability);
    if (!r.stability.error.empty()) s << "; error: " << r.stability.error;
    s << "\n";
    for (const auto& c : r.stability.checks)
      if (c.verdict == "deviation")
        s << "    " << (c.known ? "known deviation " : "UNEXPECTED deviation ") << c.name << ": "
          << c.why << "\n";
  }
  return s.str();
}

bool parseExpected(const std::string& text, const std::string& fileName,
                   std::vector<ExpectedDeviation>& out, std::string& error) {
  std::vector<std::vector<std::string>> rows;
  if (!parseDeviationList(text, fileName, {"scene", "level", "what", "why", "reproduction"}, rows,
                          error))
    return false;
  for (auto& r : rows) out.push_back({r[0], r[1], r[2], r[3], r[4]});
  return true;
}

void applyExpected(ConformReport& report) {
  for (const auto& d : report.expected) {
    bool used = false, present = false;
    for (auto& s : report.scenes) {
      if (s.scene != d.scene) continue;
      for (auto& l : s.levels) {
        if (l.level != d.level) continue;
        present = true;
        if (!l.comparison.pass) {
          l.expected = d.why;
          used = true;
        }
      }
    }
    if (present && !used)
      report.staleExpected.push_back(d.scene + " / " + d.level + ": " + d.what +
                                     " — no longer happens");
  }
}

std::vector<std::string> diffBaseline(const ConformReport& report, const nlohmann::json& old) {
  std::map<std::string, bool> before;
  if (old.contains("scenes") && old["scenes"].is_array())
    for (const auto& s : old["scenes"])
      if (s.contains("levels"))
        for (const auto& l : s["levels"])
          before[s.value("scene", "") + " / " + l.value("level", "")] = l.value("pass", false);
  std::vector<std::string> regressions, fixes, added;
  for (const auto& s : report.scenes)
    for (const auto& l : s.levels) {
      const std::string key = s.scene + " / " + l.level;
      auto it = before.find(key);
      if (it == before.end())
        added.push_back("new: " + key + (l.comparison.pass ? " (pass)" : " (FAIL)"));
      else if (it->second && !l.comparison.pass)
        regressions.push_back("REGRESSION: " + key + " passed before, fails now");
      else if (!it->second && l.comparison.pass)
        fixes.push_back("fixed: " + key + " failed before, passes now");
    }
  std::vector<std::string> out = regressions;
  out.insert(out.end(), fixes.begin(), fixes.end());
  out.insert(out.end(), added.begin(), added.end());
  return out;
}

nlohmann::json toJson(const ConformReport& r) {
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& s : r.scenes) scenes.push_back(toJson(s));
  std::size_t pass = 0, explained = 0;
  for (const auto& s : r.scenes) {
    pass += s.pass();
    explained += !s.pass() && s.explained();
  }
  return {{"scenes", scenes},
          {"summary",
           {{"scenes", r.scenes.size()},
            {"pass", pass},
            {"fail_expected", explained},
            {"fail_unexplained", r.scenes.size() - pass - explained}}},
          {"stale_expected", r.staleExpected},
          {"changes", r.changes},
          {"seconds", r.seconds},
          {"provenance", r.provenance.fields}};
}

namespace {

std::string verdictCell(const LevelResult& l) {
  if (l.comparison.pass) return "<td class=pass>PASS</td>";
  if (!l.expected.empty())
    return "<td class=expected title='" + htmlEscape(l.expected) + "'>expected</td>";
  return "<td class=fail>FAIL</td>";
}

std::string provenanceTable(const Provenance& p) {
  std::ostringstream h;
  h << "<table class=prov>";
  for (const auto& [k, v] : p.fields)
    h << "<tr><th>" << htmlEscape(k) << "</th><td>" << htmlEscape(v) << "</td></tr>";
  h << "</table>";
  return h.str();
}

}  // namespace

std::string indexHtml(const ConformReport& r) {
  std::set<std::string> levelSet;
  std::vector<std::string> levels;
  for (const auto& s : r.scenes)
    for (const auto& l : s.levels)
      if (levelSet.insert(l.level).second) levels.push_back(l.level);
  std::size_t pass = 0, explained = 0;
  for (const auto& s : r.scenes) {
    pass += s.pass();
    explained += !s.pass() && s.explained();
  }
  std::ostringstream h;
  h << htmlHead("lightlab conformance") << "<h1>Conformance: genuine GL against the reference</h1>"
    << "<p class=sub>" << r.scenes.size() << " scenes: " << pass << " pass, " << explained
    << " fail as known deviations explain, " << (r.scenes.size() - pass - explained)
    << " fail unexplained. Only interior pixels decide; the tolerance of each level is the sum "
       "of the parts shown on each scene's page (docs/tolerance.md). "
    << formatMs(r.seconds) << " in all.</p>\n";
  if (!r.changes.empty()) {
    h << "<h2>Changes since the baseline</h2><ul>";
    for (const auto& c : r.changes) h << "<li>" << htmlEscape(c) << "</li>";
    h << "</ul>";
  }
  if (!r.staleExpected.empty()) {
    h << "<h2>Known deviations that no longer happen</h2><ul>";
    for (const auto& c : r.staleExpected) h << "<li>" << htmlEscape(c) << "</li>";
    h << "</ul>";
  }
  h << "<table><tr><th>scene</th><th>coverage mismatches</th>";
  for (const auto& l : levels) h << "<th>" << htmlEscape(l) << "</th><th>max error</th>";
  h << "<th>stability cases</th></tr>\n";
  for (const auto& s : r.scenes) {
    h << "<tr><th style='text-align:left'><a href='" << htmlEscape(s.scene) << "/index.html'>"
      << htmlEscape(s.scene) << "</a></th>";
    if (!s.error.empty()) {
      h << "<td class=fail colspan=" << 2 + 2 * levels.size() << ">" << htmlEscape(s.error)
        << "</td></tr>\n";
      continue;
    }
    h << "<td>" << s.coverageMismatches << "</td>";
    for (const auto& name : levels) {
      auto it = std::find_if(s.levels.begin(), s.levels.end(),
                             [&](const LevelResult& l) { return l.level == name; });
      if (it == s.levels.end()) {
        h << "<td colspan=2>—</td>";
        continue;
      }
      h << verdictCell(*it) << "<td>" << formatNumber(it->comparison.interior.maxAbs) << "</td>";
    }
    if (s.stability.run)
      h << "<td class=" << (s.stability.unexpectedDeviations() ? "fail" : "pass") << ">"
        << htmlEscape(stabilityCounts(s.stability)) << "</td>";
    else
      h << "<td>—</td>";
    h << "</tr>\n";
  }
  h << "</table>\n<h2>Provenance</h2>" << provenanceTable(r.provenance) << htmlFoot();
  return h.str();
}

std::string scenePageHtml(const SceneResult& s, const Provenance& p) {
  std::ostringstream h;
  h << htmlHead("lightlab: " + s.scene) << "<p><a href='../index.html'>← all scenes</a></p><h1>"
    << htmlEscape(s.title.empty() ? s.scene : s.title) << "</h1><p class=sub><code>"
    << htmlEscape(s.scene) << "</code> · " << htmlEscape(s.notice) << "</p>\n";
  if (!s.error.empty()) h << "<p class=fail>" << htmlEscape(s.error) << "</p>";
  h << "<p>Coverage: " << s.coverageMismatches
    << " pixels covered by exactly one of the two renderers.</p>\n";
  for (const auto& l : s.levels) {
    const Comparison& c = l.comparison;
    h << "<h2>" << htmlEscape(l.level) << ": "
      << (c.pass                ? "<span class=pass>PASS</span>"
          : !l.expected.empty() ? "<span class=expected>FAIL (expected)</span>"
                                : "<span class=fail>FAIL</span>")
      << "</h2><p>" << htmlEscape(l.what) << "</p>";
    if (!l.expected.empty()) h << "<p>Known deviation: " << htmlEscape(l.expected) << "</p>";
    h << "<div class=row>";
    for (const auto& img : l.images) {
      if (img.size() < 4 || img.substr(img.size() - 4) != ".png") continue;
      h << "<figure><img src='" << htmlEscape(img) << "' alt='" << htmlEscape(img)
        << "'><figcaption>" << htmlEscape(img) << "</figcaption></figure>";
    }
    h << "</div>" << legendSvg(l.heatmapScale, c.tolerance.unit);
    h << "<table><tr><th>class</th><th>pixels</th><th>max</th><th>mean</th><th>RMS</th>"
         "<th>PSNR dB</th><th>exact</th><th>within 1 unit</th><th>values over</th>"
         "<th>worst (x, y, channel): GL / reference</th></tr>";
    auto row = [&](const char* name, const Metrics& m) {
      h << "<tr><th>" << name << "</th><td>" << m.pixels << "</td><td>" << formatNumber(m.maxAbs)
        << "</td><td>" << formatNumber(m.meanAbs) << "</td><td>" << formatNumber(m.rms)
        << "</td><td>" << (std::isfinite(m.psnr) ? formatNumber(m.psnr) : "∞") << "</td><td>"
        << m.exactPixels << "</td><td>" << m.within1Pixels << "</td><td>" << m.valuesOverThreshold
        << "</td><td>";
      if (m.worstX >= 0)
        h << "(" << m.worstX << ", " << m.worstY << ", "
          << "RGB"[m.worstChannel] << "): " << formatNumber(m.worstGl) << " / "
          << formatNumber(m.worstReference);
      h << "</td></tr>";
    };
    row("interior", c.interior);
    row("edge", c.edge);
    row("unstable", c.unstable);
    h << "</table><p>Pixel classes: ";
    for (int k = 0; k < kPixelClassCount; ++k)
      h << name(PixelClass(k)) << " " << c.classCounts[std::size_t(k)]
        << (k + 1 < kPixelClassCount ? ", " : "");
    h << ". Threshold " << formatNumber(c.tolerance.threshold()) << " "
      << htmlEscape(c.tolerance.unit) << " (interior values over it: at most "
      << formatNumber(c.tolerance.failFraction * 100) << "%):</p><ul>";
    for (const auto& part : c.tolerance.parts)
      h << "<li>" << htmlEscape(part.name) << ": " << formatNumber(part.value) << " — "
        << htmlEscape(part.derivation) << "</li>";
    h << "</ul><p>Run time: GL " << formatMs(l.glSeconds) << ", reference "
      << formatMs(l.referenceSeconds) << ".</p>\n";
    if (c.unstable.pixels == 0 && c.interior.pixels > 0 && l.comparison.tolerance.unit == "float") {
      h << "<p>ulp histogram of the interior values (bucket: count): ";
      for (std::size_t b = 0; b < c.interior.ulpHistogram.size(); ++b)
        if (c.interior.ulpHistogram[b])
          h << (b == 0   ? std::string("0")
                : b == 1 ? std::string("1")
                         : std::to_string(1u << (b - 1)) + "+")
            << ": " << c.interior.ulpHistogram[b] << " · ";
      h << "</p>";
    }
  }
  if (s.stability.run) {
    h << "<h2>Stability cases for this scene</h2><p>The cases of <code>lightlab stability</code> "
         "(docs/stability.md) whose lighting needs nothing this scene lacks; the scene uses "
      << htmlEscape(joined(s.stability.features)) << ". " << s.stability.checks.size()
      << " cases: " << htmlEscape(stabilityCounts(s.stability)) << ".</p>";
    if (!s.stability.error.empty())
      h << "<p class=fail>" << htmlEscape(s.stability.error) << "</p>";
    h << "<table><tr><th>case</th><th>family</th><th>verdict</th><th>worst GL error / "
         "allowance</th><th>what it stresses, and what decided</th></tr>";
    for (const auto& c : s.stability.checks) {
      const char* cls = c.verdict == "ok" || c.verdict == "refused" ? "pass"
                        : c.verdict == "deviation" ? (c.known ? "expected" : "fail")
                                                   : "";
      h << "<tr><th style='text-align:left'>" << htmlEscape(c.name) << "</th><td>"
        << htmlEscape(c.family) << "</td><td class=" << cls << ">" << htmlEscape(c.verdict)
        << (c.verdict == "deviation" ? (c.known ? " (known)" : " (unexpected)") : "") << "</td><td>"
        << formatNumber(c.worstRatio) << "</td><td>" << htmlEscape(c.what) << "<br><small>"
        << htmlEscape(c.why) << "</small></td></tr>";
    }
    h << "</table>";
  }
  h << "<h2>Provenance</h2>" << provenanceTable(p) << htmlFoot();
  return h.str();
}

std::string junitXml(const ConformReport& r) {
  std::ostringstream x;
  std::size_t tests = 0, failures = 0;
  for (const auto& s : r.scenes) {
    tests += std::max<std::size_t>(1, s.levels.size());
    for (const auto& l : s.levels) failures += !l.comparison.pass && l.expected.empty();
    failures += !s.error.empty();
  }
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"lightlab conform\" tests=\""
    << tests << "\" failures=\"" << failures << "\" time=\"" << r.seconds << "\">\n";
  for (const auto& s : r.scenes) {
    if (!s.error.empty()) {
      x << "  <testcase classname=\"" << htmlEscape(s.scene)
        << "\" name=\"run\"><failure message=\"" << htmlEscape(s.error) << "\"/></testcase>\n";
      continue;
    }
    for (const auto& l : s.levels) {
      x << "  <testcase classname=\"" << htmlEscape(s.scene) << "\" name=\"" << htmlEscape(l.level)
        << "\" time=\"" << (l.glSeconds + l.referenceSeconds) << "\">";
      if (!l.comparison.pass && l.expected.empty())
        x << "<failure message=\"" << htmlEscape(l.comparison.verdict) << "\"/>";
      else if (!l.comparison.pass)
        x << "<skipped message=\"known deviation: " << htmlEscape(l.expected) << "\"/>";
      x << "</testcase>\n";
    }
  }
  x << "</testsuite>\n";
  return x.str();
}

}  // namespace lightlab::compare
