// Genuine fixed-function GL for a prepared scene, issuing only the state that differs from
// what the context holds (GL's initial state, Table 2.10 of the GL 2.1 specification, on the
// first draw).
#include "gl/driver.h"

#include "gl/api.h"
#include "gl/driver_session.h"

#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <cstring>
#include <optional>

namespace lightlab::gl {

namespace {

// Bitwise equality: the state GL holds is the exact floats it was given (-0 and +0 differ,
// as they may in GL's arithmetic).
template <class T>
bool same(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// A light position or spot direction as GL stores it: the value given, transformed by the
// modelview current at the call (§2.14.1). Two calls with the same value and matrix leave
// the same state.
template <class V>
struct Placed {
  V value;
  glm::mat4 modelview{1.0f};
};

struct LightState {
  bool enabled = false;
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};
  Placed<glm::vec4> position{{0.0f, 0.0f, 1.0f, 0.0f}};
  Placed<glm::vec3> spotDirection{{0.0f, 0.0f, -1.0f}};
  float spotExponent = 0.0f;
  float spotCutoff = 180.0f;
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
};

LightState initialLight(int index) {
  LightState light;
  if (index == 0) light.diffuse = light.specular = glm::vec4(1.0f);  // Table 2.10
  return light;
}

const char* const kLightNames[scene::kMaxLights] = {"GL_LIGHT0", "GL_LIGHT1", "GL_LIGHT2",
                                                    "GL_LIGHT3", "GL_LIGHT4", "GL_LIGHT5",
                                                    "GL_LIGHT6", "GL_LIGHT7"};

}  // namespace

// What the context holds, as far as the Driver has set it; GL's initial state at first.
struct DriverState {
  bool initial = true;  // nothing issued yet in this context
  std::array<GLint, 4> viewport{};
  glm::vec4 clearColor{0.0f};
  bool dither = true;
  bool depthTest = false;
  bool lighting = false;
  bool normalize = false;
  bool rescaleNormal = false;
  GLenum matrixMode = GL_MODELVIEW;
  glm::mat4 projection{1.0f};
  glm::mat4 modelview{1.0f};
  std::array<LightState, scene::kMaxLights> lights{};
  scene::Material front;  // scene::Material's defaults are GL's (Table 2.10)
  scene::Material back;
  glm::vec4 modelAmbient{0.2f, 0.2f, 0.2f, 1.0f};
  bool localViewer = false;
  bool twoSide = false;
  bool separateSpecular = false;
  GLenum shadeModel = GL_SMOOTH;
  GLenum frontFace = GL_CCW;
  bool vertexArray = false;
  bool normalArray = false;
  bool colorArray = false;
  const void* vertexPointer = nullptr;
  const void* normalPointer = nullptr;
  const void* colorPointer = nullptr;
  // Buffer objects: what is bound, the buffer each array pointer was given with (0: client
  // memory), and the meshes held in buffers (the shared_ptr keeps each mesh, so its address
  // cannot be reused by another mesh while its buffers exist).
  GLuint arrayBuffer = 0, elementBuffer = 0;
  GLuint vertexBuffer = 0, normalBuffer = 0;
  std::vector<MeshBuffers> meshBuffers;

  explicit DriverState(int width, int height) : viewport{0, 0, width, height} {
    for (int i = 0; i < scene::kMaxLights; ++i) lights[i] = initialLight(i);
  }
};

namespace {

EnumArg e(GLenum value) { return {value, enumName(value)}; }
EnumArg boolean(bool value) {
  return {GLenum(value ? GL_TRUE : GL_FALSE), value ? "GL_TRUE" : "GL_FALSE"};
}
std::vector<float> floats(const float* v, int n) { return std::vector<float>(v, v + n); }

// Issues one material parameter for the faces whose value differs. `backMatters`: two-sided
// lighting is on, so the back material is used (else only the front one is: §2.14.1).
// `issue(face, value)` returns whether GL accepted the call; only then does the state change.
template <class V, class Issue>
void setMaterialParameter(V& front, V& back, const V& wantFront, const V& wantBack,
                          bool backMatters, Issue issue) {
  const bool frontDiffers = !same(front, wantFront);
  const bool backDiffers = backMatters && !same(back, wantBack);
  if (frontDiffers && (!backMatters || (backDiffers && same(wantFront, wantBack)))) {
    if (issue(GLenum(GL_FRONT_AND_BACK), wantFront)) front = back = wantFront;
    return;
  }
  if (frontDiffers && issue(GLenum(GL_FRONT), wantFront)) front = wantFront;
  if (backDiffers && issue(GLenum(GL_BACK), wantBack)) back = wantBack;
}

}  // namespace

// --- Gl ---------------------------------------------------------------------------------

template <class F>
void Gl::issue(Call call, F&& f) {
  if (!ok()) return;
  trace_.calls.push_back(std::move(call));
  f();
  const GLenum error = api_.glGetError();
  if (error != GL_NO_ERROR) error_ = trace_.calls.back().text() + ": " + enumName(error);
}

void Gl::viewport(GLint x, GLint y, GLsizei w, GLsizei h) {
  issue({"glViewport", {std::int64_t(x), std::int64_t(y), std::int64_t(w), std::int64_t(h)}},
        [&] { api_.glViewport(x, y, w, h); });
}
void Gl::clearColor(const glm::vec4& c) {
  issue({"glClearColor", {double(c.r), double(c.g), double(c.b), double(c.a)}},
        [&] { api_.glClearColor(c.r, c.g, c.b, c.a); });
}
void Gl::clearColorAndDepth() {
  const GLbitfield mask = GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT;
  issue({"glClear", {EnumArg{mask, "GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT"}}},
        [&] { api_.glClear(mask); });
}
void Gl::enable(GLenum cap, bool on, const std::string& name) {
  issue({on ? "glEnable" : "glDisable", {EnumArg{cap, name}}},
        [&] { on ? api_.glEnable(cap) : api_.glDisable(cap); });
}
void Gl::enable(GLenum cap, bool on) { enable(cap, on, enumName(cap)); }
void Gl::clientState(GLenum array, bool on) {
  issue({on ? "glEnableClientState" : "glDisableClientState", {e(array)}},
        [&] { on ? api_.glEnableClientState(array) : api_.glDisableClientState(array); });
}
void Gl::matrixMode(GLenum mode) {
  issue({"glMatrixMode", {e(mode)}}, [&] { api_.glMatrixMode(mode); });
}
void Gl::loadMatrix(const glm::mat4& m) {
  const float* v = glm::value_ptr(m);  // column-major, as glLoadMatrixf reads it
  issue({"glLoadMatrixf", {floats(v, 16)}}, [&] { api_.glLoadMatrixf(v); });
}
void Gl::loadIdentity() {
  issue({"glLoadIdentity", {}}, [&] { api_.glLoadIdentity(); });
}
void Gl::lightfv(int light, GLenum pname, const float* v, int n) {
  issue({"glLightfv",
         {EnumArg{GLenum(GL_LIGHT0 + light), kLightNames[light]}, e(pname), floats(v, n)}},
        [&] { api_.glLightfv(GL_LIGHT0 + light, pname, v); });
}
void Gl::lightf(int light, GLenum pname, float v) {
  issue({"glLightf", {EnumArg{GLenum(GL_LIGHT0 + light), kLightNames[light]}, e(pname), double(v)}},
        [&] { api_.glLightf(GL_LIGHT0 + light, pname, v); });
}
void Gl::materialfv(GLenum face, GLenum pname, const glm::vec4& c) {
  const float* v = glm::value_ptr(c);
  issue({"glMaterialfv", {e(face), e(pname), floats(v, 4)}},
        [&] { api_.glMaterialfv(face, pname, v); });
}
void Gl::materialf(GLenum face, GLenum pname, float v) {
  issue({"glMaterialf", {e(face), e(pname), double(v)}}, [&] { api_.glMaterialf(face, pname, v); });
}
void Gl::lightModelfv(GLenum pname, const glm::vec4& c) {
  const float* v = glm::value_ptr(c);
  issue({"glLightModelfv", {e(pname), floats(v, 4)}}, [&] { api_.glLightModelfv(pname, v); });
}
void Gl::lightModeli(GLenum pname, EnumArg value) {
  issue({"glLightModeli", {e(pname), value}},
        [&] { api_.glLightModeli(pname, GLint(value.value)); });
}
void Gl::shadeModel(GLenum mode) {
  issue({"glShadeModel", {e(mode)}}, [&] { api_.glShadeModel(mode); });
}
void Gl::frontFace(GLenum mode) {
  issue({"glFrontFace", {e(mode)}}, [&] { api_.glFrontFace(mode); });
}
void Gl::vertexPointer(const float* data, const std::string& block) {
  issue({"glVertexPointer", {std::int64_t(3), e(GL_FLOAT), std::int64_t(0), DataRef{block}}},
        [&] { api_.glVertexPointer(3, GL_FLOAT, 0, data); });
}
void Gl::normalPointer(const float* data, const std::string& block) {
  issue({"glNormalPointer", {e(GL_FLOAT), std::int64_t(0), DataRef{block}}},
        [&] { api_.glNormalPointer(GL_FLOAT, 0, data); });
}
void Gl::vertexOffset(std::size_t offset) {
  issue({"glVertexPointer", {std::int64_t(3), e(GL_FLOAT), std::int64_t(0), std::int64_t(offset)}},
        [&] { api_.glVertexPointer(3, GL_FLOAT, 0, reinterpret_cast<const void*>(offset)); });
}
void Gl::normalOffset(std::size_t offset) {
  issue({"glNormalPointer", {e(GL_FLOAT), std::int64_t(0), std::int64_t(offset)}},
        [&] { api_.glNormalPointer(GL_FLOAT, 0, reinterpret_cast<const void*>(offset)); });
}
void Gl::drawTrianglesFromBuffer(std::size_t count) {
  issue({"glDrawElements",
         {e(GL_TRIANGLES), std::int64_t(count), e(GL_UNSIGNED_INT), std::int64_t(0)}},
        [&] { api_.glDrawElements(GL_TRIANGLES, GLsizei(count), GL_UNSIGNED_INT, nullptr); });
}
GLuint Gl::genBuffer(const std::string& name) {
  GLuint buffer = 0;
  issue({"glGenBuffers", {std::int64_t(1), DataRef{"&" + name}}},
        [&] { api_.glGenBuffers(1, &buffer); });
  return ok() ? buffer : 0;
}
void Gl::deleteBuffer(GLuint buffer, const std::string& name) {
  issue({"glDeleteBuffers", {std::int64_t(1), DataRef{"&" + name}}},
        [&] { api_.glDeleteBuffers(1, &buffer); });
}
void Gl::bindBuffer(GLenum target, GLuint buffer, const std::string& name) {
  Arg shown = buffer == 0 ? Arg(std::int64_t(0)) : Arg(DataRef{name});
  issue({"glBindBuffer", {e(target), std::move(shown)}},
        [&] { api_.glBindBuffer(target, buffer); });
}
void Gl::bufferData(GLenum target, std::size_t bytes, const void* data, const std::string& block) {
  issue({"glBufferData", {e(target), std::int64_t(bytes), DataRef{block}, e(GL_STATIC_DRAW)}},
        [&] { api_.glBufferData(target, GLsizeiptr(bytes), data, GL_STATIC_DRAW); });
}
void Gl::colorPointer(const std::uint8_t* data, const std::string& block) {
  issue({"glColorPointer", {std::int64_t(4), e(GL_UNSIGNED_BYTE), std::int64_t(0), DataRef{block}}},
        [&] { api_.glColorPointer(4, GL_UNSIGNED_BYTE, 0, data); });
}
void Gl::drawTriangles(const std::uint32_t* indices, std::size_t count, const std::string& block) {
  issue({"glDrawElements",
         {e(GL_TRIANGLES), std::int64_t(count), e(GL_UNSIGNED_INT), DataRef{block}}},
        [&] { api_.glDrawElements(GL_TRIANGLES, GLsizei(count), GL_UNSIGNED_INT, indices); });
}
void Gl::drawPoints(GLint first, GLsizei count) {
  // GL_POINTS is 0, which enumName leaves ambiguous: named here.
  issue(
      {"glDrawArrays", {EnumArg{GL_POINTS, "GL_POINTS"}, std::int64_t(first), std::int64_t(count)}},
      [&] { api_.glDrawArrays(GL_POINTS, first, count); });
}
void Gl::passThrough(float token) {
  issue({"glPassThrough", {double(token)}}, [&] { api_.glPassThrough(token); });
}
void Gl::feedbackBuffer(GLsizei size, GLenum type, float* buffer, const std::string& block) {
  issue({"glFeedbackBuffer", {std::int64_t(size), e(type), DataRef{block}}},
        [&] { api_.glFeedbackBuffer(size, type, buffer); });
}
GLint Gl::renderMode(GLenum mode) {
  GLint returned = 0;
  issue({"glRenderMode", {e(mode)}}, [&] { returned = api_.glRenderMode(mode); });
  return ok() ? returned : 0;
}
void Gl::finish() {
  issue({"glFinish", {}}, [&] { api_.glFinish(); });
}

// --- DriverSession ----------------------------------------------------------------------

glm::mat4 flipProjectionY(const glm::mat4& clipFromEye) {
  glm::mat4 flipped = clipFromEye;
  for (int column = 0; column < 4; ++column) flipped[column][1] = -flipped[column][1];
  return flipped;
}

DriverSession::DriverSession(Backend& backend, CallTrace& trace, std::string& error,
                             const DrawOptions& options)
    : backend_(backend),
      trace_(trace),
      error_(error),
      options_(options),
      gl_(backend.api(), trace, error) {}

bool DriverSession::begin(const scene::Scene& scene, const scene::PreparedScene& prepared) {
  scene_ = &scene;
  prepared_ = &prepared;
  const int width = backend_.width(), height = backend_.height();
  trace_.width = width;
  trace_.height = height;
  trace_.floatBuffer = backend_.format() == PixelFormat::RGBA32F;
  trace_.renderer = backend_.info().renderer;
  trace_.blocksKept = options_.traceData;

  // Inputs GL cannot be asked about.
  if (prepared.width != width || prepared.height != height) {
    error_ = "prepared for " + std::to_string(prepared.width) + "x" +
             std::to_string(prepared.height) + ", the buffer is " + std::to_string(width) + "x" +
             std::to_string(height);
    return false;
  }
  if (scene.lights.size() > std::size_t(scene::kMaxLights)) {
    error_ = std::to_string(scene.lights.size()) + " lights: GL_MAX_LIGHTS is 8 here";
    return false;
  }
  if (prepared.objects.size() != scene.objects.size()) {
    error_ = "prepared scene has " + std::to_string(prepared.objects.size()) +
             " objects, the scene " + std::to_string(scene.objects.size());
    return false;
  }
  const int lightCount = int(scene.lights.size());
  // Which lights each object has on.
  objectLights_.assign(scene.objects.size(), {});
  usedLights_.fill(false);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    auto& on = objectLights_[k];
    on.fill(false);
    if (scene.objects[k].lights) {
      for (int i : *scene.objects[k].lights) {
        if (i < 0 || i >= lightCount) {
          error_ = "objects[" + std::to_string(k) + "].lights names light " + std::to_string(i) +
                   ", the scene has " + std::to_string(lightCount);
          return false;
        }
        on[i] = true;
      }
    } else {
      for (int i = 0; i < lightCount; ++i) on[i] = true;
    }
    const scene::Mesh* mesh = prepared.objects[k].mesh.get();
    if (mesh == nullptr) {
      error_ = "objects[" + std::to_string(k) + "] has no mesh";
      return false;
    }
    // GL would read past the arrays: a bad mesh is refused here, not found by a crash.
    bool inRange = mesh->normals.size() == mesh->positions.size() && mesh->indices.size() % 3 == 0;
    for (std::uint32_t index : mesh->indices) inRange = inRange && index < mesh->positions.size();
    if (!inRange) {
      error_ = "objects[" + std::to_string(k) + "]: mesh arrays inconsistent (" +
               std::to_string(mesh->positions.size()) + " positions, " +
               std::to_string(mesh->normals.size()) +
               " normals, an index out of range or not 3 a triangle)";
      return false;
    }
    for (int i = 0; i < scene::kMaxLights; ++i) usedLights_[i] = usedLights_[i] || on[i];
  }

  if (!backend_.makeCurrent()) {
    error_ = "cannot make the GL context current";
    return false;
  }
  const Api& api = backend_.api();
  while (api.glGetError() != GL_NO_ERROR) {
  }  // errors left by others are not ours to report
  if (!backend_.driverState_) backend_.driverState_ = std::make_shared<DriverState>(width, height);
  state_ = backend_.driverState_.get();
  trace_.fromDefaultState = state_->initial;
  state_->initial = false;
  return true;
}

void DriverSession::setEnable(bool& state, GLenum cap, bool on) {
  if (state == on) return;
  gl_.enable(cap, on);
  if (gl_.ok()) state = on;
}

void DriverSession::setMatrixMode(GLenum mode) {
  if (state_->matrixMode == mode) return;
  gl_.matrixMode(mode);
  if (gl_.ok()) state_->matrixMode = mode;
}

void DriverSession::modelview(const glm::mat4& m) {
  DriverState& s = *state_;
  if (same(s.modelview, m)) return;
  setMatrixMode(GL_MODELVIEW);
  if (same(m, glm::mat4(1.0f)))
    gl_.loadIdentity();
  else
    gl_.loadMatrix(m);
  if (gl_.ok()) s.modelview = m;
}

void DriverSession::viewportAndDither() {
  DriverState& s = *state_;
  const int width = backend_.width(), height = backend_.height();
  const std::array<GLint, 4> viewport{0, 0, width, height};
  if (!same(s.viewport, viewport)) {
    gl_.viewport(0, 0, width, height);
    if (gl_.ok()) s.viewport = viewport;
  }
  // Dithering (on by default) would perturb RGBA8 results (§4.1.9).
  setEnable(s.dither, GL_DITHER, false);
}

void DriverSession::clear(const glm::vec4& colour) {
  DriverState& s = *state_;
  if (!same(s.clearColor, colour)) {
    gl_.clearColor(colour);
    if (gl_.ok()) s.clearColor = colour;
  }
  gl_.clearColorAndDepth();
}

void DriverSession::depthTest(bool on) { setEnable(state_->depthTest, GL_DEPTH_TEST, on); }

void DriverSession::lighting(bool on) { setEnable(state_->lighting, GL_LIGHTING, on); }

void DriverSession::lightModel() {
  DriverState& s = *state_;
  const scene::Scene& scene = *scene_;
  lighting(true);
  if (!same(s.modelAmbient, scene.model.ambient)) {
    gl_.lightModelfv(GL_LIGHT_MODEL_AMBIENT, scene.model.ambient);
    if (gl_.ok()) s.modelAmbient = scene.model.ambient;
  }
  if (s.localViewer != scene.model.localViewer) {
    gl_.lightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, boolean(scene.model.localViewer));
    if (gl_.ok()) s.localViewer = scene.model.localViewer;
  }
  if (s.twoSide != scene.model.twoSide) {
    gl_.lightModeli(GL_LIGHT_MODEL_TWO_SIDE, boolean(scene.model.twoSide));
    if (gl_.ok()) s.twoSide = scene.model.twoSide;
  }
  const bool separate = scene.model.colorControl == scene::ColorControl::SeparateSpecular;
  if (s.separateSpecular != separate) {
    gl_.lightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                    e(separate ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR));
    if (gl_.ok()) s.separateSpecular = separate;
  }
  // Phong shading is GL's equation at probe points (levels.h); its triangles are smooth.
  const GLenum shade = scene.render.shade == scene::Shade::Flat ? GL_FLAT : GL_SMOOTH;
  if (s.shadeModel != shade) {
    gl_.shadeModel(shade);
    if (gl_.ok()) s.shadeModel = shade;
  }
  setEnable(s.normalize, GL_NORMALIZE, scene.render.normalize == scene::NormalMode::Normalize);
  setEnable(s.rescaleNormal, GL_RESCALE_NORMAL,
            scene.render.normalize == scene::NormalMode::Rescale);
}

void DriverSession::projection(bool rasterized) {
  DriverState& s = *state_;
  const bool flip = rasterized && backend_.flipY();
  // The float matrix scene::prepare computed, loaded whole (flipped: row 1 negated exactly).
  const glm::mat4 clipFromEye =
      flip ? flipProjectionY(prepared_->clipFromEye) : prepared_->clipFromEye;
  if (!same(s.projection, clipFromEye)) {
    setMatrixMode(GL_PROJECTION);
    gl_.loadMatrix(clipFromEye);
    if (gl_.ok()) s.projection = clipFromEye;
  }
  setMatrixMode(GL_MODELVIEW);
  // The flip mirrors every triangle's winding; GL_CW keeps front faces front (§2.14.1's
  // two-sided colour and §3.5.1's facing use the same sign).
  const GLenum front = flip ? GL_CW : GL_CCW;
  if (rasterized && s.frontFace != front) {
    gl_.frontFace(front);
    if (gl_.ok()) s.frontFace = front;
  }
}

void DriverSession::lights() {
  DriverState& s = *state_;
  const scene::Scene& scene = *scene_;
  const int lightCount = int(scene.lights.size());
  // Colours, then positions and spot directions under the modelview of their space (identity
  // for eye space, eyeFromWorld for world space). Lights no object uses are left alone; spot
  // parameters only matter for a spot (cutoff != 180), attenuation only for a positional
  // light (§2.14.1).
  for (int i = 0; i < lightCount && gl_.ok(); ++i) {
    if (!usedLights_[i]) continue;
    const scene::Light& want = scene.lights[i];
    LightState& have = s.lights[i];
    auto setColour = [&](glm::vec4& state, const glm::vec4& value, GLenum pname) {
      if (same(state, value)) return;
      gl_.lightfv(i, pname, glm::value_ptr(value), 4);
      if (gl_.ok()) state = value;
    };
    setColour(have.ambient, want.ambient, GL_AMBIENT);
    setColour(have.diffuse, want.diffuse, GL_DIFFUSE);
    setColour(have.specular, want.specular, GL_SPECULAR);
    if (want.isSpot()) {
      if (!same(have.spotExponent, want.spotExponent)) {
        gl_.lightf(i, GL_SPOT_EXPONENT, want.spotExponent);
        if (gl_.ok()) have.spotExponent = want.spotExponent;
      }
    }
    if (!same(have.spotCutoff, want.spotCutoff)) {
      gl_.lightf(i, GL_SPOT_CUTOFF, want.spotCutoff);
      if (gl_.ok()) have.spotCutoff = want.spotCutoff;
    }
    if (!want.isDirectional()) {
      const GLenum names[3] = {GL_CONSTANT_ATTENUATION, GL_LINEAR_ATTENUATION,
                               GL_QUADRATIC_ATTENUATION};
      for (int k = 0; k < 3; ++k) {
        if (same(have.attenuation[k], want.attenuation[k])) continue;
        gl_.lightf(i, names[k], want.attenuation[k]);
        if (gl_.ok()) have.attenuation[k] = want.attenuation[k];
      }
    }
  }
  // Positions, grouped by the modelview they are given under; the group whose matrix GL holds
  // now goes first, so that each matrix is loaded at most once.
  auto placeLightsUnder = [&](const glm::mat4& m, scene::LightSpace space) {
    for (int i = 0; i < lightCount && gl_.ok(); ++i) {
      const scene::Light& want = scene.lights[i];
      if (!usedLights_[i] || want.space != space) continue;
      LightState& have = s.lights[i];
      const Placed<glm::vec4> position{want.position, m};
      if (!same(have.position, position)) {
        modelview(m);
        gl_.lightfv(i, GL_POSITION, glm::value_ptr(want.position), 4);
        if (gl_.ok()) have.position = position;
      }
      if (want.isSpot()) {
        const Placed<glm::vec3> direction{want.spotDirection, m};
        if (!same(have.spotDirection, direction)) {
          modelview(m);
          gl_.lightfv(i, GL_SPOT_DIRECTION, glm::value_ptr(want.spotDirection), 3);
          if (gl_.ok()) have.spotDirection = direction;
        }
      }
    }
  };
  const glm::mat4 identity(1.0f);
  if (same(s.modelview, prepared_->eyeFromWorld)) {
    placeLightsUnder(prepared_->eyeFromWorld, scene::LightSpace::World);
    placeLightsUnder(identity, scene::LightSpace::Eye);
  } else {
    placeLightsUnder(identity, scene::LightSpace::Eye);
    placeLightsUnder(prepared_->eyeFromWorld, scene::LightSpace::World);
  }
}

void DriverSession::objectState(std::size_t k, bool backAsFront) {
  DriverState& s = *state_;
  const scene::Scene& scene = *scene_;
  for (int i = 0; i < scene::kMaxLights && gl_.ok(); ++i) {
    if (s.lights[i].enabled == objectLights_[k][i]) continue;
    gl_.enable(GL_LIGHT0 + i, objectLights_[k][i], kLightNames[i]);
    if (gl_.ok()) s.lights[i].enabled = objectLights_[k][i];
  }

  const scene::Object& object = scene.objects[k];
  const scene::Material& back = object.back ? *object.back : object.front;
  const scene::Material& front = backAsFront ? back : object.front;
  const bool backMatters = scene.model.twoSide;
  const std::pair<GLenum, glm::vec4 scene::Material::*> colours[] = {
      {GL_AMBIENT, &scene::Material::ambient},
      {GL_DIFFUSE, &scene::Material::diffuse},
      {GL_SPECULAR, &scene::Material::specular},
      {GL_EMISSION, &scene::Material::emission}};
  for (const auto& colour : colours) {
    const GLenum pname = colour.first;  // not a structured binding: clang 14 cannot capture one
    const auto member = colour.second;
    setMaterialParameter(s.front.*member, s.back.*member, front.*member, back.*member, backMatters,
                         [&](GLenum face, const glm::vec4& v) {
                           gl_.materialfv(face, pname, v);
                           return gl_.ok();
                         });
  }
  setMaterialParameter(s.front.shininess, s.back.shininess, front.shininess, back.shininess,
                       backMatters, [&](GLenum face, float v) {
                         gl_.materialf(face, GL_SHININESS, v);
                         return gl_.ok();
                       });
}

void DriverSession::setClientState(bool& state, GLenum array, bool on) {
  if (state == on) return;
  gl_.clientState(array, on);
  if (gl_.ok()) state = on;
}

void DriverSession::setBuffer(GLenum target, GLuint buffer, const std::string& name) {
  GLuint& bound = target == GL_ARRAY_BUFFER ? state_->arrayBuffer : state_->elementBuffer;
  if (bound == buffer) return;
  gl_.bindBuffer(target, buffer, name);
  if (gl_.ok()) bound = buffer;
}

// glVertexPointer / glNormalPointer take the GL_ARRAY_BUFFER bound at the call: 0 for client
// memory (a probe's arrays), the mesh's buffer for offset 0 into it.
void DriverSession::setVertexPointer(GLuint buffer, const float* data, const std::string& block) {
  if (state_->vertexBuffer == buffer && state_->vertexPointer == data) return;
  setBuffer(GL_ARRAY_BUFFER, buffer, block + "Buffer");
  if (buffer != 0)
    gl_.vertexOffset(0);
  else
    gl_.vertexPointer(data, block);
  if (!gl_.ok()) return;
  state_->vertexBuffer = buffer;
  state_->vertexPointer = data;
}

void DriverSession::setNormalPointer(GLuint buffer, const float* data, const std::string& block) {
  if (state_->normalBuffer == buffer && state_->normalPointer == data) return;
  setBuffer(GL_ARRAY_BUFFER, buffer, block + "Buffer");
  if (buffer != 0)
    gl_.normalOffset(0);
  else
    gl_.normalPointer(data, block);
  if (!gl_.ok()) return;
  state_->normalBuffer = buffer;
  state_->normalPointer = data;
}

std::string DriverSession::blockName(const char* what, const scene::Mesh* mesh) {
  std::size_t k = 0;
  while (k < blockMeshes_.size() && blockMeshes_[k] != mesh) ++k;
  return what + std::to_string(k);
}

void DriverSession::addBlocks(const scene::Mesh* mesh) {
  for (const scene::Mesh* m : blockMeshes_)
    if (m == mesh) return;
  const std::string n = std::to_string(blockMeshes_.size());
  blockMeshes_.push_back(mesh);
  if (!options_.traceData) return;  // named, not copied
  const float* p = glm::value_ptr(mesh->positions.front());
  const float* q = glm::value_ptr(mesh->normals.front());
  trace_.blocks.push_back({"positions" + n, {p, p + 3 * mesh->positions.size()}, {}});
  trace_.blocks.push_back({"normals" + n, {q, q + 3 * mesh->normals.size()}, {}});
  trace_.blocks.push_back({"indices" + n, {}, mesh->indices});
}

void DriverSession::noteBuffer(const std::string& name) {
  for (const std::string& b : trace_.bufferObjects)
    if (b == name) return;
  trace_.bufferObjects.push_back(name);
}

MeshBuffers* DriverSession::meshBuffers(const std::shared_ptr<const scene::Mesh>& mesh) {
  if (!options_.bufferObjects || !hasBufferObjects(backend_.api())) return nullptr;
  DriverState& s = *state_;
  for (MeshBuffers& b : s.meshBuffers)
    if (b.mesh == mesh) return &b;
  // First draw of this mesh in this context: three buffers, filled once (GL_STATIC_DRAW).
  MeshBuffers b;
  b.mesh = mesh;
  const std::string positions = blockName("positions", mesh.get()),
                    normals = blockName("normals", mesh.get()),
                    indices = blockName("indices", mesh.get());
  noteBuffer(positions + "Buffer");
  noteBuffer(normals + "Buffer");
  noteBuffer(indices + "Buffer");
  b.positions = gl_.genBuffer(positions + "Buffer");
  b.normals = gl_.genBuffer(normals + "Buffer");
  b.indices = gl_.genBuffer(indices + "Buffer");
  if (!gl_.ok()) return nullptr;
  s.meshBuffers.push_back(b);  // before filling: a failure below still frees them later
  // Positions last: glVertexPointer, which comes next, finds their buffer bound.
  setBuffer(GL_ELEMENT_ARRAY_BUFFER, b.indices, indices + "Buffer");
  gl_.bufferData(GL_ELEMENT_ARRAY_BUFFER, mesh->indices.size() * sizeof(std::uint32_t),
                 mesh->indices.data(), indices);
  setBuffer(GL_ARRAY_BUFFER, b.normals, normals + "Buffer");
  gl_.bufferData(GL_ARRAY_BUFFER, mesh->normals.size() * sizeof(glm::vec3),
                 glm::value_ptr(mesh->normals.front()), normals);
  setBuffer(GL_ARRAY_BUFFER, b.positions, positions + "Buffer");
  gl_.bufferData(GL_ARRAY_BUFFER, mesh->positions.size() * sizeof(glm::vec3),
                 glm::value_ptr(mesh->positions.front()), positions);
  return gl_.ok() ? &s.meshBuffers.back() : nullptr;
}

void DriverSession::meshArrays(const std::shared_ptr<const scene::Mesh>& meshPtr) {
  DriverState& s = *state_;
  const scene::Mesh& mesh = *meshPtr;
  setClientState(s.vertexArray, GL_VERTEX_ARRAY, true);
  setClientState(s.normalArray, GL_NORMAL_ARRAY, true);
  setClientState(s.colorArray, GL_COLOR_ARRAY, false);
  addBlocks(&mesh);
  const std::string positions = blockName("positions", &mesh),
                    normals = blockName("normals", &mesh);
  MeshBuffers* b = meshBuffers(meshPtr);
  if (!gl_.ok()) return;
  if (b != nullptr) {
    b->drawn = true;
    noteBuffer(positions + "Buffer");
    noteBuffer(normals + "Buffer");
    noteBuffer(blockName("indices", &mesh) + "Buffer");
    setVertexPointer(b->positions, glm::value_ptr(mesh.positions.front()), positions);
    setNormalPointer(b->normals, glm::value_ptr(mesh.normals.front()), normals);
  } else {
    setVertexPointer(0, glm::value_ptr(mesh.positions.front()), positions);
    setNormalPointer(0, glm::value_ptr(mesh.normals.front()), normals);
  }
}

void DriverSession::drawMesh(const scene::Mesh& mesh) {
  const std::string indices = blockName("indices", &mesh);
  for (const MeshBuffers& b : state_->meshBuffers) {
    if (!options_.bufferObjects || b.mesh.get() != &mesh) continue;
    setBuffer(GL_ELEMENT_ARRAY_BUFFER, b.indices, indices + "Buffer");
    gl_.drawTrianglesFromBuffer(mesh.indices.size());
    return;
  }
  setBuffer(GL_ELEMENT_ARRAY_BUFFER, 0, "");
  gl_.drawTriangles(mesh.indices.data(), mesh.indices.size(), indices);
}

void Backend::releaseDriverObjects() {
  // Only a context that holds buffers is made current (the others are left as they are).
  if (!driverState_ || driverState_->meshBuffers.empty() || !makeCurrent()) return;
  const Api& gl = api();
  std::vector<GLuint> ids;
  for (const MeshBuffers& b : driverState_->meshBuffers)
    for (GLuint id : {b.positions, b.normals, b.indices})
      if (id != 0) ids.push_back(id);
  // Not traced, and any error is left to the context's end: the Backend is going.
  if (gl.glDeleteBuffers && !ids.empty()) gl.glDeleteBuffers(GLsizei(ids.size()), ids.data());
  driverState_->meshBuffers.clear();
  driverState_->arrayBuffer = driverState_->elementBuffer = 0;
  driverState_->vertexBuffer = driverState_->normalBuffer = 0;
}

void DriverSession::releaseUnusedBuffers() {
  DriverState& s = *state_;
  std::vector<MeshBuffers> kept;
  for (MeshBuffers& b : s.meshBuffers) {
    if (b.drawn || !gl_.ok()) {
      b.drawn = false;
      kept.push_back(std::move(b));
      continue;
    }
    // Deleting a bound buffer resets its bindings in this context to 0 (GL 2.1 §2.9). The
    // array pointers that used it are marked unknown (null), so the next draw sets them again.
    for (GLuint id : {b.positions, b.normals, b.indices}) {
      if (id == 0) continue;
      const std::string name = "buffer" + std::to_string(id);  // not one of this trace's
      noteBuffer(name);
      gl_.deleteBuffer(id, name);
      if (s.arrayBuffer == id) s.arrayBuffer = 0;
      if (s.elementBuffer == id) s.elementBuffer = 0;
      if (s.vertexBuffer == id) {
        s.vertexBuffer = 0;
        s.vertexPointer = nullptr;
      }
      if (s.normalBuffer == id) {
        s.normalBuffer = 0;
        s.normalPointer = nullptr;
      }
    }
  }
  s.meshBuffers = std::move(kept);
}

void DriverSession::pointArrays(const float* positions, const float* normals,
                                const std::uint8_t* colours, const std::string& block) {
  DriverState& s = *state_;
  setClientState(s.vertexArray, GL_VERTEX_ARRAY, true);
  setClientState(s.normalArray, GL_NORMAL_ARRAY, true);
  setClientState(s.colorArray, GL_COLOR_ARRAY, colours != nullptr);
  setVertexPointer(0, positions, block + "Positions");
  setNormalPointer(0, normals, block + "Normals");
  if (colours != nullptr && s.colorPointer != colours) {
    setBuffer(GL_ARRAY_BUFFER, 0, "");  // client memory: glColorPointer takes the binding too
    gl_.colorPointer(colours, block + "Colours");
    if (gl_.ok()) s.colorPointer = colours;
  }
}

// --- Driver -----------------------------------------------------------------------------

DrawResult Driver::draw(const scene::Scene& scene, const scene::PreparedScene& prepared,
                        const DrawOptions& options) {
  DrawResult result;
  DriverSession session(backend_, result.trace, result.error, options);
  if (!session.begin(scene, prepared)) return result;

  session.viewportAndDither();
  session.clear(scene.image.background);
  session.depthTest(true);
  session.lightModel();
  session.projection(true);
  session.lights();

  // Objects: lights on, material, modelview, arrays, triangles.
  for (std::size_t k = 0; k < scene.objects.size() && session.ok(); ++k) {
    const scene::PreparedObject& placed = prepared.objects[k];
    const scene::Mesh& mesh = *placed.mesh;
    session.objectState(k);
    if (!session.ok()) break;
    session.modelview(placed.eyeFromObject);
    if (mesh.indices.empty() || mesh.positions.empty()) continue;
    session.meshArrays(placed.mesh);
    session.drawMesh(mesh);
  }
  session.releaseUnusedBuffers();
  session.finish();
  return result;
}

}  // namespace lightlab::gl
