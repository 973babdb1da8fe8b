#include "verify/outcome.h"

#include "image/image.h"

namespace lightlab::verify {

int imageWriteExit(const std::string& error) {
  return image::isModuleError(error) ? kExitEnvironment : kExitBadInput;
}

}  // namespace lightlab::verify
