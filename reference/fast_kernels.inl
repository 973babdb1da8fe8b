// The fast path's kernels (fast_kernels.h), included by fast_kernels_avx2.cpp (under
// `#pragma GCC target("avx2,fma")`) and fast_kernels_generic.cpp, each defining LIGHTLAB_FAST_ISA
// (the namespace of its build). Every operation is the scalar path's, in its order: the
// comments name the function of transform.h or raster.h each block mirrors, and the lighting is
// equation.h's own code on 8 lanes.
// Nothing here calls glm or a standard template (see fast_kernels.h); the 8-lane type is GCC's
// vector extension, which the baseline build lowers to SSE2.

#ifndef LIGHTLAB_FAST_ISA
#error "define LIGHTLAB_FAST_ISA (the namespace of this build) before including fast_kernels.inl"
#endif

// First included here, under the AVX2 build's target pragma (see equation.h): its templates,
// instantiated on this build's F8Ops, carry this build's instructions.
#include "reference/equation.h"

namespace lightlab::reference::fast::LIGHTLAB_FAST_ISA {
namespace {

#define LL_INLINE inline __attribute__((always_inline))
#define LL_INLINE_LAMBDA __attribute__((always_inline))

using F8 = float __attribute__((vector_size(32)));
using I8 = std::int32_t __attribute__((vector_size(32)));
using U8 = std::uint32_t __attribute__((vector_size(32)));

LL_INLINE F8 splat(float x) { return F8{x, x, x, x, x, x, x, x}; }
LL_INLINE F8 load8(const float* p) {
  F8 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
LL_INLINE void store8(float* p, const F8& v) { __builtin_memcpy(p, &v, sizeof v); }
// p[0…3] in lanes 0…3, zeros above. Not a 32-byte zero store then a 16-byte memcpy over it: the
// 32-byte reload of that stack slot cannot be forwarded from the two stores and stalled (17 % of
// rasterTriangle's samples, perf annotate, watt-kd-ks 1024²).
LL_INLINE F8 load4(const float* p) {
#if LIGHTLAB_FAST_AVX2
  return _mm256_zextps128_ps256(_mm_loadu_ps(p));
#else
  return F8{p[0], p[1], p[2], p[3], 0.0f, 0.0f, 0.0f, 0.0f};
#endif
}

LL_INLINE F8 sqrt8(const F8& x) {  // IEEE square root, lane by lane
#if LIGHTLAB_FAST_AVX2
  return _mm256_sqrt_ps(x);
#else
  F8 r{};
  for (int l = 0; l < 8; ++l) r[l] = __builtin_sqrtf(x[l]);
  return r;
#endif
}
LL_INLINE F8 fma8(const F8& a, const F8& b, const F8& c) {  // llvmpipe's fmuladd, fused (std::fma)
#if LIGHTLAB_FAST_AVX2
  return _mm256_fmadd_ps(a, b, c);
#else
  F8 r{};
  for (int l = 0; l < 8; ++l) r[l] = __builtin_fmaf(a[l], b[l], c[l]);
  return r;
#endif
}
LL_INLINE F8 maxZero8(const F8& x) {  // ScalarOps::maxZero: x > 0 ? x : 0 (−0 and NaN give +0)
  const F8 zero{};
  return x > zero ? x : zero;
}
LL_INLINE F8 clampUnit8(const F8& x) {  // ScalarOps::clampUnit: x > 0 ? (x < 1 ? x : 1) : 0
  const F8 zero{}, one = splat(1.0f);
  return x > zero ? (x < one ? x : one) : zero;
}
// dotGpu: ((z·z' + y·y') + x·x').
LL_INLINE F8 dot8(const F8& ax, const F8& ay, const F8& az, const F8& bx, const F8& by,
                  const F8& bz) {
  return (az * bz + ay * by) + ax * bx;
}

// ScalarOps<float>::pow per lane where `active`: y = 0 gives 1 (0⁰ = 1), else glibc's powf, the
// function the scalar path calls. Inactive lanes give 0.
LL_INLINE F8 powWhere(const I8& active, const F8& x, float y, int lanes) {
  F8 r{};
  for (int l = 0; l < lanes; ++l)
    if (active[l]) r[l] = y == 0.0f ? 1.0f : __builtin_powf(x[l], y);
  return r;
}

// One bit per lane whose mask is set (lane 0 the lowest).
LL_INLINE unsigned movemask8(const I8& m) {
#if LIGHTLAB_FAST_AVX2
  return unsigned(_mm256_movemask_ps(reinterpret_cast<__m256>(m)));
#else
  // Through an array, not m[l]: GCC 12 with -fsanitize=undefined miscompiles a variable index
  // into a vector here (it warns "'l' may be used uninitialized", and the mask came out wrong:
  // FastPath.SameBitsForAnyThreadCountAndEitherKernelBuild failed in the sanitized build only).
  std::int32_t lanes[8];
  __builtin_memcpy(lanes, &m, sizeof lanes);
  unsigned bits = 0;
  for (int l = 0; l < 8; ++l) bits |= (lanes[l] != 0 ? 1u : 0u) << l;
  return bits;
#endif
}
// Bit l set when lane l is negative (its sign bit).
LL_INLINE unsigned signs8(const I8& v) {
#if LIGHTLAB_FAST_AVX2
  return unsigned(_mm256_movemask_ps(reinterpret_cast<__m256>(v)));
#else
  std::int32_t lanes[8];  // through an array, as movemask8
  __builtin_memcpy(lanes, &v, sizeof lanes);
  unsigned bits = 0;
  for (int l = 0; l < 8; ++l) bits |= (lanes[l] < 0 ? 1u : 0u) << l;
  return bits;
#endif
}

// snap (raster.cpp): (x − 0.5)·256 in float, then lrintf, which is cvtss2si to 64 bits, cut to
// 32. cvtps2dq gives the same for every |value| < 2³¹ and 0x80000000 otherwise; those lanes
// are redone as lrintf does them.
LL_INLINE std::int32_t snapScalar(float scaled) {
  return static_cast<std::int32_t>(_mm_cvtss_si64(_mm_set_ss(scaled)));
}
LL_INLINE void snap8(const F8& window, std::int32_t* out, int lanes) {
  const F8 scaled = (window - splat(0.5f)) * splat(kSubpixelOne);
#if LIGHTLAB_FAST_AVX2
  I8 r = reinterpret_cast<I8>(_mm256_cvtps_epi32(scaled));
  for (int l = 0; l < lanes; ++l)
    out[l] = r[l] == std::int32_t(0x80000000u) ? snapScalar(scaled[l]) : r[l];
#else
  for (int l = 0; l < lanes; ++l) out[l] = snapScalar(scaled[l]);
#endif
}

// ---------------------------------------------------------------------------------------------
// Vertex transform (transform.h, raster.cpp toWindow, clip.cpp clipMask), T = float.

// transformColumns: ((x·c0 + y·c1) + z·c2) + c3, component r, m column-major.
LL_INLINE F8 column8(const float* m, int r, const F8& x, const F8& y, const F8& z) {
  return ((x * splat(m[r]) + y * splat(m[4 + r])) + z * splat(m[8 + r])) + splat(m[12 + r]);
}

void transformFloat(const VertexStage<float>& stage, const float* positions, const float* normals,
                    int count, WindowPoint* window, EyeBlock<float>& eye) {
  eye.count = count;
  for (int b = 0; b < kBlock; b += 8) {
    const int lanes = count - b < 8 ? (count - b > 0 ? count - b : 0) : 8;
    F8 x{}, y{}, z{}, nx{}, ny{}, nz{};
    for (int l = 0; l < lanes; ++l) {
      const float* p = positions + 3 * (b + l);
      const float* n = normals + 3 * (b + l);
      x[l] = p[0];
      y[l] = p[1];
      z[l] = p[2];
      nx[l] = n[0];
      ny[l] = n[1];
      nz[l] = n[2];
    }
    if (lanes > 0) {
      // clipPosition, toWindow: invW = 1/w, fma(x·invW, scale, translate).
      const float* c = stage.clipFromObject;
      const F8 cx = column8(c, 0, x, y, z), cy = column8(c, 1, x, y, z);
      const F8 cz = column8(c, 2, x, y, z), cw = column8(c, 3, x, y, z);
      const F8 invW = splat(1.0f) / cw;
      const float* s = stage.viewportScale;
      const float* t = stage.viewportTranslate;
      const F8 wx = fma8(cx * invW, splat(s[0]), splat(t[0]));
      const F8 wy = fma8(cy * invW, splat(s[1]), splat(t[1]));
      const F8 wz = fma8(cz * invW, splat(s[2]), splat(t[2]));
      // clipMask: x > w, 0 > x + w, y > w, 0 > y + w, 0 > z + w, z > w.
      const F8 zero{};
      const U8 mask =
          (reinterpret_cast<U8>(cx > cw) & 1u) | (reinterpret_cast<U8>(zero > cx + cw) & 2u) |
          (reinterpret_cast<U8>(cy > cw) & 4u) | (reinterpret_cast<U8>(zero > cy + cw) & 8u) |
          (reinterpret_cast<U8>(zero > cz + cw) & 16u) | (reinterpret_cast<U8>(cz > cw) & 32u);
      std::int32_t sx[8], sy[8];
      snap8(wx, sx, lanes);
      snap8(wy, sy, lanes);
      for (int l = 0; l < lanes; ++l) {
        WindowPoint& w = window[b + l];
        w.x = wx[l];
        w.y = wy[l];
        w.z = wz[l];
        w.invW = invW[l];
        w.sx = sx[l];
        w.sy = sy[l];
        w.mask = mask[l];
        w.unused = 0;
      }
    }
    // eyePosition<float>: the same column chain with the modelview.
    const float* e = stage.eyeFromObject;
    store8(eye.px + b, column8(e, 0, x, y, z));
    store8(eye.py + b, column8(e, 1, x, y, z));
    store8(eye.pz + b, column8(e, 2, x, y, z));
    store8(eye.pw + b, column8(e, 3, x, y, z));
    // eyeNormal: component c = dot3(n, column c of the inverse) = ((z·z' + y·y') + x·x'), then
    // GL_NORMALIZE (v·(1/sqrt(v·v))) or GL_RESCALE_NORMAL (v·f).
    const float* inv = stage.normalInverse;
    F8 ex = dot8(nx, ny, nz, splat(inv[0]), splat(inv[1]), splat(inv[2]));
    F8 ey = dot8(nx, ny, nz, splat(inv[3]), splat(inv[4]), splat(inv[5]));
    F8 ez = dot8(nx, ny, nz, splat(inv[6]), splat(inv[7]), splat(inv[8]));
    if (stage.normalMode == 2) {
      const F8 inverseLength = splat(1.0f) / sqrt8(dot8(ex, ey, ez, ex, ey, ez));
      ex = ex * inverseLength;
      ey = ey * inverseLength;
      ez = ez * inverseLength;
    } else if (stage.normalMode == 1) {
      const F8 f = splat(stage.rescale);
      ex = ex * f;
      ey = ey * f;
      ez = ez * f;
    }
    store8(eye.nx + b, ex);
    store8(eye.ny + b, ey);
    store8(eye.nz + b, ez);
  }
}

// ---------------------------------------------------------------------------------------------
// The lighting equation (equation.h) over 8 lanes: Lighting<float>::kernel and ::shade.

struct V8 {  // a 3-vector, 8 lanes
  F8 x, y, z;
};

// equation.h's arithmetic, lane by lane: every operation is the scalar one (GlmOps<float>), the
// two selections of a pow are lane masks, and powf runs only in the lanes they keep.
struct F8Ops {
  using S = F8;
  using V = V8;
  int lanes;  // lanes in use: pow runs on these only

  LL_INLINE static F8 one() { return splat(1.0f); }
  LL_INLINE static F8 zero() { return F8{}; }
  LL_INLINE static V8 vec(const float (&c)[3]) { return V8{splat(c[0]), splat(c[1]), splat(c[2])}; }
  LL_INLINE static F8 scalar(float c) { return splat(c); }
  LL_INLINE static F8 dot(const V8& a, const V8& b) { return dot8(a.x, a.y, a.z, b.x, b.y, b.z); }
  LL_INLINE static V8 sub(const V8& a, const V8& b) { return V8{a.x - b.x, a.y - b.y, a.z - b.z}; }
  LL_INLINE static V8 neg(const V8& a) { return V8{-a.x, -a.y, -a.z}; }
  LL_INLINE static V8 scale(const V8& v, const F8& s) { return V8{v.x * s, v.y * s, v.z * s}; }
  LL_INLINE static V8 plusZ(const V8& v) {
    const F8 zero{};
    return V8{v.x + zero, v.y + zero, v.z + splat(1.0f)};
  }
  LL_INLINE static F8 sqrt(const F8& x) { return sqrt8(x); }
  LL_INLINE static F8 rsqrt(const F8& x) { return splat(1.0f) / sqrt8(x); }
  LL_INLINE static V8 normalize(const V8& v) { return scale(v, rsqrt(dot(v, v))); }
  LL_INLINE static V8 dehomogenize(const V8& p, const F8& w) {
    const I8 homogeneous = w != splat(1.0f);
    const F8 wInv = splat(1.0f) / w;
    return V8{homogeneous ? p.x * wInv : p.x, homogeneous ? p.y * wInv : p.y,
              homogeneous ? p.z * wInv : p.z};
  }
  // A product splatted channel by channel, each next to its use: col0 may alias the light (GCC
  // gives F8 float's alias set), so splatting all three first would load them apart.
  LL_INLINE static void mad(V8& c, const F8& f, const float (&p)[3]) {
    c.x = f * splat(p[0]) + c.x;
    c.y = f * splat(p[1]) + c.y;
    c.z = f * splat(p[2]) + c.z;
  }
  LL_INLINE static void add(V8& c, const float (&p)[3]) {
    c.x = splat(p[0]) + c.x;
    c.y = splat(p[1]) + c.y;
    c.z = splat(p[2]) + c.z;
  }
  LL_INLINE static F8 maxZero(const F8& x) { return maxZero8(x); }
  LL_INLINE static F8 clampUnit(const F8& x) { return clampUnit8(x); }
  LL_INLINE F8 powIfPositive(const F8& x, const F8& base, float e) const {
    return powWhere(x > F8{}, base, e, lanes);
  }
  LL_INLINE F8 powIfAtLeast(const F8& x, const F8& c, const F8& base, float e) const {
    return powWhere(x >= c, base, e, lanes);
  }
};

struct Lanes : equation::Point<F8Ops> {
  int lanes;
};

// Lighting<float>::kernel<K, LocalViewer, Specular> on 8 lanes; `spec` is col0 or col1.
template <LightKind K, bool LocalViewer, bool Specular>
void lightKernel(const BatchLight& light, const BatchSide& side, int s, const Lanes& v, V8& col0,
                 V8& spec) {
  equation::lightTerm(F8Ops{v.lanes}, equation::FixedKind<K>{},
                      equation::FixedSwitches<LocalViewer, Specular>{}, equation::GlLaws{}, light,
                      s, v, side.shininess, col0, spec);
}

using LightKernel = void (*)(const BatchLight&, const BatchSide&, int, const Lanes&, V8&, V8&);

template <LightKind K>
LightKernel pickFlags(bool localViewer, bool specular) {
  if (!specular) return &lightKernel<K, false, false>;
  return localViewer ? &lightKernel<K, true, true> : &lightKernel<K, false, true>;
}

LightKernel pickKernel(int kind, bool localViewer, bool specular) {
  switch (static_cast<LightKind>(kind)) {
    case LightKind::Directional:
      return pickFlags<LightKind::Directional>(localViewer, specular);
    case LightKind::DirectionalSpot:
      return pickFlags<LightKind::DirectionalSpot>(localViewer, specular);
    case LightKind::Positional:
      return pickFlags<LightKind::Positional>(localViewer, specular);
    case LightKind::PositionalAttenuated:
      return pickFlags<LightKind::PositionalAttenuated>(localViewer, specular);
    case LightKind::PositionalSpot:
      return pickFlags<LightKind::PositionalSpot>(localViewer, specular);
    case LightKind::PositionalSpotAttenuated:
      return pickFlags<LightKind::PositionalSpotAttenuated>(localViewer, specular);
  }
  return &lightKernel<LightKind::Directional, false, false>;
}

// Lighting<float>::shade over a block: the point (side, dehomogenized V, ±n, normalize(V)), the
// kernels light by light, the clamp, alpha and secondary.
void lightBlock(const BatchEquation& eq, const EyeBlock<float>& eye, bool backFace, float* out,
                int stride) {
  const int s = eq.twoSide && backFace ? 1 : 0;
  const BatchSide& side = eq.sides[s];
  LightKernel kernels[8];
  for (int i = 0; i < eq.count; ++i)
    kernels[i] = pickKernel(eq.lights[i].kind, eq.localViewer, eq.specular);
  for (int b = 0; b < eye.count; b += 8) {
    const F8Ops ops{eye.count - b < 8 ? eye.count - b : 8};
    const V8 position{load8(eye.px + b), load8(eye.py + b), load8(eye.pz + b)};
    const V8 normal{load8(eye.nx + b), load8(eye.ny + b), load8(eye.nz + b)};
    Lanes v = equation::point<F8Ops, Lanes>(ops, position, load8(eye.pw + b), normal, s == 1,
                                            eq.localViewer);
    v.lanes = ops.lanes;
    const equation::Sums<F8Ops> sums =
        equation::sum(ops, ops.vec(side.sceneColor), eq.separateSpecular, eq.count,
                      [&](int i, V8& col0, V8& spec)
                          LL_INLINE_LAMBDA { kernels[i](eq.lights[i], side, s, v, col0, spec); });
    const V8 primary = equation::clamp(ops, sums.col0);
    const V8 secondary = equation::clamp(ops, sums.col1);
    F8 r[4], g[4];  // as arrays: GCC writes the lanes out as it did before the equation moved
    r[0] = primary.x;
    r[1] = primary.y;
    r[2] = primary.z;
    g[0] = secondary.x;
    g[1] = secondary.y;
    g[2] = secondary.z;
    for (int l = 0; l < v.lanes; ++l) {
      float* o = out + std::ptrdiff_t(b + l) * stride;
      o[0] = r[0][l];
      o[1] = r[1][l];
      o[2] = r[2][l];
      o[3] = side.alpha;
      if (eq.separateSpecular) {
        o[4] = g[0][l];
        o[5] = g[1][l];
        o[6] = g[2][l];
        o[7] = 1.0f;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Triangle setup and the pixels of one tile (raster.h/.cpp, renderer.cpp Rasterizer::triangle).

template <class T>
LL_INLINE T fmaT(T a, T b, T c) {  // fusedMultiplyAdd (raster.h)
  if constexpr (sizeof(T) == sizeof(float)) {
    return __builtin_fmaf(a, b, c);
  } else if constexpr (sizeof(T) == sizeof(double)) {
    return __builtin_fma(a, b, c);
  } else {
    return a * b + c;  // long double: x87 has no fused operation
  }
}
template <class T>
LL_INLINE T sqrtT(T x) {
  if constexpr (sizeof(T) == sizeof(float)) {
    return __builtin_sqrtf(x);
  } else if constexpr (sizeof(T) == sizeof(double)) {
    return __builtin_sqrt(x);
  } else {
    return __builtin_sqrtl(x);
  }
}

// depthToUnorm24: clamp to [0, 1] (std::clamp: NaN stays NaN), ·(2²⁴ − 1) rounded, lrintf
// (cvtss2si to 64 bits), cut to 32.
// The clamp as maxss(0, minss(1, z)): minss(a, b) = a < b ? a : b and maxss(a, b) = a > b ? a : b
// return b when unordered, so NaN and −0 pass as std::clamp passes them (z < 0 implies
// min(1, z) = z). GCC compiled the ternaries to two compare-and-branch pairs (3.4 % of the
// samples of Reference/watt-kd-ks/1024).
LL_INLINE std::uint32_t depth24(float z) {
  const __m128 clamped = _mm_max_ss(_mm_setzero_ps(), _mm_min_ss(_mm_set_ss(1.0f), _mm_set_ss(z)));
  const __m128 scaled = _mm_mul_ss(clamped, _mm_set_ss(16777215.0f));
  return static_cast<std::uint32_t>(_mm_cvtss_si64(scaled));
}

// toUnorm8: clamp (NaN and −0 to 0), ·255 rounded in T, nearbyint (ties to even).
template <class T>
LL_INLINE std::uint8_t unorm8(T x) {
  const T clamped = x > T(0) ? (x < T(1) ? x : T(1)) : T(0);
  const T scaled = clamped * T(255);
  if constexpr (sizeof(T) == sizeof(float)) {
    return static_cast<std::uint8_t>(_mm_cvtss_si32(_mm_set_ss(scaled)));
  } else if constexpr (sizeof(T) == sizeof(double)) {
    return static_cast<std::uint8_t>(_mm_cvtsd_si32(_mm_set_sd(scaled)));
  } else {
    return static_cast<std::uint8_t>(__builtin_nearbyintl(scaled));
  }
}

// PlaneSetup / makePlane / Plane::at in T.
template <class T>
struct Setup {
  T x0Center, y0Center, dx01Ooa, dy01Ooa, dx20Ooa, dy20Ooa;
};
template <class T>
struct PlaneT {
  T a0, dadx, dady;
  LL_INLINE T at(T px, T py) const { return fmaT(dady, py, fmaT(dadx, px, a0)); }
};
template <class T>
LL_INLINE Setup<T> planeSetup(const WindowPoint& v0, const WindowPoint& v1, const WindowPoint& v2) {
  const T half = T(0.5);
  Setup<T> s;
  s.x0Center = T(v0.x) - half;
  s.y0Center = T(v0.y) - half;
  const T dx01 = T(v0.x) - T(v1.x), dy01 = T(v0.y) - T(v1.y);
  const T dx20 = T(v2.x) - T(v0.x), dy20 = T(v2.y) - T(v0.y);
  const T e = dx01 * dy20;
  const T f = dy01 * dx20;
  const T ooa = T(1) / (e - f);
  s.dx01Ooa = dx01 * ooa;
  s.dy01Ooa = dy01 * ooa;
  s.dx20Ooa = dx20 * ooa;
  s.dy20Ooa = dy20 * ooa;
  return s;
}
template <class T>
LL_INLINE PlaneT<T> plane(const Setup<T>& s, T a0, T a1, T a2) {
  const T da01 = a0 - a1;
  const T da20 = a2 - a0;
  PlaneT<T> p;
  p.dadx = da01 * s.dy20Ooa - da20 * s.dy01Ooa;
  p.dady = da20 * s.dx01Ooa - da01 * s.dx20Ooa;
  p.a0 = a0 - (p.dadx * s.x0Center + p.dady * s.y0Center);
  return p;
}

// A triangle's planes (Rasterizer::triangle): depth in float, 1/w and the attributes in T.
template <class T>
struct Planes {
  PlaneT<float> z;
  PlaneT<T> w;
  F8 c0, cdx, cdy;     // T = float: the colour planes side by side (primary rgba, secondary rgba)
  PlaneT<T> color[8];  // other T
  PlaneT<T> surface[6];
  T flat[4];
};

// The covered pixels of `rows` rows from (bx0, by0): bit j of coverage[y] is pixel
// (bx0 + j, by0 + y). Depth test, then what the fragment writes, shading known at compile time:
// Mode 0 flat, 1 smooth, 2 none (Phong: lit after the tile's triangles).
template <class T, int Mode, bool Separate, bool UnitW, bool KeepSurface>
LL_INLINE std::size_t shadePixels(const RasterConfig& cfg, const Planes<T>& p,
                                  const std::uint64_t* coverage, int rows, int bx0, int by0,
                                  Tile<T>& tile, std::int32_t object, std::int32_t meshTriangle,
                                  bool front) {
  std::size_t fragments = 0;
  const bool depthTest = cfg.depthTest, writeTriangle = cfg.writeTriangle;
  const bool writeFacing = cfg.writeFacing;
  const std::uint8_t facing = front ? 1 : 0;
  constexpr bool kNeedW = (Mode == 1 || KeepSurface) && !UnitW;
  for (int y = 0; y < rows; ++y) {
    std::uint64_t bits = coverage[y];
    if (bits == 0) continue;
    const int py = by0 + y;
    const float pyF = float(py);
    const T pyT = T(py);
    const int rowBase = (py - tile.y0) * kTileSize - tile.x0;
    do {
      const int px = bx0 + __builtin_ctzll(bits);
      bits &= bits - 1;
      const int ti = rowBase + px;
      const std::uint32_t z = depth24(p.z.at(float(px), pyF));
      if (depthTest) {
        if (!(z < tile.depth[ti])) continue;  // GL_LESS
        tile.depth[ti] = z;
      }
      ++fragments;
      tile.object[ti] = object;
      if (writeTriangle) tile.triangle[ti] = meshTriangle;
      if (writeFacing) tile.frontFacing[ti] = facing;
      const T pxT = T(px);
      T oneOverW = T(1);
      if constexpr (kNeedW) oneOverW = T(1) / p.w.at(pxT, pyT);
      T* out = tile.colour + std::ptrdiff_t(ti) * 4;
      if constexpr (Mode == 0) {
        for (int k = 0; k < 4; ++k) out[k] = p.flat[k];
      } else if constexpr (Mode == 1) {
        T c[8];
        if constexpr (sizeof(T) == sizeof(float)) {
          // Plane::at per lane, times 1/w (exactly 1 when UnitW).
          F8 v = fma8(p.cdy, splat(pyT), fma8(p.cdx, splat(pxT), p.c0));
          if constexpr (!UnitW) v = v * splat(oneOverW);
          store8(c, v);
        } else {
          for (int k = 0; k < (Separate ? 8 : 4); ++k) c[k] = p.color[k].at(pxT, pyT) * oneOverW;
        }
        if constexpr (Separate) {  // fragmentColor: primary + secondary rgb, primary alpha
          out[0] = c[0] + c[4];
          out[1] = c[1] + c[5];
          out[2] = c[2] + c[6];
          out[3] = c[3];
        } else {
          for (int k = 0; k < 4; ++k) out[k] = c[k];
        }
      }
      if constexpr (KeepSurface) {
        T q[6];
        for (int k = 0; k < 6; ++k) q[k] = p.surface[k].at(pxT, pyT) * oneOverW;
        // normalizeVector: v·(1/sqrt(dot3(v, v))), dot3 ((z·z + y·y) + x·x).
        const T inverseLength = T(1) / sqrtT((q[5] * q[5] + q[4] * q[4]) + q[3] * q[3]);
        T* o = tile.surface + std::ptrdiff_t(ti) * 6;
        o[0] = q[0];
        o[1] = q[1];
        o[2] = q[2];
        o[3] = q[3] * inverseLength;
        o[4] = q[4] * inverseLength;
        o[5] = q[5] * inverseLength;
      }
    } while (bits != 0);
  }
  return fragments;
}

// Coverage of a narrow box (every E over it, the last 8-pixel group included, within ±2²⁹):
// 8 pixels at a time in 32 bits, a row a step. stepX · 8g fits too: 8g ≤ lastX − 7. Returns the
// union of the rows' masks.
LL_INLINE std::uint64_t coverNarrow(const std::int32_t origin[3], const std::int32_t stepX[3],
                                    const std::int32_t stepY[3], int columns, int rows,
                                    std::uint64_t* coverage) {
  // E > 0 ⟺ E − 1 ≥ 0 (integers): the three tests are the sign bit of
  // (E₀ − 1) | (E₁ − 1) | (E₂ − 1), two ORs instead of three compares and two ANDs a row.
  // The arithmetic is in U8 (wrapping, as the AVX2 build's vpaddd / vpmulld do), the sign read
  // from its I8 view: the same bits, and no signed vector arithmetic, which GCC 12 miscompiles
  // in the baseline build under -fsanitize=signed-integer-overflow (docs/reliability.md).
  std::uint64_t any = 0;
  const int groups = (columns + 7) / 8;
  const U8 lane{0, 1, 2, 3, 4, 5, 6, 7};
  U8 rowStep[3], start[3];
  for (int i = 0; i < 3; ++i) {
    rowStep[i] = U8{} + std::uint32_t(stepY[i]);
    start[i] = (U8{} + (std::uint32_t(origin[i]) - 1u)) - lane * std::uint32_t(stepX[i]);
  }
  if (groups == 1) {  // a box of ≤ 8 columns (most small triangles): one mask a row
    const unsigned valid = (1u << columns) - 1u;
    U8 e0 = start[0], e1 = start[1], e2 = start[2];
    for (int y = 0; y < rows; ++y) {
      const std::uint64_t bits = ~signs8(I8(e0 | e1 | e2)) & valid;
      e0 += rowStep[0];
      e1 += rowStep[1];
      e2 += rowStep[2];
      coverage[y] = bits;
      any |= bits;
    }
    return any;
  }
  for (int g = 0; g < groups; ++g) {
    U8 e[3];
    for (int i = 0; i < 3; ++i)
      e[i] = start[i] - std::uint32_t(stepX[i]) * std::uint32_t(8 * g);
    const unsigned valid = columns - 8 * g < 8 ? (1u << (columns - 8 * g)) - 1u : 0xFFu;
    for (int y = 0; y < rows; ++y) {
      const std::uint64_t bits = ~signs8(I8(e[0] | e[1] | e[2])) & valid;
      e[0] += rowStep[0];
      e[1] += rowStep[1];
      e[2] += rowStep[2];
      coverage[y] = g == 0 ? bits : coverage[y] | bits << (8 * g);
      any |= bits;
    }
  }
  return any;
}

// The rest of Rasterizer::triangle once the coverage, the geometry's setup (s) and the planes
// of depth and 1/w (p.z, p.w unless unitW) are known: the attribute planes, then the pixels.
template <class T, int Mode, bool Separate, bool KeepSurface>
LL_INLINE std::size_t shadeTriangle(const RasterConfig& cfg, const TriangleRef<T>& tri,
                                    Tile<T>& tile, int first, int second, bool front,
                                    const Setup<T>& s, Planes<T>& p, bool unitW,
                                    const std::uint64_t* coverage, int rows, std::int64_t bx0,
                                    std::int64_t by0, std::int64_t by1) {
  const VertexRef<T>& v0 = tri.v[first];
  const VertexRef<T>& v1 = tri.v[second];
  const VertexRef<T>& v2 = tri.v[2];
  const T invW[3] = {T(v0.window->invW), T(v1.window->invW), T(v2.window->invW)};
  const int side = cfg.twoSide && !front ? 1 : 0;  // lp_twoside
  const std::ptrdiff_t sideOffset = std::ptrdiff_t(side) * cfg.colourSideStride;
  constexpr int colorPlanes = Separate ? 8 : 4;
  if constexpr (Mode == 1) {
    const T* a0 = v0.colour + sideOffset;
    const T* a1 = v1.colour + sideOffset;
    const T* a2 = v2.colour + sideOffset;
    if constexpr (sizeof(T) == sizeof(float)) {
      // makePlane lane by lane.
      F8 A0, A1, A2;
      if constexpr (Separate) {
        A0 = load8(a0);
        A1 = load8(a1);
        A2 = load8(a2);
      } else {
        A0 = load4(a0);
        A1 = load4(a1);
        A2 = load4(a2);
      }
      A0 = A0 * splat(invW[0]);
      A1 = A1 * splat(invW[1]);
      A2 = A2 * splat(invW[2]);
      const F8 da01 = A0 - A1, da20 = A2 - A0;
      p.cdx = da01 * splat(s.dy20Ooa) - da20 * splat(s.dy01Ooa);
      p.cdy = da20 * splat(s.dx01Ooa) - da01 * splat(s.dx20Ooa);
      p.c0 = A0 - (p.cdx * splat(s.x0Center) + p.cdy * splat(s.y0Center));
    } else {
      for (int k = 0; k < colorPlanes; ++k)
        p.color[k] = plane<T>(s, a0[k] * invW[0], a1[k] * invW[1], a2[k] * invW[2]);
    }
  }
  if constexpr (KeepSurface) {
    for (int k = 0; k < 6; ++k)
      p.surface[k] =
          plane<T>(s, v0.surface[k] * invW[0], v1.surface[k] * invW[1], v2.surface[k] * invW[2]);
  }
  if constexpr (Mode == 0) {
    const T* f = tri.provoking + sideOffset;  // fragmentColor(provoking.color[side])
    if constexpr (Separate) {
      p.flat[0] = f[0] + f[4];
      p.flat[1] = f[1] + f[5];
      p.flat[2] = f[2] + f[6];
      p.flat[3] = f[3];
    } else {
      for (int k = 0; k < 4; ++k) p.flat[k] = f[k];
    }
  }
  const std::size_t fragments = unitW ? shadePixels<T, Mode, Separate, true, KeepSurface>(
                                            cfg, p, coverage, rows, int(bx0), int(by0), tile,
                                            tri.object, tri.meshTriangle, front)
                                      : shadePixels<T, Mode, Separate, false, KeepSurface>(
                                            cfg, p, coverage, rows, int(bx0), int(by0), tile,
                                            tri.object, tri.meshTriangle, front);
  if (fragments > 0) {
    const int begin = int(by0) - tile.y0, end = int(by1) + 1 - tile.y0;
    if (begin < tile.dirtyBegin) tile.dirtyBegin = begin;
    if (end > tile.dirtyEnd) tile.dirtyEnd = end;
  }
  return fragments;
}

// Mode (0 flat, 1 smooth, 2 none), Separate and KeepSurface are the frame's (RasterConfig's
// flat/smooth, separate, keepSurface), fixed at compile time so that the shading is inlined
// with the triangle's planes in registers: a call through a pointer chosen per triangle, with
// the planes passed in memory, cost more than the shading of a small triangle's few pixels.
template <class T, int Mode, bool Separate, bool KeepSurface>
std::size_t rasterTriangle(const RasterConfig& cfg, const TriangleRef<T>& tri, Tile<T>& tile) {
  // snapTriangle, setupTriangle: area in fixed point, turned when negative (v0 ↔ v1).
  std::int64_t X[3] = {tri.v[0].window->sx, tri.v[1].window->sx, tri.v[2].window->sx};
  std::int64_t Y[3] = {tri.v[0].window->sy, tri.v[1].window->sy, tri.v[2].window->sy};
  const std::int64_t area = (X[0] - X[1]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[0] - Y[1]);
  if (area == 0) return 0;
  // The turn as selects, not a branch: on a closed mesh drawn without culling half the
  // triangles face away, in no order the predictor can learn.
  const bool turned = area < 0;
  const int first = turned ? 1 : 0, second = turned ? 0 : 1;  // llvmpipe's v0, v1
  const bool front = cfg.yDown != turned;                     // ccw is front when yDown
  {
    const std::int64_t x0 = turned ? X[1] : X[0], x1 = turned ? X[0] : X[1];
    const std::int64_t y0 = turned ? Y[1] : Y[0], y1 = turned ? Y[0] : Y[1];
    X[0] = x0;
    X[1] = x1;
    Y[0] = y0;
    Y[1] = y1;
  }
  if ((cfg.cull == CullMode::Back && !front) || (cfg.cull == CullMode::Front && front)) return 0;

  // setupEdges: E = c − dcdx·256·px + dcdy·256·py > 0, the tie bias (0 or 1, as a value
  // rather than a branch: its sign tests are as unpredictable as the turn) in c.
  const bool bottomEdgeRule = cfg.yDown;
  std::int64_t dcdx[3], dcdy[3], bias[3];
  for (int i = 0; i < 3; ++i) {
    const int j = i == 2 ? 0 : i + 1;
    dcdx[i] = Y[i] - Y[j];
    dcdy[i] = X[i] - X[j];
    const bool tie = bottomEdgeRule ? dcdy[i] < 0 : dcdy[i] > 0;
    bias[i] = std::int64_t((dcdx[i] < 0) | ((dcdx[i] == 0) & tie));
  }
  const std::int64_t adj = bottomEdgeRule ? 1 : 0;
  const std::int64_t minX = X[0] < X[1] ? (X[0] < X[2] ? X[0] : X[2]) : (X[1] < X[2] ? X[1] : X[2]);
  const std::int64_t maxX = X[0] > X[1] ? (X[0] > X[2] ? X[0] : X[2]) : (X[1] > X[2] ? X[1] : X[2]);
  const std::int64_t minY = Y[0] < Y[1] ? (Y[0] < Y[2] ? Y[0] : Y[2]) : (Y[1] < Y[2] ? Y[1] : Y[2]);
  const std::int64_t maxY = Y[0] > Y[1] ? (Y[0] > Y[2] ? Y[0] : Y[2]) : (Y[1] > Y[2] ? Y[1] : Y[2]);
  // The box (setupEdges), cut to the tile (which lies inside the framebuffer).
  std::int64_t bx0 = minX >> kSubpixelBits, bx1 = (maxX - 1) >> kSubpixelBits;
  std::int64_t by0 = (minY + adj) >> kSubpixelBits, by1 = (maxY - 1 + adj) >> kSubpixelBits;
  if (bx1 < bx0 || by1 < by0) return 0;  // setupTriangle: an empty box draws nothing
  if (bx0 < tile.x0) bx0 = tile.x0;
  if (by0 < tile.y0) by0 = tile.y0;
  if (bx1 > tile.x1 - 1) bx1 = tile.x1 - 1;
  if (by1 > tile.y1 - 1) by1 = tile.y1 - 1;
  if (bx1 < bx0 || by1 < by0) return 0;

  // Coverage, one 64-bit mask per row of the box (at most a tile: 64 × 64): the three
  // E_i(px, py) = c_i − dcdx_i·256·px + dcdy_i·256·py > 0, exact integers. Where every value
  // over the box (linear, so bounded by its corners, the last 8-pixel group included) is within
  // ±2²⁹: 8 pixels at a time in 32 bits, a row a step; else one at a time in 64.
  const std::int64_t kOne = std::int64_t(1) << kSubpixelBits;
  std::int64_t stepX[3], stepY[3], origin[3];  // origin: E at (bx0, by0)
  const int columns = int(bx1 - bx0 + 1), rows = int(by1 - by0 + 1);
  const int groups = (columns + 7) / 8;
  bool narrow = true;
  // A triangle under 16 pixels a side (watt-kd-ks: ~7 pixels each): E at (bx0, by0) is
  // dcdx·(X_i − 256·bx0) − dcdy·(Y_i − 256·by0) + bias, the same integer as c − stepX·bx0 +
  // stepY·by0, where |dcdx|, |dcdy| < 2¹² and |X_i − 256·bx0|, |Y_i − 256·by0| < 2¹² + 2⁸ (bx0,
  // by0 lie in the triangle's box): |E| < 2²⁶ at the corner and, the box having ≤ 17 columns
  // (3 groups: lastX ≤ 23) and ≤ 17 rows, < 2²⁶ + 2 · 23 · 2²⁰ < 2²⁹ over it: narrow, without the
  // 64-bit products of c and of the bound (together ~20 % of this function's samples).
  constexpr std::int64_t kSmall = std::int64_t(1) << 12;
  if (maxX - minX < kSmall && maxY - minY < kSmall) {
    const std::int64_t ox = bx0 * kOne, oy = by0 * kOne;
    for (int i = 0; i < 3; ++i) {
      stepX[i] = dcdx[i] * kOne;
      stepY[i] = dcdy[i] * kOne;
      origin[i] = dcdx[i] * (X[i] - ox) - dcdy[i] * (Y[i] - oy) + bias[i];
    }
  } else {
    for (int i = 0; i < 3; ++i) {
      const std::int64_t c = dcdx[i] * X[i] - dcdy[i] * Y[i] + bias[i];
      stepX[i] = dcdx[i] * kOne;
      stepY[i] = dcdy[i] * kOne;
      origin[i] = c - stepX[i] * bx0 + stepY[i] * by0;
    }
    const std::int64_t lastX = std::int64_t(groups) * 8 - 1, lastY = rows - 1;
    constexpr std::int64_t kLimit = std::int64_t(1) << 29;
    for (int i = 0; i < 3; ++i) {
      const std::int64_t right = origin[i] - stepX[i] * lastX, down = stepY[i] * lastY;
      const std::int64_t lo = (origin[i] < right ? origin[i] : right) + (down < 0 ? down : 0);
      const std::int64_t hi = (origin[i] > right ? origin[i] : right) + (down > 0 ? down : 0);
      narrow = narrow && lo > -kLimit && hi < kLimit;
    }
  }
  std::uint64_t coverage[kTileSize];
  std::uint64_t any = 0;
  if (narrow) {
    std::int32_t o32[3], x32[3], y32[3];  // narrow: each fits (see coverNarrow)
    for (int i = 0; i < 3; ++i) {
      o32[i] = std::int32_t(origin[i]);
      x32[i] = std::int32_t(stepX[i]);
      y32[i] = std::int32_t(stepY[i]);
    }
    any = coverNarrow(o32, x32, y32, columns, rows, coverage);
  } else {
    for (int y = 0; y < rows; ++y) {
      std::int64_t e[3];
      for (int i = 0; i < 3; ++i) e[i] = origin[i] + stepY[i] * y;
      std::uint64_t bits = 0;
      for (int x = 0; x < columns; ++x) {
        if ((e[0] > 0) & (e[1] > 0) & (e[2] > 0)) bits |= std::uint64_t(1) << x;
        e[0] -= stepX[0];
        e[1] -= stepX[1];
        e[2] -= stepX[2];
      }
      coverage[y] = bits;
      any |= bits;
    }
  }
  if (any == 0) return 0;  // slivers, and boxes reaching into tiles the triangle does not

  // The planes (Rasterizer::triangle), from the vertices in llvmpipe's order.
  const WindowPoint& w0 = *tri.v[first].window;
  const WindowPoint& w1 = *tri.v[second].window;
  const WindowPoint& w2 = *tri.v[2].window;
  Planes<T> p;
  const Setup<float> geometry = planeSetup<float>(w0, w1, w2);
  p.z = plane<float>(geometry, w0.z, w1.z, w2.z);  // depth: the float plane of the window z
  Setup<T> s;  // the attributes: in T, from the same float positions
  if constexpr (sizeof(T) == sizeof(float))
    s = geometry;
  else
    s = planeSetup<T>(w0, w1, w2);
  const T invW[3] = {T(w0.invW), T(w1.invW), T(w2.invW)};
  // 1/w of every pixel is exactly 1 when the three 1/w are (ortho) and the setup is finite: the
  // plane of 1/w is then a0 = 1 with slopes ±0, fma(±0, py, fma(±0, px, 1)) = 1, 1/1 = 1, a·1 = a.
  const bool finite = s.dx01Ooa - s.dx01Ooa == T(0) && s.dy01Ooa - s.dy01Ooa == T(0) &&
                      s.dx20Ooa - s.dx20Ooa == T(0) && s.dy20Ooa - s.dy20Ooa == T(0) &&
                      s.x0Center - s.x0Center == T(0) && s.y0Center - s.y0Center == T(0);
  const bool unitW = finite && invW[0] == T(1) && invW[1] == T(1) && invW[2] == T(1);
  if (!unitW) p.w = plane<T>(s, invW[0], invW[1], invW[2]);
  return shadeTriangle<T, Mode, Separate, KeepSurface>(cfg, tri, tile, first, second, front, s, p,
                                                       unitW, coverage, rows, bx0, by0, by1);
}

// rasterBatch reads a WindowPoint as 8 lanes: x, y, z, 1/w, sx, sy, …
static_assert(sizeof(WindowPoint) == 32 && offsetof(WindowPoint, sx) == 16 &&
              offsetof(WindowPoint, sy) == 20);

// Up to 8 triangles, drawn in their order, their set-up done side by side: one lane per
// triangle (the 32-bit integer set-up of rasterTriangle's small triangles, and the float
// planeSetup, depth and 1/w planes, one division for 8), then each triangle's coverage and
// pixels. Lanes evaluate the scalar operations in the scalar order, so every value is the one
// rasterTriangle computes. On watt-kd-ks 1024² (147,456 triangles of ~7 pixels, ~50 ns each)
// the per-triangle set-up, not the pixels, was most of the time. A triangle that is not small
// (16 pixels or more a side, or coordinates beyond ±2³⁰) goes to rasterTriangle in its turn.
template <class T, int Mode, bool Separate, bool KeepSurface>
std::size_t rasterBatch(const RasterConfig& cfg, const TriangleRef<T>* tris, int count,
                        Tile<T>& tile) {
  std::size_t fragments = 0;
  if constexpr (sizeof(T) != sizeof(float)) {
    for (int l = 0; l < count; ++l)
      fragments += rasterTriangle<T, Mode, Separate, KeepSurface>(cfg, tris[l], tile);
    return fragments;
  } else {
    // The lanes' vertices, structure of arrays: each WindowPoint is 8 values of 32 bits (x, y, z,
    // 1/w, sx, sy, mask, padding), so vertex i of the 8 triangles is an 8 × 8 transpose of 8
    // loads (24 shuffles) instead of 48 scalar loads and stores. Lanes past count repeat
    // triangle 0.
    F8 vx[3], vy[3], vz[3], vw[3];
    I8 X[3], Y[3];
    for (int i = 0; i < 3; ++i) {
      F8 r[8];
      for (int l = 0; l < 8; ++l)
        r[l] = load8(reinterpret_cast<const float*>(tris[l < count ? l : 0].v[i].window));
      F8 t[8], u[8];
      for (int k = 0; k < 4; ++k) {  // unpacklo / unpackhi of rows 2k, 2k + 1
        t[2 * k] = __builtin_shufflevector(r[2 * k], r[2 * k + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[2 * k + 1] = __builtin_shufflevector(r[2 * k], r[2 * k + 1], 2, 10, 3, 11, 6, 14, 7, 15);
      }
      for (int k = 0; k < 2; ++k) {  // shuffle_ps 0x44 / 0xEE of rows 4k…4k + 3
        u[4 * k] = __builtin_shufflevector(t[4 * k], t[4 * k + 2], 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * k + 1] = __builtin_shufflevector(t[4 * k], t[4 * k + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        u[4 * k + 2] =
            __builtin_shufflevector(t[4 * k + 1], t[4 * k + 3], 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * k + 3] =
            __builtin_shufflevector(t[4 * k + 1], t[4 * k + 3], 2, 3, 10, 11, 6, 7, 14, 15);
      }
      // permute2f128 0x20 (x, y, z, 1/w) and 0x31 (sx, sy).
      vx[i] = __builtin_shufflevector(u[0], u[4], 0, 1, 2, 3, 8, 9, 10, 11);
      vy[i] = __builtin_shufflevector(u[1], u[5], 0, 1, 2, 3, 8, 9, 10, 11);
      vz[i] = __builtin_shufflevector(u[2], u[6], 0, 1, 2, 3, 8, 9, 10, 11);
      vw[i] = __builtin_shufflevector(u[3], u[7], 0, 1, 2, 3, 8, 9, 10, 11);
      X[i] = I8(__builtin_shufflevector(u[0], u[4], 4, 5, 6, 7, 12, 13, 14, 15));
      Y[i] = I8(__builtin_shufflevector(u[1], u[5], 4, 5, 6, 7, 12, 13, 14, 15));
    }
    // Small (rasterTriangle's kSmall: extent under 2¹² subpixels) and every coordinate within
    // ±2³⁰, so that no 32-bit value below overflows; the extents in unsigned (exact: max ≥ min).
    const I8 minX = X[0] < X[1] ? (X[0] < X[2] ? X[0] : X[2]) : (X[1] < X[2] ? X[1] : X[2]);
    const I8 maxX = X[0] > X[1] ? (X[0] > X[2] ? X[0] : X[2]) : (X[1] > X[2] ? X[1] : X[2]);
    const I8 minY = Y[0] < Y[1] ? (Y[0] < Y[2] ? Y[0] : Y[2]) : (Y[1] < Y[2] ? Y[1] : Y[2]);
    const I8 maxY = Y[0] > Y[1] ? (Y[0] > Y[2] ? Y[0] : Y[2]) : (Y[1] > Y[2] ? Y[1] : Y[2]);
    const U8 kSmall = U8{} + (1u << 12), kRange = U8{} + (1u << 31), kHalf = U8{} + (1u << 30);
    const I8 small = (U8(maxX) - U8(minX) < kSmall) & (U8(maxY) - U8(minY) < kSmall) &
                     (U8(minX) + kHalf < kRange) & (U8(maxX) + kHalf < kRange) &
                     (U8(minY) + kHalf < kRange) & (U8(maxY) + kHalf < kRange);
    // Where small, |differences| < 2¹² and the area < 2²⁵: exact in 32 bits (else unused; the
    // arithmetic is unsigned so that those lanes wrap instead of overflowing).
    const I8 area = I8((U8(X[0]) - U8(X[1])) * (U8(Y[2]) - U8(Y[0])) -
                       (U8(X[2]) - U8(X[0])) * (U8(Y[0]) - U8(Y[1])));
    const I8 zero{};
    const I8 turned = area < zero;
    {
      const I8 x0 = turned ? X[1] : X[0], x1 = turned ? X[0] : X[1];
      const I8 y0 = turned ? Y[1] : Y[0], y1 = turned ? Y[0] : Y[1];
      X[0] = x0;
      X[1] = x1;
      Y[0] = y0;
      Y[1] = y1;
    }
    const bool bottomEdgeRule = cfg.yDown;
    I8 dcdx[3], dcdy[3], origin[3];
    const I8 adj = I8{} + (bottomEdgeRule ? 1 : 0);
    I8 bx0 = minX >> kSubpixelBits, bx1 = (maxX - 1) >> kSubpixelBits;
    I8 by0 = (minY + adj) >> kSubpixelBits, by1 = (maxY - 1 + adj) >> kSubpixelBits;
    I8 draw = small & (area != zero) & (bx1 >= bx0) & (by1 >= by0);
    const I8 tx0 = I8{} + tile.x0, ty0 = I8{} + tile.y0;
    const I8 tx1 = I8{} + (tile.x1 - 1), ty1 = I8{} + (tile.y1 - 1);
    bx0 = bx0 < tx0 ? tx0 : bx0;
    by0 = by0 < ty0 ? ty0 : by0;
    bx1 = bx1 > tx1 ? tx1 : bx1;
    by1 = by1 > ty1 ? ty1 : by1;
    draw = draw & (bx1 >= bx0) & (by1 >= by0);
    const I8 ox = bx0 << kSubpixelBits, oy = by0 << kSubpixelBits;
    for (int i = 0; i < 3; ++i) {
      const int j = i == 2 ? 0 : i + 1;
      dcdx[i] = Y[i] - Y[j];
      dcdy[i] = X[i] - X[j];
      const I8 tie = bottomEdgeRule ? dcdy[i] < zero : dcdy[i] > zero;
      const I8 bias = ((dcdx[i] < zero) | ((dcdx[i] == zero) & tie)) & 1;
      origin[i] =
          I8(U8(dcdx[i]) * (U8(X[i]) - U8(ox)) - U8(dcdy[i]) * (U8(Y[i]) - U8(oy)) + U8(bias));
    }

    // planeSetup, the depth plane and the 1/w plane, lane by lane, v0 ↔ v1 where turned.
    const F8 x0 = turned ? vx[1] : vx[0], x1 = turned ? vx[0] : vx[1], x2 = vx[2];
    const F8 y0 = turned ? vy[1] : vy[0], y1 = turned ? vy[0] : vy[1], y2 = vy[2];
    const F8 z0 = turned ? vz[1] : vz[0], z1 = turned ? vz[0] : vz[1], z2 = vz[2];
    const F8 i0 = turned ? vw[1] : vw[0], i1 = turned ? vw[0] : vw[1], i2 = vw[2];
    const F8 half = splat(0.5f);
    const F8 x0Center = x0 - half, y0Center = y0 - half;
    const F8 dx01 = x0 - x1, dy01 = y0 - y1;
    const F8 dx20 = x2 - x0, dy20 = y2 - y0;
    const F8 e = dx01 * dy20;
    const F8 f = dy01 * dx20;
    const F8 ooa = splat(1.0f) / (e - f);
    const F8 dx01Ooa = dx01 * ooa, dy01Ooa = dy01 * ooa;
    const F8 dx20Ooa = dx20 * ooa, dy20Ooa = dy20 * ooa;
    auto planeOf = [&](const F8& a0, const F8& a1, const F8& a2, F8& a, F8& dadx, F8& dady)
                       LL_INLINE_LAMBDA {
                         const F8 da01 = a0 - a1;
                         const F8 da20 = a2 - a0;
                         dadx = da01 * dy20Ooa - da20 * dy01Ooa;
                         dady = da20 * dx01Ooa - da01 * dx20Ooa;
                         a = a0 - (dadx * x0Center + dady * y0Center);
                       };
    alignas(32) float zp[3][8], wp[3][8], setup[6][8];
    {
      F8 a, dadx, dady;
      planeOf(z0, z1, z2, a, dadx, dady);
      store8(zp[0], a);
      store8(zp[1], dadx);
      store8(zp[2], dady);
      planeOf(i0, i1, i2, a, dadx, dady);
      store8(wp[0], a);
      store8(wp[1], dadx);
      store8(wp[2], dady);
    }
    const F8 fzero{};
    const I8 finite = (dx01Ooa - dx01Ooa == fzero) & (dy01Ooa - dy01Ooa == fzero) &
                      (dx20Ooa - dx20Ooa == fzero) & (dy20Ooa - dy20Ooa == fzero) &
                      (x0Center - x0Center == fzero) & (y0Center - y0Center == fzero);
    const F8 one = splat(1.0f);
    const unsigned unitW = movemask8(finite & (i0 == one) & (i1 == one) & (i2 == one));
    store8(setup[0], x0Center);
    store8(setup[1], y0Center);
    store8(setup[2], dx01Ooa);
    store8(setup[3], dy01Ooa);
    store8(setup[4], dx20Ooa);
    store8(setup[5], dy20Ooa);

    alignas(32) std::int32_t o[3][8], stepX[3][8], stepY[3][8], box[4][8];
    for (int i = 0; i < 3; ++i) {
      __builtin_memcpy(o[i], &origin[i], sizeof origin[i]);
      const I8 x = dcdx[i] << kSubpixelBits, y = dcdy[i] << kSubpixelBits;
      __builtin_memcpy(stepX[i], &x, sizeof x);
      __builtin_memcpy(stepY[i], &y, sizeof y);
    }
    __builtin_memcpy(box[0], &bx0, sizeof bx0);
    __builtin_memcpy(box[1], &by0, sizeof by0);
    __builtin_memcpy(box[2], &bx1, sizeof bx1);
    __builtin_memcpy(box[3], &by1, sizeof by1);
    const unsigned smallLanes = movemask8(small), drawLanes = movemask8(draw);
    const unsigned turnedLanes = movemask8(turned);

    for (int l = 0; l < count; ++l) {
      const TriangleRef<T>& tri = tris[l];
      if (!(smallLanes >> l & 1)) {
        fragments += rasterTriangle<T, Mode, Separate, KeepSurface>(cfg, tri, tile);
        continue;
      }
      const bool isTurned = turnedLanes >> l & 1;
      const bool front = cfg.yDown != isTurned;
      if ((cfg.cull == CullMode::Back && !front) || (cfg.cull == CullMode::Front && front))
        continue;
      if (!(drawLanes >> l & 1)) continue;
      const std::int32_t lo[3] = {o[0][l], o[1][l], o[2][l]};
      const std::int32_t lx[3] = {stepX[0][l], stepX[1][l], stepX[2][l]};
      const std::int32_t ly[3] = {stepY[0][l], stepY[1][l], stepY[2][l]};
      const int columns = box[2][l] - box[0][l] + 1, rows = box[3][l] - box[1][l] + 1;
      std::uint64_t coverage[kTileSize];
      if (coverNarrow(lo, lx, ly, columns, rows, coverage) == 0) continue;
      Planes<T> p;
      p.z = {zp[0][l], zp[1][l], zp[2][l]};
      p.w = {wp[0][l], wp[1][l], wp[2][l]};
      const Setup<T> su{setup[0][l], setup[1][l], setup[2][l],
                        setup[3][l], setup[4][l], setup[5][l]};
      fragments += shadeTriangle<T, Mode, Separate, KeepSurface>(
          cfg, tri, tile, isTurned ? 1 : 0, isTurned ? 0 : 1, front, su, p, unitW >> l & 1,
          coverage, rows, box[0][l], box[1][l], box[3][l]);
    }
    return fragments;
  }
}

template <class T, int Mode, bool Separate>
RasterFn<T> pickSurface(bool keepSurface) {
  return keepSurface ? &rasterBatch<T, Mode, Separate, true>
                     : &rasterBatch<T, Mode, Separate, false>;
}

// The frame's rasterizer (RasterConfig: flat / smooth / neither, separate, keepSurface).
template <class T>
RasterFn<T> rasterFor(const RasterConfig& cfg) {
  if (cfg.flat)
    return cfg.separate ? pickSurface<T, 0, true>(cfg.keepSurface)
                        : pickSurface<T, 0, false>(cfg.keepSurface);
  if (cfg.smooth)
    return cfg.separate ? pickSurface<T, 1, true>(cfg.keepSurface)
                        : pickSurface<T, 1, false>(cfg.keepSurface);
  return pickSurface<T, 2, false>(cfg.keepSurface);
}

// The finished tile into the image (float or RGBA8 as llvmpipe stores it) and the buffers kept.
template <class T>
void writeTile(const Tile<T>& tile, const TileOutput<T>& out) {
  const int width = tile.x1 - tile.x0;
  for (int py = tile.y0; py < tile.y1; ++py) {
    const int imageRow = out.yDown ? py : out.height - 1 - py;
    const std::size_t base = std::size_t(imageRow) * std::size_t(out.width) + std::size_t(tile.x0);
    const int t0 = (py - tile.y0) * kTileSize;
    const T* c = tile.colour + std::ptrdiff_t(t0) * 4;
    float* color = out.color + base * 4;
    if (out.rgba8) {
      std::uint8_t* color8 = out.color8 + base * 4;
      for (int k = 0; k < width * 4; ++k) {
        const std::uint8_t q = unorm8<T>(c[k]);
        color8[k] = q;
        color[k] = static_cast<float>(q) / 255.0f;
      }
    } else {
      for (int k = 0; k < width * 4; ++k) color[k] = static_cast<float>(c[k]);
    }
    if (out.colorT)
      for (int k = 0; k < width * 4; ++k) out.colorT[base * 4 + std::size_t(k)] = c[k];
    if (out.object) __builtin_memcpy(out.object + base, tile.object + t0, std::size_t(width) * 4);
    if (out.triangle)
      __builtin_memcpy(out.triangle + base, tile.triangle + t0, std::size_t(width) * 4);
    if (out.frontFacing)
      __builtin_memcpy(out.frontFacing + base, tile.frontFacing + t0, std::size_t(width));
    if (out.depth) __builtin_memcpy(out.depth + base, tile.depth + t0, std::size_t(width) * 4);
    if (out.eyePosition && tile.surface) {
      for (int x = 0; x < width; ++x) {
        const T* s = tile.surface + std::ptrdiff_t(t0 + x) * 6;
        T* p = out.eyePosition + (base + std::size_t(x)) * 3;
        T* n = out.eyeNormal + (base + std::size_t(x)) * 3;
        p[0] = s[0];
        p[1] = s[1];
        p[2] = s[2];
        n[0] = s[3];
        n[1] = s[4];
        n[2] = s[5];
      }
    }
  }
}

// bin's per-triangle tests (fast_render.cpp tilesOf, ~200 instructions a triangle one at a
// time: a third of bin) for 8 triangles, one lane each. The vertices' sx, sy and clip mask are
// the upper 16 bytes of each WindowPoint: 8 of them, two to a 256-bit row, are a 4 × 4
// transpose in each half (8 shuffles a vertex). Where `simple` the values equal tilesOf's 64-bit
// ones: every coordinate within ±2^30 (no difference overflows), each extent under 2^15, so
// each product of the area is under 2^30 in magnitude and their difference fits 32 bits.
void binBatch(const BinParams& params, const WindowPoint* window, const std::uint32_t* index,
              std::uint32_t vertexBase, int count, BinLanes& out) {
  using I4 = std::int32_t __attribute__((vector_size(16)));
  I8 X[3], Y[3], mask{};
  if (count == 8) {  // the 24 indices as 3 loads, vertex i of each triangle every third one
    U8 r[3];
    __builtin_memcpy(r, index, sizeof r);
    const U8 base = U8{} + vertexBase;
    const U8 v0 =
        __builtin_shufflevector(__builtin_shufflevector(r[0], r[1], 0, 3, 6, 9, 12, 15, 0, 0), r[2],
                                0, 1, 2, 3, 4, 5, 10, 13);
    const U8 v1 =
        __builtin_shufflevector(__builtin_shufflevector(r[0], r[1], 1, 4, 7, 10, 13, 0, 0, 0), r[2],
                                0, 1, 2, 3, 4, 8, 11, 14);
    const U8 v2 =
        __builtin_shufflevector(__builtin_shufflevector(r[0], r[1], 2, 5, 8, 11, 14, 0, 0, 0), r[2],
                                0, 1, 2, 3, 4, 9, 12, 15);
    const U8 g0 = base + v0, g1 = base + v1, g2 = base + v2;
    __builtin_memcpy(out.vertex[0], &g0, sizeof g0);
    __builtin_memcpy(out.vertex[1], &g1, sizeof g1);
    __builtin_memcpy(out.vertex[2], &g2, sizeof g2);
  } else {
    for (int i = 0; i < 3; ++i)
      for (int l = 0; l < 8; ++l)  // lanes past count repeat triangle 0
        out.vertex[i][l] = vertexBase + index[3 * (l < count ? l : 0) + i];
  }
  for (int i = 0; i < 3; ++i) {
    I4 q[8];
    for (int l = 0; l < 8; ++l) __builtin_memcpy(&q[l], &window[out.vertex[i][l]].sx, sizeof q[l]);
    I8 p[4], t[4];
    for (int k = 0; k < 4; ++k)  // triangle k low, k + 4 high
      p[k] = __builtin_shufflevector(q[k], q[k + 4], 0, 1, 2, 3, 4, 5, 6, 7);
    for (int k = 0; k < 2; ++k) {  // unpacklo / unpackhi (32 bits) of rows 2k, 2k + 1
      t[2 * k] = __builtin_shufflevector(p[2 * k], p[2 * k + 1], 0, 8, 1, 9, 4, 12, 5, 13);
      t[2 * k + 1] = __builtin_shufflevector(p[2 * k], p[2 * k + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
    // unpacklo / unpackhi (64 bits): sx, sy, mask of the 8 triangles.
    X[i] = __builtin_shufflevector(t[0], t[2], 0, 1, 8, 9, 4, 5, 12, 13);
    Y[i] = __builtin_shufflevector(t[0], t[2], 2, 3, 10, 11, 6, 7, 14, 15);
    mask |= __builtin_shufflevector(t[1], t[3], 0, 1, 8, 9, 4, 5, 12, 13);
  }
  const I8 minX = X[0] < X[1] ? (X[0] < X[2] ? X[0] : X[2]) : (X[1] < X[2] ? X[1] : X[2]);
  const I8 maxX = X[0] > X[1] ? (X[0] > X[2] ? X[0] : X[2]) : (X[1] > X[2] ? X[1] : X[2]);
  const I8 minY = Y[0] < Y[1] ? (Y[0] < Y[2] ? Y[0] : Y[2]) : (Y[1] < Y[2] ? Y[1] : Y[2]);
  const I8 maxY = Y[0] > Y[1] ? (Y[0] > Y[2] ? Y[0] : Y[2]) : (Y[1] > Y[2] ? Y[1] : Y[2]);
  const U8 kExtent = U8{} + (1u << 15), kRange = U8{} + (1u << 31), kHalf = U8{} + (1u << 30);
  const I8 zero{};
  const I8 simple = (mask == zero) & (U8(maxX) - U8(minX) < kExtent) &
                    (U8(maxY) - U8(minY) < kExtent) & (U8(minX) + kHalf < kRange) &
                    (U8(maxX) + kHalf < kRange) & (U8(minY) + kHalf < kRange) &
                    (U8(maxY) + kHalf < kRange);
  // Unsigned, so that the lanes that are not simple wrap instead of overflowing (unused).
  const I8 area = I8((U8(X[0]) - U8(X[1])) * (U8(Y[2]) - U8(Y[0])) -
                     (U8(X[2]) - U8(X[0])) * (U8(Y[0]) - U8(Y[1])));
  const I8 front = params.yDown ? area > zero : area <= zero;  // (area > 0) == yDown
  I8 keep = simple & (area != zero);
  if (params.cull == CullMode::Back) keep &= front;
  if (params.cull == CullMode::Front) keep &= ~front;
  const I8 adj = I8{} + (params.yDown ? 1 : 0);
  I8 x0 = minX >> kSubpixelBits, x1 = (maxX - 1) >> kSubpixelBits;
  I8 y0 = (minY + adj) >> kSubpixelBits, y1 = (maxY - 1 + adj) >> kSubpixelBits;
  x0 = x0 < zero ? zero : x0;
  y0 = y0 < zero ? zero : y0;
  const I8 right = I8{} + (params.width - 1), bottom = I8{} + (params.height - 1);
  x1 = x1 > right ? right : x1;
  y1 = y1 > bottom ? bottom : y1;
  keep &= (x1 >= x0) & (y1 >= y0);
  // Kept lanes have 0 <= x0 <= x1, 0 <= y0 <= y1: the division by the tile size is a shift.
  static_assert(kTileSize == 64);
  const I8 tx0 = x0 >> 6, tx1 = x1 >> 6, ty0 = y0 >> 6, ty1 = y1 >> 6;
  __builtin_memcpy(out.tx0, &tx0, sizeof tx0);
  __builtin_memcpy(out.tx1, &tx1, sizeof tx1);
  __builtin_memcpy(out.ty0, &ty0, sizeof ty0);
  __builtin_memcpy(out.ty1, &ty1, sizeof ty1);
  const unsigned lanes = (1u << count) - 1;
  out.simple = movemask8(simple) & lanes;
  out.keep = movemask8(keep) & lanes;
}

}  // namespace

template <class T>
Kernels<T> kernels() {
  Kernels<T> k;
  k.rasterFor = &rasterFor<T>;
  k.writeTile = &writeTile<T>;
  if constexpr (sizeof(T) == sizeof(float)) {
    k.transform = &transformFloat;
    k.light = &lightBlock;
  }
  k.bin = &binBatch;
#if LIGHTLAB_FAST_AVX2
  k.vectorized = true;
#endif
  return k;
}

template Kernels<float> kernels<float>();
template Kernels<double> kernels<double>();
template Kernels<long double> kernels<long double>();

#undef LL_INLINE
#undef LL_INLINE_LAMBDA

}  // namespace lightlab::reference::fast::LIGHTLAB_FAST_ISA
