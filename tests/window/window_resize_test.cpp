// The window with its UI survives being resized (down to 1×1 and back) and iconified, and
// editing while the scene renders behind the UI, without a GL error in either context.
// Runs under xvfb-run.
#include "scene/load.h"
#include "window/window_app.h"
#include "window_test_scenes.h"

#include <gtest/gtest.h>

namespace lightlab::window {
namespace {

TEST(WindowResize, SurvivesResizeAndIconify) {
  WindowOptions options;
  options.scene = gallery("intro-terms");
  options.width = 900;
  options.height = 600;
  options.frames = 16;
  options.exercise = true;
  options.view = ViewMode::SideBySide;
  const WindowResult r = runWindow(options);
  ASSERT_EQ(r.status, WindowStatus::Ok) << r.error;
  EXPECT_TRUE(r.report.glErrors.empty()) << r.report.glErrors.front();
  EXPECT_EQ(r.report.frames, 16);
  EXPECT_EQ(r.report.width, 900);  // back to its size
  EXPECT_EQ(r.report.height, 600);
  EXPECT_GE(r.report.glRenders, 1);
  EXPECT_GE(r.report.referenceRenders, 1);
  if (!r.report.iconifyTookEffect)
    std::cout << "note: no window manager here, the iconify request had no effect\n";
}

TEST(WindowResize, DraggingRendersBehindTheUi) {
  WindowOptions options;
  options.scene = gallery("spot");
  options.frames = 30;
  options.drag = true;
  options.view = ViewMode::Diff;
  const WindowResult r = runWindow(options);
  ASSERT_EQ(r.status, WindowStatus::Ok) << r.error;
  EXPECT_TRUE(r.report.glErrors.empty()) << r.report.glErrors.front();
  // Every frame edited the scene; the workers took the newest state each time they were free
  // (at least the first and the last).
  EXPECT_GE(r.report.glRenders, 2);
  EXPECT_LE(r.report.glRenders, 30);
  EXPECT_GE(r.report.referenceRenders, 2);
}

}  // namespace
}  // namespace lightlab::window
