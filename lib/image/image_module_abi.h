// The C entry table of the OpenImageIO module (lightlab_image_oiio, oiio_module.cpp). The
// module is loaded with dlopen only when an image is read or written, so that a process that
// never touches an image does not pay for OpenImageIO's ~250 libraries at start (relocation
// and static constructors: 0.3-0.4 s per process, docs/performance.md section 6).
// Plain C types only: the table crosses a dlopen boundary, and both sides check its version.
#pragma once

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LIGHTLAB_IMAGE_MODULE_VERSION 1
#define LIGHTLAB_IMAGE_MODULE_ENTRY "lightlab_image_module"

enum LightlabImageStatus {
  LIGHTLAB_IMAGE_OK = 0,
  LIGHTLAB_IMAGE_NO_WRITER = 1,     // no writer for the format's extension
  LIGHTLAB_IMAGE_CANNOT_OPEN = 2,   // the writer could not open the file
  LIGHTLAB_IMAGE_WRITE_FAILED = 3,  // writing or closing failed
  LIGHTLAB_IMAGE_CANNOT_READ = 4,   // no reader opened the file
  LIGHTLAB_IMAGE_EMPTY = 5,         // the file holds no pixels
  LIGHTLAB_IMAGE_READ_FAILED = 6,   // reading the pixels failed
  LIGHTLAB_IMAGE_NO_MEMORY = 7      // the caller's allocate returned null
};

// Receives the library's own words for a failure (may be called with an empty string).
typedef void (*LightlabImageTextSink)(void* context, const char* text);
// Returns room for width × height × channels floats, owned by the caller; null if it has none.
typedef float* (*LightlabImageAllocate)(void* context, int width, int height, int channels);

struct LightlabImageModule {
  int version;  // LIGHTLAB_IMAGE_MODULE_VERSION
  // Writes width × height RGBA pixels (float if isFloat, else uint8), row 0 at the top, to
  // openPath in the format that formatPath's extension names, with attributeCount string
  // attributes (keys[i] = values[i]) after the module's own (linear colour space, Software).
  enum LightlabImageStatus (*write)(const char* formatPath, const char* openPath, int width,
                                    int height, int isFloat, const void* pixels,
                                    const char* const* keys, const char* const* values,
                                    size_t attributeCount, LightlabImageTextSink why,
                                    void* whyContext);
  // Reads subimage 0 as float, all its channels interleaved, into allocate's buffer.
  enum LightlabImageStatus (*read)(const char* path, LightlabImageAllocate allocate,
                                   void* allocateContext, LightlabImageTextSink why,
                                   void* whyContext);
  const char* (*libraryVersion)(void);  // the OpenImageIO version the module was built with
};

typedef const struct LightlabImageModule* (*LightlabImageModuleEntry)(void);

#ifdef __cplusplus
}
#endif
