// Scene editing, without any GL, GLFW or ImGui: the scene's lights, materials, light model,
// shading and tessellation, each edit clamped to the range GL accepts (scene/ranges.h: a value
// GL would refuse with GL_INVALID_VALUE cannot be entered), with undo and redo. The window's
// widgets (app/window) and the tests drive the same functions; scene/write.h saves the result.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lightlab::scene {

struct MaterialPreset;

enum class LightColor { Ambient, Diffuse, Specular };
enum class MaterialColor { Ambient, Diffuse, Specular, Emission };
enum class Face { Front, Back };

// The document: the scene as loaded, plus all eight GL lights (GL_LIGHT0…7) with their values
// kept while a light is switched off, so switching it on again restores it.
struct EditableState {
  Scene scene;  // scene.lights is not used: see lights and lightOn
  std::array<Light, kMaxLights> lights;
  std::array<bool, kMaxLights> lightOn{};
};

class SceneEditor {
 public:
  explicit SceneEditor(const Scene& scene);

  const EditableState& state() const { return state_; }
  // The scene as GL and the reference draw it: lights 0…n−1 up to the last one on, each
  // object's lights restricted to those on. With every light of the file on and nothing
  // edited it equals the loaded scene (the same trace as `lightlab trace`).
  const Scene& scene() const { return effective_; }
  // Changes on every edit, undo, redo, camera move or reload: re-render when it changes.
  std::uint64_t revision() const { return revision_; }
  // What the last change was ("lights[0].diffuse"), for the status line.
  const std::string& lastChange() const { return lastChange_; }

  // Lights. Each returns whether the state changed (false: out of range, refused or equal).
  bool setLightOn(int light, bool on);
  bool setDirectional(int light, bool directional);  // w = 0, or w = 1 keeping x, y, z
  bool setLightPosition(int light, const glm::vec4& position);
  // The light dragged on the picture: turned about the camera's centre (a directional light's
  // direction about the origin), left-right about the view's up axis, up-down about its right
  // axis. Its distance to the centre is kept.
  bool turnLight(int light, float yawDegrees, float pitchDegrees);
  // Eye-fixed lights move with the camera, world-fixed ones stay in the scene. The position
  // and spot direction are converted with the current view so the light does not jump.
  bool setLightSpace(int light, LightSpace space);
  bool setLightColor(int light, LightColor which, const glm::vec4& color);
  bool setSpotDirection(int light, const glm::vec3& direction);  // non-zero
  bool setSpotExponent(int light, float exponent);               // clamped to [0, 128]
  // Clamped to [0, 90]; above 90 it becomes 180, "no spot" (GL accepts nothing between).
  bool setSpotCutoff(int light, float cutoff);
  bool setAttenuation(int light, const glm::vec3& k);  // each ≥ 0, not all 0

  // Materials. The back face has its own material only once separate (two-sided lighting).
  bool setSeparateBack(int object, bool separate);
  bool setMaterialColor(int object, Face face, MaterialColor which, const glm::vec4& color);
  bool setShininess(int object, Face face, float shininess);  // clamped to [0, 128]
  bool applyPreset(int object, Face face, const MaterialPreset& preset);
  // For every object at once (the gallery's grids): the same edit on each.
  bool setAllMaterialColor(Face face, MaterialColor which, const glm::vec4& color);
  bool setAllShininess(Face face, float shininess);
  bool applyPresetToAll(Face face, const MaterialPreset& preset);
  // One GL material call's value (the window's call listing): the front material of the
  // objects in `front` and the back material of those in `back` — the objects drawn while that
  // call's value is GL's — get `color` (shininess), as one undo step. A back material only
  // where an object has its own (without one, its front material lights its back faces).
  bool setMaterialColorOf(const std::vector<int>& front, const std::vector<int>& back,
                          MaterialColor which, const glm::vec4& color);
  bool setShininessOf(const std::vector<int>& front, const std::vector<int>& back,
                      float shininess);  // clamped to [0, 128]

  // Light model, shading, tessellation.
  bool setModelAmbient(const glm::vec4& color);
  bool setBackground(const glm::vec4& color);  // glClearColor
  bool setLocalViewer(bool on);
  bool setTwoSide(bool on);
  bool setColorControl(ColorControl control);
  bool setShade(Shade shade);
  bool setNormalize(NormalMode mode);
  // Clamped to the loader's ranges (slices ≥ 3…, ≤ 4096) and to the scene's triangle limit.
  bool setTessellation(int object, const MeshSpec& mesh);
  bool setAllTessellation(const MeshSpec& mesh);  // objects of the same mesh kind

  // Camera (not an undoable edit; reset restores the loaded camera). Angles in degrees.
  void orbit(float azimuthDegrees, float elevationDegrees);
  void zoom(float factor);  // > 1 moves closer (perspective) or narrows the view (ortho)
  void resetCamera();
  glm::mat4 eyeFromWorld() const;  // gluLookAt of the current camera

  // Undo and redo. Consecutive edits of the same value (a slider being dragged) are one
  // step until endGesture() — the window calls it whenever no widget is active.
  void endGesture() { gestureKey_.clear(); }
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  bool undo();
  bool redo();
  std::size_t undoDepth() const { return undo_.size(); }

  // A new version of the file (reload): an undoable step; the camera becomes the file's.
  void replaceScene(const Scene& scene);

 private:
  // Runs `edit` on a copy of the state; if the result differs, records an undo step (merged
  // with the previous one when `key` continues the current gesture) and applies it.
  template <class Edit>
  bool change(const std::string& key, Edit&& edit);
  bool validLight(int light) const { return light >= 0 && light < kMaxLights; }
  bool validObject(int object) const {
    return object >= 0 && std::size_t(object) < state_.scene.objects.size();
  }
  void rebuild();

  EditableState state_;
  Camera loadedCamera_;
  Scene effective_;
  std::uint64_t revision_ = 1;
  std::string lastChange_;
  std::string gestureKey_;
  std::vector<EditableState> undo_, redo_;
};

// glm::lookAt as gluLookAt computes it, in float.
glm::mat4 viewMatrix(const Camera& camera);

// Whether two lights hold the same values (bitwise floats).
bool sameLight(const Light& a, const Light& b);

}  // namespace lightlab::scene
