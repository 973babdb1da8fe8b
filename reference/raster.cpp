#include "reference/raster.h"

#include <algorithm>
#include <cmath>

namespace lightlab::reference {

Viewport makeViewport(int width, int height, bool yDown) {
  // st_atom_viewport.c: scale = size / 2, translate = origin + size / 2; depth (far − near) / 2
  // and (far + near) / 2. A y-down buffer negates the y scale and mirrors the translate.
  Viewport v;
  const float halfWidth = static_cast<float>(width) * 0.5f;
  const float halfHeight = static_cast<float>(height) * 0.5f;
  v.scale = glm::vec3(halfWidth, yDown ? -halfHeight : halfHeight, 0.5f);
  v.translate =
      glm::vec3(halfWidth, yDown ? static_cast<float>(height) - halfHeight : halfHeight, 0.5f);
  return v;
}

WindowVertex toWindow(const glm::vec4& clip, const Viewport& viewport) {
  WindowVertex out;
  out.invW = 1.0f / clip.w;  // LLVMBuildFDiv(1, w): the reciprocal, then products
  out.x = std::fma(clip.x * out.invW, viewport.scale.x, viewport.translate.x);
  out.y = std::fma(clip.y * out.invW, viewport.scale.y, viewport.translate.y);
  out.z = std::fma(clip.z * out.invW, viewport.scale.z, viewport.translate.z);
  return out;
}

WindowVertex toWindowClipped(const glm::vec4& clip, const Viewport& viewport) {
  WindowVertex out;
  out.invW = 1.0f / clip.w;
  out.x = clip.x * out.invW * viewport.scale.x + viewport.translate.x;
  out.y = clip.y * out.invW * viewport.scale.y + viewport.translate.y;
  out.z = clip.z * out.invW * viewport.scale.z + viewport.translate.z;
  return out;
}

std::int32_t snap(float windowCoordinate) {
  // _mm_sub_ps, _mm_mul_ps, _mm_cvtps_epi32: two float roundings (the product by 256 is exact)
  // and round half to even in the default MXCSR mode, which std::lrint uses too.
  const float scaled = (windowCoordinate - 0.5f) * kSubpixelOne;
  return static_cast<std::int32_t>(std::lrint(scaled));
}

FixedTriangle snapTriangle(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2) {
  FixedTriangle t;
  t.x = {snap(v0.x), snap(v1.x), snap(v2.x)};
  t.y = {snap(v0.y), snap(v1.y), snap(v2.y)};
  const std::int64_t dx01 = t.x[0] - t.x[1], dy01 = t.y[0] - t.y[1];
  const std::int64_t dx20 = t.x[2] - t.x[0], dy20 = t.y[2] - t.y[0];
  t.area = dx01 * dy20 - dx20 * dy01;
  return t;
}

EdgeFunctions setupEdges(const FixedTriangle& t, bool bottomEdgeRule) {
  EdgeFunctions e;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    e.dcdx[i] = std::int64_t(t.y[i]) - t.y[j];
    e.dcdy[i] = std::int64_t(t.x[i]) - t.x[j];
    e.c[i] = e.dcdx[i] * t.x[i] - e.dcdy[i] * t.y[i];
    // The fill convention: a pixel centre exactly on an edge belongs to the triangle when the
    // edge is a left edge, or a horizontal edge on the side the rule names.
    if (e.dcdx[i] < 0) {
      ++e.c[i];
    } else if (e.dcdx[i] == 0) {
      if (bottomEdgeRule ? e.dcdy[i] < 0 : e.dcdy[i] > 0) ++e.c[i];
    }
  }
  // Inclusive x0, exclusive x1; the y bounds shift by one sub-pixel unit under the bottom rule.
  const int adj = bottomEdgeRule ? 1 : 0;
  const auto [minX, maxX] = std::minmax({t.x[0], t.x[1], t.x[2]});
  const auto [minY, maxY] = std::minmax({t.y[0], t.y[1], t.y[2]});
  e.box.x0 = minX >> kSubpixelBits;
  e.box.x1 = (maxX - 1) >> kSubpixelBits;
  e.box.y0 = (minY + adj) >> kSubpixelBits;
  e.box.y1 = (maxY - 1 + adj) >> kSubpixelBits;
  return e;
}

std::optional<SetupTriangle> setupTriangle(const WindowVertex& v0, const WindowVertex& v1,
                                           const WindowVertex& v2, bool bottomEdgeRule,
                                           bool ccwIsFront, CullMode cull) {
  FixedTriangle t = snapTriangle(v0, v1, v2);
  if (t.area == 0) return std::nullopt;
  SetupTriangle s;
  if (t.area > 0) {
    s.frontFacing = ccwIsFront;
  } else {
    // rotate_fixed_position_01: the provoking vertex (last, flatshade_first = false) stays last.
    std::swap(t.x[0], t.x[1]);
    std::swap(t.y[0], t.y[1]);
    t.area = -t.area;
    s.order = {1, 0, 2};
    s.frontFacing = !ccwIsFront;
  }
  if ((cull == CullMode::Back && !s.frontFacing) || (cull == CullMode::Front && s.frontFacing))
    return std::nullopt;
  s.edges = setupEdges(t, bottomEdgeRule);
  if (s.edges.box.empty()) return std::nullopt;
  return s;
}

std::uint32_t depthToUnorm24(float z) {
  const float clamped = std::clamp(z, 0.0f, 1.0f);
  const float scaled = clamped * 16777215.0f;  // (2^24 − 1), one float rounding
  return static_cast<std::uint32_t>(std::lrint(scaled));
}

}  // namespace lightlab::reference
