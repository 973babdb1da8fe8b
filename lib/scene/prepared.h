// A scene made ready to draw: every matrix computed once in float (GLM) and every mesh
// generated once, so that GL (glLoadMatrixf) and the reference read exactly the same numbers.
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <memory>
#include <vector>

namespace lightlab::scene {

struct PreparedObject {
  glm::mat4 eyeFromObject;  // view · model, computed on the CPU in float; GL gets it whole
  std::shared_ptr<const Mesh> mesh;  // shared between objects with equal MeshSpec
};

struct PreparedScene {
  int width = 0, height = 0;  // the render size (the scene's, unless overridden)
  glm::mat4 clipFromEye;      // projection (glLoadMatrixf on GL_PROJECTION)
  glm::mat4 eyeFromWorld;     // view: gluLookAt(eye, center, up); world-space lights use it
  std::vector<PreparedObject> objects;  // same order as Scene::objects
};

// width/height of 0 keep the scene's image size. The aspect is width / height.
PreparedScene prepare(const Scene& scene, int width = 0, int height = 0);

}  // namespace lightlab::scene
