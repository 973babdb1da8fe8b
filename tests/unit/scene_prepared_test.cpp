// prepare(): the float matrices GL loads and the reference reads, and shared meshes.
#include "scene/prepared.h"

#include <gtest/gtest.h>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

#include <cmath>
#include <numbers>

namespace lightlab::scene {
namespace {

// Keeps the compiler from folding glm's float trigonometry at compile time (GCC folds tanf with
// MPFR, correctly rounded; the library calls glibc's tanf at run time: they may differ by ulps).
float runtime(float v) {
  volatile float x = v;
  return x;
}

glm::dvec4 apply(const glm::mat4& m, glm::dvec4 p) { return glm::dmat4(m) * p; }

// A float matrix product of a few terms of magnitude ≤ ~10 has absolute error below
// 4 · 2^-24 · 10 · (number of terms, 4) ≈ 1e-5; 1e-4 covers the chained view · model products.
constexpr double kMatrixTolerance = 1e-4;

TEST(ScenePrepared, PerspectiveFollowsGluPerspective) {
  Scene s;
  s.image.width = 400;
  s.image.height = 200;
  s.camera.fovY = 60.0f;
  s.camera.zNear = 1.0f;
  s.camera.zFar = 11.0f;
  const PreparedScene p = prepare(s);
  EXPECT_EQ(p.width, 400);
  EXPECT_EQ(p.height, 200);
  EXPECT_EQ(p.clipFromEye, glm::perspective(glm::radians(runtime(60.0f)), runtime(2.0f),
                                            runtime(1.0f), runtime(11.0f)));
  // gluPerspective's matrix (column-major m[col][row]), in double
  const double f = 1.0 / std::tan(std::numbers::pi / 6.0);
  EXPECT_NEAR(p.clipFromEye[0][0], f / 2.0, 1e-6);  // |f| < 2: float rounding ≈ 2^-23
  EXPECT_NEAR(p.clipFromEye[1][1], f, 1e-6);
  EXPECT_NEAR(p.clipFromEye[2][2], -(11.0 + 1.0) / (11.0 - 1.0), 1e-6);
  EXPECT_NEAR(p.clipFromEye[3][2], -2.0 * 11.0 * 1.0 / (11.0 - 1.0), 1e-6);
  EXPECT_EQ(p.clipFromEye[2][3], -1.0f);
  // the near plane maps to depth -1, the far plane to +1 (GL's convention)
  const glm::dvec4 nearPoint = apply(p.clipFromEye, {0, 0, -1, 1});
  const glm::dvec4 farPoint = apply(p.clipFromEye, {0, 0, -11, 1});
  EXPECT_NEAR(nearPoint.z / nearPoint.w, -1.0, 1e-6);
  EXPECT_NEAR(farPoint.z / farPoint.w, 1.0, 1e-6);

  const PreparedScene q = prepare(s, 100, 100);  // an override changes the aspect
  EXPECT_EQ(q.width, 100);
  EXPECT_EQ(q.height, 100);
  EXPECT_NEAR(q.clipFromEye[0][0], f, 1e-6);
}

TEST(ScenePrepared, OrthoFollowsGlOrtho) {
  Scene s;
  s.camera.projection = Projection::Ortho;
  s.camera.ortho = glm::vec4(-4.0f, 2.0f, -1.0f, 3.0f);
  s.camera.zNear = -2.0f;
  s.camera.zFar = 6.0f;
  const PreparedScene p = prepare(s);
  EXPECT_EQ(p.clipFromEye, glm::ortho(runtime(-4.0f), runtime(2.0f), runtime(-1.0f), runtime(3.0f),
                                      runtime(-2.0f), runtime(6.0f)));
  // corners map to the cube's corners: exact in float (powers of two and small integers)
  const glm::dvec4 a = apply(p.clipFromEye, {-4, -1, 2, 1});  // left bottom near (z = -near)
  const glm::dvec4 b = apply(p.clipFromEye, {2, 3, -6, 1});   // right top far
  EXPECT_NEAR(a.x, -1.0, 1e-6);
  EXPECT_NEAR(a.y, -1.0, 1e-6);
  EXPECT_NEAR(a.z, -1.0, 1e-6);
  EXPECT_NEAR(b.x, 1.0, 1e-6);
  EXPECT_NEAR(b.y, 1.0, 1e-6);
  EXPECT_NEAR(b.z, 1.0, 1e-6);
}

TEST(ScenePrepared, ViewFollowsGluLookAt) {
  Scene s;
  s.camera.eye = glm::vec3(3.0f, 4.0f, 5.0f);
  s.camera.center = glm::vec3(0.0f, 1.0f, 0.0f);
  const PreparedScene p = prepare(s);
  EXPECT_EQ(p.eyeFromWorld, glm::lookAt(s.camera.eye, s.camera.center, s.camera.up));
  const glm::dvec4 eye = apply(p.eyeFromWorld, {3, 4, 5, 1});
  EXPECT_NEAR(glm::length(glm::dvec3(eye)), 0.0, kMatrixTolerance);  // the eye at the origin
  const glm::dvec4 center = apply(p.eyeFromWorld, {0, 1, 0, 1});
  const double distance = std::sqrt(9.0 + 9.0 + 25.0);
  EXPECT_NEAR(center.x, 0.0, kMatrixTolerance);  // straight ahead, down -z
  EXPECT_NEAR(center.y, 0.0, kMatrixTolerance);
  EXPECT_NEAR(center.z, -distance, kMatrixTolerance);
}

TEST(ScenePrepared, ModelIsTranslateRotateScale) {
  Scene s;
  s.camera.eye = glm::vec3(0.0f, 0.0f, 5.0f);
  Object o;
  o.translate = glm::vec3(0.0f, 0.0f, 1.0f);
  o.rotate = Rotation{90.0f, glm::vec3(0.0f, 0.0f, 2.0f)};  // the axis is normalized, as glRotate
  o.scale = glm::vec3(2.0f, 1.0f, 1.0f);
  s.objects = {o};
  const PreparedScene p = prepare(s);
  ASSERT_EQ(p.objects.size(), 1u);
  // (1,0,0) → scale → (2,0,0) → rotate 90° about z → (0,2,0) → translate → (0,2,1) → view
  // (eye at z = 5): (0, 2, -4)
  const glm::dvec4 q = apply(p.objects[0].eyeFromObject, {1, 0, 0, 1});
  EXPECT_NEAR(q.x, 0.0, kMatrixTolerance);
  EXPECT_NEAR(q.y, 2.0, kMatrixTolerance);
  EXPECT_NEAR(q.z, -4.0, kMatrixTolerance);
  const glm::mat4 model = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), o.translate),
                                                 glm::radians(90.0f), o.rotate->axis),
                                     o.scale);
  EXPECT_EQ(p.objects[0].eyeFromObject, p.eyeFromWorld * model);  // the same float operations
}

TEST(ScenePrepared, EqualMeshSpecsShareOneMesh) {
  Scene s;
  Object a;  // sphere 32 × 16
  Object b = a;
  b.translate = glm::vec3(3.0f);
  b.mesh.innerRadius = 0.5f;  // a torus field: irrelevant to a sphere
  Object c = a;
  c.mesh.slices = 8;
  Object d;
  d.mesh.kind = MeshKind::Cube;
  s.objects = {a, b, c, d, a};
  const PreparedScene p = prepare(s);
  ASSERT_EQ(p.objects.size(), 5u);
  for (const auto& o : p.objects) ASSERT_TRUE(o.mesh);
  EXPECT_EQ(p.objects[0].mesh, p.objects[1].mesh);
  EXPECT_EQ(p.objects[0].mesh, p.objects[4].mesh);
  EXPECT_NE(p.objects[0].mesh, p.objects[2].mesh);
  EXPECT_NE(p.objects[0].mesh, p.objects[3].mesh);
  EXPECT_EQ(p.objects[0].mesh->triangleCount(), 2u * 32 * 15);
  EXPECT_EQ(p.objects[2].mesh->triangleCount(), 2u * 8 * 15);
  EXPECT_EQ(p.objects[3].mesh->triangleCount(), 12u);
}

}  // namespace
}  // namespace lightlab::scene
