// EGL: a compatibility-profile context without a window, rendering into a framebuffer object.
// EGL_MESA_platform_surfaceless by default, EGL_EXT_platform_device for a chosen device. Entry
// points come from eglGetProcAddress (api.h), never from direct gl* calls.
//
// Measured here (Mesa 22.3.6, GLVND 1.6):
// - GALLIUM_DRIVER selects llvmpipe or softpipe for EGL too; Mesa reads it when a display is
//   initialized, and the surfaceless display is one per process (eglInitialize again is a no-op),
//   so as with OSMesa: one process per driver. A device display initialized later reads it
//   afresh; the renderer check below catches any mix-up.
// - Mesa draws an FBO y-up and OSMesa's buffer y-down; glClipControl(GL_UPPER_LEFT) makes Mesa
//   set the FBO's viewport, facing and fill-rule tie-break as for OSMesa's buffer, so the same
//   calls give the same pixels, bit for bit (EglOrientation, backend.h).
// - An OSMesa context and an EGL context share Mesa's libglapi dispatch. After OSMesaMakeCurrent,
//   eglGetCurrentContext still names the EGL context, but GL calls reach the OSMesa one, and
//   eglMakeCurrent with the context EGL believes current is a no-op. makeCurrent() therefore
//   checks which context GL calls reach (our FBO's binding) and, when it is not ours, releases
//   and binds again.
#define EGL_NO_X11  // eglplatform.h: no X11 headers, lightlab uses no native window types
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "gl/api.h"
#include "gl/backend.h"
#include "gl/backends.h"
#include "gl/readback.h"

#include <sstream>
#include <vector>

namespace lightlab::gl {
namespace {

std::string eglErrorName(EGLint error) {
  switch (error) {
#define LIGHTLAB_EGL_ERROR(name) \
  case name:                     \
    return #name;
    LIGHTLAB_EGL_ERROR(EGL_SUCCESS)
    LIGHTLAB_EGL_ERROR(EGL_NOT_INITIALIZED)
    LIGHTLAB_EGL_ERROR(EGL_BAD_ACCESS)
    LIGHTLAB_EGL_ERROR(EGL_BAD_ALLOC)
    LIGHTLAB_EGL_ERROR(EGL_BAD_ATTRIBUTE)
    LIGHTLAB_EGL_ERROR(EGL_BAD_CONFIG)
    LIGHTLAB_EGL_ERROR(EGL_BAD_CONTEXT)
    LIGHTLAB_EGL_ERROR(EGL_BAD_CURRENT_SURFACE)
    LIGHTLAB_EGL_ERROR(EGL_BAD_DISPLAY)
    LIGHTLAB_EGL_ERROR(EGL_BAD_MATCH)
    LIGHTLAB_EGL_ERROR(EGL_BAD_NATIVE_PIXMAP)
    LIGHTLAB_EGL_ERROR(EGL_BAD_NATIVE_WINDOW)
    LIGHTLAB_EGL_ERROR(EGL_BAD_PARAMETER)
    LIGHTLAB_EGL_ERROR(EGL_BAD_SURFACE)
    LIGHTLAB_EGL_ERROR(EGL_CONTEXT_LOST)
    LIGHTLAB_EGL_ERROR(EGL_BAD_DEVICE_EXT)
#undef LIGHTLAB_EGL_ERROR
    default:
      break;
  }
  std::ostringstream hex;
  hex << "0x" << std::hex << error;
  return hex.str();
}

std::string eglFailure(const std::string& what) {
  return what + " failed: " + eglErrorName(eglGetError());
}

bool hasExtension(const char* list, const std::string& name) {
  if (list == nullptr) return false;
  std::istringstream words(list);
  std::string word;
  while (words >> word)
    if (word == name) return true;
  return false;
}

struct EglEntryPoints {
  PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay = nullptr;
  PFNEGLQUERYDEVICESEXTPROC queryDevices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC queryDeviceString = nullptr;
};

EglEntryPoints eglEntryPoints() {
  EglEntryPoints p;
  p.getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  p.queryDevices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  p.queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  return p;
}

std::vector<EGLDeviceEXT> listDevices(const EglEntryPoints& p) {
  EGLint count = 0;
  if (p.queryDevices == nullptr || !p.queryDevices(0, nullptr, &count) || count <= 0) return {};
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (!p.queryDevices(count, devices.data(), &count)) return {};
  devices.resize(std::size_t(count));
  return devices;
}

std::string glString(const Api& api, GLenum name) {
  const GLubyte* text = api.glGetString(name);
  return text ? reinterpret_cast<const char*>(text) : std::string();
}

class EglBackend final : public Backend {
 public:
  EglBackend(EGLDisplay display, const BackendOptions& options)
      : display_(display),
        width_(options.width),
        height_(options.height),
        format_(options.format),
        orientation_(options.eglOrientation) {}

  ~EglBackend() override {
    if (context_ == EGL_NO_CONTEXT) return;
    if (fbo_ != 0 && makeCurrent()) {
      releaseDriverObjects();
      api_.glBindFramebuffer(GL_FRAMEBUFFER, 0);
      api_.glDeleteFramebuffers(1, &fbo_);
      const GLuint renderbuffers[2] = {colour_, depth_};
      api_.glDeleteRenderbuffers(2, renderbuffers);
    }
    if (eglGetCurrentContext() == context_)
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    // The display stays initialized: every EGL backend of the process shares it, and this
    // Mesa has no EGL_KHR_display_reference to count its users (Mesa finishes it at exit).
  }
  EglBackend(const EglBackend&) = delete;
  EglBackend& operator=(const EglBackend&) = delete;

  // Creates the context and the framebuffer object; an error string on failure.
  std::string start(const std::string& driver, bool checkDriver) {
    if (!eglBindAPI(EGL_OPENGL_API)) return eglFailure("eglBindAPI(EGL_OPENGL_API)");
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!hasExtension(extensions, "EGL_KHR_surfaceless_context"))
      return "the EGL display lacks EGL_KHR_surfaceless_context (a context without a surface)";
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(extensions, "EGL_KHR_no_config_context") &&
        !hasExtension(extensions, "EGL_MESA_configless_context")) {
      const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint count = 0;
      if (!eglChooseConfig(display_, wanted, &config, 1, &count) || count < 1)
        return eglFailure("eglChooseConfig(EGL_OPENGL_BIT)");
    }
    // Fixed-function lighting needs the compatibility profile (GL 3.2+ core has none).
    const EGLint compatibility[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, compatibility);
    if (context_ == EGL_NO_CONTEXT)
      return eglFailure("eglCreateContext (OpenGL, compatibility profile)");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      return eglFailure("eglMakeCurrent (surfaceless)");
    std::string missing = loadApi(
        api_, [](const char* name) { return reinterpret_cast<Proc>(eglGetProcAddress(name)); },
        true);
    if (!missing.empty()) return missing;
    info_.renderer = glString(api_, GL_RENDERER);
    info_.version = glString(api_, GL_VERSION);
    info_.vendor = glString(api_, GL_VENDOR);
    info_.backend = "egl";
    if (checkDriver && info_.renderer.rfind(driver, 0) != 0)
      return "asked for " + driver + ", got " + info_.renderer +
             ": Mesa's EGL reads GALLIUM_DRIVER when the display is first initialized (set it "
             "before the first context; one process per driver; on a machine with a GPU, "
             "LIBGL_ALWAYS_SOFTWARE=1 or the software EGL device)";
    return makeFramebuffer();
  }

  const Api& api() const override { return api_; }
  ContextInfo info() const override { return info_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  PixelFormat format() const override { return format_; }
  // Under clip control or drawn flipped, the FBO is rasterized as OSMesa's y-down buffer
  // (EglOrientation in backend.h).
  bool yDown() const override { return orientation_ != EglOrientation::YUp; }
  bool flipY() const override { return orientation_ == EglOrientation::FlipProjection; }

  bool makeCurrent() const override {
    eglBindAPI(EGL_OPENGL_API);  // eglGetCurrentContext answers for the bound API
    if (eglGetCurrentContext() == context_) {
      // EGL believes ours is current; GL calls may still reach an OSMesa context made current
      // since (shared libglapi, see the top of this file). Ours has its FBO bound.
      GLint bound = 0;
      api_.glGetIntegerv(GL_FRAMEBUFFER_BINDING, &bound);
      if (bound == GLint(fbo_) && fbo_ != 0) return true;
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    return eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE;
  }

  std::string readPixels(float* rgba) const override {
    if (format_ == PixelFormat::RGBA8) {
      std::vector<unsigned char> bytes(pixelCount() * 4);
      if (std::string error = read(GL_UNSIGNED_BYTE, bytes.data(), 1); !error.empty()) return error;
      bytesToFloats(bytes.data(), rgba, bytes.size());  // as OSMesa's backend does
      return {};
    }
    return read(GL_FLOAT, rgba, sizeof(float));
  }

  std::string readPixels8(unsigned char* rgba) const override {
    if (format_ == PixelFormat::RGBA8) return read(GL_UNSIGNED_BYTE, rgba, 1);
    std::vector<float> floats(pixelCount() * 4);
    if (std::string error = read(GL_FLOAT, floats.data(), sizeof(float)); !error.empty())
      return error;
    quantizeToBytes(floats.data(), rgba, floats.size());  // as image::quantize does
    return {};
  }

 private:
  std::size_t pixelCount() const { return std::size_t(width_) * std::size_t(height_); }

  std::string makeFramebuffer() {
    api_.glGenFramebuffers(1, &fbo_);
    api_.glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    api_.glGenRenderbuffers(1, &colour_);
    api_.glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    api_.glRenderbufferStorage(
        GL_RENDERBUFFER, format_ == PixelFormat::RGBA32F ? GL_RGBA32F : GL_RGBA8, width_, height_);
    api_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    api_.glGenRenderbuffers(1, &depth_);
    api_.glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    api_.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_, height_);
    api_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    api_.glBindRenderbuffer(GL_RENDERBUFFER, 0);
    const GLenum status = api_.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      return "framebuffer object incomplete (" + enumName(status) + ") for a " +
             std::to_string(width_) + "x" + std::to_string(height_) + " " +
             (format_ == PixelFormat::RGBA32F ? "GL_RGBA32F" : "GL_RGBA8") + " buffer";
    const GLenum error = api_.glGetError();
    if (error != GL_NO_ERROR) return "setting up the framebuffer object: " + enumName(error);
    GLint depthBits = 0;
    api_.glGetIntegerv(GL_DEPTH_BITS, &depthBits);
    if (depthBits < 24)
      return "the framebuffer object has a " + std::to_string(depthBits) +
             "-bit depth buffer, asked for 24";
    // A surfaceless context starts with a 0×0 viewport; the Driver takes GL's initial state to
    // be a viewport covering the buffer, as a window-system buffer's is.
    api_.glViewport(0, 0, width_, height_);
    return orient();
  }

  // GL_ARB_clip_control is core in GL 4.5 (llvmpipe); softpipe's 3.3 context lists it.
  bool hasClipControl() const {
    const std::string version = info_.version;
    const bool gl45 =
        version.size() >= 3 && (version[0] > '4' || (version[0] == '4' && version[2] >= '5'));
    const GLubyte* extensions = api_.glGetString(GL_EXTENSIONS);
    return gl45 || hasExtension(reinterpret_cast<const char*>(extensions), "GL_ARB_clip_control");
  }

  std::string orient() {
    if (orientation_ == EglOrientation::Auto)
      orientation_ =
          hasClipControl() ? EglOrientation::ClipControl : EglOrientation::FlipProjection;
    if (orientation_ != EglOrientation::ClipControl) return {};
    if (!hasClipControl() || api_.glClipControl == nullptr)
      return "EglOrientation::ClipControl asked for, but " + info_.renderer + " (" + info_.version +
             ") has no GL_ARB_clip_control";
    // Window y counted from the top (ARB_clip_control): Mesa flips the FBO's viewport, facing
    // and edge rule back to what it uses for a window-system buffer.
    api_.glClipControl(GL_UPPER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    const GLenum error = api_.glGetError();
    if (error != GL_NO_ERROR) return "glClipControl(GL_UPPER_LEFT): " + enumName(error);
    return {};
  }

  // glReadPixels gives the FBO's rows in memory order, GL's y = 0 first: the image's top row
  // under clip control or drawn flipped, its bottom row for a plain y-up FBO.
  std::string read(GLenum type, void* out, std::size_t channelBytes) const {
    if (!makeCurrent()) return "cannot make the EGL context current to read its pixels";
    api_.glFinish();
    if (const GLenum error = api_.glGetError(); error != GL_NO_ERROR)
      return "glFinish: " + enumName(error);
    api_.glReadPixels(0, 0, width_, height_, GL_RGBA, type, out);  // rows of 4·channel bytes:
                                                                   // aligned for PACK_ALIGNMENT 4
    if (const GLenum error = api_.glGetError(); error != GL_NO_ERROR)
      return "glReadPixels: " + enumName(error);
    if (orientation_ == EglOrientation::YUp) reverseRows(out, width_, height_, 4 * channelBytes);
    return {};
  }

  EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
  int width_, height_;
  PixelFormat format_;
  EglOrientation orientation_;
  GLuint fbo_ = 0, colour_ = 0, depth_ = 0;
  Api api_;
  ContextInfo info_;
};

}  // namespace

EglInfo queryEgl() {
  EglInfo info;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client == nullptr) {
    info.error =
        "no EGL client extensions (EGL_EXT_client_extensions): " + eglErrorName(eglGetError());
    return info;
  }
  info.clientExtensions = client;
  std::istringstream words(client);
  std::string word;
  while (words >> word)
    if (word.find("_platform_") != std::string::npos &&
        word.find("_platform_base") == std::string::npos)
      info.platforms.push_back(word);
  const EglEntryPoints p = eglEntryPoints();
  if (p.queryDevices == nullptr || p.queryDeviceString == nullptr) {
    info.error = "no EGL device enumeration (EGL_EXT_device_enumeration, EGL_EXT_device_query)";
    return info;
  }
  const std::vector<EGLDeviceEXT> devices = listDevices(p);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    EglDeviceInfo d;
    d.index = int(i);
    const char* ext = p.queryDeviceString(devices[i], EGL_EXTENSIONS);
    d.extensions = ext ? ext : "";
    d.software = hasExtension(ext, "EGL_MESA_device_software");
    if (hasExtension(ext, "EGL_EXT_device_drm")) {
      const char* file = p.queryDeviceString(devices[i], EGL_DRM_DEVICE_FILE_EXT);
      d.drmDevice = file ? file : "";
    }
    info.devices.push_back(d);
  }
  return info;
}

BackendResult createEglBackend(const BackendOptions& options) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const EglEntryPoints p = eglEntryPoints();
  if (p.getPlatformDisplay == nullptr || !hasExtension(client, "EGL_EXT_platform_base"))
    return {nullptr, "EGL has no platform displays (EGL_EXT_platform_base)"};
  EGLDisplay display = EGL_NO_DISPLAY;
  bool software = true;  // a Mesa software driver: the renderer must be the one asked for
  if (options.eglDevice < 0) {
    if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
      return {nullptr, "EGL lacks EGL_MESA_platform_surfaceless (Mesa's libEGL_mesa)"};
    display = p.getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  } else {
    if (!hasExtension(client, "EGL_EXT_platform_device"))
      return {nullptr, "EGL lacks EGL_EXT_platform_device"};
    const std::vector<EGLDeviceEXT> devices = listDevices(p);
    if (std::size_t(options.eglDevice) >= devices.size())
      return {nullptr, "EGL device " + std::to_string(options.eglDevice) + " does not exist (" +
                           std::to_string(devices.size()) + " found; `lightlab info` lists them)"};
    const EGLDeviceEXT device = devices[std::size_t(options.eglDevice)];
    software =
        hasExtension(p.queryDeviceString(device, EGL_EXTENSIONS), "EGL_MESA_device_software");
    display = p.getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
  }
  if (display == EGL_NO_DISPLAY) return {nullptr, eglFailure("eglGetPlatformDisplayEXT")};
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    std::string error = eglFailure("eglInitialize");
    // Measured: a zink without a working Vulkan driver fails here ("ZINK: vkCreateInstance
    // failed" from Mesa, then EGL_NOT_INITIALIZED).
    if (options.driver == "zink")
      error += ": zink found no working Vulkan device (lavapipe's ICD " +
               std::string(kLavapipeIcd) +
               ", pinned by VK_ICD_FILENAMES, did not start; Debian: mesa-vulkan-drivers)";
    return {nullptr, error};
  }
  auto backend = std::make_unique<EglBackend>(display, options);
  std::string error = backend->start(options.driver, software);
  if (!error.empty()) return {nullptr, error};
  return {std::move(backend), {}};
}

}  // namespace lightlab::gl
