#include "gl/scene_context.h"

#include "gl/api.h"
#include "gl/readback.h"
#include "gl/window_gl.h"

#include <GLFW/glfw3.h>

#include <chrono>
#include <vector>

namespace lightlab::gl {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string glString(const Api& api, GLenum name) {
  const GLubyte* text = api.glGetString(name);
  return text ? reinterpret_cast<const char*>(text) : std::string();
}

// One frame's view of the context as a gl::Backend. A new one each frame: the Driver keeps
// what it set in the Backend, and each frame starts from GL's initial state.
class FrameBackend final : public Backend {
 public:
  FrameBackend(const SceneContext& context, int width, int height, PixelFormat format,
               FrameTarget target)
      : context_(context), width_(width), height_(height), format_(format), target_(target) {}

  const Api& api() const override { return context_.api(); }
  ContextInfo info() const override { return context_.info(); }
  int width() const override { return width_; }
  int height() const override { return height_; }
  PixelFormat format() const override { return format_; }
  bool yDown() const override { return SceneContext::yDown(target_); }
  bool makeCurrent() const override { return context_.makeCurrent(); }

  std::string readPixels(float* rgba) const override {
    if (format_ == PixelFormat::RGBA8) {
      std::vector<unsigned char> bytes(pixelCount() * 4);
      if (std::string error = readPixels8(bytes.data()); !error.empty()) return error;
      for (std::size_t i = 0; i < bytes.size(); ++i) rgba[i] = float(bytes[i]) / 255.0f;
      return {};
    }
    return read(GL_FLOAT, rgba, sizeof(float));
  }
  std::string readPixels8(unsigned char* rgba) const override {
    return read(GL_UNSIGNED_BYTE, rgba, 1);
  }

 private:
  std::size_t pixelCount() const { return std::size_t(width_) * std::size_t(height_); }
  // glReadPixels returns the bottom row first (GL window coordinates); rows are reordered so
  // that row 0 is the top, as gl::Backend promises.
  // Errors are left pending for the caller's takeError (the window's GL is its own table).
  std::string read(GLenum type, void* out, std::size_t channelBytes) const {
    if (!makeCurrent()) return "cannot make the window's GL context current";
    const Api& gl = context_.api();
    gl.glFinish();
    if (target_ == FrameTarget::DefaultFramebuffer) gl.glReadBuffer(GL_BACK);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.glReadPixels(0, 0, width_, height_, GL_RGBA, type, out);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 4);
    reverseRows(out, width_, height_, 4 * channelBytes);  // GL gives the bottom row first
    return {};
  }

  const SceneContext& context_;
  int width_, height_;
  PixelFormat format_;
  FrameTarget target_;
};

}  // namespace

std::unique_ptr<SceneContext> SceneContext::create(GLFWwindow* window, std::string& error) {
  if (glfwGetCurrentContext() != window) {
    error = "the window's GL context is not current on this thread";
    return nullptr;
  }
  std::unique_ptr<SceneContext> context(new SceneContext);
  context->window_ = window;
  context->api_ = std::make_unique<Api>();
  context->windowApi_ = std::make_unique<WindowApi>();
  const ProcLoader load = [](const char* name) {
    return reinterpret_cast<Proc>(glfwGetProcAddress(name));
  };
  error = loadApi(*context->api_, load, true);
  if (error.empty()) error = loadWindowApi(*context->windowApi_, load);
  if (!error.empty()) return nullptr;
  const Api& gl = *context->api_;
  context->info_.renderer = glString(gl, GL_RENDERER);
  context->info_.version = glString(gl, GL_VERSION);
  context->info_.vendor = glString(gl, GL_VENDOR);
  context->info_.backend = "window";
  while (gl.glGetError() != GL_NO_ERROR) {
  }
  // GL's initial state, kept on the attribute stacks: every frame pops it back.
  context->windowApi_->glPushAttrib(GL_ALL_ATTRIB_BITS);
  context->windowApi_->glPushClientAttrib(GL_CLIENT_ALL_ATTRIB_BITS);
  if (std::string e = context->takeError(); !e.empty()) {
    error = "saving GL's initial state: " + e;
    return nullptr;
  }
  return context;
}

SceneContext::~SceneContext() {
  if (framebuffer_ == 0 || !makeCurrent()) return;
  api_->glDeleteFramebuffers(1, &framebuffer_);
  api_->glDeleteRenderbuffers(1, &depthBuffer_);
  windowApi_->glDeleteTextures(1, &colorTexture_);
}

bool SceneContext::makeCurrent() const {
  if (glfwGetCurrentContext() == window_) return true;
  glfwMakeContextCurrent(window_);
  return glfwGetCurrentContext() == window_;
}

bool SceneContext::rebind() const {
  glfwMakeContextCurrent(nullptr);
  glfwMakeContextCurrent(window_);
  return glfwGetCurrentContext() == window_;
}

std::string SceneContext::takeError() const {
  std::string first;
  for (GLenum e = api_->glGetError(); e != GL_NO_ERROR; e = api_->glGetError())
    if (first.empty()) first = enumName(e);
  return first;
}

void SceneContext::resetToInitialState(int width, int height) {
  const WindowApi& w = *windowApi_;
  const Api& gl = *api_;
  w.glPopAttrib();
  w.glPopClientAttrib();
  w.glPushAttrib(GL_ALL_ATTRIB_BITS);
  w.glPushClientAttrib(GL_CLIENT_ALL_ATTRIB_BITS);
  // Matrices are not attribute state: identity, as in a new context (matrix mode: MODELVIEW).
  gl.glMatrixMode(GL_PROJECTION);
  gl.glLoadIdentity();
  gl.glMatrixMode(GL_MODELVIEW);
  gl.glLoadIdentity();
  // A new context's viewport is its first drawable's size (§2.12.1): that of the scene's
  // buffer, as OSMesa's is, so the Driver's initial state holds.
  gl.glViewport(0, 0, width, height);
}

std::string SceneContext::bindTarget(const FrameRequest& request, int width, int height) {
  const Api& gl = *api_;
  const WindowApi& w = *windowApi_;
  if (request.target == FrameTarget::DefaultFramebuffer) {
    if (request.format != PixelFormat::RGBA8)
      return "the window's own buffer is 8-bit: a float render needs the offscreen target";
    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
    if (fbWidth != width || fbHeight != height)
      return "the window's buffer is " + std::to_string(fbWidth) + "x" + std::to_string(fbHeight) +
             ", the scene " + std::to_string(width) + "x" + std::to_string(height);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, 0);
    gl.glDrawBuffer(GL_BACK);
    gl.glReadBuffer(GL_BACK);
    return takeError();
  }
  if (framebuffer_ == 0 || fboWidth_ != width || fboHeight_ != height ||
      fboFormat_ != request.format) {
    if (framebuffer_ == 0) {
      gl.glGenFramebuffers(1, &framebuffer_);
      gl.glGenRenderbuffers(1, &depthBuffer_);
      w.glGenTextures(1, &colorTexture_);
    }
    w.glBindTexture(GL_TEXTURE_2D, colorTexture_);
    const bool f32 = request.format == PixelFormat::RGBA32F;
    w.glTexImage2D(GL_TEXTURE_2D, 0, f32 ? GL_RGBA32F : GL_RGBA8, width, height, 0, GL_RGBA,
                   f32 ? GL_FLOAT : GL_UNSIGNED_BYTE, nullptr);
    w.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    w.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    w.glBindTexture(GL_TEXTURE_2D, 0);
    // 24-bit depth, as the OSMesa backend asks for.
    gl.glBindRenderbuffer(GL_RENDERBUFFER, depthBuffer_);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, 0);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    w.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colorTexture_, 0);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                 depthBuffer_);
    const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04X", unsigned(status));
      return std::string("the offscreen framebuffer is incomplete (status ") + hex + ")";
    }
    fboWidth_ = width;
    fboHeight_ = height;
    fboFormat_ = request.format;
  }
  gl.glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl.glDrawBuffer(GL_COLOR_ATTACHMENT0);
  gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
  return takeError();
}

Frame SceneContext::render(const scene::Scene& scene, const scene::PreparedScene& prepared,
                           const FrameRequest& request) {
  Frame frame;
  frame.yDown = yDown(request.target);
  if (!rebind()) {
    frame.error = "cannot make the window's GL context current";
    return frame;
  }
  takeError();  // errors left by others (the UI) are not the scene's
  const int width = prepared.width, height = prepared.height;
  // The state was saved with the window's buffer bound (its draw buffer GL_BACK): restored
  // there, then the target is bound (an FBO's draw buffer is the FBO's own state).
  api_->glBindFramebuffer(GL_FRAMEBUFFER, 0);
  resetToInitialState(width, height);
  if (std::string e = takeError(); !e.empty()) {
    frame.error = "resetting to GL's initial state: " + e;
    return frame;
  }
  frame.error = bindTarget(request, width, height);
  if (!frame.error.empty()) return frame;
  FrameBackend backend(*this, width, height, request.format, request.target);
  Driver driver(backend);
  const auto start = Clock::now();
  // Client arrays: this Driver starts from GL's initial state every frame, so buffer objects
  // would be filled every frame. Kept, they leaked one set a frame (watt-kd-ks: ~98 KB; +20 MB
  // over 190 frames of --drag); deleted at the frame's end, a 64-sphere watt-kd-ks frame took
  // 70–95 ms instead of 20 on llvmpipe (--stats, 100 frames of --drag, load 2.6).
  DrawOptions options;
  options.bufferObjects = false;
  frame.drawn = driver.draw(scene, prepared, options);
  frame.drawMs = msSince(start);
  if (!frame.drawn.ok() || !request.readBack) return frame;
  const auto readStart = Clock::now();
  frame.color = image::Image(width, height);
  if (request.format == PixelFormat::RGBA8) {
    frame.color8 = image::Image8(width, height);
    if (std::string e = backend.readPixels8(frame.color8.pixels.data()); !e.empty())
      frame.error = "reading the pixels back: " + e;
    for (std::size_t i = 0; i < frame.color8.pixels.size(); ++i)
      frame.color.pixels[i] = float(frame.color8.pixels[i]) / 255.0f;
  } else if (std::string e = backend.readPixels(frame.color.pixels.data()); !e.empty()) {
    frame.error = "reading the pixels back: " + e;
  }
  frame.readMs = msSince(readStart);
  if (std::string e = takeError(); !e.empty() && frame.error.empty())
    frame.error = "reading the pixels back: " + e;
  return frame;
}

}  // namespace lightlab::gl
