// The GL entry points lightlab uses, as a table of function pointers filled by the active
// backend (OSMesaGetProcAddress, eglGetProcAddress, glfwGetProcAddress for the window).
//
// Internal to lib/gl: the only header that includes GL headers. lightlab never calls gl*
// directly: a binary that links both libGL (GLVND) and libOSMesa resolves gl* to whichever
// library the linker put first, and OSMesa then renders nothing, silently (docs/llvmpipe.md).
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <functional>
#include <string>

namespace lightlab::gl {

// GL 1.0/1.1 entry points: their types come from the prototypes in <GL/gl.h> (decltype does
// not reference the symbol, so nothing links against libGL). One line per entry point.
#define LIGHTLAB_GL_CORE_ENTRY_POINTS(X) \
  X(glGetError)                          \
  X(glGetString)                         \
  X(glGetIntegerv)                       \
  X(glGetFloatv)                         \
  X(glGetBooleanv)                       \
  X(glIsEnabled)                         \
  X(glGetLightfv)                        \
  X(glGetMaterialfv)                     \
  X(glViewport)                          \
  X(glClearColor)                        \
  X(glClearDepth)                        \
  X(glClear)                             \
  X(glEnable)                            \
  X(glDisable)                           \
  X(glMatrixMode)                        \
  X(glLoadMatrixf)                       \
  X(glLoadIdentity)                      \
  X(glLightfv)                           \
  X(glLightf)                            \
  X(glMaterialfv)                        \
  X(glMaterialf)                         \
  X(glLightModelfv)                      \
  X(glLightModeli)                       \
  X(glShadeModel)                        \
  X(glFrontFace)                         \
  X(glCullFace)                          \
  X(glDepthFunc)                         \
  X(glHint)                              \
  X(glEnableClientState)                 \
  X(glDisableClientState)                \
  X(glVertexPointer)                     \
  X(glNormalPointer)                     \
  X(glColorPointer)                      \
  X(glDrawElements)                      \
  X(glDrawArrays)                        \
  X(glBegin)                             \
  X(glEnd)                               \
  X(glVertex3f)                          \
  X(glVertex4f)                          \
  X(glNormal3f)                          \
  X(glColor4f)                           \
  X(glPointSize)                         \
  X(glRenderMode)                        \
  X(glFeedbackBuffer)                    \
  X(glPassThrough)                       \
  X(glReadBuffer)                        \
  X(glDrawBuffer)                        \
  X(glPixelStorei)                       \
  X(glReadPixels)                        \
  X(glFlush)                             \
  X(glFinish)

// Entry points beyond GL 1.1 (framebuffer objects, for the EGL backend): typed by <GL/glext.h>.
#define LIGHTLAB_GL_EXT_ENTRY_POINTS(X)                          \
  X(glGenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                 \
  X(glDeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)           \
  X(glBindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                 \
  X(glFramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC) \
  X(glCheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)   \
  X(glGenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)               \
  X(glDeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)         \
  X(glBindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)               \
  X(glRenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)

// Entry points used where the context has them, never required (null when the loader has
// none): glClipControl (GL 4.5, GL_ARB_clip_control), the EGL backend's orientation; buffer
// objects (GL 1.5), which hold the meshes (the Driver draws from client arrays without them);
// glIsBuffer only for the tests, which check that no buffer outlives its Backend.
#define LIGHTLAB_GL_OPTIONAL_ENTRY_POINTS(X) \
  X(glClipControl, PFNGLCLIPCONTROLPROC)     \
  X(glGenBuffers, PFNGLGENBUFFERSPROC)       \
  X(glDeleteBuffers, PFNGLDELETEBUFFERSPROC) \
  X(glBindBuffer, PFNGLBINDBUFFERPROC)       \
  X(glBufferData, PFNGLBUFFERDATAPROC)       \
  X(glIsBuffer, PFNGLISBUFFERPROC)

// Whether the context has buffer objects (all four entry points).
struct Api;
bool hasBufferObjects(const Api& api);

struct Api {
#define LIGHTLAB_GL_DECLARE_CORE(name) decltype(&::name) name = nullptr;
#define LIGHTLAB_GL_DECLARE_EXT(name, type) type name = nullptr;
  LIGHTLAB_GL_CORE_ENTRY_POINTS(LIGHTLAB_GL_DECLARE_CORE)
  LIGHTLAB_GL_EXT_ENTRY_POINTS(LIGHTLAB_GL_DECLARE_EXT)
  LIGHTLAB_GL_OPTIONAL_ENTRY_POINTS(LIGHTLAB_GL_DECLARE_EXT)
#undef LIGHTLAB_GL_DECLARE_CORE
#undef LIGHTLAB_GL_DECLARE_EXT
};

// A generic function pointer, as OSMesaGetProcAddress / eglGetProcAddress return.
using Proc = void (*)();
using ProcLoader = std::function<Proc(const char* name)>;

// Fills every entry of `api` through `load`. Returns an empty string on success, else the
// names of the entry points the loader did not provide. `requireExt`: whether the entry
// points beyond GL 1.1 must be present (an FBO backend needs them; OSMesa does not).
std::string loadApi(Api& api, const ProcLoader& load, bool requireExt);

// The name of a GL enum as <GL/gl.h> spells it ("GL_LIGHT0", "GL_INVALID_VALUE"), for the
// enums lightlab issues; other values come back as a hexadecimal literal ("0x1234").
std::string enumName(GLenum value);

}  // namespace lightlab::gl
