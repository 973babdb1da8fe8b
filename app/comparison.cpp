#include "comparison.h"

#include "process.h"

#include "common.h"
#include "compare/heatmap.h"
#include "compare/policy.h"
#include "gl/levels.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/renderer.h"
#include "reference/transform.h"
#include "scene/prepared.h"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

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

// The probes of the probe level: every interior pixel, at the reference's interpolated
// eye-space position and normal there (the pixel centre), with its object and facing.
struct Probes {
  std::vector<std::uint32_t> objects;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::ivec2> pixels;
  std::vector<std::uint8_t> back;
};

Probes makeProbes(const scene::Scene& scene, const reference::RenderOutput<float>& surface,
                  const std::vector<compare::PixelClass>& classes) {
  Probes p;
  for (int y = 0; y < surface.height; ++y)
    for (int x = 0; x < surface.width; ++x) {
      const std::size_t i = surface.index(x, y);
      if (classes[i] != compare::PixelClass::Interior) continue;
      p.objects.push_back(std::uint32_t(surface.object[i]));
      p.positions.push_back(surface.eyePosition[i]);
      p.normals.push_back(surface.eyeNormal[i]);
      p.pixels.emplace_back(x, y);
      p.back.push_back(scene.model.twoSide && !surface.frontFacing[i]);
    }
  return p;
}

// The reference's equation at the probes: primary + secondary, as the fragment adds them.
std::vector<glm::vec4> referenceAtProbes(const scene::Scene& scene,
                                         const scene::PreparedScene& prepared, const Probes& p) {
  std::vector<glm::vec4> out(p.positions.size());
  std::vector<std::optional<reference::Lighting<float>>> lighting(scene.objects.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    auto& l = lighting[p.objects[i]];
    if (!l) l.emplace(reference::makeSetup<float>(scene, prepared, p.objects[i]));
    // GL_NORMALIZE normalizes the given normal on GL's side; the reference does the same.
    glm::vec3 n = p.normals[i];
    if (scene.render.normalize == scene::NormalMode::Normalize) n = reference::normalizeVector(n);
    const auto c = l->shade(glm::vec4(p.positions[i], 1.0f), n, p.back[i] != 0);
    out[i] = glm::vec4(glm::vec3(c.primary) + glm::vec3(c.secondary), c.primary.a);
  }
  return out;
}

// Probe colours laid out as an image (the probe's pixel), and their classes: interior where the
// probe landed on its own pixel, coverage mismatch where it did not (counted, not judged).
void probeImages(const std::vector<glm::vec4>& gl, const std::vector<std::uint8_t>& landed,
                 const std::vector<glm::vec4>& ref, const Probes& p, int w, int h,
                 image::Image& glImage, image::Image& refImage,
                 std::vector<compare::PixelClass>& classes) {
  glImage = image::Image(w, h);
  refImage = image::Image(w, h);
  classes.assign(std::size_t(w) * std::size_t(h), compare::PixelClass::Background);
  for (std::size_t i = 0; i < p.pixels.size(); ++i) {
    const int x = p.pixels[i].x, y = p.pixels[i].y;
    const std::size_t k = std::size_t(y) * std::size_t(w) + std::size_t(x);
    classes[k] = landed[i] ? compare::PixelClass::Interior : compare::PixelClass::CoverageMismatch;
    for (int c = 0; c < 4; ++c) {
      glImage.at(x, y)[c] = gl[i][c];
      refImage.at(x, y)[c] = ref[i][c];
    }
  }
}

std::string runProbes(const scene::Scene& scene, const scene::PreparedScene& prepared,
                      const std::string& driver, const std::vector<std::uint32_t>& objects,
                      const std::vector<glm::vec3>& positions,
                      const std::vector<glm::vec3>& normals, const std::vector<glm::ivec2>& pixels,
                      const std::vector<std::uint8_t>& back, std::vector<glm::vec4>& colors,
                      std::vector<std::uint8_t>& landed) {
  auto created = gl::createBackend(
      {gl::BackendKind::OSMesa, driver, prepared.width, prepared.height, gl::PixelFormat::RGBA32F});
  if (!created.backend) return created.error;
  gl::ProbeResult r =
      gl::probePoints(*created.backend, scene, prepared, objects, positions, normals, pixels, back);
  if (!r.ok()) return r.error;
  colors = std::move(r.colors);
  landed = std::move(r.landed);
  return {};
}

// The probe file between a parent and its child process: the probes in, the colours out.
template <class V>
void writeVector(std::ofstream& f, const std::vector<V>& v) {
  const std::uint64_t n = v.size();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n * sizeof(V)));
}
template <class V>
bool readVector(std::ifstream& f, std::vector<V>& v) {
  std::uint64_t n = 0;
  if (!f.read(reinterpret_cast<char*>(&n), sizeof n) || n > (std::uint64_t(1) << 28)) return false;
  v.resize(n);
  return bool(f.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(V))));
}

std::string runProbesInChild(const std::string& exe, const scene::Scene& scene,
                             const scene::PreparedScene& prepared, const std::string& driver,
                             const Probes& p, std::vector<glm::vec4>& colors,
                             std::vector<std::uint8_t>& landed) {
  // OSMesa reads GALLIUM_DRIVER once per process: another driver needs another process.
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "-" + scene.name;
  const fs::path in = dir / ("lightlab-probes-" + tag + ".in"),
                 outFile = dir / ("lightlab-probes-" + tag + ".out");
  {
    std::ofstream f(in, std::ios::binary);
    writeVector(f, p.objects);
    writeVector(f, p.positions);
    writeVector(f, p.normals);
    writeVector(f, p.pixels);
    writeVector(f, p.back);
    if (!f) return "cannot write " + in.string();
  }
  auto quote = [](const std::string& a) {
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  // A file the child can read again, else a built-in scene's name.
  const std::string sceneArg =
      !scene.sourcePath.empty() && fs::exists(scene.sourcePath) ? scene.sourcePath : scene.name;
  const std::string cmd = "GALLIUM_DRIVER=" + driver + " " + quote(exe) + " compare " +
                          quote(sceneArg) + " --size " + std::to_string(prepared.width) + "x" +
                          std::to_string(prepared.height) + " --driver " + driver +
                          " --probe-child-in " + quote(in.string()) + " --probe-child-out " +
                          quote(outFile.string()) + " >/dev/null";
  const int status = std::system(cmd.c_str());
  std::error_code ec;
  fs::remove(in, ec);
  if (status != 0) {
    fs::remove(outFile, ec);
    return "the " + driver + " child process failed (status " + std::to_string(status) + ")";
  }
  std::ifstream f(outFile, std::ios::binary);
  const bool ok = readVector(f, colors) && readVector(f, landed) &&
                  colors.size() == p.pixels.size() && landed.size() == p.pixels.size();
  f.close();
  fs::remove(outFile, ec);
  return ok ? std::string() : "the " + driver + " child process wrote no usable result";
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
  // Measured: `lightlab compare watt-kd-ks --size 4096x4096` peaks at 3.59 GB in this process
  // (214 bytes a pixel, every level; docs/performance.md, target 5); 240 leaves headroom.
  if (std::string memory =
          checkMemory("compare (every level)", prepared.width, prepared.height, 240.0);
      !memory.empty()) {
    out.error = memory;
    out.exitCode = kExitBadInput;
    return out;
  }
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
  // The reference rasterizes the way GL's buffer was drawn (OSMesa's y-down buffer, or an FBO).
  const bool yDown = glFloat.yDown;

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
  const bool probes = wants(options, "probe");
  ro.keepSurface = probes && !phong;  // a phong scene's probes need the Phong surface (below)
  // Only the buffers read below (docs/performance.md, target 5: at 4096² each float RGBA
  // buffer is 256 MiB): the image, the coverage (object), and for the probes the facing and
  // the surface; not the colour in T, the triangle ids or the depth.
  ro.buffers = reference::RenderBuffers::imageAndCoverage();
  ro.buffers.frontFacing = ro.buffers.surface = ro.keepSurface;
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
    ro8.keepSurface = false;  // the image alone: the probes use the float render's surface
    ro8.buffers = reference::RenderBuffers::imageAndCoverage();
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

  if (wants(options, "vertex") && options.driver == "llvmpipe") {
    // GL's lit vertex colours (feedback, llvmpipe: softpipe crashes in feedback mode) against
    // the reference's, vertex by vertex; x of the "pixel" is the vertex's index, objects
    // concatenated. Front colours: points have no facing.
    auto created = gl::createBackend({gl::BackendKind::OSMesa, options.driver, prepared.width,
                                      prepared.height, gl::PixelFormat::RGBA32F});
    if (!created.backend) {
      out.error = created.error;
      out.exitCode = kExitEnvironment;
      return out;
    }
    t0 = Clock::now();
    gl::FeedbackResult fb = gl::feedbackVertexColors(*created.backend, sceneIn, prepared);
    const double glSeconds = since(t0);
    if (!fb.ok()) {
      out.error = "feedback: " + fb.error;
      out.exitCode = kExitFailed;
      return out;
    }
    t0 = Clock::now();
    std::vector<glm::vec4> glColors, refColors;
    for (std::size_t o = 0; o < sceneIn.objects.size(); ++o) {
      const scene::Mesh& mesh = *prepared.objects[o].mesh;
      const glm::mat4& m = prepared.objects[o].eyeFromObject;
      const reference::Lighting<float> lighting(reference::makeSetup<float>(sceneIn, prepared, o));
      const auto normals = reference::makeNormalTransform<float>(m, sceneIn.render.normalize);
      for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const gl::FeedbackVertex& f = fb.objects[o].vertices[v];
        if (!f.present) continue;  // clipped
        const auto c = lighting.shade(reference::eyePosition<float>(m, mesh.positions[v]),
                                      reference::eyeNormal(normals, mesh.normals[v]), false);
        glColors.push_back(f.color);
        refColors.push_back(c.primary);
      }
    }
    const double refSeconds = since(t0);
    const int n = int(glColors.size());
    image::Image gi(std::max(n, 1), 1), ri(std::max(n, 1), 1);
    std::vector<compare::PixelClass> vc(std::size_t(std::max(n, 1)),
                                        compare::PixelClass::Background);
    for (int i = 0; i < n; ++i) {
      vc[std::size_t(i)] = compare::PixelClass::Interior;
      for (int c = 0; c < 4; ++c) {
        gi.at(i, 0)[c] = glColors[std::size_t(i)][c];
        ri.at(i, 0)[c] = refColors[std::size_t(i)][c];
      }
    }
    compare::LevelResult l;
    l.level = "vertex";
    l.what = "GL's lit vertex colours (feedback, GL_3D_COLOR) against the reference's, " +
             std::to_string(n) + " vertices (worst x = vertex index, objects concatenated)";
    l.comparison = compare::compareImages(gi, ri, vc, compare::vertexTolerance(profile), 1.0);
    l.glSeconds = glSeconds;
    l.referenceSeconds = refSeconds;
    out.levels.push_back(std::move(l));
  }

  if (probes) {
    reference::RenderOutput<float> phongSurface;
    const reference::RenderOutput<float>* surface = &ref;
    if (phong) {
      reference::RenderOptions rp = ro;
      rp.shade = scene::Shade::Phong;
      rp.keepSurface = true;
      rp.buffers.frontFacing = rp.buffers.surface = true;
      phongSurface = reference::render<float>(sceneIn, prepared, rp);
      surface = &phongSurface;
    }
    const Probes p = makeProbes(sceneIn, *surface, classes);
    // The surface is in the probes now: its buffers go before GL draws them.
    phongSurface = {};
    ref.eyePosition = {};
    ref.eyeNormal = {};
    ref.frontFacing = {};
    t0 = Clock::now();
    const std::vector<glm::vec4> refAt = referenceAtProbes(sceneIn, prepared, p);
    const double refSeconds = since(t0);
    std::vector<std::string> drivers = {options.driver};
    if (options.driver == "llvmpipe" && !options.probeChildExe.empty())
      drivers.push_back("softpipe");
    std::vector<std::vector<glm::vec4>> glAt;
    std::vector<std::vector<std::uint8_t>> landedAt;
    for (const auto& driver : drivers) {
      std::vector<glm::vec4> colors;
      std::vector<std::uint8_t> landed;
      double glSeconds = 0;
      std::string error;
      t0 = Clock::now();
      if (driver == options.driver)
        error = runProbes(sceneIn, prepared, driver, p.objects, p.positions, p.normals, p.pixels,
                          p.back, colors, landed);
      else
        error =
            runProbesInChild(options.probeChildExe, sceneIn, prepared, driver, p, colors, landed);
      glSeconds = since(t0);
      if (!error.empty()) {
        out.error = "probe (" + driver + "): " + error;
        out.exitCode = kExitFailed;
        return out;
      }
      image::Image gi, ri;
      std::vector<compare::PixelClass> pc;
      probeImages(colors, landed, refAt, p, prepared.width, prepared.height, gi, ri, pc);
      compare::LevelResult l;
      l.level = "probe-" + driver;
      l.what = "GL " + driver + "'s equation at one GL_POINT per interior pixel (the reference's " +
               (phong ? "Phong-interpolated" : "interpolated") +
               " eye position and normal) against the reference's equation at the same inputs";
      l.comparison = compare::compareImages(gi, ri, pc, compare::probeTolerance(profile), 1.0);
      l.glSeconds = glSeconds;
      l.referenceSeconds = refSeconds;
      l.heatmapScale = heatScale(l.comparison);
      if (options.writeImages)
        if (auto e = writeLevelImages(dir, l.level, gi, ri, pc, l.heatmapScale, false, l.images);
            !e.empty()) {
          out.error = e;
          out.exitCode = kExitBadInput;
          return out;
        }
      out.levels.push_back(std::move(l));
      glAt.push_back(std::move(colors));
      landedAt.push_back(std::move(landed));
    }
    if (glAt.size() == 2) {
      // The yardstick: how far two genuine GLs are apart on the same samples.
      double spread = 0;
      for (std::size_t i = 0; i < p.pixels.size(); ++i)
        if (landedAt[0][i] && landedAt[1][i])
          for (int c = 0; c < 3; ++c)
            spread = std::max(spread, double(std::fabs(glAt[0][i][c] - glAt[1][i][c])));
      out.probeSpread = spread;
    }
  }
  out.exitCode = out.pass() ? kExitOk : kExitFailed;
  return out;
}

int runProbeChild(const scene::Scene& scene, int width, int height, const std::string& driver,
                  const std::string& inPath, const std::string& outPath) {
  const scene::PreparedScene prepared = scene::prepare(scene, width, height);
  Probes p;
  std::ifstream in(inPath, std::ios::binary);
  if (!readVector(in, p.objects) || !readVector(in, p.positions) || !readVector(in, p.normals) ||
      !readVector(in, p.pixels) || !readVector(in, p.back)) {
    std::cerr << "lightlab compare: error: " << inPath << ": not a probe file\n";
    return kExitBadInput;
  }
  std::vector<glm::vec4> colors;
  std::vector<std::uint8_t> landed;
  if (auto e = runProbes(scene, prepared, driver, p.objects, p.positions, p.normals, p.pixels,
                         p.back, colors, landed);
      !e.empty()) {
    std::cerr << "lightlab compare: error: probe (" << driver << "): " << e << "\n";
    return kExitEnvironment;
  }
  std::ofstream out(outPath, std::ios::binary);
  writeVector(out, colors);
  writeVector(out, landed);
  return out ? kExitOk : kExitBadInput;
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
