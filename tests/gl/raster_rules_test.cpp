// llvmpipe's rasterization rules, established against OSMesa: the reference's coverage (and
// depth, facing, float colour) must equal llvmpipe's pixel for pixel on crafted triangles —
// exact pixel corners and edges, snapping ties, sub-pixel slivers, triangles crossing the near
// plane and the screen edges — and on whole scenes drawn by gl::Driver. Each rule is listed in
// docs/rasterization.md with the test here that establishes it. Where a test also measures a
// rejected alternative (round half away, a guard band, …) it asserts that the alternative
// disagrees, so the test can tell them apart.
#include "gl/api.h"
#include "gl/backend.h"
#include "gl/driver.h"
#include "reference/clip.h"
#include "reference/raster.h"
#include "reference/renderer.h"
#include "reference/transform.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace lightlab {
namespace {

using reference::CullMode;
using reference::PolygonVertex;
using reference::Viewport;
using reference::WindowVertex;

std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

// A raw OSMesa context for crafted draws (not the Driver: these tests set state directly,
// through the entry-point table). Background (0,0,0,0), primitives drawn opaque white unless
// a test says otherwise, so alpha > 0 is coverage.
class RawGl {
 public:
  RawGl(int width, int height) : width_(width), height_(height) {
    gl::BackendOptions options;
    options.driver = processDriver();
    options.width = width;
    options.height = height;
    gl::BackendResult made = gl::createBackend(options);
    error_ = made.error;
    backend_ = std::move(made.backend);
    if (backend_) {
      const gl::Api& a = api();
      a.glViewport(0, 0, width, height);
      a.glDisable(GL_DITHER);
      a.glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      loadMatrices(glm::mat4(1.0f), glm::mat4(1.0f));
      pixels_.resize(std::size_t(width) * std::size_t(height) * 4);
    }
  }
  bool ok() const { return backend_ != nullptr; }
  const std::string& error() const { return error_; }
  const gl::Api& api() const { return backend_->api(); }
  bool isLlvmpipe() const { return backend_->info().renderer.rfind("llvmpipe", 0) == 0; }
  int width() const { return width_; }
  int height() const { return height_; }

  void loadMatrices(const glm::mat4& projection, const glm::mat4& modelview) const {
    api().glMatrixMode(GL_PROJECTION);
    api().glLoadMatrixf(glm::value_ptr(projection));
    api().glMatrixMode(GL_MODELVIEW);
    api().glLoadMatrixf(glm::value_ptr(modelview));
  }
  void clear() const { api().glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT); }
  // Vertices with optional per-vertex colours (opaque white otherwise).
  void triangles(const std::vector<glm::vec3>& v,
                 const std::vector<glm::vec4>& colours = {}) const {
    api().glBegin(GL_TRIANGLES);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const glm::vec4 c = colours.empty() ? glm::vec4(1.0f) : colours[i];
      api().glColor4f(c.r, c.g, c.b, c.a);
      api().glNormal3f(0.0f, 0.0f, 1.0f);
      api().glVertex3f(v[i].x, v[i].y, v[i].z);
    }
    api().glEnd();
  }
  // The OSMesa buffer, row 0 at the top (= llvmpipe's y-down rows).
  const std::vector<float>& read() {
    backend_->readPixels(pixels_.data());
    return pixels_;
  }
  const float* pixel(int x, int y) const {
    return &pixels_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 4];
  }

 private:
  int width_, height_;
  std::unique_ptr<gl::Backend> backend_;
  std::string error_;
  std::vector<float> pixels_;
};

#define REQUIRE_GL(gl)                                             \
  do {                                                             \
    if (!(gl).ok()) GTEST_SKIP() << "no OSMesa: " << (gl).error(); \
  } while (0)

// How the reference rasterizes object-space triangles (alternatives for the measurements).
struct Model {
  bool clipXY = true;  // llvmpipe: no guard band
  bool yDown = true;   // the OSMesa buffer
  CullMode cull = CullMode::None;
};

// The pixels (llvmpipe's rows) the reference covers with `v` (3 per triangle) under
// clipFromObject, counting hits per pixel.
std::vector<int> referenceCoverage(const std::vector<glm::vec3>& v, const glm::mat4& clipFromObject,
                                   int width, int height, const Model& model = {}) {
  struct None {};
  std::vector<int> hits(std::size_t(width) * std::size_t(height), 0);
  const Viewport viewport = reference::makeViewport(width, height, model.yDown);
  auto raster = [&](const PolygonVertex<None>& a, const PolygonVertex<None>& b,
                    const PolygonVertex<None>& c) {
    const auto s = reference::setupTriangle(a.window, b.window, c.window, model.yDown, model.yDown,
                                            model.cull);
    if (!s) return;
    reference::forEachCoveredPixel(s->edges, width, height,
                                   [&](int x, int y) { ++hits[std::size_t(y * width + x)]; });
  };
  for (std::size_t t = 0; t + 2 < v.size(); t += 3) {
    PolygonVertex<None> p[3];
    unsigned m[3];
    for (int i = 0; i < 3; ++i) {
      p[i].clip = reference::clipPosition(clipFromObject, v[t + std::size_t(i)]);
      p[i].window = reference::toWindow(p[i].clip, viewport);
      m[i] = reference::clipMask(p[i].clip);
      if (!model.clipXY) m[i] &= 0x30u;  // near and far only
    }
    const unsigned any = m[0] | m[1] | m[2];
    if (any == 0) {
      raster(p[0], p[1], p[2]);
    } else if ((m[0] & m[1] & m[2]) == 0) {
      const auto polygon = reference::clipTriangle(
          p[0], p[1], p[2], any, viewport, [](const None& a, const None&, float) { return a; });
      for (std::size_t k = 2; k < polygon.size(); ++k)
        raster(polygon[k - 1], polygon[k], polygon[0]);
    }
  }
  return hits;
}

// Pixels where GL's coverage (alpha > 0) and the reference's (≥ 1 hit) differ.
int mismatches(const std::vector<float>& glPixels, const std::vector<int>& hits) {
  int bad = 0;
  for (std::size_t i = 0; i < hits.size(); ++i)
    bad += (glPixels[i * 4 + 3] > 0.0f) != (hits[i] > 0);
  return bad;
}

// Identity matrices: a GL window position (y up) as the object position that lands on it
// exactly (ndc = (w − size/2)/(size/2), exact for w on a 1/512 grid inside 64 px).
glm::vec3 atWindow(float x, float yUp, int width, int height) {
  const float hx = float(width) / 2.0f, hy = float(height) / 2.0f;
  return {(x - hx) / hx, (yUp - hy) / hy, 0.0f};
}

// ---------------------------------------------------------------------------------------------

TEST(RasterRules, SquareOnPixelCentresIsBottomLeftFilled) {
  RawGl gl(64, 64);
  REQUIRE_GL(gl);
  gl.clear();
  const std::vector<glm::vec3> square{
      atWindow(20.5f, 20.5f, 64, 64), atWindow(30.5f, 20.5f, 64, 64),
      atWindow(30.5f, 30.5f, 64, 64), atWindow(20.5f, 20.5f, 64, 64),
      atWindow(30.5f, 30.5f, 64, 64), atWindow(20.5f, 30.5f, 64, 64)};
  gl.triangles(square);
  const std::vector<float>& pixels = gl.read();
  // GL window coordinates: the left column (x centre 20.5) and bottom row (y centre 20.5) are
  // in; the right column (30.5) and top row (30.5) are out.
  for (int row = 0; row < 64; ++row) {
    for (int x = 0; x < 64; ++x) {
      const int y = 63 - row;
      const bool want = x >= 20 && x <= 29 && y >= 20 && y <= 29;
      ASSERT_EQ(pixels[std::size_t(row * 64 + x) * 4 + 3] > 0.0f, want)
          << "GL pixel " << x << ", " << y;
    }
  }
  EXPECT_EQ(mismatches(pixels, referenceCoverage(square, glm::mat4(1.0f), 64, 64)), 0);
}

// Exact pixel centres (edges through centres), half-pixel corners, the 1/256 grid and the
// 1/512 grid (every coordinate a snapping tie or a grid point): one triangle at a time.
TEST(RasterRules, FillRuleAndSnappingOnExactEdgesCornersAndTies) {
  RawGl gl(64, 64);
  REQUIRE_GL(gl);
  std::mt19937 rng(1);
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n)(rng); };
  int bad = 0, badAway = 0, badTopRule = 0, pixels = 0;
  const int count = 8000;
  for (int k = 0; k < count; ++k) {
    std::vector<glm::vec3> tri;
    for (int i = 0; i < 3; ++i) {
      float x, y;
      switch (k % 4) {
        case 0:
          x = float(pick(16)) + 20.5f, y = float(pick(16)) + 20.5f;
          break;  // centres
        case 1:
          x = float(pick(40)) * 0.5f + 12.0f, y = float(pick(40)) * 0.5f + 12.0f;
          break;
        case 2:
          x = float(pick(40 * 256)) / 256.0f + 12.0f, y = float(pick(40 * 256)) / 256.0f + 12.0f;
          break;
        default:
          x = float(pick(40 * 512)) / 512.0f + 12.0f, y = float(pick(40 * 512)) / 512.0f + 12.0f;
      }
      tri.push_back(atWindow(x, y, 64, 64));
    }
    gl.clear();
    gl.triangles(tri);
    const std::vector<float>& p = gl.read();
    const std::vector<int> hits = referenceCoverage(tri, glm::mat4(1.0f), 64, 64);
    bad += mismatches(p, hits);
    for (int h : hits) pixels += h > 0;
    // Alternatives: snapping with ties away from zero; llvmpipe's other ("top") edge rule.
    {
      const Viewport viewport = reference::makeViewport(64, 64, true);
      WindowVertex w[3];
      reference::FixedTriangle f;
      for (int i = 0; i < 3; ++i) {
        w[i] = reference::toWindow(glm::vec4(tri[i], 1.0f), viewport);
        f.x[i] = std::int32_t(std::lround((w[i].x - 0.5f) * 256.0f));
        f.y[i] = std::int32_t(std::lround((w[i].y - 0.5f) * 256.0f));
      }
      f.area = std::int64_t(f.x[0] - f.x[1]) * (f.y[2] - f.y[0]) -
               std::int64_t(f.x[2] - f.x[0]) * (f.y[0] - f.y[1]);
      if (f.area < 0) {
        std::swap(f.x[0], f.x[1]);
        std::swap(f.y[0], f.y[1]);
        f.area = -f.area;
      }
      std::vector<int> away(64 * 64, 0), top(64 * 64, 0);
      if (f.area > 0) {
        const auto e = reference::setupEdges(f, true);
        reference::forEachCoveredPixel(e, 64, 64, [&](int x, int y) { ++away[y * 64 + x]; });
      }
      const auto s = reference::setupTriangle(w[0], w[1], w[2], false, true, CullMode::None);
      if (s)
        reference::forEachCoveredPixel(s->edges, 64, 64, [&](int x, int y) { ++top[y * 64 + x]; });
      badAway += mismatches(p, away);
      badTopRule += mismatches(p, top);
    }
  }
  RecordProperty("pixels", pixels);
  EXPECT_GT(pixels, 100000);
  EXPECT_EQ(bad, 0) << "of " << pixels << " covered pixels in " << count << " triangles";
  EXPECT_GT(badAway, 0) << "round half away from zero is not llvmpipe's snapping";
  EXPECT_GT(badTopRule, 0) << "the top-left rule (in the y-down buffer) is not llvmpipe's here";
}

// Slivers thinner than a pixel, and slivers whose snapped orientation is the opposite of the
// unsnapped one: coverage follows the snapped triangle, facing the fixed-point area's sign.
TEST(RasterRules, SubpixelSliversAndTheirFacing) {
  RawGl gl(64, 64);
  REQUIRE_GL(gl);
  // Two-sided lighting with emission only: front faces red, back faces green.
  const gl::Api& a = gl.api();
  const float zero[4] = {0, 0, 0, 1}, red[4] = {1, 0, 0, 1}, green[4] = {0, 1, 0, 1};
  a.glEnable(GL_LIGHTING);
  a.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
  a.glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  a.glMaterialfv(GL_FRONT, GL_EMISSION, red);
  a.glMaterialfv(GL_BACK, GL_EMISSION, green);
  a.glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, zero);
  a.glDisable(GL_LIGHT0);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Viewport viewport = reference::makeViewport(64, 64, true);
  int slivers = 0, flipped = 0, bad = 0, badFacing = 0, unsnappedAgrees = 0, pixels = 0;
  for (int k = 0; k < 400000 && (slivers < 2000 || flipped < 100); ++k) {
    // Nearly collinear: the middle vertex within ±0.005 px of the line through the others.
    const double ax = 8 + 48 * u(rng), ay = 8 + 48 * u(rng), bx = 8 + 48 * u(rng),
                 by = 8 + 48 * u(rng), t = u(rng), off = (u(rng) - 0.5) * 0.01;
    const double dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
    const std::vector<glm::vec3> tri{
        atWindow(float(ax), float(ay), 64, 64),
        atWindow(float(ax + t * dx - dy / len * off), float(ay + t * dy + dx / len * off), 64, 64),
        atWindow(float(bx), float(by), 64, 64)};
    WindowVertex w[3];
    for (int i = 0; i < 3; ++i) w[i] = reference::toWindow(glm::vec4(tri[i], 1.0f), viewport);
    const auto s = reference::setupTriangle(w[0], w[1], w[2], true, true, CullMode::None);
    // Unsnapped orientation (exact, from the float window positions), llvmpipe's sign sense.
    const double det = (double(w[0].x) - w[1].x) * (double(w[2].y) - w[0].y) -
                       (double(w[2].x) - w[0].x) * (double(w[0].y) - w[1].y);
    const bool isFlipped =
        s && det != 0.0 && (det > 0.0) != (reference::snapTriangle(w[0], w[1], w[2]).area > 0);
    if (!isFlipped && slivers >= 2000) continue;
    std::vector<int> face(64 * 64, -1);
    if (s)
      reference::forEachCoveredPixel(s->edges, 64, 64,
                                     [&](int x, int y) { face[y * 64 + x] = s->frontFacing; });
    bool any = false;
    for (int f : face) any = any || f >= 0;
    if (isFlipped && !any) continue;
    gl.clear();
    gl.triangles(tri);
    const std::vector<float>& p = gl.read();
    for (int i = 0; i < 64 * 64; ++i) {
      const int glFace = p[i * 4 + 3] <= 0.0f ? -1 : p[i * 4] > 0.5f ? 1 : 0;
      bad += (glFace >= 0) != (face[i] >= 0);
      if (glFace >= 0 && face[i] >= 0) {
        badFacing += glFace != face[i];
        if (isFlipped) unsnappedAgrees += glFace == ((det > 0.0) ? 1 : 0);
      }
      pixels += glFace >= 0;
    }
    isFlipped ? ++flipped : ++slivers;
  }
  EXPECT_GE(flipped, 100) << "slivers whose snapping flips the orientation and cover a pixel";
  EXPECT_EQ(bad, 0) << "coverage, " << pixels << " pixels";
  EXPECT_EQ(badFacing, 0) << "facing must follow the fixed-point area";
  EXPECT_EQ(unsnappedAgrees, 0) << "the unsnapped orientation never decides";
}

// Random perspective scenes: the clip position is Mesa's float MVP (P·MV on the CPU) applied by
// a MUL/MAD chain over its columns (no FMA), the viewport fused; rejected alternatives are
// measured too.
TEST(RasterRules, ClipPositionIsMesasFloatMvpAndTheViewportIsFused) {
  const int width = 250, height = 230, cell = 10;
  RawGl gl(width, height);
  REQUIRE_GL(gl);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Viewport viewport = reference::makeViewport(width, height, true);
  int bad = 0, badTwoStage = 0, badUnfusedViewport = 0, triangles = 0;
  for (int frame = 0; frame < 300; ++frame) {
    const glm::mat4 p =
        glm::perspective(glm::radians(20.0f + 60.0f * u(rng)), float(width) / height,
                         0.05f + u(rng), 50.0f + 100.0f * u(rng));
    const glm::vec3 eye(10 * u(rng) - 5, 10 * u(rng) - 5, 8 + 5 * u(rng));
    glm::mat4 mv = glm::lookAt(eye, glm::vec3(u(rng), u(rng), u(rng)),
                               glm::normalize(glm::vec3(u(rng) - 0.5f, 1.0f, u(rng) - 0.5f)));
    mv = glm::rotate(glm::translate(mv, glm::vec3(u(rng), u(rng), u(rng))), 6.28f * u(rng),
                     glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + 0.1f));
    mv = glm::scale(mv, glm::vec3(0.5f + u(rng), 0.5f + u(rng), 0.5f + u(rng)));
    gl.loadMatrices(p, mv);
    // One triangle per 10-pixel cell, placed through the exact inverse (double), so that
    // coverage differences come from the rounding of the transform alone.
    const glm::dmat4 inverse = glm::inverse(glm::dmat4(p) * glm::dmat4(mv));
    std::vector<glm::vec3> v;
    for (int cy = 0; cy < height / cell; ++cy)
      for (int cx = 0; cx < width / cell; ++cx)
        for (int i = 0; i < 3; ++i) {
          const double wx = cx * cell + 1.5 + (cell - 3) * u(rng),
                       wy = cy * cell + 1.5 + (cell - 3) * u(rng);
          const glm::dvec4 o = inverse * glm::dvec4((wx - width / 2.0) / (width / 2.0),
                                                    (height / 2.0 - wy) / (height / 2.0),
                                                    (2 * u(rng) - 1) * 0.98, 1.0);
          v.push_back(glm::vec3(o / o.w));
        }
    triangles += int(v.size() / 3);
    gl.clear();
    gl.triangles(v);
    const std::vector<float>& pixels = gl.read();
    const glm::mat4 mvp = reference::mesaMultiply(p, mv);
    bad += mismatches(pixels, referenceCoverage(v, mvp, width, height));
    // Alternatives: P·(MV·v) in two stages; a viewport without the fused multiply-add.
    std::vector<int> twoStage(std::size_t(width * height), 0),
        unfused(std::size_t(width * height), 0);
    for (std::size_t t = 0; t < v.size(); t += 3) {
      WindowVertex a[3], b[3];
      for (int i = 0; i < 3; ++i) {
        const glm::vec4 eyePos = reference::eyePosition<float>(mv, v[t + std::size_t(i)]);
        glm::vec4 clip2;
        for (int r = 0; r < 4; ++r) {
          float s = eyePos.x * p[0][r];
          s = s + eyePos.y * p[1][r];
          s = s + eyePos.z * p[2][r];
          s = s + eyePos.w * p[3][r];
          clip2[r] = s;
        }
        a[i] = reference::toWindow(clip2, viewport);
        b[i] = reference::toWindowClipped(reference::clipPosition(mvp, v[t + std::size_t(i)]),
                                          viewport);
      }
      for (auto pass : {std::pair{a, &twoStage}, std::pair{b, &unfused}}) {
        const auto& w = pass.first;
        auto* hits = pass.second;  // not a structured binding: clang 14 cannot capture one
        const auto s = reference::setupTriangle(w[0], w[1], w[2], true, true, CullMode::None);
        if (s)
          reference::forEachCoveredPixel(s->edges, width, height, [&](int x, int y) {
            ++(*hits)[std::size_t(y * width + x)];
          });
      }
    }
    badTwoStage += mismatches(pixels, twoStage);
    badUnfusedViewport += mismatches(pixels, unfused);
  }
  EXPECT_EQ(bad, 0) << "in " << triangles << " triangles";
  EXPECT_GT(badTwoStage, 0) << "P·(MV·v) is not what llvmpipe computes";
  EXPECT_GT(badUnfusedViewport, 0) << "the viewport transform is fused";
}

// Triangles crossing the near plane and every screen edge: llvmpipe clips against the x/y
// planes too (no guard band), Sutherland–Hodgman in plane order, interpolating from the vertex
// nearer each plane.
TEST(RasterRules, TrianglesCrossingTheNearPlaneAndTheScreenEdgesAreClipped) {
  const int width = 150, height = 130;
  RawGl gl(width, height);
  REQUIRE_GL(gl);
  const glm::mat4 p = glm::perspective(glm::radians(50.0f), float(width) / height, 0.5f, 20.0f);
  const glm::mat4 mv =
      glm::lookAt(glm::vec3(0.3f, 0.2f, 3.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
  gl.loadMatrices(p, mv);
  const glm::mat4 mvp = reference::mesaMultiply(p, mv);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int bad = 0, badGuardBand = 0, clipped = 0, nearCrossing = 0;
  const int count = 4000;
  for (int k = 0; k < count; ++k) {
    std::vector<glm::vec3> tri;
    for (int i = 0; i < 3; ++i) tri.push_back({u(rng) * 4.0f, u(rng) * 3.0f, u(rng) * 3.5f});
    unsigned any = 0;
    for (const auto& v : tri) any |= reference::clipMask(reference::clipPosition(mvp, v));
    clipped += any != 0;
    nearCrossing += (any & (1u << 4)) != 0;
    gl.clear();
    gl.triangles(tri);
    const std::vector<float>& pixels = gl.read();
    const std::vector<int> hits = referenceCoverage(tri, mvp, width, height);
    for (int h : hits) ASSERT_LE(h, 1) << "a clipped polygon's fan hits a pixel twice";
    bad += mismatches(pixels, hits);
    Model guardBand;
    guardBand.clipXY = false;
    badGuardBand += mismatches(pixels, referenceCoverage(tri, mvp, width, height, guardBand));
  }
  EXPECT_GT(nearCrossing, 500);
  EXPECT_EQ(bad, 0) << "in " << count << " triangles, " << clipped << " of them clipped";
  EXPECT_GT(badGuardBand, 0) << "a guard band (x/y not clipped) is not what llvmpipe does";
}

// The depth buffer holds round(z·(2^24 − 1)) (the product in float, ties to even), compared
// GL_LESS; z is interpolated from the float window depths as the other attributes' planes.
TEST(RasterRules, DepthIsTwentyFourBitsRoundedToNearest) {
  RawGl gl(64, 64);
  REQUIRE_GL(gl);
  const gl::Api& a = gl.api();
  a.glEnable(GL_DEPTH_TEST);
  a.glDepthFunc(GL_LESS);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const Viewport viewport = reference::makeViewport(64, 64, true);
  int bad = 0, badTruncate = 0;
  const int pairs = 6000;
  for (int k = 0; k < pairs; ++k) {
    // Two screen-covering triangles at constant depths a few 2^-24 apart (or 1 ulp).
    const float z1 = u(rng);
    float z2 = z1 + u(rng) * 4e-7f * (k % 3 == 0 ? 10.0f : 1.0f);
    if (k % 5 == 0) z2 = std::nextafter(z1, (k & 1) ? 2.0f : -2.0f);
    gl.clear();
    gl.triangles({{-1, -1, z1}, {3, -1, z1}, {-1, 3, z1}}, std::vector<glm::vec4>(3, {1, 0, 0, 1}));
    gl.triangles({{-1, -1, z2}, {3, -1, z2}, {-1, 3, z2}}, std::vector<glm::vec4>(3, {0, 1, 0, 1}));
    const bool secondWins = gl.read()[std::size_t(10 * 64 + 10) * 4 + 1] > 0.5f;
    const float w1 = reference::toWindow({0, 0, z1, 1}, viewport).z;
    const float w2 = reference::toWindow({0, 0, z2, 1}, viewport).z;
    bad += secondWins != (reference::depthToUnorm24(w2) < reference::depthToUnorm24(w1));
    auto truncate = [](float z) { return std::uint32_t(std::clamp(z, 0.0f, 1.0f) * 16777215.0f); };
    badTruncate += secondWins != (truncate(w2) < truncate(w1));
  }
  EXPECT_EQ(bad, 0) << "of " << pairs << " depth pairs";
  EXPECT_GT(badTruncate, 0) << "truncation is not llvmpipe's conversion";
}

TEST(RasterRules, InterpolatedDepthDecidesInterpenetratingTriangles) {
  const int size = 64;
  RawGl gl(size, size);
  REQUIRE_GL(gl);
  gl.api().glEnable(GL_DEPTH_TEST);
  const glm::mat4 p = glm::perspective(glm::radians(50.0f), 1.0f, 0.5f, 20.0f);
  const glm::mat4 mv =
      glm::lookAt(glm::vec3(0.3f, 0.2f, 3.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
  gl.loadMatrices(p, mv);
  const glm::mat4 mvp = reference::mesaMultiply(p, mv);
  const Viewport viewport = reference::makeViewport(size, size, true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int bad = 0, covered = 0;
  for (int k = 0; k < 1500; ++k) {
    std::vector<glm::vec3> t[2];
    for (auto& tri : t)
      for (int i = 0; i < 3; ++i) tri.push_back({u(rng), u(rng), u(rng) * 0.3f});
    gl.clear();
    gl.triangles(t[0], std::vector<glm::vec4>(3, {1, 0, 0, 1}));
    gl.triangles(t[1], std::vector<glm::vec4>(3, {0, 1, 0, 1}));
    const std::vector<float>& pixels = gl.read();
    std::vector<std::uint32_t> depth(size * size, reference::kDepthClear);
    std::vector<int> who(size * size, -1);
    for (int j = 0; j < 2; ++j) {
      WindowVertex w[3];
      for (int i = 0; i < 3; ++i)
        w[i] = reference::toWindow(reference::clipPosition(mvp, t[j][std::size_t(i)]), viewport);
      const auto s = reference::setupTriangle(w[0], w[1], w[2], true, true, CullMode::None);
      if (!s) continue;
      const WindowVertex o[3] = {w[s->order[0]], w[s->order[1]], w[s->order[2]]};
      const auto plane = reference::makePlane(reference::makePlaneSetup<float>(o[0], o[1], o[2]),
                                              o[0].z, o[1].z, o[2].z);
      reference::forEachCoveredPixel(s->edges, size, size, [&](int x, int y) {
        const std::uint32_t z = reference::depthToUnorm24(plane.at(x, y));
        if (z < depth[y * size + x]) {
          depth[y * size + x] = z;
          who[y * size + x] = j;
        }
      });
    }
    for (int i = 0; i < size * size; ++i) {
      const float* q = &pixels[std::size_t(i) * 4];
      const int g = q[3] <= 0.0f ? -1 : q[0] > 0.5f ? 0 : 1;
      bad += g != who[i];
      covered += g >= 0;
    }
  }
  EXPECT_GT(covered, 100000);
  EXPECT_EQ(bad, 0) << "of " << covered << " covered pixels";
}

// Lighting off, colours per vertex: smooth shading is perspective-correct from the unsnapped
// float positions (lp_state_setup.c planes, lp_bld_interp.c evaluation) — in float the
// reference's planes give llvmpipe's pixels bit for bit, clipped triangles included; flat
// shading takes the last vertex; GL_CULL_FACE culls by the fixed-point facing.
TEST(RasterRules, FloatColoursAreBitExactSmoothFlatAndCulled) {
  const int width = 120, height = 100;
  RawGl gl(width, height);
  REQUIRE_GL(gl);
  const glm::mat4 p = glm::perspective(glm::radians(50.0f), float(width) / height, 0.5f, 20.0f);
  const glm::mat4 mv =
      glm::lookAt(glm::vec3(0.3f, 0.2f, 3.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
  gl.loadMatrices(p, mv);
  const glm::mat4 mvp = reference::mesaMultiply(p, mv);
  const Viewport viewport = reference::makeViewport(width, height, true);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), c01(0.0f, 1.0f);
  struct Colour {
    glm::vec4 c;
  };
  const gl::Api& a = gl.api();
  for (int mode = 0; mode < 3; ++mode) {  // smooth, flat, smooth with back faces culled
    a.glShadeModel(mode == 1 ? GL_FLAT : GL_SMOOTH);
    if (mode == 2) {
      a.glEnable(GL_CULL_FACE);
      a.glCullFace(GL_BACK);
    } else {
      a.glDisable(GL_CULL_FACE);
    }
    int pixels = 0, coverage = 0, inexact = 0;
    for (int k = 0; k < 600; ++k) {
      std::vector<glm::vec3> tri;
      std::vector<glm::vec4> colours;
      const float spread = k % 2 ? 1.5f : 3.5f;  // 3.5: most cross the near plane or an edge
      for (int i = 0; i < 3; ++i) {
        tri.push_back({u(rng) * spread, u(rng) * spread, u(rng) * spread});
        colours.push_back({c01(rng), c01(rng), c01(rng), 0.01f + 0.99f * c01(rng)});
      }
      gl.clear();
      gl.triangles(tri, colours);
      const std::vector<float>& glPixels = gl.read();
      std::vector<glm::vec4> image(std::size_t(width * height), glm::vec4(0.0f));
      std::vector<int> hit(std::size_t(width * height), 0);
      PolygonVertex<Colour> pv[3];
      unsigned m[3];
      for (int i = 0; i < 3; ++i) {
        pv[i].clip = reference::clipPosition(mvp, tri[std::size_t(i)]);
        pv[i].window = reference::toWindow(pv[i].clip, viewport);
        pv[i].attributes.c = colours[std::size_t(i)];
        m[i] = reference::clipMask(pv[i].clip);
      }
      auto raster = [&](const PolygonVertex<Colour>& x0, const PolygonVertex<Colour>& x1,
                        const PolygonVertex<Colour>& x2) {
        const PolygonVertex<Colour>* in[3] = {&x0, &x1, &x2};
        const auto s = reference::setupTriangle(x0.window, x1.window, x2.window, true, true,
                                                mode == 2 ? CullMode::Back : CullMode::None);
        if (!s) return;
        const PolygonVertex<Colour>* v[3] = {in[s->order[0]], in[s->order[1]], in[s->order[2]]};
        const auto g = reference::makePlaneSetup<float>(v[0]->window, v[1]->window, v[2]->window);
        const auto w =
            reference::makePlane(g, v[0]->window.invW, v[1]->window.invW, v[2]->window.invW);
        reference::Plane<float> planes[4];
        for (int ch = 0; ch < 4; ++ch)
          planes[ch] = reference::makePlane(g, v[0]->attributes.c[ch] * v[0]->window.invW,
                                            v[1]->attributes.c[ch] * v[1]->window.invW,
                                            v[2]->attributes.c[ch] * v[2]->window.invW);
        reference::forEachCoveredPixel(s->edges, width, height, [&](int x, int y) {
          const std::size_t i = std::size_t(y * width + x);
          ++hit[i];
          if (mode == 1) {
            image[i] = colours[2];  // the last vertex of the triangle as given
            return;
          }
          const float oow = 1.0f / w.at(x, y);
          for (int ch = 0; ch < 4; ++ch) image[i][ch] = planes[ch].at(x, y) * oow;
        });
      };
      const unsigned any = m[0] | m[1] | m[2];
      if (any == 0) {
        raster(pv[0], pv[1], pv[2]);
      } else if ((m[0] & m[1] & m[2]) == 0) {
        const auto polygon = reference::clipTriangle(pv[0], pv[1], pv[2], any, viewport,
                                                     [](const Colour& o, const Colour& i, float t) {
                                                       return Colour{o.c + t * (i.c - o.c)};
                                                     });
        for (std::size_t j = 2; j < polygon.size(); ++j)
          raster(polygon[j - 1], polygon[j], polygon[0]);
      }
      for (std::size_t i = 0; i < hit.size(); ++i) {
        const float* g = &glPixels[i * 4];
        const bool glCovered = g[3] > 0.0f;
        coverage += glCovered != (hit[i] > 0);
        if (!glCovered || hit[i] == 0) continue;
        ++pixels;
        inexact +=
            g[0] != image[i].r || g[1] != image[i].g || g[2] != image[i].b || g[3] != image[i].a;
      }
    }
    EXPECT_GT(pixels, 50000) << "mode " << mode;
    EXPECT_EQ(coverage, 0) << "mode " << mode;
    EXPECT_EQ(inexact, 0) << "mode " << mode << ": of " << pixels << " pixels";
  }
}

// A framebuffer object is drawn y-up: the reference with yDown = false (llvmpipe's other edge
// rule in its own rows, counter-clockwise-on-screen is back) matches it.
TEST(RasterRules, FramebufferObjectIsDrawnYUp) {
  const int width = 64, height = 64;
  RawGl gl(width, height);
  REQUIRE_GL(gl);
  const gl::Api& a = gl.api();
  if (!a.glGenFramebuffers || !a.glFramebufferRenderbuffer || !a.glRenderbufferStorage)
    GTEST_SKIP() << "no framebuffer objects in this context";
  GLuint framebuffer = 0, colour = 0;
  a.glGenFramebuffers(1, &framebuffer);
  a.glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  a.glGenRenderbuffers(1, &colour);
  a.glBindRenderbuffer(GL_RENDERBUFFER, colour);
  a.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width, height);
  a.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
  ASSERT_EQ(a.glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  a.glEnable(GL_CULL_FACE);
  a.glCullFace(GL_BACK);
  std::mt19937 rng(1);
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n)(rng); };
  std::vector<float> pixels(std::size_t(width * height) * 4);
  Model fbo;
  fbo.yDown = false;
  fbo.cull = CullMode::Back;
  int bad = 0, badDownRules = 0, covered = 0;
  for (int k = 0; k < 4000; ++k) {
    std::vector<glm::vec3> tri;
    for (int i = 0; i < 3; ++i) {
      const float x = k % 2 ? float(pick(16)) + 20.5f : float(pick(40 * 512)) / 512.0f + 12.0f;
      const float y = k % 2 ? float(pick(16)) + 20.5f : float(pick(40 * 512)) / 512.0f + 12.0f;
      tri.push_back(atWindow(x, y, width, height));
    }
    a.glClear(GL_COLOR_BUFFER_BIT);
    gl.triangles(tri);
    a.glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, pixels.data());  // rows bottom first
    const std::vector<int> hits = referenceCoverage(tri, glm::mat4(1.0f), width, height, fbo);
    bad += mismatches(pixels, hits);
    for (int h : hits) covered += h > 0;
    // The y-down rules applied to these y-up rows: wrong facing and edge rule.
    std::vector<int> down(std::size_t(width * height), 0);
    const Viewport viewport = reference::makeViewport(width, height, false);
    WindowVertex w[3];
    for (int i = 0; i < 3; ++i)
      w[i] = reference::toWindow(glm::vec4(tri[std::size_t(i)], 1.0f), viewport);
    const auto s = reference::setupTriangle(w[0], w[1], w[2], true, true, CullMode::Back);
    if (s)
      reference::forEachCoveredPixel(s->edges, width, height,
                                     [&](int x, int y) { ++down[std::size_t(y * width + x)]; });
    badDownRules += mismatches(pixels, down);
  }
  a.glBindFramebuffer(GL_FRAMEBUFFER, 0);
  a.glDeleteRenderbuffers(1, &colour);
  a.glDeleteFramebuffers(1, &framebuffer);
  EXPECT_GT(covered, 20000);
  EXPECT_EQ(bad, 0) << "of " << covered << " pixels";
  EXPECT_GT(badDownRules, 0);
}

// ---------------------------------------------------------------------------------------------
// Whole scenes through gl::Driver against reference::renderWith: coverage pixel for pixel, and
// with emission-only materials (every vertex colour exact) the float colours bit for bit.

struct SceneRun {
  std::vector<float> gl;
  std::vector<unsigned char> gl8;  // RGBA8 buffers
  reference::RenderOutput<float> reference;
};

// Emission-only lighting as the reference's shading: no lights, no ambient, so GL's vertex
// colour is the emission (front or back, two-sided), alpha the diffuse alpha.
reference::ShaderFactory<float> emissionOnly(const scene::Scene& s) {
  return [&s](std::size_t o) {
    const scene::Object& object = s.objects[o];
    const scene::Material front = object.front, back = object.back.value_or(object.front);
    return [front, back](const glm::vec4&, const glm::vec3&, bool backFace) {
      const scene::Material& m = backFace ? back : front;
      reference::ShadedColor<float> c;
      c.primary = glm::clamp(glm::vec4(glm::vec3(m.emission), m.diffuse.a), 0.0f, 1.0f);
      return c;
    };
  };
}

SceneRun runScene(const scene::Scene& s, std::string* error, bool rgba8 = false) {
  SceneRun run;
  const scene::PreparedScene prepared = scene::prepare(s);
  gl::BackendOptions options;
  options.driver = processDriver();
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = rgba8 ? gl::PixelFormat::RGBA8 : gl::PixelFormat::RGBA32F;
  gl::BackendResult made = gl::createBackend(options);
  if (!made.backend) {
    *error = made.error;
    return run;
  }
  gl::Driver driver(*made.backend);
  const gl::DrawResult drawn = driver.draw(s, prepared);
  if (!drawn.ok()) {
    *error = drawn.error;
    return run;
  }
  run.gl.resize(std::size_t(prepared.width * prepared.height) * 4);
  made.backend->readPixels(run.gl.data());
  if (rgba8) {
    run.gl8.resize(run.gl.size());
    made.backend->readPixels8(run.gl8.data());
  }
  reference::RenderOptions ro;
  ro.yDown = made.backend->yDown();
  ro.rgba8 = rgba8;
  run.reference = reference::renderWith<float>(s, prepared, ro, emissionOnly(s));
  return run;
}

scene::Scene gridScene() {
  scene::Scene s;
  s.image.width = 320;
  s.image.height = 240;
  s.image.background = {0.0f, 0.0f, 0.0f, 0.0f};
  s.model.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
  s.model.twoSide = true;
  s.camera.eye = {0.4f, 0.6f, 4.0f};
  s.camera.zNear = 2.2f;  // cuts through the nearest objects
  const scene::MeshKind kinds[] = {scene::MeshKind::Sphere, scene::MeshKind::Torus,
                                   scene::MeshKind::Cube, scene::MeshKind::Cylinder,
                                   scene::MeshKind::Plane};
  int k = 0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col, ++k) {
      scene::Object o;
      o.mesh.kind = kinds[k % 5];
      o.mesh.slices = 17 + k;
      o.mesh.stacks = 9 + k;
      o.mesh.divisions = 3;
      o.translate = {-2.6f + 1.75f * col, 1.5f - 1.5f * row, (k % 3) * 0.6f};  // past the edges
      o.rotate = scene::Rotation{17.0f * k, glm::normalize(glm::vec3(1.0f, 0.5f * k, 0.3f))};
      o.scale = glm::vec3(0.8f + 0.05f * k, 0.75f, 0.9f);
      o.front.ambient = {0, 0, 0, 1};
      o.front.emission = {0.1f * k, 0.5f, 0.05f * (12 - k), 1.0f};
      o.front.diffuse.a = 1.0f;
      scene::Material back = o.front;
      back.emission = {0.9f, 0.02f * k, 0.3f, 1.0f};
      o.back = back;
      s.objects.push_back(o);
    }
  }
  return s;
}

TEST(RasterRules, SceneCoverageAndEmissionColoursMatchTheDriver) {
  for (scene::Shade shade : {scene::Shade::Smooth, scene::Shade::Flat}) {
    scene::Scene s = gridScene();
    s.render.shade = shade;
    std::string error;
    const SceneRun run = runScene(s, &error);
    if (run.gl.empty()) GTEST_SKIP() << "no GL: " << error;
    ASSERT_TRUE(run.reference.error.empty()) << run.reference.error;
    int coverage = 0, colours = 0, covered = 0, backs = 0;
    for (std::size_t i = 0; i < run.reference.object.size(); ++i) {
      const bool glCovered = run.gl[i * 4 + 3] > 0.0f;
      const bool refCovered = run.reference.object[i] != reference::kNoObject;
      coverage += glCovered != refCovered;
      if (!glCovered || !refCovered) continue;
      ++covered;
      backs += run.reference.frontFacing[i] == 0;
      for (int k = 0; k < 4; ++k)
        colours +=
            run.gl[i * 4 + std::size_t(k)] != run.reference.color.pixels[i * 4 + std::size_t(k)];
    }
    EXPECT_GT(covered, 20000);
    EXPECT_GT(backs, 100) << "the near plane opens some objects: their insides show";
    EXPECT_EQ(coverage, 0) << "of " << covered << " covered pixels";
    EXPECT_EQ(colours, 0) << "colour channels differing (float, emission only)";
  }
}

// An RGBA8 buffer: llvmpipe's round(clamp(x)·255), ties to even, byte for byte, for the clear
// colour and for fragments. 0x1.414142p-7·255 = 2.5 exactly in float (and 4.5, 8.5): a tie, which
// rounds to 2 (even; away from zero would give 3). Flat shading keeps the vertex colour exact.
TEST(RasterRules, Rgba8BufferMatchesByteForByte) {
  scene::Scene s = gridScene();
  s.render.shade = scene::Shade::Flat;
  const glm::vec4 ties{0x1.414142p-7f, 0x1.212122p-6f, 0x1.111112p-5f, 0.0f};
  s.image.background = ties;
  for (std::size_t o = 0; o < s.objects.size(); o += 2) {
    s.objects[o].front.emission = glm::vec4(glm::vec3(ties), 1.0f);
    s.objects[o].back->emission = glm::vec4(ties.z, ties.x, ties.y, 1.0f);
  }
  std::string error;
  const SceneRun run = runScene(s, &error, true);
  if (run.gl.empty()) GTEST_SKIP() << "no GL: " << error;
  ASSERT_EQ(run.gl8.size(), run.reference.color8.pixels.size());
  int differing = 0, covered = 0;
  for (std::size_t i = 0; i < run.gl8.size(); ++i)
    differing += run.gl8[i] != run.reference.color8.pixels[i];
  for (std::int32_t o : run.reference.object) covered += o != reference::kNoObject;
  EXPECT_GT(covered, 20000);
  EXPECT_EQ(differing, 0) << "bytes differing";
}

// Every gallery scene GL can draw, lit by the real equation (reference::render<float>): the
// coverage must be llvmpipe's pixel for pixel. Colours are the lighting's business (its own
// tests); the largest difference is recorded as a test property, not asserted here.
TEST(RasterRules, GalleryScenesCoverTheSamePixelsAsTheDriver) {
  const std::filesystem::path dir = std::filesystem::path(LIGHTLAB_SOURCE_DIR) / "app" / "scenes";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no gallery at " << dir;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  const int width = 200, height = 160;  // small: the rules do not depend on the size
  gl::BackendOptions options;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  gl::BackendResult made = gl::createBackend(options);
  if (!made.backend) GTEST_SKIP() << "no GL: " << made.error;
  gl::Driver driver(*made.backend);
  std::vector<float> pixels(std::size_t(width * height) * 4);
  int scenes = 0, covered = 0;
  double worst = 0.0;
  for (const auto& file : files) {
    scene::LoadResult loaded = scene::loadScene(file.string());
    ASSERT_TRUE(loaded.ok()) << file;
    scene::Scene s = *loaded.scene;
    if (!scene::glRefusals(s).empty()) continue;  // reference-only scenes
    bool opaque = true;  // alpha is the coverage test: every object must have alpha > 0
    for (const auto& o : s.objects)
      opaque = opaque && o.front.diffuse.a > 0.0f && (!o.back || o.back->diffuse.a > 0.0f);
    if (!opaque) continue;
    s.image.background = {0.0f, 0.0f, 0.0f, 0.0f};
    if (s.render.shade == scene::Shade::Phong)
      s.render.shade = scene::Shade::Smooth;  // GL draws smooth
    const scene::PreparedScene prepared = scene::prepare(s, width, height);
    const gl::DrawResult drawn = driver.draw(s, prepared);
    ASSERT_TRUE(drawn.ok()) << file << ": " << drawn.error;
    made.backend->readPixels(pixels.data());
    reference::RenderOptions ro;
    ro.yDown = made.backend->yDown();
    const reference::RenderOutput<float> ref = reference::render<float>(s, prepared, ro);
    ASSERT_TRUE(ref.error.empty()) << file << ": " << ref.error;
    int bad = 0;
    for (std::size_t i = 0; i < ref.object.size(); ++i) {
      const bool glCovered = pixels[i * 4 + 3] > 0.0f;
      const bool refCovered = ref.object[i] != reference::kNoObject;
      bad += glCovered != refCovered;
      if (!glCovered || !refCovered) continue;
      ++covered;
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, double(std::fabs(pixels[i * 4 + std::size_t(k)] -
                                                 ref.color.pixels[i * 4 + std::size_t(k)])));
    }
    EXPECT_EQ(bad, 0) << file.filename() << ": pixels covered by one side only";
    ++scenes;
  }
  RecordProperty("scenes", scenes);
  RecordProperty("covered_pixels", covered);
  RecordProperty("max_colour_difference", std::to_string(worst));
  EXPECT_GT(scenes, 10);
}

}  // namespace
}  // namespace lightlab
