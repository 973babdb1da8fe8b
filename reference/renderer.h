// The reference renderer: the scene's meshes through transform (transform.h), clipping
// (clip.h), llvmpipe's rasterization rules (raster.h), the lighting equation (lighting.h) and
// the depth test, colours in T (float, double, long double). Coverage and depth are computed in
// float exactly as llvmpipe does them, so they are the same for every T and match GL's pixels;
// docs/rasterization.md lists every rule and the test that establishes it.
#pragma once

#include "image/image.h"
#include "reference/raster.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::reference {

// Both paths give the same bits (tests/unit/reference_fast_test.cpp), for any thread count.
enum class RenderPath {
  // reference/fast_render.h: vertices transformed and lit in structure-of-arrays batches (the
  // lighting specialized at compile time on the key), triangles binned into 64×64 tiles drawn
  // by every thread, each tile's depth and colour kept in cache until it is finished.
  Fast,
  // This file: one vertex and one pixel at a time, each thread a band of rows drawing every
  // triangle. The straightforward statement of the pipeline, kept as the fast path's check.
  Scalar,
};

// Which per-pixel buffers RenderOutput carries; the image (color, color8) always. All of them by
// default. At 4096² each 4-byte buffer is 64 MiB and colorT 256 MiB (float): a caller that needs
// only the image and the coverage keeps `object` alone.
struct RenderBuffers {
  bool colorT = true;
  bool object = true;  // covered() reads it
  bool triangle = true;
  bool frontFacing = true;
  bool depth = true;
  bool surface = true;  // eyePosition, eyeNormal (kept for Phong or keepSurface only)

  static RenderBuffers imageAndCoverage() {
    RenderBuffers b;
    b.colorT = b.triangle = b.frontFacing = b.depth = b.surface = false;
    return b;
  }
};

struct RenderOptions {
  // Rasterize in the orientation of the buffer compared with: OSMesa's window-system buffer is
  // drawn y-down (gl::Backend::yDown()), a framebuffer object y-up. Rows of the output are
  // always top first.
  bool yDown = true;
  // Quantize as llvmpipe writes an RGBA8 buffer (round(clamp(x)·255), half to even); the float
  // image then holds x/255.
  bool rgba8 = false;
  std::optional<scene::Shade> shade;  // overrides scene.render.shade
  CullMode cull = CullMode::None;     // GL's default: GL_CULL_FACE off
  bool depthTest = true;              // GL_LESS on a 24-bit buffer cleared to 1
  // Keep each pixel's interpolated eye-space position and normal (always kept for Phong), e.g.
  // to put GL probe points there.
  bool keepSurface = false;
  // Worker threads (0: one per hardware thread). Each pixel is drawn by one thread, from every
  // triangle that covers it in order (a band of rows, or a tile), so the output is
  // bit-identical for any count.
  int threads = 0;
  RenderPath path = RenderPath::Fast;
  // Fast path: the AVX2 + FMA build of its kernels where the CPU has both (false: the baseline
  // build of the same source; same bits).
  bool vectorKernels = true;
  RenderBuffers buffers;
};

template <class T>
struct ShadedColor {
  glm::vec<4, T> primary{T(0)}, secondary{T(0)};  // as the vertex program outputs them
};

// Lights one point: eye-space position, eye-space normal as GL uses it (transformed and
// rescaled/normalized per the scene), and whether the back colour of two-sided lighting is
// wanted. One per object.
template <class T>
using PointShader = std::function<ShadedColor<T>(const glm::vec<4, T>& eyePosition,
                                                 const glm::vec<3, T>& eyeNormal, bool backFace)>;
template <class T>
using ShaderFactory = std::function<PointShader<T>(std::size_t objectIndex)>;

inline constexpr std::int32_t kNoObject = -1;

template <class T>
struct FastScratch;  // reference/fast_render.cpp

// The fast path's working memory (vertex arrays, bins, tiles), kept in the output so that
// renderInto draws the next frame without allocating; a copy of the output starts without it.
template <class T>
struct RenderScratch {
  std::shared_ptr<FastScratch<T>> state;

  RenderScratch() = default;
  RenderScratch(const RenderScratch&) {}
  RenderScratch(RenderScratch&&) noexcept = default;
  RenderScratch& operator=(const RenderScratch&) { return *this; }
  RenderScratch& operator=(RenderScratch&&) noexcept = default;
  ~RenderScratch() = default;
};

template <class T>
struct RenderOutput {
  int width = 0, height = 0;
  image::Image color;                  // RGBA float, row 0 at the top; x/255 when rgba8
  image::Image8 color8;                // rgba8 only
  std::vector<glm::vec<4, T>> colorT;  // the colour before it was rounded to float / 8 bits
  // Per pixel (row 0 at the top, index y·width + x): the object and mesh triangle that wrote it
  // (kNoObject: background), its facing, and the 24-bit depth (kDepthClear where nothing).
  std::vector<std::int32_t> object;
  std::vector<std::int32_t> triangle;
  std::vector<std::uint8_t> frontFacing;
  std::vector<std::uint32_t> depth;
  // Interpolated eye-space position and (renormalized for Phong) normal, when kept.
  std::vector<glm::vec<3, T>> eyePosition, eyeNormal;
  std::size_t fragments = 0;  // fragments that passed the depth test (overdraw included)
  std::string error;          // why nothing could be rendered (e.g. the lighting refused the setup)
  RenderScratch<T> scratch;   // the fast path's, for the next renderInto

  std::size_t index(int x, int y) const {
    return std::size_t(y) * std::size_t(width) + std::size_t(x);
  }
  bool covered(int x, int y) const { return object[index(x, y)] != kNoObject; }
};

// The pipeline with a caller's lighting (tests, and the lecture's models GL lacks).
template <class T>
RenderOutput<T> renderWith(const scene::Scene& scene, const scene::PreparedScene& prepared,
                           const RenderOptions& options, const ShaderFactory<T>& shaders);

// The pipeline with the OpenGL 2.1 lighting equation (reference/lighting.h).
template <class T>
RenderOutput<T> render(const scene::Scene& scene, const scene::PreparedScene& prepared,
                       const RenderOptions& options = {});

// The same, into `out`, whose buffers are reused when they have the capacity (no allocation
// when a frame of the same size is drawn again).
template <class T>
void renderInto(const scene::Scene& scene, const scene::PreparedScene& prepared,
                const RenderOptions& options, RenderOutput<T>& out);
template <class T>
void renderWithInto(const scene::Scene& scene, const scene::PreparedScene& prepared,
                    const RenderOptions& options, const ShaderFactory<T>& shaders,
                    RenderOutput<T>& out);

// llvmpipe's RGBA8 conversion of one channel: round(clamp(x, 0, 1)·255) with the product
// rounded in T and ties to even.
template <class T>
std::uint8_t toUnorm8(T x);

}  // namespace lightlab::reference
