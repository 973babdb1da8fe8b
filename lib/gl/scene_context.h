// Genuine GL for a scene in a GLFW window's context. Every frame starts from GL's initial
// state, so each trace holds all the calls that make the picture, exactly as `lightlab trace`
// issues them on a fresh OSMesa context (and exports as the same C program).
//
// Public header: no GL or GLFW header here.
#pragma once

#include "gl/backend.h"
#include "gl/driver.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <memory>
#include <string>

struct GLFWwindow;

namespace lightlab::gl {

struct WindowApi;

enum class FrameTarget {
  DefaultFramebuffer,  // the window's own colour buffer (its size must be the scene's)
  Framebuffer,         // an offscreen framebuffer object of the scene's size
};

struct FrameRequest {
  FrameTarget target = FrameTarget::Framebuffer;
  PixelFormat format = PixelFormat::RGBA32F;  // DefaultFramebuffer: RGBA8 only
  bool readBack = true;                       // fill Frame::color (and color8)
};

struct Frame {
  DrawResult drawn;      // the trace and the first GL error
  image::Image color;    // RGBA float, row 0 at the top (an RGBA8 buffer as x/255)
  image::Image8 color8;  // an RGBA8 buffer's bytes, row 0 at the top
  double drawMs = 0;     // Driver::draw, which ends with glFinish
  double readMs = 0;     // glReadPixels and the row reordering
  bool yDown = false;    // the orientation Mesa drew in (see SceneContext::yDown)
  std::string error;     // set-up failure (framebuffer incomplete, size mismatch)
  bool ok() const { return error.empty() && drawn.ok(); }
};

class SceneContext {
 public:
  // `window`'s context must be current on the calling thread. Loads the entry points through
  // glfwGetProcAddress and records GL's initial state on the attribute stacks.
  static std::unique_ptr<SceneContext> create(GLFWwindow* window, std::string& error);
  ~SceneContext();
  SceneContext(const SceneContext&) = delete;
  SceneContext& operator=(const SceneContext&) = delete;

  // Makes the context current on the calling thread (one thread at a time).
  bool makeCurrent() const;
  // Makes it current again even if GLFW believes it is: an OSMesa context made current (or
  // released) in this thread since then switched Mesa's dispatch under GLX's feet (measured:
  // the window's draws then did nothing). render() does this once per frame.
  bool rebind() const;
  ContextInfo info() const { return info_; }
  const Api& api() const { return *api_; }
  const WindowApi& windowApi() const { return *windowApi_; }
  GLFWwindow* window() const { return window_; }

  // Resets the context to GL's initial state for a buffer of the prepared size, then draws
  // the scene through gl::Driver into the target.
  Frame render(const scene::Scene& scene, const scene::PreparedScene& prepared,
               const FrameRequest& request);

  // Mesa draws a window-system buffer y-down and a framebuffer object y-up (docs/llvmpipe.md,
  // "The OSMesa buffer against a framebuffer object"); true for the window's default framebuffer,
  // as for OSMesa's buffer (measured: tests/window/window_pixels_test.cpp compares it with OSMesa
  // bit for bit).
  static bool yDown(FrameTarget target) { return target == FrameTarget::DefaultFramebuffer; }

  // The first GL error pending in this context, by name; empty when there is none. Drains
  // every pending error.
  std::string takeError() const;

 private:
  SceneContext() = default;
  void resetToInitialState(int width, int height);
  std::string bindTarget(const FrameRequest& request, int width, int height);

  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Api> api_;
  std::unique_ptr<WindowApi> windowApi_;
  ContextInfo info_;
  // The offscreen target, (re)made for the size and format asked.
  unsigned framebuffer_ = 0, colorTexture_ = 0, depthBuffer_ = 0;
  int fboWidth_ = 0, fboHeight_ = 0;
  PixelFormat fboFormat_ = PixelFormat::RGBA32F;
};

}  // namespace lightlab::gl
