#include "image/image.h"

#include "image/atomic_file.h"

#include <OpenImageIO/imageio.h>

#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace lightlab::image {
namespace {

std::string writeAtomic(const std::string& path, int width, int height, OIIO::TypeDesc type,
                        const void* data, const Metadata& meta, bool linearFloat) {
  if (width <= 0 || height <= 0) return path + ": cannot write an empty image";
  const std::string tmp = temporaryPathFor(path);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return path + ": no writer for this extension (" + OIIO::geterror() + ")";
  OIIO::ImageSpec spec(width, height, 4,
                       linearFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "Linear");  // values are linear, never sRGB-encoded
  spec.attribute("Software", "lightlab");
  for (const auto& [key, value] : meta.attributes) spec.attribute(key, value);
  if (!out->open(tmp, spec)) {
    std::string why = out->geterror();
    std::remove(tmp.c_str());
    return path + ": cannot open for writing (" + why + ")";
  }
  bool ok = out->write_image(type, data);
  std::string why = ok ? "" : out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    if (why.empty()) why = out->geterror();
    std::remove(tmp.c_str());
    return path + ": write failed (" + why + ")";
  }
  return commitTemporary(tmp, path);
}

}  // namespace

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
  return writeAtomic(path, image.width, image.height, OIIO::TypeDesc::FLOAT, image.pixels.data(),
                     meta, true);
}

std::string writePng(const std::string& path, const Image8& image, const Metadata& meta) {
  if (image.pixels.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    return path + ": image buffer does not match its size";
  return writeAtomic(path, image.width, image.height, OIIO::TypeDesc::UINT8, image.pixels.data(),
                     meta, false);
}

std::string writePng(const std::string& path, const Image& image, const Metadata& meta) {
  return writePng(path, quantize(image), meta);
}

ReadResult read(const std::string& path) {
  ReadResult result;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    result.error = path + ": cannot read (" + OIIO::geterror() + ")";
    return result;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1) {
    result.error = path + ": empty image";
    return result;
  }
  std::vector<float> raw(std::size_t(spec.width) * std::size_t(spec.height) *
                         std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, raw.data())) {
    result.error = path + ": read failed (" + in->geterror() + ")";
    return result;
  }
  Image img(spec.width, spec.height);
  for (std::size_t p = 0; p < std::size_t(spec.width) * std::size_t(spec.height); ++p) {
    const float* src = &raw[p * std::size_t(spec.nchannels)];
    float* dst = &img.pixels[p * 4];
    if (spec.nchannels >= 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    } else {
      dst[0] = dst[1] = dst[2] = src[0];
    }
    dst[3] = spec.nchannels == 4 ? src[3] : (spec.nchannels == 2 ? src[1] : 1.0f);
  }
  result.image = std::move(img);
  return result;
}

}  // namespace lightlab::image
