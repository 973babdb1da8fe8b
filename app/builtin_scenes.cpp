#include "builtin_scenes.h"

namespace lightlab::app {

const BuiltinScene* findBuiltin(const std::string& name) {
  for (const auto& s : builtinScenes())
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace lightlab::app
