#include "report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lightlab::app::stability {

bool parseExpectedStability(const std::string& text, const std::string& fileName,
                            std::vector<ExpectedDeviation>& out, std::string& error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    error = fileName + ": " + e.what();
    return false;
  }
  if (!j.is_object() || !j.contains("deviations") || !j["deviations"].is_array()) {
    error = fileName + ": expected {\"deviations\": [...]}";
    return false;
  }
  const auto& list = j["deviations"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& e = list[i];
    ExpectedDeviation d;
    auto field = [&](const char* key, std::string& dst) {
      if (e.is_object() && e.contains(key) && e[key].is_string()) {
        dst = e[key].get<std::string>();
        return true;
      }
      error = fileName + ": deviations[" + std::to_string(i) + "]: missing string '" + key + "'";
      return false;
    };
    if (!field("case", d.caseName) || !field("what", d.what) || !field("why", d.why) ||
        !field("reproduction", d.reproduction))
      return false;
    out.push_back(d);
  }
  return true;
}

std::string formatNumber(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, v);
  return buffer;
}

namespace {

std::string fmt9(long double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9Lg", v);
  return buffer;
}

std::string html(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += ch;
    }
  }
  return o;
}

std::string pad(const std::string& s, std::size_t width) {
  // Width in characters (the names are ASCII except ^, which is ASCII too).
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string errorCell(const RendererSummary& s) {
  if (!s.run) return "-";
  return formatNumber(s.maxError);
}

nlohmann::json numberJson(double v) {
  if (std::isfinite(v)) return v;
  return formatNumber(v);  // JSON has no NaN or infinity: spelled out
}
nlohmann::json rgbaJson(const RgbaL& v) {
  nlohmann::json a = nlohmann::json::array();
  for (long double x : v) a.push_back(numberJson(double(x)));
  return a;
}
template <class A>
nlohmann::json arrayJson(const A& v) {
  nlohmann::json a = nlohmann::json::array();
  for (auto x : v) a.push_back(numberJson(double(x)));
  return a;
}

std::string tomlFloat(float v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[64];
  auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  (void)ec;
  std::string s(text, end);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}
template <int N>
std::string tomlVec(const glm::vec<N, float>& v) {
  std::string s = "[";
  for (int i = 0; i < N; ++i) s += (i ? ", " : "") + tomlFloat(v[i]);
  return s + "]";
}
void tomlMaterial(std::ostringstream& o, const scene::Material& m) {
  o << "ambient = " << tomlVec(m.ambient) << "\n"
    << "diffuse = " << tomlVec(m.diffuse) << "\n"
    << "specular = " << tomlVec(m.specular) << "\n"
    << "emission = " << tomlVec(m.emission) << "\n"
    << "shininess = " << tomlFloat(m.shininess) << "\n";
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
    k["condition"] = numberJson(r.condition);
    k["bound_gl"] = numberJson(r.glBound);
    k["bound_float"] = numberJson(r.floatBound);
    k["deciding_probe"] = r.decidingProbe;
    nlohmann::json errors, ratios;
    for (std::size_t i = 0; i < kRenderers; ++i) {
      const RendererSummary& s = r.renderers[i];
      if (!s.run) continue;
      errors[rendererName(Renderer(i))] = numberJson(s.maxError);
      ratios[rendererName(Renderer(i))] = numberJson(s.maxRatio);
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
                          {"value", numberJson(f.value)},
                          {"truth", numberJson(f.truth)},
                          {"error", numberJson(f.error)},
                          {"bound", numberJson(f.bound)},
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
      q["condition"] = numberJson(pe.condition);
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
      k["reproduction"] = {{"dir", f.dir},       {"scene", f.scene},   {"program", f.program},
                           {"readme", f.readme}, {"driver", f.driver}, {"verified", f.verified}};
    }
    bool listed = false;
    for (const ExpectedDeviation& e : in.expected) listed = listed || e.caseName == c.name;
    k["expected"] = listed;
    cases.push_back(k);
  }
  j["cases"] = cases;
  j["summary"] = counts;
  return j;
}

std::string reportHtml(const ReportInput& in) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>lightlab stability</title><style>\n"
    << "body{font-family:system-ui,sans-serif;margin:1.5em;max-width:1400px}"
    << "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}"
    << "td.n{text-align:right;font-family:monospace}tr.deviation{background:#fdd}"
    << "tr.undefined{background:#eef}tr.refused{background:#efe}tr.ok{background:#fff}"
    << "code,pre{font-size:12px}details{margin:.4em 0}h3{margin-bottom:.2em}\n"
    << "</style></head><body>\n<h1>lightlab stability</h1>\n";
  o << "<p>Truth: the reference in __float128 on GL's inputs. Bound: the specification's "
       "accuracy (10<sup>-5</sup> per operation, §2.1.1) carried through each term's condition "
       "number (docs/error-bounds.md); condition κ = float bound / 2<sup>-24</sup>. Verdicts: "
       "<b>ok</b> within the allowance, <b>deviation</b> GL outside it, <b>undefined</b> the "
       "specification leaves the result undefined, <b>refused</b> GL_INVALID_VALUE as "
       "required.</p>\n";
  o << "<p>Seed " << in.seed << ", " << in.results.size() << " cases, " << formatNumber(in.seconds)
    << " s. Known deviations: " << html(in.expectedFile) << ".</p>\n";
  o << "<pre>" << html(in.provenance.dump(2)) << "</pre>\n";
  o << "<table><tr><th>family</th><th>case</th><th>condition κ</th><th>GL bound</th>"
       "<th>llvmpipe feedback</th><th>llvmpipe probe</th><th>llvmpipe triangle</th>"
       "<th>softpipe probe</th><th>softpipe triangle</th><th>reference float</th>"
       "<th>reference double</th><th>GL error / bound</th><th>verdict</th></tr>\n";
  for (const CaseResult& r : in.results) {
    o << "<tr class=\"" << verdictName(r.verdict) << "\"><td>" << familyName(r.c->family)
      << "</td><td><a href=\"#" << html(r.c->name) << "\">" << html(r.c->name) << "</a></td>"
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

  o << "<h2>Deviations and their reproductions</h2>\n";
  bool any = false;
  for (const CaseResult& r : in.results) {
    if (r.verdict != Verdict::Deviation) continue;
    any = true;
    o << "<h3>" << html(r.c->name) << "</h3><p>" << html(r.why) << "</p>";
    for (const ReproductionFiles& f : in.reproductions) {
      if (f.caseName != r.c->name) continue;
      o << "<p>Reproduction (" << html(f.driver) << "): <a href=\"" << html(f.dir + "/" + f.scene)
        << "\">scene</a>, <a href=\"" << html(f.dir + "/" + f.program)
        << "\">C program</a>, <a href=\"" << html(f.dir + "/" + f.readme) << "\">README</a>. "
        << html(f.verified) << "</p>";
    }
  }
  if (!any) o << "<p>None.</p>\n";

  o << "<h2>Cases</h2>\n";
  for (const CaseResult& r : in.results) {
    const Case& c = *r.c;
    o << "<details id=\"" << html(c.name) << "\""
      << (r.verdict == Verdict::Deviation ? " open" : "") << "><summary><b>" << html(c.name)
      << "</b> — " << verdictName(r.verdict) << ": " << html(r.why) << "</summary>\n<p>"
      << html(c.what) << "<br>Specification: " << html(c.spec) << "</p>\n";
    for (const std::string& n : r.notes) o << "<p>" << html(n) << "</p>\n";
    for (const std::string& b : r.boundViolations)
      o << "<p><b>bound violated:</b> " << html(b) << "</p>\n";
    if (!r.findings.empty()) {
      o << "<table><tr><th>renderer</th><th>probe</th><th>channel</th><th>GL</th><th>truth</th>"
           "<th>error</th><th>allowance</th><th>verdict</th></tr>\n";
      for (std::size_t i = 0; i < r.findings.size() && i < 24; ++i) {
        const Finding& f = r.findings[i];
        o << "<tr><td>" << rendererName(f.renderer) << "</td><td>" << f.probe << " "
          << html(c.probes[f.probe].label) << "</td><td>" << f.channel << "</td><td class=n>"
          << fmt9(f.value) << "</td><td class=n>" << fmt9(f.truth) << "</td><td class=n>"
          << formatNumber(f.error) << "</td><td class=n>" << formatNumber(f.bound) << "</td><td>"
          << verdictName(f.verdict) << "</td></tr>\n";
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
      o << "<tr><td>" << i << " " << html(c.probes[i].label)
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
  o << "</body></html>\n";
  return o.str();
}

std::string sceneToml(const Case& c, std::size_t probe, const std::string& comment) {
  const scene::Scene& s = c.refusal ? c.refusal->invalid : c.scene;
  std::ostringstream o;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) o << "# " << line << "\n";
  o << "\n[scene]\ntitle = \"stability case " << c.name << "\"\nnotice = \"" << c.what
    << "\"\n\n[image]\nwidth = 64\nheight = 64\n\n";
  o << "[model]\nambient = " << tomlVec(s.model.ambient) << "\n"
    << "local_viewer = " << (s.model.localViewer ? "true" : "false") << "\n"
    << "two_side = " << (s.model.twoSide ? "true" : "false") << "\n"
    << "color_control = \""
    << (s.model.colorControl == scene::ColorControl::SeparateSpecular ? "separate_specular"
                                                                      : "single")
    << "\"\n\n";
  const char* normalize = s.render.normalize == scene::NormalMode::Normalize ? "normalize"
                          : s.render.normalize == scene::NormalMode::Rescale ? "rescale"
                                                                             : "none";
  o << "[render]\nnormalize = \"" << normalize << "\"\n\n";
  for (const scene::Light& l : s.lights) {
    o << "[[lights]]\nposition = " << tomlVec(l.position) << "\nspace = \"eye\"\n"
      << "ambient = " << tomlVec(l.ambient) << "\ndiffuse = " << tomlVec(l.diffuse)
      << "\nspecular = " << tomlVec(l.specular) << "\nspot_direction = " << tomlVec(l.spotDirection)
      << "\nspot_exponent = " << tomlFloat(l.spotExponent)
      << "\nspot_cutoff = " << tomlFloat(l.spotCutoff)
      << "\nattenuation = " << tomlVec(l.attenuation) << "\n\n";
  }
  const scene::Object& obj = s.objects.at(0);
  const Probe& p = c.probes.at(probe);
  o << "# The probe: eye-space position " << tomlVec(p.position) << ", normal " << tomlVec(p.normal)
    << (p.back ? " (back face)" : "") << "; the sphere shows the same state.\n";
  o << "[[objects]]\nmesh = \"sphere\"\ntranslate = [0.0, 0.0, 0.0]\n\n[objects.material]\n";
  tomlMaterial(o, obj.front);
  if (obj.back) {
    o << "\n[objects.back_material]\n";
    tomlMaterial(o, *obj.back);
  }
  return o.str();
}

}  // namespace lightlab::app::stability
