// The gallery scenes compiled into the binary (app/scenes/*.toml).
#pragma once

#include <string>
#include <vector>

namespace lightlab::app {

struct BuiltinScene {
  const char* name;  // file stem, e.g. "watt-kd-ks"
  const char* text;  // the TOML source
};

const std::vector<BuiltinScene>& builtinScenes();  // sorted by name
const BuiltinScene* findBuiltin(const std::string& name);

}  // namespace lightlab::app
