// The scripted window without UI draws the same pixels as OSMesa: the window's own buffer is a
// window-system buffer, which Mesa rasterizes y-down exactly as OSMesa's (docs/llvmpipe.md;
// measured here: bit-identical, where a framebuffer object differs by ~1e-5 in float).
// Runs under xvfb-run (tests/window/CMakeLists.txt).
#include "gl/api.h"
#include "gl/backend.h"
#include "gl/driver.h"
#include "gl/scene_context.h"
#include "image/image.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "window/window_app.h"
#include "window_test_scenes.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace lightlab::window {
namespace {

image::Image8 osmesa(const scene::Scene& s) {
  const scene::PreparedScene prepared = scene::prepare(s);
  gl::BackendOptions options;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = gl::PixelFormat::RGBA8;
  gl::BackendResult created = gl::createBackend(options);
  EXPECT_TRUE(created.backend) << created.error;
  image::Image8 out(prepared.width, prepared.height);
  if (!created.backend) return out;
  gl::Driver driver(*created.backend);
  const gl::DrawResult drawn = driver.draw(s, prepared);
  EXPECT_TRUE(drawn.ok()) << drawn.error;
  created.backend->readPixels8(out.pixels.data());
  return out;
}

// (x, y, channel) of the first differing byte and how many differ.
std::string firstDifference(const image::Image8& a, const image::Image& b, std::size_t& count) {
  count = 0;
  std::string first;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 4; ++c) {
        const int va = a.at(x, y)[c];
        const int vb = int(std::lround(b.at(x, y)[c] * 255.0f));  // PNG read back as x/255
        if (va == vb) continue;
        if (count++ == 0) {
          std::ostringstream where;
          where << "(" << x << ", " << y << ") channel " << c << ": OSMesa " << va << ", window "
                << vb;
          first = where.str();
        }
      }
  return first;
}

class WindowPixels : public testing::TestWithParam<const char*> {};

TEST_P(WindowPixels, NoUiScreenshotEqualsOsmesa) {
  const scene::Scene s = gallery(GetParam());
  ASSERT_FALSE(s.objects.empty());
  const std::string png = (std::filesystem::temp_directory_path() /
                           (std::string("lightlab-window-") + GetParam() + ".png"))
                              .string();
  WindowOptions options;
  options.scene = s;
  options.noUi = true;
  options.frames = 3;
  options.screenshot = png;
  const WindowResult r = runWindow(options);
  ASSERT_EQ(r.status, WindowStatus::Ok) << r.error;
  EXPECT_TRUE(r.report.glErrors.empty());
  EXPECT_EQ(r.report.frames, 3);
  EXPECT_EQ(r.report.width, s.image.width);
  EXPECT_EQ(r.report.height, s.image.height);
  EXPECT_NE(r.report.renderer.find("llvmpipe"), std::string::npos) << r.report.renderer;

  const image::ReadResult shot = image::read(png);
  ASSERT_TRUE(shot.error.empty()) << shot.error;
  const image::Image8 expected = osmesa(s);
  ASSERT_EQ(shot.image.width, expected.width);
  ASSERT_EQ(shot.image.height, expected.height);
  std::size_t differing = 0;
  const std::string first = firstDifference(expected, shot.image, differing);
  EXPECT_EQ(differing, 0u) << "first at " << first;
  // Not a blank picture: the scene is drawn (some pixel differs from the background).
  std::size_t lit = 0;
  const glm::vec4 bg = s.image.background;
  for (int y = 0; y < expected.height; ++y)
    for (int x = 0; x < expected.width; ++x)
      if (std::abs(shot.image.at(x, y)[0] - bg.r) > 0.01f ||
          std::abs(shot.image.at(x, y)[1] - bg.g) > 0.01f)
        ++lit;
  EXPECT_GT(lit, std::size_t(expected.width * expected.height / 50));
  std::filesystem::remove(png);
}

// A hidden 16×16 window with a GL 2.1 context, current on this thread; null on failure.
GLFWwindow* hiddenWindow(const char* title) {
  if (!glfwInit()) return nullptr;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(16, 16, title, nullptr, nullptr);
  if (window) glfwMakeContextCurrent(window);
  return window;
}

// The measured fact behind --no-ui drawing into the window's own buffer: a framebuffer object
// is drawn y-up, and its float pixels are not OSMesa's (docs/llvmpipe.md). If this starts to fail,
// Mesa's orientation changed: docs/window.md and the window's reference orientation follow.
TEST(WindowPixels, FramebufferObjectIsDrawnTheOtherWay) {
  const scene::Scene s = gallery("shading-gouraud");
  const scene::PreparedScene prepared = scene::prepare(s);
  GLFWwindow* window = hiddenWindow("fbo");
  ASSERT_NE(window, nullptr);
  std::string error;
  std::unique_ptr<gl::SceneContext> context = gl::SceneContext::create(window, error);
  ASSERT_TRUE(context) << error;
  gl::FrameRequest request;
  request.target = gl::FrameTarget::Framebuffer;
  request.format = gl::PixelFormat::RGBA32F;
  const gl::Frame fbo = context->render(s, prepared, request);
  ASSERT_TRUE(fbo.ok()) << fbo.error << fbo.drawn.error;
  EXPECT_FALSE(fbo.yDown);
  context.reset();
  glfwDestroyWindow(window);
  glfwTerminate();

  gl::BackendOptions options;
  options.width = prepared.width;
  options.height = prepared.height;
  gl::BackendResult created = gl::createBackend(options);
  ASSERT_TRUE(created.backend) << created.error;
  gl::Driver driver(*created.backend);
  ASSERT_TRUE(driver.draw(s, prepared).ok());
  image::Image osmesaFloat(prepared.width, prepared.height);
  created.backend->readPixels(osmesaFloat.pixels.data());
  std::size_t differ = 0;
  float worst = 0;
  for (std::size_t i = 0; i < osmesaFloat.pixels.size(); ++i) {
    const float d = std::fabs(osmesaFloat.pixels[i] - fbo.color.pixels[i]);
    differ += d != 0.0f;
    worst = std::max(worst, d);
  }
  EXPECT_GT(differ, 0u);
  // Orientation, not a different picture: a sanity bound, not a tolerance — far below one
  // 8-bit level (1/255 ≈ 3.9e-3); measured 8.9e-6 (docs/llvmpipe.md's FBO measurement: 1.2e-7 on
  // one triangle, more here through pow's approximation at the highlight).
  EXPECT_LT(worst, 1e-4f);
  std::cout << differ << " of " << osmesaFloat.pixels.size()
            << " float values differ from OSMesa's, by at most " << worst << "\n";
}

// The window's context outlives each frame, whose Driver starts from GL's initial state: no
// frame may leave buffer objects behind. Before, each frame filled three and kept them
// (watt-kd-ks: ~98 KB a frame; lightlab window --drag grew by 20 MB over 190 frames). Frames
// now draw from client arrays (scene_context.cpp says why).
TEST(WindowPixels, FramesLeaveNoBufferObjectsBehind) {
  const scene::Scene s = gallery("watt-kd-ks");
  const scene::PreparedScene prepared = scene::prepare(s, 64, 64);
  GLFWwindow* window = hiddenWindow("buffers");
  ASSERT_NE(window, nullptr);
  std::string error;
  std::unique_ptr<gl::SceneContext> context = gl::SceneContext::create(window, error);
  ASSERT_TRUE(context) << error;
  const gl::Api& api = context->api();
  ASSERT_NE(api.glIsBuffer, nullptr);
  const auto liveBuffers = [&] {
    int live = 0;
    for (GLuint id = 1; id <= 256; ++id) live += api.glIsBuffer(id) == GL_TRUE;
    return live;
  };
  for (int frame = 0; frame < 3; ++frame) {
    const gl::Frame f = context->render(s, prepared, gl::FrameRequest{});
    ASSERT_TRUE(f.ok()) << f.error << f.drawn.error;
    EXPECT_EQ(f.drawn.trace.count("glGenBuffers"), 0u) << "frame " << frame;
    EXPECT_GT(f.drawn.trace.count("glDrawElements"), 0u) << "frame " << frame;  // it drew
    EXPECT_EQ(liveBuffers(), 0) << "after frame " << frame;
  }
  context.reset();
  glfwDestroyWindow(window);
  glfwTerminate();
}

// Flat, smooth and two-sided lighting (the three), and a spot and a grid.
INSTANTIATE_TEST_SUITE_P(Gallery, WindowPixels,
                         testing::Values("shading-flat", "shading-gouraud", "two-sided", "spot",
                                         "material-presets", "watt-kd-ks"));

}  // namespace
}  // namespace lightlab::window
