// lightlab check SCENE…: validate scene files without any GL.
#include "common.h"

#include "scene/mesh.h"

#include <iostream>
#include <string>

namespace lightlab::app {
namespace {

struct CheckArgs {
  std::vector<std::string> scenes;
  bool quiet = false;
};

int runCheck(const CheckArgs& a) {
  int bad = 0;
  for (const auto& arg : a.scenes) {
    auto scene = loadSceneArg(arg);
    if (!scene) {
      ++bad;
      continue;
    }
    if (!a.quiet) {
      std::size_t triangles = 0;
      for (const auto& o : scene->objects) triangles += scene::triangleCount(o.mesh);
      auto count = [](std::size_t n, const char* one, const char* many) {
        return std::to_string(n) + " " + (n == 1 ? one : many);
      };
      std::cout << arg << ": ok (" << count(scene->lights.size(), "light", "lights") << ", "
                << count(scene->objects.size(), "object", "objects") << ", "
                << count(triangles, "triangle", "triangles")
                << (scene::glRefusals(*scene).empty() ? "" : ", reference only") << ")\n";
    }
  }
  return bad ? kExitBadInput : kExitOk;
}

}  // namespace

Runner addCheck(CLI::App& cmd) {
  auto a = std::make_shared<CheckArgs>();
  cmd.footer("Exit status: 0 every file is a valid scene; 2 one is not (file:line:col: why).");
  cmd.add_option("scenes", a->scenes, "scene files (or built-in names)")->required();
  cmd.add_flag("-q,--quiet", a->quiet, "print only errors");
  return [a] { return runCheck(*a); };
}

}  // namespace lightlab::app
