// An edit made through the SceneEditor — the functions the window's widgets call — changes the
// GL calls and the picture as expected: the new call appears (and nothing else changes), the
// picture is OSMesa's picture of the edited scene, and a value GL would refuse never reaches
// GL. Drives the window's GL path (gl::SceneContext in a GLFW window) without a mouse.
// Runs under xvfb-run.
#include "gl/backend.h"
#include "gl/driver.h"
#include "gl/scene_context.h"
#include "scene/edit.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "window/listing_diff.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace lightlab::window {
namespace {

using scene::Face;
using scene::LightColor;
using scene::SceneEditor;

scene::Scene gallery(const std::string& name) {
  const scene::LoadResult r =
      scene::loadScene(std::string(LIGHTLAB_SOURCE_DIR "/app/scenes/") + name + ".toml");
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics.front().format());
  return r.ok() ? *r.scene : scene::Scene{};
}

struct Rendered {
  image::Image8 pixels;
  gl::CallTrace trace;
};

Rendered osmesa(const scene::Scene& s) {
  const scene::PreparedScene prepared = scene::prepare(s);
  gl::BackendOptions options;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = gl::PixelFormat::RGBA8;
  gl::BackendResult created = gl::createBackend(options);
  EXPECT_TRUE(created.backend) << created.error;
  Rendered r;
  r.pixels = image::Image8(prepared.width, prepared.height);
  if (!created.backend) return r;
  gl::Driver driver(*created.backend);
  gl::DrawOptions clientArrays;  // as the window's frames draw (scene_context.cpp)
  clientArrays.bufferObjects = false;
  gl::DrawResult drawn = driver.draw(s, prepared, clientArrays);
  EXPECT_TRUE(drawn.ok()) << drawn.error;
  created.backend->readPixels8(r.pixels.pixels.data());
  r.trace = std::move(drawn.trace);
  return r;
}

class WindowEdit : public testing::Test {
 protected:
  void SetUp() override {
    scene_ = gallery("shading-gouraud");
    ASSERT_TRUE(glfwInit()) << "no display (run under xvfb-run)";
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    window_ =
        glfwCreateWindow(scene_.image.width, scene_.image.height, "edit test", nullptr, nullptr);
    ASSERT_NE(window_, nullptr);
    glfwMakeContextCurrent(window_);
    std::string error;
    context_ = gl::SceneContext::create(window_, error);
    ASSERT_TRUE(context_) << error;
  }
  void TearDown() override {
    context_.reset();
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }

  Rendered draw(const scene::Scene& s) {
    gl::FrameRequest request;
    request.target = gl::FrameTarget::DefaultFramebuffer;
    request.format = gl::PixelFormat::RGBA8;
    gl::Frame f = context_->render(s, scene::prepare(s), request);
    EXPECT_TRUE(f.ok()) << f.error << f.drawn.error;
    EXPECT_TRUE(f.drawn.trace.fromDefaultState);
    glfwSwapBuffers(window_);
    return {std::move(f.color8), std::move(f.drawn.trace)};
  }

  // The lines of `after`'s listing that are new against `before`'s.
  static std::vector<std::string> newLines(const gl::CallTrace& before,
                                           const gl::CallTrace& after) {
    const auto a = splitLines(before.listing()), b = splitLines(after.listing());
    const std::vector<bool> changed = changedLines(a, b);
    std::vector<std::string> lines;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (changed[i]) lines.push_back(b[i]);
    return lines;
  }

  void expectSameAsOsmesa(const Rendered& window, const scene::Scene& s) {
    const Rendered expected = osmesa(s);
    EXPECT_EQ(window.trace.listing(), expected.trace.listing());
    std::size_t differ = 0, first = 0;
    for (std::size_t i = 0; i < expected.pixels.pixels.size(); ++i)
      if (window.pixels.pixels[i] != expected.pixels.pixels[i] && differ++ == 0) first = i;
    EXPECT_EQ(differ, 0u) << "first at value " << first << " (pixel " << first / 4 << "): window "
                          << int(window.pixels.pixels[first]) << ", OSMesa "
                          << int(expected.pixels.pixels[first]);
  }

  scene::Scene scene_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<gl::SceneContext> context_;
};

TEST_F(WindowEdit, LightDiffuseEditChangesOneCallAndDimsThePicture) {
  SceneEditor editor(scene_);
  const Rendered before = draw(editor.scene());
  expectSameAsOsmesa(before, editor.scene());

  ASSERT_TRUE(editor.setLightColor(0, LightColor::Diffuse, {0.5f, 0.5f, 0.5f, 1.0f}));
  const Rendered after = draw(editor.scene());
  EXPECT_EQ(newLines(before.trace, after.trace),
            (std::vector<std::string>{"glLightfv(GL_LIGHT0, GL_DIFFUSE, {0.5, 0.5, 0.5, 1});"}));
  expectSameAsOsmesa(after, editor.scene());
  // Less diffuse light: no pixel brighter, many darker (the lit side).
  std::size_t darker = 0;
  for (std::size_t i = 0; i < after.pixels.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    ASSERT_LE(after.pixels.pixels[i], before.pixels.pixels[i]) << "value " << i;
    darker += after.pixels.pixels[i] < before.pixels.pixels[i];
  }
  EXPECT_GT(darker, after.pixels.pixels.size() / 20);

  // Undo: the very calls and pixels of the start.
  ASSERT_TRUE(editor.undo());
  const Rendered undone = draw(editor.scene());
  EXPECT_EQ(undone.trace.listing(), before.trace.listing());
  EXPECT_TRUE(undone.pixels.pixels == before.pixels.pixels);
}

TEST_F(WindowEdit, ClampedValuesReachGlWithoutError) {
  SceneEditor editor(scene_);
  const Rendered before = draw(editor.scene());
  // 500 is GL_INVALID_VALUE for GL_SHININESS; the editor gives GL its maximum.
  ASSERT_TRUE(editor.setShininess(0, Face::Front, 500.0f));
  const Rendered shiny = draw(editor.scene());
  const auto lines = newLines(before.trace, shiny.trace);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(std::find_if(lines.begin(), lines.end(),
                         [](const std::string& l) {
                           return l.find("GL_SHININESS, 128)") != std::string::npos;
                         }),
            lines.end())
      << lines.front();
  expectSameAsOsmesa(shiny, editor.scene());
  // A spot cutoff of 95 would be refused: it becomes 180, GL's "no spot", which is the
  // default — no call at all.
  ASSERT_TRUE(editor.setSpotCutoff(0, 45.0f));
  const Rendered spot = draw(editor.scene());
  EXPECT_NE(spot.trace.listing().find("GL_SPOT_CUTOFF, 45)"), std::string::npos);
  ASSERT_TRUE(editor.setSpotCutoff(0, 95.0f));
  const Rendered noSpot = draw(editor.scene());
  EXPECT_EQ(noSpot.trace.listing().find("GL_SPOT_CUTOFF"), std::string::npos);
  EXPECT_EQ(noSpot.trace.listing(), shiny.trace.listing());
  EXPECT_TRUE(noSpot.pixels.pixels == shiny.pixels.pixels);
}

TEST_F(WindowEdit, LightOffAndShadeModel) {
  SceneEditor editor(scene_);
  const Rendered before = draw(editor.scene());
  ASSERT_NE(before.trace.listing().find("glEnable(GL_LIGHT0)"), std::string::npos);
  ASSERT_TRUE(editor.setLightOn(0, false));
  const Rendered off = draw(editor.scene());
  EXPECT_EQ(off.trace.listing().find("glEnable(GL_LIGHT0)"), std::string::npos);
  expectSameAsOsmesa(off, editor.scene());
  ASSERT_TRUE(editor.setLightOn(0, true));
  ASSERT_TRUE(editor.setShade(scene::Shade::Flat));
  const Rendered flat = draw(editor.scene());
  EXPECT_EQ(newLines(before.trace, flat.trace),
            (std::vector<std::string>{"glShadeModel(GL_FLAT);"}));
  expectSameAsOsmesa(flat, editor.scene());
  EXPECT_FALSE(flat.pixels.pixels == before.pixels.pixels);
}

}  // namespace
}  // namespace lightlab::window
