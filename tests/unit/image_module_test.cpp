// Images written and read back through the lazily loaded OpenImageIO module (image_module.h),
// and what a missing or wrong module gives: an error naming its path, never a crash.
#include "image/image_module.h"
#include "image/image.h"
#include "scratch_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::image {
namespace {

class ImageModuleTest : public ::testing::Test {
 protected:
  std::string file(const std::string& name) const { return dir_.file(name); }
  std::size_t entries() const { return dir_.entries(); }
  testutil::ScratchDir dir_{"image-module-test"};
};

// Sets an environment variable for one scope, then puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::uint32_t bitsOf(float value) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

TEST_F(ImageModuleTest, PngRoundTripIsExact) {
  // Every alpha, 0 and 1 included: a render's alpha is the material's diffuse alpha (or the
  // background's), and the file holds GL's bytes as they are, not divided by their alpha
  // (OpenImageIO's default for PNG: colour 51 under alpha 128 was stored as 101, and came
  // back rounded).
  Image8 written(37, 23);  // odd sizes: no row padding hides a stride error
  for (int y = 0; y < written.height; ++y)
    for (int x = 0; x < written.width; ++x)
      for (int c = 0; c < 4; ++c)
        written.at(x, y)[c] = std::uint8_t((x * 7 + y * 13 + c * 61) & 255);
  written.at(0, 0)[3] = 1;  // the harshest: any division by alpha saturates the colour
  written.at(0, 0)[0] = 51;
  const std::string path = file("round.png");
  ASSERT_EQ(writePng(path, written, {{{"lightlab:scene", "round-trip"}}}), "");
  const ReadResult back = read(path);
  ASSERT_EQ(back.error, "");
  ASSERT_EQ(back.image.width, written.width);
  ASSERT_EQ(back.image.height, written.height);
  // 8-bit files come back as x/255: quantizing gives the bytes back exactly.
  EXPECT_EQ(quantize(back.image).pixels, written.pixels);
  EXPECT_EQ(entries(), 1u);  // the file and no temporary
}

TEST_F(ImageModuleTest, ExrRoundTripIsBitExact) {
  Image written(19, 11);
  for (std::size_t i = 0; i < written.pixels.size(); ++i)  // above 1, negative, tiny, fractions
    written.pixels[i] = (float(i % 97) - 30.0f) / 7.0f + (i % 5 == 0 ? 1e-30f : 0.0f);
  const std::string path = file("round.exr");
  ASSERT_EQ(writeExr(path, written), "");
  const ReadResult back = read(path);
  ASSERT_EQ(back.error, "");
  ASSERT_EQ(back.image.width, written.width);
  ASSERT_EQ(back.image.height, written.height);
  // FLOAT channels in a losslessly compressed EXR: every stored value's bits come back.
  for (std::size_t i = 0; i < written.pixels.size(); ++i)
    ASSERT_EQ(bitsOf(back.image.pixels[i]), bitsOf(written.pixels[i])) << "value " << i;
}

TEST_F(ImageModuleTest, MissingModuleIsAnErrorNamingItsPath) {
  const std::string missing = file("no-such-dir/lightlab_image_oiio.so");
  const ImageModule module(missing);
  EXPECT_EQ(module.table(), nullptr);
  EXPECT_NE(module.error().find("cannot load the image module " + missing + ": "),
            std::string::npos)
      << module.error();

  // Through the public API, with the environment's override: no file, no temporary left.
  const ScopedEnv env("LIGHTLAB_IMAGE_MODULE", missing.c_str());
  EXPECT_EQ(imageModulePath(), missing);
  const std::string exr = file("out.exr");
  const std::string error = writeExr(exr, Image(4, 4));
  EXPECT_NE(error.find(exr + ": cannot load the image module " + missing), std::string::npos)
      << error;
  EXPECT_EQ(entries(), 0u);
  // A PNG is encoded in process (png.h): written without the module, but not read back.
  const std::string png = file("out.png");
  EXPECT_EQ(writePng(png, Image8(4, 4)), "");
  EXPECT_EQ(entries(), 1u);
  const ReadResult back = read(png);
  EXPECT_NE(back.error.find("cannot load the image module " + missing), std::string::npos)
      << back.error;
  EXPECT_TRUE(back.image.empty());
}

TEST_F(ImageModuleTest, LibraryWithoutTheEntryIsAnError) {
  const ImageModule module("libm.so.6");  // loads, but is not lightlab's module
  EXPECT_EQ(module.table(), nullptr);
  EXPECT_NE(module.error().find("cannot load the image module libm.so.6: "), std::string::npos)
      << module.error();
  EXPECT_NE(module.error().find(LIGHTLAB_IMAGE_MODULE_ENTRY), std::string::npos) << module.error();
}

TEST(ImageModule, ReopeningIsCheap) {
  {
    const ImageModule first;
    ASSERT_NE(first.table(), nullptr) << first.error();
  }
  // After the first load RTLD_NODELETE keeps the module mapped: a reopening finds it loaded.
  // Measured 0.5 µs each (Release, 2 shared cores); the bound, 1 ms, is a reopening that did
  // the load again (0.1-0.4 s) with a wide margin below it, and room for ASan and a busy CI.
  constexpr int kOpens = 200;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kOpens; ++i) {
    const ImageModule again;
    ASSERT_NE(again.table(), nullptr) << again.error();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "reopening the image module: " << seconds / kOpens * 1e6 << " us\n";
  EXPECT_LT(seconds / kOpens, 1e-3);
}

}  // namespace
}  // namespace lightlab::image
