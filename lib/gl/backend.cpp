#include "gl/backend.h"

#include "gl/backends.h"

#include <cstring>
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

BackendResult createBackend(const BackendOptions& options) {
  // Mesa's Gallium software drivers; GALLIUM_DRIVER picks one for OSMesa and for EGL alike.
  if (options.driver != "llvmpipe" && options.driver != "softpipe")
    return {nullptr, "unknown Gallium driver '" + options.driver + "' (llvmpipe or softpipe)"};
  if (options.width < 1 || options.height < 1)
    return {nullptr, "bad buffer size " + std::to_string(options.width) + "x" +
                         std::to_string(options.height)};
  return options.kind == BackendKind::Egl ? createEglBackend(options)
                                          : createOSMesaBackend(options);
}

}  // namespace lightlab::gl
