// The scene loader under fuzzing: any bytes in, diagnostics or a valid scene out, never a crash,
// an exception, a hang or undefined behaviour. The same entry point runs under libFuzzer
// (LIGHTLAB_FUZZ=ON, clang) and under replay_main.cpp over the saved corpus (every build).
#include "scene/load.h"
#include "scene/mesh.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

using namespace lightlab::scene;

// Meshes are generated only up to this many triangles per input: a valid scene may ask for
// 16 M (kMaxSceneTriangles), and generating those is slow, not wrong (limits are checked
// by the loader, which runs on every input).
constexpr std::size_t kMaxFuzzTriangles = 20'000;

// An invariant that fails is a bug: abort, so that libFuzzer saves the input as a crash.
void require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "scene_fuzz: invariant violated: %s\n", what);
  std::abort();
}

void checkDiagnostics(const LoadResult& result, std::string_view text) {
  // The loader's contract (load.h): a scene exactly when there is no error.
  require(result.ok() == result.diagnostics.empty(), "scene set exactly when no diagnostics");
  std::size_t lines = 1;
  for (char c : text) lines += c == '\n';
  for (const Diagnostic& d : result.diagnostics) {
    require(d.file == "fuzz.toml", "diagnostic names the file given");
    // Text, not a file: every error has a place, 1-based, inside the text (or just past it).
    require(d.line >= 1 && std::size_t(d.line) <= lines + 1, "diagnostic line inside the text");
    require(d.column >= 1, "diagnostic column is 1-based");
    require(!d.message.empty(), "diagnostic has a message");
    const std::string formatted = d.format();
    require(formatted.find("error: ") != std::string::npos, "formatted diagnostic says error");
  }
}

void checkScene(const Scene& scene) {
  // What the loader promises to the renderers (load.h limits, GL_MAX_LIGHTS).
  require(scene.image.width >= 1 && scene.image.width <= kMaxImageSide, "image width in range");
  require(scene.image.height >= 1 && scene.image.height <= kMaxImageSide, "image height in range");
  require(static_cast<long long>(scene.image.width) * scene.image.height <= kMaxImagePixels,
          "image pixels in range");
  require(scene.lights.size() <= static_cast<std::size_t>(kMaxLights), "at most 8 lights");
  require(scene.objects.size() <= static_cast<std::size_t>(kMaxObjects), "objects in range");
  long long triangles = 0;
  for (const Object& object : scene.objects) {
    triangles += static_cast<long long>(triangleCount(object.mesh));
    if (object.lights) {
      for (int i : *object.lights)
        require(i >= 0 && static_cast<std::size_t>(i) < scene.lights.size(),
                "object lights name existing lights");
    }
  }
  require(triangles <= kMaxSceneTriangles, "triangles in range");
  (void)scene.key();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) (void)scene.key(i);
  (void)glRefusals(scene);

  if (static_cast<std::size_t>(triangles) > kMaxFuzzTriangles) return;
  // What the GL driver and the reference read: arrays that agree and stay in range, and finite
  // geometry (the mesh parameters were validated, so a NaN here is a generator bug).
  const PreparedScene prepared = prepare(scene, 16, 16);
  require(prepared.objects.size() == scene.objects.size(), "one prepared object per object");
  for (std::size_t k = 0; k < prepared.objects.size(); ++k) {
    const Mesh* mesh = prepared.objects[k].mesh.get();
    require(mesh != nullptr, "every object has a mesh");
    require(mesh->normals.size() == mesh->positions.size(), "a normal per position");
    require(mesh->indices.size() % 3 == 0, "indices come in triangles");
    require(mesh->triangleCount() == triangleCount(scene.objects[k].mesh),
            "triangleCount agrees with the generator");
    for (std::uint32_t index : mesh->indices)
      require(index < mesh->positions.size(), "indices in range");
    for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
      for (int c = 0; c < 3; ++c) {
        require(std::isfinite(mesh->positions[v][c]), "finite positions");
        require(std::isfinite(mesh->normals[v][c]), "finite normals");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const LoadResult result = parseScene(text, "fuzz.toml");
  checkDiagnostics(result, text);
  if (result.scene) checkScene(*result.scene);
  return 0;
}
