// lightlab study [SCENE…] --report DIR: error against run time.
//
// 1. Per scene, every renderer and variant — GL llvmpipe, GL softpipe (a child process: OSMesa
//    reads GALLIUM_DRIVER once per process), the reference in float (specialized on the key, on
//    the fast and the scalar path, and generic), double and long double — with its error against
//    the truth, the reference in long double (its own error is 0 by definition), and its run time:
//    context creation and first frame apart, then the median of several frames. A table and a
//    log–log chart of error against time, the Pareto front marked.
// 2. The shading study of the lecture's 7.3: flat, Gouraud and Phong on one sphere at 8 to 256
//    slices against the exact sphere (ray-cast per pixel, lit in long double), in 8-bit
//    levels, for the reference and for genuine GL (Phong by probe points): which method
//    reaches a given error fastest.
#include "common.h"

#include "compare/report.h"
#include "gl/backend.h"
#include "gl/driver.h"
#include "gl/levels.h"
#include "image/atomic_file.h"
#include "reference/lighting.h"
#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/mesh.h"
#include "scene/prepared.h"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct StudyArgs {
  std::vector<std::string> scenes;
  std::string report = "study", size;
  int runs = 5;
  int threads = 0;  // the reference's (0: every core)
  std::vector<int> slices{8, 16, 32, 64, 128, 256};
  int shadingSize = 256;
  bool noShading = false, shadingOnly = false, noSoftpipe = false;
  std::string childDriver, childOut;  // internal: one GL driver in a child process
};

// --- Timing and error ----------------------------------------------------------------------

struct Timing {
  double setup = -1;         // context creation (GL); −1: none
  double first = 0;          // the first frame
  std::vector<double> runs;  // the frames after it
  double median() const {
    if (runs.empty()) return first;
    std::vector<double> r = runs;
    std::sort(r.begin(), r.end());
    const std::size_t n = r.size();
    return n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
  }
};

json toJson(const Timing& t) {
  json j{{"first_s", t.first}, {"median_s", t.median()}, {"runs_s", t.runs}};
  if (t.setup >= 0) j["context_s"] = t.setup;
  return j;
}

// Runs f() 1 + runs times: the first frame apart, then the others.
template <class F>
Timing timeRuns(int runs, F&& f) {
  Timing t;
  for (int r = 0; r <= runs; ++r) {
    const auto start = Clock::now();
    f();
    const double s = since(start);
    if (r == 0)
      t.first = s;
    else
      t.runs.push_back(s);
  }
  return t;
}

struct ErrorStats {
  double maxAbs = 0, meanAbs = 0;   // over the channels of the pixels both cover
  std::size_t pixels = 0;           // covered by both
  std::size_t coverageDiffers = 0;  // covered by one only
  int worstX = -1, worstY = -1;
};

json toJson(const ErrorStats& e) {
  return {{"max_abs", e.maxAbs},
          {"mean_abs", e.meanAbs},
          {"pixels", e.pixels},
          {"coverage_differs", e.coverageDiffers},
          {"worst", {e.worstX, e.worstY}}};
}

// |value(i, c) − truth(i, c)| over pixels both cover, channels [0, channels).
template <class Covered, class Value, class Truth>
ErrorStats measure(int width, int height, int channels, Covered&& covered, Value&& value,
                   Truth&& truth) {
  ErrorStats e;
  long double sum = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
      const auto [a, b] = covered(i);
      if (a != b) ++e.coverageDiffers;
      if (!a || !b) continue;
      ++e.pixels;
      for (int c = 0; c < channels; ++c) {
        const long double d = std::fabs(static_cast<long double>(value(i, c)) - truth(i, c));
        sum += d;
        if (d > e.maxAbs) {
          e.maxAbs = double(d);
          e.worstX = x;
          e.worstY = y;
        }
      }
    }
  if (e.pixels) e.meanAbs = double(sum / (long double)(e.pixels * std::size_t(channels)));
  return e;
}

// --- GL: the scene drawn (flat, smooth) or probed per pixel (phong) ------------------------

struct GlOutcome {
  image::Image color;                 // RGBA (an RGBA8 buffer as bytes / 255), row 0 at the top
  std::vector<std::uint8_t> covered;  // per pixel
  Timing timing;
  double interpolation = 0;  // phong: of each frame, the reference's per-pixel surface (median)
  std::size_t misses = 0;    // phong: probes that did not land on their pixel
  std::string renderer, version, error;
  int exitCode = kExitOk;
};

// Genuine GL on OSMesa with `driver` (the process's: selectDriver first). Flat and smooth
// scenes are drawn; a phong scene is GL's own equation at one probe point per pixel (the
// reference's interpolated eye position and normal, levels.h). Coverage: for a float buffer
// cleared to −1 (no lit colour is negative, §2.14.6) a pixel is covered when its alpha is not
// −1; for RGBA8 the caller clears to alpha 0 and its materials have alpha 1.
GlOutcome runGl(const scene::Scene& sceneIn, const scene::PreparedScene& prepared,
                const std::string& driver, int runs, gl::PixelFormat format, int threads) {
  GlOutcome out;
  scene::Scene s = sceneIn;
  if (format == gl::PixelFormat::RGBA32F) s.image.background = glm::vec4(-1.0f);
  const bool phong = s.render.shade == scene::Shade::Phong;
  gl::BackendOptions options;
  options.kind = gl::BackendKind::OSMesa;
  options.driver = driver;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = format;
  const auto start = Clock::now();
  gl::BackendResult created = gl::createBackend(options);
  const double setup = since(start);
  if (!created.backend) {
    out.error = created.error;
    out.exitCode = kExitEnvironment;
    return out;
  }
  gl::Backend& backend = *created.backend;
  out.renderer = backend.info().renderer;
  out.version = backend.info().version;
  const std::size_t pixels = std::size_t(prepared.width) * std::size_t(prepared.height);
  out.color = image::Image(prepared.width, prepared.height);
  out.covered.assign(pixels, 0);
  if (!phong) {
    gl::Driver glDriver(backend);
    gl::DrawOptions drawOptions;
    drawOptions.traceData = false;  // no copies of the arrays: timing the calls, not the trace
    out.timing = timeRuns(runs, [&] {
      if (!out.error.empty()) return;
      gl::DrawResult drawn = glDriver.draw(s, prepared, drawOptions);
      if (!drawn.ok()) {
        out.error = drawn.error;
        out.exitCode = kExitFailed;
        return;
      }
      if (std::string e = backend.readPixels(out.color.pixels.data()); !e.empty()) {
        out.error = "reading the pixels back: " + e;
        out.exitCode = kExitFailed;
      }
    });
    for (std::size_t i = 0; i < pixels; ++i) {
      const float alpha = out.color.pixels[i * 4 + 3];
      out.covered[i] = format == gl::PixelFormat::RGBA32F ? alpha != -1.0f : alpha != 0.0f;
    }
  } else {
    // Each frame: the surface (eye position and unit normal interpolated per pixel by the
    // reference's rasterizer, GL's own rules; flat, since only the surface is kept), then
    // GL's equation at one probe point per covered pixel.
    reference::RenderOptions ro;
    ro.shade = scene::Shade::Flat;
    ro.keepSurface = true;
    ro.threads = threads;
    std::vector<std::uint32_t> objects;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::ivec2> at;
    std::vector<std::uint8_t> back;
    std::vector<std::size_t> pixelOf;
    std::vector<double> surfaceSeconds;
    gl::ProbeResult probed;
    out.timing = timeRuns(runs, [&] {
      if (!out.error.empty()) return;
      const auto t0 = Clock::now();
      const reference::RenderOutput<float> surface = reference::render<float>(s, prepared, ro);
      objects.clear();
      positions.clear();
      normals.clear();
      at.clear();
      back.clear();
      pixelOf.clear();
      for (int y = 0; y < prepared.height; ++y)
        for (int x = 0; x < prepared.width; ++x) {
          const std::size_t i = surface.index(x, y);
          if (surface.object[i] == reference::kNoObject) continue;
          objects.push_back(std::uint32_t(surface.object[i]));
          positions.push_back(surface.eyePosition[i]);
          normals.push_back(surface.eyeNormal[i]);
          at.emplace_back(x, y);
          back.push_back(s.model.twoSide && !surface.frontFacing[i] ? 1 : 0);
          pixelOf.push_back(i);
        }
      surfaceSeconds.push_back(since(t0));
      probed = gl::probePoints(backend, s, prepared, objects, positions, normals, at, back);
      if (!probed.ok()) {
        out.error = probed.error;
        out.exitCode = kExitFailed;
      }
    });
    if (surfaceSeconds.size() > 1) surfaceSeconds.erase(surfaceSeconds.begin());  // the first
    std::sort(surfaceSeconds.begin(), surfaceSeconds.end());
    if (!surfaceSeconds.empty()) out.interpolation = surfaceSeconds[surfaceSeconds.size() / 2];
    if (out.error.empty()) {
      out.color = probed.image;
      for (std::size_t k = 0; k < pixelOf.size(); ++k) {
        if (!probed.landed[k]) continue;
        out.covered[pixelOf[k]] = 1;
        const glm::vec4& c = probed.colors[k];
        for (int ch = 0; ch < 4; ++ch) out.color.pixels[pixelOf[k] * 4 + std::size_t(ch)] = c[ch];
      }
      out.misses = probed.misses;
    }
  }
  out.timing.setup = setup;
  return out;
}

// The child: one driver, the scene, a raw float image (alpha −1 where not covered) and one
// JSON line on stdout.
int runChild(const StudyArgs& a) {
  selectDriver(a.childDriver);
  json line;
  auto fail = [&](const std::string& e, int code) {
    line = {{"ok", false}, {"error", e}, {"exit", code}};
    std::cout << line.dump() << "\n";
    return code;
  };
  if (a.scenes.size() != 1) return fail("the child renders one scene", kExitBadInput);
  auto scene = loadSceneArg(a.scenes[0]);
  if (!scene) return fail("cannot load the scene", kExitBadInput);
  int width = 0, height = 0;
  std::string error;
  if (!a.size.empty() && !parseSize(a.size, width, height, error))
    return fail(error, kExitBadInput);
  const scene::PreparedScene prepared = scene::prepare(*scene, width, height);
  GlOutcome g = runGl(*scene, prepared, a.childDriver, a.runs, gl::PixelFormat::RGBA32F, a.threads);
  if (!g.error.empty()) return fail(g.error, g.exitCode);
  for (std::size_t i = 0; i < g.covered.size(); ++i)
    if (!g.covered[i]) g.color.pixels[i * 4 + 3] = -1.0f;
  const fs::path file = fs::path(a.childOut) / "gl.f32";
  std::ofstream f(file, std::ios::binary);
  f.write(reinterpret_cast<const char*>(g.color.pixels.data()),
          std::streamsize(g.color.pixels.size() * sizeof(float)));
  if (!f) return fail("cannot write " + file.string(), kExitBadInput);
  line = {{"ok", true},
          {"renderer", g.renderer},
          {"version", g.version},
          {"timing", toJson(g.timing)},
          {"interpolation_s", g.interpolation},
          {"misses", g.misses},
          {"width", prepared.width},
          {"height", prepared.height}};
  std::cout << line.dump() << "\n";
  return kExitOk;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `lightlab study --child-driver D` on one scene and reads back its image and timing.
GlOutcome askChild(const std::string& sceneArg, const std::string& driver, const StudyArgs& a,
                   const fs::path& dir, int width, int height) {
  GlOutcome out;
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    out.error = "cannot find this program's path (" + ec.message() + ")";
    return out;
  }
  fs::create_directories(dir, ec);
  std::string cmd = shellQuote(self) + " study --child-driver " + driver + " --child-out " +
                    shellQuote(dir.string()) + " --runs " + std::to_string(a.runs) + " --threads " +
                    std::to_string(a.threads) + " --size " + std::to_string(width) + "x" +
                    std::to_string(height) + " " + shellQuote(sceneArg) + " 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    out.error = "cannot start a child process";
    return out;
  }
  std::string text;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), int(buf.size()), pipe)) text += buf.data();
  const int status = ::pclose(pipe);
  json line;
  try {
    line = json::parse(text);
  } catch (const json::exception&) {
    out.error = "the child process failed (status " + std::to_string(status) + ")";
    return out;
  }
  if (!line.value("ok", false)) {
    out.error = line.value("error", std::string("the child process failed"));
    out.exitCode = line.value("exit", kExitFailed);
    return out;
  }
  out.renderer = line.value("renderer", "");
  out.version = line.value("version", "");
  const json& t = line["timing"];
  out.timing.first = t.value("first_s", 0.0);
  out.timing.setup = t.value("context_s", -1.0);
  for (double r : t["runs_s"]) out.timing.runs.push_back(r);
  out.interpolation = line.value("interpolation_s", 0.0);
  out.misses = line.value("misses", std::size_t(0));
  out.color = image::Image(width, height);
  const fs::path file = dir / "gl.f32";
  std::ifstream f(file, std::ios::binary);
  f.read(reinterpret_cast<char*>(out.color.pixels.data()),
         std::streamsize(out.color.pixels.size() * sizeof(float)));
  if (!f) {
    out.error = "cannot read the child's image " + file.string();
    return out;
  }
  fs::remove(file, ec);
  out.covered.resize(std::size_t(width) * std::size_t(height));
  for (std::size_t i = 0; i < out.covered.size(); ++i)
    out.covered[i] = out.color.pixels[i * 4 + 3] != -1.0f;
  return out;
}

// --- Part 1: the scenes --------------------------------------------------------------------

struct Variant {
  std::string name;    // "GL llvmpipe", "reference float (specialized)", …
  std::string detail;  // how it was made
  bool gl = false, truth = false, ran = false, pareto = false;
  std::string why;  // not run, or failed: why
  Timing timing;
  double interpolation = 0;  // GL phong: of each frame, the surface interpolation (median)
  ErrorStats error;
  std::string renderer;
  double time() const { return timing.median(); }
};

struct SceneStudy {
  std::string name, title, hash, arg, error;
  int width = 0, height = 0;
  std::size_t triangles = 0;
  bool models = false, phong = false;
  std::vector<std::string> refusals;
  std::vector<Variant> variants;
};

// Marks (flag(p) = true) the points no other point beats in both time and error.
template <class P, class Time, class Error, class Flag>
void markPareto(std::vector<P*>& points, Time&& time, Error&& error, Flag&& flag) {
  for (P* p : points) {
    flag(*p) = true;
    for (const P* q : points) {
      if (q == p) continue;
      const bool noWorse = time(*q) <= time(*p) && error(*q) <= error(*p);
      const bool better = time(*q) < time(*p) || error(*q) < error(*p);
      if (noWorse && better) {
        flag(*p) = false;
        break;
      }
    }
  }
}

SceneStudy studyScene(const scene::Scene& s, const std::string& arg, const std::string& text,
                      const StudyArgs& a, int width, int height, const fs::path& childDir,
                      Progress& progress) {
  SceneStudy st;
  st.name = s.name;
  st.title = s.info.title;
  st.arg = arg;
  st.hash = sceneHash(text);
  st.refusals = scene::glRefusals(s);
  st.models = reference::usesModels(s);
  st.phong = s.render.shade == scene::Shade::Phong;
  for (const auto& o : s.objects) st.triangles += scene::triangleCount(o.mesh);
  const scene::PreparedScene prepared = scene::prepare(s, width, height);
  st.width = prepared.width;
  st.height = prepared.height;
  reference::RenderOptions ro;
  ro.threads = a.threads;

  // The truth: the reference in long double (its models where the scene asks for them).
  progress.step(s.name + ": reference long double (truth)");
  reference::RenderOutput<long double> truth;
  Variant tv;
  tv.name = "reference long double (truth)";
  tv.detail = st.models ? "renderScene<long double>: the lecture's models" : "render<long double>";
  tv.truth = true;
  tv.timing =
      timeRuns(a.runs, [&] { truth = reference::renderScene<long double>(s, prepared, ro); });
  if (!truth.error.empty()) {
    st.error = "reference: " + truth.error;
    return st;
  }
  tv.ran = true;
  const auto truthCovered = [&](std::size_t i) { return truth.object[i] != reference::kNoObject; };
  const auto truthValue = [&](std::size_t i, int c) { return truth.colorT[i][c]; };

  auto addReference = [&]<class T>(std::string name, std::string detail, auto&& renderIt) {
    progress.step(s.name + ": " + name);
    Variant v;
    v.name = std::move(name);
    v.detail = std::move(detail);
    reference::RenderOutput<T> out;
    v.timing = timeRuns(a.runs, [&] { out = renderIt(); });
    if (!out.error.empty()) {
      v.why = out.error;
    } else {
      v.ran = true;
      v.error = measure(
          st.width, st.height, 4,
          [&](std::size_t i) {
            return std::pair{out.object[i] != reference::kNoObject, truthCovered(i)};
          },
          [&](std::size_t i, int c) { return out.colorT[i][c]; }, truthValue);
    }
    st.variants.push_back(std::move(v));
  };

  // GL: llvmpipe here, softpipe in a child process.
  for (const std::string driver : {"llvmpipe", "softpipe"}) {
    Variant v;
    v.gl = true;
    v.name = "GL " + driver;
    v.detail = st.phong ? "OSMesa, RGBA32F; phong: GL's equation at one probe point per pixel "
                          "(the reference's interpolated surface)"
                        : "OSMesa, RGBA32F, the scene drawn by the Driver";
    progress.step(s.name + ": " + v.name);
    if (!st.refusals.empty()) {
      v.why = "GL refuses the scene: " + st.refusals.front() +
              (st.refusals.size() > 1 ? " (and " + std::to_string(st.refusals.size() - 1) + " more)"
                                      : "");
    } else if (driver == "softpipe" && a.noSoftpipe) {
      v.why = "not run (--no-softpipe)";
    } else {
      GlOutcome g = driver == "llvmpipe"
                        ? runGl(s, prepared, driver, a.runs, gl::PixelFormat::RGBA32F, a.threads)
                        : askChild(arg, driver, a, childDir, st.width, st.height);
      if (!g.error.empty()) {
        v.why = g.error;
      } else {
        v.ran = true;
        v.renderer = g.renderer + " — " + g.version;
        v.timing = g.timing;
        v.interpolation = g.interpolation;
        if (g.misses) v.detail += "; " + std::to_string(g.misses) + " probes missed their pixel";
        v.error = measure(
            st.width, st.height, 4,
            [&](std::size_t i) {
              return std::pair{g.covered[i] != 0, truthCovered(i)};
            },
            [&](std::size_t i, int c) { return g.color.pixels[i * 4 + std::size_t(c)]; },
            truthValue);
      }
    }
    st.variants.push_back(std::move(v));
  }

  if (!st.models) {
    addReference.template operator()<float>(
        "reference float (specialized)",
        "render<float>: the equation specialized on the LightingKey (lighting.h)",
        [&] { return reference::render<float>(s, prepared, ro); });
    addReference.template operator()<float>(
        "reference float (generic)",
        "renderWith<float>, Lighting::shadeGeneric: every term, kinds decided at run time", [&] {
          std::vector<std::shared_ptr<const reference::Lighting<float>>> lighting;
          for (std::size_t o = 0; o < s.objects.size(); ++o)
            lighting.push_back(std::make_shared<const reference::Lighting<float>>(
                reference::makeSetup<float>(s, prepared, o)));
          const reference::ShaderFactory<float> shaders = [&](std::size_t o) {
            auto l = lighting.at(o);
            return reference::PointShader<float>(
                [l](const glm::vec4& p, const glm::vec3& n, bool back) {
                  const reference::LitColor<float> c = l->shadeGeneric(p, n, back);
                  return reference::ShadedColor<float>{c.primary, c.secondary};
                });
          };
          return reference::renderWith<float>(s, prepared, ro, shaders);
        });
    reference::RenderOptions scalar = ro;
    scalar.path = reference::RenderPath::Scalar;
    addReference.template operator()<float>(
        "reference float (specialized, scalar path)",
        "render<float> on RenderPath::Scalar: one vertex and one pixel at a time (the fast "
        "path's check; the same bits)",
        [&] { return reference::render<float>(s, prepared, scalar); });
  } else {
    addReference.template operator()<float>(
        "reference float (models)", "renderScene<float>: the lecture's models (models.h)",
        [&] { return reference::renderScene<float>(s, prepared, ro); });
  }
  addReference.template operator()<double>(
      "reference double", st.models ? "renderScene<double>" : "render<double>",
      [&] { return reference::renderScene<double>(s, prepared, ro); });
  st.variants.push_back(std::move(tv));

  std::vector<Variant*> points;
  for (Variant& v : st.variants)
    if (v.ran && !v.truth) points.push_back(&v);
  markPareto(
      points, [](const Variant& v) { return v.time(); },
      [](const Variant& v) { return v.error.maxAbs; },
      [](Variant& v) -> bool& { return v.pareto; });
  return st;
}

// --- Part 2: the shading study (7.3) ---------------------------------------------------------

struct ShadingPoint {
  std::string renderer;  // "reference float" | "GL llvmpipe"
  std::string method;    // "flat" | "gouraud" | "phong"
  int slices = 0, stacks = 0;
  std::size_t triangles = 0;
  Timing timing;
  double interpolation = 0;  // GL phong: of each frame, the surface interpolation (median)
  // In 8-bit levels, over the RGB of the pixels both cover: kMax the largest, kInterior the
  // largest away from the silhouettes (the pixel and its 8 neighbours covered by both), kMean.
  std::array<double, 3> error{};
  std::array<bool, 3> pareto{};
  std::size_t pixels = 0, interiorPixels = 0, coverageDiffers = 0, misses = 0;
  bool ran = false;
  std::string why;
  double time() const { return timing.median(); }
};

enum Metric { kMax = 0, kInterior = 1, kMean = 2 };
const char* kMetricNames[] = {"max error", "max error away from the silhouette", "mean error"};

struct ShadingStudy {
  std::string error, glRenderer, scene;
  int size = 0;
  double glContext = -1;
  std::size_t exactPixels = 0;
  std::vector<ShadingPoint> points;
  std::string glMissing;  // why there is no GL part
};

scene::Shade shadeOf(const std::string& method) {
  if (method == "flat") return scene::Shade::Flat;
  if (method == "phong") return scene::Shade::Phong;
  return scene::Shade::Smooth;
}

// The exact sphere: for each pixel centre the eye-space ray (ortho or perspective, row 0 at
// the top), its first hit on the true sphere (centre and radius from the object's model matrix;
// a rigid view keeps the radius), the true normal (P − C)/r, lit by GL's equation in long
// double, quantized to 8 bits as llvmpipe writes RGBA8. Covered where the ray hits.
struct ExactImage {
  std::vector<std::array<std::uint8_t, 3>> levels;
  std::vector<std::uint8_t> covered;
};

ExactImage exactSphere(const scene::Scene& s, const scene::PreparedScene& prepared) {
  using L = long double;
  using V = glm::vec<3, long double>;
  ExactImage e;
  const int w = prepared.width, h = prepared.height;
  e.levels.assign(std::size_t(w) * std::size_t(h), {0, 0, 0});
  e.covered.assign(std::size_t(w) * std::size_t(h), 0);
  const glm::mat4& m = prepared.objects.at(0).eyeFromObject;
  const V centre{L(m[3][0]), L(m[3][1]), L(m[3][2])};
  const scene::Object& o = s.objects.at(0);
  const L radius = L(o.scale.x);  // uniform scale (the study's sphere has scale 1)
  const reference::Lighting<L> lighting(reference::makeSetup<L>(s, prepared, 0));
  const scene::Camera& c = s.camera;
  const L aspect = L(w) / L(h);
  const L tanHalf = std::tan(L(c.fovY) * 3.141592653589793238462643383279502884L / 360.0L);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const L nx = 2.0L * (L(x) + 0.5L) / L(w) - 1.0L;  // NDC of the pixel centre
      const L ny = 1.0L - 2.0L * (L(y) + 0.5L) / L(h);  // row 0 at the top
      V origin, dir;
      if (c.projection == scene::Projection::Ortho) {
        const glm::vec4& b = c.ortho;  // left, right, bottom, top
        origin = V(L(b[0]) + (nx + 1.0L) * 0.5L * (L(b[1]) - L(b[0])),
                   L(b[2]) + (ny + 1.0L) * 0.5L * (L(b[3]) - L(b[2])), 0.0L);
        dir = V(0.0L, 0.0L, -1.0L);
      } else {
        origin = V(0.0L);
        dir = V(nx * tanHalf * aspect, ny * tanHalf, -1.0L);
        dir = dir / std::sqrt(glm::dot(dir, dir));
      }
      // |origin + t·dir − centre|² = r²: t² + 2t(dir·oc) + |oc|² − r² = 0 (|dir| = 1)
      const V oc = origin - centre;
      const L bHalf = glm::dot(dir, oc);
      const L disc = bHalf * bHalf - (glm::dot(oc, oc) - radius * radius);
      if (disc < 0) continue;
      const L t = -bHalf - std::sqrt(disc);
      if (t < 0) continue;
      const V p = origin + t * dir;
      const V n = (p - centre) / radius;
      const reference::LitColor<L> lit = lighting.shade(glm::vec<4, L>(p, 1.0L), n, false);
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      e.covered[i] = 1;
      for (int k = 0; k < 3; ++k) e.levels[i][k] = reference::toUnorm8<L>(lit.primary[k]);
    }
  return e;
}

// The study's scene: shading-gouraud's light, light model and material on one sphere at the
// origin, poles up, filling an ortho view (the lecture's case where flat shading is valid:
// directional light, parallel projection).
std::optional<scene::Scene> shadingScene(int size) {
  std::optional<scene::Scene> base = loadSceneArg("shading-gouraud");
  if (!base || base->objects.empty()) return std::nullopt;
  scene::Scene s = *base;
  s.name = "shading-study";
  s.objects.resize(1);
  s.objects[0].translate = glm::vec3(0.0f);
  s.camera.ortho = glm::vec4(-1.1f, 1.1f, -1.1f, 1.1f);
  s.image.width = s.image.height = size;
  s.image.background = glm::vec4(0.0f);  // alpha 0: GL's coverage in RGBA8 (materials alpha 1)
  return s;
}

ShadingStudy studyShading(const StudyArgs& a, Progress& progress) {
  ShadingStudy st;
  std::optional<scene::Scene> base = shadingScene(a.shadingSize);
  if (!base) {
    st.error = "the built-in scene shading-gouraud is missing";
    return st;
  }
  st.scene = "shading-gouraud's sphere, light and material; one sphere, ortho ±1.1, " +
             std::to_string(a.shadingSize) + "² pixels";
  st.size = a.shadingSize;
  const scene::PreparedScene basePrepared = scene::prepare(*base);
  progress.step("shading: the exact sphere");
  const ExactImage exact = exactSphere(*base, basePrepared);
  st.exactPixels = std::size_t(std::count(exact.covered.begin(), exact.covered.end(), 1));

  gl::BackendOptions options;
  options.width = options.height = a.shadingSize;
  options.format = gl::PixelFormat::RGBA8;
  options.driver = "llvmpipe";
  const auto t0 = Clock::now();
  gl::BackendResult created = gl::createBackend(options);
  st.glContext = since(t0);
  if (!created.backend) st.glMissing = "no GL context: " + created.error;
  if (created.backend)
    st.glRenderer = created.backend->info().renderer + " — " + created.backend->info().version;
  const bool haveGl = created.backend != nullptr;
  created.backend.reset();  // each point creates its own (runGl)

  const int side = a.shadingSize;
  auto levelsError = [&](ShadingPoint& p, auto&& covered, auto&& level) {
    std::vector<std::uint8_t> both(exact.covered.size());
    for (std::size_t i = 0; i < both.size(); ++i) {
      const bool c = covered(i);
      if (c != (exact.covered[i] != 0)) ++p.coverageDiffers;
      both[i] = c && exact.covered[i];
    }
    long double sum = 0;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(side) + std::size_t(x);
        if (!both[i]) continue;
        bool interior = x > 0 && y > 0 && x + 1 < side && y + 1 < side;
        for (int dy = -1; dy <= 1 && interior; ++dy)
          for (int dx = -1; dx <= 1 && interior; ++dx)
            interior = both[std::size_t(y + dy) * std::size_t(side) + std::size_t(x + dx)] != 0;
        ++p.pixels;
        p.interiorPixels += interior ? 1 : 0;
        for (int k = 0; k < 3; ++k) {
          const double d = std::abs(int(level(i, k)) - int(exact.levels[i][std::size_t(k)]));
          sum += d;
          p.error[kMax] = std::max(p.error[kMax], d);
          if (interior) p.error[kInterior] = std::max(p.error[kInterior], d);
        }
      }
    if (p.pixels) p.error[kMean] = double(sum / (long double)(3 * p.pixels));
  };

  for (int slices : a.slices) {
    scene::Scene s = *base;
    s.objects[0].mesh.slices = slices;
    s.objects[0].mesh.stacks = slices / 2 + 1;
    const scene::PreparedScene prepared = scene::prepare(s);
    for (const std::string method : {"flat", "gouraud", "phong"}) {
      s.render.shade = shadeOf(method);
      ShadingPoint base;
      base.method = method;
      base.slices = slices;
      base.stacks = slices / 2 + 1;
      base.triangles = scene::triangleCount(s.objects[0].mesh);

      progress.step("shading: reference " + method + " " + std::to_string(slices));
      ShadingPoint r = base;
      r.renderer = "reference float";
      reference::RenderOptions ro;
      ro.rgba8 = true;
      ro.threads = a.threads;
      reference::RenderOutput<float> out;
      r.timing = timeRuns(a.runs, [&] { out = reference::render<float>(s, prepared, ro); });
      if (out.error.empty()) {
        r.ran = true;
        levelsError(
            r, [&](std::size_t i) { return out.object[i] != reference::kNoObject; },
            [&](std::size_t i, int k) { return out.color8.pixels[i * 4 + std::size_t(k)]; });
      } else {
        r.why = out.error;
      }
      st.points.push_back(r);

      progress.step("shading: GL " + method + " " + std::to_string(slices));
      ShadingPoint g = base;
      g.renderer = "GL llvmpipe";
      if (!haveGl) {
        g.why = st.glMissing;
      } else {
        GlOutcome o = runGl(s, prepared, "llvmpipe", a.runs, gl::PixelFormat::RGBA8, a.threads);
        if (!o.error.empty()) {
          g.why = o.error;
        } else {
          g.ran = true;
          g.timing = o.timing;
          g.timing.setup = -1;  // one context per point here; its creation is reported once
          g.interpolation = o.interpolation;
          g.misses = o.misses;
          levelsError(
              g, [&](std::size_t i) { return o.covered[i] != 0; },
              [&](std::size_t i, int k) {
                return std::uint8_t(std::lrint(o.color.pixels[i * 4 + std::size_t(k)] * 255.0f));
              });
        }
      }
      st.points.push_back(g);
    }
  }
  std::vector<ShadingPoint*> ran;
  for (ShadingPoint& p : st.points)
    if (p.ran) ran.push_back(&p);
  for (int m : {kMax, kInterior, kMean})
    markPareto(
        ran, [](const ShadingPoint& p) { return p.time(); },
        [m](const ShadingPoint& p) { return p.error[std::size_t(m)]; },
        [m](ShadingPoint& p) -> bool& { return p.pareto[std::size_t(m)]; });
  return st;
}

// For each threshold, the fastest point whose error is at most it.
struct Fastest {
  double threshold = 0;
  const ShadingPoint* best = nullptr;
  std::map<std::string, const ShadingPoint*> perSeries;  // "renderer method" → fastest
};

std::vector<Fastest> fastest(const ShadingStudy& st, Metric metric,
                             const std::vector<double>& thresholds) {
  std::vector<Fastest> out;
  for (double t : thresholds) {
    Fastest f;
    f.threshold = t;
    for (const ShadingPoint& p : st.points) {
      if (!p.ran) continue;
      if (p.error[std::size_t(metric)] > t) continue;
      const std::string key = p.renderer + " " + p.method;
      auto& s = f.perSeries[key];
      if (!s || p.time() < s->time()) s = &p;
      if (!f.best || p.time() < f.best->time()) f.best = &p;
    }
    out.push_back(f);
  }
  return out;
}

// --- The report: SVG charts and HTML ----------------------------------------------------------

struct ChartPoint {
  double x = 0, y = 0;
  std::string label, tip;
  bool pareto = false;
};
struct ChartSeries {
  std::string name, colour;
  bool dashed = false, line = false;
  std::vector<ChartPoint> points;
};

std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// A log–log scatter: x time (s, shown in ms), y error; y = 0 is drawn on the bottom edge
// (below the smallest decade), hollow. The Pareto front: ringed points joined by a step line.
std::string logLogChart(const std::vector<ChartSeries>& series, const std::string& yLabel,
                        double yZeroFloor) {
  const double width = 820, height = 400, left = 70, right = 180, top = 16, bottom = 46;
  double x0 = std::numeric_limits<double>::max(), x1 = 0, y0 = x0, y1 = 0;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      if (p.y > 0) {
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
    }
  if (x1 <= 0) return "<p>(no points to chart)</p>";
  if (y1 <= 0) y0 = y1 = yZeroFloor;
  const double lx0 = std::floor(std::log10(x0)), lx1 = std::ceil(std::log10(x1) + 1e-9);
  const double ly0 = std::floor(std::log10(y0)) - 1, ly1 = std::ceil(std::log10(y1) + 1e-9);
  const double pw = width - left - right, ph = height - top - bottom;
  auto X = [&](double v) { return left + (std::log10(v) - lx0) / std::max(lx1 - lx0, 1.0) * pw; };
  auto Y = [&](double v) {
    const double l = v > 0 ? std::log10(v) : ly0;
    return top + (ly1 - l) / std::max(ly1 - ly0, 1.0) * ph;
  };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
    << "' role='img' font-family='system-ui,sans-serif' font-size='11'>"
    << "<rect x='" << left << "' y='" << top << "' width='" << pw << "' height='" << ph
    << "' fill='#fff' stroke='#999'/>";
  for (double l = lx0; l <= lx1; ++l) {
    const double x = X(std::pow(10, l));
    o << "<line x1='" << x << "' y1='" << top << "' x2='" << x << "' y2='" << top + ph
      << "' stroke='#eee'/><text x='" << x << "' y='" << top + ph + 14 << "' text-anchor='middle'>"
      << fmt(std::pow(10, l) * 1e3) << "</text>";
  }
  for (double l = ly0; l <= ly1; ++l) {
    const double y = Y(std::pow(10, l));
    o << "<line x1='" << left << "' y1='" << y << "' x2='" << left + pw << "' y2='" << y
      << "' stroke='#eee'/><text x='" << left - 4 << "' y='" << y + 4 << "' text-anchor='end'>"
      << (l == ly0 ? "0" : "1e" + fmt(l)) << "</text>";
  }
  o << "<text x='" << left + pw / 2 << "' y='" << height - 8
    << "' text-anchor='middle'>run time (ms, median; log)</text><text transform='translate(14,"
    << top + ph / 2 << ") rotate(-90)' text-anchor='middle'>" << compare::htmlEscape(yLabel)
    << " (log)</text>";
  // The Pareto front, over every series.
  std::vector<ChartPoint> front;
  for (const auto& s : series)
    for (const auto& p : s.points)
      if (p.pareto) front.push_back(p);
  std::sort(front.begin(), front.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  if (front.size() > 1) {
    o << "<polyline fill='none' stroke='#d33' stroke-width='1' stroke-dasharray='4 3' points='";
    for (std::size_t i = 0; i < front.size(); ++i) {
      if (i) o << X(front[i].x) << "," << Y(front[i - 1].y) << " ";
      o << X(front[i].x) << "," << Y(front[i].y) << " ";
    }
    o << "'/>";
  }
  double ly = top + 6;
  for (const auto& s : series) {
    if (s.line && s.points.size() > 1) {
      o << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='1.2'"
        << (s.dashed ? " stroke-dasharray='5 3'" : "") << " points='";
      for (const auto& p : s.points) o << X(p.x) << "," << Y(p.y) << " ";
      o << "'/>";
    }
    for (const auto& p : s.points) {
      const double x = X(p.x), y = Y(p.y);
      if (p.pareto)
        o << "<circle cx='" << x << "' cy='" << y << "' r='7' fill='none' stroke='#d33'/>";
      o << "<circle cx='" << x << "' cy='" << y << "' r='3.5' fill='"
        << (p.y > 0 ? s.colour : "#fff") << "' stroke='" << s.colour << "'><title>"
        << compare::htmlEscape(p.tip) << "</title></circle>";
      if (!p.label.empty())
        o << "<text x='" << x + 5 << "' y='" << y - 5 << "' font-size='9' fill='" << s.colour
          << "'>" << compare::htmlEscape(p.label) << "</text>";
    }
    o << "<line x1='" << width - right + 10 << "' y1='" << ly << "' x2='" << width - right + 28
      << "' y2='" << ly << "' stroke='" << s.colour << "' stroke-width='2'"
      << (s.dashed ? " stroke-dasharray='5 3'" : "") << "/><circle cx='" << width - right + 19
      << "' cy='" << ly << "' r='3' fill='" << s.colour << "'/><text x='" << width - right + 33
      << "' y='" << ly + 4 << "'>" << compare::htmlEscape(s.name) << "</text>";
    ly += 15;
  }
  o << "<circle cx='" << width - right + 19 << "' cy='" << ly << "' r='7' fill='none' "
    << "stroke='#d33'/><text x='" << width - right + 33 << "' y='" << ly + 4
    << "'>Pareto front</text></svg>";
  return o.str();
}

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"};

std::string msCell(double seconds) { return seconds < 0 ? "—" : compare::formatMs(seconds); }

std::string sceneSection(const SceneStudy& st) {
  std::ostringstream h;
  h << "<h3 id='" << compare::htmlEscape(st.name) << "'>" << compare::htmlEscape(st.name)
    << "</h3><p class=sub>" << compare::htmlEscape(st.title) << " — " << st.width << "×"
    << st.height << ", " << st.triangles << " triangles"
    << (st.phong ? ", Phong shading (GL: probe points)" : "")
    << (st.models ? ", the lecture's models (reference only)" : "") << ". Scene hash " << st.hash
    << ".</p>";
  if (!st.error.empty()) return h.str() + "<p class=fail>" + compare::htmlEscape(st.error) + "</p>";
  h << "<table><tr><th>variant</th><th>max |error|</th><th>mean |error|</th><th>in 8-bit "
       "levels (max)</th><th>pixels</th><th>coverage differs</th><th>context</th><th>first "
       "frame</th><th>median frame</th><th>Pareto</th><th style='text-align:left'>how</th></tr>";
  for (const Variant& v : st.variants) {
    h << "<tr><td style='text-align:left'>" << compare::htmlEscape(v.name) << "</td>";
    if (!v.ran) {
      h << "<td colspan=9 style='text-align:left'>" << compare::htmlEscape(v.why)
        << "</td><td></td></tr>";
      continue;
    }
    if (v.truth)
      h << "<td colspan=5>0 by definition: the truth</td>";
    else
      h << "<td>" << fmt(v.error.maxAbs) << "</td><td>" << fmt(v.error.meanAbs) << "</td><td>"
        << fmt(v.error.maxAbs * 255) << "</td><td>" << v.error.pixels << "</td><td>"
        << v.error.coverageDiffers << "</td>";
    h << "<td>" << msCell(v.timing.setup) << "</td><td>" << msCell(v.timing.first) << "</td><td>"
      << msCell(v.timing.median())
      << (v.interpolation > 0 ? " (surface " + compare::formatMs(v.interpolation) + ")" : "")
      << "</td><td>" << (v.pareto ? "●" : "") << "</td><td style='text-align:left'>"
      << compare::htmlEscape(v.detail + (v.renderer.empty() ? "" : "; " + v.renderer))
      << "</td></tr>";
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
                        v.name + ": " + fmt(v.error.maxAbs) + " in " + compare::formatMs(v.time()),
                        v.pareto});
    series.push_back(s);
  }
  h << "<div>" << logLogChart(series, "max |error| against long double", 1e-20) << "</div>";
  return h.str();
}

const std::array<std::vector<double>, 3> kThresholds{
    {{64, 32, 16, 8, 4, 2, 1}, {32, 16, 8, 4, 2, 1}, {8, 4, 2, 1, 0.5, 0.25}}};

std::string methodName(const std::string& m) {
  return m == "gouraud" ? "Gouraud" : m == "phong" ? "Phong" : "flat";
}

// The answer in words, per threshold: the fastest point, then each method's cheapest (any
// renderer), or that it does not get there within the tessellations tried.
std::vector<std::string> conclusion(const ShadingStudy& st, Metric metric,
                                    const std::vector<Fastest>& rows) {
  int maxSlices = 0;
  for (const ShadingPoint& p : st.points) maxSlices = std::max(maxSlices, p.slices);
  std::vector<std::string> lines;
  for (const Fastest& f : rows) {
    std::string line = std::string(kMetricNames[metric]) + " ≤ " + fmt(f.threshold) + " levels: ";
    if (!f.best) {
      lines.push_back(line + "no method reaches it by " + std::to_string(maxSlices) + " slices.");
      continue;
    }
    line += f.best->renderer + " " + methodName(f.best->method) + " at " +
            std::to_string(f.best->slices) + " slices is fastest (" +
            compare::formatMs(f.best->time()) + ")";
    for (const std::string m : {"flat", "gouraud", "phong"}) {
      if (m == f.best->method) continue;
      const ShadingPoint* best = nullptr;
      for (const auto& [key, q] : f.perSeries)
        if (q && q->method == m && (!best || q->time() < best->time())) best = q;
      line += "; " + methodName(m) +
              (best ? " needs " + std::to_string(best->slices) + " slices (" + best->renderer +
                          ", " + compare::formatMs(best->time()) + ")"
                    : " does not reach it by " + std::to_string(maxSlices) + " slices");
    }
    lines.push_back(line + ".");
  }
  return lines;
}

std::string shadingSection(const ShadingStudy& st,
                           const std::array<std::vector<Fastest>, 3>& answers) {
  std::ostringstream h;
  h << "<h2 id=shading>The shading study (7.3): flat, Gouraud, Phong against the exact "
       "sphere</h2>";
  if (!st.error.empty()) return h.str() + "<p class=fail>" + compare::htmlEscape(st.error) + "</p>";
  h << "<p class=sub>" << compare::htmlEscape(st.scene)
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
    h << " GL: " << compare::htmlEscape(st.glRenderer) << ", context created in "
      << compare::formatMs(st.glContext) << " (each point creates its own).";
  if (!st.glMissing.empty()) h << " GL: " << compare::htmlEscape(st.glMissing) << ".";
  h << "</p><h3>The answer</h3><ul>";
  for (Metric m : {kInterior, kMean})
    for (const std::string& line : conclusion(st, m, answers[m]))
      h << "<li>" << compare::htmlEscape(line) << "</li>";
  h << "</ul>";
  std::vector<std::string> keys;
  for (const ShadingPoint& p : st.points) {
    const std::string key = p.renderer + " " + p.method;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  for (Metric m : {kInterior, kMean, kMax}) {
    h << "<h3>Which method reaches a given " << kMetricNames[m]
      << " fastest</h3><table><tr><th>levels ≤</th><th style='text-align:left'>fastest</th>";
    for (const auto& k : keys) h << "<th>" << compare::htmlEscape(k) << "</th>";
    h << "</tr>";
    for (const Fastest& f : answers[m]) {
      h << "<tr><td>" << fmt(f.threshold) << "</td><td style='text-align:left'>";
      if (f.best)
        h << "<b>" << compare::htmlEscape(f.best->renderer + " " + f.best->method) << "</b> at "
          << f.best->slices << " slices, " << compare::formatMs(f.best->time());
      else
        h << "none";
      h << "</td>";
      for (const auto& k : keys) {
        auto it = f.perSeries.find(k);
        if (it == f.perSeries.end() || !it->second)
          h << "<td>—</td>";
        else
          h << "<td>" << it->second->slices << " sl., " << compare::formatMs(it->second->time())
            << "</td>";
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
                                  " slices: " + fmt(e) + " levels in " +
                                  compare::formatMs(p.time()),
                              p.pareto[m]});
        }
        if (!c.points.empty()) series.push_back(c);
      }
    h << "<h3>" << compare::htmlEscape(std::string(kMetricNames[m]))
      << " against run time</h3><div>"
      << logLogChart(series, std::string(kMetricNames[m]) + " (8-bit levels)", 1e-3) << "</div>";
  }
  h << "<h3>Every point</h3><table><tr><th>renderer</th><th>method</th><th>slices × "
       "stacks</th><th>triangles</th><th>max</th><th>max away from the silhouette</th><th>mean</th>"
       "<th>pixels</th><th>coverage differs</th><th>first frame</th><th>median frame</th>"
       "<th>Pareto (max, interior, mean)</th></tr>";
  for (const ShadingPoint& p : st.points) {
    h << "<tr><td style='text-align:left'>" << compare::htmlEscape(p.renderer) << "</td><td>"
      << p.method << "</td><td>" << p.slices << " × " << p.stacks << "</td><td>" << p.triangles
      << "</td>";
    if (!p.ran) {
      h << "<td colspan=8 style='text-align:left'>" << compare::htmlEscape(p.why) << "</td></tr>";
      continue;
    }
    h << "<td>" << fmt(p.error[kMax]) << "</td><td>" << fmt(p.error[kInterior]) << "</td><td>"
      << fmt(p.error[kMean]) << "</td><td>" << p.pixels << "</td><td>" << p.coverageDiffers
      << "</td><td>" << compare::formatMs(p.timing.first) << "</td><td>"
      << compare::formatMs(p.timing.median())
      << (p.interpolation > 0 ? " (surface " + compare::formatMs(p.interpolation) + ")" : "")
      << (p.misses ? " (" + std::to_string(p.misses) + " probes missed)" : "") << "</td><td>"
      << (p.pareto[kMax] ? "●" : "·") << (p.pareto[kInterior] ? "●" : "·")
      << (p.pareto[kMean] ? "●" : "·") << "</td></tr>";
  }
  h << "</table>";
  return h.str();
}

json toJson(const SceneStudy& st) {
  json j{{"scene", st.name},    {"title", st.title},   {"scene_hash", st.hash},
         {"width", st.width},   {"height", st.height}, {"triangles", st.triangles},
         {"models", st.models}, {"phong", st.phong},   {"gl_refusals", st.refusals}};
  if (!st.error.empty()) j["error"] = st.error;
  for (const Variant& v : st.variants) {
    json x{{"name", v.name}, {"detail", v.detail}, {"ran", v.ran}, {"truth", v.truth}};
    if (!v.ran) x["why"] = v.why;
    if (v.ran) {
      x["timing"] = toJson(v.timing);
      if (v.interpolation > 0) x["surface_interpolation_s"] = v.interpolation;
      x["time_s"] = v.time();
      if (!v.truth) x["error"] = toJson(v.error);
      x["pareto"] = v.pareto;
      if (!v.renderer.empty()) x["renderer"] = v.renderer;
    }
    j["variants"].push_back(x);
  }
  return j;
}

json toJson(const ShadingStudy& st) {
  json j{{"scene", st.scene},
         {"size", st.size},
         {"exact_pixels", st.exactPixels},
         {"gl_renderer", st.glRenderer},
         {"gl_context_s", st.glContext}};
  if (!st.error.empty()) j["error"] = st.error;
  if (!st.glMissing.empty()) j["gl_missing"] = st.glMissing;
  for (const ShadingPoint& p : st.points) {
    json x{{"renderer", p.renderer}, {"method", p.method},       {"slices", p.slices},
           {"stacks", p.stacks},     {"triangles", p.triangles}, {"ran", p.ran}};
    if (!p.ran) x["why"] = p.why;
    if (p.ran) {
      x["timing"] = toJson(p.timing);
      if (p.interpolation > 0) x["surface_interpolation_s"] = p.interpolation;
      x["time_s"] = p.time();
      x["max_levels"] = p.error[kMax];
      x["max_levels_interior"] = p.error[kInterior];
      x["mean_levels"] = p.error[kMean];
      x["interior_pixels"] = p.interiorPixels;
      x["pixels"] = p.pixels;
      x["coverage_differs"] = p.coverageDiffers;
      x["probe_misses"] = p.misses;
      x["pareto"] = {{"max", p.pareto[kMax]},
                     {"max_interior", p.pareto[kInterior]},
                     {"mean", p.pareto[kMean]}};
    }
    j["points"].push_back(x);
  }
  return j;
}

int runStudy(const StudyArgs& a) {
  if (!a.childDriver.empty()) return runChild(a);
  const auto start = Clock::now();
  if (a.runs < 1 || a.runs > 1000) {
    std::cerr << "lightlab study: error: --runs " << a.runs << ": must be in [1, 1000]\n";
    return kExitBadInput;
  }
  for (int s : a.slices)
    if (s < 3 || s > scene::kMaxTessellation) {
      std::cerr << "lightlab study: error: --slices " << s << ": must be in [3, 4096]\n";
      return kExitBadInput;
    }
  if (a.shadingSize < 16 || a.shadingSize > 4096) {
    std::cerr << "lightlab study: error: --shading-size " << a.shadingSize
              << ": must be in [16, 4096]\n";
    return kExitBadInput;
  }
  int width = 0, height = 0;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab study: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  // The scenes, loaded before anything runs (a bad argument is exit 2 at once).
  struct Input {
    scene::Scene scene;
    std::string arg, text;
  };
  std::vector<Input> inputs;
  if (!a.shadingOnly) {
    std::vector<std::string> names = a.scenes;
    if (names.empty()) {
      auto all = loadGallery();
      if (!all) return kExitBadInput;
      for (const auto& s : *all) names.push_back(s.name);
    }
    for (const auto& n : names) {
      std::string text;
      auto s = loadSceneArg(n, &text);
      if (!s) return kExitBadInput;
      inputs.push_back({std::move(*s), n, std::move(text)});
    }
  }
  std::error_code ec;
  fs::create_directories(a.report, ec);
  if (ec || !fs::is_directory(a.report)) {
    std::cerr << "lightlab study: error: --report " << a.report << ": cannot create the directory ("
              << ec.message() << ")\n";
    return kExitBadInput;
  }
  selectDriver("llvmpipe");  // this process's GL; softpipe runs in children
  const fs::path childDir = fs::path(a.report) / ".child";

  // Steps: the truth, two GL drivers, one or two floats, double; the exact sphere, then two
  // renderers × three methods per tessellation.
  std::size_t steps = a.noShading ? 0 : 1 + a.slices.size() * 6;
  for (const Input& in : inputs) steps += reference::usesModels(in.scene) ? 5 : 7;
  Progress progress("study", steps);
  std::vector<SceneStudy> studies;
  int exitCode = kExitOk;
  for (const Input& in : inputs) {
    studies.push_back(studyScene(in.scene, in.arg, in.text, a, width, height, childDir, progress));
    if (!studies.back().error.empty()) exitCode = kExitFailed;
  }
  fs::remove_all(childDir, ec);
  ShadingStudy shading;
  std::array<std::vector<Fastest>, 3> answers;
  if (!a.noShading) {
    shading = studyShading(a, progress);
    for (Metric m : {kMax, kInterior, kMean}) answers[m] = fastest(shading, m, kThresholds[m]);
    if (!shading.error.empty()) exitCode = kExitFailed;
  }
  const double total = since(start);

  // Provenance (DESIGN.md): the GL renderer as the first study saw it.
  std::string renderer = shading.glRenderer;
  for (const auto& st : studies)
    for (const auto& v : st.variants)
      if (renderer.empty() && v.name == "GL llvmpipe" && !v.renderer.empty()) renderer = v.renderer;
  const char* lpThreads = std::getenv("LP_NUM_THREADS");
  double load[3] = {-1, -1, -1};  // the machine may be shared: timings are as loaded as this
  if (::getloadavg(load, 3) < 1) load[0] = -1;
  json report{{"provenance",
               {{"gl", renderer},
                {"lightlab commit", LIGHTLAB_COMMIT},
                {"lightlab version", LIGHTLAB_VERSION},
                {"cpu", cpuFeatures()},
                {"hardware threads", std::thread::hardware_concurrency()},
                {"LP_NUM_THREADS", lpThreads ? lpThreads : "unset (llvmpipe uses every core)"},
                {"reference threads", a.threads},
                {"load average (1 min) at the end", load[0]},
                {"runs", a.runs}}},
              {"truth", "the reference in long double on the same inputs (error 0 by definition)"},
              {"seconds", total}};
  for (const auto& st : studies) report["scenes"].push_back(toJson(st));
  if (!a.noShading) report["shading"] = toJson(shading);

  std::ostringstream h;
  h << compare::htmlHead("lightlab study") << "<h1>lightlab study: error against run time</h1>"
    << "<p class=sub>Every renderer and precision against the truth, <b>the reference in long "
       "double</b> on the same inputs (same meshes, same float matrices; its own error is 0 by "
       "definition). Errors are absolute, per channel, over the pixels both cover. Run time: "
       "context creation and the first frame apart, then the median of "
    << a.runs
    << " frames (GL frames include the read-back). Red rings: the Pareto front (no other "
       "variant is both faster and more exact). "
    << compare::htmlEscape(renderer.empty() ? std::string("No GL renderer.") : "GL: " + renderer)
    << "; CPU " << cpuFeatures() << ", " << std::thread::hardware_concurrency()
    << " hardware threads, LP_NUM_THREADS " << compare::htmlEscape(lpThreads ? lpThreads : "unset")
    << ", reference threads " << (a.threads ? std::to_string(a.threads) : std::string("all"))
    << "; load average " << (load[0] >= 0 ? fmt(load[0]) : std::string("unknown"))
    << " at the end (timings are of a machine that busy); commit " << LIGHTLAB_COMMIT << "; "
    << fmt(total, 4) << " s in all.</p>";
  if (!a.noShading) h << shadingSection(shading, answers);
  if (!studies.empty()) {
    // The Pareto fronts at a glance: per scene, the variants no other beats in both.
    h << "<h2>Per scene: the Pareto fronts</h2><p class=sub>Each scene's front, fastest first "
         "(median frame, max |error| against long double). The truth itself is not on it (its "
         "error is 0 by definition), nor in the charts.</p><table><tr><th>scene</th>"
         "<th style='text-align:left'>Pareto front</th><th style='text-align:left'>not run"
         "</th></tr>";
    for (const auto& st : studies) {
      std::vector<const Variant*> front;
      std::string notRun;
      for (const Variant& v : st.variants) {
        if (v.ran && v.pareto) front.push_back(&v);
        if (!v.ran) notRun += (notRun.empty() ? "" : "; ") + v.name;
      }
      std::sort(front.begin(), front.end(),
                [](const Variant* x, const Variant* y) { return x->time() < y->time(); });
      h << "<tr><td style='text-align:left'><a href='#" << compare::htmlEscape(st.name) << "'>"
        << compare::htmlEscape(st.name) << "</a></td><td style='text-align:left'>";
      for (std::size_t k = 0; k < front.size(); ++k)
        h << (k ? " → " : "") << compare::htmlEscape(front[k]->name) << " ("
          << compare::formatMs(front[k]->time()) << ", " << fmt(front[k]->error.maxAbs) << ")";
      h << "</td><td style='text-align:left'>" << compare::htmlEscape(notRun) << "</td></tr>";
    }
    h << "</table><h2>Per scene</h2><p>";
    for (const auto& st : studies)
      h << "<a href='#" << compare::htmlEscape(st.name) << "'>" << compare::htmlEscape(st.name)
        << "</a> ";
    h << "</p>";
    for (const auto& st : studies) h << sceneSection(st);
  }
  h << compare::htmlFoot();
  for (const auto& [file, content] :
       {std::pair{fs::path(a.report) / "study.json", report.dump(2) + "\n"},
        std::pair{fs::path(a.report) / "index.html", h.str()}}) {
    if (auto e = image::writeFileAtomic(file.string(), content); !e.empty()) {
      std::cerr << "lightlab study: error: " << e << "\n";
      return kExitBadInput;
    }
  }

  // The summary: one line per variant, then the shading answer.
  for (const auto& st : studies) {
    std::cout << st.name << ":";
    if (!st.error.empty()) std::cout << " error: " << st.error;
    std::cout << "\n";
    for (const auto& v : st.variants) {
      std::cout << "  " << v.name << ": ";
      if (!v.ran)
        std::cout << v.why << "\n";
      else if (v.truth)
        std::cout << "truth, " << compare::formatMs(v.time()) << "\n";
      else
        std::cout << "max " << fmt(v.error.maxAbs) << ", mean " << fmt(v.error.meanAbs) << ", "
                  << compare::formatMs(v.time()) << (v.pareto ? " (Pareto)" : "") << "\n";
    }
  }
  if (!a.noShading && shading.error.empty()) {
    std::cout << "shading (" << shading.size << "² pixels, 8-bit levels):\n";
    for (Metric m : {kInterior, kMean})
      for (const std::string& line : conclusion(shading, m, answers[m]))
        std::cout << "  " << line << "\n";
  }
  std::cout << "study: " << studies.size() << " scenes"
            << (a.noShading ? "" : " and the shading study") << ", " << fmt(total, 4) << " s → "
            << (fs::path(a.report) / "index.html").string() << "\n";
  return exitCode;
}

}  // namespace

Runner addStudy(CLI::App& cmd) {
  auto a = std::make_shared<StudyArgs>();
  cmd.add_option("scenes", a->scenes, "scene files or built-in names (default: the gallery)");
  cmd.add_option("-r,--report", a->report, "report directory")->capture_default_str();
  cmd.add_option("--runs", a->runs, "frames timed after the first (the median is reported)")
      ->capture_default_str();
  cmd.add_option("--threads", a->threads, "the reference's threads (0: every core)")
      ->capture_default_str();
  cmd.add_option("--size", a->size, "image size WxH for every scene (default: each scene's)");
  cmd.add_option("--slices", a->slices, "the shading study's tessellations, e.g. 8,16,32")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->capture_default_str();
  cmd.add_option("--shading-size", a->shadingSize, "the shading study's image side (pixels)")
      ->capture_default_str();
  cmd.add_flag("--no-shading", a->noShading, "leave out the shading study");
  cmd.add_flag("--shading-only", a->shadingOnly, "only the shading study");
  cmd.add_flag("--no-softpipe", a->noSoftpipe, "leave out GL softpipe (slow)");
  cmd.add_option("--child-driver", a->childDriver)->group("");  // internal
  cmd.add_option("--child-out", a->childOut)->group("");
  return [a] { return runStudy(*a); };
}

}  // namespace lightlab::app
