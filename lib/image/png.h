// PNG encoding in process, without OpenImageIO: stb_image_write (libstb, which Dear ImGui
// already brings in) encodes the pixels, and the metadata goes in as PNG text chunks. Writing
// a PNG through the OpenImageIO module loads and relocates its ~250 libraries first: 0.5 s of
// `lightlab render`'s 0.8 s, against 0.28 s for the whole compiled trace program
// (docs/performance.md §6). Reading, EXR, and PNGs too large for stb go through the module.
#pragma once

#include "image/image.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace lightlab::image {

// stb_image_write counts bytes in int: it is given at most this many bytes of filtered rows
// (height · (1 + 4 · width)), a quarter of INT_MAX, so that its compressed buffer (at worst a
// little over the input) and its size arithmetic stay far from overflow. 8192² is 256 MiB.
constexpr std::size_t kInProcessPngLimit = std::size_t(1) << 29;
bool encodesInProcess(int width, int height);

struct EncodedPng {
  std::string bytes;  // the whole file
  std::string error;  // empty on success
};
// RGBA8, row 0 at the top, `width`·4 bytes a row. The chunks: IHDR, then a tEXt chunk for
// "Software" = "lightlab" and each attribute (an iTXt chunk, UTF-8, where the value is not
// ASCII), then stb's IDAT and IEND. No gAMA, sRGB or iCCP chunk: the bytes are GL's colour
// buffer as it goes to the screen. Fails on a key that is not a PNG keyword in ASCII (1 to 79
// printable characters, no leading, trailing or double space) or on a value holding a NUL.
EncodedPng encodePng(int width, int height, const std::uint8_t* rgba, const Metadata& meta);

}  // namespace lightlab::image
