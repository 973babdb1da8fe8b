// Float RGBA images. Row 0 is the top row (as image viewers show it); values are linear.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lightlab::image {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  // RGBA, row-major, row 0 at the top

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h) * 4, 0.0f) {}

  float* at(int x, int y) {
    return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
  const float* at(int x, int y) const {
    return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
  bool empty() const { return width == 0 || height == 0; }
};

// 8-bit RGBA image, row 0 at the top: what an RGBA8 render produced (GL's own quantization).
struct Image8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // RGBA

  Image8() = default;
  Image8(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h) * 4, 0) {}
  std::uint8_t* at(int x, int y) {
    return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
  const std::uint8_t* at(int x, int y) const {
    return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
};

struct Metadata {
  std::vector<std::pair<std::string, std::string>> attributes;  // written as string attributes
};

// Writing is atomic: to a temporary name beside the target, then renamed. Returns an empty
// string on success, else what failed (path and reason). PNGs are encoded in process (png.h);
// EXR, reading, and PNGs beyond png.h's limit go through the OpenImageIO module, loaded on use
// (image_module.h).
std::string writeExr(const std::string& path, const Image& image, const Metadata& meta = {});
std::string writePng(const std::string& path, const Image8& image, const Metadata& meta = {});
// Quantizes as llvmpipe does for RGBA8 (round half to even, saturate) and writes.
std::string writePng(const std::string& path, const Image& image, const Metadata& meta = {});

// True when a read or write above failed because the OpenImageIO module could not be loaded:
// the installation's fault (exit 3), not the user's input or output path (exit 2).
bool isModuleError(const std::string& error);

Image8 quantize(const Image& image);  // round(clamp(x,0,1)·255), half to even

struct ReadResult {
  Image image;  // 8-bit files come back as x/255
  std::string error;
};
ReadResult read(const std::string& path);

}  // namespace lightlab::image
