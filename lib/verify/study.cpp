#include "verify/study.h"

#include "compare/format.h"
#include "gl/driver.h"
#include "gl/levels.h"
#include "reference/lighting.h"
#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/load.h"
#include "scene/mesh.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

namespace lightlab::verify::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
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

scene::Shade shadeOf(const std::string& method) {
  if (method == "flat") return scene::Shade::Flat;
  if (method == "phong") return scene::Shade::Phong;
  return scene::Shade::Smooth;
}

}  // namespace

json toJson(const Timing& t) {
  json j{{"first_s", t.first}, {"median_s", t.median()}, {"runs_s", t.runs}};
  if (t.setup >= 0) j["context_s"] = t.setup;
  return j;
}

json toJson(const ErrorStats& e) {
  return {{"max_abs", e.maxAbs},
          {"mean_abs", e.meanAbs},
          {"pixels", e.pixels},
          {"coverage_differs", e.coverageDiffers},
          {"worst", {e.worstX, e.worstY}}};
}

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

nlohmann::json childFailure(const std::string& error, int exitCode) {
  return {{"ok", false}, {"error", error}, {"exit", exitCode}};
}

nlohmann::json childResult(GlOutcome& g, const std::string& imageFile, int width, int height) {
  if (!g.error.empty()) return childFailure(g.error, g.exitCode);
  for (std::size_t i = 0; i < g.covered.size(); ++i)
    if (!g.covered[i]) g.color.pixels[i * 4 + 3] = -1.0f;
  std::ofstream f(imageFile, std::ios::binary);
  f.write(reinterpret_cast<const char*>(g.color.pixels.data()),
          std::streamsize(g.color.pixels.size() * sizeof(float)));
  if (!f) return childFailure("cannot write " + imageFile, kExitBadInput);
  return {{"ok", true},
          {"renderer", g.renderer},
          {"version", g.version},
          {"timing", toJson(g.timing)},
          {"interpolation_s", g.interpolation},
          {"misses", g.misses},
          {"width", width},
          {"height", height}};
}

GlOutcome readChildResult(const std::string& text, const std::string& status,
                          const std::string& imageFile, int width, int height) {
  GlOutcome out;
  json line;
  try {
    line = json::parse(text);
  } catch (const json::exception&) {
    out.error = "the child process failed (" + status + ")";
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
  const fs::path file = imageFile;
  std::ifstream f(file, std::ios::binary);
  f.read(reinterpret_cast<char*>(out.color.pixels.data()),
         std::streamsize(out.color.pixels.size() * sizeof(float)));
  if (!f) {
    out.error = "cannot read the child's image " + file.string();
    return out;
  }
  std::error_code ec;
  fs::remove(file, ec);
  out.covered.resize(std::size_t(width) * std::size_t(height));
  for (std::size_t i = 0; i < out.covered.size(); ++i)
    out.covered[i] = out.color.pixels[i * 4 + 3] != -1.0f;
  return out;
}

SceneStudy studyScene(const scene::Scene& s, const std::string& arg, const std::string& hash,
                      const StudyOptions& a, int width, int height, const OtherDriver& otherDriver,
                      const Step& step) {
  SceneStudy st;
  st.name = s.name;
  st.title = s.info.title;
  st.arg = arg;
  st.hash = hash;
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
  step(s.name + ": reference long double (truth)");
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
    step(s.name + ": " + name);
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
    step(s.name + ": " + v.name);
    if (!st.refusals.empty()) {
      v.why = "GL refuses the scene: " + st.refusals.front() +
              (st.refusals.size() > 1 ? " (and " + std::to_string(st.refusals.size() - 1) + " more)"
                                      : "");
    } else if (driver == "softpipe" && a.noSoftpipe) {
      v.why = "not run (--no-softpipe)";
    } else if (driver == "softpipe" && !otherDriver) {
      v.why = "not run (no other process to run it in)";
    } else {
      GlOutcome g = driver == "llvmpipe"
                        ? runGl(s, prepared, driver, a.runs, gl::PixelFormat::RGBA32F, a.threads)
                        : otherDriver(arg, driver, st.width, st.height);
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

std::size_t sceneSteps(const scene::Scene& s) {
  // The truth, two GL drivers, one or three floats, double.
  return reference::usesModels(s) ? 5 : 7;
}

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

std::optional<scene::Scene> shadingScene(const scene::Scene& gouraud, int size) {
  if (gouraud.objects.empty()) return std::nullopt;
  scene::Scene s = gouraud;
  s.name = "shading-study";
  s.objects.resize(1);
  s.objects[0].translate = glm::vec3(0.0f);
  s.camera.ortho = glm::vec4(-1.1f, 1.1f, -1.1f, 1.1f);
  s.image.width = s.image.height = size;
  s.image.background = glm::vec4(0.0f);  // alpha 0: GL's coverage in RGBA8 (materials alpha 1)
  return s;
}

ShadingStudy studyShading(const StudyOptions& a, const std::optional<scene::Scene>& gouraud,
                          const Step& step) {
  ShadingStudy st;
  std::optional<scene::Scene> base =
      gouraud ? shadingScene(*gouraud, a.shadingSize) : std::optional<scene::Scene>();
  if (!base) {
    st.error = "the built-in scene shading-gouraud is missing";
    return st;
  }
  st.scene = "shading-gouraud's sphere, light and material; one sphere, ortho ±1.1, " +
             std::to_string(a.shadingSize) + "² pixels";
  st.size = a.shadingSize;
  const scene::PreparedScene basePrepared = scene::prepare(*base);
  step("shading: the exact sphere");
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

      step("shading: reference " + method + " " + std::to_string(slices));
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

      step("shading: GL " + method + " " + std::to_string(slices));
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

std::size_t shadingSteps(const StudyOptions& a) {
  // The exact sphere, then two renderers × three methods per tessellation.
  return 1 + a.slices.size() * 6;
}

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

std::string methodName(const std::string& m) {
  return m == "gouraud" ? "Gouraud" : m == "phong" ? "Phong" : "flat";
}

std::vector<std::string> conclusion(const ShadingStudy& st, Metric metric,
                                    const std::vector<Fastest>& rows) {
  int maxSlices = 0;
  for (const ShadingPoint& p : st.points) maxSlices = std::max(maxSlices, p.slices);
  std::vector<std::string> lines;
  for (const Fastest& f : rows) {
    std::string line = std::string(kMetricNames[metric]) + " ≤ " +
                       compare::formatNumber(f.threshold) + " levels: ";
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

}  // namespace lightlab::verify::study
