// The DEM contact law of a block (lib/dem_contact_law.hpp), checked against itself where the
// code promises equal bits: the fast law against the full one for every contact the fast law
// keeps, and a whole block against the same contacts one at a time (lane width and position in
// the block must not matter), for every variant a model runs (history or not, the spring
// advanced or only re-evaluated, capped or LAMMPS sliding).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "dem_contact_law.hpp"

using namespace sj;

namespace {

// Contacts of unit spheres: overlaps up to 1e-3, velocities ~1e-4, springs in the tangent
// plane of the previous normal, most of them well inside Coulomb's cone and a few beyond it
// (which slide) or turned by a large angle (both left to the full law by the fast one).
BlockIn random_block(unsigned seed, size_t m) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  BlockIn in{};
  for (size_t b = 0; b < m; ++b) {
    double nx = u(g), ny = u(g), nz = u(g);
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    nx /= len, ny /= len, nz /= len;
    const double r = 1 - 1e-3 * (0.5 + 0.5 * u(g));
    in.dx[b] = r * nx, in.dy[b] = r * ny, in.dz[b] = r * nz;
    in.sigma[b] = 1, in.ri[b] = 0.5, in.rj[b] = 0.5;
    in.vx[b] = 1e-4 * u(g), in.vy[b] = 1e-4 * u(g), in.vz[b] = 1e-4 * u(g);
    in.ax[b] = 1e-4 * u(g), in.ay[b] = 1e-4 * u(g), in.az[b] = 1e-4 * u(g);
    in.ux[b] = 1e-4 * u(g), in.uy[b] = 1e-4 * u(g), in.uz[b] = 1e-4 * u(g);
    in.bx[b] = 1e-4 * u(g), in.by[b] = 1e-4 * u(g), in.bz[b] = 1e-4 * u(g);
    // a spring in the plane of a normal tilted by a small angle (every 8th: a large one)
    const double tilt = b % 8 == 7 ? 0.2 : 1e-4;
    const double mx = nx + tilt * u(g), my = ny + tilt * u(g), mz = nz + tilt * u(g);
    double sx = u(g), sy = u(g), sz = u(g);
    const double mm = mx * mx + my * my + mz * mz, sm = (sx * mx + sy * my + sz * mz) / mm;
    sx -= sm * mx, sy -= sm * my, sz -= sm * mz;
    const double size = b % 5 == 4 ? 5e-3 : 1e-5;  // every 5th: far beyond mu |F_n| / kt
    in.sx[b] = size * sx, in.sy[b] = size * sy, in.sz[b] = size * sz;
  }
  return in;
}

const Law kLaw{1.0, 2.0 / 7.0, 0.5, 1e-3, 0.05, 0.02, true};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The output rows of contact a of `x` and contact b of `y`, bit for bit.
void expect_same_row(const BlockOut& x, size_t a, const BlockOut& y, size_t b, const char* what) {
  for (auto row : kOutRows) EXPECT_TRUE(same_bits((x.*row)[a], (y.*row)[b])) << what << ": contact " << a;
}

template <bool kHistory, bool kAdvance, bool kLammpsRule>
void fast_agrees_with_full(unsigned seed) {
  const size_t m = kBlock;
  const BlockIn in = random_block(seed, m);
  BlockOut fast{}, full{};
  contact_law<true, kHistory, kAdvance, kLammpsRule, true>(kLaw, in, m, fast);
  contact_law<true, kHistory, kAdvance, kLammpsRule, false>(kLaw, in, m, full);
  size_t kept = 0, slid = 0;
  for (size_t b = 0; b < m; ++b) {
    slid += full.sliding[b] != 0;
    if (fast.redo[b] != 0) continue;  // left to the full law
    ++kept;
    EXPECT_EQ(full.sliding[b], 0) << "the fast law kept a contact that slides: " << b;
    expect_same_row(fast, b, full, b, "fast against full");
  }
  // Both kinds of contact are in the block: the check covers the fast law and its hand-off
  // (without a spring, velocities of 1e-4 slide nowhere: the dashpot alone is far below mu F_n).
  EXPECT_GT(kept, m / 2);
  if (kHistory) {
    EXPECT_GT(slid, 0u);
  }
}

template <bool kTangential, bool kHistory, bool kAdvance, bool kLammpsRule>
void block_agrees_with_one_at_a_time(unsigned seed) {
  const size_t m = kBlock;
  const BlockIn in = random_block(seed, m);
  BlockOut whole{};
  contact_law<kTangential, kHistory, kAdvance, kLammpsRule, false>(kLaw, in, m, whole);
  for (size_t b = 0; b < m; ++b) {
    BlockIn one{};
    for (auto row : kInRows) (one.*row)[0] = (in.*row)[b];
    BlockOut out{};
    contact_law<kTangential, kHistory, kAdvance, kLammpsRule, false>(kLaw, one, 1, out);
    expect_same_row(out, 0, whole, b, "one contact against the block");
  }
}

}  // namespace

TEST(DemLaw, FastLawGivesTheFullLawsBitsWhereItHolds) {
  for (unsigned seed : {1u, 2u, 3u}) {
    fast_agrees_with_full<true, true, false>(seed);   // capped spring, advanced
    fast_agrees_with_full<true, true, true>(seed);    // LAMMPS sliding, advanced
    fast_agrees_with_full<true, false, false>(seed);  // re-evaluation without a step
    fast_agrees_with_full<true, false, true>(seed);
    fast_agrees_with_full<false, false, false>(seed);  // tangential dashpot, no history
  }
}

TEST(DemLaw, ABlockGivesTheBitsOfItsContactsOneAtATime) {
  for (unsigned seed : {4u, 5u}) {
    block_agrees_with_one_at_a_time<false, false, false, false>(seed);  // normal force only
    block_agrees_with_one_at_a_time<true, false, false, false>(seed);
    block_agrees_with_one_at_a_time<true, true, true, false>(seed);
    block_agrees_with_one_at_a_time<true, true, true, true>(seed);
    block_agrees_with_one_at_a_time<true, true, false, false>(seed);
  }
}

TEST(DemLaw, ASlidingContactIsAtTheCoulombLimitAndItsSpringCapped) {
  // The physics the bit checks rely on: where the full law says "sliding", |F_t| = mu |F_n|
  // (to round-off) and, capped, kt |s| <= mu |F_n|.
  const BlockIn in = random_block(6, kBlock);
  BlockOut out{};
  contact_law<true, true, true, false, false>(kLaw, in, kBlock, out);
  size_t slid = 0;
  for (size_t b = 0; b < kBlock; ++b) {
    const double ft = std::sqrt(out.ftx[b] * out.ftx[b] + out.fty[b] * out.fty[b] + out.ftz[b] * out.ftz[b]);
    const double limit = kLaw.mu * std::fabs(out.fn[b]);
    const double s = std::sqrt(out.sx[b] * out.sx[b] + out.sy[b] * out.sy[b] + out.sz[b] * out.sz[b]);
    EXPECT_LE(ft, limit * (1 + 1e-12)) << b;
    if (out.sliding[b] != 0) {
      ++slid;
      EXPECT_NEAR(ft, limit, 1e-12 * limit) << b;
      EXPECT_LE(kLaw.kt * s, limit * (1 + 1e-12)) << b;
    }
  }
  EXPECT_GT(slid, 0u);
}
