#include "reference/clip.h"

namespace lightlab::reference {

namespace {

// draw_context.c: the six view-volume planes, as (a, b, c, d) with a·x + b·y + c·z + d·w ≥ 0
// inside ("yes these are correct", near is z ≥ −w).
constexpr float kPlanes[kFrustumPlanes][4] = {{-1.0f, 0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f, 1.0f},
                                              {0.0f, -1.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f, 1.0f},
                                              {0.0f, 0.0f, 1.0f, 1.0f},  {0.0f, 0.0f, -1.0f, 1.0f}};

}  // namespace

unsigned clipMask(const glm::vec4& clip) {
  // The generated tests compare x > w, 0 > x + w, …: a rounded sum has the sign of the exact
  // one, so these are the exact comparisons.
  unsigned mask = 0;
  if (clip.x > clip.w) mask |= 1u << 0;
  if (0.0f > clip.x + clip.w) mask |= 1u << 1;
  if (clip.y > clip.w) mask |= 1u << 2;
  if (0.0f > clip.y + clip.w) mask |= 1u << 3;
  if (0.0f > clip.z + clip.w) mask |= 1u << 4;
  if (clip.z > clip.w) mask |= 1u << 5;
  return mask;
}

float planeDistance(const glm::vec4& clip, int plane) {
  const float* p = kPlanes[plane];
  float d = clip.x * p[0];
  d = d + clip.y * p[1];
  d = d + clip.z * p[2];
  d = d + clip.w * p[3];
  return d;
}

}  // namespace lightlab::reference
