// The lighting state of one object as GL holds it once glLight*, glMaterial* and glLightModel*
// have run: lights in eye space (transformed at glLightfv time, in float, as Mesa does), only
// the lights the object has on, in GL order. Input of the lighting equation (lighting.h).
#pragma once

#include "scene/prepared.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace lightlab::reference {

template <class T>
struct LightEye {
  // Eye space, as GL stores it: transformed by the modelview current at glLightfv time
  // (OpenGL 2.1 §2.14.1, p. 64: "the position is transformed by the model-view matrix").
  glm::vec<4, T> position{T(0), T(0), T(1), T(0)};
  glm::vec<3, T> spotDirection{T(0), T(0), T(-1)};  // eye space (upper 3×3), not normalized
  glm::vec<4, T> ambient{T(0), T(0), T(0), T(1)};
  glm::vec<4, T> diffuse{T(0), T(0), T(0), T(1)};
  glm::vec<4, T> specular{T(0), T(0), T(0), T(1)};
  T spotExponent{T(0)};
  T spotCutoff{T(180)};                          // degrees; 180: no spot
  T spotCosCutoff{T(-1)};                        // cos(spotCutoff), see spotCosCutoff() below
  glm::vec<3, T> attenuation{T(1), T(0), T(0)};  // k0, k1, k2
};

template <class T>
struct MaterialT {
  glm::vec<4, T> ambient{T(0.2f), T(0.2f), T(0.2f), T(1)};
  glm::vec<4, T> diffuse{T(0.8f), T(0.8f), T(0.8f), T(1)};
  glm::vec<4, T> specular{T(0), T(0), T(0), T(1)};
  glm::vec<4, T> emission{T(0), T(0), T(0), T(1)};
  T shininess{T(0)};
};

template <class T>
struct LightingSetup {
  // Global switches and, for the enabled entries of key.lights in index order, each light's
  // kind. Entry j of `lights` is the j-th enabled entry of key.lights.
  scene::LightingKey key;
  std::vector<LightEye<T>> lights;  // enabled lights only, in order (GL_LIGHT0 first)
  MaterialT<T> front, back;
  glm::vec<4, T> sceneAmbient{T(0.2f), T(0.2f), T(0.2f), T(1)};  // a_cs
};

// cos(cutoff) as the equation's spot test uses it. For float exactly Mesa's
// `_CosCutoff = cosf(cutoff * M_PI / 180.0)` (the angle rounded to float, then cosf), clamped
// to 0 below (light.c); for wider T the cosine in long double, 0 at and beyond 90° (cos ≥ 0 on
// [0°, 90°]; the clamp only removes the rounding of cos(90°)).
template <class T>
T spotCosCutoff(float cutoffDegrees);
template <>
float spotCosCutoff<float>(float cutoffDegrees);
long double spotCosCutoffLongDouble(float cutoffDegrees);
template <class T>
T spotCosCutoff(float cutoffDegrees) {
  return static_cast<T>(spotCosCutoffLongDouble(cutoffDegrees));
}

// Mesa's glLightfv transforms, in float: TRANSFORM_POINT (GL_POSITION) and TRANSFORM_DIRECTION
// (GL_SPOT_DIRECTION, upper 3×3 of the same matrix), each row summed left to right.
glm::vec4 transformPointLikeMesa(const glm::mat4& m, const glm::vec4& p);
glm::vec3 transformDirectionLikeMesa(const glm::mat4& m, const glm::vec3& d);

// The light as GL stores it after glLightfv with `eyeFromLightSpace` current (identity for
// space = eye, eyeFromWorld for space = world); float, with Mesa's float spotCosCutoff.
LightEye<float> lightToEye(const scene::Light& light, const glm::mat4& eyeFromLightSpace);

// The GL light indices on while object `objectIndex` is drawn, ascending (GL's order).
std::vector<int> enabledLights(const scene::Scene& scene, std::size_t objectIndex);

// The per-light key bits exactly as Mesa's make_state_key derives them from the stored state:
// positional iff w != 0, spot iff cutoff != 180, attenuated iff positional and k != (1, 0, 0).
template <class T>
scene::LightKey lightKeyOf(const LightEye<T>& light) {
  scene::LightKey k;
  k.enabled = true;
  k.positional = light.position.w != T(0);
  k.spot = light.spotCutoff != T(180);
  k.attenuated = k.positional && (light.attenuation.x != T(1) || light.attenuation.y != T(0) ||
                                  light.attenuation.z != T(0));
  return k;
}

// For setups built by hand (tests, probes): rewrites key.lights and key.lightCount from
// setup.lights (entries 0…n−1) and key.specular from the products the setup can form; keeps
// localViewer, twoSide, separateSpecular, normalize, rescale.
template <class T>
void refreshKey(LightingSetup<T>& setup);

template <class T>
LightEye<T> convertLight(const LightEye<float>& f) {
  LightEye<T> l;
  l.position = glm::vec<4, T>(T(f.position.x), T(f.position.y), T(f.position.z), T(f.position.w));
  l.spotDirection =
      glm::vec<3, T>(T(f.spotDirection.x), T(f.spotDirection.y), T(f.spotDirection.z));
  l.ambient = glm::vec<4, T>(T(f.ambient.x), T(f.ambient.y), T(f.ambient.z), T(f.ambient.w));
  l.diffuse = glm::vec<4, T>(T(f.diffuse.x), T(f.diffuse.y), T(f.diffuse.z), T(f.diffuse.w));
  l.specular = glm::vec<4, T>(T(f.specular.x), T(f.specular.y), T(f.specular.z), T(f.specular.w));
  l.spotExponent = T(f.spotExponent);
  l.spotCutoff = T(f.spotCutoff);
  l.spotCosCutoff = spotCosCutoff<T>(f.spotCutoff);
  l.attenuation = glm::vec<3, T>(T(f.attenuation.x), T(f.attenuation.y), T(f.attenuation.z));
  return l;
}

template <class T>
MaterialT<T> convertMaterial(const scene::Material& m) {
  auto v4 = [](const glm::vec4& c) { return glm::vec<4, T>(T(c.x), T(c.y), T(c.z), T(c.w)); };
  MaterialT<T> r;
  r.ambient = v4(m.ambient);
  r.diffuse = v4(m.diffuse);
  r.specular = v4(m.specular);
  r.emission = v4(m.emission);
  r.shininess = T(m.shininess);
  return r;
}

// Builds the setup for one object: lights transformed to eye space exactly as GL does at
// glLightfv time (position by the modelview current then — identity for space = eye,
// eyeFromWorld for space = world — in float, as Mesa does; spot direction by the upper 3×3),
// the object's enabled lights only, its materials (back = front unless given), the key of
// scene.key(objectIndex). Every value is the float GL holds, converted to T exactly.
template <class T>
LightingSetup<T> makeSetup(const scene::Scene& scene, const scene::PreparedScene& prepared,
                           std::size_t objectIndex) {
  LightingSetup<T> s;
  s.key = scene.key(objectIndex);
  const glm::mat4 identity(1.0f);
  for (int index : enabledLights(scene, objectIndex)) {
    const scene::Light& light = scene.lights[static_cast<std::size_t>(index)];
    const glm::mat4& m = light.space == scene::LightSpace::World ? prepared.eyeFromWorld : identity;
    s.lights.push_back(convertLight<T>(lightToEye(light, m)));
  }
  const scene::Object& object = scene.objects.at(objectIndex);
  s.front = convertMaterial<T>(object.front);
  s.back = convertMaterial<T>(object.back.value_or(object.front));
  const glm::vec4& a = scene.model.ambient;
  s.sceneAmbient = glm::vec<4, T>(T(a.x), T(a.y), T(a.z), T(a.w));
  return s;
}

template <class T>
void refreshKey(LightingSetup<T>& setup) {
  for (auto& k : setup.key.lights) k = scene::LightKey{};
  bool lightSpecular = false;
  for (std::size_t i = 0; i < setup.lights.size() && i < setup.key.lights.size(); ++i) {
    setup.key.lights[i] = lightKeyOf(setup.lights[i]);
    const auto& s = setup.lights[i].specular;
    lightSpecular = lightSpecular || s.x != T(0) || s.y != T(0) || s.z != T(0);
  }
  setup.key.lightCount = static_cast<int>(setup.lights.size());
  auto nonZero = [](const glm::vec<4, T>& c) { return c.x != T(0) || c.y != T(0) || c.z != T(0); };
  const bool materialSpecular =
      nonZero(setup.front.specular) || (setup.key.twoSide && nonZero(setup.back.specular));
  setup.key.specular = lightSpecular && materialSpecular;
}

}  // namespace lightlab::reference
