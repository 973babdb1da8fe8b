#include "common.h"

#include "process.h"

#include "builtin_scenes.h"
#include "gl/driver.h"
#include "scene/prepared.h"

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace lightlab::app {

std::optional<scene::Scene> loadSceneArg(const std::string& arg, std::string* text) {
  scene::LoadResult result;
  std::string source;
  if (std::filesystem::exists(arg) || arg.find('/') != std::string::npos ||
      arg.ends_with(".toml")) {
    // The loader refuses directories and files over its size limit before reading them.
    result = scene::loadScene(arg, &source);
    if (result.scene) {
      result.scene->name = std::filesystem::path(arg).stem().string();
      result.scene->sourcePath = arg;
    }
  } else if (const BuiltinScene* b = findBuiltin(arg)) {
    source = b->text;
    result = scene::parseScene(source, std::string("scenes/") + b->name + ".toml");
    if (result.scene) result.scene->name = b->name;
  } else {
    std::cerr << "lightlab: error: '" << arg
              << "' is neither a scene file nor a built-in scene (lightlab gallery --list)\n";
    return std::nullopt;
  }
  for (const auto& d : result.diagnostics) std::cerr << d.format() << "\n";
  if (text) *text = source;
  return result.scene;
}

std::optional<std::vector<scene::Scene>> loadGallery() {
  std::vector<scene::Scene> scenes;
  for (const auto& b : builtinScenes()) {
    auto s = loadSceneArg(b.name);
    if (!s) return std::nullopt;
    scenes.push_back(std::move(*s));
  }
  return scenes;
}

bool parseSize(const std::string& text, int& width, int& height, std::string& error) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
    error = "--size '" + text + "': expected WxH, e.g. 1024x1024";
    return false;
  }
  if (w < 1 || h < 1 || w > 16384 || h > 16384 || std::int64_t(w) * h > (std::int64_t(1) << 26)) {
    error = "--size " + text + ": each side must be in [1, 16384] and the area at most 64 Mpixels";
    return false;
  }
  width = w;
  height = h;
  return true;
}

void selectDriver(const std::string& driver) {
  // OSMesa reads GALLIUM_DRIVER once, at the first context: set it before any context exists.
  ::setenv("GALLIUM_DRIVER", driver.c_str(), 1);
}

std::string selfPath() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

std::string checkedInListFile(const std::string& name) {
  std::vector<std::filesystem::path> candidates{std::filesystem::path("tests") / name};
  const std::filesystem::path self = selfPath();
  if (!self.empty())
    candidates.push_back(self.parent_path().parent_path().parent_path() / "tests" / name);
  for (const auto& p : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
  }
  return "";
}

std::string sceneHash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string cpuFeatures() {
  std::string f;
  __builtin_cpu_init();
  if (__builtin_cpu_supports("fma")) f += "fma ";
  if (__builtin_cpu_supports("avx2")) f += "avx2 ";
  if (__builtin_cpu_supports("avx512f")) f += "avx512f ";
  if (!f.empty()) f.pop_back();
  return f.empty() ? "none" : f;
}

int imageWriteExit(const std::string& error) {
  return image::isModuleError(error) ? kExitEnvironment : kExitBadInput;
}

image::Metadata metadataFor(const Provenance& p) {
  image::Metadata m;
  m.attributes = {{"lightlab:GL_RENDERER", p.renderer},
                  {"lightlab:GL_VERSION", p.version},
                  {"lightlab:commit", p.commit},
                  {"lightlab:cpu", p.cpuFeatures},
                  {"lightlab:LP_NUM_THREADS", p.lpNumThreads},
                  {"lightlab:scene_hash", p.sceneHash},
                  {"lightlab:values", "linear"}};
  return m;
}

std::string versionString() {
  return std::string("lightlab ") + LIGHTLAB_VERSION + " (commit " + LIGHTLAB_COMMIT + ")";
}

Progress::Progress(std::string what, std::size_t total)
    : what_(std::move(what)), total_(total), tty_(::isatty(2) != 0) {}

void Progress::step(const std::string& item) {
  ++done_;
  if (!tty_) return;
  std::fprintf(stderr, "\r\033[K%s [%zu/%zu] %s", what_.c_str(), done_, total_, item.c_str());
  std::fflush(stderr);
}

Progress::~Progress() {
  if (tty_ && done_ > 0) std::fprintf(stderr, "\r\033[K");
}

GlRender renderGl(const scene::Scene& scene, gl::PixelFormat format, int width, int height,
                  const std::string& driver, gl::BackendKind backendKind, int eglDevice,
                  bool rgba8AsFloat) {
  GlRender out;
  if (auto refusals = scene::glRefusals(scene); !refusals.empty()) {
    out.error = "GL cannot render scene '" + scene.name + "' (target = \"reference\"):";
    for (const auto& r : refusals) out.error += "\n  " + r;
    out.exitCode = kExitBadInput;
    return out;
  }
  const scene::PreparedScene prepared = scene::prepare(scene, width, height);
  const bool floatBuffer = format == gl::PixelFormat::RGBA32F;
  if (std::string memory =
          checkMemory(std::string("a GL render (") + (floatBuffer ? "RGBA32F" : "RGBA8") + ")",
                      prepared.width, prepared.height, glBytesPerPixel(floatBuffer));
      !memory.empty()) {
    out.error = memory;
    out.exitCode = kExitBadInput;
    return out;
  }
  gl::BackendOptions options;
  options.kind = backendKind;
  options.eglDevice = eglDevice;
  options.driver = driver;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = format;
  gl::BackendResult created = gl::createBackend(options);
  if (!created.backend) {
    out.error = created.error;
    out.exitCode = kExitEnvironment;
    return out;
  }
  gl::Backend& backend = *created.backend;
  out.context = backend.info();
  out.yDown = backend.yDown();
  const auto start = std::chrono::steady_clock::now();
  gl::Driver glDriver(backend);
  // render needs no trace data (trace does): skip copying the meshes into the CallTrace.
  gl::DrawResult drawn = glDriver.draw(scene, prepared, gl::DrawOptions{false});
  if (!drawn.ok()) {
    out.error = drawn.error;
    out.exitCode = kExitFailed;
    return out;
  }
  std::string readError;
  if (format == gl::PixelFormat::RGBA32F || rgba8AsFloat) {
    out.color = image::Image(prepared.width, prepared.height);
    readError = backend.readPixels(out.color.pixels.data());
  }
  if (readError.empty() && format == gl::PixelFormat::RGBA8) {
    out.color8 = image::Image8(prepared.width, prepared.height);
    readError = backend.readPixels8(out.color8.pixels.data());
  }
  if (!readError.empty()) {
    out.error = "reading the pixels back: " + readError;
    out.exitCode = kExitFailed;
    return out;
  }
  out.drawSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace lightlab::app
