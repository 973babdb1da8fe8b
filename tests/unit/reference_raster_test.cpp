// The reference's transform, clipping and rasterization on the CPU alone: snapping, the fill
// rule (shared edges hit each pixel exactly once), clipping, flat and smooth interpolation,
// depth, determinism. tests/gl/raster_rules_test.cpp checks the same rules against llvmpipe.
#include "reference/clip.h"
#include "reference/raster.h"
#include "reference/renderer.h"
#include "reference/transform.h"
#include "scene/mesh.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace lightlab::reference {
namespace {

// ---------------------------------------------------------------------------------------------
// Helpers: the geometry pipeline alone, counting how many triangles hit each pixel.

struct NoAttributes {};

struct HitCounts {
  int width = 0, height = 0;
  std::vector<int> front, back;  // per pixel (llvmpipe's rows), by facing
  int at(const std::vector<int>& v, int x, int y) const { return v[std::size_t(y * width + x)]; }
};

// Transforms, clips and rasterizes every triangle of `mesh` (no depth test) and counts hits.
HitCounts countHits(const scene::Mesh& mesh, const glm::mat4& clipFromObject, int width, int height,
                    bool yDown = true) {
  HitCounts h;
  h.width = width;
  h.height = height;
  h.front.assign(std::size_t(width * height), 0);
  h.back.assign(std::size_t(width * height), 0);
  const Viewport viewport = makeViewport(width, height, yDown);
  std::vector<PolygonVertex<NoAttributes>> v(mesh.positions.size());
  std::vector<unsigned> masks(mesh.positions.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].clip = clipPosition(clipFromObject, mesh.positions[i]);
    v[i].window = toWindow(v[i].clip, viewport);
    masks[i] = clipMask(v[i].clip);
  }
  auto raster = [&](const PolygonVertex<NoAttributes>& a, const PolygonVertex<NoAttributes>& b,
                    const PolygonVertex<NoAttributes>& c) {
    const auto s = setupTriangle(a.window, b.window, c.window, yDown, yDown, CullMode::None);
    if (!s) return;
    std::vector<int>& counts = s->frontFacing ? h.front : h.back;
    forEachCoveredPixel(s->edges, width, height,
                        [&](int x, int y) { ++counts[std::size_t(y * width + x)]; });
  };
  const auto keep = [](const NoAttributes& a, const NoAttributes&, float) { return a; };
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const auto i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    const unsigned any = masks[i0] | masks[i1] | masks[i2];
    if (any == 0) {
      raster(v[i0], v[i1], v[i2]);
    } else if ((masks[i0] & masks[i1] & masks[i2]) == 0) {
      const auto polygon = clipTriangle(v[i0], v[i1], v[i2], any, viewport, keep);
      for (std::size_t k = 2; k < polygon.size(); ++k)
        raster(polygon[k - 1], polygon[k], polygon[0]);
    }
  }
  return h;
}

// The window position (buffer orientation) of an object point, in double.
glm::dvec2 windowOf(const glm::mat4& clipFromObject, const glm::vec3& p, int width, int height,
                    bool yDown) {
  const glm::dvec4 c = glm::dmat4(clipFromObject) * glm::dvec4(p, 1.0);
  const double x = (c.x / c.w + 1.0) * 0.5 * width;
  const double y = (c.y / c.w + 1.0) * 0.5 * height;
  return {x, yDown ? height - y : y};
}

// Signed distance (pixels) of point q from the convex polygon's boundary: > 0 inside.
double insideDistance(const std::vector<glm::dvec2>& polygon, glm::dvec2 q) {
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    area += a.x * b.y - a.y * b.x;
  }
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const glm::dvec2 e = b - a;
    const double cross = e.x * (q.y - a.y) - e.y * (q.x - a.x);
    d = std::min(d, (area > 0 ? cross : -cross) / glm::length(e));
  }
  return d;
}

glm::mat4 tiltedView(float aspect) {
  const glm::mat4 projection = glm::perspective(glm::radians(50.0f), aspect, 0.1f, 100.0f);
  const glm::mat4 view = glm::lookAt(glm::vec3(0.7f, 0.4f, 3.1f), glm::vec3(0.05f, -0.03f, 0.0f),
                                     glm::vec3(0.1f, 1.0f, 0.0f));
  const glm::mat4 model =
      glm::rotate(glm::mat4(1.0f), glm::radians(37.0f), glm::normalize(glm::vec3(1, 2, 0.5f)));
  return mesaMultiply(projection, view * model);
}

// ---------------------------------------------------------------------------------------------
// Snapping and the fill rule.

TEST(ReferenceRaster, SnapSubtractsTheCentreAndRoundsHalfToEven) {
  EXPECT_EQ(snap(0.5f), 0);
  EXPECT_EQ(snap(1.5f), 256);
  EXPECT_EQ(snap(1.0f), 128);
  // (x − 0.5)·256 exactly k + 1/2: ties go to the even neighbour (cvtps2dq), not away from 0.
  EXPECT_EQ(snap(0.5f + 0.5f / 256.0f), 0);
  EXPECT_EQ(snap(0.5f + 1.5f / 256.0f), 2);
  EXPECT_EQ(snap(0.5f + 2.5f / 256.0f), 2);
  EXPECT_EQ(snap(0.5f - 0.5f / 256.0f), 0);
  EXPECT_EQ(snap(0.5f - 1.5f / 256.0f), -2);
  EXPECT_EQ(snap(10.5f + 0.49f / 256.0f), 2560);
  EXPECT_EQ(snap(10.5f + 0.51f / 256.0f), 2561);
}

TEST(ReferenceRaster, ViewportIsFusedAndMirroredForAYDownBuffer) {
  const Viewport down = makeViewport(250, 230, true);
  const Viewport up = makeViewport(250, 230, false);
  EXPECT_EQ(down.scale.y, -115.0f);
  EXPECT_EQ(down.translate.y, 115.0f);
  EXPECT_EQ(up.scale.y, 115.0f);
  const glm::vec4 clip(0.3f, -0.7f, 0.2f, 1.7f);
  const WindowVertex w = toWindow(clip, down);
  const float invW = 1.0f / 1.7f;
  EXPECT_EQ(w.invW, invW);
  EXPECT_EQ(w.x, std::fma(0.3f * invW, 125.0f, 125.0f));
  EXPECT_EQ(w.y, std::fma(-0.7f * invW, -115.0f, 115.0f));
  EXPECT_EQ(w.z, std::fma(0.2f * invW, 0.5f, 0.5f));
  const WindowVertex c = toWindowClipped(clip, down);
  EXPECT_EQ(c.x, 0.3f * invW * 125.0f + 125.0f);
}

// A square with its corners on pixel centres, in GL window coordinates (y up), as two
// triangles: GL's bottom-left convention keeps the left column and the bottom row of centres
// on its edges and drops the right column and the top row, in either buffer orientation.
TEST(ReferenceRaster, FillRuleIsBottomLeftInGlWindowCoordinates) {
  const int size = 64;
  for (bool yDown : {true, false}) {
    const Viewport viewport = makeViewport(size, size, yDown);
    auto vertex = [&](float x, float y) {  // GL window coordinates → clip (identity matrices)
      return toWindow(glm::vec4((x - 32.0f) / 32.0f, (y - 32.0f) / 32.0f, 0.0f, 1.0f), viewport);
    };
    const WindowVertex a = vertex(20.5f, 20.5f), b = vertex(30.5f, 20.5f), c = vertex(30.5f, 30.5f),
                       d = vertex(20.5f, 30.5f);
    std::vector<int> hits(size * size, 0);
    for (const auto& [p, q, r] : {std::array{a, b, c}, std::array{a, c, d}}) {
      const auto s = setupTriangle(p, q, r, yDown, yDown, CullMode::None);
      ASSERT_TRUE(s);
      EXPECT_TRUE(s->frontFacing) << "counter-clockwise in GL window coordinates is front";
      forEachCoveredPixel(s->edges, size, size, [&](int x, int y) { ++hits[y * size + x]; });
    }
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const int glY = yDown ? size - 1 - y : y;
        const bool inside = x >= 20 && x <= 29 && glY >= 20 && glY <= 29;
        ASSERT_EQ(hits[y * size + x], inside ? 1 : 0)
            << "pixel (" << x << ", GL y " << glY << "), yDown " << yDown;
      }
    }
  }
}

// Every pixel whose centre lies inside a tessellated plane is hit by exactly one of its
// triangles: no gaps along shared edges, no double hits; outside it, none.
TEST(ReferenceRaster, SharedEdgesOfATessellatedPlaneHitEachPixelOnce) {
  scene::MeshSpec spec;
  spec.kind = scene::MeshKind::Plane;
  spec.divisions = 24;
  const scene::Mesh mesh = scene::generateMesh(spec);
  const int width = 257, height = 203;
  const glm::mat4 clipFromObject = tiltedView(float(width) / float(height));
  for (bool yDown : {true, false}) {
    const HitCounts h = countHits(mesh, clipFromObject, width, height, yDown);
    std::vector<glm::dvec2> outline;
    for (const glm::vec3 corner :
         {glm::vec3(-1, -1, 0), glm::vec3(1, -1, 0), glm::vec3(1, 1, 0), glm::vec3(-1, 1, 0)})
      outline.push_back(windowOf(clipFromObject, corner, width, height, yDown));
    int inside = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const int hits = h.at(h.front, x, y) + h.at(h.back, x, y);
        ASSERT_LE(hits, 1) << "double hit at (" << x << ", " << y << ")";
        // Off the outline by more than the snapping (1/512 px) and float error: decided.
        const double d = insideDistance(outline, {x + 0.5, y + 0.5});
        if (d > 0.01) {
          ASSERT_EQ(hits, 1) << "gap at (" << x << ", " << y << ")";
          ++inside;
        } else if (d < -0.01) {
          ASSERT_EQ(hits, 0) << "outside hit at (" << x << ", " << y << ")";
        }
      }
    }
    EXPECT_GT(inside, 10000);  // the plane fills a good part of the image
  }
}

// A closed convex mesh: each line of sight enters once and leaves once, so the front-facing
// triangles and the back-facing ones each cover the silhouette exactly once, the same pixels
// (they share the silhouette edges, snapped identically).
TEST(ReferenceRaster, ClosedSphereIsCoveredOnceByFrontAndOnceByBackTriangles) {
  scene::MeshSpec spec;
  spec.kind = scene::MeshKind::Sphere;
  spec.slices = 40;
  spec.stacks = 23;
  const scene::Mesh mesh = scene::generateMesh(spec);
  const int width = 199, height = 211;
  const HitCounts h = countHits(mesh, tiltedView(float(width) / float(height)), width, height);
  int covered = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int f = h.at(h.front, x, y), b = h.at(h.back, x, y);
      ASSERT_LE(f, 1) << "(" << x << ", " << y << ")";
      ASSERT_EQ(f, b) << "(" << x << ", " << y << ")";
      covered += f;
    }
  }
  EXPECT_GT(covered, 5000);
}

// Random convex polygons split two ways (a fan from a corner, and a fan around an interior
// point): both partitions hit every pixel at most once and cover the same pixels (the
// boundary edges are the same snapped segments in both).
TEST(ReferenceRaster, PartitionsOfAPolygonCoverTheSamePixelsOnce) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> jitter(-0.2f, 0.2f), radius(3.0f, 30.0f);
  const int size = 80;
  const Viewport viewport = makeViewport(size, size, true);
  auto window = [&](glm::vec2 p) {
    return toWindow(glm::vec4((p.x - 40.0f) / 40.0f, (40.0f - p.y) / 40.0f, 0.0f, 1.0f), viewport);
  };
  for (int trial = 0; trial < 200; ++trial) {
    // Corners around the centre, each within ±0.2 of a sector of its place in the turn: every
    // gap is below 1.4 · 2π/3 < π, so the polygon is convex and holds the centre.
    std::vector<float> angles(3 + trial % 6);
    const float sector = 6.2831853f / float(angles.size());
    for (std::size_t k = 0; k < angles.size(); ++k) angles[k] = sector * (float(k) + jitter(rng));
    const float r = radius(rng);
    const glm::vec2 centre(40.0f + (trial % 7) * 0.37f, 40.0f - (trial % 5) * 0.29f);
    std::vector<WindowVertex> polygon;
    for (float a : angles)
      polygon.push_back(window(centre + r * glm::vec2(std::cos(a), std::sin(a))));
    const WindowVertex middle = window(centre);
    std::vector<int> corner(size * size, 0), star(size * size, 0);
    auto add = [&](std::vector<int>& hits, const WindowVertex& a, const WindowVertex& b,
                   const WindowVertex& c) {
      const auto s = setupTriangle(a, b, c, true, true, CullMode::None);
      if (s) forEachCoveredPixel(s->edges, size, size, [&](int x, int y) { ++hits[y * size + x]; });
    };
    for (std::size_t i = 2; i < polygon.size(); ++i)
      add(corner, polygon[0], polygon[i - 1], polygon[i]);
    for (std::size_t i = 0; i < polygon.size(); ++i)
      add(star, middle, polygon[i], polygon[(i + 1) % polygon.size()]);
    for (int i = 0; i < size * size; ++i) {
      ASSERT_LE(corner[i], 1) << "trial " << trial;
      ASSERT_LE(star[i], 1) << "trial " << trial;
      ASSERT_EQ(corner[i], star[i])
          << "trial " << trial << " pixel " << i % size << ", " << i / size;
    }
  }
}

TEST(ReferenceRaster, ZeroAreaAndCulledTrianglesDrawNothing) {
  const Viewport viewport = makeViewport(32, 32, true);
  const WindowVertex a = toWindow({0.0f, 0.0f, 0.0f, 1.0f}, viewport);
  const WindowVertex b = toWindow({0.5f, 0.5f, 0.0f, 1.0f}, viewport);
  const WindowVertex c = toWindow({-0.5f, 0.5f, 0.0f, 1.0f}, viewport);  // GL counter-clockwise
  EXPECT_FALSE(setupTriangle(a, b, b, true, true, CullMode::None));
  const WindowVertex onLine = toWindow({0.25f, 0.25f, 0.0f, 1.0f}, viewport);
  EXPECT_FALSE(setupTriangle(a, onLine, b, true, true, CullMode::None));
  ASSERT_TRUE(setupTriangle(a, b, c, true, true, CullMode::Front) == std::nullopt);
  const auto front = setupTriangle(a, b, c, true, true, CullMode::Back);
  ASSERT_TRUE(front);
  EXPECT_TRUE(front->frontFacing);
  const auto back = setupTriangle(a, c, b, true, true, CullMode::None);
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->frontFacing);
  // Turned: the first two vertices swapped, the provoking (last) vertex kept last.
  EXPECT_EQ(back->order, (std::array<int, 3>{1, 0, 2}));
}

// ---------------------------------------------------------------------------------------------
// Clipping.

TEST(ReferenceClip, TriangleCrossingTheNearPlaneIsCutOnIt) {
  const glm::mat4 projection = glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 10.0f);
  const Viewport viewport = makeViewport(64, 64, true);
  struct Eye {
    glm::vec3 p;
  };
  auto vertex = [&](glm::vec3 eye) {
    PolygonVertex<Eye> v;
    v.clip = clipPosition(projection, eye);
    v.window = toWindow(v.clip, viewport);
    v.attributes.p = eye;
    return v;
  };
  // One vertex behind the eye, two in front: a quadrilateral remains.
  const auto a = vertex({0.0f, 0.0f, 1.0f}), b = vertex({1.0f, -0.2f, -3.0f}),
             c = vertex({-1.0f, 0.3f, -3.0f});
  const unsigned mask = clipMask(a.clip) | clipMask(b.clip) | clipMask(c.clip);
  EXPECT_NE(mask & (1u << 4), 0u) << "the near plane is crossed";
  const auto lerp = [](const Eye& out, const Eye& in, float t) {
    return Eye{out.p + t * (in.p - out.p)};
  };
  const auto polygon = clipTriangle(a, b, c, mask, viewport, lerp);
  ASSERT_GE(polygon.size(), 4u);
  int created = 0;
  for (const auto& v : polygon) {
    // Every vertex is inside every plane, up to the rounding of the interpolation: one
    // rounding of t·(in − out) and of the sum, |w| ≤ 10 → a few ulps of 10 ≈ 4e-6.
    for (int plane = 0; plane < kFrustumPlanes; ++plane)
      EXPECT_GE(planeDistance(v.clip, plane), -4e-6f) << "plane " << plane;
    if (v.created) {
      ++created;
      const float d = std::min(planeDistance(v.clip, 4),
                               std::min(planeDistance(v.clip, 0), planeDistance(v.clip, 1)));
      EXPECT_LT(std::fabs(d), 4e-6f) << "a new vertex lies on a plane it was cut by";
    }
  }
  EXPECT_GE(created, 2);
  // The interpolated eye position of a vertex made on the near plane is at z = −near.
  for (const auto& v : polygon) {
    if (v.created && std::fabs(planeDistance(v.clip, 4)) < 4e-6f) {
      EXPECT_NEAR(v.attributes.p.z, -0.5f, 1e-5f);
    }
  }
}

TEST(ReferenceClip, FloorThroughTheNearPlaneCoversTheScreenOnce) {
  // A large floor under the camera, reaching behind it and past every side of the frustum.
  scene::MeshSpec spec;
  spec.kind = scene::MeshKind::Plane;
  spec.divisions = 6;
  const scene::Mesh mesh = scene::generateMesh(spec);
  const glm::mat4 projection = glm::perspective(glm::radians(70.0f), 1.3f, 0.2f, 50.0f);
  const glm::mat4 model =
      glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, -1.0f, -5.0f)),
                             glm::radians(-90.0f), glm::vec3(1, 0, 0)),
                 glm::vec3(20.0f));
  const int width = 130, height = 100;
  const HitCounts h = countHits(mesh, mesaMultiply(projection, model), width, height);
  int covered = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int hits = h.at(h.front, x, y) + h.at(h.back, x, y);
      ASSERT_LE(hits, 1) << "(" << x << ", " << y << ")";
      covered += hits;
      // Below the horizon (the lower half, camera level with the floor's tilt) all covered.
      if (y > height * 3 / 4) {
        ASSERT_EQ(hits, 1) << "(" << x << ", " << y << ")";
      }
    }
  }
  EXPECT_GT(covered, width * height / 3);
}

// ---------------------------------------------------------------------------------------------
// The renderer: flat and smooth, depth, determinism.

// One object (a plane or a sphere) seen by a perspective camera.
struct Fixture {
  scene::Scene scene;
  scene::PreparedScene prepared;
};

Fixture makeFixture(scene::MeshKind kind, scene::Shade shade, int width = 96, int height = 80) {
  Fixture f;
  f.scene.image.width = width;
  f.scene.image.height = height;
  f.scene.image.background = {0.0f, 0.0f, 0.0f, 0.0f};
  f.scene.camera.eye = {0.6f, 0.9f, 3.2f};
  f.scene.camera.fovY = 50.0f;
  f.scene.render.shade = shade;
  scene::Object object;
  object.mesh.kind = kind;
  object.mesh.divisions = 3;
  object.mesh.slices = 24;
  object.mesh.stacks = 12;
  object.rotate = scene::Rotation{-50.0f, {1.0f, 0.3f, 0.0f}};
  f.scene.objects = {object};
  f.prepared = scene::prepare(f.scene);
  return f;
}

// A "lighting" whose colour is the eye-space position (an affine function of the surface
// point): perspective-correct interpolation reproduces the surface point under each pixel.
template <class T>
ShaderFactory<T> positionAsColour() {
  return [](std::size_t) {
    return [](const glm::vec<4, T>& p, const glm::vec<3, T>&, bool) {
      ShadedColor<T> c;
      c.primary = glm::vec<4, T>(p.x, p.y, p.z, T(1));
      return c;
    };
  };
}

TEST(ReferenceRenderer, SmoothShadingIsPerspectiveCorrect) {
  const Fixture f = makeFixture(scene::MeshKind::Plane, scene::Shade::Smooth, 160, 120);
  const RenderOutput<long double> out =
      renderWith<long double>(f.scene, f.prepared, {}, positionAsColour<long double>());
  ASSERT_TRUE(out.error.empty()) << out.error;
  // The plane in eye space through three transformed corners (double).
  const glm::dmat4 eyeFromObject(f.prepared.objects[0].eyeFromObject);
  const glm::dvec3 p0(eyeFromObject * glm::dvec4(-1, -1, 0, 1));
  const glm::dvec3 p1(eyeFromObject * glm::dvec4(1, -1, 0, 1));
  const glm::dvec3 p2(eyeFromObject * glm::dvec4(-1, 1, 0, 1));
  const glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
  const glm::dmat4 eyeFromClip = glm::inverse(glm::dmat4(f.prepared.clipFromEye));
  int checked = 0;
  double worst = 0.0;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      if (!out.covered(x, y)) continue;
      // The ray through the pixel centre (row 0 at the top), met with the plane.
      const double ndcX = (x + 0.5) / out.width * 2.0 - 1.0;
      const double ndcY = 1.0 - (y + 0.5) / out.height * 2.0;
      const glm::dvec4 far = eyeFromClip * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
      const glm::dvec3 dir = glm::dvec3(far) / far.w;
      const glm::dvec3 hit = dir * (glm::dot(n, p0) / glm::dot(n, dir));
      const auto& c = out.colorT[out.index(x, y)];
      const double err = glm::length(glm::dvec3(double(c.x), double(c.y), double(c.z)) - hit);
      worst = std::max(worst, err);
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
  // The float window positions carry ≤ 1 ulp (≈ 1e-5 px at 160 px) of rounding, the float
  // matrices ~1e-7 relative; at ~3 units from the eye, 1e-5 px ≈ 3e-7 units. 1e-5 covers both
  // with margin; affine (not perspective-correct) interpolation errs by ~1e-2 here.
  EXPECT_LT(worst, 1e-5) << "worst distance from the surface point under the pixel";
}

TEST(ReferenceRenderer, FlatShadingTakesTheLastVertexOfEachTriangle) {
  const Fixture f = makeFixture(scene::MeshKind::Plane, scene::Shade::Flat);
  const RenderOutput<double> out =
      renderWith<double>(f.scene, f.prepared, {}, positionAsColour<double>());
  const scene::Mesh& mesh = *f.prepared.objects[0].mesh;
  int checked = 0;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t i = out.index(x, y);
      if (out.object[i] == kNoObject) continue;
      const std::uint32_t last = mesh.indices[std::size_t(out.triangle[i]) * 3 + 2];
      const glm::dvec4 p =
          eyePosition<double>(f.prepared.objects[0].eyeFromObject, mesh.positions[last]);
      ASSERT_EQ(out.colorT[i], glm::dvec4(p.x, p.y, p.z, 1.0)) << "(" << x << ", " << y << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(ReferenceRenderer, TwoSidedLightingPicksTheColourByFacing) {
  // A sphere (its front faces win the depth test) beside a plane turned away (its back shows).
  Fixture f = makeFixture(scene::MeshKind::Sphere, scene::Shade::Flat);  // exact colours
  f.scene.model.twoSide = true;
  f.scene.objects[0].translate = {-0.9f, 0.0f, 0.0f};
  f.scene.objects[0].scale = glm::vec3(0.7f);
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.translate = {0.9f, 0.0f, 0.0f};
  plane.scale = glm::vec3(0.7f);
  plane.rotate = scene::Rotation{180.0f, {0.0f, 1.0f, 0.0f}};
  f.scene.objects.push_back(plane);
  f.prepared = scene::prepare(f.scene);
  const ShaderFactory<float> shaders = [](std::size_t) {
    return [](const glm::vec4&, const glm::vec3&, bool back) {
      ShadedColor<float> c;
      c.primary = back ? glm::vec4(0, 1, 0, 1) : glm::vec4(1, 0, 0, 1);
      return c;
    };
  };
  const RenderOutput<float> out = renderWith<float>(f.scene, f.prepared, {}, shaders);
  int front = 0, back = 0;
  for (std::size_t i = 0; i < out.object.size(); ++i) {
    if (out.object[i] == kNoObject) continue;
    const bool isFront = out.frontFacing[i] != 0;
    EXPECT_EQ(isFront, out.object[i] == 0) << "the sphere shows its front, the plane its back";
    ASSERT_EQ(out.colorT[i], isFront ? glm::vec4(1, 0, 0, 1) : glm::vec4(0, 1, 0, 1));
    (isFront ? front : back)++;
  }
  EXPECT_GT(front, 100);
  EXPECT_GT(back, 100);
}

TEST(ReferenceRenderer, PhongKeepsTheInterpolatedUnitNormal) {
  const Fixture f = makeFixture(scene::MeshKind::Sphere, scene::Shade::Phong);
  const RenderOutput<long double> out =
      renderWith<long double>(f.scene, f.prepared, {}, positionAsColour<long double>());
  ASSERT_EQ(out.eyeNormal.size(), out.object.size());
  const glm::dmat4 eyeFromObject(f.prepared.objects[0].eyeFromObject);
  const glm::dvec3 centre(eyeFromObject * glm::dvec4(0, 0, 0, 1));
  int checked = 0;
  for (std::size_t i = 0; i < out.object.size(); ++i) {
    if (out.object[i] == kNoObject) continue;
    const auto& n = out.eyeNormal[i];
    // Renormalized in long double: |n| = 1 within a few 2^-64.
    EXPECT_NEAR(double(dot3(n, n)), 1.0, 1e-15);
    // The surface point is on the tessellated sphere: within the chord sag of the unit
    // sphere, 1 − cos(π/12) ≈ 0.034 for 12 stacks.
    const auto& p = out.eyePosition[i];
    const double r = glm::length(glm::dvec3(double(p.x), double(p.y), double(p.z)) - centre);
    EXPECT_GT(r, 1.0 - 0.035);
    EXPECT_LE(r, 1.0 + 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(ReferenceRenderer, NearerObjectWinsTheDepthTest) {
  Fixture f = makeFixture(scene::MeshKind::Sphere, scene::Shade::Smooth);
  scene::Object second = f.scene.objects[0];
  second.translate = {0.8f, 0.1f, 1.0f};  // in front of the first, overlapping it
  second.scale = glm::vec3(0.6f);
  f.scene.objects.push_back(second);
  f.prepared = scene::prepare(f.scene);
  const RenderOutput<float> out =
      renderWith<float>(f.scene, f.prepared, {}, positionAsColour<float>());
  int second_ = 0;
  for (std::size_t i = 0; i < out.object.size(); ++i) {
    if (out.object[i] == 1) ++second_;
    if (out.object[i] != kNoObject) {
      // The colour is the eye position: the winner is the nearest surface (largest eye z).
      EXPECT_LT(out.depth[i], kDepthClear);
    }
  }
  EXPECT_GT(second_, 200);
  // Drawn the other way round, the same pixels go to the same (nearer) object.
  std::swap(f.scene.objects[0], f.scene.objects[1]);
  f.prepared = scene::prepare(f.scene);
  const RenderOutput<float> swapped =
      renderWith<float>(f.scene, f.prepared, {}, positionAsColour<float>());
  int differ = 0;
  for (std::size_t i = 0; i < out.object.size(); ++i) {
    const int a = out.object[i],
              b = swapped.object[i] == kNoObject ? kNoObject : 1 - swapped.object[i];
    differ += a != b;
  }
  EXPECT_EQ(differ, 0);
}

TEST(ReferenceRenderer, CoverageIsTheSameForEveryPrecisionAndDeterministic) {
  Fixture f = makeFixture(scene::MeshKind::Sphere, scene::Shade::Smooth, 120, 90);
  f.scene.camera.eye = {0.2f, 0.1f,
                        1.3f};  // close: the sphere crosses the near plane and the edges
  f.scene.camera.zNear = 0.5f;
  f.prepared = scene::prepare(f.scene);
  const auto a = renderWith<float>(f.scene, f.prepared, {}, positionAsColour<float>());
  const auto b = renderWith<double>(f.scene, f.prepared, {}, positionAsColour<double>());
  const auto c = renderWith<long double>(f.scene, f.prepared, {}, positionAsColour<long double>());
  RenderOptions oneThread, threeThreads;
  oneThread.threads = 1;
  threeThreads.threads = 3;
  const auto again = renderWith<float>(f.scene, f.prepared, oneThread, positionAsColour<float>());
  const auto banded =
      renderWith<long double>(f.scene, f.prepared, threeThreads, positionAsColour<long double>());
  EXPECT_EQ(a.object, b.object);
  EXPECT_EQ(a.object, c.object);
  EXPECT_EQ(a.depth, c.depth);
  EXPECT_EQ(a.triangle, c.triangle);
  EXPECT_EQ(a.colorT, again.colorT);
  EXPECT_EQ(a.color.pixels, again.color.pixels);
  EXPECT_EQ(a.depth, again.depth);
  EXPECT_EQ(a.fragments, again.fragments);
  EXPECT_EQ(c.colorT, banded.colorT);  // any number of threads: the same bits
  EXPECT_EQ(c.object, banded.object);
}

TEST(ReferenceRenderer, Rgba8RoundsHalfToEvenAndSaturates) {
  EXPECT_EQ(toUnorm8(0.0f), 0);
  EXPECT_EQ(toUnorm8(1.0f), 255);
  EXPECT_EQ(toUnorm8(2.0f), 255);
  EXPECT_EQ(toUnorm8(-0.5f), 0);
  EXPECT_EQ(toUnorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(toUnorm8(0.5), 128);        // 127.5: the even neighbour
  EXPECT_EQ(toUnorm8(2.5 / 255.0), 2);  // 2.5 (in double): even
  EXPECT_EQ(toUnorm8(3.5 / 255.0), 4);
  EXPECT_EQ(toUnorm8(0.1f), 26);  // 25.5000004: not a tie
  Fixture f = makeFixture(scene::MeshKind::Plane, scene::Shade::Flat);
  RenderOptions options;
  options.rgba8 = true;
  const auto out = renderWith<float>(f.scene, f.prepared, options, positionAsColour<float>());
  for (std::size_t i = 0; i < out.colorT.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      ASSERT_EQ(out.color8.pixels[i * 4 + std::size_t(k)], toUnorm8(out.colorT[i][k]));
      ASSERT_EQ(out.color.pixels[i * 4 + std::size_t(k)], toUnorm8(out.colorT[i][k]) / 255.0f);
    }
}

TEST(ReferenceRaster, DepthIsRoundedToTwentyFourBits) {
  EXPECT_EQ(depthToUnorm24(0.0f), 0u);
  EXPECT_EQ(depthToUnorm24(1.0f), 0xFFFFFFu);
  EXPECT_EQ(depthToUnorm24(1.5f), 0xFFFFFFu);  // clamped
  EXPECT_EQ(depthToUnorm24(-0.1f), 0u);
  EXPECT_EQ(depthToUnorm24(0.5f), 8388608u);   // 8388607.5 in float: the even neighbour
  EXPECT_EQ(depthToUnorm24(0.25f), 4194304u);  // 4194303.75
}

// ---------------------------------------------------------------------------------------------
// Transform.

TEST(ReferenceTransform, ClipPositionIsTheColumnChainOfMesasProduct) {
  const glm::mat4 p = glm::perspective(glm::radians(45.0f), 1.25f, 0.1f, 100.0f);
  const glm::mat4 mv =
      glm::lookAt(glm::vec3(1.1f, 2.3f, 4.7f), glm::vec3(0.1f), glm::vec3(0, 1, 0));
  const glm::mat4 mvp = mesaMultiply(p, mv);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      float s = p[0][r] * mv[c][0];
      s = s + p[1][r] * mv[c][1];
      s = s + p[2][r] * mv[c][2];
      s = s + p[3][r] * mv[c][3];
      EXPECT_EQ(mvp[c][r], s);
    }
  const glm::vec3 v(0.3f, -0.7f, 0.25f);
  const glm::vec4 clip = clipPosition(mvp, v);
  for (int i = 0; i < 4; ++i) {
    float s = v.x * mvp[0][i];
    s = s + v.y * mvp[1][i];
    s = s + v.z * mvp[2][i];
    s = s + mvp[3][i];
    EXPECT_EQ(clip[i], s);
  }
}

TEST(ReferenceTransform, NormalsUseTheInverseTranspose) {
  // A sheared, non-uniformly scaled modelview: normals must stay perpendicular to surfaces.
  glm::mat4 mv = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, -1.0f, -4.0f));
  mv = glm::rotate(mv, glm::radians(30.0f), glm::normalize(glm::vec3(1, 1, 0)));
  mv = glm::scale(mv, glm::vec3(2.0f, 0.5f, 1.5f));
  const glm::vec3 tangent(1.0f, -1.0f, 0.0f), normal = glm::normalize(glm::vec3(1.0f, 1.0f, 0.3f));
  const glm::dvec3 eyeTangent = glm::dmat3(glm::mat3(mv)) * glm::dvec3(tangent);
  for (auto mode :
       {scene::NormalMode::None, scene::NormalMode::Normalize, scene::NormalMode::Rescale}) {
    const auto nl = eyeNormal(makeNormalTransform<long double>(mv, mode), normal);
    const auto nf = eyeNormal(makeNormalTransform<float>(mv, mode), normal);
    const glm::dvec3 l(double(nl.x), double(nl.y), double(nl.z));
    // Perpendicular: long double exact to ~1e-18 of the float inputs; float within a few
    // ulps of |n|·|t| ≈ 2 → 1e-6.
    EXPECT_NEAR(glm::dot(l, eyeTangent), 0.0, 1e-15);
    EXPECT_NEAR(glm::dot(glm::dvec3(nf), eyeTangent), 0.0, 1e-6);
    if (mode == scene::NormalMode::Normalize) {
      EXPECT_NEAR(glm::length(l), 1.0, 1e-15);
      EXPECT_NEAR(glm::length(glm::dvec3(nf)), 1.0, 1e-6);
    }
    EXPECT_NEAR(glm::length(glm::dvec3(nf) - l), 0.0, 1e-5 * glm::length(l));
  }
  // A rotation (Mesa classifies it so) is inverted by transposition in the float path.
  const glm::mat4 rotation = glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  const auto t = makeNormalTransform<float>(rotation, scene::NormalMode::None);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(t.inverse[c][r], rotation[r][c]);
  EXPECT_EQ(t.rescale, 1.0f);  // length-preserving: Mesa's factor is 1
}

}  // namespace
}  // namespace lightlab::reference
