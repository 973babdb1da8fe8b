// A scene as a TOML file that `lightlab` loads back to the same values (docs/scene-format.md):
// what the window's "export TOML" writes. Floats are written as the shortest decimal that
// reads back as the same float; grids come out expanded, one [[objects]] per cell.
#pragma once

#include "scene/scene.h"

#include <string>

namespace lightlab::window {

// `header`: comment lines put at the top (each prefixed with "# ").
std::string sceneToToml(const scene::Scene& scene, const std::string& header = {});

}  // namespace lightlab::window
