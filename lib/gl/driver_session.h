// The Driver's state code, shared by every level that issues GL: the raster frame (Driver),
// feedback (levels.h) and probe points (levels.h) set the same lighting state through it.
//
// Internal to lib/gl (includes GL headers through api.h). Every call goes through Gl, which
// records it in the CallTrace and checks glGetError after it; every piece of state goes through
// DriverState, so only what differs from what the context holds is issued.
#pragma once

#include "gl/api.h"
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "scene/mesh.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lightlab::gl {

// A mesh held in buffer objects of one context (DriverState::meshBuffers).
struct MeshBuffers {
  std::shared_ptr<const scene::Mesh> mesh;
  GLuint positions = 0, normals = 0, indices = 0;
  bool drawn = false;  // by the current frame
};

// Issues GL calls through the entry-point table, records each, checks glGetError after each.
// After the first error every further call is skipped (ok() is false).
class Gl {
 public:
  Gl(const Api& api, CallTrace& trace, std::string& error)
      : api_(api), trace_(trace), error_(error) {}

  bool ok() const { return error_.empty(); }

  void viewport(GLint x, GLint y, GLsizei w, GLsizei h);
  void clearColor(const glm::vec4& c);
  void clearColorAndDepth();
  void enable(GLenum cap, bool on, const std::string& name);
  void enable(GLenum cap, bool on);
  void clientState(GLenum array, bool on);
  void matrixMode(GLenum mode);
  void loadMatrix(const glm::mat4& m);
  void loadIdentity();
  void lightfv(int light, GLenum pname, const float* v, int n);
  void lightf(int light, GLenum pname, float v);
  void materialfv(GLenum face, GLenum pname, const glm::vec4& c);
  void materialf(GLenum face, GLenum pname, float v);
  void lightModelfv(GLenum pname, const glm::vec4& c);
  void lightModeli(GLenum pname, EnumArg value);
  void shadeModel(GLenum mode);
  void frontFace(GLenum mode);
  // The array pointers: client memory (`block` names it), or with `offset` an offset into the
  // buffer bound to GL_ARRAY_BUFFER (shown as the number, 0).
  void vertexPointer(const float* data, const std::string& block);
  void normalPointer(const float* data, const std::string& block);
  void vertexOffset(std::size_t offset);  // 0: from the buffer's start (all lightlab uses)
  void normalOffset(std::size_t offset);
  void colorPointer(const std::uint8_t* data, const std::string& block);  // 4 × GL_UNSIGNED_BYTE
  void drawTriangles(const std::uint32_t* indices, std::size_t count, const std::string& block);
  // glDrawElements from the buffer bound to GL_ELEMENT_ARRAY_BUFFER, from its start.
  void drawTrianglesFromBuffer(std::size_t count);
  // Buffer objects (GL 1.5); `name` is how the trace names the buffer (a GLuint variable of
  // the exported program, CallTrace::bufferObjects).
  GLuint genBuffer(const std::string& name);
  void deleteBuffer(GLuint buffer, const std::string& name);
  void bindBuffer(GLenum target, GLuint buffer, const std::string& name);  // name "" for 0
  void bufferData(GLenum target, std::size_t bytes, const void* data, const std::string& block);
  void drawPoints(GLint first, GLsizei count);  // glDrawArrays(GL_POINTS, …)
  void passThrough(float token);
  void feedbackBuffer(GLsizei size, GLenum type, float* buffer, const std::string& block);
  // glRenderMode: returns what GL returns (the values written on leaving feedback, -1 on
  // overflow), 0 after an error.
  GLint renderMode(GLenum mode);
  void finish();

 private:
  template <class F>
  void issue(Call call, F&& f);

  const Api& api_;
  CallTrace& trace_;
  std::string& error_;
};

// One use of a context by the Driver or a level: holds the trace, the error and the context's
// state for the duration of that use.
class DriverSession {
 public:
  DriverSession(Backend& backend, CallTrace& trace, std::string& error, const DrawOptions& options);

  // Checks the inputs GL cannot check (buffer size, light indices, mesh arrays), makes the
  // context current, drops GL errors others left, and loads what the context holds (GL's
  // initial state on first use). False, with error set, when something is wrong.
  bool begin(const scene::Scene& scene, const scene::PreparedScene& prepared);

  bool ok() const { return gl_.ok(); }
  Gl& gl() { return gl_; }
  const Api& api() const { return backend_.api(); }
  Backend& backend() { return backend_; }
  // The lights object `objectIndex` has on (scene::Object::lights, default all).
  const std::array<bool, scene::kMaxLights>& objectLights(std::size_t objectIndex) const {
    return objectLights_[objectIndex];
  }

  // Frame (§2.11.1, §4.1.9, §4.2.3): viewport = the buffer, dithering off (it would perturb
  // RGBA8 results), the clear, the depth test.
  void viewportAndDither();
  void clear(const glm::vec4& colour);
  void depthTest(bool on);
  // Lighting model (§2.14.1, Table 2.11), shade model, normal mode (§2.11.3).
  void lightModel();
  // The projection, with GL_MODELVIEW left current. `rasterized`: pixels are drawn, so a
  // backend with flipY() gets the flipped projection and GL_CW as the front face; feedback
  // (no pixels) gets the scene's projection as it is, and the front face is left alone.
  void projection(bool rasterized);
  // Every used light's colours and parameters, then positions and spot directions under the
  // modelview of their space (identity for eye, eyeFromWorld for world).
  void lights();
  // Object k's lights on and off and its materials. `backAsFront`: the back material set as
  // the front one, for a point standing for a back face (points are lit with the front
  // material, §2.14.1; the caller negates the normal).
  void objectState(std::size_t objectIndex, bool backAsFront = false);
  void lighting(bool on);
  void modelview(const glm::mat4& eyeFromObject);
  // Vertex and normal arrays on, pointing at the mesh (data blocks recorded once per mesh).
  // Where the context has buffer objects the mesh lives in three of them (positions, normals,
  // indices), made and filled the first time the context draws the mesh and kept while the
  // mesh is drawn in every frame (DriverState holds the mesh, so its address is its identity).
  void meshArrays(const std::shared_ptr<const scene::Mesh>& mesh);
  void drawMesh(const scene::Mesh& mesh);
  // End of a raster frame: the buffers of meshes this frame did not draw are deleted.
  void releaseUnusedBuffers();
  // Arrays of the caller's (probe points); `block` names the data in the trace. colours: null
  // turns the colour array off.
  void pointArrays(const float* positions, const float* normals, const std::uint8_t* colours,
                   const std::string& block);
  void finish() { gl_.finish(); }

 private:
  void setEnable(bool& state, GLenum cap, bool on);
  void setMatrixMode(GLenum mode);
  void setClientState(bool& state, GLenum array, bool on);
  // A client pointer (buffer 0) or, with buffer != 0, offset 0 into that buffer.
  void setVertexPointer(GLuint buffer, const float* data, const std::string& block);
  void setNormalPointer(GLuint buffer, const float* data, const std::string& block);
  void setBuffer(GLenum target, GLuint buffer, const std::string& name);
  std::string blockName(const char* what, const scene::Mesh* mesh);
  void noteBuffer(const std::string& name);  // into CallTrace::bufferObjects, once
  // The mesh's buffers in this context, made and filled on first use; null without buffer
  // objects (or after an error).
  MeshBuffers* meshBuffers(const std::shared_ptr<const scene::Mesh>& mesh);
  void addBlocks(const scene::Mesh* mesh);

  Backend& backend_;
  CallTrace& trace_;
  std::string& error_;
  DrawOptions options_;
  Gl gl_;
  DriverState* state_ = nullptr;
  const scene::Scene* scene_ = nullptr;
  const scene::PreparedScene* prepared_ = nullptr;
  std::vector<std::array<bool, scene::kMaxLights>> objectLights_;
  std::array<bool, scene::kMaxLights> usedLights_{};
  std::vector<const scene::Mesh*> blockMeshes_;  // meshes whose data this trace names
};

// The projection a flipY() backend loads: row 1 (y) negated, exactly (negation is exact).
glm::mat4 flipProjectionY(const glm::mat4& clipFromEye);

}  // namespace lightlab::gl
