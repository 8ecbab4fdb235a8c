#pragma once
// The hot loops are plain C++ written so that GCC vectorises them. With GCC on x86-64
// each is also built for AVX2 and for x86-64-v4 (AVX-512) beside the baseline, and the
// best variant is picked when the program loads (an ifunc), so one binary runs on any
// x86-64 and uses what the CPU has. Elsewhere (and under ThreadSanitizer, which does
// not support ifuncs) only the baseline is built.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_THREAD__) && !defined(__SANITIZE_ADDRESS__)
#define FOVEA_SDOF_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define FOVEA_SDOF_CLONES
#endif
