// The window with its UI at 1280×720 (issue 18): every section's tab, the open tab's contents
// and the status lines lie within the window; the hover's window never covers the picture;
// the lights' markers are drawn over the picture but are in none of the pixels GL read back;
// dragging a number of the call listing with the mouse edits the scene, as one undo step.
// Reads the layout the session reports (WindowReport::layout). Runs under xvfb-run.
#include "image/image.h"
#include "scene/load.h"
#include "window/window_app.h"
#include "window_test_scenes.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

namespace lightlab::window {
namespace {

WindowOptions at1280x720(const std::string& scene) {
  WindowOptions o;
  o.scene = gallery(scene);
  o.width = 1280;
  o.height = 720;
  o.frames = 8;
  return o;
}

std::optional<UiRect> find(const WindowReport& r, const std::string& name) {
  for (const UiRect& rect : r.layout)
    if (rect.name == name) return rect;
  return std::nullopt;
}

std::string text(const UiRect& r) {
  return r.name + " (" + std::to_string(r.x0) + ", " + std::to_string(r.y0) + ")-(" +
         std::to_string(r.x1) + ", " + std::to_string(r.y1) + ")";
}

bool inside(const UiRect& inner, const UiRect& outer) {
  return inner.x0 >= outer.x0 && inner.y0 >= outer.y0 && inner.x1 <= outer.x1 &&
         inner.y1 <= outer.y1;
}

bool overlap(const UiRect& a, const UiRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

WindowResult run(const WindowOptions& o) {
  WindowResult r = runWindow(o);
  EXPECT_EQ(r.status, WindowStatus::Ok) << r.error;
  EXPECT_TRUE(r.report.glErrors.empty());
  return r;
}

TEST(WindowLayout, EverySectionAndStatusLineFitsAt1280x720) {
  for (const char* sceneName : {"material-presets", "spot"}) {
    for (int tab = 0; tab < 4; ++tab) {
      SCOPED_TRACE(std::string(sceneName) + ", tab " + std::to_string(tab));
      WindowOptions o = at1280x720(sceneName);
      o.controlsTab = tab;
      // LIGHTLAB_LAYOUT_SHOTS=DIR: each layout's screenshot is kept there (to look at it).
      if (const char* shots = std::getenv("LIGHTLAB_LAYOUT_SHOTS"))
        o.screenshot =
            std::string(shots) + "/layout-" + sceneName + "-tab" + std::to_string(tab) + ".png";
      const WindowResult r = run(o);
      const std::optional<UiRect> window = find(r.report, "window");
      ASSERT_TRUE(window);
      EXPECT_EQ(window->x1, 1280.0f);
      EXPECT_EQ(window->y1, 720.0f);
      const std::optional<UiRect> panel = find(r.report, "panel.controls");
      ASSERT_TRUE(panel);
      for (const char* name : {"tab.Lights", "tab.Materials", "tab.Model, shading", "tab.Camera"}) {
        const std::optional<UiRect> header = find(r.report, name);
        ASSERT_TRUE(header) << name;
        EXPECT_TRUE(inside(*header, *panel)) << text(*header) << " not in " << text(*panel);
      }
      // The open tab's last widget ends above the window's bottom edge.
      const std::optional<UiRect> end = find(r.report, "controls.end");
      ASSERT_TRUE(end);
      EXPECT_LE(end->y1, window->y1) << text(*end);
      if (tab == 1) {
        const std::optional<UiRect> status = find(r.report, "status.triangles");
        ASSERT_TRUE(status);
        EXPECT_TRUE(inside(*status, *panel)) << text(*status) << " not in " << text(*panel);
      }
    }
  }
}

TEST(WindowLayout, HoverWindowIsBesideThePictureNotOverIt) {
  WindowOptions o = at1280x720("spot");
  const WindowResult first = run(o);
  const std::optional<UiRect> picture = find(first.report, "picture");
  ASSERT_TRUE(picture);
  EXPECT_FALSE(find(first.report, "tooltip"));  // no hover, no window
  o.hoverX = (picture->x0 + picture->x1) / 2;
  o.hoverY = (picture->y0 + picture->y1) / 2;
  const WindowResult hovered = run(o);
  const std::optional<UiRect> tooltip = find(hovered.report, "tooltip");
  ASSERT_TRUE(tooltip);
  EXPECT_FALSE(overlap(*tooltip, *picture)) << text(*tooltip) << " over " << text(*picture);
  EXPECT_TRUE(inside(*tooltip, *find(hovered.report, "window"))) << text(*tooltip);
  // Small: at most a quarter of the window.
  EXPECT_LE((tooltip->x1 - tooltip->x0) * (tooltip->y1 - tooltip->y0), 1280.0f * 720.0f / 4)
      << text(*tooltip);
}

TEST(WindowLayout, MarkersAreDrawnOverThePictureAndNotInGlsPixels) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  WindowOptions o = at1280x720("spot");
  o.screenshot = dir + "/lightlab-markers-on.png";
  const WindowResult on = run(o);
  o.markers = false;
  o.screenshot = dir + "/lightlab-markers-off.png";
  const WindowResult off = run(o);
  const std::optional<UiRect> marker = find(on.report, "marker.L0");
  ASSERT_TRUE(marker);
  EXPECT_FALSE(find(off.report, "marker.L0"));
  // GL's pixels (those compared with the reference) are the same with and without them.
  ASSERT_FALSE(on.report.glPicture.pixels.empty());
  EXPECT_TRUE(on.report.glPicture.pixels == off.report.glPicture.pixels);
  // The window's own pixels under the marker differ: the overlay is drawn.
  const image::ReadResult a = image::read(dir + "/lightlab-markers-on.png");
  const image::ReadResult b = image::read(dir + "/lightlab-markers-off.png");
  ASSERT_TRUE(a.error.empty()) << a.error;
  ASSERT_TRUE(b.error.empty()) << b.error;
  std::size_t differ = 0;
  for (int y = int(marker->y0); y < int(marker->y1); ++y)
    for (int x = int(marker->x0); x < int(marker->x1); ++x)
      for (int c = 0; c < 3; ++c) differ += a.image.at(x, y)[c] != b.image.at(x, y)[c];
  EXPECT_GT(differ, 20u);  // a 14×14 box around a 6-pixel disc and its rings
  std::filesystem::remove(dir + "/lightlab-markers-on.png");
  std::filesystem::remove(dir + "/lightlab-markers-off.png");
}

TEST(WindowLayout, DraggingAListingLiteralEditsTheSceneAndUndoes) {
  WindowOptions o = at1280x720("spot");
  o.frames = 16;
  const float before = o.scene.lights.at(0).spotCutoff;
  ASSERT_EQ(before, 15.0f);
  o.literalDrag = WindowOptions::LiteralDrag{"glLightf(GL_LIGHT0, GL_SPOT_CUTOFF", 0, 20.0f};
  const WindowResult dragged = run(o);
  EXPECT_TRUE(find(dragged.report, "drag.target"));
  EXPECT_GT(dragged.report.literalEdits, 0u);
  ASSERT_FALSE(dragged.report.scene.lights.empty());
  // 20 pixels at 0.25° a pixel (dragStep): 5° more.
  EXPECT_EQ(dragged.report.scene.lights[0].spotCutoff, before + 20.0f * 0.25f);
  // Nothing else of the light changed.
  EXPECT_EQ(dragged.report.scene.lights[0].spotExponent, o.scene.lights[0].spotExponent);
  EXPECT_EQ(dragged.report.scene.lights[0].diffuse, o.scene.lights[0].diffuse);

  o.literalDrag->undoAfter = true;
  const WindowResult undone = run(o);
  EXPECT_GT(undone.report.literalEdits, 0u);
  EXPECT_EQ(undone.report.scene.lights[0].spotCutoff, before);  // the whole drag: one step
}

}  // namespace
}  // namespace lightlab::window
