// The fast path's kernels for AVX2 + FMA (fast_kernels.h): fast_kernels.inl compiled under
// `#pragma GCC target`, after every header but equation.h, so that only the functions defined
// there (internal or in namespace avx2) and the lighting equation's templates instantiated on
// its own F8Ops (internal too) carry the extended instructions; Kernels<T> runs them only on a
// CPU that has both (cpuHasVectorKernels). Nothing included before the pragma may include
// equation.h (its templates would then be compiled for the baseline and could not inline the
// AVX2 operations).
#include "reference/fast_kernels.h"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#if defined(__clang__)
// clang ignores GCC's target pragma: the same region, the same features, by its own.
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
// g++ lexes the whole file before the pragma takes effect, so __AVX2__ stays undefined: the
// kernels test this instead.
#define LIGHTLAB_FAST_AVX2 1
#define LIGHTLAB_FAST_ISA avx2
#include "reference/fast_kernels.inl"
#undef LIGHTLAB_FAST_ISA
#undef LIGHTLAB_FAST_AVX2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
