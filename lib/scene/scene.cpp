#include "scene/scene.h"

#include <algorithm>

namespace lightlab::scene {

namespace {

bool rgbNonZero(const glm::vec4& c) { return c.r != 0.0f || c.g != 0.0f || c.b != 0.0f; }

// Whether light `index` is on while object `object` is drawn.
bool lightOn(const Object& object, int index) {
  if (!object.lights) return true;
  for (int i : *object.lights) {
    if (i == index) return true;
  }
  return false;
}

// The bits that do not depend on the object: light model and normal handling.
LightingKey sceneWideBits(const Scene& scene) {
  LightingKey key;
  key.localViewer = scene.model.localViewer;
  key.twoSide = scene.model.twoSide;
  key.separateSpecular = scene.model.colorControl == ColorControl::SeparateSpecular;
  key.normalize = scene.render.normalize == NormalMode::Normalize;
  key.rescale = scene.render.normalize == NormalMode::Rescale;
  return key;
}

}  // namespace

Light defaultLight(int index) {
  Light light;
  if (index == 0) {  // Table 2.10: GL_LIGHT0's diffuse and specular are (1,1,1,1)
    light.diffuse = glm::vec4(1.0f);
    light.specular = glm::vec4(1.0f);
  }
  return light;
}

LightingKey Scene::key(std::size_t objectIndex) const {
  LightingKey result = sceneWideBits(*this);
  if (objectIndex >= objects.size()) return result;
  const Object& object = objects[objectIndex];
  bool lightSpecular = false;
  const int count = static_cast<int>(std::min<std::size_t>(lights.size(), kMaxLights));
  for (int i = 0; i < count; ++i) {
    if (!lightOn(object, i)) continue;
    const Light& light = lights[static_cast<std::size_t>(i)];
    result.lights[static_cast<std::size_t>(i)] =
        lightKey(light.position.w, light.spotCutoff, light.attenuation);
    ++result.lightCount;
    lightSpecular = lightSpecular || rgbNonZero(light.specular);
  }
  // The back material is read only with two-sided lighting (§2.14.1); otherwise the front
  // lights back faces too.
  const bool materialSpecular = rgbNonZero(object.front.specular) ||
                                (model.twoSide && object.back && rgbNonZero(object.back->specular));
  result.specular = lightSpecular && materialSpecular;
  return result;
}

LightingKey Scene::key() const {
  LightingKey result = sceneWideBits(*this);
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const LightingKey one = key(o);
    for (std::size_t i = 0; i < result.lights.size(); ++i) {
      LightKey& k = result.lights[i];
      const LightKey& u = one.lights[i];
      k.enabled = k.enabled || u.enabled;
      k.positional = k.positional || u.positional;
      k.spot = k.spot || u.spot;
      k.attenuated = k.attenuated || u.attenuated;
    }
    result.specular = result.specular || one.specular;
  }
  result.lightCount = 0;
  for (const LightKey& k : result.lights) result.lightCount += k.enabled ? 1 : 0;
  return result;
}

}  // namespace lightlab::scene
