// LightingKey: only the bits a scene needs, per object and for the whole scene.
#include "scene/scene.h"

#include <gtest/gtest.h>

namespace lightlab::scene {
namespace {

Light positional(glm::vec3 at) {
  Light l = defaultLight(0);
  l.position = glm::vec4(at, 1.0f);
  return l;
}

TEST(SceneKey, DefaultLightsFollowTable210) {
  const Light l0 = defaultLight(0);
  EXPECT_EQ(l0.diffuse, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(l0.specular, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(l0.ambient, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(l0.position, glm::vec4(0, 0, 1, 0));
  for (int i = 1; i < kMaxLights; ++i) {
    const Light l = defaultLight(i);
    EXPECT_EQ(l.diffuse, glm::vec4(0, 0, 0, 1)) << i;
    EXPECT_EQ(l.specular, glm::vec4(0, 0, 0, 1)) << i;
    EXPECT_TRUE(l.isDirectional());
    EXPECT_FALSE(l.isSpot());
    EXPECT_FALSE(l.isAttenuated());
  }
}

TEST(SceneKey, EmptySceneNeedsNothing) {
  const Scene s;
  EXPECT_EQ(s.key(), LightingKey{});
  EXPECT_EQ(s.key(0), LightingKey{});  // out of range: no object, no lights
}

TEST(SceneKey, PerLightBits) {
  Scene s;
  s.lights.push_back(defaultLight(0));  // directional
  Light spot = positional({0, 0, 3});
  spot.spotCutoff = 30.0f;
  s.lights.push_back(spot);
  Light attenuated = positional({1, 0, 0});
  attenuated.attenuation = glm::vec3(1.0f, 0.5f, 0.0f);
  s.lights.push_back(attenuated);
  Light directionalAttenuation = defaultLight(3);
  directionalAttenuation.attenuation = glm::vec3(2.0f, 0.0f, 0.0f);  // ignored: w = 0
  s.lights.push_back(directionalAttenuation);
  s.objects.emplace_back();

  const LightingKey k = s.key();
  EXPECT_EQ(k.lightCount, 4);
  EXPECT_EQ(k.lights[0], (LightKey{true, false, false, false}));
  EXPECT_EQ(k.lights[1], (LightKey{true, true, true, false}));
  EXPECT_EQ(k.lights[2], (LightKey{true, true, false, true}));
  EXPECT_EQ(k.lights[3], (LightKey{true, false, false, false}));
  for (int i = 4; i < kMaxLights; ++i) EXPECT_FALSE(k.lights[static_cast<std::size_t>(i)].enabled);
  EXPECT_EQ(s.key(0), k);  // one object with every light: the same key
}

TEST(SceneKey, ObjectLightSubsetsAndTheirUnion) {
  Scene s;
  s.lights = {defaultLight(0), positional({0, 0, 2}), defaultLight(2)};
  s.lights[2].spotCutoff = 45.0f;
  Object a;
  a.lights = std::vector<int>{1};
  Object b;
  b.lights = std::vector<int>{2};
  s.objects = {a, b};

  const LightingKey ka = s.key(0);
  EXPECT_EQ(ka.lightCount, 1);
  EXPECT_FALSE(ka.lights[0].enabled);
  EXPECT_EQ(ka.lights[1], (LightKey{true, true, false, false}));
  EXPECT_FALSE(ka.lights[2].enabled);

  const LightingKey kb = s.key(1);
  EXPECT_EQ(kb.lightCount, 1);
  EXPECT_EQ(kb.lights[2], (LightKey{true, false, true, false}));

  const LightingKey all = s.key();
  EXPECT_EQ(all.lightCount, 2);  // light 0 is on for no object
  EXPECT_FALSE(all.lights[0].enabled);
  EXPECT_TRUE(all.lights[1].enabled);
  EXPECT_TRUE(all.lights[2].enabled);

  s.objects[0].lights = std::vector<int>{};  // an object lit by nothing
  EXPECT_EQ(s.key(0).lightCount, 0);
}

TEST(SceneKey, SpecularNeedsALightAndAMaterialOfTheSameObject) {
  Scene s;
  s.lights = {defaultLight(0), defaultLight(1)};  // light 0 white specular, light 1 black
  Object dull;                                    // default material: specular (0,0,0,1)
  s.objects = {dull};
  EXPECT_FALSE(s.key().specular);

  s.objects[0].front.specular = glm::vec4(0.5f, 0.0f, 0.0f, 1.0f);
  EXPECT_TRUE(s.key().specular);
  EXPECT_TRUE(s.key(0).specular);

  s.objects[0].lights = std::vector<int>{1};  // only the black-specular light: nothing to add
  EXPECT_FALSE(s.key(0).specular);
  EXPECT_FALSE(s.key().specular);

  s.objects[0].lights.reset();
  s.objects[0].front.specular = glm::vec4(0.0f, 0.0f, 0.0f, 0.7f);  // alpha is not a colour
  EXPECT_FALSE(s.key().specular);

  Material shinyBack;
  shinyBack.specular = glm::vec4(1.0f);
  s.objects[0].back = shinyBack;
  EXPECT_FALSE(s.key().specular);  // GL reads the back material only when lighting two-sided
  s.model.twoSide = true;
  EXPECT_TRUE(s.key().specular);
  s.model.twoSide = false;

  // A shiny object under no specular light, beside a dull one under it: no pair, no term.
  Scene t;
  t.lights = {defaultLight(0), defaultLight(1)};
  Object shiny;
  shiny.front.specular = glm::vec4(1.0f);
  shiny.lights = std::vector<int>{1};
  Object plain;
  plain.lights = std::vector<int>{0};
  t.objects = {shiny, plain};
  EXPECT_FALSE(t.key().specular);
  t.lights[1].specular = glm::vec4(0.0f, 0.0f, 0.2f, 1.0f);
  EXPECT_TRUE(t.key().specular);
  EXPECT_TRUE(t.key(0).specular);
  EXPECT_FALSE(t.key(1).specular);
}

TEST(SceneKey, ModelAndNormalBits) {
  Scene s;
  s.model.localViewer = true;
  s.model.twoSide = true;
  s.model.colorControl = ColorControl::SeparateSpecular;
  s.render.normalize = NormalMode::Rescale;
  s.objects.emplace_back();
  LightingKey k = s.key();
  EXPECT_TRUE(k.localViewer);
  EXPECT_TRUE(k.twoSide);
  EXPECT_TRUE(k.separateSpecular);
  EXPECT_TRUE(k.rescale);
  EXPECT_FALSE(k.normalize);
  EXPECT_EQ(s.key(0).rescale, true);
  s.render.normalize = NormalMode::Normalize;
  k = s.key();
  EXPECT_TRUE(k.normalize);
  EXPECT_FALSE(k.rescale);
  s.render.normalize = NormalMode::None;
  s.model = LightModel{};
  EXPECT_EQ(s.key(), LightingKey{});
}

}  // namespace
}  // namespace lightlab::scene
