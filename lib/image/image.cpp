#include "image/image.h"

#include "image/atomic_file.h"
#include "image/image_module.h"
#include "image/png.h"

#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace lightlab::image {
namespace {

void appendText(void* context, const char* text) { *static_cast<std::string*>(context) += text; }

std::string writeAtomic(const std::string& path, int width, int height, bool isFloat,
                        const void* data, const Metadata& meta) {
  if (width <= 0 || height <= 0) return path + ": cannot write an empty image";
  const ImageModule module;
  if (!module.table()) return path + ": " + module.error();
  std::vector<const char*> keys, values;
  for (const auto& [key, value] : meta.attributes) {
    keys.push_back(key.c_str());
    values.push_back(value.c_str());
  }
  const std::string tmp = temporaryPathFor(path);
  std::string why;
  // The extension of `path` picks the writer; the temporary keeps it (atomic_file.h).
  const LightlabImageStatus status =
      module.table()->write(path.c_str(), tmp.c_str(), width, height, isFloat ? 1 : 0, data,
                            keys.data(), values.data(), keys.size(), appendText, &why);
  if (status == LIGHTLAB_IMAGE_OK) return commitTemporary(tmp, path);
  std::remove(tmp.c_str());
  switch (status) {
    case LIGHTLAB_IMAGE_NO_WRITER:
      return path + ": no writer for this extension (" + why + ")";
    case LIGHTLAB_IMAGE_CANNOT_OPEN:
      return path + ": cannot open for writing (" + why + ")";
    default:
      return path + ": write failed (" + why + ")";
  }
}

// The read buffer (ImageModule's allocate callback): all of the file's channels, interleaved.
struct ReadBuffer {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> raw;
};

float* allocateRead(void* context, int width, int height, int channels) {
  auto* buffer = static_cast<ReadBuffer*>(context);
  buffer->width = width;
  buffer->height = height;
  buffer->channels = channels;
  buffer->raw.assign(std::size_t(width) * std::size_t(height) * std::size_t(channels), 0.0f);
  return buffer->raw.data();
}

}  // namespace

bool isModuleError(const std::string& error) {
  // Every such error is "<path>: " followed by the module's own.
  return error.find(std::string(": ") + kModuleErrorPrefix) != std::string::npos;
}

Image8 quantize(const Image& image) {
  Image8 out(image.width, image.height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    float v = image.pixels[i];
    v = std::isnan(v) ? 0.0f : std::fmin(std::fmax(v, 0.0f), 1.0f);
    // nearbyint rounds half to even in the default rounding mode, as llvmpipe's conversion.
    out.pixels[i] = static_cast<std::uint8_t>(std::nearbyint(v * 255.0f));
  }
  return out;
}

std::string writeExr(const std::string& path, const Image& image, const Metadata& meta) {
  if (image.pixels.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    return path + ": image buffer does not match its size";
  return writeAtomic(path, image.width, image.height, true, image.pixels.data(), meta);
}

std::string writePng(const std::string& path, const Image8& image, const Metadata& meta) {
  if (image.pixels.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    return path + ": image buffer does not match its size";
  // In process (png.h) up to kInProcessPngLimit: no OpenImageIO to load. Beyond, the module.
  if (!encodesInProcess(image.width, image.height))
    return writeAtomic(path, image.width, image.height, false, image.pixels.data(), meta);
  const EncodedPng png = encodePng(image.width, image.height, image.pixels.data(), meta);
  if (!png.error.empty()) return path + ": " + png.error;
  return writeFileAtomic(path, png.bytes);
}

std::string writePng(const std::string& path, const Image& image, const Metadata& meta) {
  return writePng(path, quantize(image), meta);
}

ReadResult read(const std::string& path) {
  ReadResult result;
  const ImageModule module;
  if (!module.table()) {
    result.error = path + ": " + module.error();
    return result;
  }
  ReadBuffer buffer;
  std::string why;
  switch (module.table()->read(path.c_str(), allocateRead, &buffer, appendText, &why)) {
    case LIGHTLAB_IMAGE_OK:
      break;
    case LIGHTLAB_IMAGE_CANNOT_READ:
      result.error = path + ": cannot read (" + why + ")";
      return result;
    case LIGHTLAB_IMAGE_EMPTY:
      result.error = path + ": empty image";
      return result;
    case LIGHTLAB_IMAGE_NO_MEMORY:
      result.error = path + ": read failed (no memory for its pixels)";
      return result;
    default:
      result.error = path + ": read failed (" + why + ")";
      return result;
  }
  const std::size_t channels = std::size_t(buffer.channels);
  Image img(buffer.width, buffer.height);
  for (std::size_t p = 0; p < std::size_t(buffer.width) * std::size_t(buffer.height); ++p) {
    const float* src = &buffer.raw[p * channels];
    float* dst = &img.pixels[p * 4];
    if (channels >= 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    } else {
      dst[0] = dst[1] = dst[2] = src[0];
    }
    dst[3] = channels == 4 ? src[3] : (channels == 2 ? src[1] : 1.0f);
  }
  result.image = std::move(img);
  return result;
}

}  // namespace lightlab::image
