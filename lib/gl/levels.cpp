// Feedback (vertex level) and probe points (equation level) through the Driver's state code.
#include "gl/levels.h"

#include "gl/api.h"
#include "gl/driver_session.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <numeric>

namespace lightlab::gl {
namespace {

// Floats hold every integer up to 2^24 exactly: the largest index a pass-through token (a
// float) carries unambiguously.
constexpr std::size_t kMaxFeedbackVertices = std::size_t(1) << 24;
// Vertices per feedback round: GL_PASS_THROUGH_TOKEN + index, GL_POINT_TOKEN + x y z r g b a.
constexpr std::size_t kFeedbackFloatsPerVertex = 2 + 1 + 3 + 4;
constexpr std::size_t kFeedbackChunk = 1 << 16;

bool isSoftpipe(const Backend& backend) {
  return backend.info().renderer.rfind("softpipe", 0) == 0;
}

// Reads one feedback round: pass-through tokens carry the vertex index, each followed by the
// point's GL_3D_COLOR data unless the point was clipped. Returns an error, empty when the
// buffer has the expected shape.
std::string parseFeedback(const float* data, std::size_t size, std::size_t first, std::size_t count,
                          float flipHeight, std::vector<FeedbackVertex>& vertices) {
  std::size_t at = 0;
  std::size_t current = SIZE_MAX;  // vertex of the last pass-through, SIZE_MAX: none yet
  while (at < size) {
    const float token = data[at];
    if (token == float(GL_PASS_THROUGH_TOKEN)) {
      if (at + 1 >= size) return "feedback ends inside a pass-through";
      const float index = data[at + 1];
      current = std::size_t(index);
      if (float(current) != index || current < first || current >= first + count)
        return "pass-through token " + std::to_string(index) + " is not a vertex of this round";
      at += 2;
    } else if (token == float(GL_POINT_TOKEN)) {
      if (at + 8 > size) return "feedback ends inside a point";
      if (current == SIZE_MAX || vertices[current].present)
        return "a feedback point without its own pass-through token";
      FeedbackVertex& v = vertices[current];
      v.present = true;
      v.window = {data[at + 1], flipHeight > 0.0f ? flipHeight - data[at + 2] : data[at + 2],
                  data[at + 3]};
      v.color = {data[at + 4], data[at + 5], data[at + 6], data[at + 7]};
      at += 8;
    } else {
      return "unexpected feedback token " + std::to_string(token) + " at " + std::to_string(at);
    }
  }
  return {};
}

// What probePoints and probePointsInChunks refuse before any GL call; `first` is the index of
// the first of these probes among all (messages name probes by that index).
std::string checkProbes(const scene::Scene& scene, int width, int height,
                        const std::vector<std::uint32_t>& objectIndices,
                        const std::vector<glm::vec3>& eyePositions,
                        const std::vector<glm::vec3>& eyeNormals,
                        const std::vector<glm::ivec2>& pixels,
                        const std::vector<std::uint8_t>& backFacing, std::size_t first) {
  const std::size_t n = eyePositions.size();
  if (objectIndices.size() != n || eyeNormals.size() != n || pixels.size() != n ||
      (!backFacing.empty() && backFacing.size() != n))
    return "probe arrays disagree: " + std::to_string(objectIndices.size()) + " objects, " +
           std::to_string(n) + " positions, " + std::to_string(eyeNormals.size()) + " normals, " +
           std::to_string(pixels.size()) + " pixels, " + std::to_string(backFacing.size()) +
           " facings";
  // Ids are index + 1 in four bytes; 0 is the cleared background.
  if (first + n >= std::size_t(0xFFFFFFFFu))
    return std::to_string(first + n) + " probes: at most 2^32 - 2 (ids in four bytes)";
  for (std::size_t i = 0; i < n; ++i) {
    if (objectIndices[i] >= scene.objects.size())
      return "probe " + std::to_string(first + i) + " names object " +
             std::to_string(objectIndices[i]) + ", the scene has " +
             std::to_string(scene.objects.size());
    const glm::ivec2 p = pixels[i];
    if (p.x < 0 || p.y < 0 || p.x >= width || p.y >= height)
      return "probe " + std::to_string(first + i) + " targets pixel (" + std::to_string(p.x) +
             ", " + std::to_string(p.y) + "), outside the " + std::to_string(width) + "x" +
             std::to_string(height) + " buffer";
  }
  return {};
}

}  // namespace

FeedbackResult feedbackVertexColors(Backend& backend, const scene::Scene& scene,
                                    const scene::PreparedScene& prepared,
                                    const DrawOptions& options) {
  FeedbackResult result;
  if (isSoftpipe(backend)) {
    result.error =
        "feedback mode refused on softpipe: it crashes (segfault) in GL_FEEDBACK with "
        "GL_3D_COLOR in this Mesa (docs/llvmpipe.md); run the vertex level on llvmpipe";
    return result;
  }
  // Client arrays always: Mesa 22.3's feedback path leaks the storage of a buffer object it
  // draws from, even after glDeleteBuffers and the context's end (docs/repro/
  // mesa-feedback-buffer-leak.c; LSan: 101,808 bytes for the spot scene through EGL).
  DrawOptions clientArrays = options;
  clientArrays.bufferObjects = false;
  DriverSession session(backend, result.trace, result.error, clientArrays);
  if (!session.begin(scene, prepared)) return result;
  for (std::size_t k = 0; k < prepared.objects.size(); ++k) {
    if (prepared.objects[k].mesh->positions.size() > kMaxFeedbackVertices) {
      result.error = "objects[" + std::to_string(k) +
                     "]: " + std::to_string(prepared.objects[k].mesh->positions.size()) +
                     " vertices, feedback indexes at most 2^24 (a float pass-through token)";
      return result;
    }
  }

  // Under glClipControl(GL_UPPER_LEFT) (the EGL backend's way to draw as OSMesa does) window y
  // counts from the top. Mesa turns OSMesa's y-down buffer into GL's convention as height − y
  // (st_cb_feedback.c); the same subtraction here gives the same float.
  float flipHeight = 0.0f;
  {
    const Api& api = session.api();
    GLint origin = GL_LOWER_LEFT;
    api.glGetIntegerv(GL_CLIP_ORIGIN, &origin);
    if (api.glGetError() != GL_NO_ERROR) origin = GL_LOWER_LEFT;  // a context without it
    if (origin == GL_UPPER_LEFT) flipHeight = float(backend.height());
  }

  // Viewport (window coordinates depend on it); nothing is cleared: no pixel is drawn.
  session.viewportAndDither();
  session.lightModel();
  session.projection(false);
  session.lights();

  Gl& gl = session.gl();
  std::vector<float> buffer;
  bool inFeedback = false;
  result.objects.resize(scene.objects.size());
  for (std::size_t k = 0; k < scene.objects.size() && session.ok(); ++k) {
    const scene::Mesh& mesh = *prepared.objects[k].mesh;
    FeedbackObject& object = result.objects[k];
    object.vertices.assign(mesh.positions.size(), {});
    session.objectState(k);
    session.modelview(prepared.objects[k].eyeFromObject);
    if (mesh.positions.empty()) continue;
    session.meshArrays(prepared.objects[k].mesh);
    for (std::size_t first = 0; first < mesh.positions.size() && session.ok();
         first += kFeedbackChunk) {
      const std::size_t count = std::min(kFeedbackChunk, mesh.positions.size() - first);
      // One spare float: a buffer exactly full cannot be told from one that overflowed.
      buffer.assign(count * kFeedbackFloatsPerVertex + 1, 0.0f);
      gl.feedbackBuffer(GLsizei(buffer.size()), GL_3D_COLOR, buffer.data(), "feedback");
      gl.renderMode(GL_FEEDBACK);
      inFeedback = gl.ok();
      for (std::size_t i = first; i < first + count && gl.ok(); ++i) {
        gl.passThrough(float(i));
        gl.drawPoints(GLint(i), 1);
      }
      const GLint written = gl.renderMode(GL_RENDER);
      if (!gl.ok()) break;
      inFeedback = false;
      if (written < 0 || std::size_t(written) >= buffer.size()) {
        result.error = "feedback buffer overflow (" + std::to_string(buffer.size()) + " floats)";
        break;
      }
      const std::string parsed = parseFeedback(buffer.data(), std::size_t(written), first, count,
                                               flipHeight, object.vertices);
      if (!parsed.empty()) {
        result.error = "objects[" + std::to_string(k) + "]: " + parsed;
        break;
      }
    }
    for (const FeedbackVertex& v : object.vertices) object.clipped += v.present ? 0 : 1;
  }
  if (inFeedback) {
    // A GL error inside feedback mode: leave the context rendering again (recorded, so that the
    // trace shows every call).
    result.trace.calls.push_back({"glRenderMode", {EnumArg{GL_RENDER, "GL_RENDER"}}});
    session.api().glRenderMode(GL_RENDER);
  }
  return result;
}

ProbeResult probePoints(Backend& backend, const scene::Scene& scene,
                        const scene::PreparedScene& prepared,
                        const std::vector<std::uint32_t>& objectIndices,
                        const std::vector<glm::vec3>& eyePositions,
                        const std::vector<glm::vec3>& eyeNormals,
                        const std::vector<glm::ivec2>& pixels,
                        const std::vector<std::uint8_t>& backFacing, const DrawOptions& options) {
  ProbeResult result;
  const std::size_t n = eyePositions.size();
  const int width = backend.width(), height = backend.height();
  result.error = checkProbes(scene, width, height, objectIndices, eyePositions, eyeNormals, pixels,
                             backFacing, 0);
  if (!result.error.empty()) return result;
  DriverSession session(backend, result.trace, result.error, options);
  if (!session.begin(scene, prepared)) return result;

  // Probes grouped by (object, facing): one draw per group, its lighting state set once.
  auto groupOf = [&](std::size_t i) {
    return std::uint64_t(objectIndices[i]) * 2 + (!backFacing.empty() && backFacing[i] ? 1 : 0);
  };
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  const auto byGroup = [&](std::uint32_t a, std::uint32_t b) { return groupOf(a) < groupOf(b); };
  if (!std::is_sorted(order.begin(), order.end(), byGroup))
    std::stable_sort(order.begin(), order.end(), byGroup);
  std::vector<float> positions(3 * n), normals(3 * n);
  std::vector<std::uint8_t> ids(4 * n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t i = order[j];
    const bool back = groupOf(i) % 2 == 1;
    const glm::vec3 normal = back ? -eyeNormals[i] : eyeNormals[i];  // negation is exact
    for (int c = 0; c < 3; ++c) {
      positions[3 * j + c] = eyePositions[i][c];
      normals[3 * j + c] = normal[c];
    }
    const std::uint32_t id = std::uint32_t(j) + 1;
    for (int c = 0; c < 4; ++c) ids[4 * j + c] = std::uint8_t((id >> (8 * c)) & 0xFFu);
  }

  // Lit pass: the scene's lighting, the depth test off (every probe is drawn), modelview the
  // identity (eye coordinates are given).
  Gl& gl = session.gl();
  const glm::mat4 identity(1.0f);
  session.viewportAndDither();
  session.clear(scene.image.background);
  session.depthTest(false);
  session.lightModel();
  session.projection(true);
  session.lights();
  session.pointArrays(positions.data(), normals.data(), nullptr, "probe");
  for (std::size_t first = 0; first < n && session.ok();) {
    std::size_t last = first;
    while (last < n && groupOf(order[last]) == groupOf(order[first])) ++last;
    const std::uint64_t group = groupOf(order[first]);
    session.objectState(std::size_t(group / 2), group % 2 == 1);
    session.modelview(identity);
    gl.drawPoints(GLint(first), GLsizei(last - first));
    first = last;
  }
  session.finish();
  if (!session.ok()) return result;
  result.image = image::Image(width, height);
  if (std::string e = backend.readPixels(result.image.pixels.data()); !e.empty()) {
    result.error = "reading the lit pass back: " + e;
    return result;
  }
  result.colors.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float* c = result.image.at(pixels[i].x, pixels[i].y);
    result.colors[i] = {c[0], c[1], c[2], c[3]};
  }

  // Id pass: unlit, each probe's id as its colour, read back per pixel.
  session.lighting(false);
  session.clear(glm::vec4(0.0f));
  session.pointArrays(positions.data(), normals.data(), ids.data(), "probe");
  session.modelview(identity);
  gl.drawPoints(0, GLsizei(n));
  session.finish();
  if (!session.ok()) return result;
  // A float buffer holds b / 255 as GL converted the normalized byte; readPixels8 rounds it
  // back to b (any conversion error is far below half of 1/255).
  std::vector<std::uint8_t> bytes(std::size_t(width) * std::size_t(height) * 4);
  if (std::string e = backend.readPixels8(bytes.data()); !e.empty()) {
    result.error = "reading the id pass back: " + e;
    return result;
  }
  result.landedAt.assign(n, glm::ivec2(-1, -1));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* b = &bytes[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
      const std::uint32_t id = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                               std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
      if (id == 0 || id > n) continue;
      result.landedAt[order[id - 1]] = {x, y};
    }
  }
  result.landed.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    result.landed[i] = result.landedAt[i] == pixels[i] ? 1 : 0;
    result.misses += result.landed[i] ? 0 : 1;
  }
  return result;
}

ChunkedProbeResult probePointsInChunks(Backend& backend, const scene::Scene& scene,
                                       const scene::PreparedScene& prepared, std::size_t chunkCount,
                                       const ProbeChunkReader& read, const ProbeChunkWriter& write,
                                       const DrawOptions& options) {
  ChunkedProbeResult result;
  const int width = backend.width(), height = backend.height();
  DriverSession session(backend, result.trace, result.error, options);
  if (!session.begin(scene, prepared)) return result;
  Gl& gl = session.gl();
  const glm::mat4 identity(1.0f);

  // One chunk at a time: its probes, and the arrays GL draws them from (as probePoints lays
  // them out: back-facing probes with the normal negated, ids = index among all + 1).
  ProbeChunk chunk;
  std::vector<float> positions, normals;
  std::vector<std::uint8_t> ids;
  auto groupOf = [&](std::size_t i) {
    return std::uint64_t(chunk.objects[i]) * 2 + (!chunk.back.empty() && chunk.back[i] ? 1 : 0);
  };
  auto load = [&](std::size_t k, std::size_t first) {
    if (std::string e = read(k, chunk); !e.empty()) {
      result.error = e;
      return false;
    }
    result.error = checkProbes(scene, width, height, chunk.objects, chunk.positions, chunk.normals,
                               chunk.pixels, chunk.back, first);
    if (!result.error.empty()) return false;
    const std::size_t n = chunk.size();
    positions.resize(3 * n);
    normals.resize(3 * n);
    ids.resize(4 * n);
    for (std::size_t j = 0; j < n; ++j) {
      const bool back = groupOf(j) % 2 == 1;
      const glm::vec3 normal = back ? -chunk.normals[j] : chunk.normals[j];  // negation is exact
      for (int c = 0; c < 3; ++c) {
        positions[3 * j + c] = chunk.positions[j][c];
        normals[3 * j + c] = normal[c];
      }
      const std::uint32_t id = std::uint32_t(first + j) + 1;
      for (int c = 0; c < 4; ++c) ids[4 * j + c] = std::uint8_t((id >> (8 * c)) & 0xFFu);
    }
    return true;
  };

  // Id pass first: unlit, each probe's id as its colour, every chunk into the same buffer (no
  // clear between them), in the given order; then each probe's landing, read at its pixel (one
  // byte a probe is all that is kept between the passes).
  session.viewportAndDither();
  session.clear(glm::vec4(0.0f));
  session.depthTest(false);
  session.projection(true);
  session.lighting(false);
  std::size_t total = 0;
  for (std::size_t k = 0; k < chunkCount; ++k) {
    if (!load(k, total)) return result;
    session.pointArrays(positions.data(), normals.data(), ids.data(), "probe");
    session.modelview(identity);
    gl.drawPoints(0, GLsizei(chunk.size()));
    if (!session.ok()) return result;
    total += chunk.size();
  }
  session.finish();
  if (!session.ok()) return result;
  std::vector<std::uint8_t> landedAll(total), bytes;
  total = 0;
  for (std::size_t k = 0; k < chunkCount; ++k) {
    if (std::string e = read(k, chunk); !e.empty()) {
      result.error = e;
      return result;
    }
    const std::size_t n = chunk.size();
    bytes.resize(4 * n);
    // A float buffer holds b / 255 as GL converted the normalized byte; readPixels8At rounds it
    // back to b (any conversion error is far below half of 1/255).
    if (std::string e = backend.readPixels8At(reinterpret_cast<const int*>(chunk.pixels.data()), n,
                                              bytes.data());
        !e.empty()) {
      result.error = "reading the id pass back: " + e;
      return result;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const std::uint8_t* b = &bytes[4 * j];
      const std::uint32_t id = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                               std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
      landedAll[total + j] = id == std::uint32_t(total + j) + 1 ? 1 : 0;
    }
    total += n;
  }

  // Lit pass: the scene's lighting, drawn as the id pass was; each probe's colour is read where
  // the last probe drawn on its pixel left it.
  session.clear(scene.image.background);
  session.lightModel();
  session.lights();
  total = 0;
  for (std::size_t k = 0; k < chunkCount; ++k) {
    if (!load(k, total)) return result;
    const std::size_t n = chunk.size();
    session.pointArrays(positions.data(), normals.data(), nullptr, "probe");
    for (std::size_t first = 0; first < n && session.ok();) {
      std::size_t last = first;
      while (last < n && groupOf(last) == groupOf(first)) ++last;
      const std::uint64_t group = groupOf(first);
      session.objectState(std::size_t(group / 2), group % 2 == 1);
      session.modelview(identity);
      gl.drawPoints(GLint(first), GLsizei(last - first));
      first = last;
    }
    if (!session.ok()) return result;
    total += n;
  }
  session.finish();
  if (!session.ok()) return result;
  std::vector<glm::vec4> colors;
  std::vector<std::uint8_t> landed;
  total = 0;
  for (std::size_t k = 0; k < chunkCount; ++k) {
    if (std::string e = read(k, chunk); !e.empty()) {
      result.error = e;
      return result;
    }
    const std::size_t n = chunk.size();
    colors.resize(n);
    if (std::string e = backend.readPixelsAt(reinterpret_cast<const int*>(chunk.pixels.data()), n,
                                             reinterpret_cast<float*>(colors.data()));
        !e.empty()) {
      result.error = "reading the lit pass back: " + e;
      return result;
    }
    landed.assign(landedAll.begin() + std::ptrdiff_t(total),
                  landedAll.begin() + std::ptrdiff_t(total + n));
    for (std::size_t j = 0; j < n; ++j) result.misses += landed[j] ? 0 : 1;
    if (std::string e = write(k, chunk, colors, landed); !e.empty()) {
      result.error = e;
      return result;
    }
    total += n;
  }
  result.probes = total;
  return result;
}

}  // namespace lightlab::gl
