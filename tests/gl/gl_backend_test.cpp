// The OSMesa backend: context creation, the driver check, buffer orientation and readback.
#include "gl/backend.h"
#include "gl/driver.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

// The Gallium driver OSMesa gives this process (it reads GALLIUM_DRIVER once).
std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

std::unique_ptr<Backend> makeBackend(PixelFormat format, int width, int height) {
  BackendOptions options;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  options.format = format;
  BackendResult made = createBackend(options);
  EXPECT_TRUE(made.backend) << made.error;
  return std::move(made.backend);
}

// A unit plane facing the viewer, lit head-on by light 0, under ortho [-4, 4]²: it covers
// the quarter of the image given by `translate`.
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

TEST(GlBackend, RendererNamesTheRequestedDriver) {
  auto backend = makeBackend(PixelFormat::RGBA32F, 8, 8);
  ASSERT_TRUE(backend);
  const ContextInfo info = backend->info();
  EXPECT_EQ(info.renderer.rfind(processDriver(), 0), 0u) << info.renderer;
  EXPECT_EQ(info.backend, "osmesa");
  EXPECT_NE(info.version.find("Mesa"), std::string::npos) << info.version;
  EXPECT_EQ(backend->width(), 8);
  EXPECT_EQ(backend->height(), 8);
  EXPECT_EQ(backend->format(), PixelFormat::RGBA32F);
}

TEST(GlBackend, TheOtherDriverIsRefusedWithTheReason) {
  // OSMesa picks its Gallium driver once per process: asking for the other one must fail
  // with a message that says so, not render with the wrong driver.
  auto first = makeBackend(PixelFormat::RGBA32F, 8, 8);
  ASSERT_TRUE(first);
  BackendOptions options;
  options.driver = processDriver() == "softpipe" ? "llvmpipe" : "softpipe";
  options.width = options.height = 8;
  BackendResult made = createBackend(options);
  EXPECT_FALSE(made.backend);
  EXPECT_NE(made.error.find("asked for " + options.driver + ", got " + processDriver()),
            std::string::npos)
      << made.error;
  EXPECT_NE(made.error.find("GALLIUM_DRIVER once per process"), std::string::npos) << made.error;
}

TEST(GlBackend, BadOptionsAreErrors) {
  // (The EGL backend exists now: a device index EGL does not have is the bad EGL option.)
  BackendOptions egl;
  egl.kind = BackendKind::Egl;
  egl.driver = processDriver();
  egl.eglDevice = 99;
  BackendResult made = createBackend(egl);
  EXPECT_FALSE(made.backend);
  EXPECT_NE(made.error.find("EGL device 99 does not exist"), std::string::npos) << made.error;

  BackendOptions unknown;
  unknown.driver = "zink";
  made = createBackend(unknown);
  EXPECT_FALSE(made.backend);
  EXPECT_NE(made.error.find("zink"), std::string::npos) << made.error;

  BackendOptions empty;
  empty.driver = processDriver();
  empty.width = 0;
  made = createBackend(empty);
  EXPECT_FALSE(made.backend);
  EXPECT_NE(made.error.find("0x512"), std::string::npos) << made.error;
}

// readPixels returns row 0 at the top: a plane translated to +y (up in GL's window
// coordinates) lands in the first rows. Measured orientation of OSMesa's buffer: with the
// default OSMESA_Y_UP = 1 the buffer holds the bottom row first; the backend sets it to 0.
TEST(GlBackend, RowZeroIsTheTopRow) {
  for (PixelFormat format : {PixelFormat::RGBA32F, PixelFormat::RGBA8}) {
    const int w = 16, h = 8;
    auto backend = makeBackend(format, w, h);
    ASSERT_TRUE(backend);
    EXPECT_TRUE(backend->yDown());  // OSMesa's buffer is a window-system buffer
    // Plane [1, 3] × [1, 3] in a [-4, 4]² view: x pixels 10..13, y rows 1..2 from the top.
    const scene::Scene s = planeScene(w, h, {2.0f, 2.0f, 0.0f});
    Driver driver(*backend);
    DrawResult drawn = driver.draw(s, scene::prepare(s));
    ASSERT_TRUE(drawn.ok()) << drawn.error;
    std::vector<float> rgba(std::size_t(w) * h * 4);
    backend->readPixels(rgba.data());
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        // pixel centres (x + 0.5, y + 0.5) from the top-left; the plane covers centres
        // strictly inside: x in [10, 13], y in [1, 2] (8 pixels per 4 units)
        const bool inside = x >= 10 && x <= 13 && y >= 1 && y <= 2;
        const float red = rgba[(std::size_t(y) * w + x) * 4];
        EXPECT_EQ(red > 0.5f, inside) << "pixel (" << x << ", " << y << ") red " << red;
      }
    }
  }
}

// readPixels of an RGBA8 buffer is bytes / 255; readPixels8 of a float buffer is
// image::quantize of its floats.
TEST(GlBackend, ReadbackConversions) {
  const int w = 8, h = 8;
  scene::Scene s = planeScene(w, h, {0.0f, 0.0f, 0.0f});
  s.camera.ortho = {-1.5f, 1.5f, -1.5f, 1.5f};
  s.objects[0].front.diffuse = {0.3f, 0.55f, 0.7f, 1.0f};

  auto byteBackend = makeBackend(PixelFormat::RGBA8, w, h);
  ASSERT_TRUE(byteBackend);
  ASSERT_TRUE(Driver(*byteBackend).draw(s, scene::prepare(s)).ok());
  std::vector<unsigned char> bytes(std::size_t(w) * h * 4);
  std::vector<float> asFloat(bytes.size());
  byteBackend->readPixels8(bytes.data());
  byteBackend->readPixels(asFloat.data());
  for (std::size_t i = 0; i < bytes.size(); ++i) EXPECT_EQ(asFloat[i], float(bytes[i]) / 255.0f);

  auto floatBackend = makeBackend(PixelFormat::RGBA32F, w, h);
  ASSERT_TRUE(floatBackend);
  ASSERT_TRUE(Driver(*floatBackend).draw(s, scene::prepare(s)).ok());
  image::Image img(w, h);
  floatBackend->readPixels(img.pixels.data());
  const image::Image8 expected = image::quantize(img);
  std::vector<unsigned char> quantized(bytes.size());
  floatBackend->readPixels8(quantized.data());
  EXPECT_EQ(quantized, expected.pixels);
  // The centre shows material diffuse · light diffuse 1 · (n·L = 1) + model ambient 0.2 ·
  // material ambient 0.2 (§2.14.1). Tolerance: under ten rounded float operations on values
  // below 1, γ(10) ≈ 6e-7 < 1e-6.
  const float* centre = img.at(4, 4);
  EXPECT_NEAR(centre[0], 0.3 + 0.04, 1e-6);
  EXPECT_NEAR(centre[1], 0.55 + 0.04, 1e-6);
  EXPECT_NEAR(centre[2], 0.7 + 0.04, 1e-6);
}

// Several contexts in one thread: each backend makes its own context current when it draws
// or reads, and a context's image survives another context's work.
TEST(GlBackend, TwoContextsInOneThread) {
  const int w = 16, h = 16;
  scene::Scene left = planeScene(w, h, {-2.0f, 0.0f, 0.0f});
  scene::Scene right = planeScene(w, h, {2.0f, 0.0f, 0.0f});
  auto a = makeBackend(PixelFormat::RGBA32F, w, h);
  auto b = makeBackend(PixelFormat::RGBA32F, w, h);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(Driver(*a).draw(left, scene::prepare(left)).ok());
  std::vector<float> first(std::size_t(w) * h * 4), later(first.size()), other(first.size());
  a->readPixels(first.data());
  ASSERT_TRUE(Driver(*b).draw(right, scene::prepare(right)).ok());
  a->readPixels(later.data());
  b->readPixels(other.data());
  EXPECT_EQ(later, first);
  const auto red = [](const std::vector<float>& rgba, int x, int y) {
    return rgba[(std::size_t(y) * w + x) * 4];
  };
  EXPECT_GT(red(first, 4, 8), 0.5f);   // the left plane in a
  EXPECT_EQ(red(first, 12, 8), 0.0f);  // not the right one
  EXPECT_GT(red(other, 12, 8), 0.5f);  // the right plane in b
  EXPECT_EQ(red(other, 4, 8), 0.0f);
}

// lightlab_gl reaches GL only through the entry-point table: the library references no gl*
// symbol (were it to, a binary that links libGL too would send those calls to GLVND, and
// OSMesa would render nothing).
TEST(GlBackend, LibraryCallsNoGlSymbolDirectly) {
  const std::string library = std::string(LIGHTLAB_BINARY_DIR) + "/lib/gl/liblightlab_gl.a";
  if (std::system("command -v nm >/dev/null 2>&1") != 0) GTEST_SKIP() << "no nm";
  std::FILE* pipe = popen(("nm -u " + library + " 2>/dev/null").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string undefined, line;
  char chunk[512];
  while (std::fgets(chunk, sizeof chunk, pipe)) undefined += chunk;
  ASSERT_EQ(pclose(pipe), 0) << "nm failed on " << library;
  std::istringstream lines(undefined);
  int osmesa = 0;
  while (std::getline(lines, line)) {
    const std::string symbol = line.substr(line.find_last_of(' ') + 1);
    EXPECT_NE(symbol.rfind("gl", 0), 0u) << "direct GL call: " << symbol;
    osmesa += symbol.rfind("OSMesa", 0) == 0 ? 1 : 0;
  }
  EXPECT_GE(osmesa, 1);  // the scan saw the library's undefined symbols
}

}  // namespace
}  // namespace lightlab::gl
