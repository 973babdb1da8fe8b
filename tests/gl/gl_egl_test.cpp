// The EGL backend (surfaceless, an FBO under glClipControl(GL_UPPER_LEFT)) against OSMesa: the
// same scene gives the same pixels, every pixel, bit for bit, float and RGBA8, over the whole
// gallery; and the other orientations, measured.
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "gl/levels.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

BackendResult make(BackendKind kind, PixelFormat format, int width, int height,
                   EglOrientation orientation = EglOrientation::Auto, int device = -1) {
  BackendOptions options;
  options.kind = kind;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  options.format = format;
  options.eglOrientation = orientation;
  options.eglDevice = device;
  return createBackend(options);
}

std::vector<scene::Scene> gallery() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(LIGHTLAB_SOURCE_DIR) + "/app/scenes"))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<scene::Scene> scenes;
  for (const auto& file : files) {
    scene::LoadResult loaded = scene::loadScene(file.string());
    EXPECT_TRUE(loaded.ok()) << file;
    if (loaded.ok() && scene::glRefusals(*loaded.scene).empty()) scenes.push_back(*loaded.scene);
  }
  return scenes;
}

const scene::Scene& byName(const std::vector<scene::Scene>& scenes, const std::string& name) {
  for (const scene::Scene& s : scenes)
    if (s.name == name) return s;
  ADD_FAILURE() << "no gallery scene " << name;
  return scenes.front();
}

// A plane [-1,1]² under ortho [-4,4]², lit head-on, translated into one quarter.
scene::Scene planeScene(int width, int height, glm::vec3 translate) {
  scene::Scene s;
  s.image.width = width;
  s.image.height = height;
  s.camera.projection = scene::Projection::Ortho;
  s.camera.ortho = {-4.0f, 4.0f, -4.0f, 4.0f};
  s.lights = {scene::defaultLight(0)};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.translate = translate;
  s.objects = {plane};
  return s;
}

struct Rendered {
  std::vector<float> floats;
  std::vector<unsigned char> bytes;
  DrawResult drawn;
};

Rendered render(Backend& backend, const scene::Scene& s, const scene::PreparedScene& prepared) {
  Rendered r;
  r.drawn = Driver(backend).draw(s, prepared, DrawOptions{false});
  const std::size_t n = std::size_t(backend.width()) * backend.height() * 4;
  r.floats.resize(n);
  r.bytes.resize(n);
  backend.readPixels(r.floats.data());
  backend.readPixels8(r.bytes.data());
  return r;
}

// Bitwise comparison; the first differing pixel and the count, as (x, y) with row 0 at the top.
template <class V>
std::string differences(const V& a, const V& b, int width) {
  if (a.size() != b.size()) return "sizes differ";
  std::size_t count = 0, first = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) {
    if (std::memcmp(&a[i], &b[i], 4 * sizeof(a[0])) == 0) continue;
    if (count++ == 0) first = i / 4;
  }
  if (count == 0) return {};
  char text[256];
  std::snprintf(text, sizeof text,
                "%zu pixels differ, the first at (%zu, %zu): %g %g %g %g vs %g %g %g %g", count,
                first % std::size_t(width), first / std::size_t(width), double(a[first * 4]),
                double(a[first * 4 + 1]), double(a[first * 4 + 2]), double(a[first * 4 + 3]),
                double(b[first * 4]), double(b[first * 4 + 1]), double(b[first * 4 + 2]),
                double(b[first * 4 + 3]));
  return text;
}

TEST(GlEgl, ContextIsTheRequestedDriverWithAnFbo) {
  BackendResult made = make(BackendKind::Egl, PixelFormat::RGBA32F, 16, 8);
  ASSERT_TRUE(made.backend) << made.error;
  const ContextInfo info = made.backend->info();
  EXPECT_EQ(info.backend, "egl");
  EXPECT_EQ(info.renderer.rfind(processDriver(), 0), 0u) << info.renderer;
  EXPECT_NE(info.version.find("Compatibility Profile"), std::string::npos) << info.version;
  // Both drivers have clip control: Auto takes it, and the Driver flips nothing.
  EXPECT_FALSE(made.backend->flipY());
  EXPECT_TRUE(made.backend->yDown());  // rasterized as OSMesa's buffer
  BackendResult flipped =
      make(BackendKind::Egl, PixelFormat::RGBA8, 16, 8, EglOrientation::FlipProjection);
  ASSERT_TRUE(flipped.backend) << flipped.error;
  EXPECT_TRUE(flipped.backend->flipY());
  EXPECT_TRUE(flipped.backend->yDown());
  BackendResult plain = make(BackendKind::Egl, PixelFormat::RGBA8, 16, 8, EglOrientation::YUp);
  ASSERT_TRUE(plain.backend) << plain.error;
  EXPECT_FALSE(plain.backend->flipY());
  EXPECT_FALSE(plain.backend->yDown());
}

// GALLIUM_DRIVER is read when the EGL display is initialized (once per process for the
// surfaceless display): asking for the other driver afterwards fails and says why.
TEST(GlEgl, TheOtherDriverIsRefusedWithTheReason) {
  BackendResult first = make(BackendKind::Egl, PixelFormat::RGBA32F, 8, 8);
  ASSERT_TRUE(first.backend) << first.error;
  BackendOptions options;
  options.kind = BackendKind::Egl;
  options.driver = processDriver() == "softpipe" ? "llvmpipe" : "softpipe";
  options.width = options.height = 8;
  BackendResult other = createBackend(options);
  EXPECT_FALSE(other.backend);
  EXPECT_NE(other.error.find("asked for " + options.driver + ", got " + processDriver()),
            std::string::npos)
      << other.error;
}

// Row 0 is the top row in every orientation: a plane translated to +y lands in the first rows.
TEST(GlEgl, RowZeroIsTheTopRow) {
  for (EglOrientation orientation :
       {EglOrientation::ClipControl, EglOrientation::FlipProjection, EglOrientation::YUp}) {
    for (PixelFormat format : {PixelFormat::RGBA32F, PixelFormat::RGBA8}) {
      const int w = 16, h = 8;
      BackendResult made = make(BackendKind::Egl, format, w, h, orientation);
      ASSERT_TRUE(made.backend) << made.error;
      const scene::Scene s = planeScene(w, h, {2.0f, 2.0f, 0.0f});
      const Rendered r = render(*made.backend, s, scene::prepare(s));
      ASSERT_TRUE(r.drawn.ok()) << r.drawn.error;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const bool inside = x >= 10 && x <= 13 && y >= 1 && y <= 2;  // as gl_backend_test
          EXPECT_EQ(r.floats[(std::size_t(y) * w + x) * 4] > 0.5f, inside)
              << "orientation " << int(orientation) << " pixel (" << x << ", " << y << ")";
        }
    }
  }
}

// Under clip control the Driver issues exactly OSMesa's calls. Flipping the projection is the
// Driver's: that trace has glFrontFace(GL_CW) and the projection with its y row negated.
TEST(GlEgl, TracesOfEachOrientation) {
  const scene::Scene s = planeScene(16, 16, {0.0f, 0.0f, 0.0f});
  const scene::PreparedScene prepared = scene::prepare(s);
  BackendResult osmesa = make(BackendKind::OSMesa, PixelFormat::RGBA32F, 16, 16);
  BackendResult clip = make(BackendKind::Egl, PixelFormat::RGBA32F, 16, 16);
  BackendResult egl =
      make(BackendKind::Egl, PixelFormat::RGBA32F, 16, 16, EglOrientation::FlipProjection);
  ASSERT_TRUE(osmesa.backend && clip.backend && egl.backend) << osmesa.error << egl.error;
  const DrawResult a = Driver(*osmesa.backend).draw(s, prepared);
  const DrawResult c = Driver(*clip.backend).draw(s, prepared);
  const DrawResult b = Driver(*egl.backend).draw(s, prepared);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << a.error << b.error << c.error;
  EXPECT_EQ(c.trace.listing(), a.trace.listing());
  EXPECT_EQ(a.trace.count("glFrontFace"), 0u);
  EXPECT_EQ(b.trace.count("glFrontFace"), 1u);
  auto projection = [](const CallTrace& t) {
    for (std::size_t i = 0; i + 1 < t.calls.size(); ++i)
      if (t.calls[i].text() == "glMatrixMode(GL_PROJECTION)")
        return std::get<std::vector<float>>(t.calls[i + 1].args[0]);
    return std::vector<float>{};
  };
  const std::vector<float> pa = projection(a.trace), pb = projection(b.trace);
  ASSERT_EQ(pa.size(), 16u);
  ASSERT_EQ(pb.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(pa[i], prepared.clipFromEye[i / 4][i % 4]);
    EXPECT_EQ(pb[i], i % 4 == 1 ? -pa[i] : pa[i]) << "element " << i;
  }
  // Everything else is the same calls.
  EXPECT_EQ(a.trace.calls.size() + 1, b.trace.calls.size());
}

// The whole gallery, float and RGBA8: EGL's pixels are OSMesa's, bit for bit.
TEST(GlEgl, GalleryPixelsEqualOSMesa) {
  const std::vector<scene::Scene> scenes = gallery();
  ASSERT_GE(scenes.size(), 20u);
  std::size_t compared = 0, pixels = 0, flipDiffering = 0;
  for (const scene::Scene& s : scenes) {
    const scene::PreparedScene prepared = scene::prepare(s);
    for (PixelFormat format : {PixelFormat::RGBA32F, PixelFormat::RGBA8}) {
      BackendResult osmesa = make(BackendKind::OSMesa, format, prepared.width, prepared.height);
      BackendResult egl = make(BackendKind::Egl, format, prepared.width, prepared.height);
      BackendResult flipped = make(BackendKind::Egl, format, prepared.width, prepared.height,
                                   EglOrientation::FlipProjection);
      ASSERT_TRUE(osmesa.backend && egl.backend && flipped.backend)
          << osmesa.error << egl.error << flipped.error;
      const Rendered a = render(*osmesa.backend, s, prepared);
      const Rendered b = render(*egl.backend, s, prepared);
      const Rendered f = render(*flipped.backend, s, prepared);
      ASSERT_TRUE(a.drawn.ok() && b.drawn.ok() && f.drawn.ok())
          << a.drawn.error << b.drawn.error << f.drawn.error;
      const char* name = format == PixelFormat::RGBA32F ? "RGBA32F" : "RGBA8";
      const bool floats = format == PixelFormat::RGBA32F;
      const std::string diff = floats ? differences(a.floats, b.floats, prepared.width)
                                      : differences(a.bytes, b.bytes, prepared.width);
      const std::string flipDiff = floats ? differences(a.floats, f.floats, prepared.width)
                                          : differences(a.bytes, f.bytes, prepared.width);
      EXPECT_TRUE(diff.empty()) << s.name << " " << name << ": " << diff;
      std::printf("[ measured ] %-24s %-7s %dx%d: EGL (clip control) vs OSMesa %s\n",
                  s.name.c_str(), name, prepared.width, prepared.height,
                  diff.empty() ? "identical" : diff.c_str());
      // The projection flip breaks fill-rule ties the other way on llvmpipe: measured, not
      // asserted equal; such ties are pixel centres exactly on an edge, a small minority.
      if (!flipDiff.empty()) {
        std::printf("[ measured ] %-24s %-7s EGL (projection flip) vs OSMesa: %s\n", s.name.c_str(),
                    name, flipDiff.c_str());
        flipDiffering += std::stoul(flipDiff);
      }
      pixels += std::size_t(prepared.width) * std::size_t(prepared.height);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2 * scenes.size());
  std::printf("[ measured ] projection flip: %zu of %zu pixels differ from OSMesa\n", flipDiffering,
              pixels);
  EXPECT_LT(flipDiffering, pixels / 1000);
}

// A plain y-up FBO is rasterized y-up: not OSMesa's pixels in general (docs/llvmpipe.md measured
// ~1 ulp differences in smooth triangles), but the same image within float interpolation.
TEST(GlEgl, YUpFboIsTheSameImageWithinRounding) {
  const std::vector<scene::Scene> scenes = gallery();
  ASSERT_FALSE(scenes.empty());
  const scene::Scene& s = byName(scenes, "shading-gouraud");  // smooth, shiny: varied colours
  const scene::PreparedScene prepared = scene::prepare(s);
  BackendResult osmesa =
      make(BackendKind::OSMesa, PixelFormat::RGBA32F, prepared.width, prepared.height);
  BackendResult egl = make(BackendKind::Egl, PixelFormat::RGBA32F, prepared.width, prepared.height,
                           EglOrientation::YUp);
  ASSERT_TRUE(osmesa.backend && egl.backend) << osmesa.error << egl.error;
  const Rendered a = render(*osmesa.backend, s, prepared);
  const Rendered b = render(*egl.backend, s, prepared);
  ASSERT_TRUE(a.drawn.ok() && b.drawn.ok());
  EXPECT_EQ(b.drawn.trace.count("glFrontFace"), 0u);
  // Interior pixels agree within interpolation rounding; edges may be covered differently
  // (the fill rule's tie-break follows the orientation), so count what differs by more.
  std::size_t far = 0, differing = 0;
  for (std::size_t i = 0; i < a.floats.size(); ++i) {
    const float d = std::abs(a.floats[i] - b.floats[i]);
    differing += d != 0.0f ? 1 : 0;
    // 2 × 8 roundings of values ≤ 1 (docs/tolerance.md, raster-float) ≈ 9.5e-7
    far += d > 9.5e-7f ? 1 : 0;
  }
  std::printf(
      "[ measured ] %s y-up EGL vs OSMesa: %zu values differ, %zu by more than "
      "9.5e-7 (of %zu)\n",
      s.name.c_str(), differing, far, a.floats.size());
  EXPECT_LT(far, a.floats.size() / 100);  // edge pixels only: well under 1% of the image
}

// OSMesa and EGL contexts interleaved in one thread: each draws into its own buffer. (They
// share Mesa's libglapi: without the check in EglBackend::makeCurrent, EGL's calls after an
// OSMesa draw would reach the OSMesa context — measured.)
TEST(GlEgl, InterleavedWithOSMesaInOneThread) {
  const int w = 16, h = 16;
  const scene::Scene left = planeScene(w, h, {-2.0f, 0.0f, 0.0f});
  const scene::Scene right = planeScene(w, h, {2.0f, 0.0f, 0.0f});
  BackendResult egl = make(BackendKind::Egl, PixelFormat::RGBA32F, w, h);
  BackendResult osmesa = make(BackendKind::OSMesa, PixelFormat::RGBA32F, w, h);
  ASSERT_TRUE(egl.backend && osmesa.backend) << egl.error << osmesa.error;
  auto red = [](const std::vector<float>& rgba, int x, int y) {
    return rgba[(std::size_t(y) * w + x) * 4];
  };
  for (int round = 0; round < 2; ++round) {
    const scene::Scene& forEgl = round == 0 ? left : right;
    const scene::Scene& forOSMesa = round == 0 ? right : left;
    const Rendered e = render(*egl.backend, forEgl, scene::prepare(forEgl));
    const Rendered o = render(*osmesa.backend, forOSMesa, scene::prepare(forOSMesa));
    ASSERT_TRUE(e.drawn.ok() && o.drawn.ok()) << e.drawn.error << o.drawn.error;
    std::vector<float> eAgain(e.floats.size());
    egl.backend->readPixels(eAgain.data());
    EXPECT_EQ(eAgain, e.floats) << "round " << round;
    const bool eLeft = round == 0;
    EXPECT_EQ(red(e.floats, 4, 8) > 0.5f, eLeft) << "round " << round;
    EXPECT_EQ(red(e.floats, 12, 8) > 0.5f, !eLeft) << "round " << round;
    EXPECT_EQ(red(o.floats, 4, 8) > 0.5f, !eLeft) << "round " << round;
    EXPECT_EQ(red(o.floats, 12, 8) > 0.5f, eLeft) << "round " << round;
  }
}

// Feedback and probe points on EGL give OSMesa's numbers.
TEST(GlEgl, LevelsEqualOSMesa) {
  const std::vector<scene::Scene> scenes = gallery();
  ASSERT_FALSE(scenes.empty());
  const scene::Scene& s = byName(scenes, "spot");  // positional spot lights, attenuation
  const scene::PreparedScene prepared = scene::prepare(s);
  BackendResult osmesa =
      make(BackendKind::OSMesa, PixelFormat::RGBA32F, prepared.width, prepared.height);
  BackendResult egl = make(BackendKind::Egl, PixelFormat::RGBA32F, prepared.width, prepared.height);
  ASSERT_TRUE(osmesa.backend && egl.backend) << osmesa.error << egl.error;
  if (processDriver() != "softpipe") {  // softpipe crashes in feedback mode (refused)
    const FeedbackResult a = feedbackVertexColors(*osmesa.backend, s, prepared);
    const FeedbackResult b = feedbackVertexColors(*egl.backend, s, prepared);
    ASSERT_TRUE(a.ok() && b.ok()) << a.error << b.error;
    ASSERT_EQ(a.objects.size(), b.objects.size());
    std::size_t vertices = 0, windowDiffer = 0;
    float maxWindow = 0.0f;
    for (std::size_t k = 0; k < a.objects.size(); ++k) {
      ASSERT_EQ(a.objects[k].vertices.size(), b.objects[k].vertices.size());
      for (std::size_t i = 0; i < a.objects[k].vertices.size(); ++i) {
        const FeedbackVertex& va = a.objects[k].vertices[i];
        const FeedbackVertex& vb = b.objects[k].vertices[i];
        ASSERT_EQ(va.present, vb.present);
        if (!va.present) continue;
        ++vertices;
        EXPECT_EQ(va.color, vb.color) << "object " << k << " vertex " << i;
        // Window y too: OSMesa's is Mesa's height − y of its y-down buffer, EGL's the same
        // subtraction in feedbackVertexColors of the same float.
        EXPECT_EQ(va.window, vb.window) << "object " << k << " vertex " << i;
        const float dy = std::abs(va.window.y - vb.window.y);
        maxWindow = std::max(maxWindow, dy);
        windowDiffer += dy != 0.0f ? 1 : 0;
      }
    }
    std::printf(
        "[ measured ] feedback %s: %zu vertices, colours identical, window y differs "
        "in %zu (max %.3g)\n",
        s.name.c_str(), vertices, windowDiffer, double(maxWindow));
  }
  // Probes: one per pixel of a small block around the centre, on the first object's plane
  // of view — eye positions on z = -5 under the scene's projection need not hit the object,
  // only land on their pixels.
  std::vector<std::uint32_t> objects;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::ivec2> pixels;
  const glm::mat4 eyeFromClip = glm::inverse(prepared.clipFromEye);
  for (int y = prepared.height / 2 - 8; y < prepared.height / 2 + 8; ++y)
    for (int x = prepared.width / 2 - 8; x < prepared.width / 2 + 8; ++x) {
      const float ndcX = (float(x) + 0.5f) / float(prepared.width) * 2.0f - 1.0f;
      const float ndcY = 1.0f - (float(y) + 0.5f) / float(prepared.height) * 2.0f;
      glm::vec4 eye = eyeFromClip * glm::vec4(ndcX, ndcY, 0.5f, 1.0f);
      eye /= eye.w;
      objects.push_back(0);
      positions.push_back(glm::vec3(eye));
      normals.push_back(glm::vec3(0.0f, 0.0f, 1.0f));
      pixels.push_back({x, y});
    }
  const ProbeResult pa =
      probePoints(*osmesa.backend, s, prepared, objects, positions, normals, pixels);
  const ProbeResult pb =
      probePoints(*egl.backend, s, prepared, objects, positions, normals, pixels);
  ASSERT_TRUE(pa.ok() && pb.ok()) << pa.error << pb.error;
  EXPECT_EQ(pa.misses, 0u);
  EXPECT_EQ(pb.misses, 0u);
  EXPECT_EQ(pa.colors, pb.colors);
  EXPECT_EQ(pa.image.pixels, pb.image.pixels);
}

// EGL_EXT_platform_device: the devices EGL lists, and Mesa's software device renders as the
// surfaceless display does.
TEST(GlEgl, DevicePlatform) {
  const EglInfo info = queryEgl();
  ASSERT_TRUE(info.error.empty()) << info.error;
  auto has = [&](const std::string& p) {
    return std::find(info.platforms.begin(), info.platforms.end(), p) != info.platforms.end();
  };
  EXPECT_TRUE(has("EGL_MESA_platform_surfaceless")) << info.clientExtensions;
  EXPECT_TRUE(has("EGL_EXT_platform_device")) << info.clientExtensions;
  std::printf("[ measured ] EGL platforms:");
  for (const std::string& p : info.platforms) std::printf(" %s", p.c_str());
  std::printf("\n");
  int software = -1;
  for (const EglDeviceInfo& d : info.devices) {
    std::printf("[ measured ] EGL device %d: %s%s%s\n", d.index, d.extensions.c_str(),
                d.drmDevice.empty() ? "" : " drm ", d.drmDevice.c_str());
    if (d.software && software < 0) software = d.index;
  }
  if (software < 0) GTEST_SKIP() << "no Mesa software EGL device";
  const scene::Scene s = planeScene(32, 32, {1.0f, 1.0f, 0.0f});
  const scene::PreparedScene prepared = scene::prepare(s);
  BackendResult device =
      make(BackendKind::Egl, PixelFormat::RGBA32F, 32, 32, EglOrientation::Auto, software);
  BackendResult surfaceless = make(BackendKind::Egl, PixelFormat::RGBA32F, 32, 32);
  ASSERT_TRUE(device.backend && surfaceless.backend) << device.error << surfaceless.error;
  EXPECT_EQ(device.backend->info().renderer.rfind(processDriver(), 0), 0u);
  const Rendered a = render(*device.backend, s, prepared);
  const Rendered b = render(*surfaceless.backend, s, prepared);
  ASSERT_TRUE(a.drawn.ok() && b.drawn.ok());
  EXPECT_EQ(a.floats, b.floats);

  BackendResult missing = make(BackendKind::Egl, PixelFormat::RGBA32F, 8, 8, EglOrientation::Auto,
                               int(info.devices.size()));
  EXPECT_FALSE(missing.backend);
  EXPECT_NE(missing.error.find("does not exist"), std::string::npos) << missing.error;
}

}  // namespace
}  // namespace lightlab::gl
