// lightlab gallery --out DIR: every built-in scene to PNG and EXR, and an index.html contact
// sheet with each scene's name and what to notice.
#include "common.h"

#include "builtin_scenes.h"
#include "compare/report.h"
#include "image/atomic_file.h"
#include "image/label.h"
#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/mesh.h"
#include "scene/prepared.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;

struct GalleryArgs {
  std::string out = "gallery";
  std::string size;
  std::string driver = "llvmpipe";
  std::vector<std::string> only;
  bool list = false;
};

struct Entry {
  const scene::Scene* scene;
  bool rendered = false;
  bool labelled = false;     // <scene>-labelled.png written
  bool byReference = false;  // GL cannot render it (Phong, or outside GL's ranges)
  std::string note;          // why not rendered, or the GL renderer
  double seconds = 0;
  std::size_t triangles = 0;
};

// --- The labelled copy: each panel's label and the scene's title, drawn beside GL's pixels.

// Three significant digits: a label to read, not the scene's exact value (the scene file has it).
std::string number(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, double(v), std::chars_format::general, 3);
  return std::string(buf, r.ptr);
}

// A colour as one number when its r, g and b are equal (the lecture's grey coefficients), else
// as (r, g, b).
std::string colour(const glm::vec4& c) {
  if (c.r == c.g && c.g == c.b) return number(c.r);
  return "(" + number(c.r) + ", " + number(c.g) + ", " + number(c.b) + ")";
}

const char* specularName(scene::SpecularModel m) {
  switch (m) {
    case scene::SpecularModel::Phong:
      return "Phong (R·V)ⁿ";
    case scene::SpecularModel::TorranceSparrow:
      return "Torrance–Sparrow";
    case scene::SpecularModel::Blinn:
      break;
  }
  return "Blinn (N·H)ⁿ";
}

const char* attenuationName(scene::AttenuationModel m) {
  switch (m) {
    case scene::AttenuationModel::InverseSquare:
      return "1/d²";
    case scene::AttenuationModel::Clamped:
      return "clamped";
    case scene::AttenuationModel::Observer:
      return "1/(d0 + d)";
    case scene::AttenuationModel::GL:
      break;
  }
  return "GL";
}

// What one object is, key by key, in the order the label names them: the material, the
// model, the lights it is lit by (spot, attenuation) and its tessellation.
std::vector<std::pair<std::string, std::string>> describe(const scene::Scene& s, std::size_t i) {
  const scene::Object& o = s.objects[i];
  std::vector<std::pair<std::string, std::string>> d;
  d.emplace_back("Ka", colour(o.front.ambient));
  d.emplace_back("Kd", colour(o.front.diffuse));
  d.emplace_back("Ks", colour(o.front.specular));
  d.emplace_back("n", number(o.front.shininess));
  d.emplace_back("Ke", colour(o.front.emission));
  const scene::SpecularModel model = s.specularModelOf(i);
  d.emplace_back("model", specularName(model));
  if (model == scene::SpecularModel::TorranceSparrow) {
    d.emplace_back("m", number(o.roughness));
    d.emplace_back("η", number(o.refractiveIndex));
  }
  std::vector<int> lights;
  if (o.lights)
    lights = *o.lights;
  else
    for (std::size_t l = 0; l < s.lights.size(); ++l) lights.push_back(int(l));
  auto perLight = [&](auto value) {
    std::string joined;
    for (int l : lights) {
      if (l < 0 || std::size_t(l) >= s.lights.size()) continue;
      if (!joined.empty()) joined += "/";
      joined += value(std::size_t(l));
    }
    return joined;
  };
  // Ip, the lecture's light intensity: the light's diffuse colour.
  d.emplace_back("Ip", perLight([&](std::size_t l) { return colour(s.lights[l].diffuse); }));
  // Where the light comes from: a direction, or a position relative to the object's centre
  // (panels lit alike by lights of their own, as spot's, read alike).
  d.emplace_back("light from", perLight([&](std::size_t l) {
                   const scene::Light& L = s.lights[l];
                   const glm::vec3 p = L.isDirectional()
                                           ? glm::vec3(L.position)
                                           : glm::vec3(L.position) / L.position.w - o.translate;
                   return std::string(L.isDirectional() ? "" : "centre + ") + "(" + number(p.x) +
                          ", " + number(p.y) + ", " + number(p.z) + ")";
                 }));
  d.emplace_back("cutoff", perLight([&](std::size_t l) {
                   const scene::Light& L = s.lights[l];
                   return L.isSpot() ? number(L.spotCutoff) + "°" : std::string("none");
                 }));
  d.emplace_back("exponent", perLight([&](std::size_t l) {
                   return s.lights[l].isSpot() ? number(s.lights[l].spotExponent)
                                               : std::string("–");
                 }));
  d.emplace_back("attenuation", perLight([&](std::size_t l) {
                   const scene::Light& L = s.lights[l];
                   const scene::AttenuationModel m = s.attenuationModelOf(l);
                   if (m != scene::AttenuationModel::GL && m != scene::AttenuationModel::Clamped)
                     return std::string(attenuationName(m));
                   std::string k = "(" + number(L.attenuation.x) + ", " + number(L.attenuation.y) +
                                   ", " + number(L.attenuation.z) + ")";
                   return m == scene::AttenuationModel::Clamped ? "clamped " + k : k;
                 }));
  const scene::MeshSpec& m = o.mesh;
  switch (m.kind) {
    case scene::MeshKind::Sphere:
    case scene::MeshKind::Cylinder:
      d.emplace_back("slices × stacks",
                     std::to_string(m.slices) + " × " + std::to_string(m.stacks));
      break;
    case scene::MeshKind::Torus:
      d.emplace_back("sides × rings", std::to_string(m.sides) + " × " + std::to_string(m.rings));
      break;
    case scene::MeshKind::Plane:
    case scene::MeshKind::Cube:
      d.emplace_back("divisions", std::to_string(m.divisions));
      break;
  }
  d.emplace_back("mesh", scene::meshKindName(m.kind));
  return d;
}

// The panels of a picture: each object's box on screen (its vertices projected as GL does),
// objects whose boxes overlap merged into one panel; each labelled with the keys whose values
// differ from panel to panel. One panel, or panels alike: no labels.
std::vector<image::PanelLabel> panelLabels(const scene::Scene& s,
                                           const scene::PreparedScene& prepared) {
  struct Panel {
    image::PanelLabel box;
    std::vector<std::size_t> objects;
  };
  std::vector<Panel> panels;
  const int W = prepared.width, H = prepared.height;
  for (std::size_t i = 0; i < prepared.objects.size(); ++i) {
    const scene::PreparedObject& po = prepared.objects[i];
    const glm::mat4 clipFromObject = prepared.clipFromEye * po.eyeFromObject;
    float x0 = float(W), y0 = float(H), x1 = 0, y1 = 0;
    bool any = false;
    for (const glm::vec3& p : po.mesh->positions) {
      const glm::vec4 c = clipFromObject * glm::vec4(p, 1.0f);
      if (c.w <= 0.0f) continue;
      const float wx = (c.x / c.w + 1.0f) * 0.5f * float(W);
      const float wy = (1.0f - c.y / c.w) * 0.5f * float(H);
      x0 = std::min(x0, wx), x1 = std::max(x1, wx), y0 = std::min(y0, wy), y1 = std::max(y1, wy);
      any = true;
    }
    if (!any) continue;
    image::PanelLabel b;
    b.x0 = std::clamp(int(std::floor(x0)), 0, W);
    b.y0 = std::clamp(int(std::floor(y0)), 0, H);
    b.x1 = std::clamp(int(std::ceil(x1)), 0, W);
    b.y1 = std::clamp(int(std::ceil(y1)), 0, H);
    if (b.x0 >= b.x1 || b.y0 >= b.y1) continue;  // off screen
    panels.push_back({b, {i}});
  }
  // Merge overlapping boxes until none overlap.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < panels.size() && !merged; ++a)
      for (std::size_t b = a + 1; b < panels.size() && !merged; ++b) {
        image::PanelLabel& A = panels[a].box;
        const image::PanelLabel& B = panels[b].box;
        if (A.x0 < B.x1 && B.x0 < A.x1 && A.y0 < B.y1 && B.y0 < A.y1) {
          A.x0 = std::min(A.x0, B.x0), A.y0 = std::min(A.y0, B.y0);
          A.x1 = std::max(A.x1, B.x1), A.y1 = std::max(A.y1, B.y1);
          panels[a].objects.insert(panels[a].objects.end(), panels[b].objects.begin(),
                                   panels[b].objects.end());
          panels.erase(panels.begin() + std::ptrdiff_t(b));
          merged = true;
        }
      }
  }
  if (panels.size() < 2) return {};
  // Each panel's value of each key: its objects' distinct values, joined by " + ".
  std::vector<std::string> keys;
  std::vector<std::map<std::string, std::string>> values(panels.size());
  for (std::size_t p = 0; p < panels.size(); ++p)
    for (std::size_t i : panels[p].objects)
      for (const auto& kv : describe(s, i)) {
        if (std::find(keys.begin(), keys.end(), kv.first) == keys.end()) keys.push_back(kv.first);
        std::string& v = values[p][kv.first];
        if (v.empty())
          v = kv.second;
        else if (v != kv.second && v.find(kv.second) == std::string::npos)
          v += " + " + kv.second;
      }
  std::vector<image::PanelLabel> out;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    image::PanelLabel l = panels[p].box;
    for (const std::string& k : keys) {
      bool differs = false;
      for (std::size_t q = 0; q < panels.size(); ++q)
        if (values[q][k] != values[p][k]) differs = true;
      if (!differs || values[p][k].empty()) continue;
      if (!l.text.empty()) l.text += ", ";
      // The key held together, and to its value (U+00A0): lines break between keys only, or
      // inside a long value.
      std::string key = k;
      for (std::size_t at = key.find(' '); at != std::string::npos; at = key.find(' ', at))
        key.replace(at, 1, "\u00a0");
      l.text += key + "\u00a0" + values[p][k];
    }
    out.push_back(l);
  }
  return out;
}

// `<scene>-labelled.png` beside `<scene>.png`: the same pixels, a title band above them, a
// label band under each row of panels. An empty string on success.
std::string writeLabelled(const fs::path& base, const scene::Scene& s, const image::Image8& picture,
                          const image::Font& font, const image::Metadata& meta) {
  const scene::PreparedScene prepared = scene::prepare(s, picture.width, picture.height);
  const std::string title = (s.info.title.empty() ? s.name : s.info.title) +
                            (s.info.lecture.empty() ? "" : "  (§" + s.info.lecture + ")");
  image::LabelledPicture l = image::labelPicture(picture, font, title, panelLabels(s, prepared));
  if (!l.error.empty()) return s.name + ": " + l.error;
  return image::writePng(base.string() + "-labelled.png", l.image, meta);
}

// The contact sheet: justified rows. Each card's flex basis and growth are proportional to its
// picture's aspect (at a row height of kRowHeight), so that the pictures of a row come out
// equally tall whatever their shapes — a 1240 × 280 strip spans most of a row instead of
// shrinking to a 256-pixel-wide sliver — and the cards of a row stretch to the tallest
// caption, leaving no gaps. The last row keeps its cards' natural size (the ::after filler).
constexpr int kRowHeight = 230;
constexpr const char* kSheetStyle =
    ".sheet{display:flex;flex-wrap:wrap;gap:14px;align-items:stretch}\n"
    ".sheet::after{content:'';flex-grow:1000000}\n"
    ".sheet figure{display:flex;flex-direction:column;min-width:0;box-sizing:border-box}\n"
    ".sheet figure img{width:100%;height:auto;image-rendering:auto}\n"
    ".sheet .missing{width:100%;height:auto;aspect-ratio:1}\n";

std::string indexHtml(const std::vector<Entry>& entries, const std::string& renderer, int width,
                      int height) {
  std::ostringstream h;
  h << compare::htmlHead("lightlab gallery", kSheetStyle)
    << "<h1>lightlab gallery</h1>\n<p class=sub>Every scene of the lecture on local "
       "illumination (chapter 7), rendered by genuine OpenGL fixed-function lighting: "
    << compare::htmlEscape(renderer)
    << ". PNG from an RGBA8 render, EXR from an RGBA32F render; values "
       "are linear. Each <i>labelled png</i> is the same picture with its title and each "
       "panel's parameters written on it, for slides.</p>\n<div class=sheet>\n";
  for (const Entry& e : entries) {
    const scene::Scene& s = *e.scene;
    const int w = width > 0 ? width : s.image.width, ht = height > 0 ? height : s.image.height;
    const double aspect = e.rendered && w > 0 && ht > 0 ? double(w) / double(ht) : 1.0;
    char flex[96];
    std::snprintf(flex, sizeof flex, "flex:%.0f 1 %.0fpx", aspect * 100.0,
                  aspect * kRowHeight + 16.0);  // + the card's padding and border
    h << "<figure id='" << compare::htmlEscape(s.name) << "' style='" << flex << "'>";
    if (e.rendered)
      h << "<a href='" << compare::htmlEscape(s.name) << ".png'><img src='"
        << compare::htmlEscape(s.name) << ".png' alt='" << compare::htmlEscape(s.info.title)
        << "' width=" << w << " height=" << ht << "></a>";
    else
      h << "<div class=missing>" << compare::htmlEscape(e.note) << "</div>";
    h << "<figcaption><b>" << compare::htmlEscape(s.info.title.empty() ? s.name : s.info.title)
      << "</b>";
    if (!s.info.lecture.empty())
      h << " <span class=sec>§" << compare::htmlEscape(s.info.lecture) << "</span>";
    h << "<br><code>" << compare::htmlEscape(s.name) << "</code>";
    if (e.rendered)
      h << " · <a href='" << compare::htmlEscape(s.name) << ".exr'>exr</a>"
        << (e.labelled
                ? " · <a href='" + compare::htmlEscape(s.name) + "-labelled.png'>labelled png</a>"
                : std::string())
        << " · " << e.triangles << " triangles · " << compare::formatMs(e.seconds)
        << (e.byReference ? " · <b>rendered by the reference</b>: GL cannot (per-pixel "
                            "lighting, values outside GL's ranges, or the lecture's models)"
                          : "");
    h << "<p>" << compare::htmlEscape(s.info.notice) << "</p></figcaption></figure>\n";
  }
  h << "</div>\n" << compare::htmlFoot();
  return h.str();
}

int runGallery(const GalleryArgs& a) {
  auto all = loadGallery();
  if (!all) return kExitBadInput;
  std::vector<scene::Scene> scenes;
  for (auto& s : *all)
    if (a.only.empty() || std::find(a.only.begin(), a.only.end(), s.name) != a.only.end())
      scenes.push_back(std::move(s));
  if (a.list) {
    for (const auto& s : scenes)
      std::cout << s.name << "\t" << s.info.title
                << (scene::glRefusals(s).empty() ? "" : " (reference)") << "\n";
    return kExitOk;
  }
  int width = 0, height = 0;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab gallery: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out)) {
    std::cerr << "lightlab gallery: error: --out " << a.out << ": cannot create the directory ("
              << ec.message() << ")\n";
    return kExitBadInput;
  }
  if (int e = useDriver("gallery", a.driver); e != kExitOk) return e;
  // The labelled copies need the font; without it the plain pictures are still written and the
  // gallery ends with the environment's exit code.
  image::Font font;
  const std::string fontError = font.load(image::kDefaultLabelFont);
  if (!fontError.empty())
    std::cerr << "lightlab gallery: error: no labelled pictures: " << fontError << "\n";
  std::vector<Entry> entries;
  std::string renderer;
  Progress progress("gallery", scenes.size());
  int failures = 0;
  for (const auto& s : scenes) {
    progress.step(s.name);
    Entry e;
    e.scene = &s;
    for (const auto& o : s.objects) e.triangles += scene::triangleCount(o.mesh);
    // What GL cannot show — values outside its ranges, per-pixel (Phong) lighting — the
    // reference renders, and the contact sheet says so.
    if (!scene::glRefusals(s).empty() || s.render.shade == scene::Shade::Phong) {
      const auto start = std::chrono::steady_clock::now();
      const scene::PreparedScene prepared = scene::prepare(s, width, height);
      reference::RenderOptions ro;
      reference::RenderOutput<float> r8 = reference::renderScene<float>(s, prepared, ro);
      e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!r8.error.empty()) {
        std::cerr << "lightlab gallery: " << s.name << ": error: reference: " << r8.error << "\n";
        e.note = "reference error: " + r8.error;
        ++failures;
        entries.push_back(e);
        continue;
      }
      e.byReference = true;
      const fs::path base = fs::path(a.out) / s.name;
      Provenance p{"lightlab reference (float)",
                   "OpenGL 2.1 §2.14.1",
                   verify::commit(),
                   cpuFeatures(),
                   "",
                   s.name};
      std::string error = image::writePng(base.string() + ".png", r8.color, metadataFor(p));
      if (error.empty()) error = image::writeExr(base.string() + ".exr", r8.color, metadataFor(p));
      if (error.empty() && font.loaded()) {
        error = writeLabelled(base, s, image::quantize(r8.color), font, metadataFor(p));
        e.labelled = error.empty();
      }
      if (!error.empty()) {
        std::cerr << "lightlab gallery: error: " << error << "\n";
        return imageWriteExit(error);
      }
      e.rendered = true;
      entries.push_back(e);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const gl::BackendKind backend = gl::defaultBackend(a.driver);
    GlRender r8 = renderGl(s, gl::PixelFormat::RGBA8, width, height, a.driver, backend, -1,
                           /*rgba8AsFloat=*/false);
    GlRender rf = r8.error.empty()
                      ? renderGl(s, gl::PixelFormat::RGBA32F, width, height, a.driver, backend)
                      : GlRender{};
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const GlRender& bad = !r8.error.empty() ? r8 : rf;
    if (!bad.error.empty()) {
      std::cerr << "lightlab gallery: " << s.name << ": error: " << bad.error << "\n";
      if (bad.exitCode == kExitEnvironment) return kExitEnvironment;
      e.note = "GL error: " + bad.error;
      ++failures;
      entries.push_back(e);
      continue;
    }
    renderer = r8.context.renderer + " — " + r8.context.version;
    Provenance p{r8.context.renderer,
                 r8.context.version,
                 verify::commit(),
                 cpuFeatures(),
                 std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "",
                 s.name};
    const fs::path base = fs::path(a.out) / s.name;
    std::string error = image::writePng(base.string() + ".png", r8.color8, metadataFor(p));
    if (error.empty()) error = image::writeExr(base.string() + ".exr", rf.color, metadataFor(p));
    if (error.empty() && font.loaded()) {
      error = writeLabelled(base, s, r8.color8, font, metadataFor(p));
      e.labelled = error.empty();
    }
    if (!error.empty()) {
      std::cerr << "lightlab gallery: error: " << error << "\n";
      return imageWriteExit(error);
    }
    e.rendered = true;
    entries.push_back(e);
  }
  const std::string index = (fs::path(a.out) / "index.html").string();
  if (std::string error =
          image::writeFileAtomic(index, indexHtml(entries, renderer, width, height));
      !error.empty()) {
    std::cerr << "lightlab gallery: error: " << error << "\n";
    return kExitBadInput;
  }
  std::cout << "gallery: " << entries.size() << " scenes, "
            << std::count_if(entries.begin(), entries.end(),
                             [](const Entry& e) { return e.rendered && !e.byReference; })
            << " rendered by GL, "
            << std::count_if(entries.begin(), entries.end(),
                             [](const Entry& e) { return e.byReference; })
            << " by the reference → " << index << "\n";
  if (!fontError.empty()) return kExitEnvironment;
  return failures ? kExitFailed : kExitOk;
}

}  // namespace

Runner addGallery(CLI::App& cmd) {
  auto a = std::make_shared<GalleryArgs>();
  cmd.footer(
      "Exit status: 0 every scene rendered and written; 1 a scene failed to render or write; 2 "
      "bad usage or output folder; 3 environment (no GL context).");
  cmd.add_option("-o,--out", a->out, "output directory")->capture_default_str();
  cmd.add_option("--size", a->size, "image size WxH for every scene (default: each scene's)");
  addDriverOption(cmd, a->driver);
  cmd.add_option("--only", a->only, "only these built-in scenes");
  cmd.add_flag("--list", a->list, "list the built-in scenes and exit");
  return [a] { return runGallery(*a); };
}

}  // namespace lightlab::app
