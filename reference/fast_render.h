// The reference's fast path (RenderPath::Fast, the default of render / renderWith): the same
// pipeline as the scalar path of renderer.cpp, organised for speed, bit-identical to it and to
// itself for any thread count (tests/unit/reference_fast_test.cpp).
//
//   1. Vertices, in blocks of 64 over every thread: transform, window position, clip mask and
//      snapped fixed-point position in 8-lane vectors; the lighting equation in structure of
//      arrays, each light's kernel specialized at compile time on the key (fast_lighting.h).
//   2. Triangles, in chunks of consecutive triangles over every thread: culled, clipped when
//      they leave the view volume, and binned into 64×64 tiles, each chunk's bins in
//      submission order.
//   3. Tiles, over every thread: each tile draws its triangles chunk by chunk, so in submission
//      order, with its depth, colour and per-pixel buffers in cache; Phong lights the tile's
//      pixels once its triangles are drawn; the finished tile is written to the image.
//
// A pixel belongs to one tile and sees every triangle covering it in order, which is what makes
// the result independent of the number of threads and equal to the band-of-rows path.
#pragma once

#include "reference/lighting.h"
#include "reference/renderer.h"

#include <memory>
#include <vector>

namespace lightlab::reference {

// How the fast path lights vertices: GL's equation per object (render), or a caller's shaders
// (renderWith: tests, the lecture's models).
template <class T>
struct FastLighting {
  const std::vector<std::shared_ptr<const Lighting<T>>>* equations = nullptr;
  const ShaderFactory<T>* shaders = nullptr;
};

template <class T>
void renderFastInto(const scene::Scene& scene, const scene::PreparedScene& prepared,
                    const RenderOptions& options, const FastLighting<T>& lighting,
                    RenderOutput<T>& out);

}  // namespace lightlab::reference
