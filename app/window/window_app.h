// `lightlab window`: the picture and the genuine GL calls that made it, side by side, every
// value editable live (GLFW, Dear ImGui with its GLFW and OpenGL2 backends). The application's
// one entry point: runWindow, called by app/cmd_window.cpp only, and this header is all it
// sees of the window (target lightlab_window, app/window/CMakeLists.txt). It returns a status
// and messages, never prints or exits; cmd_window.cpp does.
#pragma once

#include "image/image.h"
#include "scene/scene.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::window {

enum class ViewMode { Gl, Reference, SideBySide, Diff };

struct WindowOptions {
  scene::Scene scene;
  std::string watchPath;           // reloaded when this file changes on disk (empty: none)
  int width = 1280, height = 720;  // the window with the UI
  int frames = 0;                  // > 0: scripted, exits after this many frames
  std::string screenshot;          // PNG of the last scripted frame (empty: none)
  bool noUi = false;               // only the scene, drawn straight into a window of its size
  ViewMode view = ViewMode::Gl;
  // Scripted measurements and tests:
  bool drag = false;      // every frame, light 0's position moved as a drag of its widget would
  bool exercise = false;  // resize the window (down to 1×1 and back) and iconify/restore it
  std::string timingLog;  // CSV, one line per frame
  // Scripted figures: the mouse put at this window position (x, y ≥ 0) from the first frame
  // (the hover tooltip shows), and the key list open.
  double hoverX = -1, hoverY = -1;
  bool showKeys = false;
  std::string exportStem;  // scripted: after the last frame, <stem>.toml and <stem>.c
  bool markers = true;     // the lights' positions and spots' cones drawn over the picture
  int controlsTab = 0;     // scripted: the side panel's tab open from the first frame (0…3)
  // Scripted: the mouse drags a literal of the call listing — the `literal`-th of the first
  // line starting with `line` — by `pixels` to the right, as a person would (press on it from
  // frame `frame` + 1, move, release at + 4; with undoAfter, Ctrl+Z's undo at + 5).
  struct LiteralDrag {
    std::string line;
    int literal = 0;
    float pixels = 0;
    int frame = 6;
    bool undoAfter = false;
  };
  std::optional<LiteralDrag> literalDrag;
  // Tests: called at the start of every frame (e.g. to rewrite the watched file), and how
  // often the file is checked.
  std::function<void(int frame)> onFrame;
  double watchIntervalMs = 500;
};

// A named item of the last frame drawn, in window pixels (tests: the layout fits).
struct UiRect {
  std::string name;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct WindowReport {
  int frames = 0;
  std::string renderer, version;  // GL_RENDERER and GL_VERSION of the window's context
  int width = 0, height = 0;      // the window's framebuffer at the end
  // UI thread, per frame (event handling, ImGui, upload of new results, swap), in ms.
  double frameMeanMs = 0, frameMaxMs = 0;
  double idleMeanMs = 0, idleMaxMs = 0;        // frames where nothing changed or rendered behind
  double idleCpuMeanMs = 0, idleCpuMaxMs = 0;  // their CPU time, all threads of the process
  double busyMeanMs = 0, busyMaxMs = 0;        // frames with an edit or a new result
  int glRenders = 0, referenceRenders = 0;
  double glMeanMs = 0, glMaxMs = 0;                // behind the UI: prepare + draw + read back
  double referenceMeanMs = 0, referenceMaxMs = 0;  // behind the UI: prepare + render
  std::vector<std::string> glErrors;  // every GL error seen (UI context and scene context)
  bool iconifyTookEffect = false;     // exercise: the window manager did iconify the window
  // Scripted runs, the last frame: where named items were drawn ("window", "panel.controls",
  // "tab.Lights", "controls.end", "status.triangles", "picture", "tooltip", "marker.L0", …),
  // and the GL picture as the comparison reads it (the overlay is not in it).
  std::vector<UiRect> layout;
  image::Image8 glPicture;
  std::uint64_t literalEdits = 0;  // edits made by dragging the listing's literals
  scene::Scene scene;              // the scene at the end, with the session's edits
};

enum class WindowStatus {
  Ok,
  NoDisplay,    // no window system (exit 3): no DISPLAY, or no GL context for it
  BadInput,     // the scene cannot be drawn as asked (exit 2)
  GlError,      // GL reported an error (exit 1)
  WriteFailed,  // the screenshot or an export could not be written (exit 2)
};

struct WindowResult {
  WindowStatus status = WindowStatus::Ok;
  std::string error;
  std::vector<std::string> messages;  // what the session wrote (screenshots, exports)
  WindowReport report;
};

WindowResult runWindow(const WindowOptions& options);

}  // namespace lightlab::window
