// lightlab window [SCENE]: the picture and the genuine GL calls that made it, every value
// editable live (app/window, through its one header window/window_app.h).
#include "common.h"

#if LIGHTLAB_HAS_WINDOW
#include "window/window_app.h"

#include <nlohmann/json.hpp>
#endif

#include <filesystem>
#include <iostream>

namespace lightlab::app {
namespace {

struct WindowArgs {
  std::string scene = "intro-terms", size, screenshot, view = "gl", timing, exportStem;
  int frames = 0;
  bool noUi = false, drag = false, exercise = false, stats = false, keys = false;
  std::vector<double> hover;
};

#if LIGHTLAB_HAS_WINDOW
int runWindowCommand(const WindowArgs& a) {
  std::string text;
  auto loaded = loadSceneArg(a.scene, &text);
  if (!loaded) return kExitBadInput;
  window::WindowOptions options;
  options.scene = *loaded;
  if (!loaded->sourcePath.empty() && std::filesystem::exists(loaded->sourcePath))
    options.watchPath = loaded->sourcePath;
  if (!a.size.empty()) {
    int width = 0, height = 0;
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab window: error: " << error << "\n";
      return kExitBadInput;
    }
    // --no-ui: the render's size (and so the window's); with the UI: the window's.
    if (a.noUi) {
      options.scene.image.width = width;
      options.scene.image.height = height;
    } else {
      options.width = width;
      options.height = height;
    }
  }
  if (!a.screenshot.empty() && a.frames <= 0) {
    std::cerr
        << "lightlab window: error: --screenshot needs --frames N (the frame it is taken at); "
           "interactively, press S\n";
    return kExitBadInput;
  }
  if (!a.screenshot.empty() && std::filesystem::path(a.screenshot).extension() != ".png") {
    std::cerr << "lightlab window: error: --screenshot " << a.screenshot << ": must end in .png\n";
    return kExitBadInput;
  }
  options.frames = a.frames;
  options.screenshot = a.screenshot;
  options.noUi = a.noUi;
  options.view = a.view == "reference"      ? window::ViewMode::Reference
                 : a.view == "side-by-side" ? window::ViewMode::SideBySide
                 : a.view == "diff"         ? window::ViewMode::Diff
                                            : window::ViewMode::Gl;
  options.drag = a.drag;
  options.exercise = a.exercise;
  options.timingLog = a.timing;
  options.showKeys = a.keys;
  options.exportStem = a.exportStem;
  if (!a.exportStem.empty() && a.frames <= 0) {
    std::cerr << "lightlab window: error: --export needs --frames N; interactively, press E\n";
    return kExitBadInput;
  }
  if (a.hover.size() == 2) {
    options.hoverX = a.hover[0];
    options.hoverY = a.hover[1];
  }

  const window::WindowResult r = window::runWindow(options);
  for (const std::string& m : r.messages) std::cerr << "lightlab window: " << m << "\n";
  if (a.stats) {
    const window::WindowReport& s = r.report;
    nlohmann::json j = {
        {"scene", options.scene.name},
        {"renderer", s.renderer},
        {"version", s.version},
        {"frames", s.frames},
        {"framebuffer", {s.width, s.height}},
        {"ui", !a.noUi},
        {"frame_ms", {{"mean", s.frameMeanMs}, {"max", s.frameMaxMs}}},
        {"idle_frame_ms", {{"mean", s.idleMeanMs}, {"max", s.idleMaxMs}}},
        {"idle_frame_cpu_ms", {{"mean", s.idleCpuMeanMs}, {"max", s.idleCpuMaxMs}}},
        {"busy_frame_ms", {{"mean", s.busyMeanMs}, {"max", s.busyMaxMs}}},
        {"gl", {{"renders", s.glRenders}, {"mean_ms", s.glMeanMs}, {"max_ms", s.glMaxMs}}},
        {"reference",
         {{"renders", s.referenceRenders},
          {"mean_ms", s.referenceMeanMs},
          {"max_ms", s.referenceMaxMs}}},
        {"gl_errors", s.glErrors},
        {"iconify_took_effect", s.iconifyTookEffect}};
    std::cout << j.dump() << "\n";
  }
  switch (r.status) {
    case window::WindowStatus::Ok:
      return kExitOk;
    case window::WindowStatus::NoDisplay:
      std::cerr << "lightlab window: error: cannot open a window: " << r.error
                << "\n  No display? Run it under a virtual X server:  xvfb-run -a lightlab window "
                << a.scene << " ...\n  or render without a window:  lightlab render " << a.scene
                << " -o out.png\n";
      return kExitEnvironment;
    case window::WindowStatus::BadInput:
    case window::WindowStatus::WriteFailed:
      std::cerr << "lightlab window: error: " << r.error << "\n";
      return kExitBadInput;
    case window::WindowStatus::GlError:
      std::cerr << "lightlab window: error: GL error: " << r.error << "\n";
      return kExitFailed;
  }
  return kExitFailed;
}
#else
int runWindowCommand(const WindowArgs&) {
  std::cerr << "lightlab window: error: this lightlab was built without the window "
               "(-DLIGHTLAB_WINDOW=OFF); render without one: lightlab render SCENE -o out.png\n";
  return kExitEnvironment;
}
#endif

}  // namespace

Runner addWindow(CLI::App& cmd) {
  auto a = std::make_shared<WindowArgs>();
  cmd.footer(
      "Keys: ? shows them all. Drag the picture to orbit, wheel to zoom; edits are undoable "
      "(Ctrl+Z); the scene file reloads when it changes. Needs a display: without one, run it "
      "under xvfb-run -a, or use lightlab render.");
  cmd.add_option("scene", a->scene, "scene file or built-in scene name")->capture_default_str();
  cmd.add_option("--frames", a->frames, "scripted: render N frames, then exit")
      ->check(CLI::Range(1, 1000000));
  cmd.add_option("--screenshot", a->screenshot, "scripted: PNG of the last frame");
  cmd.add_flag("--no-ui", a->noUi,
               "the scene alone, drawn straight into a window of its size (the pixels OSMesa "
               "gives)");
  cmd.add_option("--size", a->size, "window size WxH (with --no-ui: the render's size)");
  cmd.add_option("--view", a->view, "initial view")
      ->check(CLI::IsMember({"gl", "reference", "side-by-side", "diff"}))
      ->capture_default_str();
  cmd.add_option("--timing", a->timing, "write every frame's times to this CSV file");
  cmd.add_flag("--stats", a->stats, "print the session's frame times as JSON on stdout");
  cmd.add_flag("--drag", a->drag, "scripted: drag light 0 a step every frame (measures editing)");
  cmd.add_flag("--exercise", a->exercise,
               "scripted: resize the window down to 1x1 and back, iconify and restore it");
  cmd.add_option("--hover", a->hover, "scripted figures: the mouse at window position X Y")
      ->expected(2);
  cmd.add_flag("--keys", a->keys, "open the key list (as ? does)");
  cmd.add_option("--export", a->exportStem,
                 "scripted: after the last frame write STEM.toml (the scene) and STEM.c (its GL "
                 "calls, as lightlab trace --client-arrays writes them)");
  return [a] { return runWindowCommand(*a); };
}

}  // namespace lightlab::app
