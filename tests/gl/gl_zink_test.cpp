// zink (GL on Vulkan, over lavapipe) through EGL: a lit plane against the GL 2.1 formula
// (§2.14.1) computed here by hand in double, as gl_terms_test does on OSMesa; a lit probe point
// against Mesa's known shininess-0 value (docs/lighting.md), which zink shares;
// and the refusals that need no Vulkan (zink on OSMesa). Skipped, with the reason, where
// lavapipe's Vulkan ICD is not installed (Debian: mesa-vulkan-drivers). docs/zink.md.
//
// The process sets zink's environment itself (gl::driverEnvironment: GALLIUM_DRIVER=zink,
// LIBGL_ALWAYS_SOFTWARE=1, VK_ICD_FILENAMES pinned to lavapipe) before its first context; every
// test of this file runs in its own process (gtest_discover_tests), so nothing else here has
// initialized EGL with another driver first.
#include "gl/backend.h"
#include "gl/driver.h"
#include "gl/levels.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

// Float's unit roundoff and pbrt's γ(n): |error| ≤ γ(n)·|value| after n rounded operations.
constexpr double kU = 0x1p-24;
constexpr double gamma(int n) { return n * kU / (1.0 - n * kU); }
// Tolerance, derived as in gl_terms_test: fewer than 48 rounded float operations on any path
// from the inputs to a lit colour, so |GL − exact| ≤ γ(48)·Σ|term|; the specular power (here
// x^0) may be off by the specification's 1 part in 1e5 (§2.1.1) of its term. Σ|term| ≤ 1 for
// every colour below (none is clamped), so the tolerance is γ(48) + 1e-5 ≈ 1.3e-5.
constexpr double kTolerance = gamma(48) + 1e-5;

class Zink : public testing::Test {
 protected:
  void SetUp() override {
    if (std::string missing = driverMissing("zink"); !missing.empty()) GTEST_SKIP() << missing;
    for (const auto& [name, value] : driverEnvironment("zink"))
      ::setenv(name.c_str(), value.c_str(), 1);
  }

  static BackendResult make(int width, int height, PixelFormat format = PixelFormat::RGBA32F) {
    BackendOptions options;
    options.kind = defaultBackend("zink");
    options.driver = "zink";
    options.width = width;
    options.height = height;
    options.format = format;
    return createBackend(options);
  }
};

TEST(ZinkRefusal, OSMesaIsRefusedNamingEgl) {
  // Measured: OSMesa with GALLIUM_DRIVER=zink ends in SIGSEGV; createBackend refuses it before.
  EXPECT_EQ(defaultBackend("zink"), BackendKind::Egl);
  EXPECT_EQ(defaultBackend("llvmpipe"), BackendKind::OSMesa);
  const std::string refusal = backendRefusal("zink", BackendKind::OSMesa);
  EXPECT_NE(refusal.find("EGL"), std::string::npos) << refusal;
  EXPECT_TRUE(backendRefusal("zink", BackendKind::Egl).empty());
  BackendOptions options;
  options.kind = BackendKind::OSMesa;
  options.driver = "zink";
  const BackendResult made = createBackend(options);
  EXPECT_FALSE(made.backend);
  EXPECT_EQ(made.error, refusal);
}

TEST_F(Zink, RendererIsZinkOverLavapipe) {
  const BackendResult made = make(4, 4);
  ASSERT_TRUE(made.backend) << made.error;
  const ContextInfo info = made.backend->info();
  // "zink (llvmpipe (LLVM 15.0.6, 256 bits))": zink over lavapipe's llvmpipe-based device.
  EXPECT_EQ(info.renderer.rfind("zink", 0), 0u) << info.renderer;
  EXPECT_NE(info.renderer.find("llvmpipe"), std::string::npos) << info.renderer;
  EXPECT_EQ(info.backend, "egl");
  std::printf("[ measured ] GL_RENDERER %s, GL_VERSION %s\n", info.renderer.c_str(),
              info.version.c_str());
}

// One probe point (GL's equation at one GL_POINT, the probe level's way) with normal
// (0.6, 0, 0.8), lit by a positional light with k0 = 2, the material's specular 1 and
// shininess 0. The specification gives c = a_cm·a_cs + (1/k0)·(n·VP̂ d_cm·d_cl + s_cm·s_cl)
// (0⁰ = 1); Mesa's fixed-function program, with shininess 0 and an attenuated light, raises
// n·VP̂ to the power n·VP̂ instead of 1 (docs/lighting.md, "Where GL and the specification part",
// item 1; llvmpipe and softpipe measured). zink runs the same program, lowered to SPIR-V: the
// test asserts Mesa's value, and that it is not the specification's.
TEST_F(Zink, ProbePointHasMesasShininessZeroValue) {
  constexpr int kSize = 64;
  scene::Scene s;
  s.image.width = s.image.height = kSize;
  s.camera.projection = scene::Projection::Ortho;
  s.camera.ortho = {-2.0f, 2.0f, -2.0f, 2.0f};
  scene::Light light = scene::defaultLight(0);
  light.position = {1.0f, 0.0f, -3.0f, 1.0f};
  light.attenuation = {2.0f, 0.0f, 0.0f};
  light.diffuse = {1.0f, 0.5f, 0.25f, 1.0f};
  s.lights = {light};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  plane.front.shininess = 0.0f;
  s.objects = {plane};
  const scene::PreparedScene prepared = scene::prepare(s);

  // Eye position (1/32, 1/32, −5): window (32.5, 32.5) under ortho [−2, 2]² on 64², the centre of
  // pixel (32, 31) counted from the top.
  const glm::vec3 p{1.0f / 32, 1.0f / 32, -5.0f};
  const glm::vec3 n{0.6f, 0.0f, 0.8f};
  const BackendResult made = make(kSize, kSize);
  ASSERT_TRUE(made.backend) << made.error;
  const ProbeResult r = probePoints(*made.backend, s, prepared, {0}, {p}, {n}, {{32, 31}});
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.landed.size(), 1u);
  ASSERT_TRUE(r.landed[0]) << "the probe landed at (" << r.landedAt[0].x << ", " << r.landedAt[0].y
                           << ")";

  const glm::dvec3 vp = glm::dvec3(light.position) - glm::dvec3(p);
  const double nDotVp = glm::dot(glm::dvec3(n), glm::normalize(vp));
  ASSERT_GT(nDotVp, 0.0);
  const glm::dvec3 ambient = glm::dvec3(s.model.ambient) * glm::dvec3(plane.front.ambient);
  const glm::dvec3 diffuse =
      0.5 * nDotVp * glm::dvec3(plane.front.diffuse) * glm::dvec3(light.diffuse);
  const glm::dvec3 specular = 0.5 * glm::dvec3(plane.front.specular) * glm::dvec3(light.specular);
  const glm::dvec3 mesa = ambient + diffuse + std::pow(nDotVp, nDotVp) * specular;
  const glm::dvec3 spec = ambient + diffuse + specular;
  for (int c = 0; c < 3; ++c) {
    ASSERT_LE(spec[c], 1.0);  // no clamp: Σ|term| ≤ 1
    EXPECT_NEAR(r.colors[0][c], mesa[c], kTolerance) << "channel " << c;
    // The two differ by 0.5·(1 − 0.98145^0.98145) ≈ 0.0091, 700 tolerances.
    EXPECT_GT(std::abs(r.colors[0][c] - spec[c]), 100 * kTolerance) << "channel " << c;
  }
  EXPECT_EQ(r.colors[0].a, plane.front.diffuse.a);
  std::printf(
      "[ measured ] zink probe (%.9g %.9g %.9g); Mesa's (n·VP)^(n·VP) (%.9g %.9g %.9g); "
      "the specification's (%.9g %.9g %.9g)\n",
      r.colors[0].r, r.colors[0].g, r.colors[0].b, mesa.r, mesa.g, mesa.b, spec.r, spec.g, spec.b);
}

// A plane facing the viewer under a directional light at n·VP = 0.8, drawn by the Driver into
// an RGBA32F FBO: every vertex has the same colour, so every interior pixel shows it.
TEST_F(Zink, LitPlaneMatchesTheFormula) {
  constexpr int kSize = 64;
  scene::Scene s;
  s.image.width = s.image.height = kSize;
  s.camera.projection = scene::Projection::Ortho;
  s.camera.ortho = {-2.0f, 2.0f, -2.0f, 2.0f};
  scene::Light light = scene::defaultLight(0);
  light.position = {0.6f, 0.0f, 0.8f, 0.0f};
  light.diffuse = {1.0f, 0.5f, 0.25f, 1.0f};
  s.lights = {light};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.front.specular = {0.25f, 0.25f, 0.25f, 1.0f};
  plane.front.shininess = 0.0f;
  s.objects = {plane};
  const scene::PreparedScene prepared = scene::prepare(s);
  const BackendResult made = make(kSize, kSize);
  ASSERT_TRUE(made.backend) << made.error;
  const DrawResult drawn = Driver(*made.backend).draw(s, prepared);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  std::vector<float> px(std::size_t(kSize) * kSize * 4);
  ASSERT_EQ(made.backend->readPixels(px.data()), "");

  // n·VP: (0,0,1)·normalize(0.6, 0, 0.8) in double; ĥ = normalize(VP̂ + (0,0,1)), n·ĥ > 0.
  const double nDotVp = glm::dot(glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(0.6f, 0, 0.8f)));
  const glm::dvec3 want = glm::dvec3(s.model.ambient) * glm::dvec3(plane.front.ambient) +
                          nDotVp * glm::dvec3(plane.front.diffuse) * glm::dvec3(light.diffuse) +
                          glm::dvec3(plane.front.specular) * glm::dvec3(light.specular);
  // The plane [−1, 1]² covers pixel centres 16..47: probe 24..39, eight pixels from its edges.
  double worst = 0;
  int bad = 0;
  for (int y = 24; y <= 39; ++y)
    for (int x = 24; x <= 39; ++x)
      for (int c = 0; c < 3; ++c) {
        ASSERT_LE(want[c], 1.0);
        const double error = std::abs(double(px[(std::size_t(y) * kSize + x) * 4 + c]) - want[c]);
        worst = std::max(worst, error);
        bad += error <= kTolerance ? 0 : 1;
      }
  EXPECT_EQ(bad, 0) << "worst |zink − formula| " << worst << ", tolerance " << kTolerance;
  std::printf(
      "[ measured ] zink lit plane: max |GL − formula| = %.3g over 16² pixels (%.9g %.9g "
      "%.9g)\n",
      worst, want.r, want.g, want.b);
}

}  // namespace
}  // namespace lightlab::gl
