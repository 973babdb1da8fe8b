// Headless GL contexts. Public header: no GL header here (those stay in lib/gl's sources).
#pragma once

#include <memory>
#include <string>

namespace lightlab::gl {

struct Api;          // the entry-point table (api.h, inside lib/gl)
struct DriverState;  // what the Driver last left in the context (driver.cpp)
class Driver;

enum class PixelFormat { RGBA32F, RGBA8 };
enum class BackendKind { OSMesa, Egl };

struct BackendOptions {
  BackendKind kind = BackendKind::OSMesa;
  std::string driver = "llvmpipe";  // OSMesa's Gallium driver: llvmpipe | softpipe
  int width = 512;
  int height = 512;
  PixelFormat format = PixelFormat::RGBA32F;
  int eglDevice = -1;  // EGL: -1 surfaceless, else EGL_EXT_platform_device index
};

struct ContextInfo {
  std::string renderer;  // GL_RENDERER
  std::string version;   // GL_VERSION
  std::string vendor;    // GL_VENDOR
  std::string backend;   // "osmesa" | "egl"
};

// A current GL context with a colour and depth buffer of the requested size and format.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual const Api& api() const = 0;
  virtual ContextInfo info() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual PixelFormat format() const = 0;
  // Reads the colour buffer as RGBA float (8-bit buffers as x/255), row 0 at the top.
  virtual void readPixels(float* rgba) const = 0;
  // 8-bit buffers only: the raw bytes, row 0 at the top.
  virtual void readPixels8(unsigned char* rgba) const = 0;
  // True when the buffer is drawn y-down (OSMesa's window-system buffer), false for an FBO.
  virtual bool yDown() const = 0;
  // Makes this context current on the calling thread; false if the window system refused.
  // The Driver and readPixels call it, so several backends can live in one thread.
  virtual bool makeCurrent() const = 0;

 private:
  friend class Driver;
  // The GL state belongs to the context, not to one Driver: kept here so that a second
  // Driver (or a second draw) issues only what differs from what the context holds.
  std::shared_ptr<DriverState> driverState_;
};

struct BackendResult {
  std::unique_ptr<Backend> backend;
  std::string error;  // what failed, when backend is null (an environment fault: exit 3)
};

BackendResult createBackend(const BackendOptions& options);

}  // namespace lightlab::gl
