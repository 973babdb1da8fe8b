#include "scene/mesh.h"

#include <cmath>
#include <numbers>

namespace lightlab::scene {

namespace {

// Trigonometry in double, rounded once to float: every vertex is the float nearest to the
// exact surface point (up to the double evaluation), and seam vertices are shared, not
// recomputed, so closed meshes are closed by index.
glm::vec3 toFloat(double x, double y, double z) {
  return glm::vec3(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}

glm::vec3 unitNormal(double x, double y, double z) {
  const double length = std::sqrt(x * x + y * y + z * z);
  return toFloat(x / length, y / length, z / length);
}

// Angle of step i of n around a full turn; i == n wraps to 0 by the caller.
double turn(int i, int n) { return 2.0 * std::numbers::pi * i / n; }

// -1 + 2 i / n, exact at both ends, identical wherever two faces share an edge.
double span(int i, int n) { return -1.0 + 2.0 * i / n; }

struct Builder {
  Mesh mesh;

  std::uint32_t vertex(glm::vec3 position, glm::vec3 normal) {
    mesh.positions.push_back(position);
    mesh.normals.push_back(normal);
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  }
  // a, b, c, d counter-clockwise seen from the front.
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
};

// Poles on ±z, stacks from +z to -z, slices counter-clockwise around +z (glutSolidSphere).
Mesh sphere(int slices, int stacks) {
  Builder b;
  const std::uint32_t north = b.vertex({0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f});
  const std::uint32_t firstRing = north + 1;
  for (int i = 1; i < stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = turn(j, slices);
      const glm::vec3 n = unitNormal(std::sin(theta) * std::cos(phi),
                                     std::sin(theta) * std::sin(phi), std::cos(theta));
      b.vertex(n, n);  // radius 1: the position is the normal
    }
  }
  const std::uint32_t south = b.vertex({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, -1.0f});
  auto ring = [&](int i, int j) {  // ring i in 1..stacks-1, slice j wraps
    return firstRing + static_cast<std::uint32_t>((i - 1) * slices + j % slices);
  };
  for (int j = 0; j < slices; ++j) b.triangle(north, ring(1, j), ring(1, j + 1));
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      // going south, then east: (south × east) points outward
      b.quad(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  for (int j = 0; j < slices; ++j) b.triangle(ring(stacks - 1, j), south, ring(stacks - 1, j + 1));
  return std::move(b.mesh);
}

// Around the z axis (glutSolidTorus): rings around z, sides around the tube.
Mesh torus(int sides, int rings, double tube, double radius) {
  Builder b;
  for (int i = 0; i < rings; ++i) {
    const double u = turn(i, rings);
    for (int j = 0; j < sides; ++j) {
      const double v = turn(j, sides);
      const double r = radius + tube * std::cos(v);
      b.vertex(toFloat(r * std::cos(u), r * std::sin(u), tube * std::sin(v)),
               unitNormal(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)));
    }
  }
  auto at = [&](int i, int j) {
    return static_cast<std::uint32_t>((i % rings) * sides + j % sides);
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) {
      // d/du × d/dv points away from the tube's centre line
      b.quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return std::move(b.mesh);
}

// A divisions × divisions grid on the face whose outward normal is n; u × v = n.
void face(Builder& b, glm::vec3 n, glm::vec3 u, glm::vec3 v, int divisions, float offset) {
  const auto first = static_cast<std::uint32_t>(b.mesh.positions.size());
  for (int j = 0; j <= divisions; ++j) {
    const auto t = static_cast<float>(span(j, divisions));
    for (int i = 0; i <= divisions; ++i) {
      const auto s = static_cast<float>(span(i, divisions));
      // components are ±s, ±t, ±offset or 0: exact, so shared edges agree bit for bit
      b.vertex(offset * n + s * u + t * v, n);
    }
  }
  const auto row = static_cast<std::uint32_t>(divisions + 1);
  for (int j = 0; j < divisions; ++j) {
    for (int i = 0; i < divisions; ++i) {
      const std::uint32_t a =
          first + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      b.quad(a, a + 1, a + 1 + row, a + row);
    }
  }
}

Mesh plane(int divisions) {
  Builder b;
  face(b, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, divisions, 0.0f);
  return std::move(b.mesh);
}

Mesh cube(int divisions) {
  Builder b;
  face(b, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, divisions, 1.0f);
  face(b, {-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, divisions, 1.0f);
  face(b, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, divisions, 1.0f);
  face(b, {0, -1, 0}, {1, 0, 0}, {0, 0, 1}, divisions, 1.0f);
  face(b, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, divisions, 1.0f);
  face(b, {0, 0, -1}, {0, 1, 0}, {1, 0, 0}, divisions, 1.0f);
  return std::move(b.mesh);
}

// Radius 1 along z from -1 to 1; caps (if any) have their own vertices with ±z normals.
Mesh cylinder(int slices, int stacks, bool capped) {
  Builder b;
  std::vector<double> c(static_cast<std::size_t>(slices)), s(c.size());
  for (int j = 0; j < slices; ++j) {
    c[static_cast<std::size_t>(j)] = std::cos(turn(j, slices));
    s[static_cast<std::size_t>(j)] = std::sin(turn(j, slices));
  }
  for (int k = 0; k <= stacks; ++k) {
    const double z = span(k, stacks);
    for (int j = 0; j < slices; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      b.vertex(toFloat(c[jj], s[jj], z), unitNormal(c[jj], s[jj], 0.0));
    }
  }
  auto at = [&](int k, int j) { return static_cast<std::uint32_t>(k * slices + j % slices); };
  for (int k = 0; k < stacks; ++k) {
    for (int j = 0; j < slices; ++j) {
      // east, then up (+z): (east × up) points outward
      b.quad(at(k, j), at(k, j + 1), at(k + 1, j + 1), at(k + 1, j));
    }
  }
  if (capped) {
    for (const float z : {1.0f, -1.0f}) {
      const glm::vec3 n(0.0f, 0.0f, z);
      const std::uint32_t centre = b.vertex({0.0f, 0.0f, z}, n);
      for (int j = 0; j < slices; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        b.vertex(toFloat(c[jj], s[jj], z), n);  // same floats as the side's rim
      }
      for (int j = 0; j < slices; ++j) {
        const std::uint32_t r0 = centre + 1 + static_cast<std::uint32_t>(j);
        const std::uint32_t r1 = centre + 1 + static_cast<std::uint32_t>((j + 1) % slices);
        if (z > 0.0f) {
          b.triangle(centre, r0, r1);  // counter-clockwise seen from +z
        } else {
          b.triangle(centre, r1, r0);  // counter-clockwise seen from -z
        }
      }
    }
  }
  return std::move(b.mesh);
}

bool valid(const MeshSpec& spec) {
  switch (spec.kind) {
    case MeshKind::Sphere:
      return spec.slices >= 3 && spec.stacks >= 2;
    case MeshKind::Cylinder:
      return spec.slices >= 3 && spec.stacks >= 1;
    case MeshKind::Torus:
      return spec.sides >= 3 && spec.rings >= 3;
    case MeshKind::Plane:
    case MeshKind::Cube:
      return spec.divisions >= 1;
  }
  return false;
}

}  // namespace

std::size_t triangleCount(const MeshSpec& spec) {
  if (!valid(spec)) return 0;
  const auto slices = static_cast<std::size_t>(spec.slices);
  const auto stacks = static_cast<std::size_t>(spec.stacks);
  const auto d = static_cast<std::size_t>(spec.divisions);
  switch (spec.kind) {
    case MeshKind::Sphere:
      return 2 * slices * (stacks - 1);  // two fans of `slices`, 2·slices per inner band
    case MeshKind::Torus:
      return 2 * static_cast<std::size_t>(spec.sides) * static_cast<std::size_t>(spec.rings);
    case MeshKind::Plane:
      return 2 * d * d;
    case MeshKind::Cube:
      return 12 * d * d;
    case MeshKind::Cylinder:
      return 2 * slices * stacks + (spec.capped ? 2 * slices : 0);
  }
  return 0;
}

Mesh generateMesh(const MeshSpec& spec) {
  if (!valid(spec)) return {};  // the loader rejects these; nothing to draw
  switch (spec.kind) {
    case MeshKind::Sphere:
      return sphere(spec.slices, spec.stacks);
    case MeshKind::Torus:
      return torus(spec.sides, spec.rings, spec.innerRadius, spec.outerRadius);
    case MeshKind::Plane:
      return plane(spec.divisions);
    case MeshKind::Cube:
      return cube(spec.divisions);
    case MeshKind::Cylinder:
      return cylinder(spec.slices, spec.stacks, spec.capped);
  }
  return {};
}

}  // namespace lightlab::scene
