#include "gl/ui_context.h"

#include "gl/api.h"
#include "gl/window_gl.h"

#include <GLFW/glfw3.h>

#include <algorithm>

namespace lightlab::gl {

std::unique_ptr<UiContext> UiContext::create(GLFWwindow* window, std::string& error) {
  if (glfwGetCurrentContext() != window) {
    error = "the window's GL context is not current on this thread";
    return nullptr;
  }
  std::unique_ptr<UiContext> context(new UiContext);
  context->api_ = std::make_unique<Api>();
  context->windowApi_ = std::make_unique<WindowApi>();
  const ProcLoader load = [](const char* name) {
    return reinterpret_cast<Proc>(glfwGetProcAddress(name));
  };
  error = loadApi(*context->api_, load, false);
  if (error.empty()) error = loadWindowApi(*context->windowApi_, load);
  if (!error.empty()) return nullptr;
  return context;
}

UiContext::~UiContext() = default;

void UiContext::clear(int width, int height, float r, float g, float b) const {
  api_->glViewport(0, 0, width, height);
  api_->glClearColor(r, g, b, 1.0f);
  api_->glClear(GL_COLOR_BUFFER_BIT);
}

image::Image8 UiContext::readBack(int width, int height) const {
  image::Image8 out(width, height);
  if (width <= 0 || height <= 0) return out;
  const Api& gl = *api_;
  std::vector<unsigned char> rows(out.pixels.size());
  gl.glReadBuffer(GL_BACK);
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  // glReadPixels gives the bottom row first (GL window coordinates).
  const std::size_t row = std::size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.data() + std::size_t(height - 1 - y) * row, row,
                out.pixels.data() + std::size_t(y) * row);
  for (std::size_t i = 3; i < out.pixels.size(); i += 4) out.pixels[i] = 255;  // opaque PNG
  return out;
}

std::vector<std::string> UiContext::takeErrors() const {
  std::vector<std::string> errors;
  for (GLenum e = api_->glGetError(); e != GL_NO_ERROR; e = api_->glGetError())
    errors.push_back(enumName(e));
  return errors;
}

void UiContext::upload(UiTexture& texture, const image::Image8& picture) const {
  if (picture.width <= 0 || picture.height <= 0) return;
  const WindowApi& w = *windowApi_;
  GLuint id = texture.id;
  if (id == 0) w.glGenTextures(1, &id);
  texture.id = id;
  w.glBindTexture(GL_TEXTURE_2D, id);
  if (texture.width != picture.width || texture.height != picture.height) {
    w.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    w.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);  // pixels stay pixels
    w.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, picture.width, picture.height, 0, GL_RGBA,
                   GL_UNSIGNED_BYTE, picture.pixels.data());
    texture.width = picture.width;
    texture.height = picture.height;
  } else {
    w.glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, texture.width, texture.height, GL_RGBA,
                      GL_UNSIGNED_BYTE, picture.pixels.data());
  }
  w.glBindTexture(GL_TEXTURE_2D, 0);
}

void UiContext::destroy(UiTexture& texture) const {
  if (texture.id != 0) {
    const GLuint id = texture.id;
    windowApi_->glDeleteTextures(1, &id);
  }
  texture = UiTexture();
}

}  // namespace lightlab::gl
