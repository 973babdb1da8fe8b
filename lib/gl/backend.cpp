#include "gl/backend.h"

#include "gl/backends.h"

namespace lightlab::gl {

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
