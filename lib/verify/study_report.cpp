#include "verify/study_report.h"

#include "compare/format.h"
#include "compare/html.h"
#include "compare/svg.h"
#include "verify/provenance.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace lightlab::verify::study {
namespace {

using compare::ChartSeries;
using compare::formatMs;
using compare::formatNumber;
using compare::htmlEscape;
using compare::htmlHead;
using compare::logLogChart;
using nlohmann::json;

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"};

std::string msCell(double seconds) { return seconds < 0 ? "—" : formatMs(seconds); }

std::string sceneSection(const SceneStudy& st) {
  std::ostringstream h;
  h << "<h3 id='" << htmlEscape(st.name) << "'>" << htmlEscape(st.name) << "</h3><p class=sub>"
    << htmlEscape(st.title) << " — " << st.width << "×" << st.height << ", " << st.triangles
    << " triangles" << (st.phong ? ", Phong shading (GL: probe points)" : "")
    << (st.models ? ", the lecture's models (reference only)" : "") << ". Scene hash " << st.hash
    << ".</p>";
  if (!st.error.empty()) return h.str() + "<p class=fail>" + htmlEscape(st.error) + "</p>";
  h << "<table><tr><th>variant</th><th>max |error|</th><th>mean |error|</th><th>in 8-bit "
       "levels (max)</th><th>pixels</th><th>coverage differs</th><th>context</th><th>first "
       "frame</th><th>median frame</th><th>Pareto</th><th style='text-align:left'>how</th></tr>";
  for (const Variant& v : st.variants) {
    h << "<tr><td style='text-align:left'>" << htmlEscape(v.name) << "</td>";
    if (!v.ran) {
      h << "<td colspan=9 class=text>" << htmlEscape(v.why) << "</td><td></td></tr>";
      continue;
    }
    if (v.truth)
      h << "<td colspan=5>0 by definition: the truth</td>";
    else
      h << "<td>" << formatNumber(v.error.maxAbs) << "</td><td>" << formatNumber(v.error.meanAbs)
        << "</td><td>" << formatNumber(v.error.maxAbs * 255) << "</td><td>" << v.error.pixels
        << "</td><td>" << v.error.coverageDiffers << "</td>";
    h << "<td>" << msCell(v.timing.setup) << "</td><td>" << msCell(v.timing.first) << "</td><td>"
      << msCell(v.timing.median())
      << (v.interpolation > 0 ? " (surface " + formatMs(v.interpolation) + ")" : "") << "</td><td>"
      << (v.pareto ? "●" : "") << "</td><td class=text>"
      << htmlEscape(v.detail + (v.renderer.empty() ? "" : "; " + v.renderer)) << "</td></tr>";
  }
  h << "</table>";
  std::vector<ChartSeries> series;
  int k = 0;
  for (const Variant& v : st.variants) {
    if (!v.ran || v.truth) continue;
    ChartSeries s;
    s.name = v.name;
    s.colour = kColours[k++ % 6];
    s.points.push_back({v.time(), v.error.maxAbs, "",
                        v.name + ": " + formatNumber(v.error.maxAbs) + " in " + formatMs(v.time()),
                        v.pareto});
    series.push_back(s);
  }
  // Exact everywhere: a chart would put every point on one row; say it instead.
  const bool exact = std::all_of(series.begin(), series.end(), [](const ChartSeries& c) {
    return std::all_of(c.points.begin(), c.points.end(), [](const auto& p) { return p.y == 0; });
  });
  if (exact && !series.empty())
    h << "<p class=exact><b>Exact</b>: every variant's max |error| against long double is 0 "
         "on this scene — they differ in run time only (table above); no chart.</p>";
  else
    h << "<div>" << logLogChart(series, "max |error| against long double", 1e-20) << "</div>";
  return h.str();
}

std::string shadingSection(const ShadingStudy& st,
                           const std::array<std::vector<Fastest>, 3>& answers) {
  std::ostringstream h;
  h << "<h2 id=shading>The shading study (7.3): flat, Gouraud, Phong against the exact "
       "sphere</h2>";
  if (!st.error.empty()) return h.str() + "<p class=fail>" + htmlEscape(st.error) + "</p>";
  h << "<p class=sub>" << htmlEscape(st.scene)
    << ". The exact image: each pixel centre's ray hits the true sphere (long double), whose "
       "normal is lit by GL's equation in long double and quantized to 8 bits as llvmpipe "
       "writes RGBA8 ("
    << st.exactPixels
    << " pixels). Errors in 8-bit levels over the RGB of the pixels both cover (the "
       "tessellated silhouette lies inside the sphere: the pixels it misses are counted "
       "apart); <i>away from the silhouette</i>: pixels whose 8 neighbours are covered by "
       "both too. Time: median frame; a GL Phong frame is the reference's per-pixel "
       "interpolation of the surface (shown in brackets) and the probe pass, which draws each "
       "probe twice: lit, and by id to check where it landed. GL's coverage: the buffer is "
       "cleared to alpha 0, the material's alpha is 1.";
  if (!st.glRenderer.empty())
    h << " GL: " << htmlEscape(st.glRenderer) << ", context created in " << formatMs(st.glContext)
      << " (each point creates its own).";
  if (!st.glMissing.empty()) h << " GL: " << htmlEscape(st.glMissing) << ".";
  h << "</p><h3>The answer</h3><ul>";
  for (Metric m : {kInterior, kMean})
    for (const std::string& line : conclusion(st, m, answers[m]))
      h << "<li>" << htmlEscape(line) << "</li>";
  h << "</ul>";
  std::vector<std::string> keys;
  for (const ShadingPoint& p : st.points) {
    const std::string key = p.renderer + " " + p.method;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  for (Metric m : {kInterior, kMean, kMax}) {
    h << "<h3>Which method reaches a given " << kMetricNames[m]
      << " fastest</h3><table><tr><th>levels ≤</th><th style='text-align:left'>fastest</th>";
    for (const auto& k : keys) h << "<th>" << htmlEscape(k) << "</th>";
    h << "</tr>";
    for (const Fastest& f : answers[m]) {
      h << "<tr><td>" << formatNumber(f.threshold) << "</td><td style='text-align:left'>";
      if (f.best)
        h << "<b>" << htmlEscape(f.best->renderer + " " + f.best->method) << "</b> at "
          << f.best->slices << " slices, " << formatMs(f.best->time());
      else
        h << "none";
      h << "</td>";
      for (const auto& k : keys) {
        auto it = f.perSeries.find(k);
        if (it == f.perSeries.end() || !it->second)
          h << "<td>—</td>";
        else
          h << "<td>" << it->second->slices << " sl., " << formatMs(it->second->time()) << "</td>";
      }
      h << "</tr>";
    }
    h << "</table>";
  }
  for (Metric m : {kInterior, kMean, kMax}) {
    std::vector<ChartSeries> series;
    const std::vector<std::string> methods{"flat", "gouraud", "phong"};
    for (const std::string renderer : {"reference float", "GL llvmpipe"})
      for (std::size_t k = 0; k < methods.size(); ++k) {
        ChartSeries c;
        const bool gl = renderer == "GL llvmpipe";
        c.name = std::string(gl ? "GL " : "ref ") + methodName(methods[k]);
        c.colour = kColours[k];
        c.dashed = gl;
        c.line = true;
        for (const ShadingPoint& p : st.points) {
          if (!p.ran || p.renderer != renderer || p.method != methods[k]) continue;
          const double e = p.error[m];
          c.points.push_back({p.time(), e, std::to_string(p.slices),
                              p.renderer + " " + p.method + " " + std::to_string(p.slices) +
                                  " slices: " + formatNumber(e) + " levels in " +
                                  formatMs(p.time()),
                              p.pareto[m]});
        }
        if (!c.points.empty()) series.push_back(c);
      }
    h << "<h3>" << htmlEscape(std::string(kMetricNames[m])) << " against run time</h3><div>"
      << logLogChart(series, std::string(kMetricNames[m]) + " (8-bit levels)", 1e-3) << "</div>";
  }
  h << "<h3>Every point</h3><table><tr><th>renderer</th><th>method</th><th>slices × "
       "stacks</th><th>triangles</th><th>max</th><th>max away from the silhouette</th><th>mean</th>"
       "<th>pixels</th><th>coverage differs</th><th>first frame</th><th>median frame</th>"
       "<th>Pareto (max, interior, mean)</th></tr>";
  for (const ShadingPoint& p : st.points) {
    h << "<tr><td style='text-align:left'>" << htmlEscape(p.renderer) << "</td><td>" << p.method
      << "</td><td>" << p.slices << " × " << p.stacks << "</td><td>" << p.triangles << "</td>";
    if (!p.ran) {
      h << "<td colspan=8 class=text>" << htmlEscape(p.why) << "</td></tr>";
      continue;
    }
    h << "<td>" << formatNumber(p.error[kMax]) << "</td><td>" << formatNumber(p.error[kInterior])
      << "</td><td>" << formatNumber(p.error[kMean]) << "</td><td>" << p.pixels << "</td><td>"
      << p.coverageDiffers << "</td><td>" << formatMs(p.timing.first) << "</td><td>"
      << formatMs(p.timing.median())
      << (p.interpolation > 0 ? " (surface " + formatMs(p.interpolation) + ")" : "")
      << (p.misses ? " (" + std::to_string(p.misses) + " probes missed)" : "") << "</td><td>"
      << (p.pareto[kMax] ? "●" : "·") << (p.pareto[kInterior] ? "●" : "·")
      << (p.pareto[kMean] ? "●" : "·") << "</td></tr>";
  }
  h << "</table>";
  return h.str();
}

}  // namespace

StudyReport makeReport(std::vector<SceneStudy> scenes, std::optional<ShadingStudy> shading,
                       int runs, int threads, double seconds) {
  StudyReport r;
  r.scenes = std::move(scenes);
  r.shading = std::move(shading);
  if (r.shading)
    for (Metric m : {kMax, kInterior, kMean}) r.answers[m] = fastest(*r.shading, m, kThresholds[m]);
  r.runs = runs;
  r.threads = threads;
  r.seconds = seconds;
  if (r.shading) r.renderer = r.shading->glRenderer;
  for (const auto& st : r.scenes)
    for (const auto& v : st.variants)
      if (r.renderer.empty() && v.name == "GL llvmpipe" && !v.renderer.empty())
        r.renderer = v.renderer;
  r.cpu = cpuFeatures();
  r.commit = commit();
  r.version = version();
  const char* lpThreads = std::getenv("LP_NUM_THREADS");
  r.lpNumThreads = lpThreads ? lpThreads : "";
  r.hardwareThreads = std::thread::hardware_concurrency();
  double load[3] = {-1, -1, -1};  // the machine may be shared: timings are as loaded as this
  if (::getloadavg(load, 3) >= 1) r.load = load[0];
  return r;
}

nlohmann::json reportJson(const StudyReport& r) {
  json report{{"provenance",
               {{"gl", r.renderer},
                {"lightlab commit", r.commit},
                {"lightlab version", r.version},
                {"cpu", r.cpu},
                {"hardware threads", r.hardwareThreads},
                {"LP_NUM_THREADS",
                 r.lpNumThreads.empty() ? "unset (llvmpipe uses every core)" : r.lpNumThreads},
                {"reference threads", r.threads},
                {"load average (1 min) at the end", r.load},
                {"runs", r.runs}}},
              {"truth", "the reference in long double on the same inputs (error 0 by definition)"},
              {"seconds", r.seconds}};
  for (const auto& st : r.scenes) report["scenes"].push_back(toJson(st));
  if (r.shading) report["shading"] = toJson(*r.shading);

  return report;
}

std::string reportHtml(const StudyReport& r) {
  std::ostringstream h;
  // Numbers never wrap inside their cells ("1.35e-" / "06"); only the prose cells do.
  h << htmlHead("lightlab study",
                "td{white-space:nowrap}td.text{white-space:normal;text-align:left;"
                "min-width:18em}.exact{color:#1a7f37}\n")
    << "<h1>lightlab study: error against run time</h1>"
    << "<p class=sub>Every renderer and precision against the truth, <b>the reference in long "
       "double</b> on the same inputs (same meshes, same float matrices; its own error is 0 by "
       "definition). Errors are absolute, per channel, over the pixels both cover. Run time: "
       "context creation and the first frame apart, then the median of "
    << r.runs
    << " frames (GL frames include the read-back). Red rings: the Pareto front (no other "
       "variant is both faster and more exact). "
    << htmlEscape(r.renderer.empty() ? std::string("No GL renderer.") : "GL: " + r.renderer)
    << "; CPU " << r.cpu << ", " << r.hardwareThreads << " hardware threads, LP_NUM_THREADS "
    << htmlEscape(r.lpNumThreads.empty() ? "unset" : r.lpNumThreads) << ", reference threads "
    << (r.threads ? std::to_string(r.threads) : std::string("all")) << "; load average "
    << (r.load >= 0 ? formatNumber(r.load) : std::string("unknown"))
    << " at the end (timings are of a machine that busy); commit " << r.commit << "; "
    << formatNumber(r.seconds, 4) << " s in all.</p>";
  if (r.shading) h << shadingSection(*r.shading, r.answers);
  if (!r.scenes.empty()) {
    // The Pareto fronts at a glance: per scene, the variants no other beats in both.
    h << "<h2>Per scene: the Pareto fronts</h2><p class=sub>Each scene's front, fastest first "
         "(median frame, max |error| against long double). The truth itself is not on it (its "
         "error is 0 by definition), nor in the charts.</p><table><tr><th>scene</th>"
         "<th style='text-align:left'>Pareto front</th><th style='text-align:left'>not run"
         "</th></tr>";
    for (const auto& st : r.scenes) {
      std::vector<const Variant*> front;
      std::string notRun;
      for (const Variant& v : st.variants) {
        if (v.ran && v.pareto) front.push_back(&v);
        if (!v.ran) notRun += (notRun.empty() ? "" : "; ") + v.name;
      }
      std::sort(front.begin(), front.end(),
                [](const Variant* x, const Variant* y) { return x->time() < y->time(); });
      h << "<tr><td style='text-align:left'><a href='#" << htmlEscape(st.name) << "'>"
        << htmlEscape(st.name) << "</a></td><td class=text>";
      for (std::size_t k = 0; k < front.size(); ++k)
        h << (k ? " → " : "") << htmlEscape(front[k]->name) << " (" << formatMs(front[k]->time())
          << ", " << formatNumber(front[k]->error.maxAbs) << ")";
      h << "</td><td class=text>" << htmlEscape(notRun) << "</td></tr>";
    }
    h << "</table><h2>Per scene</h2><p>";
    for (const auto& st : r.scenes)
      h << "<a href='#" << htmlEscape(st.name) << "'>" << htmlEscape(st.name) << "</a> ";
    h << "</p>";
    for (const auto& st : r.scenes) h << sceneSection(st);
  }
  h << compare::htmlFoot();
  return h.str();
}

}  // namespace lightlab::verify::study
