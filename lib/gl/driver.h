// Turns a scene into genuine fixed-function GL calls, recording each in a CallTrace and
// issuing only the state that differs from GL's defaults.
#pragma once

#include "gl/backend.h"
#include "gl/call_trace.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <string>

namespace lightlab::gl {

struct DrawResult {
  CallTrace trace;    // every call issued, in order, with its arguments
  std::string error;  // first GL error: the call, its arguments and the error name; empty if none
  bool ok() const { return error.empty(); }
};

class Driver {
 public:
  explicit Driver(Backend& backend) : backend_(backend) {}
  // Draws one frame of the prepared scene into the backend's buffer. The scene must be
  // GL-renderable (scene::glRefusals empty).
  DrawResult draw(const scene::Scene& scene, const scene::PreparedScene& prepared);

 private:
  Backend& backend_;
};

}  // namespace lightlab::gl
