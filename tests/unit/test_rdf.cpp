// Physics tests of g(r) (lib/rdf, behind gofr): an ideal gas and FCC, box flips, a
// synthetic near-contact power law, the contact tolerance and the contact value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "lattices.hpp"
#include "rdf.hpp"

using namespace sj;
using namespace sj::fixtures;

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
    RecordProperty(tilt == 0 ? "chi2_per_bin_cubic" : "chi2_per_bin_sheared",
                   std::to_string(chi2 / bins));  // errors are right, not just g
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
  for (size_t k = 0; k < r.log_lo.size(); ++k)
    poisson.push_back(r.g_log.mean[k] / std::sqrt(std::max(1.0, r.log_pairs[k])));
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
