// The only code that includes OpenImageIO: built as the module lightlab_image_oiio, which
// image.cpp loads on demand (image_module.h). Its one exported symbol is the entry table.
#include "image/image_module_abi.h"

#include <OpenImageIO/imageio.h>

#include <string>

namespace {

void tell(LightlabImageTextSink why, void* context, const std::string& text) {
  if (why) why(context, text.c_str());
}

LightlabImageStatus writeImage(const char* formatPath, const char* openPath, int width, int height,
                               int isFloat, const void* pixels, const char* const* keys,
                               const char* const* values, size_t attributeCount,
                               LightlabImageTextSink why, void* whyContext) {
  auto out = OIIO::ImageOutput::create(formatPath);
  if (!out) {
    tell(why, whyContext, OIIO::geterror());
    return LIGHTLAB_IMAGE_NO_WRITER;
  }
  const OIIO::TypeDesc type = isFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(width, height, 4, type);
  // A float image holds linear values. An 8-bit one holds GL's colour buffer as it goes to the
  // screen, with no colour space chunk (png.h): "Linear" there wrote gAMA 1.0, which viewers
  // that honour it decode as linear light and show brighter than GL's window does.
  if (isFloat) spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("Software", "lightlab");
  // The pixels are GL's colour buffer as it is, never premultiplied: without this OpenImageIO
  // divides a PNG's colour by its alpha on writing ((0.2, 0.4, 0.6, 0.5) was stored as
  // 101, 203, 255, 128 instead of GL's 51, 102, 153, 128).
  spec.attribute("oiio:UnassociatedAlpha", 1);
  for (size_t i = 0; i < attributeCount; ++i) spec.attribute(keys[i], values[i]);
  if (!out->open(openPath, spec)) {
    tell(why, whyContext, out->geterror());
    return LIGHTLAB_IMAGE_CANNOT_OPEN;
  }
  bool ok = out->write_image(type, pixels);
  std::string reason = ok ? "" : out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    tell(why, whyContext, reason.empty() ? out->geterror() : reason);
    return LIGHTLAB_IMAGE_WRITE_FAILED;
  }
  return LIGHTLAB_IMAGE_OK;
}

LightlabImageStatus readImage(const char* path, LightlabImageAllocate allocate,
                              void* allocateContext, LightlabImageTextSink why, void* whyContext) {
  // The file's values as they are (a PNG's are not multiplied by its alpha on reading).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    tell(why, whyContext, OIIO::geterror());
    return LIGHTLAB_IMAGE_CANNOT_READ;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1) return LIGHTLAB_IMAGE_EMPTY;
  float* pixels = allocate(allocateContext, spec.width, spec.height, spec.nchannels);
  if (!pixels) return LIGHTLAB_IMAGE_NO_MEMORY;
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels)) {
    tell(why, whyContext, in->geterror());
    return LIGHTLAB_IMAGE_READ_FAILED;
  }
  return LIGHTLAB_IMAGE_OK;
}

const char* libraryVersion() { return OIIO_VERSION_STRING; }

constexpr LightlabImageModule kModule = {LIGHTLAB_IMAGE_MODULE_VERSION, writeImage, readImage,
                                         libraryVersion};

}  // namespace

extern "C" __attribute__((visibility("default"))) const LightlabImageModule*
lightlab_image_module() {
  return &kModule;
}
