// OSMesa: a GL context rendering into a buffer in our memory (Mesa's Gallium llvmpipe or
// softpipe, chosen by GALLIUM_DRIVER, which the app sets before the first context).
#include "gl/api.h"
#include "gl/backend.h"
#include "gl/backends.h"
#include "gl/readback.h"

#include <cstring>
#include <vector>

namespace lightlab::gl {
namespace {

std::string glString(const Api& api, GLenum name) {
  const GLubyte* text = api.glGetString(name);
  return text ? reinterpret_cast<const char*>(text) : std::string();
}

class OSMesaBackend final : public Backend {
 public:
  OSMesaBackend(OSMesaContext context, const BackendOptions& options)
      : context_(context),
        width_(options.width),
        height_(options.height),
        format_(options.format),
        floats_(options.format == PixelFormat::RGBA32F ? pixelCount() * 4 : 0),
        bytes_(options.format == PixelFormat::RGBA8 ? pixelCount() * 4 : 0) {}

  ~OSMesaBackend() override {
    releaseDriverObjects();
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }
  OSMesaBackend(const OSMesaBackend&) = delete;
  OSMesaBackend& operator=(const OSMesaBackend&) = delete;

  // Binds the context to our buffer and loads the entry points; an error string on failure.
  std::string start(const std::string& driver) {
    if (!makeCurrent())
      return "OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
             std::to_string(height_) + " buffer (too large for OSMesa?)";
    // Row 0 of our buffer is the top row (OSMesa's default, OSMESA_Y_UP = 1, puts the bottom
    // row first, as glDrawPixels does). This only orders the copy into our buffer; Mesa
    // rasterizes the window-system buffer y-down either way (see yDown()).
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    std::string missing = loadApi(
        api_, [](const char* name) { return reinterpret_cast<Proc>(OSMesaGetProcAddress(name)); },
        false);
    if (!missing.empty()) return missing;
    info_.renderer = glString(api_, GL_RENDERER);
    info_.version = glString(api_, GL_VERSION);
    info_.vendor = glString(api_, GL_VENDOR);
    info_.backend = "osmesa";
    // Renderer strings: "llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe".
    if (info_.renderer.rfind(driver, 0) != 0)
      return "asked for " + driver + ", got " + info_.renderer +
             ": OSMesa reads GALLIUM_DRIVER once per process (set it before the first context)";
    GLint depthBits = 0;
    api_.glGetIntegerv(GL_DEPTH_BITS, &depthBits);
    if (depthBits < 24)
      return "OSMesa gave a " + std::to_string(depthBits) + "-bit depth buffer, asked for 24";
    return {};
  }

  const Api& api() const override { return api_; }
  ContextInfo info() const override { return info_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  PixelFormat format() const override { return format_; }
  // Mesa draws a window-system buffer (OSMesa's) y-down and an FBO y-up. Measured here (llvmpipe
  // and softpipe): a smooth triangle in OSMesa's buffer is bit-identical to the same triangle
  // drawn into an FBO with a y-flipped projection, and differs (by ~1 ulp, in ~20% of values)
  // from the unflipped FBO render.
  bool yDown() const override { return true; }

  bool makeCurrent() const override {
    if (OSMesaGetCurrentContext() == context_) return true;
    void* buffer = format_ == PixelFormat::RGBA32F ? static_cast<void*>(floats_.data())
                                                   : static_cast<void*>(bytes_.data());
    return OSMesaMakeCurrent(context_, buffer,
                             format_ == PixelFormat::RGBA32F ? GL_FLOAT : GL_UNSIGNED_BYTE, width_,
                             height_) == GL_TRUE;
  }

  std::string readPixels(float* rgba) const override {
    if (std::string error = finish(); !error.empty()) return error;
    if (format_ == PixelFormat::RGBA32F) {
      std::memcpy(rgba, floats_.data(), floats_.size() * sizeof(float));
    } else {
      bytesToFloats(bytes_.data(), rgba, bytes_.size());
    }
    return {};
  }

  std::string readPixels8(unsigned char* rgba) const override {
    if (std::string error = finish(); !error.empty()) return error;
    if (format_ == PixelFormat::RGBA8) {
      std::memcpy(rgba, bytes_.data(), bytes_.size());
    } else {
      quantizeToBytes(floats_.data(), rgba, floats_.size());  // as image::quantize does
    }
    return {};
  }

  // As readPixels and readPixels8, pixel by pixel, from the buffer OSMesa draws into.
  std::string readPixelsAt(const int* xy, std::size_t count, float* rgba) const override {
    if (std::string error = finish(); !error.empty()) return error;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t at = offsetOf(xy[2 * i], xy[2 * i + 1]);
      if (format_ == PixelFormat::RGBA32F)
        std::memcpy(rgba + 4 * i, floats_.data() + at, 4 * sizeof(float));
      else
        bytesToFloats(bytes_.data() + at, rgba + 4 * i, 4);
    }
    return {};
  }

  std::string readPixels8At(const int* xy, std::size_t count, unsigned char* rgba) const override {
    if (std::string error = finish(); !error.empty()) return error;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t at = offsetOf(xy[2 * i], xy[2 * i + 1]);
      if (format_ == PixelFormat::RGBA8)
        std::memcpy(rgba + 4 * i, bytes_.data() + at, 4);
      else
        quantizeToBytes(floats_.data() + at, rgba + 4 * i, 4);
    }
    return {};
  }

 private:
  std::size_t offsetOf(int x, int y) const {
    return (std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 4;
  }
  std::size_t pixelCount() const { return std::size_t(width_) * std::size_t(height_); }
  // OSMesa copies its render into our buffer when the context is flushed.
  std::string finish() const {
    if (!makeCurrent()) return "cannot make the OSMesa context current to read its pixels";
    api_.glFinish();
    const GLenum error = api_.glGetError();
    if (error != GL_NO_ERROR) return "glFinish: " + enumName(error);
    return {};
  }

  OSMesaContext context_;
  int width_, height_;
  PixelFormat format_;
  mutable std::vector<float> floats_;  // OSMesa writes these behind our back (mutable)
  mutable std::vector<unsigned char> bytes_;
  Api api_;
  ContextInfo info_;
};

}  // namespace

BackendResult createOSMesaBackend(const BackendOptions& options) {
  const int attribs[] = {
      OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  OSMesaContext context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (context == nullptr) return {nullptr, "OSMesaCreateContextAttribs failed (RGBA, depth 24)"};
  auto backend = std::make_unique<OSMesaBackend>(context, options);
  std::string error = backend->start(options.driver);
  if (!error.empty()) return {nullptr, error};
  return {std::move(backend), {}};
}

}  // namespace lightlab::gl
