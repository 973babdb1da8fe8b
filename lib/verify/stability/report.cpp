#include "verify/stability/report.h"

#include "compare/expected.h"
#include "compare/format.h"
#include "compare/html.h"

#include "scene/write.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lightlab::verify::stability {

bool parseExpectedStability(const std::string& text, const std::string& fileName,
                            std::vector<ExpectedDeviation>& out, std::string& error) {
  std::vector<std::vector<std::string>> rows;
  if (!compare::parseDeviationList(text, fileName, {"case", "what", "why", "reproduction"}, rows,
                                   error))
    return false;
  for (auto& r : rows) out.push_back({r[0], r[1], r[2], r[3]});
  return true;
}

std::string formatNumber(double v, int digits) { return compare::formatScientific(v, digits); }

namespace {

std::string fmt9(long double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9Lg", v);
  return buffer;
}

std::string pad(const std::string& s, std::size_t width) {
  // Width in characters (the names are ASCII except ^, which is ASCII too).
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string errorCell(const RendererSummary& s) {
  if (!s.run) return "-";
  return formatNumber(s.maxError);
}

nlohmann::json rgbaJson(const RgbaL& v) {
  nlohmann::json a = nlohmann::json::array();
  for (long double x : v) a.push_back(compare::jsonNumber(double(x)));
  return a;
}
template <class A>
nlohmann::json arrayJson(const A& v) {
  nlohmann::json a = nlohmann::json::array();
  for (auto x : v) a.push_back(compare::jsonNumber(double(x)));
  return a;
}

}  // namespace

std::string rgbaText(const RgbaL& v) {
  return fmt9(v[0]) + " " + fmt9(v[1]) + " " + fmt9(v[2]) + " " + fmt9(v[3]);
}

std::string tableHeader() {
  return pad("family", 8) + pad("case", 38) + pad("condition", 10) + pad("bound", 10) +
         pad("llvm-fb", 10) + pad("llvm-pt", 10) + pad("llvm-tri", 10) + pad("soft-pt", 10) +
         pad("soft-tri", 10) + pad("ref-f32", 10) + pad("ref-f64", 10) + "verdict";
}

std::string tableLine(const CaseResult& r) {
  const auto& s = r.renderers;
  std::string line = pad(familyName(r.c->family), 8) + pad(r.c->name, 38) +
                     pad(formatNumber(r.condition), 10) + pad(formatNumber(r.glBound), 10);
  for (const RendererSummary& x : s) line += pad(errorCell(x), 10);
  return line + verdictName(r.verdict);
}

nlohmann::json reportJson(const ReportInput& in) {
  nlohmann::json j;
  j["provenance"] = in.provenance;
  j["seed"] = in.seed;
  j["seconds"] = in.seconds;
  j["expected_file"] = in.expectedFile;
  std::map<std::string, int> counts;
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseResult& r : in.results) {
    const Case& c = *r.c;
    ++counts[verdictName(r.verdict)];
    nlohmann::json k;
    k["name"] = c.name;
    k["family"] = familyName(c.family);
    k["what"] = c.what;
    k["specification"] = c.spec;
    if (!c.undefinedWhy.empty()) k["undefined_why"] = c.undefinedWhy;
    k["key"] = keyFeatures(c.scene.key(0));
    k["condition"] = compare::jsonNumber(r.condition);
    k["bound_gl"] = compare::jsonNumber(r.glBound);
    k["bound_float"] = compare::jsonNumber(r.floatBound);
    k["deciding_probe"] = r.decidingProbe;
    nlohmann::json errors, ratios;
    for (std::size_t i = 0; i < kRenderers; ++i) {
      const RendererSummary& s = r.renderers[i];
      if (!s.run) continue;
      errors[rendererName(Renderer(i))] = compare::jsonNumber(s.maxError);
      ratios[rendererName(Renderer(i))] = compare::jsonNumber(s.maxRatio);
    }
    k["errors"] = errors;
    k["error_over_bound"] = ratios;
    k["verdict"] = verdictName(r.verdict);
    k["why"] = r.why;
    k["notes"] = r.notes;
    k["bound_violations"] = r.boundViolations;
    nlohmann::json findings = nlohmann::json::array();
    for (std::size_t i = 0; i < r.findings.size() && i < 64; ++i) {
      const Finding& f = r.findings[i];
      findings.push_back({{"renderer", rendererName(f.renderer)},
                          {"probe", f.probe},
                          {"channel", f.channel},
                          {"value", compare::jsonNumber(f.value)},
                          {"truth", compare::jsonNumber(f.truth)},
                          {"error", compare::jsonNumber(f.error)},
                          {"bound", compare::jsonNumber(f.bound)},
                          {"verdict", verdictName(f.verdict)}});
    }
    k["findings"] = findings;
    k["findings_total"] = r.findings.size();
    nlohmann::json probes = nlohmann::json::array();
    for (std::size_t i = 0; i < c.probes.size() && i < r.evaluation.probes.size(); ++i) {
      const Probe& p = c.probes[i];
      const ProbeEvaluation& pe = r.evaluation.probes[i];
      nlohmann::json q;
      q["label"] = p.label;
      q["position"] = arrayJson(std::array<float, 3>{p.position.x, p.position.y, p.position.z});
      q["normal"] = arrayJson(std::array<float, 3>{p.normal.x, p.normal.y, p.normal.z});
      q["back"] = p.back;
      q["condition"] = compare::jsonNumber(pe.condition);
      q["truth_probe"] = rgbaJson(pe.probe.truth);
      q["bound_gl_probe"] = rgbaJson(pe.probe.glBound);
      q["bound_float"] = rgbaJson(pe.probe.floatBound);
      q["truth_feedback"] = rgbaJson(pe.feedback.truth);
      q["bound_gl_feedback"] = rgbaJson(pe.feedback.glBound);
      q["unstable"] = pe.probe.unstable;
      q["unbounded"] = pe.probe.unbounded;
      q["reference_float"] = arrayJson(pe.referenceFloat);
      q["reference_double"] = arrayJson(pe.referenceDouble);
      auto gl = [&](const std::optional<GlCaseRun>& run, int level) -> nlohmann::json {
        if (!run) return nullptr;
        const auto& v = level == 0 ? run->feedback : level == 1 ? run->probe : run->raster;
        if (i >= v.size()) return nullptr;
        if (!v[i].present) return "absent";
        return arrayJson(v[i].color);
      };
      q["llvmpipe_feedback"] = gl(r.llvmpipe, 0);
      q["llvmpipe_probe"] = gl(r.llvmpipe, 1);
      q["llvmpipe_raster"] = gl(r.llvmpipe, 2);
      q["softpipe_probe"] = gl(r.softpipe, 1);
      q["softpipe_raster"] = gl(r.softpipe, 2);
      probes.push_back(q);
    }
    k["probes"] = probes;
    for (const ReproductionFiles& f : in.reproductions) {
      if (f.caseName != c.name) continue;
      k["reproduction"] = {{"dir", f.dir},
                           {"scene", f.scene},
                           {"program", f.program},
                           {"readme", f.readme},
                           {"driver", f.driver},
                           {"verified", f.verified},
                           {"gl_picture", f.glPicture},
                           {"reference_picture", f.referencePicture}};
    }
    k["expected"] = isListed(in.expected, c.name);
    cases.push_back(k);
  }
  j["cases"] = cases;
  j["summary"] = counts;
  return j;
}

namespace {

// GL's value at a finding, in words: "the green channel at probe 2 (label): the specification's
// value 0.25 (allowance ± 1e-05), llvmpipe-probe gave 0.5 — 2.5e+04 times the allowance off".
std::string findingInWords(const Case& c, const Finding& f) {
  std::ostringstream o;
  o << "the " << channelName(f.channel) << " channel at probe " << f.probe;
  if (f.probe < c.probes.size() && !c.probes[f.probe].label.empty())
    o << " (" << c.probes[f.probe].label << ")";
  o << ": the specification's value " << fmt9(f.truth) << " (allowance ± " << formatNumber(f.bound)
    << "), GL " << rendererName(f.renderer) << " gave " << fmt9(f.value);
  if (f.bound > 0) o << " — " << formatNumber(f.error / f.bound) << " times the allowance off";
  return o.str();
}

// The environment as a table of its top-level keys (a nested value as indented JSON).
std::string environmentTable(const nlohmann::json& provenance) {
  std::ostringstream o;
  if (!provenance.is_object() || provenance.empty())
    return "<pre>" + compare::htmlEscape(provenance.dump(2)) + "</pre>";
  o << "<table class=prov>";
  for (const auto& [key, value] : provenance.items()) {
    o << "<tr><th>" << compare::htmlEscape(key) << "</th><td>";
    if (value.is_string())
      o << compare::htmlEscape(value.get<std::string>());
    else if (value.is_primitive())
      o << compare::htmlEscape(value.dump());
    else
      o << "<pre>" << compare::htmlEscape(value.dump(2)) << "</pre>";
    o << "</td></tr>";
  }
  o << "</table>";
  return o.str();
}

}  // namespace

std::string reportHtml(const ReportInput& in) {
  std::ostringstream o;
  o << compare::htmlHead(
           "lightlab stability",
           "body{max-width:1400px}table{font-size:13px}td,th{text-align:left}"
           "td.n{text-align:right;font-family:monospace}tr.deviation{background:#fdd}"
           "tr.undefined{background:#eef}tr.refused{background:#efe}tr.ok{background:#fff}"
           "code,pre{font-size:12px}details{margin:.4em 0}h3{margin-bottom:.2em}"
           ".found{max-width:70em}.found li{margin:.3em 0}.new{color:#cf222e;font-weight:bold}"
           "figure.repro{display:inline-block;margin:.3em 1em 0 0;vertical-align:top}"
           "figure.repro img{width:256px;height:256px;image-rendering:pixelated}"
           "figure.repro figcaption{font-size:12px}\n")
    << "<h1>lightlab stability</h1>\n";

  // What was found, first, in plain words.
  const SuiteTally tally = tallySuite(in.results, in.expected);
  auto count = [&](const char* verdict) {
    const auto it = tally.counts.find(verdict);
    return it == tally.counts.end() ? 0 : it->second;
  };
  const int deviations = count("deviation");
  o << "<h2>What was found</h2>\n<p class=found>" << in.results.size()
    << " cases of GL's lighting at the edges of its ranges, each against the specification's "
       "value (the reference in __float128) and the accuracy it allows. <b>"
    << count("ok") << "</b> within the allowance; <b>" << deviations
    << "</b> where GL is outside it";
  if (deviations)
    o << " (" << deviations - tally.unexpected << " known, "
      << (tally.unexpected ? "<span class=new>" : "") << tally.unexpected << " new"
      << (tally.unexpected ? "</span>" : "") << ")";
  o << "; " << count("undefined") << " where the specification leaves the result undefined; "
    << count("refused") << " refused with GL_INVALID_VALUE, as required.";
  if (tally.violations)
    o << " <span class=new>" << tally.violations
      << " times the reference's own float or double error exceeded its bound: the analysis is "
         "wrong there.</span>";
  if (!tally.noLongerHappen.empty()) {
    o << " Listed as known but no longer deviations:";
    for (const std::string& n : tally.noLongerHappen) o << " " << compare::htmlEscape(n);
    o << ".";
  }
  o << "</p>\n";
  bool any = false;
  for (const CaseResult& r : in.results) {
    if (r.verdict != Verdict::Deviation) continue;
    if (!any) o << "<h2>The deviations</h2>\n";
    any = true;
    const Case& c = *r.c;
    const bool listed = isListed(in.expected, c.name);
    o << "<h3 id=\"found-" << compare::htmlEscape(c.name) << "\">" << compare::htmlEscape(c.name)
      << (listed ? " <small>(known)</small>" : " <small class=new>(new)</small>")
      << "</h3><ul class=found><li><b>What:</b> " << compare::htmlEscape(c.what) << "</li>";
    const std::optional<ReproductionPlan> plan = planReproduction(r);
    if (plan && plan->deciding)
      o << "<li><b>Found:</b> " << compare::htmlEscape(findingInWords(c, *plan->deciding))
        << ".</li>";
    o << "<li><b>Why it is a deviation:</b> " << compare::htmlEscape(r.why) << "</li>";
    if (!c.spec.empty())
      o << "<li><b>Specification:</b> " << compare::htmlEscape(c.spec) << "</li>";
    if (listed)
      for (const ExpectedDeviation& e : in.expected)
        if (e.caseName == c.name)
          o << "<li><b>Known:</b> " << compare::htmlEscape(e.what) << " — "
            << compare::htmlEscape(e.why) << "</li>";
    bool reproduced = false;
    for (const ReproductionFiles& f : in.reproductions) {
      if (f.caseName != c.name) continue;
      reproduced = true;
      o << "<li><b>Reproduction</b> (" << compare::htmlEscape(f.driver) << "): <a href=\""
        << compare::htmlEscape(f.dir + "/" + f.scene) << "\">scene</a>, <a href=\""
        << compare::htmlEscape(f.dir + "/" + f.program) << "\">C program</a>, <a href=\""
        << compare::htmlEscape(f.dir + "/" + f.readme) << "\">README</a>. "
        << compare::htmlEscape(f.verified) << "</li>";
      if (!f.glPicture.empty() || !f.referencePicture.empty()) {
        o << "<li><b>The picture</b> (the reproduction's scene, 4× enlarged):";
        for (const auto* p : {&f.glPicture, &f.referencePicture}) {
          if (p->empty()) continue;
          const std::string who = p == &f.glPicture
                                      ? "GL " + f.driver
                                      : std::string("the reference (the specification)");
          o << " <figure class=\"repro\"><img src=\"" << compare::htmlEscape(f.dir + "/" + *p)
            << "\" alt=\"" << compare::htmlEscape(who) << "\"><figcaption>"
            << compare::htmlEscape(who) << "</figcaption></figure>";
        }
        o << "</li>";
      }
    }
    if (!reproduced) o << "<li><b>Reproduction:</b> none written.</li>";
    o << "<li><a href=\"#" << compare::htmlEscape(c.name) << "\">every value of the case</a></li>"
      << "</ul>\n";
  }
  if (!any) o << "<p>No deviations.</p>\n";

  o << "<h2>Every case</h2>\n<p>Truth: the reference in __float128 on GL's inputs. Bound: the "
       "specification's accuracy (10<sup>-5</sup> per operation, §2.1.1) carried through each "
       "term's condition number (docs/error-bounds.md); condition κ = float bound / "
       "2<sup>-24</sup>. Verdicts: <b>ok</b> within the allowance, <b>deviation</b> GL outside "
       "it, <b>undefined</b> the specification leaves the result undefined, <b>refused</b> "
       "GL_INVALID_VALUE as required. Seed "
    << in.seed << ", " << in.results.size() << " cases, " << formatNumber(in.seconds)
    << " s. Known deviations: " << compare::htmlEscape(in.expectedFile) << ".</p>\n";
  o << "<table><tr><th>family</th><th>case</th><th>condition κ</th><th>GL bound</th>"
       "<th>llvmpipe feedback</th><th>llvmpipe probe</th><th>llvmpipe triangle</th>"
       "<th>softpipe probe</th><th>softpipe triangle</th><th>reference float</th>"
       "<th>reference double</th><th>GL error / bound</th><th>verdict</th></tr>\n";
  for (const CaseResult& r : in.results) {
    o << "<tr class=\"" << verdictName(r.verdict) << "\"><td>" << familyName(r.c->family)
      << "</td><td><a href=\"#" << compare::htmlEscape(r.c->name) << "\">"
      << compare::htmlEscape(r.c->name) << "</a></td>"
      << "<td class=n>" << formatNumber(r.condition) << "</td><td class=n>"
      << formatNumber(r.glBound) << "</td>";
    double ratio = 0;
    for (std::size_t i = 0; i < kRenderers; ++i) {
      o << "<td class=n>" << errorCell(r.renderers[i]) << "</td>";
      if (isGl(Renderer(i)) && r.renderers[i].run) ratio = std::max(ratio, r.renderers[i].maxRatio);
    }
    o << "<td class=n>" << formatNumber(ratio) << "</td><td>" << verdictName(r.verdict)
      << "</td></tr>\n";
  }
  o << "</table>\n";

  o << "<h2>Cases</h2>\n";
  for (const CaseResult& r : in.results) {
    const Case& c = *r.c;
    o << "<details id=\"" << compare::htmlEscape(c.name) << "\""
      << (r.verdict == Verdict::Deviation ? " open" : "") << "><summary><b>"
      << compare::htmlEscape(c.name) << "</b> — " << verdictName(r.verdict) << ": "
      << compare::htmlEscape(r.why) << "</summary>\n<p>" << compare::htmlEscape(c.what)
      << "<br>Specification: " << compare::htmlEscape(c.spec) << "</p>\n";
    for (const std::string& n : r.notes) o << "<p>" << compare::htmlEscape(n) << "</p>\n";
    for (const std::string& b : r.boundViolations)
      o << "<p><b>bound violated:</b> " << compare::htmlEscape(b) << "</p>\n";
    if (!r.findings.empty()) {
      o << "<table><tr><th>renderer</th><th>probe</th><th>channel</th><th>GL</th><th>truth</th>"
           "<th>error</th><th>allowance</th><th>verdict</th></tr>\n";
      for (std::size_t i = 0; i < r.findings.size() && i < 24; ++i) {
        const Finding& f = r.findings[i];
        o << "<tr><td>" << rendererName(f.renderer) << "</td><td>" << f.probe << " "
          << compare::htmlEscape(c.probes[f.probe].label) << "</td><td>" << f.channel
          << "</td><td class=n>" << fmt9(f.value) << "</td><td class=n>" << fmt9(f.truth)
          << "</td><td class=n>" << formatNumber(f.error) << "</td><td class=n>"
          << formatNumber(f.bound) << "</td><td>" << verdictName(f.verdict) << "</td></tr>\n";
      }
      o << "</table>" << (r.findings.size() > 24 ? "<p>(first 24 shown; all in the JSON)</p>" : "");
    }
    o << "<table><tr><th>probe</th><th>κ</th><th>truth (probe level)</th><th>GL allowance</th>"
         "<th>llvmpipe feedback</th><th>llvmpipe probe</th><th>llvmpipe triangle</th>"
         "<th>softpipe probe</th><th>softpipe triangle</th></tr>\n";
    for (std::size_t i = 0; i < c.probes.size() && i < r.evaluation.probes.size(); ++i) {
      const ProbeEvaluation& pe = r.evaluation.probes[i];
      auto gl = [&](const std::optional<GlCaseRun>& run, int level) {
        if (!run) return std::string("-");
        const auto& v = level == 0 ? run->feedback : level == 1 ? run->probe : run->raster;
        if (i >= v.size()) return std::string("-");
        if (!v[i].present) return std::string("absent");
        RgbaL x{v[i].color[0], v[i].color[1], v[i].color[2], v[i].color[3]};
        return rgbaText(x);
      };
      RgbaL bound = pe.probe.glBound;
      o << "<tr><td>" << i << " " << compare::htmlEscape(c.probes[i].label)
        << (pe.probe.unstable ? " (unstable)" : "") << "</td><td class=n>"
        << formatNumber(pe.condition) << "</td><td class=n>" << rgbaText(pe.probe.truth)
        << "</td><td class=n>" << formatNumber(double(bound[0])) << " "
        << formatNumber(double(bound[1])) << " " << formatNumber(double(bound[2])) << "</td>";
      for (const auto& [run, level] :
           {std::pair{&r.llvmpipe, 0}, std::pair{&r.llvmpipe, 1}, std::pair{&r.llvmpipe, 2},
            std::pair{&r.softpipe, 1}, std::pair{&r.softpipe, 2}})
        o << "<td class=n>" << gl(*run, level) << "</td>";
      o << "</tr>\n";
    }
    o << "</table></details>\n";
  }
  o << "<h2>The environment</h2>\n" << environmentTable(in.provenance) << "\n";
  o << compare::htmlFoot();
  return o.str();
}

std::string sceneToml(const Case& c, std::size_t probe, const std::string& comment) {
  const scene::Scene& s = c.refusal ? c.refusal->invalid : c.scene;
  // The case's light model, normalization, lights and first object's materials on a sphere at
  // the origin, 64×64 under the default camera (scene/write.h writes it); the probe goes in the
  // header.
  scene::Scene repro;
  repro.info.title = "stability case " + c.name;
  repro.info.notice = c.what;
  repro.image.width = repro.image.height = 64;
  repro.model = s.model;
  repro.render.normalize = s.render.normalize;
  repro.lights = s.lights;
  const scene::Object& obj = s.objects.at(0);
  scene::Object sphere;
  sphere.front = obj.front;
  sphere.back = obj.back;
  repro.objects.push_back(sphere);
  const Probe& p = c.probes.at(probe);
  return scene::writeScene(
      repro, comment + "\nThe probe: eye-space position " + scene::writeVector(p.position) +
                 ", normal " + scene::writeVector(p.normal) + (p.back ? " (back face)" : "") +
                 "; the sphere shows the same state.");
}

bool isListed(const std::vector<ExpectedDeviation>& expected, const std::string& caseName) {
  for (const ExpectedDeviation& e : expected)
    if (e.caseName == caseName) return true;
  return false;
}

SuiteTally tallySuite(const std::vector<CaseResult>& results,
                      const std::vector<ExpectedDeviation>& expected) {
  SuiteTally t;
  for (const CaseResult& r : results) {
    ++t.counts[verdictName(r.verdict)];
    t.violations += int(r.boundViolations.size());
    if (r.verdict == Verdict::Deviation && !isListed(expected, r.c->name)) ++t.unexpected;
  }
  for (const ExpectedDeviation& e : expected) {
    bool found = false, present = false;
    for (const CaseResult& r : results) {
      if (r.c->name != e.caseName) continue;
      present = true;
      found = r.verdict == Verdict::Deviation;
    }
    if (present && !found) t.noLongerHappen.push_back(e.caseName);
  }
  return t;
}

std::string channelName(int k) {
  static const char* names[] = {"red", "green", "blue", "alpha"};
  return k >= 0 && k < 4 ? names[k] : "colour";
}

std::optional<ReproductionPlan> planReproduction(const CaseResult& r) {
  std::optional<std::size_t> probe;
  std::string driver = "llvmpipe";
  const Finding* deciding = nullptr;
  bool useRaster = false;
  const Case& c = *r.c;
  auto isRaster = [](Renderer x) {
    return x == Renderer::LlvmpipeRaster || x == Renderer::SoftpipeRaster;
  };
  // A triangle first (the plainest program: no id pass), then a probe point or feedback.
  auto pick = [&](bool raster) -> const Finding* {
    for (const Finding& f : r.findings)
      if (f.verdict == Verdict::Deviation && isGl(f.renderer) && f.channel >= 0 &&
          isRaster(f.renderer) == raster)
        return &f;
    return nullptr;
  };
  deciding = pick(true);
  if (!deciding) deciding = pick(false);
  if (deciding) {
    probe = deciding->probe;
    useRaster = isRaster(deciding->renderer);
    driver = deciding->renderer == Renderer::SoftpipeProbe ||
                     deciding->renderer == Renderer::SoftpipeRaster
                 ? "softpipe"
                 : "llvmpipe";
  }
  if (!probe) {
    if (c.probes.empty()) return std::nullopt;
    probe = 0;  // a refusal, a crash or a GL error: the first probe shows it
    if (r.softpipe && !r.llvmpipe) driver = "softpipe";
    if (r.llvmpipe && r.softpipe && r.why.rfind("softpipe", 0) == 0) driver = "softpipe";
  }
  return ReproductionPlan{*probe, driver, useRaster, deciding};
}

std::string reproductionExpected(const CaseResult& r, std::size_t probe) {
  const ProbeEvaluation& pe = r.evaluation.probes.at(probe);
  return "r g b a = " + rgbaText(pe.probe.truth) + " (allowance " +
         formatNumber(double(pe.probe.glBound[0])) + " " +
         formatNumber(double(pe.probe.glBound[1])) + " " +
         formatNumber(double(pe.probe.glBound[2])) + ")";
}

std::string reproductionReadme(const CaseResult& r, const ReproductionPlan& plan,
                               const std::string& childOutput, const std::string& verified) {
  const Case& c = *r.c;
  const std::size_t probe = plan.probe;
  const Finding* deciding = plan.deciding;
  const std::string& driver = plan.driver;
  const ProbeEvaluation& pe = r.evaluation.probes.at(probe);
  std::ostringstream readme;
  readme << "lightlab stability: case " << c.name << " (" << familyName(c.family) << ")\n\n"
         << c.what << "\nSpecification: " << c.spec << "\n\nVerdict: deviation. " << r.why
         << "\n\n";
  const Probe& p = c.probes.at(probe);
  readme << "Probe " << probe << " (" << p.label << "): eye-space position (" << p.position.x
         << ", " << p.position.y << ", " << p.position.z << "), normal (" << p.normal.x << ", "
         << p.normal.y << ", " << p.normal.z << ")" << (p.back ? ", back face" : "") << "\n";
  readme << "The specification's value (the reference in __float128):\n  "
         << rgbaText(pe.probe.truth)
         << "\nIts allowance (10^-5 per operation through the condition numbers):\n  "
         << formatNumber(double(pe.probe.glBound[0])) << " "
         << formatNumber(double(pe.probe.glBound[1])) << " "
         << formatNumber(double(pe.probe.glBound[2])) << " "
         << formatNumber(double(pe.probe.glBound[3])) << "\n";
  if (deciding)
    readme << "GL (" << rendererName(deciding->renderer) << "), " << channelName(deciding->channel)
           << ": " << deciding->value << " against " << deciding->truth << ": error "
           << formatNumber(deciding->error) << " > allowance " << formatNumber(deciding->bound)
           << "\n";
  readme
      << "\nFiles:\n  scene.toml  the case's state as a scene (lights in eye space; the probe in "
         "a comment)\n  repro.c     the genuine GL calls lightlab issued for this probe, on a "
         "fresh OSMesa context, 1x1 float buffer; it prints the pixel\n\n"
      << "Build and run:\n  cc repro.c -o repro -lOSMesa -lm && GALLIUM_DRIVER=" << driver
      << " ./repro out.ppm out.pfm\n\nChild output when it was recorded:\n  " << childOutput;

  readme << "\nVerified here: " << verified << "\n";
  return readme.str();
}

}  // namespace lightlab::verify::stability
