// Headless GL contexts. Public header: no GL header here (those stay in lib/gl's sources).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace lightlab::gl {

struct Api;          // the entry-point table (api.h, inside lib/gl)
struct DriverState;  // what the Driver last left in the context (driver.cpp)
class DriverSession;  // the Driver's state code, shared by every level (driver_session.h)

enum class PixelFormat { RGBA32F, RGBA8 };
enum class BackendKind { OSMesa, Egl };

struct BackendOptions {
  BackendKind kind = BackendKind::OSMesa;
  std::string driver = "llvmpipe";  // OSMesa's Gallium driver: llvmpipe | softpipe
  int width = 512;
  int height = 512;
  PixelFormat format = PixelFormat::RGBA32F;
  int eglDevice = -1;  // EGL: -1 surfaceless, else EGL_EXT_platform_device index
  // EGL: draw the framebuffer object y-flipped (Backend::flipY) so that a scene gives the pixels
  // OSMesa gives, bit for bit; false: a plain y-up FBO (yDown() false, rows reversed on read).
  bool eglFlipY = true;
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
  // True when the image is rasterized y-down: OSMesa's window-system buffer, or an FBO drawn
  // y-flipped (flipY); false for a plain y-up FBO. The reference rasterizes the same way.
  virtual bool yDown() const = 0;
  // True when the Driver must flip what it draws: the projection's y row negated and the front
  // face swapped (glFrontFace(GL_CW), so facing is unchanged). A y-up FBO drawn so is
  // rasterized exactly as OSMesa's y-down buffer (measured bit-identical, LLVMPIPE.md), and
  // its rows come out top first. Not pure: backends made elsewhere (the window) keep false.
  virtual bool flipY() const { return false; }
  // Makes this context current on the calling thread; false if the window system refused.
  // The Driver and readPixels call it, so several backends can live in one thread.
  virtual bool makeCurrent() const = 0;

 private:
  friend class DriverSession;
  // The GL state belongs to the context, not to one Driver: kept here so that a second
  // Driver (or a second draw) issues only what differs from what the context holds.
  std::shared_ptr<DriverState> driverState_;
};

struct BackendResult {
  std::unique_ptr<Backend> backend;
  std::string error;  // what failed, when backend is null (an environment fault: exit 3)
};

BackendResult createBackend(const BackendOptions& options);

// What EGL offers here, for `lightlab info`: client extensions, platforms, devices. Queries only
// (no display is initialized, no context made).
struct EglDeviceInfo {
  int index = 0;           // BackendOptions::eglDevice
  std::string extensions;  // eglQueryDeviceStringEXT(EGL_EXTENSIONS)
  std::string drmDevice;   // EGL_DRM_DEVICE_FILE_EXT, empty when none (a software device)
  bool software = false;   // EGL_MESA_device_software: Mesa's swrast (llvmpipe/softpipe)
};
struct EglInfo {
  std::string clientExtensions;        // eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS)
  std::vector<std::string> platforms;  // EGL_*_platform_* client extensions, e.g.
                                       // "EGL_MESA_platform_surfaceless", "EGL_EXT_platform_device"
  std::vector<EglDeviceInfo> devices;  // eglQueryDevicesEXT
  std::string error;                   // what could not be asked (no EGL, no device enumeration)
};
EglInfo queryEgl();

}  // namespace lightlab::gl
