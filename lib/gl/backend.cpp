#include "gl/backend.h"

#include "gl/backends.h"

#include <cstring>
#include <filesystem>
#include <vector>

namespace lightlab::gl {

std::string Backend::readPixelsAt(const int* xy, std::size_t count, float* rgba) const {
  std::vector<float> all(std::size_t(width()) * std::size_t(height()) * 4);
  if (std::string error = readPixels(all.data()); !error.empty()) return error;
  for (std::size_t i = 0; i < count; ++i)
    std::memcpy(
        rgba + 4 * i,
        &all[(std::size_t(xy[2 * i + 1]) * std::size_t(width()) + std::size_t(xy[2 * i])) * 4],
        4 * sizeof(float));
  return {};
}

std::string Backend::readPixels8At(const int* xy, std::size_t count, unsigned char* rgba) const {
  std::vector<unsigned char> all(std::size_t(width()) * std::size_t(height()) * 4);
  if (std::string error = readPixels8(all.data()); !error.empty()) return error;
  for (std::size_t i = 0; i < count; ++i)
    std::memcpy(
        rgba + 4 * i,
        &all[(std::size_t(xy[2 * i + 1]) * std::size_t(width()) + std::size_t(xy[2 * i])) * 4], 4);
  return {};
}

const std::vector<std::string>& galliumDrivers() {
  static const std::vector<std::string> names{"llvmpipe", "softpipe", "zink"};
  return names;
}

BackendKind defaultBackend(const std::string& driver) {
  return driver == "zink" ? BackendKind::Egl : BackendKind::OSMesa;
}

std::string backendRefusal(const std::string& driver, BackendKind kind) {
  // Measured: OSMesa with GALLIUM_DRIVER=zink ends in SIGSEGV at its first context (Mesa
  // 22.3.6); zink is a driver of EGL's here.
  if (driver == "zink" && kind == BackendKind::OSMesa)
    return "zink runs only through EGL (--backend egl): OSMesa with GALLIUM_DRIVER=zink crashes "
           "in Mesa 22.3.6";
  return {};
}

std::vector<std::pair<std::string, std::string>> driverEnvironment(const std::string& driver) {
  std::vector<std::pair<std::string, std::string>> env{{"GALLIUM_DRIVER", driver}};
  if (driver == "zink") {
    // Mesa's EGL takes zink only for its software display (without it, it looks for a GPU's
    // DRI driver first); the ICD pinned to lavapipe's.
    env.emplace_back("LIBGL_ALWAYS_SOFTWARE", "1");
    env.emplace_back("VK_ICD_FILENAMES", kLavapipeIcd);
    // Measured: zink's start calls libwayland-client, which prints "error: XDG_RUNTIME_DIR is
    // invalid or not set in the environment." twice where it is unset (a CI job, a service).
    // A WAYLAND_DISPLAY that is an absolute path is used as it is, without XDG_RUNTIME_DIR, and
    // one that cannot be a socket fails silently; a headless context needs no Wayland.
    env.emplace_back("WAYLAND_DISPLAY", "/dev/null/lightlab-headless-no-wayland");
  }
  return env;
}

std::string driverMissing(const std::string& driver) {
  if (driver != "zink") return {};
  std::error_code ec;
  if (std::filesystem::is_regular_file(kLavapipeIcd, ec)) return {};
  return std::string("zink needs lavapipe's Vulkan ICD ") + kLavapipeIcd +
         ", which is not there (Debian: apt-get install mesa-vulkan-drivers)";
}

BackendResult createBackend(const BackendOptions& options) {
  // Mesa's Gallium drivers; GALLIUM_DRIVER picks one for OSMesa and for EGL alike.
  bool known = false;
  for (const std::string& d : galliumDrivers()) known = known || d == options.driver;
  if (!known)
    return {nullptr,
            "unknown Gallium driver '" + options.driver + "' (llvmpipe, softpipe or zink)"};
  if (std::string refusal = backendRefusal(options.driver, options.kind); !refusal.empty())
    return {nullptr, refusal};
  if (std::string missing = driverMissing(options.driver); !missing.empty())
    return {nullptr, missing};
  if (options.width < 1 || options.height < 1)
    return {nullptr, "bad buffer size " + std::to_string(options.width) + "x" +
                         std::to_string(options.height)};
  return options.kind == BackendKind::Egl ? createEglBackend(options)
                                          : createOSMesaBackend(options);
}

}  // namespace lightlab::gl
