// The fast path's kernels for AVX2 + FMA (fast_kernels.h): fast_kernels.inl compiled under
// `#pragma GCC target`, after every header, so that only the functions defined there (internal
// or in namespace avx2) carry the extended instructions; Kernels<T> runs them only on a CPU
// that has both (cpuHasVectorKernels).
#include "reference/fast_kernels.h"
#include "reference/lighting.h"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#pragma GCC push_options
#pragma GCC target("avx2,fma")
// g++ lexes the whole file before the pragma takes effect, so __AVX2__ stays undefined: the
// kernels test this instead.
#define LIGHTLAB_FAST_AVX2 1
#define LIGHTLAB_FAST_ISA avx2
#include "reference/fast_kernels.inl"
#undef LIGHTLAB_FAST_ISA
#undef LIGHTLAB_FAST_AVX2
#pragma GCC pop_options
