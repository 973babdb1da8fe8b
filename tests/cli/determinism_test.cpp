// The same scene twice gives bit-identical images: GL (a fresh context, the same context
// again, RGBA8 and RGBA32F) and the reference (float, double, long double). Across processes
// and thread counts: cli_determinism.sh.
#include "gl/backend.h"
#include "gl/driver.h"
#include "image/image.h"
#include "reference/renderer.h"
#include "scene/load.h"
#include "scene/prepared.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

namespace {

using namespace lightlab;

scene::Scene loadLit() {
  const auto result = scene::loadScene(LIGHTLAB_SOURCE_DIR "/tests/cli/scenes/lit.toml");
  for (const auto& d : result.diagnostics) ADD_FAILURE() << d.format();
  return *result.scene;
}

// Bytes, not values: -0 and +0, or two NaNs, would compare equal as values.
bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::unique_ptr<gl::Backend> backend(gl::PixelFormat format, int w, int h) {
  gl::BackendOptions options;
  options.width = w;
  options.height = h;
  options.format = format;
  gl::BackendResult created = gl::createBackend(options);
  EXPECT_TRUE(created.backend) << created.error;
  return std::move(created.backend);
}

std::vector<float> draw(gl::Backend& b, const scene::Scene& s, const scene::PreparedScene& p) {
  gl::Driver driver(b);
  const gl::DrawResult drawn = driver.draw(s, p);
  EXPECT_EQ(drawn.error, "");
  std::vector<float> pixels(std::size_t(p.width) * std::size_t(p.height) * 4);
  b.readPixels(pixels.data());
  return pixels;
}

class GlDeterminism : public testing::TestWithParam<gl::PixelFormat> {};

TEST_P(GlDeterminism, SameSceneTwiceIsBitIdentical) {
  ::setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  const scene::Scene scene = loadLit();
  const scene::PreparedScene prepared = scene::prepare(scene, 160, 96);
  auto a = backend(GetParam(), prepared.width, prepared.height);
  ASSERT_TRUE(a);
  const std::vector<float> first = draw(*a, scene, prepared);
  // Something was drawn: the sphere alone covers about 12% of the image (radius 1 at distance
  // 6, fov 40°: some 20 x 24 pixels of radius in 160 x 96), so at least 5% differ from the
  // background by more than one 8-bit step.
  std::size_t covered = 0;
  for (std::size_t i = 0; i < first.size(); i += 4)
    covered += std::fabs(first[i] - scene.image.background.r) > 1.0f / 255.0f ||
               std::fabs(first[i + 2] - scene.image.background.b) > 1.0f / 255.0f;
  EXPECT_GT(covered, first.size() / 4 / 20);
  // The same context again: the driver issues only what differs, the image must not.
  EXPECT_TRUE(sameBits(draw(*a, scene, prepared), first)) << "second draw in the same context";
  a.reset();
  auto b = backend(GetParam(), prepared.width, prepared.height);
  ASSERT_TRUE(b);
  EXPECT_TRUE(sameBits(draw(*b, scene, prepared), first)) << "a fresh context";
}

INSTANTIATE_TEST_SUITE_P(Formats, GlDeterminism,
                         testing::Values(gl::PixelFormat::RGBA32F, gl::PixelFormat::RGBA8),
                         [](const auto& info) {
                           return info.param == gl::PixelFormat::RGBA8 ? "RGBA8" : "RGBA32F";
                         });

template <class T>
void expectReferenceDeterministic() {
  const scene::Scene scene = loadLit();
  const scene::PreparedScene prepared = scene::prepare(scene, 160, 96);
  const auto a = reference::render<T>(scene, prepared);
  const auto b = reference::render<T>(scene, prepared);
  ASSERT_EQ(a.error, "");
  ASSERT_EQ(b.error, "");
  EXPECT_GT(a.fragments, 0u);
  EXPECT_TRUE(sameBits(a.color.pixels, b.color.pixels));
  ASSERT_EQ(a.colorT.size(), b.colorT.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.colorT.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const T x = a.colorT[i][c], y = b.colorT[i][c];
      // long double has padding bytes: compare the value, its sign and NaN-ness.
      const bool same =
          (x == y && std::signbit(x) == std::signbit(y)) || (std::isnan(x) && std::isnan(y));
      differ += !same;
    }
  }
  EXPECT_EQ(differ, 0u) << "colour values in T differ between two renders";
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.object, b.object);
}

TEST(ReferenceDeterminism, FloatTwiceIsBitIdentical) { expectReferenceDeterministic<float>(); }
TEST(ReferenceDeterminism, DoubleTwiceIsBitIdentical) { expectReferenceDeterministic<double>(); }
TEST(ReferenceDeterminism, LongDoubleTwiceIsBitIdentical) {
  expectReferenceDeterministic<long double>();
}

}  // namespace
