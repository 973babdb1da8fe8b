#include "scene/prepared.h"

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace lightlab::scene {

namespace {

// Equal for drawing: only the fields the kind uses (a sphere ignores the torus radii).
bool sameMesh(const MeshSpec& a, const MeshSpec& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case MeshKind::Sphere:
      return a.slices == b.slices && a.stacks == b.stacks;
    case MeshKind::Cylinder:
      return a.slices == b.slices && a.stacks == b.stacks && a.capped == b.capped;
    case MeshKind::Torus:
      return a.sides == b.sides && a.rings == b.rings && a.innerRadius == b.innerRadius &&
             a.outerRadius == b.outerRadius;
    case MeshKind::Plane:
    case MeshKind::Cube:
      return a.divisions == b.divisions;
  }
  return false;
}

}  // namespace

PreparedScene prepare(const Scene& scene, int width, int height) {
  PreparedScene prepared;
  prepared.width = width > 0 ? width : scene.image.width;
  prepared.height = height > 0 ? height : scene.image.height;
  const Camera& camera = scene.camera;
  // GL conventions explicitly (right-handed, clip depth -1..1), whatever GLM_FORCE_* says.
  if (camera.projection == Projection::Perspective) {
    const float aspect = static_cast<float>(prepared.width) / static_cast<float>(prepared.height);
    prepared.clipFromEye =
        glm::perspectiveRH_NO(glm::radians(camera.fovY), aspect, camera.zNear, camera.zFar);
  } else {
    prepared.clipFromEye = glm::orthoRH_NO(camera.ortho[0], camera.ortho[1], camera.ortho[2],
                                           camera.ortho[3], camera.zNear, camera.zFar);
  }
  prepared.eyeFromWorld = glm::lookAtRH(camera.eye, camera.center, camera.up);

  std::vector<std::pair<MeshSpec, std::shared_ptr<const Mesh>>> meshes;
  prepared.objects.reserve(scene.objects.size());
  for (const Object& object : scene.objects) {
    // translate · rotate · scale: the scale applies first (glTranslate; glRotate; glScale).
    glm::mat4 worldFromObject = glm::translate(glm::mat4(1.0f), object.translate);
    if (object.rotate) {
      worldFromObject =
          glm::rotate(worldFromObject, glm::radians(object.rotate->angle), object.rotate->axis);
    }
    worldFromObject = glm::scale(worldFromObject, object.scale);

    PreparedObject p;
    p.eyeFromObject = prepared.eyeFromWorld * worldFromObject;
    for (const auto& [spec, mesh] : meshes) {
      if (sameMesh(spec, object.mesh)) {
        p.mesh = mesh;
        break;
      }
    }
    if (!p.mesh) {
      p.mesh = std::make_shared<const Mesh>(generateMesh(object.mesh));
      meshes.emplace_back(object.mesh, p.mesh);
    }
    prepared.objects.push_back(std::move(p));
  }
  return prepared;
}

}  // namespace lightlab::scene
