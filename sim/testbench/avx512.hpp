// The AVX-512 intrinsics for the fast path's vector kernels (fast_sampler_avx512.cpp,
// fast_contour.cpp). Those are compiled for AVX-512 by function attribute only and run where
// FastSampler::cpu_has_avx512() says the CPU has it. Include from a .cpp only: the diagnostics
// below stay off for the rest of that file.
#pragma once

#if defined(__x86_64__)
// GCC 12's AVX-512 intrinsics pass _mm512_undefined_epi32() as the unused source of their
// unmasked forms, which -Wuninitialized reports at every call (not our variables).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#endif
