// Hard-sphere Monte Carlo: exact small cases (detailed balance), bond-order references
// for ideal crystals, and the fluid generator (no overlaps, no crystal).
#include "bond_order.hpp"
#include "errors.hpp"
#include "hard_sphere_fluid.hpp"
#include "hard_sphere_mc.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
        for (const Vec3& b : {Vec3(0, 0, 0), Vec3(0.5, ly / 2, 0), Vec3(0.5, ly / 6, c / 2), Vec3(0, 2 * ly / 3, c / 2)})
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
  EXPECT_THROW(generate_fluid(req, nullptr), NotDoneError);
}
