// lightlab trace SCENE: the genuine GL calls as a standalone C program (OSMesa).
#include "common.h"

#include "gl/driver.h"
#include "image/atomic_file.h"
#include "scene/prepared.h"

#include <filesystem>
#include <fstream>
#include <iostream>

namespace lightlab::app {
namespace {

struct TraceArgs {
  std::string scene, output, size, driver = "llvmpipe";
  bool listing = false, rgba8 = false, clientArrays = false;
};

int runTrace(const TraceArgs& a) {
  auto scene = loadSceneArg(a.scene);
  if (!scene) return kExitBadInput;
  int width = 0, height = 0;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab trace: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  if (int e = useDriver("trace", a.driver); e != kExitOk) return e;
  // The calls are recorded as they are issued to a real context: the trace is what GL got.
  scene::PreparedScene prepared = scene::prepare(*scene, width, height);
  if (auto refusals = scene::glRefusals(*scene); !refusals.empty()) {
    std::cerr << "lightlab trace: error: GL cannot render scene '" << scene->name << "':\n";
    for (const auto& why : refusals) std::cerr << "  " << why << "\n";
    return kExitBadInput;
  }
  gl::BackendOptions options;
  options.driver = a.driver;
  options.kind = gl::defaultBackend(a.driver);  // zink: recorded on EGL; the program is OSMesa's
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = a.rgba8 ? gl::PixelFormat::RGBA8 : gl::PixelFormat::RGBA32F;
  gl::BackendResult created = gl::createBackend(options);
  if (!created.backend) {
    std::cerr << "lightlab trace: error: " << created.error << "\n";
    return kExitEnvironment;
  }
  gl::Driver driver(*created.backend);
  gl::DrawOptions drawOptions;
  drawOptions.bufferObjects = !a.clientArrays;
  gl::DrawResult drawn = driver.draw(*scene, prepared, drawOptions);
  if (!drawn.ok()) {
    std::cerr << "lightlab trace: error: " << drawn.error << "\n";
    return kExitFailed;
  }
  const std::string text =
      a.listing ? drawn.trace.listing() : drawn.trace.toCProgram("lightlab trace " + a.scene);
  if (a.output.empty() || a.output == "-") {
    std::cout << text;
    return kExitOk;
  }
  if (std::string error = image::writeFileAtomic(a.output, text); !error.empty()) {
    std::cerr << "lightlab trace: error: " << error << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

Runner addTrace(CLI::App& cmd) {
  auto a = std::make_shared<TraceArgs>();
  cmd.footer(
      "The program compiles with `cc prog.c -lOSMesa -lm` and writes the same image as a "
      "binary PPM (argv[1], default out.ppm).");
  cmd.add_option("scene", a->scene, "scene file or built-in scene name")->required();
  cmd.add_option("-o,--out,--output", a->output, "write the program here (default: stdout)");
  cmd.add_option("--size", a->size, "image size WxH (default: the scene's)");
  addDriverOption(cmd, a->driver);
  cmd.add_flag("--rgba8", a->rgba8, "trace an RGBA8 render (default: RGBA32F buffer)");
  cmd.add_flag("--listing", a->listing, "one call a line instead of a C program");
  cmd.add_flag("--client-arrays", a->clientArrays,
               "draw from client memory instead of buffer objects (as lightlab window does)");
  return [a] { return runTrace(*a); };
}

}  // namespace lightlab::app
