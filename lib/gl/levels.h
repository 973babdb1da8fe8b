// The two levels of comparison below the raster (docs/architecture.md, "Three levels of
// comparison"): (a) vertex — GL's lit vertex colours read back through feedback mode, and (b)
// equation probe — GL's lighting equation evaluated at given eye-space points, one GL_POINT per
// pixel.
//
// Both set the lighting state through the Driver's own state code (driver_session.h): the same
// glLight*/glMaterial*/glLightModel* calls, issued only where they differ from what the
// context holds, recorded in a CallTrace.
#pragma once

#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lightlab::gl {

// --- (a) Vertex level: feedback ---------------------------------------------------------

struct FeedbackVertex {
  bool present = false;  // false: clipped (GL's feedback held nothing after its pass-through)
  // Window coordinates as GL_3D_COLOR returns them: x, y in GL's convention (origin at the
  // bottom left, y up, whatever the buffer's orientation: Mesa converts OSMesa's y-down buffer
  // as height − y, and so does feedbackVertexColors under glClipControl(GL_UPPER_LEFT), the EGL
  // backend's, which gives OSMesa's floats bit for bit), z in the depth range [0, 1]. Raw floats.
  glm::vec3 window{0.0f};
  // The lit front colour as GL_3D_COLOR returns it: raw floats, clamped to [0, 1] (vertex colour
  // clamping is on by default). The primary colour only: with separate specular the secondary
  // (specular) colour is not part of feedback (Mesa's st_cb_feedback.c reads COL0).
  glm::vec4 color{0.0f};
};

struct FeedbackObject {
  std::vector<FeedbackVertex> vertices;  // one per mesh vertex, in Mesh::positions order
  std::size_t clipped = 0;               // vertices absent from the feedback
};

struct FeedbackResult {
  std::vector<FeedbackObject> objects;  // in Scene::objects order
  CallTrace trace;                      // every call, the per-vertex ones included
  std::string error;                    // GL error, bad input, or an unusable driver
  bool ok() const { return error.empty(); }
};

// Per object, per mesh vertex: GL's lit colour and window position, through GL_FEEDBACK with
// GL_3D_COLOR. Each vertex is drawn as one GL_POINT (glDrawArrays(GL_POINTS, i, 1) on the
// mesh's arrays, the object's modelview and lighting state) preceded by glPassThrough(i), so
// that a clipped vertex is recognisable (its pass-through is followed by nothing) and each
// colour is matched to its vertex. Points have no facing: the colour is the front colour, also
// under two-sided lighting. The projection is the scene's as it is (no pixels are drawn, so a
// flipY() backend is not flipped). Refuses softpipe: it crashes (segfault) in feedback mode
// with GL_3D_COLOR here (docs/llvmpipe.md). Meshes over 2^24 vertices are refused (the index must
// be exact in the float pass-through token). Draws from client arrays whatever
// options.bufferObjects says (Mesa's feedback path leaks buffer objects: levels.cpp).
FeedbackResult feedbackVertexColors(Backend& backend, const scene::Scene& scene,
                                    const scene::PreparedScene& prepared,
                                    const DrawOptions& options = {});

// --- (b) Equation probe: one GL_POINT per pixel ------------------------------------------

struct ProbeResult {
  // Per probe, in input order: the colour of its pixel after the lit pass (RGBA; an RGBA8
  // buffer reads as bytes / 255). Meaningful where landed[i] is 1.
  std::vector<glm::vec4> colors;
  // Per probe: 1 when the colour-id pass found the probe on its own pixel.
  std::vector<std::uint8_t> landed;
  // Per probe: the pixel (x, y, row 0 at the top) where the id pass found it; (-1, -1) when it
  // is nowhere (clipped, or drawn over by a later probe on the same pixel).
  std::vector<glm::ivec2> landedAt;
  std::size_t misses = 0;  // probes with landed[i] == 0
  image::Image image;      // the lit pass's whole buffer: probes over the scene's background
  CallTrace trace;         // both passes, every call
  std::string error;
  bool ok() const { return error.empty(); }
};

// GL's own lighting equation at given eye-space points (the probe level of docs/architecture.md;
// also how genuine fixed-function GL renders Phong shading). Probe i is one GL_POINT of size 1 at
// eye position eyePositions[i] with normal eyeNormals[i], lit with the state of object
// objectIndices[i] (its materials and its light subset: probes are grouped by object, one draw per
// group), drawn into the backend's buffer with the scene's projection and the depth test off; the
// colour is read back at pixels[i] ((x, y), row 0 at the top).
//
// The modelview is the identity, so GL's eye position is exactly the given floats, and so is
// its eye normal (the inverse transpose of the identity is the identity). GL_NORMALIZE is on
// when the scene says normalize: GL then normalizes the given normal itself (dot, 1/sqrt,
// multiply). GL_RESCALE_NORMAL is on when the scene says rescale, but under the identity its
// factor is exactly 1: the given normal is used as it is, so pass the normal already rescaled
// (as the reference's interpolated eye normal is).
//
// backFacing (empty: none): probe i stands for a back face of a two-sided scene. A point is lit
// with the front material, so such probes are drawn in their own group with the object's back
// material set as the front one and the normal negated — the arithmetic of GL's back colour
// (§2.14.1: back material, −n).
//
// Where it lands: points of size 1 land on pixel (floor(x), floor(y)) of their window position
// (docs/llvmpipe.md); an eye position interpolated at the pixel's centre projects within a tiny
// distance of that centre, hence onto its own pixel. This is verified, not assumed: a second
// pass draws every probe again, unlit, with its index as an RGBA8 colour (index + 1 in the
// four bytes), and the buffer read back says which probe each pixel holds; a probe found
// elsewhere or nowhere is a miss (landed, landedAt, misses).
ProbeResult probePoints(
    Backend& backend, const scene::Scene& scene, const scene::PreparedScene& prepared,
    const std::vector<std::uint32_t>& objectIndices, const std::vector<glm::vec3>& eyePositions,
    const std::vector<glm::vec3>& eyeNormals, const std::vector<glm::ivec2>& pixels,
    const std::vector<std::uint8_t>& backFacing = {}, const DrawOptions& options = {false});

// --- (b) in chunks: any number of probes in bounded memory -------------------------------

// A run of probes, as probePoints takes them (backFacing may be empty: none).
struct ProbeChunk {
  std::vector<std::uint32_t> objects;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::ivec2> pixels;
  std::vector<std::uint8_t> back;
  std::size_t size() const { return positions.size(); }
};

// Fills `chunk` with chunk `index` (0 ≤ index < chunkCount) and returns what failed, empty when
// it could; called four times per chunk (each pass draws the chunk, then reads its pixels), so
// it must give the same probes each time.
using ProbeChunkReader = std::function<std::string(std::size_t index, ProbeChunk& chunk)>;
// Takes chunk `index`'s results (colours and landings, in the chunk's order, as in
// ProbeResult), once per chunk in order; returns what failed.
using ProbeChunkWriter = std::function<std::string(std::size_t index, const ProbeChunk& chunk,
                                                   const std::vector<glm::vec4>& colors,
                                                   const std::vector<std::uint8_t>& landed)>;

struct ChunkedProbeResult {
  std::size_t probes = 0, misses = 0;
  CallTrace trace;  // both passes, every call
  std::string error;
  bool ok() const { return error.empty(); }
};

// probePoints over the concatenation of `chunkCount` chunks, holding one chunk at a time (and
// one byte a probe) instead of every probe and the buffer read back: each chunk's runs of equal
// (object, facing) are drawn in the order given, into one buffer that no chunk clears, so every
// pixel ends as the last probe drawn on it left it, as in one draw; the id pass comes first,
// and each pass reads only its probes' pixels (Backend::readPixelsAt). No `image` is made. Colours
// and landings are therefore those probePoints gives for the concatenation when it is ordered by
// (object, facing) — probePoints' own draw order (it stable-sorts) — whatever the chunk sizes. Ids
// are the index among all probes + 1 (at most 2^32 - 2 probes in all).
ChunkedProbeResult probePointsInChunks(Backend& backend, const scene::Scene& scene,
                                       const scene::PreparedScene& prepared, std::size_t chunkCount,
                                       const ProbeChunkReader& read, const ProbeChunkWriter& write,
                                       const DrawOptions& options = {false});

}  // namespace lightlab::gl
