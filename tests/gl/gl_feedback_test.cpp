// The vertex level: GL's lit vertex colours through feedback mode (GL_3D_COLOR), one GL_POINT
// per mesh vertex behind a glPassThrough carrying its index, against the specification's
// equation evaluated in long double on the same mesh and matrices (reference/lighting.h).
#include "compare/policy.h"
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "gl/levels.h"
#include "gl_test_backend.h"
#include "reference/bound.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/transform.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

using test_support::makeBackend;
using test_support::processDriver;

#define SKIP_ON_SOFTPIPE()                                                              \
  if (processDriver() == "softpipe")                                                    \
  GTEST_SKIP() << "softpipe crashes in feedback mode (docs/llvmpipe.md): refused, see " \
                  "RefusesSoftpipe"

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

// A plane [-1,1]² (divisions² quads) under ortho [-4,4]² on 16×16 pixels, lit head-on.
scene::Scene planeScene(glm::vec3 translate, int divisions = 1) {
  scene::Scene s;
  s.image.width = s.image.height = 16;
  s.camera.projection = scene::Projection::Ortho;
  s.camera.ortho = {-4.0f, 4.0f, -4.0f, 4.0f};
  s.lights = {scene::defaultLight(0)};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.mesh.divisions = divisions;
  plane.translate = translate;
  s.objects = {plane};
  return s;
}

TEST(GlFeedback, RefusesSoftpipe) {
  if (processDriver() != "softpipe") GTEST_SKIP() << "runs where GALLIUM_DRIVER=softpipe";
  const scene::Scene s = planeScene({0.0f, 0.0f, 0.0f});
  auto backend = makeBackend(16, 16);
  ASSERT_TRUE(backend);
  const FeedbackResult result = feedbackVertexColors(*backend, s, scene::prepare(s));
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.error.find("softpipe"), std::string::npos) << result.error;
  EXPECT_NE(result.error.find("llvmpipe"), std::string::npos) << result.error;
  EXPECT_TRUE(result.trace.calls.empty());  // refused before any GL call
}

// Window coordinates in GL's convention (origin bottom left, y up) although OSMesa's buffer is
// drawn y-down: a plane in the upper right quarter has its vertices at window x, y in {10, 14}
// (ortho [-4, 4] on 16 pixels: 2 pixels per unit; every step exact in float).
TEST(GlFeedback, WindowCoordinatesAreGlsConvention) {
  SKIP_ON_SOFTPIPE();
  const scene::Scene s = planeScene({2.0f, 2.0f, 0.0f});
  const scene::PreparedScene prepared = scene::prepare(s);
  auto backend = makeBackend(16, 16);
  ASSERT_TRUE(backend);
  const FeedbackResult result = feedbackVertexColors(*backend, s, prepared);
  ASSERT_TRUE(result.ok()) << result.error;
  ASSERT_EQ(result.objects.size(), 1u);
  const scene::Mesh& mesh = *prepared.objects[0].mesh;
  ASSERT_EQ(result.objects[0].vertices.size(), mesh.positions.size());
  EXPECT_EQ(result.objects[0].clipped, 0u);
  // Depth: the plane is at eye z = -5 between near 0.1 and far 100; ortho's z_ndc =
  // (-2·z_eye - (far + near)) / (far - near), window z = (z_ndc + 1)/2; a few float roundings
  // of values ≤ 1: 1e-6.
  const double zNdc = (-2.0 * -5.0 - (100.0 + 0.1)) / (100.0 - 0.1);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const FeedbackVertex& v = result.objects[0].vertices[i];
    ASSERT_TRUE(v.present);
    EXPECT_EQ(v.window.x, mesh.positions[i].x > 0.0f ? 14.0f : 10.0f) << "vertex " << i;
    EXPECT_EQ(v.window.y, mesh.positions[i].y > 0.0f ? 14.0f : 10.0f) << "vertex " << i;
    EXPECT_NEAR(v.window.z, (zNdc + 1.0) / 2.0, 1e-6);
    // Lit head-on by light 0: diffuse 0.8 + model ambient 0.2 · material ambient 0.2 (§2.14.1);
    // under ten float roundings of values ≤ 1: γ(10) < 1e-6.
    EXPECT_NEAR(v.color.r, 0.84, 1e-6);
    EXPECT_EQ(v.color.a, 1.0f);  // alpha: the material's diffuse alpha
  }
}

// A clipped vertex is missing, recognisably: its pass-through is followed by no point. The plane
// x in [3, 5] (divisions 2: columns at x = 3, 4, 5) pokes out of ortho [-4, 4]: the column at 5
// is clipped, the one at 4 lies on the clip boundary and is kept (−w ≤ x ≤ w, §2.12).
TEST(GlFeedback, ClippedVerticesAreMissing) {
  SKIP_ON_SOFTPIPE();
  const scene::Scene s = planeScene({4.0f, 0.0f, 0.0f}, 2);
  const scene::PreparedScene prepared = scene::prepare(s);
  auto backend = makeBackend(16, 16);
  ASSERT_TRUE(backend);
  const FeedbackResult result = feedbackVertexColors(*backend, s, prepared);
  ASSERT_TRUE(result.ok()) << result.error;
  const scene::Mesh& mesh = *prepared.objects[0].mesh;
  std::size_t expectClipped = 0;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const bool outside = mesh.positions[i].x > 0.5f;  // object x = 1: world x = 5
    expectClipped += outside ? 1 : 0;
    EXPECT_EQ(result.objects[0].vertices[i].present, !outside) << "vertex " << i;
    if (!outside) {
      // each colour matched to its own vertex: window x from its own position
      EXPECT_EQ(result.objects[0].vertices[i].window.x,
                mesh.positions[i].x < -0.5f ? 14.0f : 16.0f);
    }
  }
  EXPECT_EQ(expectClipped, 3u);
  EXPECT_EQ(result.objects[0].clipped, 3u);
}

// The lighting state is the Driver's own (driver_session.h): the same glLight*, glMaterial*,
// glLightModel* and glEnable calls in the same order as Driver::draw in a fresh context; then
// per vertex a pass-through and one point.
TEST(GlFeedback, StateCallsAreTheDriversAndEveryVertexIsOnePoint) {
  SKIP_ON_SOFTPIPE();
  const std::vector<scene::Scene> scenes = gallery();
  for (const std::string name : {"spot", "two-sided", "eight-lights"}) {
    auto it = std::find_if(scenes.begin(), scenes.end(),
                           [&](const scene::Scene& s) { return s.name == name; });
    ASSERT_NE(it, scenes.end()) << name;
    const scene::PreparedScene prepared = scene::prepare(*it);
    auto a = makeBackend(prepared.width, prepared.height);
    auto b = makeBackend(prepared.width, prepared.height);
    ASSERT_TRUE(a && b);
    const DrawResult drawn = Driver(*a).draw(*it, prepared);
    const FeedbackResult fed = feedbackVertexColors(*b, *it, prepared);
    ASSERT_TRUE(drawn.ok() && fed.ok()) << drawn.error << fed.error;
    auto lighting = [](const CallTrace& t) {
      std::vector<std::string> calls;
      for (const Call& c : t.calls)
        if (c.name.rfind("glLight", 0) == 0 || c.name.rfind("glMaterial", 0) == 0 ||
            c.name == "glShadeModel" || c.text().find("GL_LIGHT") != std::string::npos ||
            c.text().find("GL_NORMALIZE") != std::string::npos ||
            c.text().find("GL_RESCALE_NORMAL") != std::string::npos)
          calls.push_back(c.text());
      return calls;
    };
    EXPECT_EQ(lighting(fed.trace), lighting(drawn.trace)) << name;
    std::size_t vertices = 0;
    for (const auto& object : prepared.objects) vertices += object.mesh->positions.size();
    EXPECT_EQ(fed.trace.count("glPassThrough"), vertices) << name;
    EXPECT_EQ(fed.trace.count("glDrawArrays"), vertices) << name;
    EXPECT_EQ(fed.trace.count("glDrawElements"), 0u) << name;
    EXPECT_EQ(fed.trace.count("glClear"), 0u) << name;  // no pixels drawn
  }
}

// With separate specular the feedback colour is the primary colour alone (Mesa's feedback reads
// COL0): a white highlight on a dark material is absent from it.
TEST(GlFeedback, SeparateSpecularIsNotInTheFeedbackColour) {
  SKIP_ON_SOFTPIPE();
  scene::Scene s = planeScene({0.0f, 0.0f, 0.0f});
  s.model.colorControl = scene::ColorControl::SeparateSpecular;
  s.model.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
  s.objects[0].front.diffuse = {0.25f, 0.25f, 0.25f, 1.0f};
  s.objects[0].front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  s.objects[0].front.shininess = 1.0f;
  const scene::PreparedScene prepared = scene::prepare(s);
  auto backend = makeBackend(16, 16);
  ASSERT_TRUE(backend);
  const FeedbackResult result = feedbackVertexColors(*backend, s, prepared);
  ASSERT_TRUE(result.ok()) << result.error;
  // Head-on directional light: n·L = 1, so primary = 0.25 (diffuse only); the specular term
  // (n·ĥ)^1 = 1 would add 1 (§2.14.1). Ten float roundings: 1e-6.
  for (const FeedbackVertex& v : result.objects[0].vertices) {
    ASSERT_TRUE(v.present);
    EXPECT_NEAR(v.color.g, 0.25, 1e-6);
  }
  s.model.colorControl = scene::ColorControl::Single;  // and with a single colour it is there
  auto other = makeBackend(16, 16);
  ASSERT_TRUE(other);
  const FeedbackResult single = feedbackVertexColors(*other, s, scene::prepare(s));
  ASSERT_TRUE(single.ok()) << single.error;
  for (const FeedbackVertex& v : single.objects[0].vertices) EXPECT_EQ(v.color.g, 1.0f);  // clamped
}

// Points have no facing: under two-sided lighting the feedback colour is the front colour, even
// for the vertices of triangles that face away.
TEST(GlFeedback, TwoSidedGivesTheFrontColour) {
  SKIP_ON_SOFTPIPE();
  scene::Scene s = planeScene({0.0f, 0.0f, 0.0f});
  s.model.twoSide = true;
  s.objects[0].rotate = scene::Rotation{180.0f, {0.0f, 1.0f, 0.0f}};  // back to the viewer
  s.objects[0].back = scene::Material{};
  s.objects[0].back->emission = {0.0f, 0.0f, 0.5f, 1.0f};
  s.objects[0].front.emission = {0.5f, 0.0f, 0.0f, 1.0f};
  auto backend = makeBackend(16, 16);
  ASSERT_TRUE(backend);
  const FeedbackResult result = feedbackVertexColors(*backend, s, scene::prepare(s));
  ASSERT_TRUE(result.ok()) << result.error;
  for (const FeedbackVertex& v : result.objects[0].vertices) {
    ASSERT_TRUE(v.present);
    // front: emission red 0.5, the normal faces away (n·L < 0): ambient 0.04 only
    EXPECT_NEAR(v.color.r, 0.54, 1e-6);
    EXPECT_NEAR(v.color.b, 0.04, 1e-6);  // not the back material's blue emission
  }
}

// Every vertex of every gallery scene GL can render: |GL − truth| within GL's accuracy through
// the equation (docs/tolerance.md, vertex level: the threshold of compare::vertexTolerance),
// except vertices whose truth lies within its own error bound of a discontinuity (n·VP = 0,
// the spot cone: "unstable", counted). The truth is the equation in long double on the same
// float mesh and matrices (eye position and normal transformed in long double).
TEST(GlFeedback, GalleryVertexColoursAgainstTheSpecification) {
  SKIP_ON_SOFTPIPE();
  using LD = long double;
  using B = reference::Bound<LD, reference::FloatRounding>;
  const std::vector<scene::Scene> scenes = gallery();
  ASSERT_GE(scenes.size(), 20u);
  std::size_t allVertices = 0, allFailures = 0;
  for (const scene::Scene& s : scenes) {
    const scene::PreparedScene prepared = scene::prepare(s);
    auto backend = makeBackend(prepared.width, prepared.height);
    ASSERT_TRUE(backend);
    const FeedbackResult result = feedbackVertexColors(*backend, s, prepared, DrawOptions{false});
    ASSERT_TRUE(result.ok()) << s.name << ": " << result.error;
    const double threshold = compare::vertexTolerance(compare::profileOf(s)).threshold();
    std::size_t vertices = 0, clipped = 0, unstable = 0, exactFloat = 0, failures = 0;
    double maxTruth = 0.0, maxFloat = 0.0;
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      const reference::LightingSetup<float> setupF = reference::makeSetup<float>(s, prepared, k);
      const reference::LightingSetup<LD> setupL = reference::makeSetup<LD>(s, prepared, k);
      const reference::Lighting<float> lightF(setupF);
      const reference::Lighting<LD> lightL(setupL);
      const reference::Lighting<B> lightB(
          reference::boundSetup<reference::FloatRounding>(setupL, setupF));
      const glm::mat4& m = prepared.objects[k].eyeFromObject;
      const auto normalsF = reference::makeNormalTransform<float>(m, s.render.normalize);
      const auto normalsL = reference::makeNormalTransform<LD>(m, s.render.normalize);
      const scene::Mesh& mesh = *prepared.objects[k].mesh;
      for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const FeedbackVertex& v = result.objects[k].vertices[i];
        if (!v.present) {
          ++clipped;
          continue;
        }
        ++vertices;
        const glm::vec4 eyeF = reference::eyePosition<float>(m, mesh.positions[i]);
        const glm::vec3 normalF = reference::eyeNormal(normalsF, mesh.normals[i]);
        const auto eyeL = reference::eyePosition<LD>(m, mesh.positions[i]);
        const auto normalL = reference::eyeNormal(normalsL, mesh.normals[i]);
        const glm::vec4 colourF = lightF.shade(eyeF, normalF, false).primary;
        const auto colourL = lightL.shade(eyeL, normalL, false).primary;
        const glm::vec<4, B> p(B(eyeF.x), B(eyeF.y), B(eyeF.z), B(eyeF.w));
        const glm::vec<3, B> n(B(normalF.x), B(normalF.y), B(normalF.z));
        const auto bound = lightB.shade(p, n, false).primary;
        exactFloat += colourF == v.color ? 1 : 0;
        bool isUnstable = false;
        for (int c = 0; c < 4; ++c) isUnstable = isUnstable || bound[c].unstable;
        if (isUnstable) {
          ++unstable;
          continue;
        }
        for (int c = 0; c < 4; ++c) {
          const double e = std::abs(double(LD(v.color[c]) - colourL[c]));
          maxTruth = std::max(maxTruth, e);
          maxFloat = std::max(maxFloat, double(std::abs(v.color[c] - colourF[c])));
          if (e > threshold && ++failures <= 3)
            ADD_FAILURE() << s.name << " object " << k << " vertex " << i << " channel " << c
                          << ": GL " << v.color[c] << ", truth " << double(colourL[c])
                          << ", threshold " << threshold;
        }
      }
    }
    std::printf(
        "[ measured ] %-22s %6zu vertices (%zu clipped, %zu unstable): max |GL - truth| "
        "%.3g (threshold %.3g), max |GL - float reference| %.3g, %5.1f%% bit-exact\n",
        s.name.c_str(), vertices, clipped, unstable, maxTruth, threshold, maxFloat,
        vertices ? 100.0 * double(exactFloat) / double(vertices) : 0.0);
    allVertices += vertices;
    allFailures += failures;
  }
  EXPECT_EQ(allFailures, 0u);
  EXPECT_GT(allVertices, 10000u);
}

}  // namespace
}  // namespace lightlab::gl
