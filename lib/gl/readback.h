// Conversions every backend's readback shares. Internal to lib/gl.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

namespace lightlab::gl {

// A float buffer read as bytes, as image::quantize does: round half to even of
// clamp(x, 0, 1)·255 (std::nearbyint in the default rounding mode).
inline void quantizeToBytes(const float* in, unsigned char* out, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    const float x = in[i] > 0.0f ? (in[i] < 1.0f ? in[i] : 1.0f) : 0.0f;
    out[i] = static_cast<unsigned char>(std::nearbyint(x * 255.0f));
  }
}

// An 8-bit buffer read as floats: x / 255.
inline void bytesToFloats(const unsigned char* in, float* out, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) out[i] = float(in[i]) / 255.0f;
}

// Rows in place, last first: glReadPixels of a y-up buffer gives the bottom row first.
inline void reverseRows(void* data, int width, int height, std::size_t pixelBytes) {
  const std::size_t row = std::size_t(width) * pixelBytes;
  std::vector<unsigned char> swap(row);
  auto* bytes = static_cast<unsigned char*>(data);
  for (int y = 0; y < height / 2; ++y) {
    unsigned char* a = bytes + std::size_t(y) * row;
    unsigned char* b = bytes + std::size_t(height - 1 - y) * row;
    std::memcpy(swap.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, swap.data(), row);
  }
}

}  // namespace lightlab::gl
