// Loading the OpenImageIO module (image_module_abi.h) for one use. No cache: each use opens
// the module and closes it after. RTLD_NODELETE keeps it mapped after the first close, so a
// later open only finds it among the loaded objects and counts a reference (microseconds,
// measured in image_module_test), and nothing is unloaded while its code may still run.
#pragma once

#include "image/image_module_abi.h"

#include <string>

namespace lightlab::image {

// LIGHTLAB_IMAGE_MODULE from the environment when set and not empty (an installed layout, a
// test), else the module's path in the build tree (compiled in).
std::string imageModulePath();

// The start of every error the module's loading gives (ImageModule::error, and so the errors
// of image.h's reads and writes that needed it).
inline constexpr const char* kModuleErrorPrefix = "cannot load the image module ";

class ImageModule {
 public:
  explicit ImageModule(const std::string& path = imageModulePath());
  ~ImageModule();
  ImageModule(const ImageModule&) = delete;
  ImageModule& operator=(const ImageModule&) = delete;

  // Null when the module could not be loaded; error() then says why, naming the path.
  const LightlabImageModule* table() const { return table_; }
  const std::string& error() const { return error_; }

 private:
  void* handle_ = nullptr;
  const LightlabImageModule* table_ = nullptr;
  std::string error_;
};

}  // namespace lightlab::image
