// What the subcommands share: exit codes, scene resolution, GL set-up, provenance.
#pragma once

#include "gl/backend.h"
#include "image/image.h"
#include "scene/load.h"
#include "scene/scene.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::app {

// Exit codes (DESIGN.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;       // comparison failed / deviation found
inline constexpr int kExitBadInput = 2;     // bad usage, scene, option or output path
inline constexpr int kExitEnvironment = 3;  // no GL context, no EGL display, no window display
// The exit status for an image that could not be written: 3 when the OpenImageIO module is
// missing (image::isModuleError), else 2 (the output path).
int imageWriteExit(const std::string& error);

// A scene argument is a file path or the name of a built-in gallery scene.
struct LoadedScene {
  std::optional<scene::Scene> scene;
  std::string text;  // the source, for hashing
};
// Loads and prints diagnostics to stderr; nullopt on error.
std::optional<scene::Scene> loadSceneArg(const std::string& arg, std::string* text = nullptr);
// All built-in scenes, loaded (diagnostics printed; a broken built-in is a bug: nullopt).
std::optional<std::vector<scene::Scene>> loadGallery();

// "WxH" → width, height; false with a message on bad input.
bool parseSize(const std::string& text, int& width, int& height, std::string& error);

// Selects OSMesa's Gallium driver for this process (must precede the first context).
// Returns false when a different driver was already selected by the environment.
void selectDriver(const std::string& driver);

// This program's own path (/proc/self/exe), to start child processes of it.
std::string selfPath();
// A list checked in under tests/ (expected_deviations.json, expected_stability.json): from the
// current directory, else from the source tree the binary was built in (build-<x>/app/lightlab);
// "" when neither has it.
std::string checkedInListFile(const std::string& name);

// 64-bit FNV-1a of a scene's source, hex: identifies the scene in reports.
std::string sceneHash(const std::string& text);

struct Provenance {
  std::string renderer, version, commit, cpuFeatures, lpNumThreads, sceneHash;
};
std::string cpuFeatures();  // "fma avx2" as this CPU has them
image::Metadata metadataFor(const Provenance& p);

// Registers --version-style options shared by commands.
std::string versionString();

// Progress on stderr, only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string what, std::size_t total);
  void step(const std::string& item);
  ~Progress();

 private:
  std::string what_;
  std::size_t total_, done_ = 0;
  bool tty_;
};

// Subcommands: each registers its options and returns the function that runs it.
using Runner = std::function<int()>;
Runner addReport(CLI::App& cmd);
Runner addRender(CLI::App& app);
Runner addTrace(CLI::App& app);
Runner addGallery(CLI::App& app);
Runner addCheck(CLI::App& app);
Runner addInfo(CLI::App& app);
Runner addCompare(CLI::App& app);
Runner addWindow(CLI::App& app);
Runner addConform(CLI::App& app);
Runner addStudy(CLI::App& app);
Runner addInspect(CLI::App& app);
Runner addStability(CLI::App& app);

}  // namespace lightlab::app

namespace lightlab::app {

// One GL render of a scene through a headless backend, in the given buffer format.
struct GlRender {
  image::Image color;  // RGBA float (an RGBA8 buffer as x/255; see rgba8AsFloat), row 0 at the top
  image::Image8 color8;  // the raw bytes of an RGBA8 buffer
  gl::ContextInfo context;
  std::string error;
  int exitCode = kExitOk;  // kExitEnvironment for a context failure, kExitFailed for a GL error
  double drawSeconds = 0;  // the draw and read-back, context creation excluded
  bool yDown = true;       // gl::Backend::yDown of the context it was drawn in
};
// eglDevice: with BackendKind::Egl, -1 for Mesa's surfaceless platform, else the index of an
// EGL_EXT_platform_device device (lightlab info lists them).
// rgba8AsFloat: an RGBA8 render also fills `color` (the comparison diffs it). Without, only
// `color8`: a 1024² render then skips a 16 MiB buffer's zeroing, faulting and conversion.
GlRender renderGl(const scene::Scene& scene, gl::PixelFormat format, int width, int height,
                  const std::string& driver, gl::BackendKind backend = gl::BackendKind::OSMesa,
                  int eglDevice = -1, bool rgba8AsFloat = true);

}  // namespace lightlab::app
