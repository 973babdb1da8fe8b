#include "comparison.h"

#include "common.h"
#include "compare/heatmap.h"
#include "compare/policy.h"
#include "reference/renderer.h"
#include "scene/prepared.h"

#include <chrono>
#include <cmath>
#include <filesystem>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

bool wants(const CompareOptions& o, const std::string& level) {
  if (o.levels.empty()) return true;
  for (const auto& l : o.levels)
    if (level.rfind(l, 0) == 0) return true;  // "raster" selects raster-float and raster-rgba8
  return false;
}

// GL's coverage: the float buffer is cleared to −1, a value the clamped vertex colours can
// never produce (§2.14.6), so a pixel is covered exactly when its alpha is not −1.
constexpr float kUncovered = -1.0f;

std::string writeLevelImages(const fs::path& dir, const std::string& level, const image::Image& gl,
                             const image::Image& ref,
                             const std::vector<compare::PixelClass>& classes, double scaleMax,
                             bool rgba8, std::vector<std::string>& written) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return dir.string() + ": cannot create (" + ec.message() + ")";
  auto put = [&](const std::string& name, const image::Image8& img) -> std::string {
    written.push_back(level + "-" + name);
    return image::writePng((dir / (level + "-" + name)).string(), img);
  };
  std::string e;
  if (rgba8) {
    if (e = put("gl.png", image::quantize(gl)); !e.empty()) return e;
    if (e = put("reference.png", image::quantize(ref)); !e.empty()) return e;
  } else {
    written.push_back(level + "-gl.exr");
    if (e = image::writeExr((dir / (level + "-gl.exr")).string(), gl); !e.empty()) return e;
    written.push_back(level + "-reference.exr");
    if (e = image::writeExr((dir / (level + "-reference.exr")).string(), ref); !e.empty()) return e;
    if (e = put("gl.png", image::quantize(gl)); !e.empty()) return e;
    if (e = put("reference.png", image::quantize(ref)); !e.empty()) return e;
  }
  if (e = put("heatmap.png", compare::heatmap(gl, ref, classes, scaleMax)); !e.empty()) return e;
  return put("mask.png", compare::classMask(gl.width, gl.height, classes));
}

// The heatmap's full scale, in the comparison's unit: the largest error among the judged and
// edge pixels, so that the palette shows where the errors are (the legend gives the scale);
// the threshold when there is no error at all.
double heatScale(const compare::Comparison& c) {
  const double worst = std::max(c.interior.maxAbs, c.edge.maxAbs);
  return worst > 0 ? worst : c.tolerance.threshold();
}

}  // namespace

compare::SceneResult compareScene(const scene::Scene& sceneIn, const CompareOptions& options) {
  compare::SceneResult out;
  out.scene = sceneIn.name;
  out.title = sceneIn.info.title;
  out.notice = sceneIn.info.notice;
  if (auto refusals = scene::glRefusals(sceneIn); !refusals.empty()) {
    out.error = "GL cannot render this scene (target = \"reference\"): " + refusals.front();
    out.exitCode = kExitBadInput;
    return out;
  }
  const compare::EquationProfile profile = compare::profileOf(sceneIn);
  const scene::PreparedScene prepared = scene::prepare(sceneIn, options.width, options.height);
  const fs::path dir = fs::path(options.outDir) / sceneIn.name;

  // GL, float buffer cleared to −1 (coverage), and RGBA8.
  scene::Scene coverageScene = sceneIn;
  coverageScene.image.background = glm::vec4(kUncovered);
  auto t0 = Clock::now();
  GlRender glFloat = renderGl(coverageScene, gl::PixelFormat::RGBA32F, prepared.width,
                              prepared.height, options.driver);
  const double glFloatSeconds = since(t0);
  if (!glFloat.error.empty()) {
    out.error = glFloat.error;
    out.exitCode = glFloat.exitCode;
    return out;
  }
  out.provenance = provenanceOf(glFloat.context);
  const bool yDown = true;  // OSMesa's buffer (gl::Backend::yDown)

  compare::Coverage coverage;
  coverage.width = prepared.width;
  coverage.height = prepared.height;
  coverage.gl.resize(std::size_t(prepared.width) * std::size_t(prepared.height));
  for (std::size_t i = 0; i < coverage.gl.size(); ++i)
    coverage.gl[i] = glFloat.color.pixels[i * 4 + 3] != kUncovered;
  // The images shown carry the scene's background where nothing was drawn.
  for (std::size_t i = 0; i < coverage.gl.size(); ++i)
    if (!coverage.gl[i])
      for (int c = 0; c < 4; ++c) glFloat.color.pixels[i * 4 + c] = sceneIn.image.background[c];

  reference::RenderOptions ro;
  ro.yDown = yDown;
  // GL rasterizes a "phong" scene with GL_SMOOTH (fixed-function GL has no per-pixel
  // lighting): the raster levels compare like with like; the probe level judges Phong.
  const bool phong = sceneIn.render.shade == scene::Shade::Phong;
  if (phong) ro.shade = scene::Shade::Smooth;
  t0 = Clock::now();
  reference::RenderOutput<float> ref = reference::render<float>(sceneIn, prepared, ro);
  const double refFloatSeconds = since(t0);
  if (!ref.error.empty()) {
    out.error = "reference: " + ref.error;
    out.exitCode = kExitFailed;
    return out;
  }
  coverage.reference.resize(coverage.gl.size());
  for (std::size_t i = 0; i < coverage.reference.size(); ++i)
    coverage.reference[i] = ref.object[i] != reference::kNoObject;
  const std::vector<compare::PixelClass> classes = compare::classify(coverage);
  out.coverageMismatches = std::size_t(
      std::count(classes.begin(), classes.end(), compare::PixelClass::CoverageMismatch));

  if (wants(options, "raster-float")) {
    compare::LevelResult l;
    l.level = "raster-float";
    l.what = "GL RGBA32F render against the reference in float, pixel by pixel";
    if (phong) l.what += " (Gouraud on both sides: GL has no per-pixel lighting)";
    l.comparison = compare::compareImages(glFloat.color, ref.color, classes,
                                          compare::rasterFloatTolerance(profile), 1.0);
    l.glSeconds = glFloatSeconds;
    l.referenceSeconds = refFloatSeconds;
    l.heatmapScale = heatScale(l.comparison);
    if (options.writeImages)
      if (auto e = writeLevelImages(dir, l.level, glFloat.color, ref.color, classes, l.heatmapScale,
                                    false, l.images);
          !e.empty()) {
        out.error = e;
        out.exitCode = kExitBadInput;
        return out;
      }
    out.levels.push_back(std::move(l));
  }

  if (wants(options, "raster-rgba8")) {
    t0 = Clock::now();
    GlRender gl8 =
        renderGl(sceneIn, gl::PixelFormat::RGBA8, prepared.width, prepared.height, options.driver);
    const double gl8Seconds = since(t0);
    if (!gl8.error.empty()) {
      out.error = gl8.error;
      out.exitCode = gl8.exitCode;
      return out;
    }
    reference::RenderOptions ro8 = ro;
    ro8.rgba8 = true;
    t0 = Clock::now();
    reference::RenderOutput<float> ref8 = reference::render<float>(sceneIn, prepared, ro8);
    const double ref8Seconds = since(t0);
    compare::LevelResult l;
    l.level = "raster-rgba8";
    l.what = "GL RGBA8 render against the reference's RGBA8 conversion, in 8-bit levels";
    if (phong) l.what += " (Gouraud on both sides)";
    l.comparison = compare::compareImages(gl8.color, ref8.color, classes,
                                          compare::raster8Tolerance(profile), 255.0);
    l.glSeconds = gl8Seconds;
    l.referenceSeconds = ref8Seconds;
    l.heatmapScale = heatScale(l.comparison);  // in levels; the images hold level/255
    if (options.writeImages)
      if (auto e = writeLevelImages(dir, l.level, gl8.color, ref8.color, classes,
                                    l.heatmapScale / 255.0, true, l.images);
          !e.empty()) {
        out.error = e;
        out.exitCode = kExitBadInput;
        return out;
      }
    out.levels.push_back(std::move(l));
  }
  out.exitCode = out.pass() ? kExitOk : kExitFailed;
  return out;
}

compare::Provenance provenanceOf(const gl::ContextInfo& context) {
  const char* threads = std::getenv("LP_NUM_THREADS");
  compare::Provenance p;
  p.fields = {{"GL_RENDERER", context.renderer},
              {"GL_VERSION", context.version},
              {"GL_VENDOR", context.vendor},
              {"backend", context.backend},
              {"lightlab commit", LIGHTLAB_COMMIT},
              {"lightlab version", LIGHTLAB_VERSION},
              {"CPU features", cpuFeatures()},
              {"LP_NUM_THREADS", threads ? threads : "unset (llvmpipe uses every core)"}};
  return p;
}

}  // namespace lightlab::app
