// Vector lanes without intrinsics (GCC/Clang vector extensions), the function clones that run
// them as wide as the processor allows, and the two operations whose order fixes the bits: the
// end of a four-lane sum and the lane shuffles.
//
// On x86-64 a function marked SJ_VECTOR_CLONES is compiled three times, for x86-64-v4
// (AVX-512), x86-64-v3 (AVX2) and the baseline (SSE2), and the loader picks one at run time. Lanes4
// is then one AVX register, or two SSE2 registers. Contraction of a * b + c into a fused
// multiply-add is off: lane for lane the arithmetic is that of the scalar code, and every sum
// of lanes ends in the one order of fixed_sum(), so every clone gives the same bits on every
// x86-64 (tests/determinism.bats builds each clone alone, and with Clang, and compares).
//
// Compilers. GCC (>= 10): as above. Clang ignores GCC's optimize("fp-contract=off") and
// contracts by default; here it gets `#pragma STDC FP_CONTRACT OFF` for the rest of every file
// that includes this header and __builtin_shufflevector for the shuffles, but no clones (Clang
// 14 cannot clone templates): one version for its -march target, with the same bits (tested).
// Any other compiler is refused: nothing here has been checked with it.
// Build switches (for the determinism test): -DSJ_NO_CLONES compiles one version for the
// compiler's -march target (with -march=x86-64-v3 that is the AVX2 clone alone).
#pragma once
#include <cstring>

#if !defined(__GNUC__)
#error "shearjam needs GCC or Clang: its vector lanes are GCC/Clang vector extensions"
#endif
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif __GNUC__ < 10
#error "shearjam needs GCC 10 or later (target_clones with arch=x86-64-v3/v4)"
#endif

namespace sj {

typedef double Lanes4 __attribute__((vector_size(32)));
typedef long long Index4 __attribute__((vector_size(32)));

// Unaligned loads and stores. (Vectors pass by reference: no vector arguments or return
// values in the baseline clone's ABI.)
__attribute__((always_inline)) inline void load4(const double* p, Lanes4& v) { std::memcpy(&v, p, sizeof v); }
__attribute__((always_inline)) inline void store4(double* p, const Lanes4& v) { std::memcpy(p, &v, sizeof v); }

// The end of every four-lane sum, in one order: (s0 + s1) + (s2 + s3). A scalar tail (the
// elements after the last whole vector) is added to s0 in order before this. Changing this
// order changes the last bits of every energy, stress and CG step.
__attribute__((always_inline)) inline double fixed_sum(double s0, double s1, double s2, double s3) {
  return (s0 + s1) + (s2 + s3);
}
__attribute__((always_inline)) inline double fixed_sum(const Lanes4& s) { return fixed_sum(s[0], s[1], s[2], s[3]); }

// out = lanes A, B, C, D of the eight lanes (x0 x1 x2 x3 y0 y1 y2 y3): shuffle4<0, 4, 2, 6>(x, y,
// out) gives (x0, y0, x2, y2). Indices are compile-time constants, as both compilers' builtins
// need; the result is an out parameter, as for load4.
template <int A, int B, int C, int D>
__attribute__((always_inline)) inline void shuffle4(const Lanes4& x, const Lanes4& y, Lanes4& out) {
  static_assert(A >= 0 && A < 8 && B >= 0 && B < 8 && C >= 0 && C < 8 && D >= 0 && D < 8, "lane index out of range");
#if defined(__clang__)
  out = __builtin_shufflevector(x, y, A, B, C, D);
#else
  out = __builtin_shuffle(x, y, Index4{A, B, C, D});
#endif
}

}  // namespace sj

#if defined(__clang__)
// Clang (14) does not clone function templates: one build for the -march target (the baseline
// unless told otherwise), contraction off by the pragma above.
#define SJ_VECTOR_CLONES
#elif defined(__x86_64__) && !defined(SJ_NO_CLONES)
#define SJ_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), optimize("fp-contract=off")))
#else  // one build for the target's own vectors, contraction off likewise
#define SJ_VECTOR_CLONES __attribute__((optimize("fp-contract=off")))
#endif
