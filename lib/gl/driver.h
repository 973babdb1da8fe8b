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

struct DrawOptions {
  // Copy the arrays the calls point to (positions, normals, indices) into CallTrace::blocks, as
  // CallTrace::toCProgram needs. false: every call is still recorded, with its arguments and the
  // name of the block it points to, but no data is copied (a window redrawing often, probes).
  bool traceData = true;
  // Meshes in buffer objects, filled once per context (where GL has them); false: every draw
  // points GL at client memory, which it reads again at each glDrawElements.
  bool bufferObjects = true;
};

class Driver {
 public:
  explicit Driver(Backend& backend) : backend_(backend) {}
  // Draws one frame of the prepared scene into the backend's buffer. The scene must be
  // GL-renderable (scene::glRefusals empty). A backend with flipY() gets the projection's y row
  // negated and glFrontFace(GL_CW) (DriverSession::projection); OSMesa's calls are unchanged.
  DrawResult draw(const scene::Scene& scene, const scene::PreparedScene& prepared,
                  const DrawOptions& options = {});

 private:
  Backend& backend_;
};

}  // namespace lightlab::gl
