// The GL of a window's user interface, in that window's own GL context (not the scene's: see
// scene_context.h): what Dear ImGui's OpenGL2 backend leaves to its host — clearing the
// window, textures holding the pictures it shows, the read-back of a screenshot, the errors.
// Through gl::Api and WindowApi filled by glfwGetProcAddress, as the scene's context does, so
// the application above needs no GL header.
//
// Public header: no GL or GLFW header here.
#pragma once

#include "image/image.h"

#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace lightlab::gl {

struct Api;
struct WindowApi;

// A texture of the UI's context holding a picture; `id` is its GL name (0: none yet).
struct UiTexture {
  unsigned id = 0;
  int width = 0, height = 0;
};

class UiContext {
 public:
  // `window`'s context must be current on the calling thread, for this and every call below.
  static std::unique_ptr<UiContext> create(GLFWwindow* window, std::string& error);
  ~UiContext();
  UiContext(const UiContext&) = delete;
  UiContext& operator=(const UiContext&) = delete;

  // The viewport set to the window's width×height, the colour buffer cleared to (r, g, b, 1).
  void clear(int width, int height, float r, float g, float b) const;
  // The window's back buffer, row 0 at the top, alpha 255 (an opaque PNG).
  image::Image8 readBack(int width, int height) const;
  // Every GL error pending in this context, by name ("GL_INVALID_VALUE"); drains them.
  std::vector<std::string> takeErrors() const;

  // Fills `texture` with `picture` (made, or resized, as needed; nearest-neighbour
  // magnification: pixels stay pixels). An empty picture leaves it as it is.
  void upload(UiTexture& texture, const image::Image8& picture) const;
  void destroy(UiTexture& texture) const;

 private:
  UiContext() = default;
  std::unique_ptr<Api> api_;
  std::unique_ptr<WindowApi> windowApi_;
};

}  // namespace lightlab::gl
