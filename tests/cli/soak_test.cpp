// A thousand renders in one process keep memory flat: resident memory after the warm-up and
// after the last render differ by less than a leak of a few kB per render would add.
#include "gl/backend.h"
#include "gl/driver.h"
#include "image/image.h"
#include "reference/renderer.h"
#include "scene/load.h"
#include "scene/prepared.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace {

using namespace lightlab;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

// ASan holds freed memory in quarantine (256 MiB), so resident memory grows by design there:
// the RSS bound is asserted without it; under ASan fewer renders run, for LeakSanitizer.
constexpr int kRenders = kAsan ? 100 : 1000;
constexpr int kWarmUp = kRenders / 10;  // llvmpipe's shader cache, malloc's arenas settle
// 4 MiB over 900 renders: a leak of 4.6 kB per render or more fails, while one 64x64 RGBA8
// image per render (16 kB) fails by far. Measured growth (llvmpipe, Mesa 22.3.6): see the
// test's output ("RSS ...").
constexpr long kMaxGrowthBytes = 4L << 20;

long residentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * ::sysconf(_SC_PAGESIZE);
}

scene::Scene loadLit() {
  const auto result = scene::loadScene(LIGHTLAB_SOURCE_DIR "/tests/cli/scenes/lit.toml");
  for (const auto& d : result.diagnostics) ADD_FAILURE() << d.format();
  return *result.scene;
}

image::Image8 renderGl(const scene::Scene& scene, const scene::PreparedScene& prepared,
                       std::string& error) {
  gl::BackendOptions options;
  options.width = prepared.width;
  options.height = prepared.height;
  options.format = gl::PixelFormat::RGBA8;
  gl::BackendResult created = gl::createBackend(options);  // a fresh context, as the app does
  image::Image8 image(prepared.width, prepared.height);
  if (!created.backend) {
    error = created.error;
    return image;
  }
  gl::Driver driver(*created.backend);
  const gl::DrawResult drawn = driver.draw(scene, prepared);
  error = drawn.error;
  created.backend->readPixels8(image.pixels.data());
  return image;
}

TEST(Soak, AThousandGlRendersKeepMemoryFlat) {
  ::setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  const scene::Scene scene = loadLit();
  const scene::PreparedScene prepared = scene::prepare(scene, 64, 64);
  std::string error;
  const image::Image8 first = renderGl(scene, prepared, error);
  ASSERT_EQ(error, "");
  long warm = 0;
  for (int i = 1; i < kRenders; ++i) {
    const image::Image8 image = renderGl(scene, prepared, error);
    ASSERT_EQ(error, "") << "render " << i;
    // Every render gives the same bytes (determinism, and a check that each one drew).
    ASSERT_EQ(std::memcmp(image.pixels.data(), first.pixels.data(), first.pixels.size()), 0)
        << "render " << i << " differs from the first";
    if (i == kWarmUp) warm = residentBytes();
  }
  const long last = residentBytes();
  std::printf(
      "GL: %d renders (fresh OSMesa context each); RSS after %d: %.1f MiB, after %d: "
      "%.1f MiB, growth %+.0f kB\n",
      kRenders, kWarmUp, warm / 1048576.0, kRenders, last / 1048576.0, (last - warm) / 1024.0);
  if (kAsan) GTEST_SKIP() << "RSS not asserted under ASan (quarantine); LeakSanitizer checks";
  EXPECT_LT(last - warm, kMaxGrowthBytes);
}

TEST(Soak, AThousandReferenceRendersKeepMemoryFlat) {
  const scene::Scene scene = loadLit();
  const scene::PreparedScene prepared = scene::prepare(scene, 64, 64);
  reference::RenderOptions options;
  options.rgba8 = true;
  const auto first = reference::render<float>(scene, prepared, options);
  ASSERT_EQ(first.error, "");
  long warm = 0;
  for (int i = 1; i < kRenders; ++i) {
    const auto out = reference::render<float>(scene, prepared, options);
    ASSERT_EQ(out.error, "");
    ASSERT_EQ(out.color8.pixels, first.color8.pixels) << "render " << i;
    if (i == kWarmUp) warm = residentBytes();
  }
  const long last = residentBytes();
  std::printf(
      "reference: %d renders; RSS after %d: %.1f MiB, after %d: %.1f MiB, growth %+.0f "
      "kB\n",
      kRenders, kWarmUp, warm / 1048576.0, kRenders, last / 1048576.0, (last - warm) / 1024.0);
  if (kAsan) GTEST_SKIP() << "RSS not asserted under ASan (quarantine); LeakSanitizer checks";
  EXPECT_LT(last - warm, kMaxGrowthBytes);
}

}  // namespace
