// Triangle rasterization as llvmpipe (Mesa 22.3.6) does it, in float and fixed point, so that
// the reference covers exactly the pixels GL covers (docs/rasterization.md lists each rule and
// the test that establishes it). Geometry is float whatever the colour precision T; only the
// attribute planes (colours, Phong's eye position and normal) are templated on T.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>

namespace lightlab::reference {

// glViewport(0, 0, width, height), glDepthRange(0, 1), as the state tracker hands it to llvmpipe
// (st_atom_viewport.c): a y-down buffer (OSMesa's window-system buffer) has its y scale negated
// and its y translate mirrored, so y = 0 is the top row there.
struct Viewport {
  glm::vec3 scale{1.0f};
  glm::vec3 translate{0.0f};
};
Viewport makeViewport(int width, int height, bool yDown);

// A vertex as llvmpipe's triangle setup receives it: window x, y (in the buffer's orientation),
// depth z and 1/w.
struct WindowVertex {
  float x = 0.0f, y = 0.0f, z = 0.0f, invW = 1.0f;
};

// Vertices the vertex shader produced (draw_llvm.c generate_viewport): invW = 1/w, ndc = x·invW,
// window = fma(ndc, scale, translate) (llvm.fmuladd, fused on an FMA host).
WindowVertex toWindow(const glm::vec4& clip, const Viewport& viewport);
// Vertices the clipper creates (draw_pipe_clip.c interp(), compiled C without FMA):
// window = x·invW·scale + translate, each operation rounded.
WindowVertex toWindowClipped(const glm::vec4& clip, const Viewport& viewport);

inline constexpr int kSubpixelBits = 8;  // FIXED_ORDER: positions snap to 1/256 pixel
inline constexpr float kSubpixelOne = 256.0f;

// calc_fixed_position (SSE path): (x − 0.5)·256 in float, then cvtps2dq (round half to even).
std::int32_t snap(float windowCoordinate);

// A triangle's vertices in 24.8 fixed point, pixel centres on integers.
struct FixedTriangle {
  std::array<std::int32_t, 3> x{}, y{};
  std::int64_t area = 0;  // dx01·dy20 − dx20·dy01: > 0 is counter-clockwise on a y-down screen
};
FixedTriangle snapTriangle(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2);

struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive
  bool empty() const { return x1 < x0 || y1 < y0; }
};

// The half-edge functions of a triangle of positive area (do_triangle_ccw): pixel (px, py) is
// covered when every edge function at its centre is > 0 (after the +1 a tie-winning edge gets)
// and it lies in the bounding box.
struct EdgeFunctions {
  std::array<std::int64_t, 3> c{};  // at pixel (0, 0), tie bias included
  std::array<std::int64_t, 3> dcdx{},
      dcdy{};    // per 1/256 pixel: value = c − 256·dcdx·px + 256·dcdy·py
  PixelBox box;  // llvmpipe's bounding box (before intersection with the framebuffer)

  bool covers(int px, int py) const {
    if (px < box.x0 || px > box.x1 || py < box.y0 || py > box.y1) return false;
    for (int i = 0; i < 3; ++i) {
      const std::int64_t value = c[i] - dcdx[i] * kOne * px + dcdy[i] * kOne * py;
      if (value <= 0) return false;
    }
    return true;
  }

 private:
  static constexpr std::int64_t kOne = std::int64_t(1) << kSubpixelBits;
};

// `bottomEdgeRule`: llvmpipe's fill convention in its own (buffer) orientation. The state
// tracker sets it for a y-down buffer; in GL window coordinates both give the same rule.
EdgeFunctions setupEdges(const FixedTriangle& ccw, bool bottomEdgeRule);

enum class CullMode { None, Back, Front };

// triangle_both / triangle_ccw / triangle_cw: a triangle of zero fixed-point area is dropped;
// one of negative area is turned (its first two vertices swapped, so the provoking last vertex
// stays last) and rasterized with the opposite facing.
struct SetupTriangle {
  std::array<int, 3> order{0, 1, 2};  // the input vertices in the order llvmpipe uses them
  bool frontFacing = true;
  EdgeFunctions edges;
};
// `ccwIsFront`: whether area > 0 is front facing (GL_CCW front face: true in a y-down buffer,
// false in a y-up one).
std::optional<SetupTriangle> setupTriangle(const WindowVertex& v0, const WindowVertex& v1,
                                           const WindowVertex& v2, bool bottomEdgeRule,
                                           bool ccwIsFront, CullMode cull);

// Calls f(px, py) for every covered pixel inside [0, width) × [0, height), rows in order.
template <class F>
void forEachCoveredPixel(const EdgeFunctions& edges, int width, int height, F&& f) {
  const int x0 = edges.box.x0 > 0 ? edges.box.x0 : 0;
  const int y0 = edges.box.y0 > 0 ? edges.box.y0 : 0;
  const int x1 = edges.box.x1 < width - 1 ? edges.box.x1 : width - 1;
  const int y1 = edges.box.y1 < height - 1 ? edges.box.y1 : height - 1;
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      if (edges.covers(px, py)) f(px, py);
    }
  }
}

// llvmpipe's fmuladd: fused on an FMA host. Fused in float (to land on llvmpipe's bits) and
// double (hardware); long double, the truth, multiplies and adds (x87 has no fused operation
// and fmal is emulated, ~50 times slower): the extra rounding is 2^-64 relative.
template <class T>
T fusedMultiplyAdd(T a, T b, T c) {
  if constexpr (std::is_same_v<T, long double>) {
    return a * b + c;
  } else {
    return std::fma(a, b, c);
  }
}

// lp_state_setup.c init_args: per-triangle terms shared by every attribute plane, computed in T
// from the unsnapped float window positions (in float this is llvmpipe's arithmetic exactly).
template <class T>
struct PlaneSetup {
  T x0Center{}, y0Center{};                      // v0 relative to the pixel centre (x − 0.5)
  T dx01Ooa{}, dy01Ooa{}, dx20Ooa{}, dy20Ooa{};  // edge deltas over the area
};

template <class T>
PlaneSetup<T> makePlaneSetup(const WindowVertex& v0, const WindowVertex& v1,
                             const WindowVertex& v2) {
  const T half = T(0.5);
  PlaneSetup<T> s;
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

// One attribute's plane a(px, py) = a0 + dadx·px + dady·py over pixel indices (emit_coef4),
// evaluated as lp_bld_interp.c does: fma(dady, py, fma(dadx, px, a0)).
template <class T>
struct Plane {
  T a0{}, dadx{}, dady{};
  T at(int px, int py) const {
    return fusedMultiplyAdd(dady, T(py), fusedMultiplyAdd(dadx, T(px), a0));
  }
};

template <class T>
Plane<T> makePlane(const PlaneSetup<T>& s, T a0, T a1, T a2) {
  const T da01 = a0 - a1;
  const T da20 = a2 - a0;
  Plane<T> p;
  p.dadx = da01 * s.dy20Ooa - da20 * s.dy01Ooa;
  p.dady = da20 * s.dx01Ooa - da01 * s.dx20Ooa;
  p.a0 = a0 - (p.dadx * s.x0Center + p.dady * s.y0Center);
  return p;
}

// The 24-bit depth value llvmpipe stores for a fragment depth (lp_bld_depth.c through
// lp_build_clamped_float_to_unsigned_norm, 24 = mantissa + 1 bits): round(z·(2^24 − 1)) in
// float, half to even, z clamped to [0, 1] first.
std::uint32_t depthToUnorm24(float z);

inline constexpr std::uint32_t kDepthClear = 0xFFFFFFu;  // glClearDepth(1)

}  // namespace lightlab::reference
