// The window's editable state without any UI: what each edit does, that a value GL would
// refuse cannot be entered, and undo/redo.
#include "scene/edit.h"

#include "scene/load.h"
#include "scene/mesh.h"
#include "scene/presets.h"
#include "scene/write.h"
#include "window_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace lightlab::scene {
namespace {

using window::gallery;

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

TEST(SceneEditor, UneditedIsTheLoadedScene) {
  for (const char* name : {"intro-terms", "eight-lights", "spot", "two-sided", "watt-kd-ks"}) {
    SCOPED_TRACE(name);
    const scene::Scene s = gallery(name);
    SceneEditor editor(s);
    EXPECT_EQ(scene::writeScene(editor.scene()), scene::writeScene(s));
  }
}

TEST(SceneEditor, ShininessAndSpotAreClampedToGlRanges) {
  SceneEditor e(gallery("intro-terms"));
  EXPECT_TRUE(e.setShininess(0, Face::Front, 500.0f));
  EXPECT_EQ(e.scene().objects[0].front.shininess, 128.0f);
  EXPECT_TRUE(e.setShininess(0, Face::Front, -3.0f));
  EXPECT_EQ(e.scene().objects[0].front.shininess, 0.0f);
  EXPECT_FALSE(e.setShininess(0, Face::Front, kNaN));
  EXPECT_FALSE(e.setShininess(0, Face::Front, kInf));
  EXPECT_EQ(e.scene().objects[0].front.shininess, 0.0f);

  EXPECT_TRUE(e.setSpotExponent(0, 1000.0f));
  EXPECT_EQ(e.state().lights[0].spotExponent, 128.0f);
  EXPECT_TRUE(e.setSpotCutoff(0, 45.0f));
  EXPECT_EQ(e.scene().lights[0].spotCutoff, 45.0f);
  EXPECT_TRUE(e.setSpotCutoff(0, 90.5f));  // between 90 and 180 GL accepts nothing: no spot
  EXPECT_EQ(e.scene().lights[0].spotCutoff, 180.0f);
  EXPECT_TRUE(e.setSpotCutoff(0, -1.0f));
  EXPECT_EQ(e.scene().lights[0].spotCutoff, 0.0f);
  EXPECT_FALSE(e.setSpotDirection(0, glm::vec3(0.0f)));
}

TEST(SceneEditor, AttenuationIsNonNegativeAndNeverAllZero) {
  SceneEditor e(gallery("point-sources"));
  EXPECT_TRUE(e.setAttenuation(0, {-1.0f, 0.5f, 0.0f}));
  EXPECT_EQ(e.state().lights[0].attenuation, glm::vec3(0.0f, 0.5f, 0.0f));
  EXPECT_FALSE(e.setAttenuation(0, {0.0f, 0.0f, 0.0f}));
  EXPECT_FALSE(e.setAttenuation(0, {-1.0f, -1.0f, -1.0f}));
  EXPECT_EQ(e.state().lights[0].attenuation, glm::vec3(0.0f, 0.5f, 0.0f));
}

TEST(SceneEditor, TessellationStaysInTheLoadersRanges) {
  SceneEditor e(gallery("intro-terms"));
  ASSERT_EQ(e.scene().objects[0].mesh.kind, scene::MeshKind::Sphere);
  scene::MeshSpec m = e.scene().objects[0].mesh;
  m.slices = 1;
  m.stacks = 1;
  EXPECT_TRUE(e.setTessellation(0, m));
  EXPECT_EQ(e.scene().objects[0].mesh.slices, 3);
  EXPECT_EQ(e.scene().objects[0].mesh.stacks, 2);  // a sphere needs two stacks
  m.slices = 100000;
  m.stacks = 64;
  EXPECT_TRUE(e.setTessellation(0, m));
  EXPECT_EQ(e.scene().objects[0].mesh.slices, scene::kMaxTessellation);
  // 2 · 4096 · 4095 triangles is over the scene limit: refused, nothing changes.
  m.stacks = 4096;
  EXPECT_FALSE(e.setTessellation(0, m));
  EXPECT_EQ(e.scene().objects[0].mesh.stacks, 64);
}

// Whatever is typed, the scene stays one GL accepts: 5000 random edits with extreme values.
TEST(SceneEditor, NoEditMakesASceneGlRefuses) {
  SceneEditor e(gallery("spot"));
  std::mt19937 rng(20240613);  // fixed seed: reproducible
  const float extremes[] = {-1e30f, -200.0f, -1.0f,  -0.0f,  0.0f,   1e-40f, 0.5f,
                            89.9f,  90.0f,   90.01f, 128.0f, 128.5f, 179.0f, 180.0f,
                            181.0f, 1e30f,   kNaN,   kInf,   -kInf};
  auto pick = [&] { return extremes[rng() % std::size(extremes)]; };
  for (int step = 0; step < 5000; ++step) {
    const int light = int(rng() % 8);
    const int object = int(rng() % e.scene().objects.size());
    switch (rng() % 9) {
      case 0:
        e.setSpotCutoff(light, pick());
        break;
      case 1:
        e.setSpotExponent(light, pick());
        break;
      case 2:
        e.setAttenuation(light, {pick(), pick(), pick()});
        break;
      case 3:
        e.setShininess(object, rng() % 2 ? Face::Front : Face::Back, pick());
        break;
      case 4:
        e.setLightOn(light, rng() % 2);
        break;
      case 5:
        e.setLightPosition(light, {pick(), pick(), pick(), rng() % 2 ? 0.0f : 1.0f});
        break;
      case 6:
        e.setAllShininess(Face::Front, pick());
        break;
      case 7:
        e.setDirectional(light, rng() % 2);
        break;
      default:
        if (rng() % 3 == 0) e.undo();
        break;
    }
    const std::vector<std::string> refusals = scene::glRefusals(e.scene());
    ASSERT_TRUE(refusals.empty()) << "step " << step << ": " << refusals.front();
    for (const scene::Light& l : e.scene().lights) {
      ASSERT_TRUE(std::isfinite(l.position.x) && std::isfinite(l.position.w));
      ASSERT_FALSE(!l.isDirectional() && l.attenuation == glm::vec3(0.0f));
    }
    // The edited scene still loads: its TOML export passes the loader's checks.
    if (step % 500 == 0) {
      const scene::LoadResult back = scene::parseScene(scene::writeScene(e.scene()), "edited.toml");
      ASSERT_TRUE(back.ok()) << back.diagnostics.front().format();
    }
  }
}

TEST(SceneEditor, LightsSwitchOnAndOff) {
  SceneEditor e(gallery("intro-terms"));
  const std::size_t n = e.scene().lights.size();
  ASSERT_GE(n, 1u);
  ASSERT_LT(n, 8u);
  // A light beyond the file's: GL's defaults for GL_LIGHTn (black, Table 2.10), every object.
  EXPECT_TRUE(e.setLightOn(int(n), true));
  ASSERT_EQ(e.scene().lights.size(), n + 1);
  EXPECT_EQ(e.scene().lights[n].diffuse, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  // Light 0 off: still in the list (the indices stay GL's), on for no object.
  EXPECT_TRUE(e.setLightOn(0, false));
  ASSERT_EQ(e.scene().lights.size(), n + 1);
  for (const scene::Object& o : e.scene().objects) {
    ASSERT_TRUE(o.lights.has_value());
    EXPECT_EQ(std::count(o.lights->begin(), o.lights->end(), 0), 0);
    EXPECT_EQ(std::count(o.lights->begin(), o.lights->end(), int(n)), 1);
  }
  EXPECT_FALSE(e.setLightOn(0, false));  // no change, no undo step
  EXPECT_FALSE(e.setLightOn(8, true));   // GL_MAX_LIGHTS
  // Values are kept while off.
  EXPECT_TRUE(e.setLightColor(0, LightColor::Diffuse, {0.25f, 0.5f, 0.75f, 1.0f}));
  EXPECT_TRUE(e.setLightOn(0, true));
  EXPECT_EQ(e.scene().lights[0].diffuse, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
}

TEST(SceneEditor, UndoRedoAndGestures) {
  const scene::Scene s = gallery("intro-terms");
  SceneEditor e(s);
  const std::string original = scene::writeScene(e.scene());
  // A slider drag: many values, one undo step.
  for (float v = 1.0f; v <= 64.0f; v *= 2.0f) EXPECT_TRUE(e.setShininess(0, Face::Front, v));
  EXPECT_EQ(e.undoDepth(), 1u);
  e.endGesture();
  EXPECT_TRUE(e.setShininess(0, Face::Front, 100.0f));
  EXPECT_EQ(e.undoDepth(), 2u);
  EXPECT_TRUE(e.setModelAmbient({0.0f, 0.0f, 0.0f, 1.0f}));  // another value: another step
  EXPECT_EQ(e.undoDepth(), 3u);
  e.orbit(30.0f, 10.0f);  // the camera is not an edit
  const glm::vec3 eye = e.scene().camera.eye;
  EXPECT_EQ(e.undoDepth(), 3u);

  const std::uint64_t r0 = e.revision();
  EXPECT_TRUE(e.undo());
  EXPECT_NE(e.revision(), r0);
  EXPECT_EQ(e.scene().model.ambient, s.model.ambient);
  EXPECT_EQ(e.scene().objects[0].front.shininess, 100.0f);
  EXPECT_EQ(e.scene().camera.eye, eye);  // undo leaves the view alone
  EXPECT_TRUE(e.undo());
  EXPECT_EQ(e.scene().objects[0].front.shininess, 64.0f);
  EXPECT_TRUE(e.undo());
  EXPECT_FALSE(e.undo());
  scene::Scene withEye = s;
  withEye.camera.eye = eye;
  EXPECT_EQ(scene::writeScene(e.scene()), scene::writeScene(withEye));
  EXPECT_TRUE(e.redo());
  EXPECT_EQ(e.scene().objects[0].front.shininess, 64.0f);
  // A new edit drops what could be redone.
  EXPECT_TRUE(e.setTwoSide(true));
  EXPECT_FALSE(e.canRedo());
  e.resetCamera();
  EXPECT_EQ(e.scene().camera.eye, s.camera.eye);
  (void)original;
}

TEST(SceneEditor, PresetsAndBackMaterials) {
  SceneEditor e(gallery("two-sided"));
  const MaterialPreset* brass = nullptr;
  for (const MaterialPreset& p : materialPresets())
    if (std::string(p.name) == "brass") brass = &p;
  ASSERT_NE(brass, nullptr);
  EXPECT_EQ(brass->material.shininess, 27.897436f);  // 0.21794872 × 128 (teapots.c)
  EXPECT_TRUE(e.applyPreset(0, Face::Front, *brass));
  EXPECT_TRUE(e.scene().objects[0].front == brass->material);
  EXPECT_EQ(findPreset(e.scene().objects[0].front), brass);
  // Editing the back of an object without one makes it separate, starting from the front.
  SceneEditor f(gallery("intro-terms"));
  ASSERT_FALSE(f.scene().objects[0].back.has_value());
  EXPECT_TRUE(f.setMaterialColor(0, Face::Back, MaterialColor::Diffuse, {1, 0, 0, 1}));
  ASSERT_TRUE(f.scene().objects[0].back.has_value());
  EXPECT_EQ(f.scene().objects[0].back->diffuse, glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(f.scene().objects[0].back->ambient, f.scene().objects[0].front.ambient);
  EXPECT_TRUE(f.setSeparateBack(0, false));
  EXPECT_FALSE(f.scene().objects[0].back.has_value());
}

// Switching a light between eye and world space keeps it where it is for the current view.
// Tolerance: the eye position is view · (view⁻¹ · p), both in float: each coordinate is a
// 4-term dot product rounded 4 times (≤ 4u|row|·|p|, u = 2⁻²⁴) per product, and glm::inverse
// of a rigid transform is accurate to a few u; with |p| + |translation| ≲ 10 here the error is
// ≲ 10 · 16u ≈ 1e-5.
// The listing's literals (app/window/listing_model.h) edit through these: the objects drawn
// with one GL material call's value, as one undo step; the clear colour.
TEST(SceneEditor, MaterialOfSomeObjectsAndBackground) {
  const scene::Scene s = gallery("material-presets");
  ASSERT_GE(s.objects.size(), 3u);
  SceneEditor e(s);
  const glm::vec4 c(0.25f, 0.5f, 0.75f, 1.0f);
  ASSERT_TRUE(e.setMaterialColorOf({1, 2}, {}, MaterialColor::Specular, c));
  EXPECT_EQ(e.scene().objects[0].front.specular, s.objects[0].front.specular);
  EXPECT_EQ(e.scene().objects[1].front.specular, c);
  EXPECT_EQ(e.scene().objects[2].front.specular, c);
  EXPECT_FALSE(e.scene().objects[1].back);  // no back material made where there was none
  EXPECT_FALSE(e.setMaterialColorOf({1, 2}, {}, MaterialColor::Specular, c));   // equal
  EXPECT_FALSE(e.setMaterialColorOf({1, 99}, {}, MaterialColor::Specular, c));  // no object 99
  EXPECT_FALSE(e.setMaterialColorOf({1}, {}, MaterialColor::Specular, {kNaN, 0, 0, 1}));
  ASSERT_TRUE(e.setShininessOf({0}, {0}, 500.0f));
  EXPECT_EQ(e.scene().objects[0].front.shininess, 128.0f);  // GL's maximum
  const std::size_t depth = e.undoDepth();
  ASSERT_TRUE(e.setShininessOf({0}, {0}, 10.0f));  // the same gesture: one step
  EXPECT_EQ(e.undoDepth(), depth);
  e.endGesture();
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.scene().objects[0].front.shininess, s.objects[0].front.shininess);
  ASSERT_TRUE(e.setBackground({0.5f, 0.25f, 0.0f, 1.0f}));
  EXPECT_EQ(e.scene().image.background, glm::vec4(0.5f, 0.25f, 0.0f, 1.0f));
  ASSERT_TRUE(e.undo());
  EXPECT_EQ(e.scene().image.background, s.image.background);
}

TEST(SceneEditor, LightSpaceSwitchKeepsTheLightInPlace) {
  scene::Scene s = gallery("point-sources");
  s.camera.eye = {3.0f, 2.0f, 6.0f};
  SceneEditor e(s);
  ASSERT_EQ(e.state().lights[0].space, scene::LightSpace::World);
  ASSERT_NE(e.state().lights[0].position.w, 0.0f);
  const glm::vec4 world = e.state().lights[0].position;
  const glm::vec4 eye = e.eyeFromWorld() * world;
  EXPECT_TRUE(e.setLightSpace(0, scene::LightSpace::Eye));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(e.state().lights[0].position[k], eye[k], 1e-5f) << k;
  // An eye-fixed light moves with the camera; switched back it is in the world again.
  e.orbit(40.0f, 0.0f);
  const glm::vec4 eyeNow = e.state().lights[0].position;
  EXPECT_TRUE(e.setLightSpace(0, scene::LightSpace::World));
  const glm::vec4 back = e.eyeFromWorld() * e.state().lights[0].position;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(back[k], eyeNow[k], 1e-5f) << k;
  // A world light does not move when the camera does (its world position is unchanged).
  const glm::vec4 fixed = e.state().lights[0].position;
  e.orbit(-25.0f, 10.0f);
  EXPECT_EQ(e.state().lights[0].position, fixed);
  EXPECT_FALSE(e.setLightSpace(0, scene::LightSpace::World));  // already there
}

// Dragging a light on the picture turns it about the camera's centre: its distance to the
// centre is kept (float rotation: a few ulps a step, 20 steps of |p − c| ≈ 5 → ≲ 1e-4), and
// one drag is one undo step.
TEST(SceneEditor, TurningALightKeepsItsDistance) {
  scene::Scene s = gallery("point-sources");  // positional world lights
  SceneEditor e(s);
  const scene::Camera& c = e.scene().camera;
  const glm::vec3 p0 = glm::vec3(e.state().lights[0].position) / e.state().lights[0].position.w;
  const float d0 = glm::length(p0 - c.center);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(e.turnLight(0, 7.0f, -3.0f));
  const glm::vec3 p1 = glm::vec3(e.state().lights[0].position) / e.state().lights[0].position.w;
  EXPECT_NEAR(glm::length(p1 - c.center), d0, 1e-4f);
  EXPECT_GT(glm::length(p1 - p0), 0.5f);
  EXPECT_EQ(e.undoDepth(), 1u);
  // A directional light keeps w = 0 and the length of its direction.
  SceneEditor f(gallery("intro-terms"));
  const glm::vec4 dir = f.state().lights[0].position;
  ASSERT_EQ(dir.w, 0.0f);
  ASSERT_TRUE(f.turnLight(0, 30.0f, 10.0f));
  EXPECT_EQ(f.state().lights[0].position.w, 0.0f);
  EXPECT_NEAR(glm::length(glm::vec3(f.state().lights[0].position)), glm::length(glm::vec3(dir)),
              1e-5f);
}

// Orbit keeps the distance to the centre (float rotation: relative 1e-6 per step, 10 steps);
// zoom divides it by the factor.
TEST(SceneEditor, CameraOrbitAndZoom) {
  SceneEditor e(gallery("intro-terms"));
  const scene::Camera c0 = e.scene().camera;
  const float d0 = glm::length(c0.eye - c0.center);
  for (int i = 0; i < 10; ++i) e.orbit(17.0f, 9.0f);
  const scene::Camera& c = e.scene().camera;
  EXPECT_NEAR(glm::length(c.eye - c.center), d0, d0 * 1e-5f);
  EXPECT_NE(c.eye, c0.eye);
  if (c.projection == scene::Projection::Perspective) {
    e.zoom(2.0f);
    EXPECT_NEAR(glm::length(e.scene().camera.eye - c.center), d0 / 2, d0 * 1e-5f);
  }
  e.resetCamera();
  EXPECT_EQ(e.scene().camera.eye, c0.eye);
}

}  // namespace
}  // namespace lightlab::scene
