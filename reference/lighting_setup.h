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
// The wider T's rule, written once for long double (lighting_setup.cpp) and __float128
// (quad.cpp): the cosine of the angle in T, exactly 0 at 90° (cos ≥ 0 on [0°, 90°]; the clamp
// only removes the rounding of cos(90°)).
template <class T, class Cos>
T exactSpotCosCutoff(float cutoffDegrees, T pi, Cos cos) {
  if (cutoffDegrees == 90.0f) return T(0);  // cos(90°) = 0 exactly (§2.14.1 spot test)
  T c = cos(T(cutoffDegrees) * pi / T(180));
  if (cutoffDegrees <= 90.0f && c < T(0)) c = T(0);
  return c;
}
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

// The per-light key bits of one eye-space light, by the scene's one rule (scene::lightKey).
// makeSetup takes the key from Scene::key; this serves setups built by hand (refreshKey) and
// the generic path's run-time decision from the values.
template <class T>
scene::LightKey lightKeyOf(const LightEye<T>& light) {
  return scene::lightKey(light.position.w, light.spotCutoff, light.attenuation);
}

// For setups built by hand (tests, probes), which have no scene to take the key from: rewrites
// key.lights and key.lightCount from setup.lights (entries 0…n−1, scene::lightKey) and
// key.specular from the products the setup can form, as Scene::key does; keeps localViewer,
// twoSide, separateSpecular, normalize, rescale.
template <class T>
void refreshKey(LightingSetup<T>& setup);

// The one conversion of a setup, value by value: every scalar of `first` (each light's, each
// material's, the scene ambient), with the scalar in the same place of each of `more`, becomes
// perValue(first's, more's...) of type To. The key is first's; `more` must describe the same
// scene (same key, same number of lights: more's lights are read with at()). A value-by-value
// map knows nothing of what a value means: a constant that the target forms differently (cos of
// the cutoff) is set again by the caller.
template <class To, class F, class From, class... More>
LightingSetup<To> convertSetup(F&& perValue, const LightingSetup<From>& first,
                               const LightingSetup<More>&... more);

// The setup GL holds (every value a float) widened exactly to T; cos(cutoff) is recomputed in T
// (spotCosCutoff<T>), the one constant the float path forms differently (Mesa's cosf).
template <class T>
LightingSetup<T> widenSetup(const LightingSetup<float>& f);
template <class T>
LightEye<T> convertLight(const LightEye<float>& f);  // one light, as widenSetup widens it

// The setup of one object in float, as GL holds it: lights transformed to eye space exactly as
// GL does at glLightfv time (position by the modelview current then — identity for space = eye,
// eyeFromWorld for space = world — in float, as Mesa does; spot direction by the upper 3×3),
// the object's enabled lights only, its materials (back = front unless given), the key of
// scene.key(objectIndex).
LightingSetup<float> makeFloatSetup(const scene::Scene& scene, const scene::PreparedScene& prepared,
                                    std::size_t objectIndex);

// makeFloatSetup widened to T: every value is the float GL holds, converted to T exactly.
template <class T>
LightingSetup<T> makeSetup(const scene::Scene& scene, const scene::PreparedScene& prepared,
                           std::size_t objectIndex) {
  return widenSetup<T>(makeFloatSetup(scene, prepared, objectIndex));
}

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace setup_detail {
template <class To, int N, class F, class... From>
glm::vec<N, To> each(F& f, const glm::vec<N, From>&... v) {
  glm::vec<N, To> r;
  for (int i = 0; i < N; ++i) r[i] = f(v[i]...);
  return r;
}
template <class To, class F, class... From>
LightEye<To> light(F& f, const LightEye<From>&... l) {
  LightEye<To> r;
  r.position = each<To>(f, l.position...);
  r.spotDirection = each<To>(f, l.spotDirection...);
  r.ambient = each<To>(f, l.ambient...);
  r.diffuse = each<To>(f, l.diffuse...);
  r.specular = each<To>(f, l.specular...);
  r.spotExponent = f(l.spotExponent...);
  r.spotCutoff = f(l.spotCutoff...);
  r.spotCosCutoff = f(l.spotCosCutoff...);
  r.attenuation = each<To>(f, l.attenuation...);
  return r;
}
template <class To, class F, class... From>
MaterialT<To> material(F& f, const MaterialT<From>&... m) {
  MaterialT<To> r;
  r.ambient = each<To>(f, m.ambient...);
  r.diffuse = each<To>(f, m.diffuse...);
  r.specular = each<To>(f, m.specular...);
  r.emission = each<To>(f, m.emission...);
  r.shininess = f(m.shininess...);
  return r;
}
template <class T>
struct Widen {
  T operator()(float x) const { return T(x); }
};
}  // namespace setup_detail

template <class To, class F, class From, class... More>
LightingSetup<To> convertSetup(F&& perValue, const LightingSetup<From>& first,
                               const LightingSetup<More>&... more) {
  LightingSetup<To> s;
  s.key = first.key;
  for (std::size_t i = 0; i < first.lights.size(); ++i)
    s.lights.push_back(setup_detail::light<To>(perValue, first.lights[i], more.lights.at(i)...));
  s.front = setup_detail::material<To>(perValue, first.front, more.front...);
  s.back = setup_detail::material<To>(perValue, first.back, more.back...);
  s.sceneAmbient = setup_detail::each<To>(perValue, first.sceneAmbient, more.sceneAmbient...);
  return s;
}

template <class T>
LightEye<T> convertLight(const LightEye<float>& f) {
  setup_detail::Widen<T> widen;
  LightEye<T> l = setup_detail::light<T>(widen, f);
  l.spotCosCutoff = spotCosCutoff<T>(f.spotCutoff);
  return l;
}

template <class T>
LightingSetup<T> widenSetup(const LightingSetup<float>& f) {
  LightingSetup<T> s = convertSetup<T>(setup_detail::Widen<T>{}, f);
  for (std::size_t i = 0; i < s.lights.size(); ++i)
    s.lights[i].spotCosCutoff = spotCosCutoff<T>(f.lights[i].spotCutoff);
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
