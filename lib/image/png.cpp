#include "image/png.h"

#include <mutex>
#include <string_view>

#include <stb_image_write.h>
// Last: stb.h defines many short macros. Only its CRC-32 is used (PNG's, polynomial 0xEDB88320).
#include <stb.h>

namespace lightlab::image {
namespace {

// stb_crc32 fills its table on its first call, unsynchronized: the first call is made once,
// under std::call_once, so that two threads writing PNGs never fill it at the same time.
unsigned int crc32(const std::string& bytes, std::size_t from) {
  static std::once_flag tableFilled;
  std::call_once(tableFilled, [] {
    unsigned char none = 0;
    stb_crc32(&none, 0);
  });
  return stb_crc32(reinterpret_cast<unsigned char*>(const_cast<char*>(bytes.data() + from)),
                   stb_uint(bytes.size() - from));
}

void putBigEndian32(std::string& out, std::uint32_t v) {
  out += char((v >> 24) & 0xff);
  out += char((v >> 16) & 0xff);
  out += char((v >> 8) & 0xff);
  out += char(v & 0xff);
}

// One chunk: length, type, data, then the CRC of type and data (PNG 1.2 §3.2).
void appendChunk(std::string& out, const char type[4], std::string_view data) {
  putBigEndian32(out, std::uint32_t(data.size()));
  const std::size_t typeAt = out.size();
  out.append(type, 4);
  out.append(data);
  putBigEndian32(out, crc32(out, typeAt));
}

bool isAscii(std::string_view s) {
  for (unsigned char c : s)
    if (c >= 0x80) return false;
  return true;
}

std::string keywordError(const std::string& key) {
  if (key.empty() || key.size() > 79) return "it must have 1 to 79 characters";
  for (unsigned char c : key)
    if (c < 32 || c > 126) return "it must be printable ASCII";
  if (key.front() == ' ' || key.back() == ' ' || key.find("  ") != std::string::npos)
    return "no leading, trailing or double space";
  return {};
}

// tEXt for ASCII text (Latin-1 by the PNG specification, of which ASCII is the common part);
// iTXt, uncompressed, with no language tag, for UTF-8.
void appendText(std::string& out, const std::string& key, const std::string& value) {
  std::string data = key;
  data += '\0';
  if (isAscii(value)) {
    data += value;
    appendChunk(out, "tEXt", data);
    return;
  }
  data += '\0';  // compression flag: none
  data += '\0';  // compression method
  data += '\0';  // language tag: empty
  data += '\0';  // translated keyword: empty
  data += value;
  appendChunk(out, "iTXt", data);
}

void collect(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}

}  // namespace

bool encodesInProcess(int width, int height) {
  if (width <= 0 || height <= 0) return false;
  return std::size_t(height) * (1 + 4 * std::size_t(width)) <= kInProcessPngLimit;
}

EncodedPng encodePng(int width, int height, const std::uint8_t* rgba, const Metadata& meta) {
  EncodedPng out;
  if (!encodesInProcess(width, height)) {
    out.error = "too large to encode in process (" + std::to_string(width) + "x" +
                std::to_string(height) + ")";
    return out;
  }
  for (const auto& [key, value] : meta.attributes) {
    if (std::string why = keywordError(key); !why.empty()) {
      out.error = "metadata key '" + key + "' is not a PNG keyword: " + why;
      return out;
    }
    if (value.find('\0') != std::string::npos) {
      out.error = "metadata value of '" + key + "' holds a NUL character";
      return out;
    }
  }
  // stb's settings are process-wide variables of libstb, which nothing else in lightlab
  // writes (Dear ImGui compiles its own copies of the stb parts it uses). The filter is set
  // once, before any encoding reads it: every row with PNG's "Up" filter instead of stb's
  // per-row choice among all five. Over the 28 gallery scenes at their sizes and watt-kd-ks at
  // 1024², re-encoded by stb: 717 → 523 ms and 2.36 → 2.27 MB in all; watt-kd-ks alone
  // 60 → 37 ms (best of 3, load 2.8; docs/performance.md §6).
  static std::once_flag filterSet;
  std::call_once(filterSet, [] { stbi_write_force_png_filter = 2; });
  // stb hands the whole file over in one call (stbi_write_png_to_func encodes into memory
  // first).
  std::string encoded;
  if (!stbi_write_png_to_func(collect, &encoded, width, height, 4, rgba, width * 4)) {
    out.error = "stb_image_write could not encode the image (no memory?)";
    return out;
  }
  // The signature (8 bytes), then IHDR: length 13, type, 13 bytes, CRC.
  constexpr std::size_t kAfterHeader = 8 + 4 + 4 + 13 + 4;
  if (encoded.size() < kAfterHeader || encoded.compare(12, 4, "IHDR") != 0) {
    out.error = "stb_image_write gave no PNG header";
    return out;
  }
  out.bytes.reserve(encoded.size() + 64 * (meta.attributes.size() + 1));
  out.bytes.append(encoded, 0, kAfterHeader);
  appendText(out.bytes, "Software", "lightlab");
  for (const auto& [key, value] : meta.attributes) appendText(out.bytes, key, value);
  out.bytes.append(encoded, kAfterHeader, std::string::npos);
  return out;
}

}  // namespace lightlab::image
