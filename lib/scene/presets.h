// The classic named materials of the OpenGL lighting tutors (Kilgard's teapots.c), as the
// gallery's material-presets scene uses them.
#pragma once

#include "scene/scene.h"

#include <span>
#include <string>

namespace lightlab::scene {

struct MaterialPreset {
  const char* name;
  Material material;  // emission 0; shininess already × 128 (GL's [0, 128])
};

std::span<const MaterialPreset> materialPresets();
// The preset whose values equal `m`, or nullptr.
const MaterialPreset* findPreset(const Material& m);

}  // namespace lightlab::scene
