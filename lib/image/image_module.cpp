#include "image/image_module.h"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>

namespace lightlab::image {

std::string imageModulePath() {
  const char* override = std::getenv("LIGHTLAB_IMAGE_MODULE");
  if (override && *override) return override;
  return LIGHTLAB_IMAGE_MODULE_PATH;
}

ImageModule::ImageModule(const std::string& path) {
  const std::string what = kModuleErrorPrefix + path + ": ";
  // RTLD_LOCAL: OpenImageIO's libraries stay out of the global scope, so none of their
  // symbols can take the place of one the process already resolves (GL's in particular).
  handle_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle_) {
    const char* why = ::dlerror();
    error_ = what + (why ? why : "dlopen failed");
    return;
  }
  void* symbol = ::dlsym(handle_, LIGHTLAB_IMAGE_MODULE_ENTRY);
  if (!symbol) {
    const char* why = ::dlerror();
    error_ = what + (why ? why : "no entry " LIGHTLAB_IMAGE_MODULE_ENTRY);
    return;
  }
  // dlsym returns an object pointer: copied, not cast, into the function pointer.
  LightlabImageModuleEntry entry = nullptr;
  static_assert(sizeof entry == sizeof symbol);
  std::memcpy(&entry, &symbol, sizeof entry);
  const LightlabImageModule* table = entry();
  if (!table || table->version != LIGHTLAB_IMAGE_MODULE_VERSION) {
    error_ = what + "its entry table is version " +
             (table ? std::to_string(table->version) : "none") + ", this program needs " +
             std::to_string(LIGHTLAB_IMAGE_MODULE_VERSION);
    return;
  }
  table_ = table;
}

ImageModule::~ImageModule() {
  if (handle_) ::dlclose(handle_);
}

}  // namespace lightlab::image
