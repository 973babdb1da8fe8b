// The fast path's inner loops (reference/fast_render.h): vertex transform, the lighting equation
// over structure-of-arrays batches, triangle setup and the pixels of one tile. They are compiled
// twice from fast_kernels.inl: for AVX2 + FMA (fast_kernels_avx2.cpp) and for baseline x86-64
// (fast_kernels_generic.cpp); Kernels<T> picks one at run time. Both evaluate the scalar path's
// operations in its order, lane by lane (IEEE + − × ÷ √ and fused multiply-add are exactly
// rounded, so 8 lanes give the bits of 8 scalar evaluations): same bits, different speed.
//
// Only plain data crosses this interface (no glm, no std::function), so that the AVX2 build
// instantiates nothing the rest of the program could link to.
#pragma once

#include "reference/raster.h"

#include <cstddef>
#include <cstdint>

namespace lightlab::reference::fast {

inline constexpr int kTileSize = 64;  // pixels per tile side, as llvmpipe's tiles
inline constexpr int kTilePixels = kTileSize * kTileSize;
inline constexpr int kBlock = 64;  // vertices (or Phong pixels) per batch, a multiple of 8

// One object's vertex transform: the float matrices GL received, column-major (m[c·4 + r]),
// and the normal transform in T (transform.h).
template <class T>
struct VertexStage {
  float clipFromObject[16];
  float eyeFromObject[16];
  T normalInverse[9];  // column-major upper 3×3 inverse: normal'_c = dot3(normal, column c)
  T rescale;
  int normalMode;  // 0 none, 1 rescale, 2 normalize (scene::NormalMode order)
  float viewportScale[3], viewportTranslate[3];
};

// What the rasterizer needs of a vertex, 32 bytes.
struct WindowPoint {
  float x, y, z, invW;   // toWindow
  std::int32_t sx, sy;   // snap(x), snap(y): 24.8 fixed point
  std::uint32_t mask;    // clipMask
  std::uint32_t unused;  // padding
};

// A block of at most kBlock vertices in structure-of-arrays form, in T: the eye-space position
// (x, y, z, w) and the normal as GL's lighting sees it. Lanes past `count` are zero.
template <class T>
struct EyeBlock {
  alignas(64) T px[kBlock], py[kBlock], pz[kBlock], pw[kBlock];
  alignas(64) T nx[kBlock], ny[kBlock], nz[kBlock];
  int count = 0;
};

// Transforms vertices [0, count) of one object (count ≤ kBlock): window points, and the eye
// position and normal into `eye`.
template <class T>
using TransformFn = void (*)(const VertexStage<T>& stage, const float* positions,
                             const float* normals, int count, WindowPoint* window,
                             EyeBlock<T>& eye);

// The lighting equation of one object compiled for batches: Lighting<float>'s constants,
// flattened (fast_lighting.h builds it; the kernel for each light is chosen by its kind).
struct BatchLight {
  int kind;  // LightKind
  float position[3], direction[3], halfInfinite[3], spotDirection[3], k[3];
  float cosCutoff, spotExponent, directionalSpot;
  struct Products {
    float ambient[3], diffuse[3], specular[3];
  } side[2];  // light × material, front and back
};
struct BatchSide {
  float sceneColor[3];
  float alpha;
  float shininess;
};
struct BatchEquation {
  int count = 0;
  BatchLight lights[8];
  BatchSide sides[2];
  bool localViewer = false;  // key.localViewer && key.specular (the viewer only moves ĥ)
  bool specular = false;
  bool separateSpecular = false;
  bool twoSide = false;
};

// Lights eye.count points (the back colour of two-sided lighting when backFace): writes, per
// point i, out[i·stride + 0…3] the clamped primary colour and, with separate specular,
// out[i·stride + 4…7] the secondary colour. Bit-identical to Lighting<float>::shade.
using LightFn = void (*)(const BatchEquation& equation, const EyeBlock<float>& eye, bool backFace,
                         float* out, int stride);

// Everything the rasterizer needs of one vertex of a triangle.
template <class T>
struct VertexRef {
  const WindowPoint* window;
  const T* colour;   // side 0: primary rgba, then secondary rgba (separate specular)
  const T* surface;  // eye position xyz, then eye normal xyz (keepSurface), else null
};

template <class T>
struct TriangleRef {
  VertexRef<T> v[3];
  const T* provoking;  // flat shading: the mesh triangle's last vertex's colour, side 0
  std::int32_t object, meshTriangle;
};

struct RasterConfig {
  bool yDown = true, depthTest = true, twoSide = false, separate = false, keepSurface = false;
  bool flat = false, smooth = true;  // flat: the provoking colour; smooth: interpolated colours
  CullMode cull = CullMode::None;
  int colourSideStride = 4;  // T values between a vertex's side-0 and side-1 colours
  bool writeTriangle = true, writeFacing = true;  // per-pixel buffers someone reads
};

// One tile's pixels while its triangles are drawn (buffer orientation, row-major, kTileSize
// wide). surface: position xyz, normal xyz per pixel, when kept.
template <class T>
struct Tile {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the pixels [x0, x1) × [y0, y1) of the buffer
  // Rows [dirtyBegin, dirtyEnd) (of the tile) may hold fragments: what the next clear clears.
  int dirtyBegin = 0, dirtyEnd = kTileSize;
  alignas(64) std::uint32_t depth[kTilePixels];
  alignas(64) std::int32_t object[kTilePixels];
  alignas(64) std::int32_t triangle[kTilePixels];
  alignas(64) std::uint8_t frontFacing[kTilePixels];
  alignas(64) T colour[kTilePixels * 4];
  T* surface = nullptr;  // kTilePixels · 6, or null
};

// Sets up `count` (at most kRasterBatch) triangles (llvmpipe's snapping, facing, culling, edges,
// planes) and draws their pixels inside the tile, in their order; returns the fragments that
// passed the depth test.
inline constexpr int kRasterBatch = 8;
template <class T>
using RasterFn = std::size_t (*)(const RasterConfig& config, const TriangleRef<T>* triangles,
                                 int count, Tile<T>& tile);

// Where a finished tile goes: the image (always), and each per-pixel buffer that is non-null.
template <class T>
struct TileOutput {
  int width = 0, height = 0;
  bool yDown = true, rgba8 = false;
  float* color = nullptr;          // RGBA float, row 0 at the top
  std::uint8_t* color8 = nullptr;  // rgba8
  T* colorT = nullptr;             // 4 per pixel
  std::int32_t* object = nullptr;
  std::int32_t* triangle = nullptr;
  std::uint8_t* frontFacing = nullptr;
  std::uint32_t* depth = nullptr;
  T* eyePosition = nullptr;  // 3 per pixel
  T* eyeNormal = nullptr;
};
template <class T>
using WriteTileFn = void (*)(const Tile<T>& tile, const TileOutput<T>& out);

// bin's decisions (fast_render.cpp tilesOf) for up to 8 consecutive triangles of one object,
// side by side, one lane each: index[3·l + k] (vertex k of triangle l, of the object's index
// buffer) plus vertexBase is the triangle's global vertex. A lane is `simple` when none of its
// vertices lies outside a clip plane and its box is under 2^15 subpixels (128 pixels) a side,
// so that the fixed-point area fits 32 bits; bin does the others (clipping, huge triangles) the
// scalar way, in their turn. Of the simple lanes, `keep` are the drawn ones (non-zero area, not
// culled, a box inside the framebuffer), with their tile range and global vertices.
struct BinParams {
  bool yDown = true;
  CullMode cull = CullMode::None;
  int width = 0, height = 0;
};
struct BinLanes {
  alignas(32) std::uint32_t vertex[3][8];
  alignas(32) std::int32_t tx0[8], ty0[8], tx1[8], ty1[8];
  unsigned simple = 0, keep = 0;
};
using BinFn = void (*)(const BinParams& params, const WindowPoint* window,
                       const std::uint32_t* index, std::uint32_t vertexBase, int count,
                       BinLanes& out);

template <class T>
struct Kernels {
  TransformFn<T> transform = nullptr;
  RasterFn<T> (*rasterFor)(const RasterConfig& config) = nullptr;  // the frame's rasterizer
  WriteTileFn<T> writeTile = nullptr;
  LightFn light = nullptr;  // float only (T = float), else null
  BinFn bin = nullptr;
  bool vectorized = false;  // the AVX2 + FMA build
};

// The AVX2 + FMA kernels when `vectorize` and the CPU has both, else the baseline build.
template <class T>
Kernels<T> kernels(bool vectorize);

// Whether this CPU runs the AVX2 + FMA kernels.
bool cpuHasVectorKernels();

// The two builds (fast_kernels_avx2.cpp, fast_kernels_generic.cpp).
namespace avx2 {
template <class T>
Kernels<T> kernels();
}
namespace generic {
template <class T>
Kernels<T> kernels();
}

}  // namespace lightlab::reference::fast
