// lightlab gallery --out DIR: every built-in scene to PNG and EXR, and an index.html contact
// sheet with each scene's name and what to notice.
#include "common.h"

#include "builtin_scenes.h"
#include "compare/report.h"
#include "image/atomic_file.h"
#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/mesh.h"
#include "scene/prepared.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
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
  bool byReference = false;  // GL cannot render it (Phong, or outside GL's ranges)
  std::string note;          // why not rendered, or the GL renderer
  double seconds = 0;
  std::size_t triangles = 0;
};

std::string indexHtml(const std::vector<Entry>& entries, const std::string& renderer) {
  std::ostringstream h;
  h << compare::htmlHead("lightlab gallery")
    << "<h1>lightlab gallery</h1>\n<p class=sub>Every scene of the lecture on local "
       "illumination (chapter 7), rendered by genuine OpenGL fixed-function lighting: "
    << compare::htmlEscape(renderer)
    << ". PNG from an RGBA8 render, EXR from an RGBA32F render; values "
       "are linear.</p>\n<div class=grid>\n";
  for (const Entry& e : entries) {
    const scene::Scene& s = *e.scene;
    h << "<figure id='" << compare::htmlEscape(s.name) << "'>";
    if (e.rendered)
      h << "<a href='" << compare::htmlEscape(s.name) << ".png'><img src='"
        << compare::htmlEscape(s.name) << ".png' alt='" << compare::htmlEscape(s.info.title)
        << "' width=256></a>";
    else
      h << "<div class=missing>" << compare::htmlEscape(e.note) << "</div>";
    h << "<figcaption><b>" << compare::htmlEscape(s.info.title.empty() ? s.name : s.info.title)
      << "</b>";
    if (!s.info.lecture.empty())
      h << " <span class=sec>§" << compare::htmlEscape(s.info.lecture) << "</span>";
    h << "<br><code>" << compare::htmlEscape(s.name) << "</code>";
    if (e.rendered)
      h << " · <a href='" << compare::htmlEscape(s.name) << ".exr'>exr</a> · " << e.triangles
        << " triangles · " << compare::formatMs(e.seconds)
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
    if (!error.empty()) {
      std::cerr << "lightlab gallery: error: " << error << "\n";
      return imageWriteExit(error);
    }
    e.rendered = true;
    entries.push_back(e);
  }
  const std::string index = (fs::path(a.out) / "index.html").string();
  if (std::string error = image::writeFileAtomic(index, indexHtml(entries, renderer));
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
  return failures ? kExitFailed : kExitOk;
}

}  // namespace

Runner addGallery(CLI::App& cmd) {
  auto a = std::make_shared<GalleryArgs>();
  cmd.add_option("-o,--out", a->out, "output directory")->capture_default_str();
  cmd.add_option("--size", a->size, "image size WxH for every scene (default: each scene's)");
  addDriverOption(cmd, a->driver);
  cmd.add_option("--only", a->only, "only these built-in scenes");
  cmd.add_flag("--list", a->list, "list the built-in scenes and exit");
  return [a] { return runGallery(*a); };
}

}  // namespace lightlab::app
