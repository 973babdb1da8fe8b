// One GL render of a scene through a headless backend: the scene's refusals, the memory check,
// the context, the Driver's draw and the read-back, each failure with its outcome.
#pragma once

#include "gl/backend.h"
#include "image/image.h"
#include "scene/scene.h"
#include "verify/outcome.h"

#include <string>

namespace lightlab::verify {

struct GlRender {
  image::Image color;  // RGBA float (an RGBA8 buffer as x/255; see rgba8AsFloat), row 0 at the top
  image::Image8 color8;  // the raw bytes of an RGBA8 buffer
  gl::ContextInfo context;
  std::string error;
  int exitCode = kExitOk;  // kExitEnvironment for a context failure, kExitFailed for a GL error
  double drawSeconds = 0;  // the draw and read-back, context creation excluded
  bool yDown = true;       // gl::Backend::yDown of the context it was drawn in
};
// eglDevice: with BackendKind::Egl, -1 for Mesa's surfaceless platform, else the index of an
// EGL_EXT_platform_device device (lightlab info lists them).
// rgba8AsFloat: an RGBA8 render also fills `color` (the comparison diffs it). Without, only
// `color8`: a 1024² render then skips a 16 MiB buffer's zeroing, faulting and conversion.
GlRender renderGl(const scene::Scene& scene, gl::PixelFormat format, int width, int height,
                  const std::string& driver, gl::BackendKind backend = gl::BackendKind::OSMesa,
                  int eglDevice = -1, bool rgba8AsFloat = true);

}  // namespace lightlab::verify
