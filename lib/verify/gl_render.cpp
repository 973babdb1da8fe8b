#include "verify/gl_render.h"

#include "gl/driver.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "verify/memory.h"

#include <chrono>

namespace lightlab::verify {

GlRender renderGl(const scene::Scene& scene, gl::PixelFormat format, int width, int height,
                  const std::string& driver, gl::BackendKind backendKind, int eglDevice,
                  bool rgba8AsFloat) {
  GlRender out;
  if (auto refusals = scene::glRefusals(scene); !refusals.empty()) {
    out.error = "GL cannot render scene '" + scene.name + "' (target = \"reference\"):";
    for (const auto& r : refusals) out.error += "\n  " + r;
    out.exitCode = kExitBadInput;
    return out;
  }
  const scene::PreparedScene prepared = scene::prepare(scene, width, height);
  const bool floatBuffer = format == gl::PixelFormat::RGBA32F;
  if (std::string memory =
          checkMemory(std::string("a GL render (") + (floatBuffer ? "RGBA32F" : "RGBA8") + ")",
                      prepared.width, prepared.height, glBytesPerPixel(floatBuffer));
      !memory.empty()) {
    out.error = memory;
    out.exitCode = kExitBadInput;
    return out;
  }
  gl::BackendOptions options;
  options.kind = backendKind;
  options.eglDevice = eglDevice;
  options.driver = driver;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = format;
  gl::BackendResult created = gl::createBackend(options);
  if (!created.backend) {
    out.error = created.error;
    out.exitCode = kExitEnvironment;
    return out;
  }
  gl::Backend& backend = *created.backend;
  out.context = backend.info();
  out.yDown = backend.yDown();
  const auto start = std::chrono::steady_clock::now();
  gl::Driver glDriver(backend);
  // render needs no trace data (trace does): skip copying the meshes into the CallTrace.
  gl::DrawResult drawn = glDriver.draw(scene, prepared, gl::DrawOptions{false});
  if (!drawn.ok()) {
    out.error = drawn.error;
    out.exitCode = kExitFailed;
    return out;
  }
  std::string readError;
  if (format == gl::PixelFormat::RGBA32F || rgba8AsFloat) {
    out.color = image::Image(prepared.width, prepared.height);
    readError = backend.readPixels(out.color.pixels.data());
  }
  if (readError.empty() && format == gl::PixelFormat::RGBA8) {
    out.color8 = image::Image8(prepared.width, prepared.height);
    readError = backend.readPixels8(out.color8.pixels.data());
  }
  if (!readError.empty()) {
    out.error = "reading the pixels back: " + readError;
    out.exitCode = kExitFailed;
    return out;
  }
  out.drawSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace lightlab::verify
