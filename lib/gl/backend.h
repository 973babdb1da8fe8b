// Headless GL contexts. Public header: no GL header here (those stay in lib/gl's sources).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace lightlab::gl {

struct Api;           // the entry-point table (api.h, inside lib/gl)
struct DriverState;   // what the Driver last left in the context (driver.cpp)
class DriverSession;  // the Driver's state code, shared by every level (driver_session.h)

enum class PixelFormat { RGBA32F, RGBA8 };
enum class BackendKind { OSMesa, Egl };

// How the EGL backend's framebuffer object (drawn y-up by Mesa, where OSMesa's window-system
// buffer is drawn y-down) is made to give OSMesa's pixels.
enum class EglOrientation {
  // ClipControl where the context has it (GL 4.5 or GL_ARB_clip_control), else FlipProjection.
  Auto,
  // glClipControl(GL_UPPER_LEFT, GL_NEGATIVE_ONE_TO_ONE) once at creation: Mesa then sets the
  // FBO's viewport, facing and fill-rule tie-break (bottom_edge_rule) exactly as for OSMesa's
  // buffer. The Driver issues OSMesa's calls unchanged. Measured: every gallery scene bit-
  // identical to OSMesa, float and RGBA8, llvmpipe and softpipe.
  ClipControl,
  // The Driver flips what it draws (Backend::flipY): projection's y row negated, GL_CW front
  // face. Measured: identical to OSMesa on softpipe; on llvmpipe not where a pixel centre lies
  // exactly on an edge (attenuation, coloured-lights: the fill rule breaks the tie the other
  // way, since bottom_edge_rule follows the buffer's orientation, not the projection).
  FlipProjection,
  // A plain y-up FBO: yDown() false, rows reversed on read; the reference rasterizes y-up.
  YUp,
};

struct BackendOptions {
  BackendKind kind = BackendKind::OSMesa;
  std::string driver = "llvmpipe";  // Mesa's Gallium driver: llvmpipe | softpipe | zink (EGL only)
  int width = 512;
  int height = 512;
  PixelFormat format = PixelFormat::RGBA32F;
  int eglDevice = -1;  // EGL: -1 surfaceless, else EGL_EXT_platform_device index
  EglOrientation eglOrientation = EglOrientation::Auto;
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
  // Reads the colour buffer as RGBA float (8-bit buffers as x/255), row 0 at the top. Returns
  // what failed (the context not current, a GL error pending after glFinish or glReadPixels:
  // "glFinish: GL_INVALID_ENUM"), empty when the pixels are GL's.
  virtual std::string readPixels(float* rgba) const = 0;
  // The colour buffer as 8-bit RGBA (float buffers quantized), row 0 at the top; as readPixels.
  virtual std::string readPixels8(unsigned char* rgba) const = 0;
  // The colours of `count` pixels given as (x, y) pairs in `xy` (row 0 at the top, inside the
  // buffer), 4 values each, exactly as readPixels / readPixels8 give them there. By default
  // through a whole-buffer read; OSMesa picks them from its own buffer (no image-sized copy:
  // the probe level reads its probes' pixels this way, docs/performance.md, target 5).
  virtual std::string readPixelsAt(const int* xy, std::size_t count, float* rgba) const;
  virtual std::string readPixels8At(const int* xy, std::size_t count, unsigned char* rgba) const;
  // True when the image is rasterized y-down: OSMesa's window-system buffer, an FBO under
  // glClipControl(GL_UPPER_LEFT) or drawn flipped (flipY); false for a plain y-up FBO. The
  // reference rasterizes the same way.
  virtual bool yDown() const = 0;
  // True when the Driver must flip what it draws: the projection's y row negated and the front
  // face swapped (glFrontFace(GL_CW), so facing is unchanged), so that a y-up FBO holds the
  // image top row first, rasterized as OSMesa's y-down buffer (but for the fill rule's
  // tie-break: EglOrientation::FlipProjection). Not pure: backends made elsewhere keep false.
  virtual bool flipY() const { return false; }
  // Makes this context current on the calling thread; false if the window system refused.
  // The Driver and readPixels call it, so several backends can live in one thread.
  virtual bool makeCurrent() const = 0;

 protected:
  // Deletes the buffer objects the Driver filled in this context (DriverState::meshBuffers),
  // making the context current first when there are any. The OSMesa and EGL backends' own
  // destructors call it, before their context goes. (The window's per-frame Backend draws
  // from client arrays instead, scene_context.cpp: its context outlives every frame, and
  // buffers filled each frame leaked ~98 KB a frame on watt-kd-ks.)
  void releaseDriverObjects();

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

// The Gallium drivers lightlab runs GL on: llvmpipe and softpipe (OSMesa or EGL), and zink (GL
// on Vulkan, over lavapipe, Vulkan on the CPU: EGL only; docs/zink.md).
const std::vector<std::string>& galliumDrivers();
// The backend a driver runs on when none is asked for: EGL for zink (OSMesa with
// GALLIUM_DRIVER=zink crashes in Mesa 22.3.6), OSMesa for the others.
BackendKind defaultBackend(const std::string& driver);
// "" when `driver` can run on `kind`; else why not, naming the backend it needs.
std::string backendRefusal(const std::string& driver, BackendKind kind);
// The lavapipe Vulkan ICD that zink is pinned to (VK_ICD_FILENAMES), so that a machine with a
// GPU's Vulkan driver measures the same thing.
inline constexpr const char* kLavapipeIcd = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";
// The environment a driver needs, set before the process's first context (lib/ sets none:
// app/ does, for itself and for its children): GALLIUM_DRIVER, and for zink
// LIBGL_ALWAYS_SOFTWARE=1 (the software EGL display), VK_ICD_FILENAMES=kLavapipeIcd and a
// WAYLAND_DISPLAY that keeps libwayland's "XDG_RUNTIME_DIR is invalid" out of the output.
std::vector<std::pair<std::string, std::string>> driverEnvironment(const std::string& driver);
// "" when what the driver needs is installed; else what is missing (zink: lavapipe's ICD file,
// from Debian's mesa-vulkan-drivers). An environment fault: exit 3.
std::string driverMissing(const std::string& driver);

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
