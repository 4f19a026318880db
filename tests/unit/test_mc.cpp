// Hard-sphere Monte Carlo: exact small cases (detailed balance), bond-order references
// for ideal crystals, and the fluid generator (no overlaps, no crystal).
#include <gtest/gtest.h>

#include <cmath>

#include "bond_order.hpp"
#include "errors.hpp"
#include "hard_sphere_fluid.hpp"
#include "hard_sphere_mc.hpp"
#include "random.hpp"
#include "time_series.hpp"

using namespace sj;

TEST(HardSphereMC, TwoSpheresSampleTheExactPairDistribution) {
  // Two unit spheres in a periodic cube of side L: the stationary distribution of the
  // minimum-image separation is uniform over the cell minus the excluded sphere r < 1.
  // The fraction with r < R (R <= L/2) is (4 pi / 3)(R^3 - 1) / (L^3 - 4 pi / 3).
  const double L = 3.0, R = 1.3;
  HardSphereMC mc(Box::cubic(L), {Vec3(0.2, 0.2, 0.2), Vec3(1.7, 1.7, 1.7)}, {1.0, 1.0}, 17);
  long inside = 0, samples = 0;
  for (int s = 0; s < 400000; ++s) {
    mc.sweep(0.9);
    const Vec3 d = mc.box().minimum_image(mc.positions()[1] - mc.positions()[0]);
    ASSERT_GE(d.norm(), 1.0);
    inside += d.norm() < R;
    ++samples;
  }
  const double expected = 4 * M_PI / 3 * (R * R * R - 1) / (L * L * L - 4 * M_PI / 3);
  const double frac = (double)inside / samples;
  // Samples are correlated over a few sweeps; 5 naive sigmas with a factor 3 for that.
  const double sigma = 3 * std::sqrt(expected * (1 - expected) / samples);
  EXPECT_NEAR(frac, expected, 5 * sigma) << "expected " << expected;
}

namespace {
Positions lattice(const std::vector<Vec3>& basis, int m, double a) {
  Positions p;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        for (const Vec3& b : basis) p.push_back(a * (Vec3(i, j, k) + b));
  return p;
}
}  // namespace

TEST(BondOrder, IdealCrystalsGiveReferenceQ6) {
  // Reference values: shared/reference/README.md.
  const int m = 4;
  const Box box = Box::cubic(m);
  EXPECT_NEAR(global_bond_order(box, lattice({Vec3(0, 0, 0)}, m, 1), 1.2).q, 0.35355, 1e-5);
  const std::vector<Vec3> fcc = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  EXPECT_NEAR(global_bond_order(box, lattice(fcc, m, 1), 0.8).q, 0.57452, 1e-5);
  const std::vector<Vec3> bcc = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5)};
  EXPECT_NEAR(global_bond_order(box, lattice(bcc, m, 1), 0.9).q, 0.62854, 1e-5);   // 8 neighbours
  EXPECT_NEAR(global_bond_order(box, lattice(bcc, m, 1), 1.05).q, 0.51069, 1e-5);  // 8 + 6
  // HCP: orthorhombic cell with 4 atoms, nearest-neighbour distance 1.
  const double c = std::sqrt(8.0 / 3);
  Positions hcp;
  const int nx = 4, ny = 3, nz = 3;
  const double ly = std::sqrt(3.0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const Vec3& b :
             {Vec3(0, 0, 0), Vec3(0.5, ly / 2, 0), Vec3(0.5, ly / 6, c / 2), Vec3(0, 2 * ly / 3, c / 2)})
          hcp.push_back(Vec3(i, j * ly, k * c) + b);
  EXPECT_NEAR(global_bond_order(Box(nx, ny * ly, nz * c), hcp, 1.1).q, 0.48476, 1e-5);
}

TEST(HardSphereFluid, NoOverlapsNoCrystalAndCarnahanStarlingNearContact) {
  FluidRequest req;
  req.n = 400;
  req.phi = 0.45;
  req.equil_sweeps = 500;
  req.sweeps = 600;
  req.seed = 3;
  const FluidResult r = generate_fluid(req, nullptr);
  EXPECT_GE(r.min_contact_ratio, 1.0);
  EXPECT_NEAR(packing_fraction(r.diameter, r.box), 0.45, 1e-12);
  // A random arrangement has Q6 ~ 1/sqrt(bonds); the start lattice (Q6 ~ 0.35-0.6) is gone.
  const BondOrder q = global_bond_order(r.box, r.position, 1.3);
  EXPECT_LT(q.q, 5 / std::sqrt((double)q.bonds));
  ASSERT_TRUE(r.pressure.has_value());
  EXPECT_NEAR(r.pressure->reduced_pressure, carnahan_starling(0.45), 4 * r.pressure->error + 0.02);
  EXPECT_GT(r.acceptance, 0.3);
  EXPECT_LT(r.acceptance, 0.5);
}

TEST(HardSphereFluid, CompressionAndExpansionKeepSpheresApart) {
  for (double phi : {0.05, 0.26, 0.55}) {
    FluidRequest req;
    req.n = 200;
    req.phi = phi;
    req.equil_sweeps = 100;
    req.sweeps = 20;
    req.seed = 4;
    const FluidResult r = generate_fluid(req, nullptr);
    EXPECT_GE(r.min_contact_ratio, 1.0) << phi;
    EXPECT_NEAR(packing_fraction(r.diameter, r.box), phi, 1e-12) << phi;
  }
}

TEST(HardSphereFluid, StalledCompressionIsRefused) {
  FluidRequest req;
  req.n = 100;
  req.phi = 0.59;
  req.equil_sweeps = 0;
  req.sweeps = 0;
  req.max_compress_sweeps = 5;
  req.compression = Compression::mc;
  EXPECT_THROW(generate_fluid(req, nullptr), NotDoneError);
  // Event-driven compression jams on the way at too fast a rate (g = 0.1 jams near 0.59).
  req.compression = Compression::md;
  req.phi = 0.60;
  req.md.rate = 0.1;
  EXPECT_THROW(generate_fluid(req, nullptr), NotDoneError);
}

// ---------------- correlated series: blocking error and transient detection ----------------

namespace {
// AR(1): x_t = a x_{t-1} + e_t with unit-variance noise. The variance of the mean of T
// samples is (1 / (1 - a)^2) / T for large T; the naive estimate is var(x) / T with
// var(x) = 1 / (1 - a^2): too small by (1 + a) / (1 - a) (19 at a = 0.9).
std::vector<double> ar1(double a, long t, uint64_t seed, double mean = 0) {
  Rng rng(seed, "ar1");
  std::vector<double> x((size_t)t);
  double v = rng.normal() / std::sqrt(1 - a * a);  // stationary from the start
  for (long k = 0; k < t; ++k) {
    v = a * v + rng.normal();
    x[(size_t)k] = mean + v;
  }
  return x;
}
}  // namespace

TEST(HardSphereFluid, RequestsThatCannotFitOrEndAreRefusedWithTheNumbers) {
  FluidRequest req;
  req.n = 2000;
  req.phi = 0.58;
  EXPECT_NO_THROW(check_fluid_cost(req, 8e9));  // the paper's N on an 8 GB machine
  const FluidCost c = fluid_cost(req);
  EXPECT_DOUBLE_EQ(c.bytes, 2000 * kFluidBytesPerSphereMd);  // phi > phi_start: the md route
  EXPECT_DOUBLE_EQ(c.moves, 2000.0 * 2000);                  // 1000 + 1000 sweeps
  req.n = 100000000;                                         // gen-hs -n 1e8 allocated for minutes
  try {
    check_fluid_cost(req, 23e9);
    FAIL() << "-n 1e8 accepted on a 23 GB machine";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "-n 100000000 needs about 130 GB of memory (1.3e+03 bytes a sphere), more than this "
                 "machine's 23 GB");
  }
  req.n = 9223372036854775807;
  EXPECT_THROW(check_fluid_cost(req, 1e15), UsageError);
  req.n = 2000;
  req.sweeps = 1000000000;  // fits in memory, but 2e12 moves: weeks
  try {
    check_fluid_cost(req, 8e9);
    FAIL() << "2e12 moves accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("2e+12 MC moves, about 9.26 days"), std::string::npos) << e.what();
  }
  req.phi = req.phi_start = 0.45;  // no compression: the MC route's smaller footprint
  EXPECT_DOUBLE_EQ(fluid_cost(req).bytes, 2000 * kFluidBytesPerSphereMc);
}

TEST(TimeSeries, BlockingErrorIsRightWhereTheNaiveErrorIsTooSmall) {
  const double a = 0.9;
  const long t = 1 << 14;
  const double exact = 1 / (1 - a) / std::sqrt((double)t);  // true standard error of the mean
  int covered = 0, naive_covered = 0;
  const int series = 200;
  double ratio_sum = 0;
  for (int s = 0; s < series; ++s) {
    const BlockingEstimate b = blocking_estimate(ar1(a, t, (uint64_t)s + 1));
    EXPECT_TRUE(b.plateau) << s;
    ratio_sum += b.error / exact;
    covered += std::fabs(b.mean) < 2 * b.error;
    naive_covered += std::fabs(b.mean) < 2 * b.naive_error;
    EXPECT_LT(b.naive_error, 0.35 * exact) << s;  // sqrt(1 / 19) = 0.23
  }
  // The blocking error is the true one on average (within 10 %), and 2-error intervals
  // cover the true mean ~95 % of the time; naive intervals about 35 %.
  EXPECT_NEAR(ratio_sum / series, 1.0, 0.1);
  EXPECT_GT(covered, 0.9 * series);
  EXPECT_LT(naive_covered, 0.6 * series);
}

TEST(TimeSeries, WhiteNoiseNeedsNoBlocking) {
  Rng rng(5, "white");
  std::vector<double> x(10000);
  for (double& v : x) v = rng.normal();
  const BlockingEstimate b = blocking_estimate(x);
  EXPECT_TRUE(b.plateau);
  EXPECT_NEAR(b.error / b.naive_error, 1.0, 0.15);
  EXPECT_NEAR(b.inefficiency(), 1.0, 0.3);
}

TEST(TimeSeries, ShortSeriesAreNotCalledConverged) {
  // 64 samples of a series correlated over ~100: no level can show uncorrelated blocks.
  const BlockingEstimate b = blocking_estimate(ar1(0.99, 64, 3));
  EXPECT_FALSE(b.plateau);
}

TEST(TimeSeries, InitialTransientIsDroppedAndTheMeanUnbiased) {
  // A relaxation from +3 with a decay of 300 samples on top of AR(1) noise (mean 10):
  // the plain mean of 8000 samples is biased by ~0.11 (about 3 of its errors), the
  // equilibrated one is not.
  int biased = 0, unbiased = 0;
  const int series = 40;
  for (int s = 0; s < series; ++s) {
    std::vector<double> x = ar1(0.5, 8000, 100 + (uint64_t)s, 10.0);
    for (size_t k = 0; k < x.size(); ++k) x[k] += 3 * std::exp(-(double)k / 300);
    const BlockingEstimate plain = blocking_estimate(x);
    const SeriesEstimate e = equilibrated_estimate(x);
    EXPECT_GE(e.discarded, 400) << s;
    biased += std::fabs(plain.mean - 10) > 2 * plain.error;
    unbiased += std::fabs(e.blocking.mean - 10) < 2 * e.blocking.error;
    EXPECT_FALSE(e.drifting) << s;
  }
  EXPECT_GT(biased, series / 2);
  EXPECT_GT(unbiased, 0.85 * series);
}

TEST(TimeSeries, ADriftThroughTheWholeRunIsFlagged) {
  std::vector<double> x = ar1(0.5, 4000, 9, 0.0);
  for (size_t k = 0; k < x.size(); ++k) x[k] += 2.0 * (double)k / (double)x.size();
  EXPECT_TRUE(equilibrated_estimate(x).drifting);
}
