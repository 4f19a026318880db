// Physics tests of contacts, bond order and fabric (lib/contacts_fabric, lib/bond_order,
// behind fabric): crystal Q6 and fabric, built anisotropy, random bonds, rattler rules on
// hand-made cases, local Q6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "bond_order.hpp"
#include "contacts_fabric.hpp"
#include "lattices.hpp"

using namespace sj;
using namespace sj::fixtures;

// ---------------------------------------------------------------- contacts, Q6, fabric

TEST(Fabric, PerfectCrystalsQ6ZAndIsotropicFabric) {
  struct Case {
    const char* name;
    Lattice l;
    double z;
    std::string ref;
  };
  const std::vector<Case> cases = {
      {"fcc", fcc(4), 12, "FCC ([0-9.]+)"},
      {"hcp", hcp(6, 4, 4), 12, "HCP ([0-9.]+)"},
      {"bcc", bcc(5), 8, "BCC with 8 neighbours ([0-9.]+)"},
      {"sc", sc(6), 6, "simple cubic ([0-9.]+)"},
  };
  for (const Case& c : cases) {
    const double q6_ref = reference_value(c.ref);
    ASSERT_TRUE(std::isfinite(q6_ref)) << c.name << ": reference value not found";
    const ContactAnalysis a = analyse_contacts(c.l.box, c.l.pos, c.l.diameter, 1e-6, RattlerRule::iterative);
    EXPECT_NEAR(a.z, c.z, 1e-12) << c.name;
    EXPECT_NEAR(a.q6, q6_ref, 1e-5) << c.name;
    RecordProperty(std::string("q6_") + c.name, std::to_string(a.q6));
    EXPECT_NEAR(a.fabric.anisotropy, 0, 1e-12) << c.name;
    EXPECT_NEAR(a.fabric.eigenvalues.sum(), c.z, 1e-9) << c.name;  // trace R = Z
    EXPECT_EQ(a.rattlers.count, 0) << c.name;
    EXPECT_NEAR(a.z_non_rattler, c.z, 1e-12) << c.name;
    ASSERT_EQ(a.distribution.size(), (size_t)c.z + 1);
    EXPECT_NEAR(a.distribution.back(), 1.0, 1e-12) << c.name;
  }
  // BCC with the second shell (at 2/sqrt(3) sigma) in the bonds: 14 neighbours.
  const Lattice b = bcc(5);
  const ContactAnalysis a = analyse_contacts(b.box, b.pos, b.diameter, 1e-6, RattlerRule::iterative, 1.2);
  EXPECT_NEAR(a.q6, reference_value("with 14 neighbours ([0-9.]+)"), 1e-5);
  EXPECT_EQ(a.q6_bonds, 7L * (long)b.pos.size());
}

TEST(Fabric, BuiltAnisotropyRecovered) {
  // Dimers along the 12 icosahedral directions (isotropic part, exactly I/3 per bond)
  // plus a fraction f along u: R ~ (1 - f)/3 I + f u u^T, so the anisotropy is f and the
  // first principal direction is u. In a sheared box, to exercise the tilt.
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  for (double f : {0.0, 0.25, 0.6}) {
    std::vector<Vec3> dirs;
    const std::vector<Vec3> ico = icosahedron();
    const int iso = 12 * 40, along = (int)std::lround(iso * f / (1 - f));
    for (int k = 0; k < iso; ++k) dirs.push_back(ico[(size_t)k % 12]);
    for (int k = 0; k < along; ++k) dirs.push_back(k % 2 ? axis : Vec3(-axis));
    const Lattice l = dimers(dirs, std::vector<double>(dirs.size(), 0.0), 5.0);
    const ContactAnalysis a = analyse_contacts(l.box, l.pos, l.diameter, 1e-9, RattlerRule::iterative);
    ASSERT_EQ(a.contacts, (long)dirs.size());
    const double f_built = (double)along / (double)(iso + along);
    EXPECT_NEAR(a.fabric.anisotropy, f_built, 1e-9) << "f = " << f;
    if (f > 0) {
      EXPECT_NEAR(std::fabs(a.fabric.directions.col(0).dot(axis)), 1.0, 1e-9);
    }
    EXPECT_EQ(a.rattlers.count, (long)l.pos.size());  // dimers cannot carry load
  }
}

TEST(Fabric, RandomBondsGiveQ6NearInverseSqrtBonds) {
  // For independent random bond directions <Q6^2> = 1 / N_bonds exactly.
  std::mt19937_64 rng(21);
  std::normal_distribution<double> gauss;
  const int m = 343, trials = 30;
  double mean_q2_m = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<Vec3> dirs;
    for (int k = 0; k < m; ++k) dirs.push_back(Vec3(gauss(rng), gauss(rng), gauss(rng)));
    const Lattice l = dimers(dirs, std::vector<double>(m, 0.0));
    const ContactAnalysis a = analyse_contacts(l.box, l.pos, l.diameter, 1e-9, RattlerRule::table1);
    ASSERT_EQ(a.q6_bonds, m);
    mean_q2_m += a.q6 * a.q6 * m / trials;
  }
  EXPECT_NEAR(mean_q2_m, 1.0, 0.3);
  RecordProperty("mean_q6sq_times_bonds", std::to_string(mean_q2_m));  // the spread of one trial is ~ sqrt(2/13)
}

TEST(Rattlers, HalfSpaceRuleOnHandMadeCases) {
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const double s = 1 / std::sqrt(3.0);
  const std::vector<Vec3> tetra = {Vec3(s, s, s), Vec3(s, -s, -s), Vec3(-s, s, -s), Vec3(-s, -s, s)};
  EXPECT_FALSE(in_one_half_space(tetra));                          // caged by four
  EXPECT_TRUE(in_one_half_space({tetra[0], tetra[1], tetra[2]}));  // three never cage
  EXPECT_FALSE(in_one_half_space({x, -x, y, -y, z, -z}));          // simple cubic
  EXPECT_TRUE(in_one_half_space({x, -x, y, -y, z}));               // free to move along -z
  EXPECT_TRUE(in_one_half_space({x, -x, y, -y}));                  // coplanar: free along z
  // Four in the upper hemisphere, however spread.
  EXPECT_TRUE(in_one_half_space({Vec3(1, 0, 0.1).normalized(), Vec3(-1, 0, 0.1).normalized(),
                                 Vec3(0, 1, 0.1).normalized(), Vec3(0, -1, 0.1).normalized()}));
  // Tipping one below the equator cages it.
  EXPECT_FALSE(in_one_half_space({Vec3(1, 0, 0.1).normalized(), Vec3(-1, 0, 0.1).normalized(),
                                  Vec3(0, 1, 0.1).normalized(), Vec3(0, -1, 0.1).normalized(), -z}));
}

TEST(Rattlers, IterativeRemovalCascades) {
  // Simple cubic with one vacancy: its 6 neighbours can move into it (contacts all in a
  // closed half space). Removing them frees the next ones along the same lines, and so
  // on: the marginal SC crystal loses every sphere. One pass of the Z <= 3 rule sees none.
  Lattice l = sc(5);
  l.pos.erase(l.pos.begin()), l.diameter.pop_back();
  const int n = (int)l.pos.size();
  const std::vector<Contact> c = find_contacts(l.box, l.pos, l.diameter, 1e-6);
  const Rattlers it = find_rattlers(n, c, RattlerRule::iterative);
  EXPECT_EQ(it.count, n);
  EXPECT_GT(it.passes, 2);
  RecordProperty("sc_vacancy_passes", std::to_string(it.passes));
  EXPECT_EQ(find_rattlers(n, c, RattlerRule::table1).count, 0);

  // FCC with a vacancy: its neighbours keep 11 contacts and stay caged.
  Lattice f = fcc(3);
  f.pos.erase(f.pos.begin()), f.diameter.pop_back();
  const std::vector<Contact> cf = find_contacts(f.box, f.pos, f.diameter, 1e-6);
  EXPECT_EQ(find_rattlers((int)f.pos.size(), cf, RattlerRule::iterative).count, 0);

  // A lone tetrahedron of touching spheres: 3 contacts each, rattlers by both rules.
  const double e = 1 / std::sqrt(8.0);
  Positions tetra;
  for (const Vec3& v : {Vec3(e, e, e), Vec3(e, -e, -e), Vec3(-e, e, -e), Vec3(-e, -e, e)})
    tetra.push_back(Vec3(3, 3, 3) + v);
  const Box big = Box::cubic(6);
  const std::vector<Contact> ct = find_contacts(big, tetra, std::vector<double>(4, 1.0), 1e-6);
  ASSERT_EQ(ct.size(), 6u);
  EXPECT_EQ(find_rattlers(4, ct, RattlerRule::table1).count, 4);
  EXPECT_EQ(find_rattlers(4, ct, RattlerRule::iterative).count, 4);
}

TEST(Fabric, Table1RuleCountsFullZOfNonRattlers) {
  // Dimers (Z = 1) next to an FCC block: table1 rattlers are exactly the dimer spheres.
  Lattice f = fcc(3);
  const int crystal_n = (int)f.pos.size();
  f.box = Box(f.box.lx(), f.box.ly(), f.box.lz() + 10);  // FCC loses periodicity in z
  f.pos.push_back(Vec3(1, 1, f.box.lz() - 5)), f.pos.push_back(Vec3(2, 1, f.box.lz() - 5));
  f.diameter.assign(f.pos.size(), 1.0);
  const ContactAnalysis a = analyse_contacts(f.box, f.pos, f.diameter, 1e-6, RattlerRule::table1);
  EXPECT_EQ(a.rattlers.count, 2);
  EXPECT_GT(a.z_non_rattler, 4.0);
  EXPECT_NEAR(a.rattler_fraction, 2.0 / (crystal_n + 2), 1e-12);
}

TEST(Fabric, LocalQ6OfCrystalsEqualsGlobalAndDimersGiveOne) {
  // In a perfect crystal every sphere sees the same shell: local q6 = global Q6 for each.
  for (const auto& [l, ref] : {std::pair<Lattice, std::string>{fcc(3), "FCC ([0-9.]+)"},
                               std::pair<Lattice, std::string>{bcc(4), "BCC with 8 neighbours ([0-9.]+)"}}) {
    const std::vector<double> q = local_bond_order(l.box, l.pos, 1.0 + 1e-6, 6);
    for (double qi : q) ASSERT_NEAR(qi, reference_value(ref), 1e-5);
    const ContactAnalysis a = analyse_contacts(l.box, l.pos, l.diameter, 1e-6, RattlerRule::table1, 0, true);
    EXPECT_NEAR(a.q6_local, a.q6, 1e-9);
  }
  // A sphere with a single bond: sum_m |Y_6m|^2 = 13 / 4 pi, so q6 = 1 exactly, whatever
  // the direction; an unbonded sphere has none (NaN), and the analysis leaves it out.
  const Lattice d = dimers({Vec3(1, 2, 3), Vec3(-2, 0.5, 1)}, {0.0, 0.0});
  const std::vector<double> q = local_bond_order(d.box, d.pos, 1.0 + 1e-6, 6);
  for (double qi : q) EXPECT_NEAR(qi, 1.0, 1e-12);
  std::vector<double> far = local_bond_order(Box::cubic(10), {Vec3(1, 1, 1), Vec3(5, 5, 5)}, 1.5, 6);
  EXPECT_TRUE(std::isnan(far[0]) && std::isnan(far[1]));
}
