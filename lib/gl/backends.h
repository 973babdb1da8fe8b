// The backends createBackend chooses from. Internal to lib/gl.
#pragma once

#include "gl/backend.h"

namespace lightlab::gl {

// Both expect options already checked by createBackend (driver name, size).
BackendResult createOSMesaBackend(const BackendOptions& options);
BackendResult createEglBackend(const BackendOptions& options);

}  // namespace lightlab::gl
