#include "window/window_app.h"

#include "compare/compare.h"
#include "compare/heatmap.h"
#include "gl/scene_context.h"
#include "gl/ui_context.h"
#include "image/atomic_file.h"
#include "image/image.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "scene/edit.h"
#include "scene/load.h"
#include "scene/mesh.h"
#include "scene/presets.h"
#include "scene/ranges.h"
#include "scene/write.h"
#include "window/listing_diff.h"
#include "window/workers.h"

// GL itself only through lib/gl (scene_context.h, ui_context.h): no GL header here.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace lightlab::window {
namespace {

using scene::EditableState;
using scene::Face;
using scene::LightColor;
using scene::MaterialColor;
using scene::MaterialPreset;
using scene::SceneEditor;

using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// CPU time of the whole process (every thread, llvmpipe's included), in ms: what a frame costs
// whatever else the machine runs.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

std::string glfwErrorText() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  if (description) return description;
  return code == GLFW_NO_ERROR ? "unknown GLFW error" : "GLFW error " + std::to_string(code);
}

std::string format(const char* fmt, double a) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, a);
  return text;
}

// Events from GLFW (chained before Dear ImGui's own callbacks), read once a frame.
struct Input {
  struct Key {
    int key, mods;
  };
  std::vector<Key> keys;
  std::vector<unsigned> chars;
  double scroll = 0;
  int events = 0;     // anything at all: redraw the UI
  int refreshes = 0;  // the window system lost the window's contents: draw them again
};

Input& inputOf(GLFWwindow* w) { return *static_cast<Input*>(glfwGetWindowUserPointer(w)); }

void installCallbacks(GLFWwindow* window) {
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
    Input& in = inputOf(w);
    ++in.events;
    if (action == GLFW_PRESS || action == GLFW_REPEAT) in.keys.push_back({key, mods});
  });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned c) {
    ++inputOf(w).events;
    inputOf(w).chars.push_back(c);
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double y) {
    ++inputOf(w).events;
    inputOf(w).scroll += y;
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double, double) { ++inputOf(w).events; });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int, int, int) { ++inputOf(w).events; });
  glfwSetWindowRefreshCallback(window, [](GLFWwindow* w) {
    ++inputOf(w).events;
    ++inputOf(w).refreshes;
  });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { ++inputOf(w).events; });
  glfwSetWindowIconifyCallback(window, [](GLFWwindow* w, int) { ++inputOf(w).events; });
}

// A texture of the UI's context holding a picture for ImGui::Image.
class Texture {
 public:
  void upload(const gl::UiContext& ui, const image::Image8& picture) {
    ui.upload(texture_, picture);
  }
  void destroy(const gl::UiContext& ui) { ui.destroy(texture_); }
  bool ready() const { return texture_.id != 0; }
  ImTextureID id() const {
    return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(texture_.id));
  }
  int width() const { return texture_.width; }
  int height() const { return texture_.height; }

 private:
  gl::UiTexture texture_;
};

// Workers yield the CPU to the UI thread (nice 10 for the calling thread only, Linux): on a
// loaded machine the UI keeps its frames while a heavy scene renders behind it.
void lowerThreadPriority() {
#ifdef __linux__
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
#endif
}

// Running statistics of frame times.
struct Series {
  double sum = 0, max = 0;
  int count = 0;
  void add(double v) {
    sum += v;
    max = std::max(max, v);
    ++count;
  }
  double mean() const { return count ? sum / count : 0.0; }
};

std::string exportStem(const scene::Scene& s) {
  return (s.name.empty() ? std::string("scene") : s.name) + "-edited";
}

constexpr const char* kKeyList[][2] = {
    {"? or F1", "this list"},
    {"1 2 3 4", "view: GL, reference, side by side, diff heatmap"},
    {"drag", "orbit the camera (left button on the picture)"},
    {"right drag", "move the light of the open tab about the scene's centre"},
    {"wheel", "zoom"},
    {"R", "reset the camera"},
    {"W", "all lights fixed to the world / to the eye"},
    {"Ctrl+Z", "undo"},
    {"Ctrl+Y, Ctrl+Shift+Z", "redo"},
    {"S or F12", "screenshot of the window (PNG, current directory)"},
    {"C", "copy the GL calls to the clipboard"},
    {"E", "export the scene (TOML) and the calls (C program, as lightlab trace --client-arrays)"},
    {"H", "hide / show the panels"},
    {"M", "markers of the lights and spot cones over the picture (not in the pixels compared)"},
    {"drag a number", "in the GL calls: edits that value (left-right), as in Robins' tutors"},
    {"Esc", "quit"},
};

// ---------------------------------------------------------------------------------------------

class Session {
 public:
  Session(const WindowOptions& options, GLFWwindow* window, WindowResult& result)
      : options_(options), window_(window), result_(result), editor_(options.scene) {
    view_ = options.view;
    showKeys_ = options.showKeys;
    if (!options.watchPath.empty()) {
      std::error_code ec;
      watchedTime_ = std::filesystem::last_write_time(options.watchPath, ec);
    }
  }

  bool scripted() const { return options_.frames > 0; }
  void fail(WindowStatus status, const std::string& error) {
    if (result_.status == WindowStatus::Ok) {
      result_.status = status;
      result_.error = error;
    }
  }
  void noteGlError(const std::string& error) {
    if (error.empty()) return;
    if (result_.report.glErrors.size() < 32) result_.report.glErrors.push_back(error);
    fail(WindowStatus::GlError, error);
  }
  void message(const std::string& text) {
    status_ = text;
    result_.messages.push_back(text);
  }

  // Scene reload when the file changes (checked twice a second).
  void watchFile() {
    if (options_.watchPath.empty()) return;
    const auto now = Clock::now();
    if (msBetween(lastWatch_, now) < options_.watchIntervalMs) return;
    lastWatch_ = now;
    std::error_code ec;
    const auto time = std::filesystem::last_write_time(options_.watchPath, ec);
    if (ec || time == watchedTime_) return;
    watchedTime_ = time;
    scene::LoadResult loaded = scene::loadScene(options_.watchPath);
    if (!loaded.ok()) {
      reloadError_ = loaded.diagnostics.empty() ? "cannot load" : loaded.diagnostics[0].format();
      message("reload failed: " + reloadError_);
      return;
    }
    reloadError_.clear();
    scene::Scene s = *loaded.scene;
    s.image = editor_.state().scene.image;  // the window keeps its render size
    s.name = editor_.state().scene.name;
    s.sourcePath = editor_.state().scene.sourcePath;
    editor_.replaceScene(s);
    message("reloaded " + options_.watchPath);
  }

  // Keys that act on the editor or the session, shared by both modes.
  void handleKeys(Input& in, bool keyboardTaken) {
    for (const Input::Key& k : in.keys) {
      if (keyboardTaken) break;
      const bool control = (k.mods & GLFW_MOD_CONTROL) != 0;
      const bool shift = (k.mods & GLFW_MOD_SHIFT) != 0;
      switch (k.key) {
        case GLFW_KEY_Z:
          if (control) shift ? editor_.redo() : editor_.undo();
          break;
        case GLFW_KEY_Y:
          if (control) editor_.redo();
          break;
        case GLFW_KEY_R:
          if (!control) editor_.resetCamera();
          break;
        case GLFW_KEY_W:
          if (!control) toggleAllLightSpaces();
          break;
        case GLFW_KEY_S:
        case GLFW_KEY_F12:
          if (!control) screenshotRequested_ = true;
          break;
        case GLFW_KEY_C:
          if (!control) copyRequested_ = true;
          break;
        case GLFW_KEY_E:
          if (!control) exportAll();
          break;
        case GLFW_KEY_M:
          if (!control) markers_ = !markers_;
          break;
        case GLFW_KEY_H:
          if (!control) panels_ = !panels_;
          break;
        case GLFW_KEY_F1:
          showKeys_ = !showKeys_;
          break;
        case GLFW_KEY_1:
        case GLFW_KEY_2:
        case GLFW_KEY_3:
        case GLFW_KEY_4:
          if (!shift) view_ = ViewMode(k.key - GLFW_KEY_1);
          break;
        case GLFW_KEY_ESCAPE:
          glfwSetWindowShouldClose(window_, GLFW_TRUE);
          break;
        default:
          break;
      }
    }
    for (unsigned c : in.chars)
      if (!keyboardTaken && c == '?') showKeys_ = !showKeys_;
    in.keys.clear();
    in.chars.clear();
  }

  void toggleAllLightSpaces() {
    const auto& s = editor_.state();
    bool anyEye = false;
    for (int i = 0; i < scene::kMaxLights; ++i)
      anyEye = anyEye || (s.lightOn[i] && s.lights[i].space == scene::LightSpace::Eye);
    const scene::LightSpace to = anyEye ? scene::LightSpace::World : scene::LightSpace::Eye;
    for (int i = 0; i < scene::kMaxLights; ++i) editor_.setLightSpace(i, to);
    editor_.endGesture();
    message(std::string("lights fixed to the ") + (anyEye ? "world" : "eye"));
  }

  void exportAll() { exportTo(exportStem(editor_.scene())); }

  // <stem>.toml (loads back to this state) and <stem>.c (the calls of the picture shown, as
  // `lightlab trace` writes them).
  void exportTo(const std::string& stem) {
    const std::string source =
        editor_.scene().sourcePath.empty() ? editor_.scene().name : editor_.scene().sourcePath;
    const std::string header = "Exported by lightlab window from " + source +
                               "\nLoad it with: lightlab window " + stem + ".toml";
    if (std::string e =
            image::writeFileAtomic(stem + ".toml", scene::writeScene(editor_.scene(), header));
        !e.empty()) {
      message("export failed: " + e);
      fail(WindowStatus::WriteFailed, e);
      return;
    }
    std::string written = stem + ".toml";
    if (lastTrace_) {
      const std::string program = lastTrace_->toCProgram("lightlab window " + source);
      if (std::string e = image::writeFileAtomic(stem + ".c", program); !e.empty()) {
        message("export failed: " + e);
        fail(WindowStatus::WriteFailed, e);
        return;
      }
      written += " and " + stem + ".c (cc " + stem + ".c -lOSMesa -lm)";
    }
    message("wrote " + written);
  }

  std::string nextScreenshotPath() {
    const std::string stem =
        "lightlab-" + (editor_.scene().name.empty() ? std::string("scene") : editor_.scene().name);
    for (int i = 1; i < 10000; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "-%03d.png", i);
      if (!std::filesystem::exists(stem + name)) return stem + name;
    }
    return stem + ".png";
  }

  bool writeScreenshot(const image::Image8& picture, const std::string& path) {
    image::Metadata meta;
    meta.attributes.push_back({"lightlab:renderer", result_.report.renderer});
    meta.attributes.push_back({"lightlab:scene", editor_.scene().name});
    if (std::string e = image::writePng(path, picture, meta); !e.empty()) {
      message("screenshot failed: " + e);
      fail(WindowStatus::WriteFailed, e);
      return false;
    }
    message("screenshot " + path);
    return true;
  }

  // The scripted drag: light 0 goes round the view axis, 3° a frame, as its position widget
  // would move it (one undo step, like one drag).
  void scriptedDrag(int frame) {
    const scene::Light& l = editor_.state().lights[0];
    const float angle = glm::radians(3.0f * float(frame));
    const float r = std::max(glm::length(glm::vec2(l.position)), 1.0f);
    editor_.setLightPosition(
        0, glm::vec4(r * std::cos(angle), r * std::sin(angle), l.position.z, l.position.w));
  }

  // Resizes and iconifies along the frames (tests: the window survives both).
  void exercise(int frame) {
    switch (frame) {
      case 2:
        glfwSetWindowSize(window_, 640, 400);
        break;
      case 4:
        glfwSetWindowSize(window_, 1, 1);
        break;
      case 6:
        glfwIconifyWindow(window_);
        break;
      case 8:
        if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) result_.report.iconifyTookEffect = true;
        glfwRestoreWindow(window_);
        break;
      case 10:
        glfwSetWindowSize(window_, options_.width, options_.height);
        break;
      default:
        return;
    }
    // The X server answers asynchronously: let the configure events arrive.
    for (int i = 0; i < 5; ++i) glfwWaitEventsTimeout(0.02);
  }

 protected:
  const WindowOptions& options_;
  GLFWwindow* window_;
  WindowResult& result_;
  SceneEditor editor_;
  ViewMode view_ = ViewMode::Gl;
  std::string status_, reloadError_;
  std::filesystem::file_time_type watchedTime_{};
  Clock::time_point lastWatch_ = Clock::now();
  bool screenshotRequested_ = false, copyRequested_ = false, showKeys_ = false, panels_ = true;
  bool markers_ = true;  // the lights' markers over the picture (not in any read-back)
  std::shared_ptr<const gl::CallTrace> lastTrace_;  // the calls of the picture shown
};

// ---------------------------------------------------------------------------------------------
// --no-ui: the scene alone, drawn by the Driver straight into the window's own buffer — the
// buffer OSMesa's pixels are compared with.

class SceneOnlySession : public Session {
 public:
  using Session::Session;

  void run() {
    std::string error;
    std::unique_ptr<gl::SceneContext> context = gl::SceneContext::create(window_, error);
    if (!context) return fail(WindowStatus::NoDisplay, "the window's GL context: " + error);
    result_.report.renderer = context->info().renderer;
    result_.report.version = context->info().version;
    if (auto refusals = scene::glRefusals(editor_.scene()); !refusals.empty())
      return fail(WindowStatus::BadInput, "GL refuses the scene: " + refusals.front());
    Input& in = inputOf(window_);
    std::uint64_t preparedRevision = 0;
    std::optional<scene::PreparedScene> prepared;
    Series frames, draws;
    std::uint64_t shownRevision = 0;
    double lastX = 0, lastY = 0;
    bool dragging = false;
    for (int frame = 0; !glfwWindowShouldClose(window_); ++frame) {
      if (scripted() && frame >= options_.frames) break;
      if (scripted())
        glfwPollEvents();
      else if (in.events == 0 && shownRevision == editor_.revision())
        glfwWaitEventsTimeout(0.5);
      const auto start = Clock::now();
      const bool refresh = in.refreshes > 0;
      in.events = in.refreshes = 0;
      handleKeys(in, false);
      // Mouse: orbit by drag, zoom by wheel (no widgets here).
      double x = 0, y = 0;
      glfwGetCursorPos(window_, &x, &y);
      const bool down = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
      if (down && dragging) editor_.orbit(float(x - lastX) * 0.5f, float(y - lastY) * 0.5f);
      dragging = down;
      lastX = x;
      lastY = y;
      if (in.scroll != 0) editor_.zoom(std::pow(1.1f, float(in.scroll)));
      in.scroll = 0;
      if (options_.onFrame) options_.onFrame(frame);
      watchFile();
      if (options_.drag) scriptedDrag(frame);

      int width = 0, height = 0;
      glfwGetFramebufferSize(window_, &width, &height);
      if (width == 0 || height == 0) continue;  // iconified
      const bool last = scripted() && frame + 1 == options_.frames;
      const bool redraw = scripted() || shownRevision != editor_.revision() || refresh;
      if (!redraw && !screenshotRequested_) continue;
      if (preparedRevision != editor_.revision()) {
        prepared = scene::prepare(editor_.scene());
        preparedRevision = editor_.revision();
      }
      gl::FrameRequest request;
      request.target = gl::FrameTarget::DefaultFramebuffer;
      request.format = gl::PixelFormat::RGBA8;
      request.readBack = last || screenshotRequested_;
      gl::Frame f = context->render(editor_.scene(), *prepared, request);
      if (!f.error.empty()) {
        fail(WindowStatus::BadInput, f.error);
        break;
      }
      noteGlError(f.drawn.error);
      draws.add(f.drawMs);
      lastTrace_ = std::make_shared<const gl::CallTrace>(f.drawn.trace);
      shownRevision = editor_.revision();
      if (request.readBack) {
        const std::string path = last && !options_.screenshot.empty() ? options_.screenshot
                                 : screenshotRequested_               ? nextScreenshotPath()
                                                                      : std::string();
        if (!path.empty()) writeScreenshot(f.color8, path);
        screenshotRequested_ = false;
      }
      if (last && !options_.exportStem.empty()) exportTo(options_.exportStem);
      noteGlError(context->takeError());
      glfwSwapBuffers(window_);
      const double ms = msBetween(start, Clock::now());
      frames.add(ms);
      result_.report.frames = frame + 1;
      log(frame, ms, f.drawMs);
    }
    result_.report.frameMeanMs = frames.mean();
    result_.report.frameMaxMs = frames.max;
    result_.report.glRenders = draws.count;
    result_.report.glMeanMs = draws.mean();
    result_.report.glMaxMs = draws.max;
    glfwGetFramebufferSize(window_, &result_.report.width, &result_.report.height);
  }

 private:
  void log(int frame, double ms, double drawMs) {
    if (options_.timingLog.empty()) return;
    if (!logFile_.is_open()) {
      logFile_.open(options_.timingLog);
      logFile_ << "frame,frame_ms,gl_draw_ms\n";
    }
    logFile_ << frame << "," << ms << "," << drawMs << "\n";
  }
  std::ofstream logFile_;
};

// ---------------------------------------------------------------------------------------------
// The window with the UI.

class UiSession : public Session {
 public:
  UiSession(const WindowOptions& options, GLFWwindow* window, GLFWwindow* sceneWindow,
            WindowResult& result)
      : Session(options, window, result), sceneWindow_(sceneWindow) {}

  void run();

 private:
  // Results from the workers.
  void submitJobs();
  void takeResults();
  void submitDiff();
  // Panels.
  void drawFrame(int width, int height);
  void controlsPanel(float x, float y, float w, float h);
  void lightPanel(int i);
  void objectPanel();
  void materialEditor(Face face);
  void viewPanel(float x, float y, float w, float h);
  void pictures(ImVec2 origin, ImVec2 size);
  void picture(const Texture& t, ImVec2 at, ImVec2 size, const char* id);
  void hoverTooltip(int px, int py);
  void beginHover();
  void endHover();
  void markersOverlay(ImVec2 at, ImVec2 size);
  void listingPanel(float x, float y, float w, float h);
  void listingLine(const ListingLine& line, bool hot);
  void keysWindow();
  void scriptedMouse();
  // The layout query (WindowReport::layout): the last item's rectangle, or a given one.
  void noteItem(const std::string& name) {
    noteRect(name, ImGui::GetItemRectMin(), ImGui::GetItemRectMax());
  }
  void noteRect(const std::string& name, ImVec2 a, ImVec2 b) {
    layout_.push_back({name, a.x, a.y, b.x, b.y});
  }

  GLFWwindow* sceneWindow_;
  std::unique_ptr<gl::UiContext> ui_;
  std::unique_ptr<gl::SceneContext> sceneContext_;
  std::unique_ptr<LatestWorker<GlJob, GlResult>> glWorker_;
  std::unique_ptr<LatestWorker<ReferenceJob, ReferenceResult>> referenceWorker_;
  std::unique_ptr<LatestWorker<DiffJob, DiffResult>> diffWorker_;
  std::uint64_t glSubmitted_ = 0, referenceSubmitted_ = 0;
  std::uint64_t diffSubmitted_ = 0;
  double diffScaleSubmitted_ = -1;
  std::optional<DiffResult> diff_;
  std::optional<GlResult> gl_;
  std::optional<ReferenceResult> reference_;
  Texture glTexture_, referenceTexture_, diffTexture_;
  bool diffValid_ = false;  // diff_ is of the pictures shown
  int heatScale_ = 0;       // index into kHeatScales
  std::vector<std::string> listing_;
  std::vector<bool> changed_;
  std::size_t changedCount_ = 0;
  bool scrollToChange_ = false;
  std::string listingCause_;
  int object_ = 0;
  ImVec4 panelBackground_{0.06f, 0.06f, 0.06f, 1.0f};  // the clear colour (see run())
  int lightTab_ = 0;  // the light whose tab is open: the right drag moves it
  bool allObjects_ = false;
  Series glTimes_, referenceTimes_;
  double uiMs_ = 0;
  int frame_ = 0;
  std::vector<UiRect> layout_;      // this frame's named items
  std::vector<ListingLine> model_;  // the listing's literals and notes, line by line
  std::vector<std::pair<std::size_t, bool>> rows_;  // (line, is its note) as displayed
  struct Dragging {
    Literal literal;
    float start = 0;
  };
  std::optional<Dragging> dragging_;  // the listing literal being dragged
  int controlsTab_ = -1;              // the tab to open on the first frame
  ImVec2 tooltipSize_{420, 260};      // the hover window's size on the last frame
  ImVec2 dragTarget_{-1, -1};         // scripted literal drag: the literal's centre
  bool dragFound_ = false;
  ImVec2 pictureMin_{0, 0}, pictureMax_{0, 0};  // the (first) picture shown
};

struct HeatScale {
  const char* name;
  double value;  // 0: the current maximum
};
constexpr HeatScale kHeatScales[] = {
    {"auto: the interior maximum", 0},        {"1e-6", 1e-6}, {"1e-5", 1e-5}, {"1e-4", 1e-4},
    {"1/255 (one 8-bit level)", 1.0 / 255.0}, {"0.1", 0.1}};

void UiSession::run() {
  // The scene's own GL context, on the GL worker thread (the UI never waits for a draw).
  std::string error;
  glfwMakeContextCurrent(sceneWindow_);
  sceneContext_ = gl::SceneContext::create(sceneWindow_, error);
  glfwMakeContextCurrent(nullptr);
  if (!sceneContext_) return fail(WindowStatus::NoDisplay, "the scene's GL context: " + error);
  result_.report.renderer = sceneContext_->info().renderer;
  result_.report.version = sceneContext_->info().version;

  glfwMakeContextCurrent(window_);
  ui_ = gl::UiContext::create(window_, error);
  if (!ui_) return fail(WindowStatus::NoDisplay, error);

  gl::SceneContext* context = sceneContext_.get();
  glWorker_ = std::make_unique<LatestWorker<GlJob, GlResult>>(
      [context, previous = std::vector<std::string>()](const GlJob& job) mutable {
        return renderGlJob(*context, job, previous);
      },
      [] { glfwPostEmptyEvent(); },
      [context] {
        lowerThreadPriority();
        context->makeCurrent();
      },
      [] { glfwMakeContextCurrent(nullptr); });
  referenceWorker_ = std::make_unique<LatestWorker<ReferenceJob, ReferenceResult>>(
      [](const ReferenceJob& job) { return renderReferenceJob(job); }, [] { glfwPostEmptyEvent(); },
      [] { lowerThreadPriority(); });
  diffWorker_ = std::make_unique<LatestWorker<DiffJob, DiffResult>>(
      [](const DiffJob& job) { return diffJob(job); }, [] { glfwPostEmptyEvent(); },
      [] { lowerThreadPriority(); });

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini left in the user's directory
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  // The panels tile the window: their background is the clear colour, not a textured,
  // blended quad over every pixel (kPanelFlags: no background). Under llvmpipe that quad was
  // most of a frame's cost.
  panelBackground_ = style.Colors[ImGuiCol_WindowBg];
  panelBackground_.w = 1.0f;
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL2_Init();

  markers_ = options_.markers;
  controlsTab_ = options_.controlsTab;
  Input& in = inputOf(window_);
  Series frames, idle, busy, idleCpu;
  int settle = 3;  // frames to draw after an event (ImGui settles hover and layout)
  std::ofstream log;
  if (!options_.timingLog.empty()) {
    log.open(options_.timingLog);
    log << "frame,frame_ms,cpu_ms,idle,workers_busy,ui_draw_ms,swap_ms,gl_ms,reference_ms,"
           "revision\n";
  }
  for (int frame = 0; !glfwWindowShouldClose(window_); ++frame) {
    if (scripted() && frame >= options_.frames) break;
    frame_ = frame;
    if (scripted()) {
      glfwPollEvents();
    } else if (settle <= 0 && in.events == 0) {
      glfwWaitEventsTimeout(0.5);  // idle: nothing is drawn until something happens
    } else {
      glfwPollEvents();
    }
    if (in.events > 0) settle = 3;
    in.events = in.refreshes = 0;
    const auto start = Clock::now();
    const double cpuStart = processCpuMs();
    if (options_.exercise) exercise(frame);
    if (options_.onFrame) options_.onFrame(frame);
    if (scripted() && options_.hoverX >= 0 && options_.hoverY >= 0)
      glfwSetCursorPos(window_, options_.hoverX, options_.hoverY);
    if (options_.drag) scriptedDrag(frame);
    watchFile();

    const std::uint64_t before = editor_.revision();
    submitJobs();
    // A scripted run's last frames show the state the script left, whatever it cost.
    const std::uint64_t glBefore = gl_ ? gl_->revision : 0;
    const std::uint64_t refBefore = reference_ ? reference_->revision : 0;
    double waited = 0, waitedCpu = 0;
    const bool beforeDrag = options_.literalDrag && frame + 2 == options_.literalDrag->frame;
    if (scripted() && (frame + 2 >= options_.frames || beforeDrag)) {
      const auto w = Clock::now();
      const double wCpu = processCpuMs();
      glWorker_->waitIdle();
      referenceWorker_->waitIdle();
      takeResults();
      submitDiff();
      diffWorker_->waitIdle();
      waited = msBetween(w, Clock::now());
      waitedCpu = processCpuMs() - wCpu;
    }
    takeResults();
    const bool newGl = gl_ && gl_->revision != glBefore;
    const bool newRef = reference_ && reference_->revision != refBefore;
    if (newGl || newRef) settle = 3;

    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    if (width <= 0 || height <= 0) {  // iconified: nothing to draw
      --settle;
      continue;
    }
    if (!scripted() && settle <= 0) continue;
    --settle;
    const bool workersBusy = glWorker_->busy() || referenceWorker_->busy() || diffWorker_->busy();
    const auto uiStart = Clock::now();
    drawFrame(width, height);
    const auto uiDrawn = Clock::now();
    if (editor_.revision() != before) settle = 3;
    const bool last = scripted() && frame + 1 == options_.frames;
    if (last && !options_.exportStem.empty()) exportTo(options_.exportStem);
    if (screenshotRequested_ || (last && !options_.screenshot.empty())) {
      const std::string path =
          last && !options_.screenshot.empty() ? options_.screenshot : nextScreenshotPath();
      writeScreenshot(ui_->readBack(width, height), path);
      screenshotRequested_ = false;
    }
    for (const std::string& e : ui_->takeErrors()) noteGlError("UI context: " + e);
    const auto swapStart = Clock::now();
    glfwSwapBuffers(window_);
    const auto end = Clock::now();
    const double ms = msBetween(start, end) - waited;
    const double cpuMs = processCpuMs() - cpuStart - waitedCpu;
    uiMs_ = ms;
    frames.add(ms);
    // Idle: nothing edited, nothing new to show, and nothing rendering behind the UI.
    const bool wasIdle = editor_.revision() == before && !newGl && !newRef && !workersBusy;
    (wasIdle ? idle : busy).add(ms);
    if (wasIdle) idleCpu.add(cpuMs);
    result_.report.frames = frame + 1;
    if (log.is_open()) {
      log << frame << "," << ms << "," << cpuMs << "," << (wasIdle ? 1 : 0) << ","
          << (workersBusy ? 1 : 0) << "," << msBetween(uiStart, uiDrawn) << ","
          << msBetween(swapStart, end) << "," << (newGl ? gl_->totalMs : 0.0) << ","
          << (newRef ? reference_->totalMs : 0.0) << "," << editor_.revision() << "\n";
    }
  }
  glfwGetFramebufferSize(window_, &result_.report.width, &result_.report.height);
  WindowReport& r = result_.report;
  r.layout = layout_;
  if (options_.literalDrag && dragFound_)
    r.layout.push_back({"drag.target", dragTarget_.x, dragTarget_.y, dragTarget_.x, dragTarget_.y});
  if (scripted() && gl_) r.glPicture = gl_->display;
  r.scene = editor_.scene();
  r.frameMeanMs = frames.mean();
  r.frameMaxMs = frames.max;
  r.idleMeanMs = idle.mean();
  r.idleCpuMeanMs = idleCpu.mean();
  r.idleCpuMaxMs = idleCpu.max;
  r.idleMaxMs = idle.max;
  r.busyMeanMs = busy.mean();
  r.busyMaxMs = busy.max;
  r.glRenders = glTimes_.count;
  r.glMeanMs = glTimes_.mean();
  r.glMaxMs = glTimes_.max;
  r.referenceRenders = referenceTimes_.count;
  r.referenceMeanMs = referenceTimes_.mean();
  r.referenceMaxMs = referenceTimes_.max;

  glWorker_.reset();  // joins; the worker releases the scene context
  referenceWorker_.reset();
  diffWorker_.reset();
  glTexture_.destroy(*ui_);
  referenceTexture_.destroy(*ui_);
  diffTexture_.destroy(*ui_);
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  if (sceneContext_ && sceneContext_->makeCurrent()) sceneContext_.reset();
  glfwMakeContextCurrent(window_);
}

void UiSession::submitJobs() {
  const std::uint64_t revision = editor_.revision();
  if (glSubmitted_ != revision) {
    GlJob job;
    job.revision = revision;
    job.scene = editor_.scene();
    job.request.target = gl::FrameTarget::Framebuffer;
    job.request.format = gl::PixelFormat::RGBA32F;
    glWorker_->submit(std::move(job));
    glSubmitted_ = revision;
  }
  if (referenceSubmitted_ != revision) {
    ReferenceJob job;
    job.revision = revision;
    job.scene = editor_.scene();
    // Rasterized in the orientation of the GL side's buffer (a framebuffer object: y-up).
    job.options.yDown = gl::SceneContext::yDown(gl::FrameTarget::Framebuffer);
    job.options.keepSurface = true;  // the hover shows the terms at the pixel's surface point
    referenceWorker_->submit(std::move(job));
    referenceSubmitted_ = revision;
  }
}

void UiSession::takeResults() {
  if (std::optional<GlResult> r = glWorker_->take()) {
    gl_ = std::move(*r);
    glTimes_.add(gl_->totalMs);
    if (!gl_->frame.error.empty()) noteGlError("scene context: " + gl_->frame.error);
    noteGlError(gl_->frame.drawn.error);
    if (gl_->frame.ok() && gl_->refusals.empty()) {
      glTexture_.upload(*ui_, gl_->display);
      lastTrace_ = gl_->trace;
      listing_ = gl_->listing;
      model_ = gl_->model;
      rows_.clear();
      for (std::size_t k = 0; k < model_.size(); ++k) {
        rows_.emplace_back(k, false);
        if (!model_[k].note.empty()) rows_.emplace_back(k, true);
      }
      changed_ = gl_->changed;
      changedCount_ = std::size_t(std::count(changed_.begin(), changed_.end(), true));
      scrollToChange_ = changedCount_ > 0;
      listingCause_ = editor_.lastChange();
    }
  }
  if (std::optional<ReferenceResult> r = referenceWorker_->take()) {
    reference_ = std::move(*r);
    referenceTimes_.add(reference_->totalMs);
    if (!reference_->display.pixels.empty()) referenceTexture_.upload(*ui_, reference_->display);
  }
  if (std::optional<DiffResult> r = diffWorker_->take()) {
    diff_ = std::move(*r);
    if (!diff_->heatmap.pixels.empty()) diffTexture_.upload(*ui_, diff_->heatmap);
  }
  submitDiff();
  diffValid_ = diff_ && gl_ && reference_ && diff_->revision == gl_->revision &&
               diff_->revision == reference_->revision && !diff_->heatmap.pixels.empty() &&
               diff_->scaleAsked == kHeatScales[heatScale_].value;
}

// The heatmap of the pictures shown, behind the UI too (it reads every pixel of both).
void UiSession::submitDiff() {
  if (!gl_ || !reference_ || gl_->revision != reference_->revision || !gl_->color ||
      !reference_->output)
    return;
  const double scale = kHeatScales[heatScale_].value;
  if (diffSubmitted_ == gl_->revision && diffScaleSubmitted_ == scale) return;
  DiffJob job;
  job.revision = gl_->revision;
  job.gl = gl_->color;
  job.reference = reference_->output;
  job.scale = scale;
  diffWorker_->submit(std::move(job));
  diffSubmitted_ = gl_->revision;
  diffScaleSubmitted_ = scale;
}

void UiSession::drawFrame(int width, int height) {
  ImGui_ImplOpenGL2_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  scriptedMouse();
  ImGui::NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  handleKeys(inputOf(window_), io.WantCaptureKeyboard || io.WantTextInput);
  layout_.clear();
  noteRect("window", ImVec2(0, 0), io.DisplaySize);

  const float w = io.DisplaySize.x, h = io.DisplaySize.y;
  if (panels_) {
    // Controls on the left; the picture and, under it (beside it on a wide window), the calls.
    const float left = std::min(360.0f, w * 0.3f);
    controlsPanel(0, 0, left, h);
    if (w >= 1700) {
      const float right = std::min(640.0f, w * 0.35f);
      viewPanel(left, 0, w - left - right, h);
      listingPanel(w - right, 0, right, h);
    } else {
      const float top = std::floor(h * 0.6f);
      viewPanel(left, 0, w - left, top);
      listingPanel(left, top, w - left, h - top);
    }
  } else {
    viewPanel(0, 0, w, h);
  }
  if (showKeys_) keysWindow();
  if (copyRequested_) {
    std::string text;
    for (const std::string& line : listing_) text += line + "\n";
    ImGui::SetClipboardText(text.c_str());
    message("copied " + std::to_string(listing_.size()) + " GL calls to the clipboard");
    copyRequested_ = false;
  }
  if (!ImGui::IsAnyItemActive()) editor_.endGesture();
  ImGui::Render();
  ui_->clear(width, height, panelBackground_.x, panelBackground_.y, panelBackground_.z);
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
}

constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground;
constexpr ImGuiSliderFlags kClamp = ImGuiSliderFlags_AlwaysClamp;
constexpr ImGuiColorEditFlags kColorFlags = ImGuiColorEditFlags_Float;

void UiSession::controlsPanel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Scene", nullptr, kPanelFlags);
  ImGui::PushItemWidth(-110.0f);  // widgets right up to a column of labels
  const scene::Scene& s = editor_.scene();
  ImGui::TextWrapped("%s", s.info.title.empty() ? s.name.c_str() : s.info.title.c_str());
  if (!s.info.notice.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.75f, 0.8f, 0.9f, 1.0f));
    ImGui::TextWrapped("%s", s.info.notice.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::BeginDisabled(!editor_.canUndo());
  if (ImGui::Button("Undo")) editor_.undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!editor_.canRedo());
  if (ImGui::Button("Redo")) editor_.redo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Reset camera")) editor_.resetCamera();
  ImGui::SameLine();
  if (ImGui::Button("Keys (?)")) showKeys_ = !showKeys_;
  if (!reloadError_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", reloadError_.c_str());
    ImGui::PopStyleColor();
  }

  // The sections as tabs: each fits the panel at 1280×720 (tests/window/window_layout_test).
  noteRect("panel.controls", ImGui::GetWindowPos(),
           ImVec2(ImGui::GetWindowPos().x + ImGui::GetWindowSize().x,
                  ImGui::GetWindowPos().y + ImGui::GetWindowSize().y));
  const char* tabs[] = {"Lights", "Materials", "Model, shading", "Camera"};
  int open = -1;
  if (ImGui::BeginTabBar("sections")) {
    for (int t = 0; t < int(std::size(tabs)); ++t) {
      const ImGuiTabItemFlags flags = controlsTab_ == t ? ImGuiTabItemFlags_SetSelected : 0;
      const bool selected = ImGui::BeginTabItem(tabs[t], nullptr, flags);
      noteItem(std::string("tab.") + tabs[t]);
      if (selected) {
        open = t;
        ImGui::EndTabItem();
      }
    }
    ImGui::EndTabBar();
  }
  controlsTab_ = -1;
  switch (open) {
    case 0:
      if (ImGui::BeginTabBar("lights")) {
        for (int i = 0; i < scene::kMaxLights; ++i) {
          char label[24];
          std::snprintf(label, sizeof label, "%s%d###light%d",
                        editor_.state().lightOn[i] ? "*" : "", i, i);
          if (ImGui::BeginTabItem(label)) {
            lightTab_ = i;
            lightPanel(i);
            ImGui::EndTabItem();
          }
        }
        ImGui::EndTabBar();
      }
      break;
    case 1:
      objectPanel();
      break;
    case 2: {
      ImGui::TextDisabled("light model");
      glm::vec4 a = s.model.ambient;
      if (ImGui::ColorEdit4("global ambient", &a.x, kColorFlags)) editor_.setModelAmbient(a);
      bool local = s.model.localViewer, two = s.model.twoSide;
      if (ImGui::Checkbox("local viewer", &local)) editor_.setLocalViewer(local);
      ImGui::SameLine();
      if (ImGui::Checkbox("two-sided", &two)) editor_.setTwoSide(two);
      const bool separate = s.model.colorControl == scene::ColorControl::SeparateSpecular;
      if (ImGui::RadioButton("single colour", !separate))
        editor_.setColorControl(scene::ColorControl::Single);
      ImGui::SameLine();
      if (ImGui::RadioButton("separate specular", separate))
        editor_.setColorControl(scene::ColorControl::SeparateSpecular);
      ImGui::Separator();
      ImGui::TextDisabled("shading");
      const scene::Shade shade = s.render.shade;
      if (ImGui::RadioButton("flat", shade == scene::Shade::Flat))
        editor_.setShade(scene::Shade::Flat);
      ImGui::SameLine();
      if (ImGui::RadioButton("smooth (Gouraud)", shade == scene::Shade::Smooth))
        editor_.setShade(scene::Shade::Smooth);
      ImGui::SameLine();
      if (ImGui::RadioButton("phong", shade == scene::Shade::Phong))
        editor_.setShade(scene::Shade::Phong);
      if (shade == scene::Shade::Phong)
        ImGui::TextWrapped(
            "GL has no Phong shading: its triangles are drawn smooth; the reference shades per "
            "pixel (lightlab compare uses GL probe points for it).");
      const scene::NormalMode n = s.render.normalize;
      ImGui::TextUnformatted("normals:");
      if (ImGui::RadioButton("as given", n == scene::NormalMode::None))
        editor_.setNormalize(scene::NormalMode::None);
      ImGui::SameLine();
      if (ImGui::RadioButton("rescale", n == scene::NormalMode::Rescale))
        editor_.setNormalize(scene::NormalMode::Rescale);
      ImGui::SameLine();
      if (ImGui::RadioButton("normalize", n == scene::NormalMode::Normalize))
        editor_.setNormalize(scene::NormalMode::Normalize);
      break;
    }
    case 3: {
      const scene::Camera& c = s.camera;
      ImGui::Text("eye (%.2f, %.2f, %.2f)", c.eye.x, c.eye.y, c.eye.z);
      ImGui::Text("center (%.2f, %.2f, %.2f)", c.center.x, c.center.y, c.center.z);
      if (c.projection == scene::Projection::Perspective)
        ImGui::Text("perspective, fovy %.1f, near %.3g, far %.3g", c.fovY, c.zNear, c.zFar);
      else
        ImGui::Text("orthographic, near %.3g, far %.3g", c.zNear, c.zFar);
      ImGui::TextWrapped("Drag the picture to orbit, wheel to zoom, R to reset.");
      break;
    }
    default:
      break;
  }
  // Where the open tab's contents end (the layout query: within the window).
  const ImVec2 end = ImGui::GetCursorScreenPos();
  noteRect("controls.end", end, end);
  ImGui::PopItemWidth();
  ImGui::End();
}

void UiSession::lightPanel(int i) {
  const EditableState& st = editor_.state();
  const scene::Light& l = st.lights[i];
  bool on = st.lightOn[i];
  char label[32];
  std::snprintf(label, sizeof label, "GL_LIGHT%d enabled", i);
  if (ImGui::Checkbox(label, &on)) editor_.setLightOn(i, on);
  ImGui::BeginDisabled(!on);
  const bool directional = l.position.w == 0.0f;
  if (ImGui::RadioButton("directional (w = 0)", directional)) editor_.setDirectional(i, true);
  ImGui::SameLine();
  if (ImGui::RadioButton("positional (w = 1)", !directional)) editor_.setDirectional(i, false);
  const bool world = l.space == scene::LightSpace::World;
  if (ImGui::RadioButton("fixed to the eye", !world))
    editor_.setLightSpace(i, scene::LightSpace::Eye);
  ImGui::SameLine();
  if (ImGui::RadioButton("fixed to the world", world))
    editor_.setLightSpace(i, scene::LightSpace::World);
  glm::vec4 p = l.position;
  if (ImGui::DragFloat4(directional ? "direction" : "position", &p.x, 0.02f, -1000.0f, 1000.0f,
                        "%.2f", kClamp))
    editor_.setLightPosition(i, p);
  glm::vec4 c = l.ambient;
  if (ImGui::ColorEdit4("ambient", &c.x, kColorFlags))
    editor_.setLightColor(i, LightColor::Ambient, c);
  c = l.diffuse;
  if (ImGui::ColorEdit4("diffuse", &c.x, kColorFlags))
    editor_.setLightColor(i, LightColor::Diffuse, c);
  c = l.specular;
  if (ImGui::ColorEdit4("specular", &c.x, kColorFlags))
    editor_.setLightColor(i, LightColor::Specular, c);
  // The cutoff: [0, 90] or 180 (scene/ranges.h); the slider's last step, one past 90, is 180,
  // "no spot".
  const bool spot = l.isSpot();
  const float noSpotStep = scene::kGlMaxSpotCutoff + 1.0f;
  float cutoff = spot ? l.spotCutoff : noSpotStep;
  if (ImGui::SliderFloat("spot cutoff", &cutoff, 0.0f, noSpotStep,
                         spot ? "%.1f deg" : "180 = no spot", kClamp))
    editor_.setSpotCutoff(i, scene::clampSpotCutoff(cutoff));
  ImGui::BeginDisabled(!spot);
  float exponent = l.spotExponent;
  if (ImGui::SliderFloat("spot exponent", &exponent, 0.0f, scene::kGlMaxSpotExponent, "%.1f",
                         kClamp))
    editor_.setSpotExponent(i, exponent);
  glm::vec3 d = l.spotDirection;
  if (ImGui::DragFloat3("spot direction", &d.x, 0.01f, -100.0f, 100.0f, "%.2f", kClamp))
    editor_.setSpotDirection(i, d);
  ImGui::EndDisabled();
  ImGui::BeginDisabled(directional);
  glm::vec3 k = l.attenuation;
  if (ImGui::DragFloat3("attenuation", &k.x, 0.005f, 0.0f, 100.0f, "%.3f", kClamp))
    editor_.setAttenuation(i, k);
  ImGui::EndDisabled();
  ImGui::TextDisabled(directional ? "x y z w; a directional light is not attenuated"
                                  : "x y z w; attenuation 1 / (k0 + k1 d + k2 d^2)");
  ImGui::EndDisabled();
}

void UiSession::objectPanel() {
  const scene::Scene& s = editor_.scene();
  if (s.objects.empty()) {
    ImGui::TextDisabled("no objects");
    return;
  }
  object_ = std::clamp(object_, 0, int(s.objects.size()) - 1);
  auto name = [&](int k) {
    const scene::Object& o = s.objects[std::size_t(k)];
    char text[96];
    const MaterialPreset* p = scene::findPreset(o.front);
    std::snprintf(text, sizeof text, "%d: %s at (%.1f, %.1f, %.1f)%s%s", k,
                  scene::meshKindName(o.mesh.kind), o.translate.x, o.translate.y, o.translate.z,
                  p ? " " : "", p ? p->name : "");
    return std::string(text);
  };
  if (ImGui::BeginCombo("object", name(object_).c_str())) {
    for (int k = 0; k < int(s.objects.size()); ++k)
      if (ImGui::Selectable(name(k).c_str(), k == object_)) object_ = k;
    ImGui::EndCombo();
  }
  if (s.objects.size() > 1) {
    char label[48];
    std::snprintf(label, sizeof label, "edit all %zu objects at once", s.objects.size());
    ImGui::Checkbox(label, &allObjects_);
  }
  if (ImGui::BeginTabBar("faces")) {
    if (ImGui::BeginTabItem("front material")) {
      materialEditor(Face::Front);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("back material")) {
      const scene::Object& o = s.objects[std::size_t(object_)];
      bool separate = o.back.has_value();
      if (ImGui::Checkbox("own back material", &separate))
        editor_.setSeparateBack(object_, separate);
      if (!s.model.twoSide)
        ImGui::TextWrapped("Back faces use the front material unless two-sided lighting is on.");
      materialEditor(Face::Back);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  // Tessellation of the selected object (or of every object of its kind).
  const scene::Object& o = s.objects[std::size_t(object_)];
  scene::MeshSpec m = o.mesh;
  bool edited = false;
  switch (m.kind) {
    case scene::MeshKind::Sphere:
    case scene::MeshKind::Cylinder: {
      int v[2] = {m.slices, m.stacks};
      edited = ImGui::DragInt2(
          "slices, stacks", v, 0.2f,
          m.kind == scene::MeshKind::Sphere ? scene::kMinSphereStacks : scene::kMinCylinderStacks,
          scene::kMaxTessellation, "%d", kClamp);
      m.slices = std::max(v[0], 3);
      m.stacks = v[1];
      break;
    }
    case scene::MeshKind::Torus: {
      int v[2] = {m.sides, m.rings};
      edited = ImGui::DragInt2("sides, rings", v, 0.2f, scene::kMinSidesRings,
                               scene::kMaxTessellation, "%d", kClamp);
      m.sides = v[0];
      m.rings = v[1];
      break;
    }
    case scene::MeshKind::Plane:
    case scene::MeshKind::Cube:
      edited = ImGui::DragInt("divisions", &m.divisions, 0.1f, scene::kMinDivisions,
                              scene::kMaxTessellation, "%d", kClamp);
      break;
  }
  if (edited) allObjects_ ? editor_.setAllTessellation(m) : editor_.setTessellation(object_, m);
  std::size_t triangles = 0;
  for (const scene::Object& each : s.objects) triangles += scene::triangleCount(each.mesh);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("triangles: %zu in this object, %zu in the scene",
                     scene::triangleCount(o.mesh), triangles);
  ImGui::PopStyleColor();
  noteItem("status.triangles");
}

void UiSession::materialEditor(Face face) {
  const scene::Object& o = editor_.scene().objects[std::size_t(object_)];
  const scene::Material& m = face == Face::Back && o.back ? *o.back : o.front;
  ImGui::PushID(face == Face::Front ? "front" : "back");
  const MaterialPreset* current = scene::findPreset(m);
  if (ImGui::BeginCombo("preset", current ? current->name : "(custom)")) {
    for (const MaterialPreset& p : scene::materialPresets()) {
      if (ImGui::Selectable(p.name, &p == current))
        allObjects_ ? editor_.applyPresetToAll(face, p) : editor_.applyPreset(object_, face, p);
    }
    ImGui::EndCombo();
  }
  const std::pair<const char*, MaterialColor> colours[] = {{"ambient", MaterialColor::Ambient},
                                                           {"diffuse", MaterialColor::Diffuse},
                                                           {"specular", MaterialColor::Specular},
                                                           {"emission", MaterialColor::Emission}};
  for (const auto& [label, which] : colours) {
    glm::vec4 c = which == MaterialColor::Ambient    ? m.ambient
                  : which == MaterialColor::Diffuse  ? m.diffuse
                  : which == MaterialColor::Specular ? m.specular
                                                     : m.emission;
    if (ImGui::ColorEdit4(label, &c.x, kColorFlags)) {
      allObjects_ ? editor_.setAllMaterialColor(face, which, c)
                  : editor_.setMaterialColor(object_, face, which, c);
    }
  }
  float shininess = m.shininess;
  if (ImGui::SliderFloat("shininess", &shininess, 0.0f, scene::kGlMaxShininess, "%.2f",
                         ImGuiSliderFlags_Logarithmic | kClamp)) {
    allObjects_ ? editor_.setAllShininess(face, shininess)
                : editor_.setShininess(object_, face, shininess);
  }
  ImGui::PopID();
}

void UiSession::viewPanel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("View", nullptr, kPanelFlags);
  const char* names[] = {"GL", "reference", "side by side", "diff"};
  for (int v = 0; v < 4; ++v) {
    if (v) ImGui::SameLine();
    char label[32];
    std::snprintf(label, sizeof label, "%d %s", v + 1, names[v]);
    if (ImGui::RadioButton(label, int(view_) == v)) view_ = ViewMode(v);
  }
  ImGui::SameLine();
  ImGui::Checkbox("markers (M)", &markers_);
  if (view_ == ViewMode::Diff) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x));
    if (ImGui::BeginCombo("##scale", kHeatScales[heatScale_].name)) {
      for (int k = 0; k < int(std::size(kHeatScales)); ++k)
        if (ImGui::Selectable(kHeatScales[k].name, k == heatScale_)) heatScale_ = k;
      ImGui::EndCombo();
    }
  }
  // Both renderers' times and the current error.
  if (gl_) {
    if (!gl_->refusals.empty())
      ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "GL refuses this scene: %s",
                         gl_->refusals.front().c_str());
    else
      ImGui::Text("GL %.1f ms (draw %.1f, read %.1f)%s", gl_->totalMs, gl_->frame.drawMs,
                  gl_->frame.readMs, gl_->revision != editor_.revision() ? " ..." : "");
  } else {
    ImGui::TextDisabled("GL: rendering...");
  }
  ImGui::SameLine();
  if (reference_ && reference_->output) {
    ImGui::Text("| reference %.0f ms%s", reference_->totalMs,
                reference_->revision != editor_.revision() ? " (computing...)" : "");
  } else {
    ImGui::TextDisabled("| reference: computing...");
  }
  ImGui::SameLine();
  ImGui::TextDisabled("| UI %.1f ms", uiMs_);
  if (diffValid_) {
    ImGui::Text("max |GL - reference|: %.3g interior, %.3g with edges", diff_->maxInterior,
                diff_->maxAll);
    if (diff_->worstX >= 0)
      ImGui::TextDisabled("worst interior pixel (%d, %d)", diff_->worstX, diff_->worstY);
  } else {
    ImGui::TextDisabled("max |GL - reference|: waiting for both renderers");
  }
  if (view_ == ViewMode::Diff && diffValid_) {
    // The colour bar of the heatmap: viridis from 0 to the scale.
    const double scale = diff_->scale;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float barW = 200, barH = 10;
    for (int k = 0; k < 50; ++k) {
      float rgb[3];
      compare::viridis(k / 49.0, rgb);
      const ImU32 col = ImGui::ColorConvertFloat4ToU32(ImVec4(rgb[0], rgb[1], rgb[2], 1));
      draw->AddRectFilled(ImVec2(at.x + barW * k / 50, at.y + 2),
                          ImVec2(at.x + barW * (k + 1) / 50, at.y + 2 + barH), col);
    }
    ImGui::Dummy(ImVec2(barW, barH + 4));
    ImGui::SameLine();
    ImGui::Text("0 ... %.3g (max over RGB; white: coverage differs)", scale);
  }
  if (!result_.report.glErrors.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "GL error: %s",
                       result_.report.glErrors.front().c_str());
  if (!status_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", status_.c_str());
    ImGui::PopStyleColor();
    noteItem("status.message");
  }
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  pictures(origin, avail);
  ImGui::End();
}

void UiSession::pictures(ImVec2 origin, ImVec2 area) {
  const scene::Scene& s = editor_.scene();
  const float iw = float(s.image.width), ih = float(s.image.height);
  if (area.x < 8 || area.y < 8 || iw <= 0 || ih <= 0) return;
  const bool two = view_ == ViewMode::SideBySide;
  const float slotW = two ? (area.x - 8) / 2 : area.x;
  const float scale = std::min(slotW / iw, area.y / ih);
  const ImVec2 size(iw * scale, ih * scale);
  auto place = [&](int slot) {
    return ImVec2(origin.x + slot * (slotW + 8) + (slotW - size.x) / 2, origin.y);
  };
  pictureMin_ = place(0);
  pictureMax_ = ImVec2(pictureMin_.x + size.x, pictureMin_.y + size.y);
  if (two) pictureMax_.x = place(1).x + size.x;
  noteRect("picture", pictureMin_, pictureMax_);
  switch (view_) {
    case ViewMode::Gl:
      picture(glTexture_, place(0), size, "gl");
      break;
    case ViewMode::Reference:
      picture(referenceTexture_, place(0), size, "reference");
      break;
    case ViewMode::SideBySide:
      picture(glTexture_, place(0), size, "gl");
      picture(referenceTexture_, place(1), size, "reference");
      break;
    case ViewMode::Diff:
      picture(diffValid_ ? diffTexture_ : Texture(), place(0), size, "diff");
      break;
  }
}

void UiSession::picture(const Texture& t, ImVec2 at, ImVec2 size, const char* id) {
  ImGui::SetCursorScreenPos(at);
  const bool refused = gl_ && !gl_->refusals.empty() && std::string(id) != "reference";
  if (t.ready() && !refused) {
    ImGui::Image(t.id(), size);
    // Drawn by ImGui over the texture: in no picture read back (GL's or the reference's).
    if (markers_ && std::string(id) != "diff") markersOverlay(at, size);
  } else {
    ImGui::GetWindowDrawList()->AddRect(at, ImVec2(at.x + size.x, at.y + size.y),
                                        IM_COL32(90, 90, 90, 255));
    ImGui::SetCursorScreenPos(ImVec2(at.x + 8, at.y + 8));
    ImGui::PushTextWrapPos(at.x + size.x - 8);
    if (refused)
      ImGui::TextWrapped("GL refuses this scene (target = \"reference\"): %s",
                         gl_->refusals.front().c_str());
    else
      ImGui::TextDisabled("%s: rendering...", id);
    ImGui::PopTextWrapPos();
  }
  // The picture is a widget: dragging it orbits the camera (even past its edge), the wheel
  // zooms, and the hover shows the terms at the pixel.
  ImGui::SetCursorScreenPos(at);
  ImGui::InvisibleButton(id, size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive() && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Right))
      editor_.turnLight(lightTab_, io.MouseDelta.x * 0.5f, io.MouseDelta.y * 0.5f);
    else
      editor_.orbit(io.MouseDelta.x * 0.5f, io.MouseDelta.y * 0.5f);
  }
  if (!ImGui::IsItemHovered()) return;
  if (io.MouseWheel != 0) editor_.zoom(std::pow(1.1f, io.MouseWheel));
  const scene::Scene& s = editor_.scene();
  const int px = int((io.MousePos.x - at.x) / size.x * float(s.image.width));
  const int py = int((io.MousePos.y - at.y) / size.y * float(s.image.height));
  if (px >= 0 && py >= 0 && px < s.image.width && py < s.image.height && !ImGui::IsItemActive())
    hoverTooltip(px, py);
}

void UiSession::hoverTooltip(int px, int py) {
  beginHover();
  ImGui::Text("pixel (%d, %d), row 0 at the top", px, py);
  auto rgba = [](const char* what, const float* v) {
    ImGui::Text("%-9s %.5f %.5f %.5f %.2f", what, v[0], v[1], v[2], v[3]);
  };
  if (gl_ && gl_->color && gl_->color->width > px && gl_->color->height > py)
    rgba("GL", gl_->color->at(px, py));
  const bool fresh = reference_ && reference_->output && reference_->revision == editor_.revision();
  if (!fresh || reference_->output->color.width <= px || reference_->output->color.height <= py) {
    ImGui::TextDisabled("reference: computing...");
    endHover();
    return;
  }
  const reference::RenderOutput<float>& out = *reference_->output;
  rgba("reference", out.color.at(px, py));
  const std::size_t i = out.index(px, py);
  if (out.object[i] == reference::kNoObject) {
    ImGui::TextDisabled("background");
    endHover();
    return;
  }
  const std::size_t object = std::size_t(out.object[i]);
  const bool back = reference_->scene.model.twoSide && out.frontFacing[i] == 0;
  ImGui::Text("object %zu (%s), triangle %d, %s face", object,
              scene::meshKindName(reference_->scene.objects[object].mesh.kind), out.triangle[i],
              out.frontFacing[i] ? "front" : "back");
  if (out.eyePosition.size() <= i) {
    endHover();
    return;
  }
  const glm::vec3 p = out.eyePosition[i], n = out.eyeNormal[i];
  ImGui::Text("eye position %.4f %.4f %.4f", p.x, p.y, p.z);
  ImGui::Text("normal       %.4f %.4f %.4f", n.x, n.y, n.z);
  try {
    const reference::LightingSetup<float> setup =
        reference::makeSetup<float>(reference_->scene, *reference_->prepared, object);
    const reference::Terms<float> t = reference::terms(setup, glm::vec4(p, 1.0f), n, back);
    const std::vector<int> lights = reference::enabledLights(reference_->scene, object);
    ImGui::Separator();
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("GL 2.1 §2.14.1 at this surface point, in float%s",
                       reference_->scene.render.shade == scene::Shade::Phong
                           ? ""
                           : " (Gouraud and flat shading light the vertices, not here)");
    ImGui::PopStyleColor();
    // Four narrow columns (the notes under the table): the window fits beside the picture.
    std::vector<std::string> notes;
    if (ImGui::BeginTable("terms", 4, ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg)) {
      auto row = [&notes](const char* term, const glm::vec4& c, const std::string& note) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(term);
        for (int k = 0; k < 3; ++k) {
          ImGui::TableNextColumn();
          ImGui::Text("%.5f", c[k]);
        }
        if (!note.empty() && note != "e_cm" && note != "a_cm * a_cs" &&
            note != "clamped to [0, 1]" && note != "separate specular")
          notes.push_back(term + std::string(": ") + note);
      };
      row("emission", t.emission, "e_cm");
      row("scene ambient", t.sceneAmbient, "a_cm * a_cs");
      for (std::size_t j = 0; j < t.lights.size(); ++j) {
        const reference::LightTerms<float>& l = t.lights[j];
        const int gl = j < lights.size() ? lights[j] : int(j);
        char name[32];
        std::snprintf(name, sizeof name, "L%d ambient", gl);
        row(name, l.ambient,
            "att " + format("%.4g", l.attenuation) + ", spot " + format("%.4g", l.spot));
        std::snprintf(name, sizeof name, "L%d diffuse", gl);
        row(name, l.diffuse, "n.L = " + format("%.5f", l.nDotL));
        std::snprintf(name, sizeof name, "L%d specular", gl);
        row(name, l.specular,
            "n.h = " + format("%.5f", l.nDotH) + ", (n.h)^s = " + format("%.5g", l.specularPower));
      }
      row("primary", t.result.primary, "clamped to [0, 1]");
      if (reference_->scene.model.colorControl == scene::ColorControl::SeparateSpecular)
        row("secondary", t.result.secondary, "separate specular");
      ImGui::EndTable();
    }
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    for (const std::string& note : notes) ImGui::TextWrapped("%s", note.c_str());
    ImGui::PopStyleColor();
  } catch (const std::exception& e) {
    ImGui::TextDisabled("terms: %s", e.what());
  }
  endHover();
}

// The hover's window: beside the picture (right, else left), else under it, never over it.
void UiSession::beginHover() {
  const ImGuiIO& io = ImGui::GetIO();
  const float gap = 8;
  // Anchored at the edge that faces the picture (the pivot), so that a window growing from
  // one frame to the next (the reference's terms arrive) grows away from the picture. Which
  // side: by the widest the window gets (its text wraps at 300 pixels), or the last width.
  const float width = std::max(tooltipSize_.x, 340.0f);
  ImVec2 pos(pictureMax_.x + gap, pictureMin_.y), pivot(0, 0);
  if (pos.x + width > io.DisplaySize.x) {
    if (pictureMin_.x - gap - width >= 0) {
      pos.x = pictureMin_.x - gap;
      pivot.x = 1;
    } else {
      pos = ImVec2(pictureMin_.x, pictureMax_.y + gap);
    }
  }
  ImGui::SetNextWindowPos(pos, ImGuiCond_Always, pivot);
  ImGui::SetNextWindowBgAlpha(0.94f);
  ImGui::Begin("##hover", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoFocusOnAppearing |
                   ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoSavedSettings);
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 300.0f);
}

void UiSession::endHover() {
  ImGui::PopTextWrapPos();
  tooltipSize_ = ImGui::GetWindowSize();
  const ImVec2 at = ImGui::GetWindowPos();
  noteRect("tooltip", at, ImVec2(at.x + tooltipSize_.x, at.y + tooltipSize_.y));
  ImGui::End();
}

// Each light on: its position (a disc, labelled), a spot's cone (rim and four edges), a
// directional light's direction (from the scene's centre towards the light).
void UiSession::markersOverlay(ImVec2 at, ImVec2 size) {
  const EditableState& st = editor_.state();
  const scene::Scene& s = editor_.scene();
  const scene::Camera& c = s.camera;
  const float aspect = s.image.height > 0 ? float(s.image.width) / float(s.image.height) : 1.0f;
  const glm::mat4 clipFromEye =
      c.projection == scene::Projection::Perspective
          ? glm::perspectiveRH_NO(glm::radians(c.fovY), aspect, c.zNear, c.zFar)
          : glm::orthoRH_NO(c.ortho[0], c.ortho[1], c.ortho[2], c.ortho[3], c.zNear, c.zFar);
  const glm::mat4 eyeFromWorld = editor_.eyeFromWorld();
  auto project = [&](const glm::vec3& eye, ImVec2& out) {
    const glm::vec4 clip = clipFromEye * glm::vec4(eye, 1.0f);
    if (clip.w <= 1e-6f) return false;
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    out = ImVec2(at.x + (ndc.x + 1.0f) * 0.5f * size.x, at.y + (1.0f - ndc.y) * 0.5f * size.y);
    return true;
  };
  const glm::vec3 centre = glm::vec3(eyeFromWorld * glm::vec4(c.center, 1.0f));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->PushClipRect(at, ImVec2(at.x + size.x, at.y + size.y), true);
  const ImU32 ink = IM_COL32(255, 230, 90, 255), shadow = IM_COL32(0, 0, 0, 200);
  for (int i = 0; i < scene::kMaxLights; ++i) {
    if (!st.lightOn[i]) continue;
    const scene::Light& l = st.lights[i];
    const glm::mat4 m = l.space == scene::LightSpace::Eye ? glm::mat4(1.0f) : eyeFromWorld;
    const glm::vec4 pe = m * l.position;
    char label[24];
    ImVec2 p;
    if (l.position.w == 0.0f) {
      // Directional: a line from the scene's centre towards the light, on the screen as long
      // as the direction's part across the view (a light straight behind the eye: a dot).
      const glm::vec3 d =
          glm::length(glm::vec3(pe)) > 0 ? glm::normalize(glm::vec3(pe)) : glm::vec3(0, 0, 1);
      const float eps = 0.01f * std::max(glm::length(centre), 1.0f);
      ImVec2 q, e;
      if (!project(centre, q) || !project(centre + d * eps, e)) continue;
      const float sx = e.x - q.x, sy = e.y - q.y, len = std::sqrt(sx * sx + sy * sy);
      const float across = std::sqrt(std::max(0.0f, 1.0f - d.z * d.z));
      const float reach = 0.35f * std::min(size.x, size.y) * across;
      p = len > 1e-6f ? ImVec2(q.x + sx / len * reach, q.y + sy / len * reach) : q;
      draw->AddLine(p, q, shadow, 3.0f);
      draw->AddLine(p, q, ink, 1.5f);
      std::snprintf(label, sizeof label, "L%d (w = 0)", i);
    } else {
      const glm::vec3 pos = glm::vec3(pe) / pe.w;
      if (!project(pos, p)) continue;
      if (l.isSpot()) {
        const glm::vec3 axis3 = glm::mat3(m) * l.spotDirection;
        if (glm::length(axis3) > 0) {
          const glm::vec3 axis = glm::normalize(axis3);
          const glm::vec3 helper =
              std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
          const glm::vec3 u = glm::normalize(glm::cross(axis, helper)), v = glm::cross(axis, u);
          // The cone down to the depth of the scene's centre along its axis (where the
          // lit disc is, on a plane through the centre facing the spot).
          const float along = glm::dot(centre - pos, axis);
          const float reach = along > 0.05f ? along : std::max(glm::length(centre - pos), 0.5f);
          const float spread = std::min(std::tan(glm::radians(l.spotCutoff)), 4.0f);
          ImVec2 rim[24];
          bool all = true;
          for (int k = 0; k < 24; ++k) {
            const float phi = 6.2831853f * float(k) / 24.0f;
            const glm::vec3 side = u * std::cos(phi) + v * std::sin(phi);
            all = project(pos + (axis + side * spread) * reach, rim[k]) && all;
          }
          if (all) {
            draw->AddPolyline(rim, 24, shadow, ImDrawFlags_Closed, 3.0f);
            draw->AddPolyline(rim, 24, ink, ImDrawFlags_Closed, 1.5f);
            for (int k = 0; k < 24; k += 6) draw->AddLine(p, rim[k], ink, 1.0f);
          }
        }
      }
      std::snprintf(label, sizeof label, "L%d", i);
    }
    const ImU32 fill = ImGui::ColorConvertFloat4ToU32(
        ImVec4(std::clamp(l.diffuse.r, 0.0f, 1.0f), std::clamp(l.diffuse.g, 0.0f, 1.0f),
               std::clamp(l.diffuse.b, 0.0f, 1.0f), 1.0f));
    draw->AddCircleFilled(p, 6.0f, fill);
    draw->AddCircle(p, 7.0f, shadow, 0, 2.0f);
    draw->AddCircle(p, 6.0f, ink, 0, 1.5f);
    draw->AddText(ImVec2(p.x + 9, p.y - 7), shadow, label);
    draw->AddText(ImVec2(p.x + 8, p.y - 8), ink, label);
    if (p.x >= at.x && p.y >= at.y && p.x <= at.x + size.x && p.y <= at.y + size.y)
      noteRect("marker.L" + std::to_string(i), ImVec2(p.x - 7, p.y - 7), ImVec2(p.x + 7, p.y + 7));
  }
  draw->PopClipRect();
}

void UiSession::listingPanel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("GL calls", nullptr, kPanelFlags);
  if (ImGui::Button("Copy (C)")) copyRequested_ = true;
  ImGui::SameLine();
  if (ImGui::Button("Export TOML + C (E)")) exportAll();
  ImGui::SameLine();
  if (ImGui::Button("Screenshot (S)")) screenshotRequested_ = true;
  ImGui::TextWrapped("%zu calls from GL's initial state make this picture; %zu changed by %s.",
                     listing_.size(), changedCount_,
                     listingCause_.empty() ? "the last edit" : listingCause_.c_str());
  ImGui::Separator();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("Drag any underlined number left or right to edit it. %s", kMatrixNote);
  ImGui::PopStyleColor();
  ImGui::BeginChild("listing", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  const float line = ImGui::GetTextLineHeightWithSpacing();
  if (scrollToChange_ && !dragging_) {
    const auto first = std::find(changed_.begin(), changed_.end(), true);
    if (first != changed_.end()) {
      const std::size_t k = std::size_t(first - changed_.begin());
      std::size_t row = 0;
      while (row < rows_.size() && rows_[row].first < k) ++row;
      const float target = float(row) * line;
      if (target < ImGui::GetScrollY() ||
          target > ImGui::GetScrollY() + ImGui::GetWindowHeight() - 2 * line)
        ImGui::SetScrollY(std::max(0.0f, target - 3 * line));
    }
  }
  scrollToChange_ = false;
  // Scripted literal drag: its line scrolled into view until the press.
  if (options_.literalDrag && frame_ <= options_.literalDrag->frame) {
    for (std::size_t row = 0; row < rows_.size(); ++row) {
      if (rows_[row].second ||
          model_[rows_[row].first].text.rfind(options_.literalDrag->line, 0) != 0)
        continue;
      const float target = float(row) * line;
      if (target < ImGui::GetScrollY() ||
          target > ImGui::GetScrollY() + ImGui::GetWindowHeight() - 2 * line)
        ImGui::SetScrollY(std::max(0.0f, target - 3 * line));
      break;
    }
  }
  ImGuiListClipper clipper;
  clipper.Begin(int(rows_.size()));
  while (clipper.Step()) {
    for (int r = clipper.DisplayStart; r < clipper.DisplayEnd; ++r) {
      const auto [k, isNote] = rows_[std::size_t(r)];
      if (isNote) {
        ImGui::TextDisabled("    // %s", model_[k].note.c_str());
        continue;
      }
      listingLine(model_[k], k < changed_.size() && changed_[k]);
    }
  }
  ImGui::EndChild();
  ImGui::End();
  // A literal being dragged: its value is the drag's start plus the distance moved, through
  // the editor (one undo step: the same key until the button is released).
  if (dragging_) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const float dx = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.0f).x;
      if (applyLiteral(editor_, dragging_->literal,
                       dragging_->start + dx * dragStep(dragging_->literal)))
        ++result_.report.literalEdits;
    } else {
      dragging_.reset();
    }
  }
}

// One call, its literals underlined and draggable (the widgets' ids are the literals' keys:
// the same across renders while the call stays).
void UiSession::listingLine(const ListingLine& l, bool hot) {
  const float lineHeight = ImGui::GetTextLineHeightWithSpacing();
  const ImVec4 colour =
      hot ? ImVec4(1.0f, 0.9f, 0.4f, 1.0f) : ImGui::GetStyleColorVec4(ImGuiCol_Text);
  if (hot) {
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::GetWindowDrawList()->AddRectFilled(
        at, ImVec2(at.x + ImGui::CalcTextSize(l.text.c_str()).x + 16, at.y + lineHeight),
        IM_COL32(90, 75, 0, 255));
  }
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  ImGui::TextUnformatted(hot ? "> " : "  ");
  std::size_t from = 0;
  const bool scriptedTarget = options_.literalDrag &&
                              l.text.rfind(options_.literalDrag->line, 0) == 0 &&
                              frame_ <= options_.literalDrag->frame;
  for (std::size_t n = 0; n < l.literals.size(); ++n) {
    const Literal& lit = l.literals[n];
    ImGui::SameLine(0, 0);
    if (lit.begin > from) {
      const std::string piece = l.text.substr(from, lit.begin - from);
      ImGui::TextUnformatted(piece.c_str());
      ImGui::SameLine(0, 0);
    }
    const std::string number = l.text.substr(lit.begin, lit.end - lit.begin);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const ImVec2 size = ImGui::CalcTextSize(number.c_str());
    ImGui::InvisibleButton(lit.key.c_str(), ImVec2(size.x, ImGui::GetTextLineHeight()));
    const bool active = ImGui::IsItemActive(), hovered = ImGui::IsItemHovered();
    if (ImGui::IsItemActivated()) dragging_ = Dragging{lit, lit.value};
    if (active || hovered) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    if (active || hovered)
      draw->AddRectFilled(at, ImVec2(at.x + size.x, at.y + size.y),
                          active ? IM_COL32(60, 110, 180, 255) : IM_COL32(50, 70, 100, 255));
    draw->AddText(at, ImGui::GetColorU32(ImGuiCol_Text), number.c_str());
    draw->AddLine(ImVec2(at.x, at.y + size.y), ImVec2(at.x + size.x, at.y + size.y),
                  IM_COL32(120, 160, 220, 200));
    if (scriptedTarget && int(n) == options_.literalDrag->literal)
      dragTarget_ = ImVec2(at.x + size.x * 0.5f, at.y + size.y * 0.5f);
    from = lit.end;
  }
  ImGui::SameLine(0, 0);
  ImGui::TextUnformatted(l.text.substr(from).c_str());
  ImGui::PopStyleColor();
}

// Scripted runs: the mouse of WindowOptions::literalDrag (after the GLFW backend read the real
// one), as a person's hand would move it: over the literal, press, move, release.
void UiSession::scriptedMouse() {
  if (!scripted() || !options_.literalDrag || dragTarget_.x < 0) return;
  const WindowOptions::LiteralDrag& d = *options_.literalDrag;
  const int t = frame_ - d.frame;
  if (t < 0 || t > 5) return;
  if (t == 0) dragFound_ = true;  // the literal was drawn before the press
  ImGuiIO& io = ImGui::GetIO();
  const float moved = t <= 1 ? 0.0f : t == 2 ? d.pixels * 0.5f : d.pixels;
  io.MousePos = ImVec2(dragTarget_.x + moved, dragTarget_.y);
  io.MouseDown[0] = t >= 1 && t <= 3;
  if (t == 5 && d.undoAfter) editor_.undo();  // as Ctrl+Z does
}

void UiSession::keysWindow() {
  ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin(
      "Keys", &showKeys_,
      ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoMove);
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& [key, what] : kKeyList) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(ImVec4(1.0f, 0.9f, 0.4f, 1.0f), "%s", key);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(what);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("Hover the picture: the lighting terms at that pixel.");
  ImGui::End();
}

}  // namespace

WindowResult runWindow(const WindowOptions& options) {
  WindowResult result;
  if (options.noUi && (options.scene.image.width > scene::kMaxImageSide ||
                       options.scene.image.height > scene::kMaxImageSide)) {
    result.status = WindowStatus::BadInput;
    result.error = "the scene is too large for a window";
    return result;
  }
  if (!glfwInit()) {
    result.status = WindowStatus::NoDisplay;
    result.error = glfwErrorText();
    return result;
  }
  // A compatibility context (fixed-function GL): asking for 2.1 gives Mesa's highest
  // compatibility profile. 8-bit RGBA with a 24-bit depth buffer, as OSMesa's.
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  glfwWindowHint(GLFW_RED_BITS, 8);
  glfwWindowHint(GLFW_GREEN_BITS, 8);
  glfwWindowHint(GLFW_BLUE_BITS, 8);
  glfwWindowHint(GLFW_ALPHA_BITS, 8);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_RESIZABLE, options.noUi ? GLFW_FALSE : GLFW_TRUE);
  const int width = options.noUi ? options.scene.image.width : options.width;
  const int height = options.noUi ? options.scene.image.height : options.height;
  const std::string title = "lightlab window: " + (options.scene.name.empty() ? std::string("scene")
                                                                              : options.scene.name);
  GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    result.status = WindowStatus::NoDisplay;
    result.error = "no window with a GL compatibility context: " + glfwErrorText();
    glfwTerminate();
    return result;
  }
  Input input;
  glfwSetWindowUserPointer(window, &input);
  installCallbacks(window);
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options.frames > 0 ? 0 : 1);  // scripted runs measure, not wait for vsync
  if (options.noUi) {
    SceneOnlySession session(options, window, result);
    session.run();
  } else {
    // The scene's context: a hidden window's, current on the GL worker thread.
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    GLFWwindow* sceneWindow = glfwCreateWindow(16, 16, "lightlab scene", nullptr, nullptr);
    glfwDefaultWindowHints();
    if (sceneWindow == nullptr) {
      result.status = WindowStatus::NoDisplay;
      result.error = "no second GL context for the scene: " + glfwErrorText();
    } else {
      {
        UiSession session(options, window, sceneWindow, result);
        session.run();
      }
      glfwDestroyWindow(sceneWindow);
    }
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return result;
}

}  // namespace lightlab::window
