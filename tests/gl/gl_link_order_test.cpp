// Built with libGL (GLVND) linked before libOSMesa (tests/gl/CMakeLists.txt): every gl* symbol
// of this executable resolves to libGL, which renders nothing for an OSMesa context. lightlab
// reaches GL only through the backend's entry points (api.h), so its OSMesa images are still
// right (docs/architecture.md, "Entry points per backend").
#include "gl/backend.h"
#include "gl/driver.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

// libGL's glGetString, declared here (GL headers stay in lib/gl): referencing it makes the
// linker take the symbol from the first library that defines it.
extern "C" const unsigned char* glGetString(unsigned int name);

namespace lightlab::gl {
namespace {

constexpr unsigned kGlRenderer = 0x1F01;  // GL_RENDERER

std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

BackendResult make(BackendKind kind, int width, int height) {
  BackendOptions options;
  options.kind = kind;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  return createBackend(options);
}

std::string libraryOf(const void* symbol) {
  Dl_info info{};
  if (dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return {};
  return info.dli_fname;
}

TEST(GlLinkOrder, GlSymbolsComeFromLibGL) {
  // The link order this test exists for: glGetString is libGL's, not libOSMesa's.
  const std::string from = libraryOf(reinterpret_cast<const void*>(&glGetString));
  EXPECT_NE(from.find("libGL.so"), std::string::npos) << from;
  EXPECT_EQ(from.find("OSMesa"), std::string::npos) << from;
}

TEST(GlLinkOrder, OSMesaStillRendersTheRightImage) {
  // A plane [-1,1]² translated to (2, 2) under ortho [-4, 4]² on 16×8 pixels, lit head-on by
  // light 0: x pixels 10..13, rows 1..2 from the top (as gl_backend_test), colour 0.8 + 0.2·0.2.
  scene::Scene s;
  s.image.width = 16;
  s.image.height = 8;
  s.camera.projection = scene::Projection::Ortho;
  s.camera.ortho = {-4.0f, 4.0f, -4.0f, 4.0f};
  s.lights = {scene::defaultLight(0)};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.translate = {2.0f, 2.0f, 0.0f};
  s.objects = {plane};
  BackendResult made = make(BackendKind::OSMesa, 16, 8);
  ASSERT_TRUE(made.backend) << made.error;
  EXPECT_EQ(made.backend->info().renderer.rfind(processDriver(), 0), 0u);
  const DrawResult drawn = Driver(*made.backend).draw(s, scene::prepare(s));
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  std::vector<float> rgba(16 * 8 * 4);
  made.backend->readPixels(rgba.data());
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      const bool inside = x >= 10 && x <= 13 && y >= 1 && y <= 2;
      const float red = rgba[(std::size_t(y) * 16 + x) * 4];
      // ten float roundings of values ≤ 1: γ(10) < 1e-6
      if (inside)
        EXPECT_NEAR(red, 0.84, 1e-6) << "pixel (" << x << ", " << y << ")";
      else
        EXPECT_EQ(red, 0.0f) << "pixel (" << x << ", " << y << ")";
    }
  // What a direct call would have met: libGL with no context of its own answers nothing.
  EXPECT_EQ(glGetString(kGlRenderer), nullptr);
}

// A whole gallery scene: OSMesa in this executable gives the pixels EGL gives (EGL's entry
// points do not depend on the link order; gl_egl_test shows the two equal in a normal build).
TEST(GlLinkOrder, GalleryScenePixelsEqualEgl) {
  scene::LoadResult loaded =
      scene::loadScene(std::string(LIGHTLAB_SOURCE_DIR) + "/app/scenes/shading-gouraud.toml");
  ASSERT_TRUE(loaded.ok());
  const scene::PreparedScene prepared = scene::prepare(*loaded.scene);
  BackendResult osmesa = make(BackendKind::OSMesa, prepared.width, prepared.height);
  BackendResult egl = make(BackendKind::Egl, prepared.width, prepared.height);
  ASSERT_TRUE(osmesa.backend && egl.backend) << osmesa.error << egl.error;
  ASSERT_TRUE(Driver(*osmesa.backend).draw(*loaded.scene, prepared).ok());
  ASSERT_TRUE(Driver(*egl.backend).draw(*loaded.scene, prepared).ok());
  std::vector<float> a(std::size_t(prepared.width) * prepared.height * 4), b(a.size());
  osmesa.backend->readPixels(a.data());
  egl.backend->readPixels(b.data());
  EXPECT_EQ(a, b);
  std::size_t lit = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) lit += a[i] > 0.1f ? 1 : 0;
  EXPECT_GT(lit, a.size() / 4 / 10);  // the spheres are there
}

}  // namespace
}  // namespace lightlab::gl
