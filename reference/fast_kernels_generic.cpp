// The fast path's kernels for baseline x86-64 (fast_kernels.h): the same source as the AVX2
// build, the 8-lane vectors lowered to SSE2 and fused multiply-adds to libm's fmaf. Same bits.
#include "reference/fast_kernels.h"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

// 8-lane vectors passed between the inlined helpers: no ABI crosses this file.
#pragma GCC diagnostic ignored "-Wpsabi"
#define LIGHTLAB_FAST_AVX2 0
#define LIGHTLAB_FAST_ISA generic
#include "reference/fast_kernels.inl"
#undef LIGHTLAB_FAST_ISA
#undef LIGHTLAB_FAST_AVX2
