// Reproducible random streams keyed by (seed, purpose, index), after HOOMD's
// counter-based streams: a run restarted at sweep k draws the same numbers as an
// uninterrupted one, and two purposes (say "placement" and "mc-sweep") never share a
// stream. Generator: xoshiro256** seeded through SplitMix64. Doubles are built from the
// top 53 bits ourselves, because std::uniform_real_distribution differs between
// standard libraries and would break byte-identical output across machines.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>

namespace sj {

inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// FNV-1a: a stable hash of the purpose label.
inline uint64_t label_hash(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

class Rng {
 public:
  Rng(uint64_t seed, const std::string& purpose, uint64_t index = 0) {
    uint64_t x = seed ^ splitmix64_once(label_hash(purpose)) ^ splitmix64_once(index + 0x51ed27);
    for (auto& s : s_) s = splitmix64(x);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() { return (double)(next() >> 11) * 0x1.0p-53; }
  // Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Uniform integer in [0, n), unbiased (Lemire's method with rejection).
  uint64_t below(uint64_t n) {
    const uint64_t limit = (0 - n) % n;
    for (;;) {
      const uint64_t x = next();
      const __uint128_t m = (__uint128_t)x * n;
      if ((uint64_t)m >= limit) return (uint64_t)(m >> 64);
    }
  }
  // Standard normal (Box-Muller, one of the pair).
  double normal() {
    double u1;
    do u1 = uniform();
    while (u1 <= 0);
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * uniform());
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64_once(uint64_t x) { return splitmix64(x); }
  uint64_t s_[4];
};

}  // namespace sj
