// Clipping in homogeneous clip space as Mesa's draw module does it for llvmpipe
// (draw_pipe_clip.c): llvmpipe enables x/y and depth clipping with no guard band, so a
// triangle that leaves the view volume is cut against each plane it crosses (Sutherland–Hodgman,
// planes in bit order) and the polygon is emitted as a fan around its first vertex.
#pragma once

#include "reference/raster.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace lightlab::reference {

// Bit i set: the vertex is outside plane i (draw_llvm.c generate_clipmask), in this order:
// x > w, x < −w, y > w, y < −w, z < −w (near), z > w (far).
inline constexpr int kFrustumPlanes = 6;
unsigned clipMask(const glm::vec4& clip);

// dot4(clip, plane) as draw_pipe_clip.c getclipdist computes it (left to right, each product
// and sum rounded): ≥ 0 inside.
float planeDistance(const glm::vec4& clip, int plane);

// One vertex of a clipped polygon: its float clip position and window position, and the
// attributes A (colours, eye position, normal… in T), interpolated in clip space.
template <class A>
struct PolygonVertex {
  glm::vec4 clip{0.0f};
  WindowVertex window;
  A attributes{};
  bool created = false;  // made by the clipper (its window position is computed without FMA)
};

// A: anything with `A lerp(const A& out, const A& in, float t)` found by ADL or given as
// `Lerp`: out + t·(in − out), per component.
template <class A, class Lerp>
PolygonVertex<A> clipInterpolate(const PolygonVertex<A>& out, const PolygonVertex<A>& in, float t,
                                 const Viewport& viewport, Lerp&& lerp) {
  PolygonVertex<A> v;
  for (int k = 0; k < 4; ++k) v.clip[k] = out.clip[k] + t * (in.clip[k] - out.clip[k]);
  v.window = toWindowClipped(v.clip, viewport);
  v.attributes = lerp(out.attributes, in.attributes, t);
  v.created = true;
  return v;
}

// Clips triangle (a, b, c) against the planes in `mask` (the union of the vertices' clip masks;
// the caller has already rejected triangles whose masks share a bit). Returns the polygon,
// empty when nothing is left; a NaN or infinite plane distance discards the triangle as
// draw does. The fan is (p[i−1], p[i], p[0]) for i = 2 … n−1 (emit_poly, provoking vertex last).
template <class A, class Lerp>
std::vector<PolygonVertex<A>> clipTriangle(const PolygonVertex<A>& a, const PolygonVertex<A>& b,
                                           const PolygonVertex<A>& c, unsigned mask,
                                           const Viewport& viewport, Lerp&& lerp) {
  std::vector<PolygonVertex<A>> in{a, b, c};
  std::vector<PolygonVertex<A>> out;
  for (int plane = 0; plane < kFrustumPlanes && in.size() >= 3; ++plane) {
    if ((mask & (1u << plane)) == 0) continue;
    out.clear();
    const std::size_t n = in.size();
    float dpPrev = planeDistance(in[0].clip, plane);
    if (!std::isfinite(dpPrev)) return {};
    for (std::size_t i = 1; i <= n; ++i) {
      const PolygonVertex<A>& prev = in[i - 1];
      const PolygonVertex<A>& vert = in[i % n];  // inlist[n] = inlist[0]: no rotation
      const float dp = planeDistance(vert.clip, plane);
      if (!std::isfinite(dp)) return {};
      bool differentSign;
      if (dpPrev >= 0.0f) {
        out.push_back(prev);
        differentSign = dp < 0.0f;
      } else {
        differentSign = !(dp < 0.0f);
      }
      if (differentSign) {
        const float denom = dp - dpPrev;
        // Interpolate from the vertex nearer the plane (the t of smaller magnitude).
        if (dp < 0.0f) {  // going out
          if (-dp < dpPrev) {
            out.push_back(clipInterpolate(vert, prev, dp / denom, viewport, lerp));
          } else {
            out.push_back(clipInterpolate(prev, vert, -dpPrev / denom, viewport, lerp));
          }
        } else {  // coming back in
          if (-dpPrev < dp) {
            out.push_back(clipInterpolate(prev, vert, -dpPrev / denom, viewport, lerp));
          } else {
            out.push_back(clipInterpolate(vert, prev, dp / denom, viewport, lerp));
          }
        }
      }
      dpPrev = dp;
    }
    std::swap(in, out);
  }
  if (in.size() < 3) return {};
  return in;
}

}  // namespace lightlab::reference
