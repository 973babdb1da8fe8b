// The TOML export loads back to the same scene: every gallery scene, written, read and written
// again, gives the same text (floats are written as the shortest decimal that reads back as
// the same float, so equal text means bitwise-equal values).
#include "gl/window/scene_toml.h"

#include "scene/load.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace lightlab::window {
namespace {

std::vector<std::filesystem::path> galleryFiles() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(LIGHTLAB_SOURCE_DIR "/app/scenes"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SceneToml, GalleryRoundTrips) {
  const auto files = galleryFiles();
  ASSERT_GE(files.size(), 20u);
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    const scene::LoadResult loaded = scene::loadScene(path.string());
    ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.front().format();
    const std::string first = sceneToToml(*loaded.scene, "round trip");
    const scene::LoadResult again = scene::parseScene(first, "exported.toml");
    ASSERT_TRUE(again.ok()) << again.diagnostics.front().format() << "\n" << first;
    EXPECT_EQ(sceneToToml(*again.scene, "round trip"), first);
    // Spot checks on the values themselves, not only on the text.
    const scene::Scene& a = *loaded.scene;
    const scene::Scene& b = *again.scene;
    ASSERT_EQ(a.objects.size(), b.objects.size());
    ASSERT_EQ(a.lights.size(), b.lights.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_TRUE(a.objects[i].front == b.objects[i].front);
      EXPECT_TRUE(a.objects[i].mesh == b.objects[i].mesh);
      EXPECT_EQ(a.objects[i].lights, b.objects[i].lights);
      // The lecture's models (docs/models.md) survive the export too.
      EXPECT_EQ(a.specularModelOf(i), b.specularModelOf(i));
      EXPECT_EQ(a.objects[i].roughness, b.objects[i].roughness);
      EXPECT_EQ(a.objects[i].refractiveIndex, b.objects[i].refractiveIndex);
    }
    for (std::size_t i = 0; i < a.lights.size(); ++i) {
      EXPECT_EQ(a.lights[i].position, b.lights[i].position);
      EXPECT_EQ(a.lights[i].spotCutoff, b.lights[i].spotCutoff);
      EXPECT_EQ(a.attenuationModelOf(i), b.attenuationModelOf(i));
      EXPECT_EQ(a.lights[i].spotModel, b.lights[i].spotModel);
      if (a.attenuationModelOf(i) == scene::AttenuationModel::GL) {
        EXPECT_EQ(a.lights[i].attenuation, b.lights[i].attenuation);
      }
    }
    EXPECT_TRUE(a.key() == b.key());
    EXPECT_EQ(a.camera.eye, b.camera.eye);
    EXPECT_EQ(a.render.target, b.render.target);
  }
}

TEST(SceneToml, HostileStringsStayStrings) {
  scene::Scene s;
  s.info.title = "quote \" backslash \\ newline \n tab \t end";
  const scene::LoadResult back = scene::parseScene(sceneToToml(s), "t.toml");
  ASSERT_TRUE(back.ok()) << back.diagnostics.front().format();
  EXPECT_EQ(back.scene->info.title, s.info.title);
}

TEST(SceneToml, FloatsReadBackBitwise) {
  scene::Scene s;
  scene::Light l = scene::defaultLight(0);
  l.position = {0.1f, -1e-30f, 3.4e38f, 1.0f};
  l.diffuse = {1.0f / 3.0f, 0.7f, 16777217.0f, 1.0f};
  s.lights.push_back(l);
  const scene::LoadResult back = scene::parseScene(sceneToToml(s), "t.toml");
  ASSERT_TRUE(back.ok()) << back.diagnostics.front().format();
  EXPECT_EQ(back.scene->lights[0].position, l.position);
  EXPECT_EQ(back.scene->lights[0].diffuse, l.diffuse);
}

}  // namespace
}  // namespace lightlab::window
