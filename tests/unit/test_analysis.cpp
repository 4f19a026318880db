// Physics tests of the structure analyses behind gofr, fabric and percolate: g(r) of an
// ideal gas and of FCC, a synthetic near-contact power law, crystal Q6 and fabric,
// rattler rules on hand-made cases, wrapping clusters, and 3D site percolation.
#include "bond_order.hpp"
#include "contacts_fabric.hpp"
#include "percolation.hpp"
#include "rdf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <regex>
#include <sstream>

using namespace sj;

namespace {

// Reference values live in the shared reference README, not in code: read them there.
double reference_value(const std::string& pattern) {
  std::ifstream in("/work/shared/reference/README.md");
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, std::regex(pattern))) return NAN;
  return std::stod(m[1]);
}

struct Lattice {
  Box box;
  Positions pos;
  std::vector<double> diameter;
};

// Crystal from a cubic/orthorhombic cell (cell lengths, basis in fractions), repeated.
Lattice crystal(const Vec3& cell, const std::vector<Vec3>& basis, int nx, int ny, int nz) {
  Lattice l;
  l.box = Box(cell[0] * nx, cell[1] * ny, cell[2] * nz);
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z)
        for (const Vec3& b : basis) l.pos.push_back(Vec3((x + b[0]) * cell[0], (y + b[1]) * cell[1], (z + b[2]) * cell[2]));
  l.diameter.assign(l.pos.size(), 1.0);
  return l;
}
// All with nearest-neighbour distance 1 = sigma.
Lattice fcc(int n) {
  const double a = std::sqrt(2.0);
  return crystal({a, a, a}, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, n, n, n);
}
Lattice hcp(int nx, int ny, int nz) {
  const double c = std::sqrt(8.0 / 3.0), s3 = std::sqrt(3.0);
  return crystal({1, s3, c}, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 1.0 / 6, 0.5}, {0, 2.0 / 3, 0.5}}, nx, ny, nz);
}
Lattice bcc(int n) {
  const double a = 2 / std::sqrt(3.0);
  return crystal({a, a, a}, {{0, 0, 0}, {0.5, 0.5, 0.5}}, n, n, n);
}
Lattice sc(int n) { return crystal({1, 1, 1}, {{0, 0, 0}}, n, n, n); }

// Isolated dimers on a coarse cubic grid (spacing 2.5 sigma), dimer k along dirs[k] with
// centre-to-centre distance 1 + gaps[k] <= 1.1: spheres of different dimers stay more
// than 1.4 sigma apart. (Kept dense: cell lists cost memory per cell, not per sphere.)
Lattice dimers(const std::vector<Vec3>& dirs, const std::vector<double>& gaps, double tilt_xz = 0) {
  const int m = (int)dirs.size();
  const int side = (int)std::ceil(std::cbrt((double)m) - 1e-9);
  const double spacing = 2.5;
  Lattice l;
  const double len = side * spacing;
  l.box = Box(len, len, len, 0, tilt_xz, 0);
  for (int k = 0; k < m; ++k) {
    const int x = k % side, y = (k / side) % side, z = k / (side * side);
    const Vec3 c = l.box.cartesian(Vec3((x + 0.5) / side, (y + 0.5) / side, (z + 0.5) / side));
    const Vec3 half = 0.5 * (1 + gaps[(size_t)k]) * dirs[(size_t)k].normalized();
    l.pos.push_back(c - half), l.pos.push_back(c + half);
  }
  l.diameter.assign(l.pos.size(), 1.0);
  return l;
}

// The 12 vertices of an icosahedron: a spherical 5-design, so sum u u^T = 4 I exactly.
std::vector<Vec3> icosahedron() {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v;
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-1.0, 1.0}) {
      v.push_back(Vec3(0, s1, s2 * g).normalized());
      v.push_back(Vec3(s1, s2 * g, 0).normalized());
      v.push_back(Vec3(s2 * g, 0, s1).normalized());
    }
  return v;
}

}  // namespace

// ---------------------------------------------------------------- g(r)

TEST(Rdf, IdealGasIsOneWithinError) {
  // Independent uniform points: g = 1 exactly in expectation, in a cubic and a sheared box.
  for (double tilt : {0.0, 3.7}) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    RdfRequest req;
    req.r_max = 3, req.dr = 0.1;
    RdfAccumulator acc(req);
    const Box box(10, 10, 10, 0, tilt, 0);
    for (int frame = 0; frame < 24; ++frame) {
      Positions pos;
      for (int i = 0; i < 1000; ++i) pos.push_back(box.cartesian(Vec3(u(rng), u(rng), u(rng))));
      acc.add_frame(box, pos, 1.0);
      acc.end_sample();
    }
    const RdfResult r = acc.result();
    EXPECT_EQ(r.samples, 24);
    double chi2 = 0;
    int bins = 0;
    for (size_t k = 0; k < r.lin_lo.size(); ++k) {
      if (r.lin_lo[k] < 0.5) continue;  // few pairs per frame: the error estimate is poor there
      const double z = (r.g_lin.mean[k] - 1) / r.g_lin.error[k];
      EXPECT_LT(std::fabs(z), 4.5) << "bin " << r.lin_lo[k] << " g = " << r.g_lin.mean[k];
      chi2 += z * z, ++bins;
    }
    EXPECT_NEAR(chi2 / bins, 1.0, 0.5) << "tilt " << tilt;
    RecordProperty(tilt == 0 ? "chi2_per_bin_cubic" : "chi2_per_bin_sheared", std::to_string(chi2 / bins));  // errors are right, not just g
  }
}

TEST(Rdf, FccShellCountsAndContactsCountedSeparately) {
  const Lattice l = fcc(4);
  RdfRequest req;
  req.r_max = 2.5, req.dr = 0.01;
  RdfAccumulator acc(req);
  acc.add_frame(l.box, l.pos, 1.0);
  acc.end_sample();
  const RdfResult r = acc.result();
  auto z_at = [&](double edge) -> double {
    for (size_t k = 0; k < r.lin_hi.size(); ++k)
      if (std::fabs(r.lin_hi[k] - edge) < 1e-9) return r.z_lin.mean[k];
    return NAN;
  };
  // Shells at 1, sqrt 2, sqrt 3, 2 hold 12, 6, 24, 12 neighbours.
  EXPECT_NEAR(z_at(1.05), 12, 1e-9);
  EXPECT_NEAR(z_at(1.45) - z_at(1.05), 6, 1e-9);
  EXPECT_NEAR(z_at(1.8) - z_at(1.45), 24, 1e-9);
  EXPECT_NEAR(z_at(2.05) - z_at(1.8), 12, 1e-9);
  // The first shell sits at r = sigma to rounding: those at or just inside it are in
  // z_contact and in no g bin below sigma.
  for (size_t k = 0; k < r.lin_hi.size(); ++k)
    if (r.lin_hi[k] <= 1 + 1e-12) {
      EXPECT_EQ(r.g_lin.mean[k], 0.0);
    }
  EXPECT_LE(r.z_contact, 12.0);
  EXPECT_EQ(r.z_overlap, 0.0);
  EXPECT_NEAR(r.min_ratio, 1.0, 1e-12);
}

TEST(Rdf, BoxFlipGivesIdenticalHistograms) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const Box a(8, 8, 8, 0, 2.5, 0), b(8, 8, 8, 0, 2.5 - 8, 0);
  Positions pos;
  for (int i = 0; i < 400; ++i) pos.push_back(a.cartesian(Vec3(u(rng), u(rng), u(rng))));
  RdfRequest req;
  req.r_max = 3.5, req.dr = 0.05;
  RdfAccumulator ra(req), rb(req);
  ra.add_frame(a, pos, 1.0), rb.add_frame(b, pos, 1.0);
  ra.end_sample(), rb.end_sample();
  const RdfResult x = ra.result(), y = rb.result();
  for (size_t k = 0; k < x.g_lin.mean.size(); ++k) EXPECT_NEAR(x.g_lin.mean[k], y.g_lin.mean[k], 1e-12);
}

TEST(Rdf, SyntheticPowerLawRecoveredOverFiveDecades) {
  // Dimers with gaps x distributed as x^(-alpha) on [1e-9, 1e-1], placed at the exact
  // quantiles (no sampling noise): near contact the shell volume is ~ dx, so g ~ x^(-alpha).
  const double alpha = 0.45, lo = 1e-9, hi = 1e-1, e = 1 - alpha;
  const int m = 20000;
  std::vector<Vec3> dirs;
  std::vector<double> gaps;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss;
  for (int k = 0; k < m; ++k) {
    const double q = (k + 0.5) / m;
    gaps.push_back(std::pow(std::pow(lo, e) + q * (std::pow(hi, e) - std::pow(lo, e)), 1 / e));
    dirs.push_back(Vec3(gauss(rng), gauss(rng), gauss(rng)));
  }
  // Ten frames of interleaved quantiles, all in one sample.
  RdfRequest req;
  req.r_max = 1.2, req.dr = 0.01, req.log_bins = true, req.per_decade = 5;
  RdfAccumulator acc(req);
  const int frames = 10;
  size_t spheres = 0;
  for (int f = 0; f < frames; ++f) {
    std::vector<Vec3> fd;
    std::vector<double> fg;
    for (int k = f; k < m; k += frames) fd.push_back(dirs[(size_t)k]), fg.push_back(gaps[(size_t)k]);
    const Lattice l = dimers(fd, fg, 7.0);
    acc.add_frame(l.box, l.pos, 1.0);
    spheres = l.pos.size();
  }
  acc.end_sample();
  const RdfResult r = acc.result();
  std::vector<double> x;
  for (size_t k = 0; k < r.log_lo.size(); ++k) x.push_back(std::sqrt(r.log_lo[k] * r.log_hi[k]));
  std::vector<double> poisson;
  for (size_t k = 0; k < r.log_lo.size(); ++k) poisson.push_back(r.g_log.mean[k] / std::sqrt(std::max(1.0, r.log_pairs[k])));
  const PowerLaw p = fit_power_law(x, r.g_log.mean, poisson, 1e-7, 1e-2);
  EXPECT_EQ(p.points, 25);  // five decades at 5 bins per decade
  EXPECT_NEAR(p.exponent, -alpha, 0.01);
  RecordProperty("exponent", std::to_string(p.exponent));
  // Every pair is accounted for: below the log range, in it, or beyond it.
  EXPECT_NEAR(r.z_log.mean.back(), 2.0 * m / frames / (double)spheres, 1e-12);
  EXPECT_GT(r.z_below_log, 0);
}

TEST(Rdf, ContactToleranceFoundWherePowerLawEnds) {
  // Power law above tol = 1e-5, plus a surplus of "contacts" squeezed below it (what a
  // finite strain step leaves): the departure must be found at the 1e-5 edge.
  const double alpha = 0.45, lo = 1e-5, hi = 1e-1, e = 1 - alpha;
  std::vector<Vec3> dirs;
  std::vector<double> gaps;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> gauss;
  const int m = 12000, contacts = 3000;
  for (int k = 0; k < m; ++k) {
    const double q = (k + 0.5) / m;
    gaps.push_back(std::pow(std::pow(lo, e) + q * (std::pow(hi, e) - std::pow(lo, e)), 1 / e));
    dirs.push_back(Vec3(gauss(rng), gauss(rng), gauss(rng)));
  }
  for (int k = 0; k < contacts; ++k) {
    gaps.push_back(std::pow(10.0, -8 + 3.0 * (k + 0.5) / contacts));  // log-uniform in 1e-8 .. 1e-5
    dirs.push_back(Vec3(gauss(rng), gauss(rng), gauss(rng)));
  }
  RdfRequest req;
  req.r_max = 1.2, req.dr = 0.01, req.log_bins = true;
  RdfAccumulator acc(req);
  std::shuffle(gaps.begin(), gaps.end(), rng);  // spread the contacts over the frames
  const int frames = 8;
  for (int f = 0; f < frames; ++f) {
    std::vector<Vec3> fd;
    std::vector<double> fg;
    for (size_t k = (size_t)f; k < gaps.size(); k += frames) fd.push_back(dirs[k]), fg.push_back(gaps[k]);
    const Lattice l = dimers(fd, fg);
    acc.add_frame(l.box, l.pos, 1.0);
  }
  acc.end_sample();
  const ToleranceEstimate t = find_contact_tolerance(acc.result());
  ASSERT_TRUE(t.found) << t.method;
  EXPECT_NEAR(std::log10(t.tol), -5, 0.11) << "tol " << t.tol;
  EXPECT_NEAR(t.fit.exponent, -alpha, 0.03);
  RecordProperty("tol", std::to_string(t.tol));
  RecordProperty("exponent", std::to_string(t.fit.exponent));
}

TEST(Rdf, ContactValueOfQuadraticProfile) {
  // Dimers are not a fluid, so check the extrapolation on the FCC-free case it is built
  // for: an ideal gas has g(sigma+) = 1.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  RdfRequest req;
  req.r_max = 1.2, req.dr = 0.02;
  RdfAccumulator acc(req);
  const Box box = Box::cubic(12);
  for (int frame = 0; frame < 16; ++frame) {
    Positions pos;
    for (int i = 0; i < 1700; ++i) pos.push_back(box.cartesian(Vec3(u(rng), u(rng), u(rng))));
    acc.add_frame(box, pos, 1.0);
    acc.end_sample();
  }
  const auto [g, err] = acc.contact_value();
  EXPECT_NEAR(g, 1.0, 4 * err);
  RecordProperty("g_contact", std::to_string(g) + " +- " + std::to_string(err));
  EXPECT_LT(err, 0.05);
}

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
  EXPECT_FALSE(in_one_half_space(tetra));                           // caged by four
  EXPECT_TRUE(in_one_half_space({tetra[0], tetra[1], tetra[2]}));   // three never cage
  EXPECT_FALSE(in_one_half_space({x, -x, y, -y, z, -z}));           // simple cubic
  EXPECT_TRUE(in_one_half_space({x, -x, y, -y, z}));                // free to move along -z
  EXPECT_TRUE(in_one_half_space({x, -x, y, -y}));                   // coplanar: free along z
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

// ---------------------------------------------------------------- percolation

namespace {
// Bonds of an L^3 simple cubic lattice with periodic wrap: the image shift is +-1 when a
// bond crosses the box (box vectors L, sites at integer positions).
struct ScLattice {
  int l;
  int index(int x, int y, int z) const { return (z * l + y) * l + x; }
};

// Occupation fraction at which the cluster of newly added sites first wraps, for one
// random order (Newman-Ziff).
double first_wrap_fraction(int l, std::mt19937_64& rng) {
  const ScLattice s{l};
  const int n = l * l * l;
  std::vector<int> order((size_t)n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<char> on((size_t)n, 0);
  WrappingUnionFind uf(n);
  for (int k = 0; k < n; ++k) {
    const int site = order[(size_t)k];
    on[(size_t)site] = 1;
    const int x = site % l, y = (site / l) % l, z = site / (l * l);
    const int c[3] = {x, y, z};
    for (int axis = 0; axis < 3; ++axis)
      for (int step : {-1, 1}) {
        int q[3] = {c[0], c[1], c[2]};
        q[axis] += step;
        Int3 shift = Int3::Zero();
        if (q[axis] < 0) q[axis] += l, shift[axis] = -1;
        if (q[axis] >= l) q[axis] -= l, shift[axis] = 1;
        const int j = s.index(q[0], q[1], q[2]);
        if (on[(size_t)j]) uf.unite(site, j, shift);
      }
    if (uf.wrap_rank(site) > 0) return (k + 1.0) / n;
  }
  return 1.0;
}
}  // namespace

TEST(Percolation, SimpleCubicSiteThresholdFromCrossing) {
  // Wrapping probabilities R_L(p) of two sizes (8 and 16) cross near p_c = 0.3116 (Lorenz & Ziff).
  std::mt19937_64 rng(2024);
  const int samples = 3000;
  const std::vector<int> sizes = {8, 16};
  std::vector<std::vector<double>> wrap_at(sizes.size());
  for (size_t s = 0; s < sizes.size(); ++s) {
    for (int t = 0; t < samples; ++t) wrap_at[s].push_back(first_wrap_fraction(sizes[s], rng));
    std::sort(wrap_at[s].begin(), wrap_at[s].end());
  }
  auto r_of = [&](size_t s, double p) {
    return (double)(std::upper_bound(wrap_at[s].begin(), wrap_at[s].end(), p) - wrap_at[s].begin()) / samples;
  };
  // Least-squares line through D(p) = R_16 - R_8 in a window around the crossing (narrow:
  // D is curved further out); its root is p_c.
  double sp = 0, sd = 0, spp = 0, spd = 0;
  int pts = 0;
  for (double p = 0.300; p <= 0.3225; p += 0.0005) {
    const double d = r_of(1, p) - r_of(0, p);
    sp += p, sd += d, spp += p * p, spd += p * d, ++pts;
  }
  const double slope = (pts * spd - sp * sd) / (pts * spp - sp * sp), icept = (sd - slope * sp) / pts;
  const double p_c = -icept / slope;
  EXPECT_NEAR(p_c, 0.3116, 0.004) << "crossing at " << p_c;
  RecordProperty("p_c", std::to_string(p_c));
  EXPECT_GT(slope, 0);  // the larger system rises faster through p_c
}

TEST(Percolation, StraddlingClusterIsNotWrapping) {
  // A chain of touching spheres along x in a box of length 10: 9 spheres from x = 5.5
  // across the boundary to x = 3.5 (via 9.5, 0.5, ...) touch both faces but leave a gap:
  // not percolating. The tenth sphere closes the ring around the box.
  const Box box(10, 6, 6, 0, 1.5, 0);
  Positions pos;
  for (int k = 0; k < 9; ++k) pos.push_back(Vec3(std::fmod(5.5 + k, 10.0), 3, 3));
  std::vector<double> d(pos.size(), 1.0);
  auto analyse = [&](const Positions& p, const std::vector<double>& dd) {
    const std::vector<Contact> c = find_contacts(box, p, dd, 1e-6);
    return analyse_clusters(box, (int)p.size(), c, std::vector<char>(p.size(), 1), WrapRequirement::any);
  };
  PercolationResult r = analyse(pos, d);
  EXPECT_EQ(r.clusters, 1);
  EXPECT_EQ(r.largest.size, 9);
  EXPECT_FALSE(r.percolates);
  EXPECT_EQ(r.wrap_rank, 0);
  pos.push_back(Vec3(4.5, 3, 3)), d.push_back(1.0);
  r = analyse(pos, d);
  EXPECT_TRUE(r.percolates);
  EXPECT_EQ(r.best.size, 10);
  EXPECT_EQ(r.wrap_rank, 1);
  EXPECT_TRUE(r.unbounded[0]);
  EXPECT_FALSE(r.unbounded[1] || r.unbounded[2]);
  EXPECT_FALSE(meets(WrapRequirement::z, r.best.wrap_rank, r.best.unbounded));
}

TEST(Percolation, ShearedBoxesMatchTheUnshearedEquivalent) {
  // A diluted simple cubic lattice (occupation 0.45, above p_c), in its orthorhombic box
  // and in boxes whose tilt is a whole number of box lengths (the same lattice, other
  // basis): identical clusters, ranks and unbounded axes. Then sheared affinely by a
  // strain small enough to keep every bond: the same clusters and ranks, and box flips
  // of the sheared box agree with it exactly.
  const int l = 10;
  std::mt19937_64 rng(77);
  std::bernoulli_distribution occupied(0.45);
  std::vector<Vec3> frac;
  for (int z = 0; z < l; ++z)
    for (int y = 0; y < l; ++y)
      for (int x = 0; x < l; ++x)
        if (occupied(rng)) frac.push_back(Vec3((x + 0.5) / l, (y + 0.5) / l, (z + 0.5) / l));
  const int n = (int)frac.size();
  const std::vector<double> d((size_t)n, 1.0);
  auto run = [&](const Box& box, const Positions& pos) {
    const std::vector<Contact> c = find_contacts(box, pos, d, 0.1);
    return analyse_clusters(box, n, c, std::vector<char>((size_t)n, 1), WrapRequirement::any);
  };
  const Box cube = Box::cubic(l);
  Positions pos;
  for (const Vec3& s : frac) pos.push_back(cube.cartesian(s));
  const PercolationResult ref = run(cube, pos);
  ASSERT_TRUE(ref.percolates);
  EXPECT_EQ(ref.wrap_rank, 3);
  for (double tilt : {(double)l, -(double)l, 2.0 * l}) {
    const PercolationResult r = run(Box(l, l, l, 0, tilt, 0), pos);
    EXPECT_EQ(r.clusters, ref.clusters) << tilt;
    EXPECT_EQ(r.largest.size, ref.largest.size) << tilt;
    EXPECT_EQ(r.wrap_rank, ref.wrap_rank) << tilt;
    EXPECT_EQ(r.unbounded, ref.unbounded) << tilt;
  }
  for (double gamma : {0.05, 0.2, -0.2}) {
    const Box sheared(l, l, l, 0, gamma * l, 0);
    Positions spos;
    for (const Vec3& s : frac) spos.push_back(sheared.cartesian(s));
    const PercolationResult r = run(sheared, spos);
    EXPECT_EQ(r.clusters, ref.clusters) << gamma;
    EXPECT_EQ(r.largest.size, ref.largest.size) << gamma;
    EXPECT_EQ(r.wrap_rank, ref.wrap_rank) << gamma;
    const PercolationResult flipped = run(Box(l, l, l, 0, gamma * l - l, 0), spos);
    EXPECT_EQ(flipped.clusters, r.clusters) << gamma;
    EXPECT_EQ(flipped.largest.size, r.largest.size) << gamma;
    EXPECT_EQ(flipped.unbounded, r.unbounded) << gamma;
  }
}

TEST(Percolation, SelectionRules) {
  // FCC: everyone has 12 caged contacts, selected by both rules. SC: 6 contacts, z6
  // selects all and stable4 too (not in one half space); SC with a vacancy: the six
  // neighbours have 5 contacts in a closed half space, dropped by both.
  const Lattice f = fcc(3);
  const std::vector<Contact> cf = find_contacts(f.box, f.pos, f.diameter, 1e-6);
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres((int)f.pos.size(), cf, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)f.pos.size());
  }
  Lattice s = sc(5);
  s.pos.erase(s.pos.begin()), s.diameter.pop_back();
  const std::vector<Contact> cs = find_contacts(s.box, s.pos, s.diameter, 1e-6);
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres((int)s.pos.size(), cs, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)s.pos.size() - 6);
  }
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
