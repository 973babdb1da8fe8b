// Seeded random lighting setups for the property tests of the reference (reference_random_test,
// reference_bound_test; reference_fast_test and reference_models_test draw with its Random):
// lights of every kind (directional, positional, spot, attenuated),
// materials, colours now and then outside [0, 1] (GL accepts any), and the light-model flags,
// drawn from std::mt19937 so that a seed gives the same setups on every machine.
#pragma once

#include "reference/lighting.h"
#include "reference/lighting_setup.h"

#include <cmath>
#include <cstdint>
#include <random>

namespace lightlab::reference::test_support {

class Random {
 public:
  explicit Random(std::uint32_t seed) : g_(seed) {}
  float uniform(float a, float b) { return std::uniform_real_distribution<float>(a, b)(g_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(g_); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g_); }
  glm::vec3 unit() {
    for (;;) {
      const glm::dvec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      if (len > 0.1 && len <= 1.0) return glm::vec3(v / len);
    }
  }
  glm::vec4 color() { return color(0.0f, 1.0f); }
  glm::vec4 color(float lo, float hi) {
    // Mostly in [lo, hi]; now and then outside [0, 1] (GL accepts any light or material colour).
    const bool wild = chance(0.1);
    auto c = [&] { return wild ? uniform(-0.2f, 1.3f) : uniform(lo, hi); };
    return glm::vec4(c(), c(), c(), uniform(0.0f, 1.0f));
  }

 private:
  std::mt19937 g_;
};

LightEye<float> randomLight(Random& r) {
  LightEye<float> l;
  const bool positional = r.chance(0.6);
  const bool spot = r.chance(0.4);
  if (positional) {
    const float w = r.chance(0.2) ? (r.chance(0.5) ? 0.5f : 2.0f) : 1.0f;
    l.position = glm::vec4(r.uniform(-10, 10), r.uniform(-10, 10), r.uniform(-10, 10), w);
  } else {
    l.position = glm::vec4(r.unit() * r.uniform(0.5f, 3.0f), 0.0f);
  }
  l.ambient = r.color(0.0f, 0.3f);
  l.diffuse = r.color(0.0f, 1.0f);
  l.specular = r.color(0.0f, 1.0f);
  if (spot) {
    l.spotCutoff = r.uniform(1.0f, 90.0f);
    l.spotExponent = r.chance(0.2) ? 0.0f : r.uniform(0.0f, 128.0f);
    // Aim near the points so that the cone edge crosses them.
    const glm::vec3 target(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-15, -1));
    const glm::vec3 from =
        positional ? glm::vec3(l.position) / l.position.w : -glm::vec3(l.position);
    glm::vec3 d = positional ? target - from : from;
    d = glm::normalize(d) + 0.3f * r.unit();
    l.spotDirection = d * r.uniform(0.5f, 2.0f);
  }
  l.spotCosCutoff = spotCosCutoff<float>(l.spotCutoff);
  if (positional && r.chance(0.6))
    l.attenuation = glm::vec3(r.uniform(0.05f, 2.0f), r.uniform(0.0f, 1.0f), r.uniform(0.0f, 0.5f));
  return l;
}

MaterialT<float> randomMaterial(Random& r) {
  MaterialT<float> m;
  m.ambient = r.color(0.0f, 1.0f);
  m.diffuse = r.color(0.0f, 1.0f);
  m.specular = r.chance(0.2) ? glm::vec4(0, 0, 0, 1) : r.color(0.0f, 1.0f);
  m.emission = r.color(0.0f, 0.3f);
  m.shininess = r.chance(0.2) ? 0.0f : r.uniform(0.0f, 128.0f);
  return m;
}

LightingSetup<float> randomSetup(Random& r) {
  LightingSetup<float> s;
  s.key.localViewer = r.chance(0.5);
  s.key.twoSide = r.chance(0.5);
  s.key.separateSpecular = r.chance(0.5);
  const int n = r.integer(1, scene::kMaxLights);
  for (int i = 0; i < n; ++i) s.lights.push_back(randomLight(r));
  s.front = randomMaterial(r);
  s.back = r.chance(0.5) ? s.front : randomMaterial(r);
  s.sceneAmbient = r.color(0.0f, 0.5f);
  refreshKey(s);
  return s;
}

}  // namespace lightlab::reference::test_support
