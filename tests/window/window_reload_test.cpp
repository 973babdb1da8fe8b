// The watched scene file reloads when it changes on disk: the window then draws the new file
// (the same pixels as OSMesa draws it), and a broken file is reported and ignored. Drives the
// scripted window without UI; the file is rewritten from its per-frame hook. Runs under
// xvfb-run.
#include "gl/backend.h"
#include "gl/driver.h"
#include "image/image.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "window/window_app.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace lightlab::window {
namespace {

const char* kRed = R"(
[image]
width = 96
height = 64
[[lights]]
position = [1.0, 1.0, 1.0, 0.0]
[[objects]]
mesh = "sphere"
[objects.material]
diffuse = [0.9, 0.1, 0.1]
)";

image::Image8 osmesa(const std::string& text) {
  const scene::LoadResult loaded = scene::parseScene(text, "scene.toml");
  EXPECT_TRUE(loaded.ok());
  const scene::PreparedScene prepared = scene::prepare(*loaded.scene);
  gl::BackendOptions options;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = gl::PixelFormat::RGBA8;
  gl::BackendResult created = gl::createBackend(options);
  EXPECT_TRUE(created.backend) << created.error;
  image::Image8 out(prepared.width, prepared.height);
  if (!created.backend) return out;
  gl::Driver driver(*created.backend);
  EXPECT_TRUE(driver.draw(*loaded.scene, prepared).ok());
  created.backend->readPixels8(out.pixels.data());
  return out;
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  // Make the change visible whatever the file system's time resolution.
  std::filesystem::last_write_time(
      path, std::filesystem::last_write_time(path) + std::chrono::seconds(1));
}

TEST(WindowReload, TheWatchedFileReloads) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lightlab-reload";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "scene.toml";
  std::string blue = kRed;
  blue.replace(blue.find("[0.9, 0.1, 0.1]"), 15, "[0.1, 0.2, 0.9]");
  write(file, kRed);

  WindowOptions options;
  options.scene = *scene::loadScene(file.string()).scene;
  options.watchPath = file.string();
  options.watchIntervalMs = 0;  // check every frame
  options.noUi = true;
  options.frames = 12;
  options.screenshot = (dir / "shot.png").string();
  options.onFrame = [&](int frame) {
    if (frame == 3) write(file, "[[objects]]\nmesh = \"teapot\"\n");  // broken: kept the old
    if (frame == 6) write(file, blue);
  };
  const WindowResult r = runWindow(options);
  ASSERT_EQ(r.status, WindowStatus::Ok) << r.error;
  std::size_t reloads = 0, failures = 0;
  for (const std::string& m : r.messages) {
    reloads += m.rfind("reloaded", 0) == 0;
    failures += m.rfind("reload failed", 0) == 0;
  }
  EXPECT_EQ(reloads, 1u);
  EXPECT_EQ(failures, 1u);
  const image::ReadResult shot = image::read(options.screenshot);
  ASSERT_TRUE(shot.error.empty()) << shot.error;
  const image::Image8 expected = osmesa(blue);
  ASSERT_EQ(shot.image.width, expected.width);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < expected.pixels.size(); ++i)
    differ += int(std::lround(shot.image.pixels[i] * 255.0f)) != expected.pixels[i];
  EXPECT_EQ(differ, 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lightlab::window
