// lightlab: the OpenGL fixed-function lighting model, demonstrated and verified.
#include "common.h"
#include "process.h"

#include <CLI/CLI.hpp>

#include <iostream>
#include <new>

int main(int argc, char** argv) {
  using namespace lightlab::app;
  installSignalCleanup(argc, argv);
  CLI::App app{
      "lightlab: genuine OpenGL fixed-function lighting (OSMesa) against a CPU reimplementation "
      "of GL 2.1 §2.14.1, pixel by pixel.\nScenes are TOML files or built-in gallery names "
      "(lightlab gallery --list)."};
  app.set_version_flag("--version", versionString());
  app.require_subcommand(1);
  app.fallthrough();

  std::vector<std::pair<CLI::App*, Runner>> commands;
  auto add = [&](const char* name, const char* description, Runner (*adder)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, description);
    commands.emplace_back(sub, adder(*sub));
  };
  add("report", "the main job: gallery, conformance, study and stability in one HTML report",
      addReport);
  add("render", "render one image (GL or the reference) to .png (8-bit) or .exr (float)",
      addRender);
  add("trace", "print the genuine GL calls of a scene as a standalone C program (OSMesa)",
      addTrace);
  add("gallery", "render every built-in scene to PNG and EXR, with an index.html contact sheet",
      addGallery);
  add("compare", "GL against the reference, pixel by pixel: images, heatmaps, JSON, PASS/FAIL",
      addCompare);
  add("conform", "compare over the gallery (or the given scenes): HTML and JSON report",
      addConform);
  add("window", "the interactive window: the picture and its GL calls, every value live",
      addWindow);
  add("inspect", "every lighting term at one pixel, in float and long double", addInspect);
  add("study", "error against run time: renderers, precisions, shading methods", addStudy);
  add("stability", "the stiff and extreme cases: GL and the reference against __float128",
      addStability);
  add("check", "validate scene files without any GL", addCheck);
  add("info", "GL renderers found, versions, backends and libraries", addInfo);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (auto& [sub, run] : commands) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const std::bad_alloc&) {
      // An allocation the estimates did not foresee (verify/memory.h's checkMemory covers images).
      std::cerr << "lightlab " << sub->get_name()
                << ": error: out of memory (std::bad_alloc); a smaller --size or fewer --threads "
                   "may fit\n";
      return kExitEnvironment;
    }
  }
  return kExitBadInput;
}
