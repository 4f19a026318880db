// Vector lanes without intrinsics (GCC/Clang vector extensions), and the function clones
// that run them as wide as the processor allows.
//
// On x86-64 a function marked SJ_VECTOR_CLONES is compiled three times, for x86-64-v4
// (AVX-512), x86-64-v3 (AVX2) and the baseline (SSE2), and the loader picks one at run time. Lanes4
// is then one AVX register, or two SSE2 registers. Contraction of a * b + c into a fused
// multiply-add is off in the clones: lane for lane the arithmetic is that of the scalar
// code, so every clone gives the same bits on every x86-64.
#pragma once
#include <cstring>

namespace sj {

typedef double Lanes4 __attribute__((vector_size(32)));
typedef long long Index4 __attribute__((vector_size(32)));

// Unaligned loads and stores. (Vectors pass by reference: no vector arguments or return
// values in the baseline clone's ABI.)
__attribute__((always_inline)) inline void load4(const double* p, Lanes4& v) { std::memcpy(&v, p, sizeof v); }
__attribute__((always_inline)) inline void store4(double* p, const Lanes4& v) { std::memcpy(p, &v, sizeof v); }

}  // namespace sj

#if defined(__x86_64__)
#define SJ_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), optimize("fp-contract=off")))
#else  // elsewhere one build for the target's own vectors, contraction off likewise
#define SJ_VECTOR_CLONES __attribute__((optimize("fp-contract=off")))
#endif
