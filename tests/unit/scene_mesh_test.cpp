// Mesh generators: counts, unit normals, winding, closedness and bounds of every kind.
#include "scene/mesh.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace lightlab::scene {
namespace {

// A normal component is a double rounded once to float: relative error u = 2^-24 each, so the
// length (evaluated here in double) is within u of 1, plus the double evaluation (~1e-16).
// 2u leaves room for the double sqrt and division before the rounding.
constexpr double kUnitTolerance = 0x1p-23;

MeshSpec spec(MeshKind kind) {
  MeshSpec s;
  s.kind = kind;
  return s;
}

double length(glm::vec3 v) {
  const double x = v.x, y = v.y, z = v.z;
  return std::sqrt(x * x + y * y + z * z);
}

glm::dvec3 toDouble(glm::vec3 v) { return glm::dvec3(v); }

// Geometric normal of triangle t, in double (no rounding worth counting for the sign tests).
glm::dvec3 faceNormal(const Mesh& m, std::size_t t) {
  const glm::dvec3 a = toDouble(m.positions[m.indices[3 * t]]);
  const glm::dvec3 b = toDouble(m.positions[m.indices[3 * t + 1]]);
  const glm::dvec3 c = toDouble(m.positions[m.indices[3 * t + 2]]);
  return glm::cross(b - a, c - a);
}

using Point = std::tuple<float, float, float>;
using Edge = std::pair<Point, Point>;

Point key(glm::vec3 p) { return {p.x, p.y, p.z}; }

// Directed edges keyed by position (exact floats): faces that do not share vertices (cube,
// capped cylinder) still meet at bit-identical positions.
std::map<Edge, int> directedEdges(const Mesh& m) {
  std::map<Edge, int> edges;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 a = m.positions[m.indices[3 * t + k]];
      const glm::vec3 b = m.positions[m.indices[3 * t + (k + 1) % 3]];
      ++edges[{key(a), key(b)}];
    }
  }
  return edges;
}

// Closed and consistently oriented: each directed edge once, its reverse once.
void expectClosed(const Mesh& m) {
  const auto edges = directedEdges(m);
  int bad = 0;
  for (const auto& [e, n] : edges) {
    const auto reverse = edges.find({e.second, e.first});
    if (n != 1 || reverse == edges.end() || reverse->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(edges.size(), 3 * m.triangleCount());
}

// Open with a boundary of `boundary` edges; interior edges paired and oriented.
void expectBoundary(const Mesh& m, std::size_t boundary) {
  const auto edges = directedEdges(m);
  std::size_t unpaired = 0;
  int duplicated = 0;
  for (const auto& [e, n] : edges) {
    if (n != 1) ++duplicated;
    if (!edges.contains({e.second, e.first})) ++unpaired;
  }
  EXPECT_EQ(duplicated, 0);
  EXPECT_EQ(unpaired, boundary);
}

void expectWellFormed(const Mesh& m) {
  ASSERT_EQ(m.positions.size(), m.normals.size());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  ASSERT_GT(m.triangleCount(), 0u);
  for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
  for (glm::vec3 n : m.normals) EXPECT_NEAR(length(n), 1.0, kUnitTolerance);
  // Counter-clockwise seen from outside: the geometric normal agrees with the vertex normals.
  int against = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::dvec3 avg = toDouble(m.normals[m.indices[3 * t]]) +
                           toDouble(m.normals[m.indices[3 * t + 1]]) +
                           toDouble(m.normals[m.indices[3 * t + 2]]);
    if (glm::dot(faceNormal(m, t), avg) <= 0.0) ++against;
  }
  EXPECT_EQ(against, 0);
}

TEST(SceneMesh, TriangleCountsMatchFormulas) {
  MeshSpec s = spec(MeshKind::Sphere);
  s.slices = 32;
  s.stacks = 16;
  EXPECT_EQ(triangleCount(s), 2u * 32 * 15);  // two fans + 14 bands of 2·32
  MeshSpec t = spec(MeshKind::Torus);
  t.sides = 12;
  t.rings = 24;
  EXPECT_EQ(triangleCount(t), 2u * 12 * 24);
  MeshSpec p = spec(MeshKind::Plane);
  p.divisions = 5;
  EXPECT_EQ(triangleCount(p), 50u);
  MeshSpec c = spec(MeshKind::Cube);
  c.divisions = 3;
  EXPECT_EQ(triangleCount(c), 6u * 2 * 9);
  MeshSpec y = spec(MeshKind::Cylinder);
  y.slices = 20;
  y.stacks = 4;
  EXPECT_EQ(triangleCount(y), 160u);
  y.capped = true;
  EXPECT_EQ(triangleCount(y), 200u);
}

TEST(SceneMesh, GeneratedCountsMatchTriangleCount) {
  for (MeshKind kind :
       {MeshKind::Sphere, MeshKind::Torus, MeshKind::Plane, MeshKind::Cube, MeshKind::Cylinder}) {
    for (int n : {3, 4, 7, 16}) {
      MeshSpec s = spec(kind);
      s.slices = n;
      s.stacks = n + 1;
      s.sides = n;
      s.rings = n + 2;
      s.divisions = n - 2;
      s.capped = n % 2 == 1;
      const Mesh m = generateMesh(s);
      EXPECT_EQ(m.triangleCount(), triangleCount(s)) << static_cast<int>(kind) << " n=" << n;
    }
  }
}

TEST(SceneMesh, InvalidSpecsGiveEmptyMeshes) {
  MeshSpec s = spec(MeshKind::Sphere);
  s.slices = 2;
  EXPECT_EQ(triangleCount(s), 0u);
  EXPECT_TRUE(generateMesh(s).indices.empty());
  MeshSpec p = spec(MeshKind::Plane);
  p.divisions = 0;
  EXPECT_TRUE(generateMesh(p).positions.empty());
}

TEST(SceneMesh, SphereLikeGlutSolidSphere) {
  MeshSpec s = spec(MeshKind::Sphere);
  s.slices = 24;
  s.stacks = 12;
  const Mesh m = generateMesh(s);
  expectWellFormed(m);
  expectClosed(m);
  // Vertices: two poles and stacks-1 rings of slices, shared across the seam.
  EXPECT_EQ(m.positions.size(), 2u + 11 * 24);
  EXPECT_EQ(m.positions.front(), glm::vec3(0, 0, 1));  // first the +z pole: stacks go down
  EXPECT_EQ(m.positions.back(), glm::vec3(0, 0, -1));
  // First ring at theta = pi / stacks, slice 0 on +x.
  EXPECT_EQ(m.positions[1], glm::vec3(static_cast<float>(std::sin(std::numbers::pi / 12)), 0.0f,
                                      static_cast<float>(std::cos(std::numbers::pi / 12))));
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_EQ(m.positions[i], m.normals[i]);  // radius 1: the normal is the position
    EXPECT_NEAR(length(m.positions[i]), 1.0, kUnitTolerance);
  }
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    // convex around the origin: every face faces away from it
    const glm::dvec3 a = toDouble(m.positions[m.indices[3 * t]]);
    EXPECT_GT(glm::dot(faceNormal(m, t), a), 0.0);
  }
}

TEST(SceneMesh, TorusLikeGlutSolidTorus) {
  MeshSpec s = spec(MeshKind::Torus);
  s.sides = 10;
  s.rings = 20;
  s.innerRadius = 0.3f;
  s.outerRadius = 1.2f;
  const Mesh m = generateMesh(s);
  expectWellFormed(m);
  expectClosed(m);
  EXPECT_EQ(m.positions.size(), 200u);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p = toDouble(m.positions[i]);
    const double fromAxis = std::hypot(p.x, p.y);
    // distance to the tube's centre circle (radius 1.2 around z) is the tube radius 0.3;
    // positions are rounded to float (|p| < 1.5: 1.5·2^-24 per component), 1e-6 covers it
    EXPECT_NEAR(std::hypot(fromAxis - 1.2, p.z), 0.3, 1e-6);
    // the normal points from the centre circle to the vertex
    const glm::dvec3 centre(p.x / fromAxis * 1.2, p.y / fromAxis * 1.2, 0.0);
    const glm::dvec3 expected = (p - centre) / 0.3;
    EXPECT_NEAR(glm::distance(expected, toDouble(m.normals[i])), 0.0, 1e-5)
        << "vertex " << i;  // 1e-6 position error divided by the tube radius 0.3, ×3 slack
    EXPECT_LE(std::abs(p.z), 0.3 + 1e-7);
  }
}

TEST(SceneMesh, PlaneFacesPlusZ) {
  MeshSpec s = spec(MeshKind::Plane);
  s.divisions = 4;
  const Mesh m = generateMesh(s);
  expectWellFormed(m);
  expectBoundary(m, 4 * 4);
  EXPECT_EQ(m.positions.size(), 25u);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    lo = glm::min(lo, m.positions[i]);
    hi = glm::max(hi, m.positions[i]);
    EXPECT_EQ(m.normals[i], glm::vec3(0, 0, 1));
  }
  EXPECT_EQ(lo, glm::vec3(-1, -1, 0));
  EXPECT_EQ(hi, glm::vec3(1, 1, 0));
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::dvec3 n = faceNormal(m, t);
    EXPECT_GT(n.z, 0.0);
    // each triangle is half of a 0.5 × 0.5 quad: |cross| = 2 · area = 0.25, exact in double
    EXPECT_EQ(n.z, 0.25);
  }
}

TEST(SceneMesh, CubeFacesHaveSeparateVerticesAndFaceNormals) {
  MeshSpec s = spec(MeshKind::Cube);
  s.divisions = 3;
  const Mesh m = generateMesh(s);
  expectWellFormed(m);
  expectClosed(m);  // closed by position: faces meet at identical floats
  EXPECT_EQ(m.positions.size(), 6u * 16);
  std::map<std::tuple<float, float, float>, int> normals;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i], n = m.normals[i];
    ++normals[key(n)];
    EXPECT_EQ(glm::dot(p, n), 1.0f);  // on the face plane n · p = 1
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(p[k]), 1.0f);
    }
  }
  ASSERT_EQ(normals.size(), 6u);
  for (const auto& [n, count] : normals) EXPECT_EQ(count, 16);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    // the geometric normal is parallel to the face normal
    const glm::dvec3 f = glm::normalize(faceNormal(m, t));
    EXPECT_EQ(glm::vec3(f), m.normals[m.indices[3 * t]]);
  }
}

TEST(SceneMesh, CylinderOpenIsATube) {
  MeshSpec s = spec(MeshKind::Cylinder);
  s.slices = 16;
  s.stacks = 3;
  const Mesh m = generateMesh(s);
  expectWellFormed(m);
  expectBoundary(m, 2 * 16);  // the two rims
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p = toDouble(m.positions[i]);
    EXPECT_NEAR(std::hypot(p.x, p.y), 1.0, kUnitTolerance);
    EXPECT_LE(std::abs(p.z), 1.0);
    EXPECT_EQ(m.normals[i].z, 0.0f);  // radial
    EXPECT_NEAR(glm::distance(glm::dvec2(p), glm::dvec2(toDouble(m.normals[i]))), 0.0,
                kUnitTolerance);
  }
  EXPECT_EQ(m.positions.front().z, -1.0f);
  EXPECT_EQ(m.positions.back().z, 1.0f);
}

TEST(SceneMesh, CylinderCappedIsClosed) {
  MeshSpec s = spec(MeshKind::Cylinder);
  s.slices = 16;
  s.stacks = 2;
  s.capped = true;
  const Mesh m = generateMesh(s);
  expectWellFormed(m);
  expectClosed(m);
  int up = 0, down = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (m.normals[i] == glm::vec3(0, 0, 1)) {
      ++up;
      EXPECT_EQ(m.positions[i].z, 1.0f);
    }
    if (m.normals[i] == glm::vec3(0, 0, -1)) {
      ++down;
      EXPECT_EQ(m.positions[i].z, -1.0f);
    }
  }
  EXPECT_EQ(up, 17);  // centre + rim, separate from the side's vertices
  EXPECT_EQ(down, 17);
}

}  // namespace
}  // namespace lightlab::scene
