#include "reference/lighting_setup.h"

#include <algorithm>
#include <cmath>

namespace lightlab::reference {

template <>
float spotCosCutoff<float>(float cutoffDegrees) {
  // Mesa 22.3 light.c, GL_SPOT_CUTOFF: the double angle is passed to cosf (so rounded to float
  // first), and a negative cosine (cutoff 180, or cosf(float(pi/2)) = -4.37e-8) becomes 0.
  constexpr double kPi = 3.14159265358979323846;
  float c = std::cos(static_cast<float>(static_cast<double>(cutoffDegrees) * kPi / 180.0));
  if (c < 0.0f) c = 0.0f;
  return c;
}

long double spotCosCutoffLongDouble(float cutoffDegrees) {
  constexpr long double kPi = 3.141592653589793238462643383279502884L;
  return exactSpotCosCutoff(cutoffDegrees, kPi, [](long double x) { return std::cos(x); });
}

glm::vec4 transformPointLikeMesa(const glm::mat4& m, const glm::vec4& p) {
  // TRANSFORM_POINT(Q, M, P): Q[r] = M[r]*P[0] + M[r+4]*P[1] + M[r+8]*P[2] + M[r+12]*P[3],
  // column-major M (glm m[column][row]), evaluated left to right in float.
  glm::vec4 q;
  for (int r = 0; r < 4; ++r) {
    float s = m[0][r] * p.x;
    s = s + m[1][r] * p.y;
    s = s + m[2][r] * p.z;
    s = s + m[3][r] * p.w;
    q[r] = s;
  }
  return q;
}

glm::vec3 transformDirectionLikeMesa(const glm::mat4& m, const glm::vec3& d) {
  // TRANSFORM_DIRECTION(TO, DIR, MAT): TO[r] = DIR[0]*MAT[r] + DIR[1]*MAT[r+4] + DIR[2]*MAT[r+8].
  glm::vec3 q;
  for (int r = 0; r < 3; ++r) {
    float s = d.x * m[0][r];
    s = s + d.y * m[1][r];
    s = s + d.z * m[2][r];
    q[r] = s;
  }
  return q;
}

LightEye<float> lightToEye(const scene::Light& light, const glm::mat4& eyeFromLightSpace) {
  LightEye<float> l;
  l.position = transformPointLikeMesa(eyeFromLightSpace, light.position);
  l.spotDirection = transformDirectionLikeMesa(eyeFromLightSpace, light.spotDirection);
  l.ambient = light.ambient;
  l.diffuse = light.diffuse;
  l.specular = light.specular;
  l.spotExponent = light.spotExponent;
  l.spotCutoff = light.spotCutoff;
  l.spotCosCutoff = spotCosCutoff<float>(light.spotCutoff);
  l.attenuation = light.attenuation;
  return l;
}

namespace {
MaterialT<float> materialOf(const scene::Material& m) {
  MaterialT<float> r;
  r.ambient = m.ambient;
  r.diffuse = m.diffuse;
  r.specular = m.specular;
  r.emission = m.emission;
  r.shininess = m.shininess;
  return r;
}
}  // namespace

LightingSetup<float> makeFloatSetup(const scene::Scene& scene, const scene::PreparedScene& prepared,
                                    std::size_t objectIndex) {
  LightingSetup<float> s;
  s.key = scene.key(objectIndex);
  const glm::mat4 identity(1.0f);
  for (int index : enabledLights(scene, objectIndex)) {
    const scene::Light& light = scene.lights[static_cast<std::size_t>(index)];
    const glm::mat4& m = light.space == scene::LightSpace::World ? prepared.eyeFromWorld : identity;
    s.lights.push_back(lightToEye(light, m));
  }
  const scene::Object& object = scene.objects.at(objectIndex);
  s.front = materialOf(object.front);
  s.back = materialOf(object.back.value_or(object.front));
  s.sceneAmbient = scene.model.ambient;
  return s;
}

std::vector<int> enabledLights(const scene::Scene& scene, std::size_t objectIndex) {
  const int count = static_cast<int>(std::min<std::size_t>(scene.lights.size(), scene::kMaxLights));
  std::vector<int> on;
  const scene::Object& object = scene.objects.at(objectIndex);
  if (!object.lights) {
    for (int i = 0; i < count; ++i) on.push_back(i);
    return on;
  }
  for (int i : *object.lights)
    if (i >= 0 && i < count) on.push_back(i);
  std::sort(on.begin(), on.end());  // GL lights in index order, whatever order the file lists
  on.erase(std::unique(on.begin(), on.end()), on.end());
  return on;
}

}  // namespace lightlab::reference
