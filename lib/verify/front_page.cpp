#include "verify/front_page.h"

#include "compare/format.h"
#include "compare/html.h"
#include "verify/outcome.h"
#include "verify/provenance.h"

#include <cstring>
#include <fstream>
#include <sstream>

namespace lightlab::verify::report {

namespace fs = std::filesystem;
using compare::formatNumber;
using compare::formatSeconds;
using compare::htmlEscape;
using nlohmann::json;

// The stage's outcome in a few words, for stderr and the page.
std::string outcome(const Stage& st) {
  if (st.skipped) return "skipped";
  if (!st.started) return "not run: " + st.startError;
  if (st.signal)
    return "killed by signal " + std::to_string(st.signal) + " (" + strsignal(st.signal) + ")";
  switch (st.exitCode) {
    case kExitOk:
      return "ok";
    case kExitFailed:
      return "FAILED (exit 1: a failure or an unexpected deviation)";
    case kExitBadInput:
      return "FAILED (exit 2: bad input)";
    case kExitEnvironment:
      return "FAILED (exit 3: environment, e.g. no GL context)";
  }
  return "FAILED (exit " + std::to_string(st.exitCode) + ")";
}

std::optional<fs::file_time_type> modified(const fs::path& p) {
  std::error_code ec;
  const auto t = fs::last_write_time(p, ec);
  if (ec) return std::nullopt;
  return t;
}

// --- what each JSON says ---------------------------------------------------------------------

namespace {

// A member by reference (value() would copy a whole subtree), null when absent: a null iterates
// as empty, so a JSON without the key reads as one without entries.
const json& member(const json& j, const char* key) {
  static const json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

}  // namespace

ConformSummary conformSummary(const json& j) {
  ConformSummary s;
  const json& sum = member(j, "summary");
  s.scenes = sum.value("scenes", 0);
  s.pass = sum.value("pass", 0);
  s.failExpected = sum.value("fail_expected", 0);
  s.failUnexplained = sum.value("fail_unexplained", 0);
  for (const json& sc : member(j, "scenes")) {
    const std::string name = sc.value("scene", "");
    if (!sc.value("error", "").empty()) {
      s.unexplained.emplace_back(name, "error: " + sc.value("error", ""));
      continue;
    }
    for (const json& l : member(sc, "levels")) {
      const std::string level = l.value("level", "?");
      if (!s.levels.count(level)) s.levelOrder.push_back(level);
      LevelCount& c = s.levels[level];
      if (l.value("pass", false)) {
        ++c.pass;
      } else if (l.contains("expected_deviation")) {
        ++c.expected;
        s.accepted.emplace_back(name, level, l.value("expected_deviation", ""));
      } else {
        ++c.fail;
        s.unexplained.emplace_back(name, level);
      }
    }
  }
  for (const json& x : member(j, "stale_expected"))
    if (x.is_string()) s.stale.push_back(x.get<std::string>());
  return s;
}

StabilitySummary stabilitySummary(const json& j) {
  StabilitySummary s;
  for (const auto& [k, v] : member(j, "summary").items())
    if (v.is_number()) s.counts[k] = v.get<int>();
  s.expectedFile = j.value("expected_file", "");
  for (const json& c : member(j, "cases")) {
    ++s.cases;
    s.violations += int(member(c, "bound_violations").size());
    if (c.value("verdict", "") != "deviation") {
      if (c.value("expected", false)) s.stale.push_back(c.value("name", ""));
      continue;
    }
    StabilityCase d{c.value("name", ""), c.value("why", ""), "", c.value("expected", false)};
    if (const json& r = member(c, "reproduction"); r.is_object()) d.reproDir = r.value("dir", "");
    s.unexpected += !d.expected;
    s.deviations.push_back(d);
  }
  return s;
}

namespace {

// The shading study's answer, for a few error targets (8-bit levels, mean over the pixels):
// the fastest point that reaches each. The study's own page has every target and metric.
const std::vector<double> kMeanTargets{2, 1, 0.5, 0.25};

std::string studySection(const json& j) {
  std::ostringstream h;
  if (j.contains("shading")) {
    const json& sh = j["shading"];
    if (!sh.value("error", "").empty()) {
      h << "<p class=fail>Shading study: " << htmlEscape(sh.value("error", "")) << "</p>";
    } else {
      h << "<p>Shading study (" << htmlEscape(sh.value("scene", ""))
        << "): the fastest way to reach a mean error against the exact sphere "
           "(8-bit levels).</p><table><tr><th>mean error ≤</th><th style='text-align:left'>"
           "fastest</th><th>slices</th><th>median frame</th></tr>";
      for (double t : kMeanTargets) {
        const json* best = nullptr;
        for (const json& p : member(sh, "points")) {
          if (!p.value("ran", false) || p.value("mean_levels", 1e300) > t) continue;
          if (!best || p.value("time_s", 0.0) < best->value("time_s", 0.0)) best = &p;
        }
        h << "<tr><td>" << formatNumber(t) << "</td>";
        if (best)
          h << "<td style='text-align:left'>" << htmlEscape(best->value("renderer", "")) << " "
            << htmlEscape(best->value("method", "")) << "</td><td>" << best->value("slices", 0)
            << "</td><td>" << compare::formatMs(best->value("time_s", 0.0)) << "</td>";
        else
          h << "<td colspan=3 style='text-align:left'>no method reaches it</td>";
        h << "</tr>";
      }
      h << "</table>";
    }
  }
  // Per scene: how often each variant is on the Pareto front (no other is faster and more exact).
  std::map<std::string, int> onFront;
  int scenes = 0;
  std::vector<std::string> errors;
  for (const json& sc : member(j, "scenes")) {
    ++scenes;
    if (!sc.value("error", "").empty())
      errors.push_back(sc.value("scene", "") + ": " + sc.value("error", ""));
    for (const json& v : member(sc, "variants"))
      if (v.value("ran", false) && v.value("pareto", false)) ++onFront[v.value("name", "")];
  }
  if (scenes > 0) {
    std::vector<std::pair<std::string, int>> order(onFront.begin(), onFront.end());
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.second > y.second; });
    h << "<p>Per scene (" << scenes << " scenes): how often each renderer is on the Pareto front "
      << "of error against run time.</p><table><tr><th style='text-align:left'>renderer</th>"
      << "<th>on the front in</th></tr>";
    for (const auto& [name, n] : order)
      h << "<tr><td style='text-align:left'>" << htmlEscape(name) << "</td><td>" << n << " / "
        << scenes << "</td></tr>";
    h << "</table>";
  }
  for (const std::string& e : errors) h << "<p class=fail>" << htmlEscape(e) << "</p>";
  return h.str();
}

}  // namespace

void readStageJson(Stage& st, const fs::path& dir,
                   const std::optional<fs::file_time_type>& jsonBefore,
                   const std::optional<fs::file_time_type>& indexBefore) {
  const auto index = modified(dir / "index.html");
  st.fresh = index && (!indexBefore || *index != *indexBefore);
  if (st.jsonFile.empty()) return;
  const fs::path file = dir / st.jsonFile;
  const auto now = modified(file);
  // A file left by an earlier run must not pass for this run's result.
  if (!now || (jsonBefore && *now == *jsonBefore)) {
    st.dataProblem = (now ? "not rewritten by this run: " : "not written: ") + file.string();
    return;
  }
  std::ifstream in(file, std::ios::binary);
  try {
    st.data = json::parse(in);
    // Read it once here, so that a shape the page does not expect is this stage's problem,
    // said on the page, and not the page's.
    if (st.name == "conform") conformSummary(*st.data);
    if (st.name == "stability") stabilitySummary(*st.data);
    if (st.name == "study") studySection(*st.data);
  } catch (const std::exception& e) {
    st.data.reset();
    st.dataProblem = file.string() + ": " + e.what();
  }
}

namespace {

// --- the page --------------------------------------------------------------------------------

std::string stageHeader(const Stage& st, const std::string& title) {
  std::ostringstream h;
  h << "<h2 id=" << st.name << ">" << htmlEscape(title);
  if (!st.skipped && st.fresh)
    h << " <small>· <a href='" << st.name << "/index.html'>the full report</a></small>";
  h << "</h2>";
  if (st.skipped) return h.str() + "<p class=sub>Skipped (--skip " + st.name + ").</p>";
  const std::string o = outcome(st);
  h << "<p class=" << (st.ok() ? "pass" : "fail") << ">" << htmlEscape(o) << " · "
    << formatSeconds(st.seconds) << "</p>";
  if (!st.dataProblem.empty())
    h << "<p class=fail>No results to show: " << htmlEscape(st.dataProblem) << "</p>";
  if (!st.ok() && !st.stderrTail.empty()) {
    std::string tail = st.stderrTail;
    // Progress and messages end in newlines: keep the last dozen lines.
    std::size_t pos = tail.size(), lines = 0;
    while (pos > 0 && lines < 13) {
      pos = tail.rfind('\n', pos - 1);
      if (pos == std::string::npos) {
        pos = 0;
        break;
      }
      ++lines;
    }
    h << "<pre>" << htmlEscape(tail.substr(pos)) << "</pre>";
  }
  return h.str();
}

}  // namespace

std::string frontPage(const std::vector<Stage>& stages, bool quick, double total,
                      const std::string& date, const std::string& outDir,
                      const std::vector<std::string>& galleryScenes) {
  const Stage& gallery = stages[0];
  const Stage& conform = stages[1];
  const Stage& study = stages[2];
  const Stage& stability = stages[3];
  std::ostringstream h;
  h << compare::htmlHead("lightlab report")
    << "<style>.banner{padding:.6em 1em;border-radius:6px;margin:1em 0;max-width:60em}"
       ".banner.ok{background:#dafbe1}.banner.bad{background:#ffebe9}"
       ".thumbs{display:flex;flex-wrap:wrap;gap:4px}.thumbs img{width:80px;height:80px;"
       "image-rendering:pixelated;background:#000;display:block}"
       "h2 small{font-weight:normal;font-size:60%}</style>"
    << "<h1>lightlab report</h1><p class=sub>Genuine OpenGL fixed-function lighting (OSMesa) "
       "against a CPU reimplementation of the OpenGL 2.1 lighting equation (§2.14.1), pixel by "
       "pixel: the gallery, conformance per scene and level, error against run time, and the "
       "stiff and extreme cases.</p>";

  // The headline: what failed, or that nothing did.
  std::vector<std::string> problems;
  for (const Stage& st : stages)
    if (!st.skipped && !st.ok()) problems.push_back(st.name + ": " + outcome(st));
  std::vector<std::string> skipped;
  for (const Stage& st : stages)
    if (st.skipped) skipped.push_back(st.name);
  h << "<div class='banner " << (problems.empty() ? "ok" : "bad") << "'>";
  if (problems.empty()) {
    h << "<b class=pass>Every stage that ran succeeded; nothing unexpected was found.</b>";
  } else {
    h << "<b class=fail>Something failed:</b><ul>";
    for (const std::string& p : problems) h << "<li>" << htmlEscape(p) << "</li>";
    h << "</ul>";
  }
  if (!skipped.empty()) {
    h << "<p>Skipped:";
    for (const std::string& s : skipped) h << " " << htmlEscape(s);
    h << ".</p>";
  }
  h << "</div>";

  // Conformance.
  h << stageHeader(conform, "Conformance: GL against the reference")
    << "<p class=sub>Each scene rendered by GL and by the reference, compared at each level: "
       "raster (float and 8-bit buffers), vertex (GL's lit vertex colours, feedback mode) and "
       "probe (GL's equation at each pixel, on llvmpipe and softpipe). Only interior pixels "
       "decide, against a tolerance derived from GL's stated accuracy; a failure that the list "
       "of known driver deviations explains is accepted, anything else fails.</p>";
  if (conform.data) {
    const ConformSummary s = conformSummary(*conform.data);
    h << "<p><b><span id=conform-pass>" << s.pass << "</span> of <span id=conform-scenes>"
      << s.scenes << "</span> scenes pass</b> at every level; <span id=conform-expected>"
      << s.failExpected << "</span> fail only where a known deviation explains it (accepted); "
      << "<span id=conform-unexplained class=" << (s.failUnexplained ? "fail" : "pass") << ">"
      << s.failUnexplained << "</span> fail unexplained.</p>";
    h << "<table><tr><th style='text-align:left'>level</th><th>pass</th><th>known deviation</th>"
         "<th>FAIL</th></tr>";
    for (const std::string& l : s.levelOrder) {
      const LevelCount& c = s.levels.at(l);
      h << "<tr><td style='text-align:left'>" << htmlEscape(l) << "</td><td class=pass>" << c.pass
        << "</td><td class=expected>" << c.expected << "</td><td" << (c.fail ? " class=fail" : "")
        << ">" << c.fail << "</td></tr>";
    }
    h << "</table>";
    if (!s.unexplained.empty()) {
      h << "<p class=fail>Unexplained failures:</p><ul>";
      for (const auto& [scene, level] : s.unexplained)
        h << "<li><a href='conform/" << htmlEscape(scene) << "/index.html'>" << htmlEscape(scene)
          << "</a>: " << htmlEscape(level) << "</li>";
      h << "</ul>";
    }
    if (!s.accepted.empty()) {
      h << "<details><summary>Known deviations accepted (" << s.accepted.size()
        << ")</summary><ul>";
      for (const auto& [scene, level, why] : s.accepted)
        h << "<li><a href='conform/" << htmlEscape(scene) << "/index.html'>" << htmlEscape(scene)
          << "</a>, " << htmlEscape(level) << ": " << htmlEscape(why) << "</li>";
      h << "</ul></details>";
    }
    for (const std::string& x : s.stale)
      h << "<p class=expected>Listed as a known deviation but no longer happens: " << htmlEscape(x)
        << "</p>";
  }

  // Stability.
  h << stageHeader(stability, "Stability: the stiff and extreme cases")
    << "<p class=sub>Cases chosen to be hard (grazing light, huge attenuation, exponents at "
       "the edge of GL's range…), GL against the equation in __float128 within the accuracy "
       "the specification allows. <b>ok</b>: within it; <b>deviation</b>: GL outside it (each "
       "with a C program that reproduces it); <b>undefined</b>: the specification leaves the "
       "result open; <b>refused</b>: GL_INVALID_VALUE, as required.</p>";
  if (stability.data) {
    const StabilitySummary s = stabilitySummary(*stability.data);
    h << "<p><b>" << s.cases << " cases:</b>";
    for (const char* v : {"ok", "deviation", "undefined", "refused"})
      h << " <span id=stability-" << v << ">" << (s.counts.count(v) ? s.counts.at(v) : 0)
        << "</span> " << v << ";";
    h << " <span class=" << (s.unexpected ? "fail" : "pass") << ">" << s.unexpected
      << " unexpected deviation(s)</span>";
    if (s.violations) h << "; <span class=fail>" << s.violations << " bound violation(s)</span>";
    h << ". Known deviations from " << htmlEscape(s.expectedFile) << ".</p>";
    if (!s.deviations.empty()) {
      h << "<table><tr><th style='text-align:left'>deviation</th><th>known</th>"
           "<th style='text-align:left'>why</th><th>reproduction</th></tr>";
      for (const StabilityCase& d : s.deviations) {
        h << "<tr><td style='text-align:left'><a href='stability/index.html#" << htmlEscape(d.name)
          << "'>" << htmlEscape(d.name)
          << "</a></td><td class=" << (d.expected ? "expected>known" : "fail>NEW")
          << "</td><td style='text-align:left'>" << htmlEscape(d.why) << "</td><td>";
        if (!d.reproDir.empty())
          h << "<a href='stability/" << htmlEscape(d.reproDir) << "/README.txt'>README</a> · "
            << "<a href='stability/" << htmlEscape(d.reproDir) << "/repro.c'>repro.c</a>";
        h << "</td></tr>";
      }
      h << "</table>";
    }
    for (const std::string& x : s.stale)
      h << "<p class=expected>Listed as a known deviation but no longer happens: " << htmlEscape(x)
        << "</p>";
  }

  // Study.
  h << stageHeader(study, "Study: error against run time")
    << "<p class=sub>What each renderer and precision costs and how far it is from the truth "
       "(the reference in long double), and how finely a sphere must be tessellated for flat, "
       "Gouraud or Phong shading to look right.</p>";
  if (study.data) h << studySection(*study.data);

  // Gallery: no JSON; the images it wrote are the result.
  h << stageHeader(gallery, "Gallery: every scene of the lecture");
  if (gallery.fresh) {
    h << "<div class=thumbs>";
    for (const std::string& name : galleryScenes) {
      std::error_code ec;
      if (!fs::exists(fs::path(outDir) / "gallery" / (name + ".png"), ec)) continue;
      h << "<a href='gallery/index.html#" << htmlEscape(name) << "' title='" << htmlEscape(name)
        << "'><img src='gallery/" << htmlEscape(name) << ".png' alt='" << htmlEscape(name)
        << "' loading=lazy></a>";
    }
    h << "</div>";
  }

  // Provenance.
  std::string renderer, version;
  for (const json* p :
       {conform.data ? &member(*conform.data, "provenance") : nullptr,
        stability.data ? &member(member(member(*stability.data, "provenance"), "gl"), "llvmpipe")
                       : nullptr}) {
    if (!renderer.empty() || !p || !p->is_object()) continue;
    renderer = p->value("GL_RENDERER", "");
    version = p->value("GL_VERSION", "");
  }
  h << "<h2>Provenance</h2><table class=prov><tr><th>lightlab</th><td>" << htmlEscape(versionLine())
    << "</td></tr><tr><th>date</th><td>" << htmlEscape(date)
    << "</td></tr><tr><th>GL_RENDERER</th><td>" << htmlEscape(renderer.empty() ? "—" : renderer)
    << "</td></tr><tr><th>GL_VERSION</th><td>" << htmlEscape(version.empty() ? "—" : version)
    << "</td></tr><tr><th>CPU</th><td>" << htmlEscape(cpuFeatures()) << "</td></tr>"
    << "<tr><th>mode</th><td>" << (quick ? "--quick (small sizes, fewer runs)" : "full")
    << "</td></tr><tr><th>wall time</th><td>" << formatSeconds(total) << "</td></tr></table>";
  h << "<h3>Stages</h3><table><tr><th style='text-align:left'>stage</th><th style='text-align:"
       "left'>command</th><th style='text-align:left'>outcome</th><th>wall time</th>"
       "<th>logs</th></tr>";
  for (const Stage& st : stages) {
    const std::string& cmd = st.command;
    h << "<tr><td style='text-align:left'>" << st.name << "</td><td style='text-align:left'><code>"
      << htmlEscape(st.skipped ? "" : cmd) << "</code></td><td style='text-align:left' class="
      << (st.skipped ? "sub"
          : st.ok()  ? "pass"
                     : "fail")
      << ">" << htmlEscape(outcome(st)) << "</td><td>"
      << (st.started ? formatSeconds(st.seconds) : "") << "</td><td>";
    if (st.started) {
      h << "<a href='" << st.stdoutLog << "'>stdout</a>";
      if (!st.stderrLog.empty()) h << " · <a href='" << st.stderrLog << "'>stderr</a>";
    }
    h << "</td></tr>";
  }
  h << "</table>" << compare::htmlFoot();
  return h.str();
}

}  // namespace lightlab::verify::report
