#include "gl/window_gl.h"

namespace lightlab::gl {

std::string loadWindowApi(WindowApi& api, const ProcLoader& load) {
  std::string missing;
  auto note = [&missing](const char* name) {
    missing += missing.empty() ? "" : ", ";
    missing += name;
  };
#define LIGHTLAB_WINDOW_LOAD_CORE(name)                         \
  api.name = reinterpret_cast<decltype(api.name)>(load(#name)); \
  if (api.name == nullptr) note(#name);
#define LIGHTLAB_WINDOW_LOAD_EXT(name, type)      \
  api.name = reinterpret_cast<type>(load(#name)); \
  if (api.name == nullptr) note(#name);
  LIGHTLAB_WINDOW_CORE_ENTRY_POINTS(LIGHTLAB_WINDOW_LOAD_CORE)
  LIGHTLAB_WINDOW_EXT_ENTRY_POINTS(LIGHTLAB_WINDOW_LOAD_EXT)
#undef LIGHTLAB_WINDOW_LOAD_CORE
#undef LIGHTLAB_WINDOW_LOAD_EXT
  return missing.empty() ? std::string() : "GL entry points not found: " + missing;
}

}  // namespace lightlab::gl
