// The GL entry points the window adds to gl::Api: resetting a context to GL's initial state
// (attribute stacks), textures for the UI, and framebuffer objects with a texture attachment.
// Internal to lib/gl (scene_context.cpp, ui_context.cpp); filled through glfwGetProcAddress
// like gl::Api (lightlab's own GL code never calls gl* directly: see api.h).
#pragma once

#include "gl/api.h"

#include <string>

namespace lightlab::gl {

#define LIGHTLAB_WINDOW_CORE_ENTRY_POINTS(X) \
  X(glPushAttrib)                            \
  X(glPopAttrib)                             \
  X(glPushClientAttrib)                      \
  X(glPopClientAttrib)                       \
  X(glGenTextures)                           \
  X(glDeleteTextures)                        \
  X(glBindTexture)                           \
  X(glTexImage2D)                            \
  X(glTexSubImage2D)                         \
  X(glTexParameteri)                         \
  X(glGetTexLevelParameteriv)                \
  X(glScissor)

#define LIGHTLAB_WINDOW_EXT_ENTRY_POINTS(X)                \
  X(glFramebufferTexture2D, PFNGLFRAMEBUFFERTEXTURE2DPROC) \
  X(glBlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC)           \
  X(glGetFramebufferAttachmentParameteriv, PFNGLGETFRAMEBUFFERATTACHMENTPARAMETERIVPROC)

struct WindowApi {
#define LIGHTLAB_WINDOW_DECLARE_CORE(name) decltype(&::name) name = nullptr;
#define LIGHTLAB_WINDOW_DECLARE_EXT(name, type) type name = nullptr;
  LIGHTLAB_WINDOW_CORE_ENTRY_POINTS(LIGHTLAB_WINDOW_DECLARE_CORE)
  LIGHTLAB_WINDOW_EXT_ENTRY_POINTS(LIGHTLAB_WINDOW_DECLARE_EXT)
#undef LIGHTLAB_WINDOW_DECLARE_CORE
#undef LIGHTLAB_WINDOW_DECLARE_EXT
};

// Fills `api` through `load`; an empty string, else the names of the missing entry points.
std::string loadWindowApi(WindowApi& api, const ProcLoader& load);

}  // namespace lightlab::gl
