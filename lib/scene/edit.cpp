#include "scene/edit.h"

#include "scene/load.h"
#include "scene/mesh.h"
#include "scene/presets.h"
#include "scene/ranges.h"

#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lightlab::scene {
namespace {

constexpr std::size_t kMaxUndoSteps = 256;

bool finite(float v) { return std::isfinite(v); }
template <int N>
bool finite(const glm::vec<N, float>& v) {
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
// Bitwise, as the Driver compares state (-0 and +0 differ).
template <class T>
bool same(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
template <class T>
bool assign(T& field, const T& value) {
  if (same(field, value)) return false;
  field = value;
  return true;
}

glm::vec4& colorOf(Light& l, LightColor which) {
  switch (which) {
    case LightColor::Ambient:
      return l.ambient;
    case LightColor::Diffuse:
      return l.diffuse;
    case LightColor::Specular:
      break;
  }
  return l.specular;
}
glm::vec4& colorOf(Material& m, MaterialColor which) {
  switch (which) {
    case MaterialColor::Ambient:
      return m.ambient;
    case MaterialColor::Diffuse:
      return m.diffuse;
    case MaterialColor::Specular:
      return m.specular;
    case MaterialColor::Emission:
      break;
  }
  return m.emission;
}
const char* nameOf(LightColor which) {
  return which == LightColor::Ambient   ? "ambient"
         : which == LightColor::Diffuse ? "diffuse"
                                        : "specular";
}
const char* nameOf(MaterialColor which) {
  switch (which) {
    case MaterialColor::Ambient:
      return "ambient";
    case MaterialColor::Diffuse:
      return "diffuse";
    case MaterialColor::Specular:
      return "specular";
    case MaterialColor::Emission:
      break;
  }
  return "emission";
}

std::string lightKey(int light, const char* what) {
  return "lights[" + std::to_string(light) + "]." + what;
}
std::string objectKey(int object, Face face, const char* what) {
  return "objects[" + std::to_string(object) + "]." +
         (face == Face::Front ? "material." : "back_material.") + what;
}

// The material an edit of `face` changes: the back one is made separate first.
Material& materialFor(Object& object, Face face) {
  if (face == Face::Front) return object.front;
  if (!object.back) object.back = object.front;
  return *object.back;
}

// The loader's tessellation ranges (load.h, docs/scene-format.md).
MeshSpec clampMesh(MeshSpec m) {
  const int hi = kMaxTessellation;
  m.slices = std::clamp(m.slices, kMinSlices, hi);
  m.stacks =
      std::clamp(m.stacks, m.kind == MeshKind::Sphere ? kMinSphereStacks : kMinCylinderStacks, hi);
  m.sides = std::clamp(m.sides, kMinSidesRings, hi);
  m.rings = std::clamp(m.rings, kMinSidesRings, hi);
  m.divisions = std::clamp(m.divisions, kMinDivisions, hi);
  if (!(m.innerRadius > 0.0f) || !finite(m.innerRadius)) m.innerRadius = 0.25f;
  if (!(m.outerRadius > 0.0f) || !finite(m.outerRadius)) m.outerRadius = 1.0f;
  return m;
}

std::size_t sceneTriangles(const Scene& s) {
  std::size_t n = 0;
  for (const Object& o : s.objects) n += triangleCount(o.mesh);
  return n;
}

}  // namespace

glm::mat4 viewMatrix(const Camera& camera) {
  return glm::lookAtRH(camera.eye, camera.center, camera.up);  // as prepare
}

bool sameLight(const Light& a, const Light& b) {
  return same(a.position, b.position) && a.space == b.space && same(a.ambient, b.ambient) &&
         same(a.diffuse, b.diffuse) && same(a.specular, b.specular) &&
         same(a.spotDirection, b.spotDirection) && same(a.spotExponent, b.spotExponent) &&
         same(a.spotCutoff, b.spotCutoff) && same(a.attenuation, b.attenuation);
}

SceneEditor::SceneEditor(const Scene& scene) {
  state_.scene = scene;
  for (int i = 0; i < kMaxLights; ++i) {
    const bool inFile = std::size_t(i) < scene.lights.size();
    state_.lights[i] = inFile ? scene.lights[i] : defaultLight(i);
    state_.lightOn[i] = inFile;
  }
  state_.scene.lights.clear();
  loadedCamera_ = scene.camera;
  rebuild();
}

void SceneEditor::rebuild() {
  effective_ = state_.scene;
  int count = 0;
  for (int i = 0; i < kMaxLights; ++i)
    if (state_.lightOn[i]) count = i + 1;
  effective_.lights.assign(state_.lights.begin(), state_.lights.begin() + count);
  bool allOn = true;
  for (int i = 0; i < count; ++i) allOn = allOn && state_.lightOn[i];
  for (Object& object : effective_.objects) {
    std::vector<int> on;
    if (object.lights) {
      for (int i : *object.lights)
        if (i >= 0 && i < count && state_.lightOn[i]) on.push_back(i);
      object.lights = on;
    } else if (!allOn) {
      for (int i = 0; i < count; ++i)
        if (state_.lightOn[i]) on.push_back(i);
      object.lights = on;
    }
  }
  ++revision_;
}

template <class Edit>
bool SceneEditor::change(const std::string& key, Edit&& edit) {
  const bool continues = !key.empty() && key == gestureKey_ && !undo_.empty();
  if (!continues) undo_.push_back(state_);
  if (!edit(state_)) {
    if (!continues) undo_.pop_back();
    return false;
  }
  if (undo_.size() > kMaxUndoSteps) undo_.erase(undo_.begin());
  redo_.clear();
  gestureKey_ = key;
  lastChange_ = key;
  rebuild();
  return true;
}

bool SceneEditor::undo() {
  if (undo_.empty()) return false;
  redo_.push_back(state_);
  const Camera camera = state_.scene.camera;  // the view is not an edit: it stays
  state_ = undo_.back();
  state_.scene.camera = camera;
  undo_.pop_back();
  gestureKey_.clear();
  lastChange_ = "undo";
  rebuild();
  return true;
}

bool SceneEditor::redo() {
  if (redo_.empty()) return false;
  undo_.push_back(state_);
  const Camera camera = state_.scene.camera;  // the view is not an edit: it stays
  state_ = redo_.back();
  state_.scene.camera = camera;
  redo_.pop_back();
  gestureKey_.clear();
  lastChange_ = "redo";
  rebuild();
  return true;
}

void SceneEditor::replaceScene(const Scene& scene) {
  undo_.push_back(state_);
  redo_.clear();
  gestureKey_.clear();
  SceneEditor fresh(scene);
  state_ = fresh.state_;
  loadedCamera_ = scene.camera;
  lastChange_ = "reloaded " + scene.sourcePath;
  rebuild();
}

// ---- lights ----------------------------------------------------------------------------------

bool SceneEditor::setLightOn(int light, bool on) {
  if (!validLight(light)) return false;
  return change(lightKey(light, "on"),
                [&](EditableState& s) { return assign(s.lightOn[light], on); });
}

bool SceneEditor::setDirectional(int light, bool directional) {
  if (!validLight(light)) return false;
  return change(lightKey(light, "position.w"), [&](EditableState& s) {
    glm::vec4& p = s.lights[light].position;
    if ((p.w == 0.0f) == directional) return false;
    p.w = directional ? 0.0f : 1.0f;
    return true;
  });
}

bool SceneEditor::setLightPosition(int light, const glm::vec4& position) {
  if (!validLight(light) || !finite(position)) return false;
  return change(lightKey(light, "position"),
                [&](EditableState& s) { return assign(s.lights[light].position, position); });
}

bool SceneEditor::turnLight(int light, float yawDegrees, float pitchDegrees) {
  if (!validLight(light) || !finite(yawDegrees) || !finite(pitchDegrees)) return false;
  const Light& l = state_.lights[light];
  const bool world = l.space == LightSpace::World;
  const glm::mat4 view = eyeFromWorld();
  // The view's axes in the light's space (the view's rotation is orthonormal: its inverse is
  // its transpose).
  const glm::mat3 toSpace = world ? glm::transpose(glm::mat3(view)) : glm::mat3(1.0f);
  const glm::vec3 up = glm::normalize(toSpace * glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::vec3 right = glm::normalize(toSpace * glm::vec3(1.0f, 0.0f, 0.0f));
  const glm::vec3 centre = l.position.w == 0.0f ? glm::vec3(0.0f)
                           : world              ? state_.scene.camera.center
                                   : glm::vec3(view * glm::vec4(state_.scene.camera.center, 1.0f));
  const float w = l.position.w == 0.0f ? 1.0f : l.position.w;
  const glm::vec3 p = glm::vec3(l.position) / w;
  const glm::mat4 turn = glm::rotate(glm::rotate(glm::mat4(1.0f), glm::radians(yawDegrees), up),
                                     glm::radians(pitchDegrees), right);
  const glm::vec3 moved = centre + glm::vec3(turn * glm::vec4(p - centre, 0.0f));
  return setLightPosition(light, glm::vec4(moved * w, l.position.w));
}

bool SceneEditor::setLightSpace(int light, LightSpace space) {
  if (!validLight(light)) return false;
  const glm::mat4 view = eyeFromWorld();
  return change(lightKey(light, "space"), [&](EditableState& s) {
    Light& l = s.lights[light];
    if (l.space == space) return false;
    // eye = view · world: to world with the inverse, to eye with the view; directions (w = 0
    // and the spot direction) by the upper 3×3 (glLightfv transforms them that way, §2.14.1).
    const glm::mat4 m = space == LightSpace::World ? glm::inverse(view) : view;
    const glm::vec4 p = m * l.position;
    const glm::vec3 d = glm::mat3(m) * l.spotDirection;
    if (finite(p) && finite(d)) {
      l.position = glm::vec4(glm::vec3(p), l.position.w);  // the view is affine: w is kept
      l.spotDirection = d;
    }
    l.space = space;
    return true;
  });
}

bool SceneEditor::setLightColor(int light, LightColor which, const glm::vec4& color) {
  if (!validLight(light) || !finite(color)) return false;
  return change(lightKey(light, nameOf(which)),
                [&](EditableState& s) { return assign(colorOf(s.lights[light], which), color); });
}

bool SceneEditor::setSpotDirection(int light, const glm::vec3& direction) {
  if (!validLight(light) || !finite(direction) || direction == glm::vec3(0.0f)) return false;
  return change(lightKey(light, "spot_direction"),
                [&](EditableState& s) { return assign(s.lights[light].spotDirection, direction); });
}

bool SceneEditor::setSpotExponent(int light, float exponent) {
  if (!validLight(light) || !finite(exponent)) return false;
  const float v = clampSpotExponent(exponent);
  return change(lightKey(light, "spot_exponent"),
                [&](EditableState& s) { return assign(s.lights[light].spotExponent, v); });
}

bool SceneEditor::setSpotCutoff(int light, float cutoff) {
  if (!validLight(light) || std::isnan(cutoff)) return false;
  const float v = clampSpotCutoff(cutoff);
  return change(lightKey(light, "spot_cutoff"),
                [&](EditableState& s) { return assign(s.lights[light].spotCutoff, v); });
}

bool SceneEditor::setAttenuation(int light, const glm::vec3& k) {
  if (!validLight(light) || !finite(k)) return false;
  const glm::vec3 v(clampAttenuation(k.x), clampAttenuation(k.y), clampAttenuation(k.z));
  if (v == glm::vec3(0.0f)) return false;  // 1/0: the loader refuses it for a positional light
  return change(lightKey(light, "attenuation"),
                [&](EditableState& s) { return assign(s.lights[light].attenuation, v); });
}

// ---- materials -------------------------------------------------------------------------------

bool SceneEditor::setSeparateBack(int object, bool separate) {
  if (!validObject(object)) return false;
  return change("objects[" + std::to_string(object) + "].back_material", [&](EditableState& s) {
    Object& o = s.scene.objects[std::size_t(object)];
    if (o.back.has_value() == separate) return false;
    if (separate)
      o.back = o.front;
    else
      o.back.reset();
    return true;
  });
}

bool SceneEditor::setMaterialColor(int object, Face face, MaterialColor which,
                                   const glm::vec4& color) {
  if (!validObject(object) || !finite(color)) return false;
  return change(objectKey(object, face, nameOf(which)), [&](EditableState& s) {
    Object& o = s.scene.objects[std::size_t(object)];
    if (face == Face::Back && !o.back && same(colorOf(o.front, which), color)) return false;
    return assign(colorOf(materialFor(o, face), which), color);
  });
}

bool SceneEditor::setShininess(int object, Face face, float shininess) {
  if (!validObject(object) || !finite(shininess)) return false;
  const float v = clampShininess(shininess);
  return change(objectKey(object, face, "shininess"), [&](EditableState& s) {
    Object& o = s.scene.objects[std::size_t(object)];
    if (face == Face::Back && !o.back && same(o.front.shininess, v)) return false;
    return assign(materialFor(o, face).shininess, v);
  });
}

bool SceneEditor::applyPreset(int object, Face face, const MaterialPreset& preset) {
  if (!validObject(object)) return false;
  return change(objectKey(object, face, preset.name), [&](EditableState& s) {
    Object& o = s.scene.objects[std::size_t(object)];
    if (face == Face::Back && !o.back && o.front == preset.material) return false;
    Material& m = materialFor(o, face);
    if (m == preset.material) return false;
    m = preset.material;
    return true;
  });
}

bool SceneEditor::setAllMaterialColor(Face face, MaterialColor which, const glm::vec4& color) {
  if (!finite(color)) return false;
  return change(std::string("objects[*].") + nameOf(which), [&](EditableState& s) {
    bool changed = false;
    for (Object& o : s.scene.objects) {
      if (face == Face::Back && !o.back && same(colorOf(o.front, which), color)) continue;
      changed = assign(colorOf(materialFor(o, face), which), color) || changed;
    }
    return changed;
  });
}

bool SceneEditor::setAllShininess(Face face, float shininess) {
  if (!finite(shininess)) return false;
  const float v = clampShininess(shininess);
  return change("objects[*].shininess", [&](EditableState& s) {
    bool changed = false;
    for (Object& o : s.scene.objects) {
      if (face == Face::Back && !o.back && same(o.front.shininess, v)) continue;
      changed = assign(materialFor(o, face).shininess, v) || changed;
    }
    return changed;
  });
}

namespace {
std::string objectListKey(const std::vector<int>& front, const std::vector<int>& back,
                          const char* what) {
  std::string key = "objects[";
  for (int k : front) key += std::to_string(k) + ",";
  key += "|";
  for (int k : back) key += std::to_string(k) + ",";
  return key + "]." + what;
}
}  // namespace

bool SceneEditor::setMaterialColorOf(const std::vector<int>& front, const std::vector<int>& back,
                                     MaterialColor which, const glm::vec4& color) {
  if (!finite(color)) return false;
  for (int k : front)
    if (!validObject(k)) return false;
  for (int k : back)
    if (!validObject(k)) return false;
  return change(objectListKey(front, back, nameOf(which)), [&](EditableState& s) {
    bool changed = false;
    for (int k : front)
      changed = assign(colorOf(s.scene.objects[std::size_t(k)].front, which), color) || changed;
    for (int k : back) {
      Object& o = s.scene.objects[std::size_t(k)];
      if (o.back) changed = assign(colorOf(*o.back, which), color) || changed;
    }
    return changed;
  });
}

bool SceneEditor::setShininessOf(const std::vector<int>& front, const std::vector<int>& back,
                                 float shininess) {
  if (!finite(shininess)) return false;
  for (int k : front)
    if (!validObject(k)) return false;
  for (int k : back)
    if (!validObject(k)) return false;
  const float v = clampShininess(shininess);
  return change(objectListKey(front, back, "shininess"), [&](EditableState& s) {
    bool changed = false;
    for (int k : front)
      changed = assign(s.scene.objects[std::size_t(k)].front.shininess, v) || changed;
    for (int k : back) {
      Object& o = s.scene.objects[std::size_t(k)];
      if (o.back) changed = assign(o.back->shininess, v) || changed;
    }
    return changed;
  });
}

bool SceneEditor::applyPresetToAll(Face face, const MaterialPreset& preset) {
  return change(std::string("objects[*].") + preset.name, [&](EditableState& s) {
    bool changed = false;
    for (Object& o : s.scene.objects) {
      if (face == Face::Back && !o.back && o.front == preset.material) continue;
      Material& m = materialFor(o, face);
      if (m == preset.material) continue;
      m = preset.material;
      changed = true;
    }
    return changed;
  });
}

// ---- light model, shading, tessellation ------------------------------------------------------

bool SceneEditor::setModelAmbient(const glm::vec4& color) {
  if (!finite(color)) return false;
  return change("model.ambient",
                [&](EditableState& s) { return assign(s.scene.model.ambient, color); });
}
bool SceneEditor::setBackground(const glm::vec4& color) {
  if (!finite(color)) return false;
  return change("image.background",
                [&](EditableState& s) { return assign(s.scene.image.background, color); });
}
bool SceneEditor::setLocalViewer(bool on) {
  return change("model.local_viewer",
                [&](EditableState& s) { return assign(s.scene.model.localViewer, on); });
}
bool SceneEditor::setTwoSide(bool on) {
  return change("model.two_side",
                [&](EditableState& s) { return assign(s.scene.model.twoSide, on); });
}
bool SceneEditor::setColorControl(ColorControl control) {
  return change("model.color_control",
                [&](EditableState& s) { return assign(s.scene.model.colorControl, control); });
}
bool SceneEditor::setShade(Shade shade) {
  return change("render.shade",
                [&](EditableState& s) { return assign(s.scene.render.shade, shade); });
}
bool SceneEditor::setNormalize(NormalMode mode) {
  return change("render.normalize",
                [&](EditableState& s) { return assign(s.scene.render.normalize, mode); });
}

bool SceneEditor::setTessellation(int object, const MeshSpec& mesh) {
  if (!validObject(object)) return false;
  MeshSpec m = clampMesh(mesh);
  m.kind = state_.scene.objects[std::size_t(object)].mesh.kind;
  const std::size_t others =
      sceneTriangles(state_.scene) - triangleCount(state_.scene.objects[std::size_t(object)].mesh);
  if (others + triangleCount(m) > std::size_t(kMaxSceneTriangles)) return false;
  return change("objects[" + std::to_string(object) + "].mesh", [&](EditableState& s) {
    MeshSpec& have = s.scene.objects[std::size_t(object)].mesh;
    if (have == m) return false;
    have = m;
    return true;
  });
}

bool SceneEditor::setAllTessellation(const MeshSpec& mesh) {
  const MeshSpec m = clampMesh(mesh);
  Scene trial = state_.scene;
  for (Object& o : trial.objects)
    if (o.mesh.kind == m.kind) o.mesh = m;
  if (sceneTriangles(trial) > std::size_t(kMaxSceneTriangles)) return false;
  return change("objects[*].mesh", [&](EditableState& s) {
    bool changed = false;
    for (Object& o : s.scene.objects) {
      if (o.mesh.kind != m.kind || o.mesh == m) continue;
      o.mesh = m;
      changed = true;
    }
    return changed;
  });
}

// ---- camera ----------------------------------------------------------------------------------

glm::mat4 SceneEditor::eyeFromWorld() const { return viewMatrix(state_.scene.camera); }

void SceneEditor::orbit(float azimuthDegrees, float elevationDegrees) {
  Camera& c = state_.scene.camera;
  const glm::vec3 up = glm::normalize(c.up);
  glm::vec3 offset = c.eye - c.center;
  const float distance = glm::length(offset);
  if (!(distance > 0.0f)) return;
  // About the up axis, then about the camera's right axis; never over a pole (the view
  // would flip: gluLookAt needs up not parallel to the view direction).
  offset = glm::vec3(glm::rotate(glm::mat4(1.0f), glm::radians(-azimuthDegrees), up) *
                     glm::vec4(offset, 0.0f));
  const float polar = std::acos(std::clamp(glm::dot(offset / distance, up), -1.0f, 1.0f));
  const float wanted =
      std::clamp(polar - glm::radians(elevationDegrees), glm::radians(2.0f), glm::radians(178.0f));
  const glm::vec3 right = glm::cross(up, offset);
  if (glm::length(right) > 0.0f) {
    offset = glm::vec3(glm::rotate(glm::mat4(1.0f), wanted - polar, glm::normalize(right)) *
                       glm::vec4(offset, 0.0f));
  }
  const glm::vec3 eye = c.center + offset;
  if (!finite(eye)) return;
  c.eye = eye;
  lastChange_ = "camera";
  rebuild();
}

void SceneEditor::zoom(float factor) {
  if (!(factor > 0.0f) || !finite(factor)) return;
  Camera& c = state_.scene.camera;
  if (c.projection == Projection::Ortho) {
    const glm::vec2 mid((c.ortho[0] + c.ortho[1]) * 0.5f, (c.ortho[2] + c.ortho[3]) * 0.5f);
    const glm::vec4 o((c.ortho[0] - mid.x) / factor + mid.x, (c.ortho[1] - mid.x) / factor + mid.x,
                      (c.ortho[2] - mid.y) / factor + mid.y, (c.ortho[3] - mid.y) / factor + mid.y);
    if (!finite(o) || !(o[0] < o[1]) || !(o[2] < o[3])) return;
    c.ortho = o;
  } else {
    const glm::vec3 offset = c.eye - c.center;
    const float distance = glm::length(offset);
    // Stay between the clip planes' reach: closer than near clips everything in front.
    const float wanted = std::clamp(distance / factor, c.zNear * 1.5f, c.zFar * 0.9f);
    if (!(distance > 0.0f) || !finite(wanted)) return;
    c.eye = c.center + offset * (wanted / distance);
  }
  lastChange_ = "camera";
  rebuild();
}

void SceneEditor::resetCamera() {
  state_.scene.camera = loadedCamera_;
  lastChange_ = "camera reset";
  rebuild();
}

}  // namespace lightlab::scene
