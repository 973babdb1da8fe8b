// What the benchmarks share: the gallery's scenes, synthetic scenes of a chosen size, clocks,
// and a genuine GL frame (lib/gl as it is: gl::createBackend, gl::Driver::draw).
#pragma once

#include "gl/backend.h"
#include "gl/driver.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace lightlab::bench {

// CPU time of the whole process (every thread), seconds.
inline double cpuNow() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

inline double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Every scene file of app/scenes, sorted by name.
inline std::vector<scene::Scene> gallery() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(LIGHTLAB_SOURCE_DIR "/app/scenes"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<scene::Scene> scenes;
  for (const auto& f : files) {
    scene::LoadResult r = scene::loadScene(f.string());
    if (!r.scene) throw std::runtime_error(f.string() + ": does not load");
    r.scene->name = f.stem().string();
    scenes.push_back(std::move(*r.scene));
  }
  return scenes;
}

inline const scene::Scene& galleryScene(const std::string& name) {
  static const std::vector<scene::Scene> scenes = gallery();
  for (const auto& s : scenes)
    if (s.name == name) return s;
  throw std::runtime_error("no gallery scene " + name);
}

// A 4×4 grid of spheres lit by one directional light, Gouraud shaded, ortho: 16 · 2·S·(T−1)
// triangles for `slices` S and `stacks` T (the cost model of watt-kd-ks, at any size).
inline scene::Scene sphereGrid(int slices, int stacks) {
  const std::string text = R"([image]
width = 1024
height = 1024
[camera]
projection = "ortho"
eye = [0.0, 0.0, 10.0]
ortho = [-5.5, 5.5, -5.5, 5.5]
near = 0.1
far = 20.0
[model]
ambient = [0.3, 0.3, 0.3, 1.0]
[[lights]]
position = [-1.0, 1.0, 1.0, 0.0]
diffuse = [0.75, 0.75, 0.75, 1.0]
specular = [0.75, 0.75, 0.75, 1.0]
[[grids]]
mesh = "sphere"
slices = )" + std::to_string(slices) +
                           "\nstacks = " + std::to_string(stacks) + R"(
rotate = [-90.0, 1.0, 0.0, 0.0]
[grids.material]
ambient = [0.7, 0.7, 0.7, 1.0]
diffuse = [0.6, 0.6, 0.6, 1.0]
specular = [0.5, 0.5, 0.5, 1.0]
shininess = 10.0
[grids.columns]
count = 4
[grids.rows]
count = 4
)";
  scene::LoadResult r = scene::parseScene(text, "sphere-grid.toml");
  if (!r.scene) throw std::runtime_error("sphere grid: " + r.diagnostics.front().format());
  r.scene->name = "sphere-grid";
  return std::move(*r.scene);
}

inline std::size_t triangleCount(const scene::PreparedScene& p) {
  std::size_t n = 0;
  for (const auto& o : p.objects)
    if (o.mesh) n += o.mesh->triangleCount();
  return n;
}

// llvmpipe drawing one frame of a prepared scene into an RGBA32F OSMesa buffer, as `compare`
// and `render` do (app/common.cpp renderGl: gl::DrawOptions{false}, no trace data: copying the
// meshes into the CallTrace is `trace`'s cost, not a frame's), then read back into a buffer
// kept between frames.
class GlFrame {
 public:
  // bufferObjects: the meshes in buffer objects (the Driver's default), else client arrays.
  GlFrame(const scene::Scene& scene, const scene::PreparedScene& prepared, bool traceData = false,
          bool bufferObjects = true)
      : scene_(scene), prepared_(prepared) {
    gl::BackendOptions o;
    o.width = prepared.width;
    o.height = prepared.height;
    o.format = gl::PixelFormat::RGBA32F;
    gl::BackendResult r = gl::createBackend(o);
    if (!r.backend) throw std::runtime_error("no GL context: " + r.error);
    backend_ = std::move(r.backend);
    pixels_.resize(std::size_t(prepared.width) * std::size_t(prepared.height) * 4);
    options_.traceData = traceData;
    options_.bufferObjects = bufferObjects;
  }
  void draw() {
    gl::Driver driver(*backend_);
    const gl::DrawResult d = driver.draw(scene_, prepared_, options_);
    if (!d.ok()) throw std::runtime_error("GL: " + d.error);
    backend_->readPixels(pixels_.data());  // glFinish, then the copy
  }
  const std::vector<float>& pixels() const { return pixels_; }

 private:
  const scene::Scene& scene_;
  const scene::PreparedScene& prepared_;
  std::unique_ptr<gl::Backend> backend_;
  std::vector<float> pixels_;
  gl::DrawOptions options_;
};

}  // namespace lightlab::bench
