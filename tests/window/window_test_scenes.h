// The gallery's scene files as the window tests load them (from the source tree, by name).
#pragma once

#include "scene/load.h"

#include <gtest/gtest.h>

#include <string>

namespace lightlab::window {

// app/scenes/<name>.toml, its name set; a failed load is a test failure and an empty scene.
inline scene::Scene gallery(const std::string& name) {
  const scene::LoadResult r =
      scene::loadScene(std::string(LIGHTLAB_SOURCE_DIR "/app/scenes/") + name + ".toml");
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics.front().format());
  scene::Scene s = r.ok() ? *r.scene : scene::Scene{};
  s.name = name;
  return s;
}

}  // namespace lightlab::window
