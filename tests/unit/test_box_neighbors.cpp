// Box geometry and neighbour search: cell lists against brute force at many tilts,
// exactly at a box flip, in tiny boxes; Verlet lists under shear; strain bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include "box.hpp"
#include "neighbors.hpp"
#include "random.hpp"

using namespace sj;

namespace {
Positions random_positions(const Box& box, int n, uint64_t seed) {
  Rng rng(seed, "test-positions");
  Positions p;
  for (int i = 0; i < n; ++i) p.push_back(box.cartesian(Vec3(rng.uniform(), rng.uniform(), rng.uniform())));
  return p;
}

// Pair distances (sorted), the physical content of a neighbour list.
std::vector<std::tuple<int, int, long>> keyed(const Box& box, const Positions& pos, std::vector<PairImage> pairs) {
  std::vector<std::tuple<int, int, long>> out;
  for (const auto& p : pairs) {
    const double r = (pos[p.j] - pos[p.i] + box.image(p.shift)).norm();
    out.emplace_back(p.i, p.j, std::lround(r * 1e9));
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST(Box, FractionalRoundTripAndVolume) {
  Box b(3, 4, 5, 0.5, 1.2, -0.7);
  EXPECT_NEAR(b.volume(), 60, 1e-12);
  const Vec3 r(1.1, -2.3, 7.9);
  EXPECT_LT((b.cartesian(b.fractional(r)) - r).norm(), 1e-14);
  EXPECT_LT((b.h() * b.h_inv() - Mat3::Identity()).norm(), 1e-14);
}

TEST(Box, StrainIsKeptExactlyNotAccumulated) {
  Box b = Box::cubic(10);
  double gamma = 0;
  // A million steps of 5e-12 then many of 5e-5: the tilt is recomputed from gamma.
  for (int k = 0; k < 1000000; ++k) gamma += 5e-12;
  b.set_shear_strain(gamma);
  EXPECT_NEAR(b.xz(), gamma * 10, 1e-18);
  b.set_shear_strain(0.73);  // 7.3 in a box of 10: reduced to -2.7 (one flip)
  EXPECT_NEAR(b.xz(), -2.7, 1e-12);
  EXPECT_DOUBLE_EQ(b.shear_strain(), 0.73);
  EXPECT_TRUE(b.is_reduced());
  EXPECT_TRUE(b.attach_shear_strain(1.73));  // another whole flip: same lattice
  EXPECT_FALSE(b.attach_shear_strain(0.5));
}

TEST(Box, MinimumImageMatchesBruteForceAtAnyTilt) {
  for (double tilt : {0.0, 0.3, 0.5, -0.5, 0.9, 2.7}) {
    Box b(4, 5, 6, 0.0, tilt * 4, 0.0);
    Rng rng(3, "mi");
    for (int t = 0; t < 200; ++t) {
      const Vec3 d(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
      const Vec3 mi = b.minimum_image(d);
      double best = 1e300;
      for (int i = -16; i <= 16; ++i)
        for (int j = -6; j <= 6; ++j)
          for (int k = -6; k <= 6; ++k) best = std::min(best, (d + b.image(Int3(i, j, k))).norm());
      EXPECT_NEAR(mi.norm(), best, 1e-12) << "tilt " << tilt;
    }
  }
}

TEST(Box, FlipLeavesTheLatticeUnchanged) {
  Box a(5, 5, 5, 0, 2.5, 0), b(5, 5, 5, 0, -2.5, 0);  // exactly at a flip
  const Vec3 d(1.3, -0.4, 2.2);
  EXPECT_NEAR(a.minimum_image(d).norm(), b.minimum_image(d).norm(), 1e-14);
  Box c(5, 5, 5, 0, 3.7, 0);
  EXPECT_NEAR(c.reduced().xz(), -1.3, 1e-14);
  EXPECT_NEAR(c.minimum_image(d).norm(), c.reduced().minimum_image(d).norm(), 1e-14);
}

struct GridCase {
  Box box;
  int n;
  double rc;
};

TEST(Neighbors, CellListEqualsBruteForce) {
  std::vector<GridCase> cases = {
      {Box::cubic(8), 300, 1.0},
      {Box(8, 8, 8, 0, 2.0, 0), 300, 1.0},
      {Box(8, 8, 8, 0, 4.0, 0), 300, 1.0},   // exactly at the flip, xz = lx/2
      {Box(8, 8, 8, 0, -4.0, 0), 300, 1.0},  // the other side of it
      {Box(8, 8, 8, 0, 6.5, 0), 300, 1.0},   // unreduced tilt, still correct
      {Box(7, 9, 6, 1.5, -2.0, 0.8), 250, 1.3},
      {Box::cubic(1.6), 2, 1.0},  // box smaller than 2 rc: images within rc
      {Box(1.5, 1.5, 1.5, 0, 0.75, 0), 4, 1.0},
      {Box::cubic(2.4), 13, 1.0},
      {Box(10, 10, 10, 0, 3, 0), 200, 3.4},  // few cells
  };
  int k = 0;
  for (const auto& c : cases) {
    const Positions pos = random_positions(c.box, c.n, 11 + k++);
    const auto fast = keyed(c.box, pos, neighbor_pairs(c.box, pos, c.rc));
    const auto slow = keyed(c.box, pos, neighbor_pairs_brute(c.box, pos, c.rc));
    EXPECT_EQ(fast.size(), slow.size()) << "case " << k;
    EXPECT_TRUE(fast == slow) << "case " << k;
  }
}

TEST(Neighbors, FlipGivesIdenticalPairDistances) {
  Box a(8, 8, 8, 0, 4.0, 0), b(8, 8, 8, 0, -4.0, 0);
  const Positions pos = random_positions(a, 300, 5);
  auto da = keyed(a, pos, neighbor_pairs(a, pos, 1.2));
  auto db = keyed(b, pos, neighbor_pairs(b, pos, 1.2));
  EXPECT_TRUE(da == db);
}

TEST(Neighbors, PairsPerParticleDoNotGrowWithN) {
  // At fixed density the list holds ~ (rho/2)(4 pi/3) rc^3 pairs per particle whatever N
  // (no pair counted twice, no image beyond the minimum one): 5.65 at rho 0.8, rc 1.5.
  std::vector<double> per;
  for (int n : {500, 4000}) {
    const Box b = Box::cubic(std::cbrt(n / 0.8));
    const auto pos = random_positions(b, n, 1);
    per.push_back((double)neighbor_pairs(b, pos, 1.5).size() / n);
  }
  EXPECT_NEAR(per[0], per[1], 0.1 * per[1]);
  const double expected = 0.5 * 0.8 * 4 * M_PI / 3 * 1.5 * 1.5 * 1.5;
  EXPECT_NEAR(per[1], expected, 0.1 * expected);
}

TEST(Neighbors, BuildTimeIsLinearInN) {
  // The cost itself: building the list at N = 2000 and 16000 at the same density (best of 3
  // each, against the noise of a busy machine), the time per particle may not grow by 3
  // (about 1 for a cell list; 8 for the O(N^2) search over every pair).
  auto best_seconds_per_particle = [](int n) {
    const Box b = Box::cubic(std::cbrt(n / 0.8));
    const auto pos = random_positions(b, n, 2);
    double best = 1e300;
    size_t pairs = 0;
    for (int run = 0; run < 3; ++run) {
      const auto start = std::chrono::steady_clock::now();
      pairs += neighbor_pairs(b, pos, 1.5).size();
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    EXPECT_GT(pairs, (size_t)n);  // the list was really built
    return best / n;
  };
  const double small = best_seconds_per_particle(2000), large = best_seconds_per_particle(16000);
  RecordProperty("time_ratio_per_particle", std::to_string(large / small));
  EXPECT_LT(large / small, 3.0) << "per particle: " << small * 1e9 << " ns at N = 2000, " << large * 1e9
                                << " ns at N = 16000";
}

TEST(Random, StreamsAreReproducibleAndDistinct) {
  Rng a(42, "x", 3), b(42, "x", 3), c(42, "y", 3), d(42, "x", 4);
  const uint64_t va = a.next();
  EXPECT_EQ(va, b.next());
  EXPECT_NE(va, c.next());
  EXPECT_NE(va, d.next());
  Rng u(1, "uniform");
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    s += x, s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(s2 / n - (s / n) * (s / n), 1.0 / 12, 0.002);
}
