// PNGs encoded in process (image/png.h), checked by an independent reader: OpenImageIO (libpng
// underneath, which verifies every chunk's CRC and drops an ancillary chunk whose CRC is wrong,
// so a metadata attribute that comes back proves its chunk well formed).
#include "image/png.h"
#include "image/image.h"
#include "scratch_dir.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace lightlab::image {
namespace {

class PngTest : public ::testing::Test {
 protected:
  std::string file(const std::string& name) const { return dir_.file(name); }
  std::size_t entries() const { return dir_.entries(); }
  testutil::ScratchDir dir_{"png-test"};
};

Image8 pattern(int width, int height) {
  Image8 image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 4; ++c) image.at(x, y)[c] = std::uint8_t((x * 5 + y * 11 + c * 67) & 255);
  return image;
}

// The chunk types of a PNG file, in order (its bytes as they are: length, type, data, CRC).
std::vector<std::string> chunkTypes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> types;
  for (std::size_t at = 8; at + 12 <= bytes.size();) {
    const auto b = [&](std::size_t i) { return std::uint32_t(std::uint8_t(bytes[at + i])); };
    const std::uint32_t length = b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
    types.push_back(bytes.substr(at + 4, 4));
    at += 12 + length;
  }
  return types;
}

TEST_F(PngTest, PixelsAndMetadataReadBackThroughOpenImageIO) {
  const Image8 written = pattern(29, 17);  // odd sizes: no row padding hides a stride error
  const std::string path = file("meta.png");
  const std::string utf8 = "sphère — éclairée";  // UTF-8 source: not ASCII, so iTXt
  ASSERT_EQ(writePng(path, written,
                     {{{"lightlab:scene", "watt-kd-ks"},
                       {"lightlab:empty", ""},
                       {"lightlab:title", utf8},
                       {"lightlab:GL_RENDERER", "llvmpipe (LLVM 15.0.6, 256 bits)"}}}),
            "");
  EXPECT_EQ(entries(), 1u);  // the file and no temporary

  OIIO::ImageSpec config;  // the file's bytes as they are, not multiplied by their alpha
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, written.width);
  EXPECT_EQ(spec.height, written.height);
  EXPECT_EQ(spec.nchannels, 4);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(spec.get_string_attribute("Software"), "lightlab");
  EXPECT_EQ(spec.get_string_attribute("lightlab:scene"), "watt-kd-ks");
  EXPECT_EQ(spec.get_string_attribute("lightlab:empty", "absent"), "");
  EXPECT_EQ(spec.get_string_attribute("lightlab:title"), utf8);
  EXPECT_EQ(spec.get_string_attribute("lightlab:GL_RENDERER"), "llvmpipe (LLVM 15.0.6, 256 bits)");
  std::vector<std::uint8_t> pixels(written.pixels.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, pixels.data())) << in->geterror();
  EXPECT_EQ(pixels, written.pixels);
  in->close();

  // Text chunks between IHDR and the image data, the UTF-8 value in an iTXt chunk, and no
  // colour-space chunk at all.
  const std::vector<std::string> types = chunkTypes(path);
  ASSERT_GE(types.size(), 8u);
  EXPECT_EQ(types.front(), "IHDR");
  EXPECT_EQ(types.back(), "IEND");
  const std::vector<std::string> text(types.begin() + 1, types.begin() + 6);
  EXPECT_EQ(text, (std::vector<std::string>{"tEXt", "tEXt", "tEXt", "iTXt", "tEXt"}));
  EXPECT_EQ(types[6], "IDAT");
  for (const char* colour : {"gAMA", "sRGB", "iCCP", "cHRM"})
    EXPECT_EQ(std::count(types.begin(), types.end(), colour), 0) << colour;
}

TEST_F(PngTest, BadKeysAndValuesAreRefusedAndLeaveNoFile) {
  const Image8 image = pattern(4, 4);
  const std::string path = file("bad.png");
  const std::string tooLong(80, 'k');
  for (const std::string& key :
       {std::string(), tooLong, std::string(" lead"), std::string("trail "),
        std::string("two  spaces"), std::string("tab\there"), std::string("caf\xc3\xa9")}) {
    const std::string error = writePng(path, image, {{{key, "v"}}});
    EXPECT_NE(error.find(path + ": metadata key '" + key + "' is not a PNG keyword"),
              std::string::npos)
        << "key '" << key << "': " << error;
  }
  const std::string error = writePng(path, image, {{{"lightlab:nul", std::string("a\0b", 3)}}});
  EXPECT_NE(error.find("holds a NUL character"), std::string::npos) << error;
  EXPECT_EQ(entries(), 0u);
  // 79 characters is the longest keyword.
  EXPECT_EQ(writePng(path, image, {{{std::string(79, 'k'), "v"}}}), "");
}

TEST(Png, InProcessLimitIsStbsIntArithmeticWithRoom) {
  // height · (1 + 4 · width) bytes of filtered rows, at most 2^29 (png.h).
  EXPECT_TRUE(encodesInProcess(1, 1));
  EXPECT_TRUE(encodesInProcess(8192, 8192));    // 268,443,648 bytes
  EXPECT_TRUE(encodesInProcess(16383, 8192));   // 536,846,336
  EXPECT_FALSE(encodesInProcess(16384, 8192));  // 536,879,104 > 536,870,912
  EXPECT_FALSE(encodesInProcess(0, 4));
  EXPECT_FALSE(encodesInProcess(4, -1));
  const EncodedPng refused = encodePng(16384, 8192, nullptr, {});
  EXPECT_TRUE(refused.bytes.empty());
  EXPECT_NE(refused.error.find("too large to encode in process (16384x8192)"), std::string::npos)
      << refused.error;
}

}  // namespace
}  // namespace lightlab::image
