// The lighting equation of Lighting<float> over structure-of-arrays batches: the same compiled
// constants (light × material products, CPU-side vectors) and the same code, equation.h's term
// specialized at compile time on each light's kind and the key's switches (lighting.h,
// "Specialized on the key"), run on 8 points at a time. Bit-identical to Lighting<float>::shade
// (tests/unit/reference_fast_test.cpp): every lane performs the scalar operations in their order,
// and pow is glibc's powf per lane.
#pragma once

#include "reference/fast_kernels.h"
#include "reference/lighting.h"

#include <cstddef>

namespace lightlab::reference {

// Lighting<float>'s constants in the kernels' plain form.
fast::BatchEquation batchEquation(const Lighting<float>& lighting);

class BatchLighting {
 public:
  // `vectorize`: the AVX2 + FMA kernels where the CPU has them, else the baseline build.
  explicit BatchLighting(const Lighting<float>& lighting, bool vectorize = true);

  // Lights points [0, n): eye-space position (x, y, z, w) and normal (as GL's lighting sees
  // it), structure of arrays. Writes per point i the clamped primary colour to
  // out[i·stride + 0…3] and, with separate specular, the secondary to out[i·stride + 4…7]:
  // bit for bit Lighting<float>::shade(position, normal, backFace).
  void shade(const float* px, const float* py, const float* pz, const float* pw, const float* nx,
             const float* ny, const float* nz, std::size_t n, bool backFace, float* out,
             int stride) const;

  const fast::BatchEquation& equation() const { return equation_; }
  bool vectorized() const { return vectorized_; }

 private:
  fast::BatchEquation equation_;
  fast::LightFn light_ = nullptr;
  bool vectorized_ = false;
};

}  // namespace lightlab::reference
