// Tessellated meshes, generated once in float; GL and the reference consume the same numbers.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace lightlab::scene {

// Indexed triangles, counter-clockwise seen from the side the normals point to.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // unit length in object space (as computed in float)
  std::vector<std::uint32_t> indices;  // 3 per triangle

  std::size_t triangleCount() const { return indices.size() / 3; }
};

Mesh generateMesh(const MeshSpec& spec);

// Triangles a spec produces, without generating it (for limits and memory estimates).
std::size_t triangleCount(const MeshSpec& spec);

}  // namespace lightlab::scene
