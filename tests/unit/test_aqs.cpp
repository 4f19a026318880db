// Harmonic spheres, minimisers and athermal quasistatic shear: forces are minus the
// gradient, the stress is (1/V) dU/dgamma, box flips change nothing, FIRE and CG agree
// on a jammed minimum, strain steps of 5e-12 give linear stress response, dilute states
// cost one force evaluation per step, and the steady-state rule does what it says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "aqs.hpp"
#include "errors.hpp"
#include "harmonic.hpp"
#include "minimize.hpp"
#include "pair_list.hpp"
#include "random.hpp"
#include "steady_state.hpp"

using namespace sj;

namespace {

// N random centres (overlaps allowed: soft spheres) at packing fraction phi.
Positions random_positions(const Box& box, int n, uint64_t seed) {
  Rng rng(seed, "test-positions");
  Positions x((size_t)n);
  for (auto& r : x) r = box.cartesian(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
  return x;
}

Box cube_for(int n, double phi, double d = 1) { return Box::cubic(std::cbrt(n * M_PI * d * d * d / 6 / phi)); }

double* data(Positions& x) { return x[0].data(); }

// A jammed packing: random start well above jamming, minimised by FIRE to a tight tolerance.
struct Jammed {
  Box box;
  Positions x;
  std::vector<double> d;
};
Jammed jammed(int n, double phi, uint64_t seed) {
  Jammed j{cube_for(n, phi), {}, std::vector<double>((size_t)n, 1.0)};
  j.x = random_positions(j.box, n, seed);
  HarmonicSpheres sys(j.box, j.x, j.d, 1, 1e-5, 0.1);
  MinimizeOptions o;
  o.method = Method::fire;
  o.ftol = 1e-13;
  const MinimizeResult r = minimize(sys, data(j.x), o);
  EXPECT_TRUE(r.converged) << r.stopped;
  return j;
}

double energy_at(const Box& box, Positions x, const std::vector<double>& d) {
  HarmonicSpheres sys(box, x, d, 1, 0, 0.1);
  std::vector<double> f(3 * x.size());
  return sys.energy_forces(data(x), f.data());
}

}  // namespace

TEST(Harmonic, ForcesAreMinusTheGradientInATiltedPolydisperseBox) {
  Box box(4.1, 4.3, 3.9, 0, 1.3, 0);
  const int n = 40;
  Positions x = random_positions(box, n, 3);
  std::vector<double> d((size_t)n);
  Rng rng(5, "diameters");
  for (double& di : d) di = 0.8 + 0.4 * rng.uniform();
  HarmonicSpheres sys(box, x, d, 2.5, 0, 0.1);
  std::vector<double> f(3 * n);
  const double e = sys.energy_forces(data(x), f.data());
  ASSERT_GT(e, 1e-2);
  const double h = 1e-6;
  double worst = 0, fmax = 0;
  for (int k = 0; k < 3 * n; ++k) {
    Positions xp = x, xm = x;
    data(xp)[k] += h, data(xm)[k] -= h;
    const double num = -(energy_at(box, xp, d) * 2.5 - energy_at(box, xm, d) * 2.5) / (2 * h);
    // energy_at uses eps = 1: scale to eps = 2.5 (the energy is linear in eps)
    worst = std::max(worst, std::abs(num - f[(size_t)k]));
    fmax = std::max(fmax, std::abs(f[(size_t)k]));
  }
  EXPECT_LT(worst, 1e-7 * std::max(1.0, fmax)) << "largest |F| " << fmax;
}

TEST(Harmonic, ShearStressIsTheStrainDerivativeOfTheEnergy) {
  // sigma_xz = (1/V) dU/dgamma under the affine map x += dgamma z (the sign convention:
  // positive when shearing costs energy). Central differences, h = 1e-6.
  Box box = cube_for(64, 0.7);
  box.set_shear_strain(0.3);
  Positions x = random_positions(box, 64, 11);
  std::vector<double> d(64, 1.0);
  HarmonicSpheres sys(box, x, d, 1, 0, 0.1);
  const Measures m = sys.measure(data(x), 0);
  ASSERT_GT(m.energy, 1e-2);
  const double h = 1e-6;
  auto sheared = [&](double dg) {
    Box b = box;
    b.set_shear_strain(0.3 + dg);
    Positions y = x;
    for (auto& r : y) r[0] += dg * r[2];
    return energy_at(b, y, d);
  };
  const double dudg = (sheared(h) - sheared(-h)) / (2 * h);
  EXPECT_NEAR(m.stress(0, 2), dudg / box.volume(), 1e-8 * std::abs(dudg / box.volume()) + 1e-12);
  // And the pressure is -(1/3V) dU/dln(L)... checked as -dU/dV under isotropic scaling.
  auto scaled = [&](double s) {
    Box b(box.lx() * s, box.ly() * s, box.lz() * s, 0, box.xz() * s, 0);
    Positions y = x;
    for (auto& r : y) r *= s;
    return energy_at(b, y, d);
  };
  const double v = box.volume(), dv = 3 * v * h;  // V(1+h)^3 - V(1-h)^3 ~ 6 V h
  const double dudv = (scaled(1 + h) - scaled(1 - h)) / (2 * dv);
  EXPECT_NEAR(m.pressure, -dudv, 1e-7 * std::abs(dudv));
}

TEST(Harmonic, BoxFlipChangesNothing) {
  // The same lattice with tilt xz and xz - lx: identical energy, forces and stress.
  Box a = cube_for(100, 0.65);
  a.set_shear_strain(0.45);  // tilt 0.45 lz, inside [-lx/2, lx/2]
  Box b(a.lx(), a.ly(), a.lz(), 0, a.xz() - a.lx(), 0);
  Positions x = random_positions(a, 100, 23);
  std::vector<double> d(100, 1.0);
  HarmonicSpheres sa(a, x, d, 1, 1e-5, 0.1), sb(b, x, d, 1, 1e-5, 0.1);
  std::vector<double> fa(300), fb(300);
  Positions xa = x, xb = x;
  const double ea = sa.energy_forces(data(xa), fa.data()), eb = sb.energy_forces(data(xb), fb.data());
  EXPECT_NEAR(ea, eb, 1e-13 * ea);
  for (int k = 0; k < 300; ++k) EXPECT_NEAR(fa[(size_t)k], fb[(size_t)k], 1e-13);
  const Measures ma = sa.measure(data(xa), 1e-5), mb = sb.measure(data(xb), 1e-5);
  EXPECT_NEAR(ma.stress(0, 2), mb.stress(0, 2), 1e-14);
  EXPECT_EQ(ma.overlapping, mb.overlapping);
  EXPECT_EQ(ma.geometric, mb.geometric);
}

TEST(Harmonic, ShearingAcrossFlipsKeepsTheListComplete) {
  // Shear by large steps through three flips; at every step the energy from the running
  // system (its list refreshed by affine steps, rebuilt on flips) equals a fresh build.
  Box box = cube_for(80, 0.6);
  Positions x = random_positions(box, 80, 7);
  std::vector<double> d(80, 1.0);
  HarmonicSpheres sys(box, x, d, 1, 0, 0.05);
  std::vector<double> f(240);
  for (int k = 1; k <= 70; ++k) {
    sys.shear_to(0.05 * k, x);
    const double e = sys.energy_forces(data(x), f.data());
    EXPECT_NEAR(e, energy_at(sys.box(), x, d), 1e-12 * std::max(1.0, e)) << "strain " << 0.05 * k;
  }
  EXPECT_GE(sys.list_builds(), 4);  // the first build and one per flip at least
}

TEST(Minimize, FireAndCgLandInTheSameJammedMinimum) {
  // From the same start near a jammed minimum (phi = 0.66, N = 128, perturbed by 1e-3),
  // the minimum is locally unique: energy and stress agree to 1e-10 relative.
  Jammed j = jammed(128, 0.66, 41);
  Rng rng(2, "perturb");
  for (auto& r : j.x) r += 1e-3 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  Measures m[2];
  for (int k = 0; k < 2; ++k) {
    Positions x = j.x;
    HarmonicSpheres sys(j.box, x, j.d, 1, 1e-5, 0.1);
    MinimizeOptions o;
    o.method = k == 0 ? Method::cg : Method::fire;
    o.ftol = 1e-14;
    const MinimizeResult r = minimize(sys, data(x), o);
    ASSERT_TRUE(r.converged) << method_name(o.method) << ": " << r.stopped << " at " << r.residual;
    m[k] = sys.measure(data(x), 1e-5);
  }
  ASSERT_GT(m[0].energy, 1e-4);  // really jammed
  EXPECT_NEAR(m[0].energy, m[1].energy, 1e-10 * m[0].energy);
  EXPECT_NEAR(m[0].pressure, m[1].pressure, 1e-10 * m[0].pressure);
  EXPECT_NEAR(m[0].stress(0, 2), m[1].stress(0, 2), 1e-10 * m[0].pressure);
  EXPECT_EQ(m[0].overlapping, m[1].overlapping);
}

TEST(Minimize, PcgLandsInTheSameJammedMinimumAsCg) {
  // The preconditioned CG with Newton trial steps, from the start and after CG has brought
  // |F|_2 to 1e-6, reaches the minimum CG reaches from the same perturbed jammed start
  // (phi = 0.66, N = 128): energy, pressure and stress agree to 1e-10 relative and the
  // contacts are the same ones.
  Jammed j = jammed(128, 0.66, 41);
  Rng rng(3, "perturb");
  for (auto& r : j.x) r += 1e-3 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  Measures m[3];
  long evaluations[3];
  for (int k = 0; k < 3; ++k) {
    Positions x = j.x;
    HarmonicSpheres sys(j.box, x, j.d, 1, 1e-5, 0.1);
    MinimizeOptions o;
    o.method = k == 0 ? Method::cg : Method::pcg;
    if (k == 2) o.pcg_below = 1e-6;
    o.ftol = 1e-14;
    const MinimizeResult r = minimize(sys, data(x), o);
    ASSERT_TRUE(r.converged) << k << ": " << r.stopped << " at " << r.residual;
    EXPECT_LE(r.residual, 1e-14);
    m[k] = sys.measure(data(x), 1e-5);
    evaluations[k] = r.evaluations;
  }
  ASSERT_GT(m[0].energy, 1e-4);
  for (int k = 1; k < 3; ++k) {
    EXPECT_NEAR(m[0].energy, m[k].energy, 1e-10 * m[0].energy) << k;
    EXPECT_NEAR(m[0].pressure, m[k].pressure, 1e-10 * m[0].pressure) << k;
    EXPECT_NEAR(m[0].stress(0, 2), m[k].stress(0, 2), 1e-10 * m[0].pressure) << k;
    EXPECT_EQ(m[0].overlapping, m[k].overlapping) << k;
    EXPECT_LT(evaluations[k], evaluations[0]) << k << ": PCG should need fewer force evaluations than CG here";
  }
}

TEST(Minimize, PcgThatNeverSwitchesIsCg) {
  // pcg_below under ftol: PCG never starts, and the run is CG's to the last bit.
  Jammed j = jammed(64, 0.66, 8);
  Rng rng(6, "perturb");
  for (auto& r : j.x) r += 1e-3 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  Positions x[2] = {j.x, j.x};
  MinimizeResult r[2];
  for (int k = 0; k < 2; ++k) {
    HarmonicSpheres sys(j.box, x[k], j.d, 1, 1e-5, 0.1);
    MinimizeOptions o;
    o.ftol = 1e-12;
    o.method = k == 0 ? Method::cg : Method::pcg;
    o.pcg_below = 1e-13;
    r[k] = minimize(sys, data(x[k]), o);
  }
  ASSERT_TRUE(r[0].converged);
  EXPECT_EQ(r[0].iterations, r[1].iterations);
  EXPECT_EQ(r[0].evaluations, r[1].evaluations);
  EXPECT_EQ(r[0].residual, r[1].residual);
  for (size_t i = 0; i < j.x.size(); ++i) EXPECT_EQ(x[0][i], x[1][i]) << i;
}

TEST(Harmonic, CurvatureIsTheSecondDerivativeOfTheEnergyAlongD) {
  // d^T H d from the contacts of the last force call against the central difference of the
  // directional force, -(F(x + h d) - F(x - h d)).d / 2h, in a polydisperse overlapping state.
  Jammed j = jammed(64, 0.7, 7);
  std::vector<double> diam(64);
  for (size_t i = 0; i < 64; ++i) diam[i] = 1 + 0.2 * (double)(i % 3) / 2;
  HarmonicSpheres sys(j.box, j.x, diam, 1, 0, 0.1);
  Rng rng(4, "direction");
  std::vector<double> d(192), f(192), fp(192), fm(192);
  for (double& v : d) v = rng.uniform(-1, 1);
  std::vector<double> x(data(j.x), data(j.x) + 192), xp = x, xm = x;
  const double h = 1e-6;
  for (size_t k = 0; k < 192; ++k) xp[k] += h * d[k], xm[k] -= h * d[k];
  sys.energy_forces(xp.data(), fp.data());
  sys.energy_forces(xm.data(), fm.data());
  double fd = 0;
  for (size_t k = 0; k < 192; ++k) fd -= (fp[k] - fm[k]) * d[k] / (2 * h);
  sys.energy_forces(x.data(), f.data());
  double c = 0;
  ASSERT_TRUE(sys.curvature(x.data(), d.data(), c));
  ASSERT_GT(std::abs(c), 1.0);
  EXPECT_NEAR(c, fd, 1e-6 * std::abs(c));
}

TEST(Minimize, PcgFallsBackWhereTheHessianIsIndefinite) {
  // A ring of three spheres through a periodic box 2.7 long in x (overlaps 0.1), the
  // middle one displaced by 1e-3 sideways: the force pushes it further out, along a
  // direction of negative curvature (the prestress term), so the Newton trial step is
  // refused and the line search takes plain CG's steps. PCG still reaches |F|_2 <= 1e-12
  // in the buckled (zig-zag) state, at lower energy.
  Box box(2.7, 10, 10, 0, 0, 0);
  Positions x = {Vec3(0.45, 5, 5), Vec3(1.35, 5 + 1e-3, 5), Vec3(2.25, 5, 5)};
  std::vector<double> d(3, 1.0);
  HarmonicSpheres sys(box, x, d, 1, 0, 0.1);
  std::vector<double> f(9);
  const double e0 = sys.energy_forces(data(x), f.data());
  ASSERT_GT(f[4], 0);  // the middle sphere is pushed out sideways
  double c = 0;
  ASSERT_TRUE(sys.curvature(data(x), f.data(), c));
  EXPECT_LT(c, 0);  // indefinite along the force
  MinimizeOptions o;
  o.method = Method::pcg;
  o.ftol = 1e-12;
  const MinimizeResult r = minimize(sys, data(x), o);
  EXPECT_TRUE(r.converged) << r.stopped;
  EXPECT_LE(r.residual, 1e-12);
  EXPECT_LT(r.energy, 0.5 * e0);
  EXPECT_GT(std::abs(x[1][1] - 0.5 * (x[0][1] + x[2][1])), 0.1);  // buckled out of line
}

TEST(Minimize, CgConvergesAtZeroEnergyOnForcesAlone) {
  // Overlaps of 1e-9: energies ~1e-18 per contact, where energy-based line searches give
  // up. The force-only line search reaches |F|_2 <= 1e-16 in a handful of iterations.
  Box box = Box::cubic(3);
  Positions x = {Vec3(0.5, 0.5, 0.5), Vec3(1.5 - 1e-9, 0.5, 0.5), Vec3(0.5, 1.5 - 2e-9, 0.5)};
  std::vector<double> d(3, 1.0);
  HarmonicSpheres sys(box, x, d, 1, 0, 0.1);
  MinimizeOptions o;
  o.ftol = 1e-16;
  const MinimizeResult r = minimize(sys, data(x), o);
  EXPECT_TRUE(r.converged) << r.stopped;
  EXPECT_LT(r.iterations, 20);
  EXPECT_LT(r.energy, 1e-30);
}

TEST(Minimize, RefusesToLoopForeverBelowTheRoundOffFloor) {
  Jammed j = jammed(64, 0.7, 5);
  HarmonicSpheres sys(j.box, j.x, j.d, 1, 0, 0.1);
  MinimizeOptions o;
  o.ftol = 1e-30;  // far below eps_machine * force scale
  o.max_iterations = 5000;
  const MinimizeResult r = minimize(sys, data(j.x), o);
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.iterations, 5000);
  EXPECT_LT(r.residual, 1e-12);  // it got as far as round-off allows
}

TEST(Aqs, DiluteStatesCostOneEvaluationPerStep) {
  // phi = 0.26 with no overlaps: no minimiser iterations at all.
  Box box = Box::cubic(8);
  Positions x;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) x.push_back(Vec3(i * 2.0 + 0.1, j * 2.0 + 0.2, k * 2.0 + 0.3));
  std::vector<double> d(x.size(), 1.0);
  HarmonicSpheres sys(box, x, d, 1, 1e-5, 0.1);
  AqsOptions o;
  o.dgamma = 1e-2;
  AqsShear aqs(sys, x, o, 0, 0);
  for (int k = 0; k < 250; ++k) {  // 2.5 strain: two flips
    const AqsStep& s = aqs.step();
    ASSERT_EQ(s.min.evaluations, 1);
    ASSERT_EQ(s.min.iterations, 0);
    ASSERT_EQ(s.after.geometric, 0);
  }
  EXPECT_NEAR(sys.box().shear_strain(), 2.5, 1e-12);
}

TEST(Aqs, TinyStrainStepsGiveLinearStressResponse) {
  // A jammed packing sheared by steps of 5e-12 with |F|_2 <= 1e-14: the stress after
  // each minimisation grows linearly in strain (a finite shear modulus), not as noise.
  Jammed j = jammed(128, 0.68, 17);
  HarmonicSpheres sys(j.box, j.x, j.d, 1, 1e-5, 0.1);
  AqsOptions o;
  o.dgamma = 5e-12;
  o.min.ftol = 1e-14;
  AqsShear aqs(sys, j.x, o, 0, 0);
  std::vector<double> stress;
  stress.push_back(aqs.relax().after.stress(0, 2));
  for (int k = 0; k < 6; ++k) stress.push_back(aqs.step().after.stress(0, 2));
  std::vector<double> inc;
  for (size_t k = 1; k < stress.size(); ++k) inc.push_back(stress[k] - stress[k - 1]);
  const double g = inc[0] / 5e-12;  // shear modulus G = dsigma/dgamma
  EXPECT_GT(g, 1e-3) << "a jammed packing has a finite shear modulus";
  for (double di : inc) EXPECT_NEAR(di / 5e-12, g, 1e-3 * g) << "increments must be equal (linear response)";
}

TEST(Aqs, RefusesStrainStepsBelowPositionResolution) {
  EXPECT_THROW(check_strain_step(1e-17, Box::cubic(12)), NotDoneError);
  EXPECT_NO_THROW(check_strain_step(5e-12, Box::cubic(30)));
  EXPECT_THROW(check_strain_step(0.5, Box::cubic(12)), NotDoneError);
  EXPECT_THROW(check_strain_step(-1e-5, Box::cubic(12)), UsageError);
}

TEST(SteadyState, RelaxationIsNotSteadyThenPlateauIs) {
  // Z relaxes as 5 - exp(-gamma / 0.2) with noise; the rule must not fire while the
  // relaxation is resolved, and must fire on the plateau.
  SteadyStateDetector det(SteadyRule{}, {"z", "stress"}, 0);
  Rng rng(9, "noise");
  double fired_at = -1;
  for (int k = 1; k <= 40000; ++k) {
    const double g = k * 1e-4;
    det.add(g, {5 - std::exp(-g / 0.2) + 0.01 * rng.normal(), 0.1 * (1 - std::exp(-g / 0.1)) + 0.002 * rng.normal()});
    if (det.reached() && fired_at < 0) fired_at = g;
  }
  ASSERT_TRUE(det.reached());
  // exp(-g/0.2) falls below the noise of a window mean (0.01/sqrt(2500) ~ 2e-4) near g ~ 1.7.
  EXPECT_GT(det.since(), 0.9);
  EXPECT_LT(fired_at, 3.0);
}

TEST(SteadyState, DriftNeverBecomesSteadyAndConstantsAreSteadyAtOnce) {
  SteadyStateDetector drift(SteadyRule{}, {"z"}, 0), flat(SteadyRule{}, {"z"}, 0);
  Rng rng(4, "noise");
  for (int k = 1; k <= 20000; ++k) {
    drift.add(k * 1e-4, {0.05 * k * 1e-4 + 0.001 * rng.normal()});
    flat.add(k * 1e-4, {0.0});
  }
  EXPECT_FALSE(drift.reached());
  ASSERT_TRUE(flat.reached());
  EXPECT_DOUBLE_EQ(flat.since(), 0.0);
}

TEST(Harmonic, TwoThreadsGiveTheSameForcesAndAreDeterministic) {
  // Threads split the pairs by the first sphere's index; the partial forces are summed in
  // a fixed order. Forces agree with one thread to round-off, and repeat bit for bit, also
  // after the list was rebuilt.
  Jammed j = jammed(256, 0.66, 29);
  HarmonicSpheres one(j.box, j.x, j.d, 1, 1e-5, 0.1), two(j.box, j.x, j.d, 1, 1e-5, 0.1);
  two.set_threads(2);
  std::vector<double> f1(3 * 256), f2(3 * 256), f2b(3 * 256);
  const double e1 = one.energy_forces(data(j.x), f1.data());
  const double e2 = two.energy_forces(data(j.x), f2.data());
  EXPECT_NEAR(e1, e2, 1e-14 * e1);
  for (size_t k = 0; k < f1.size(); ++k) ASSERT_NEAR(f1[k], f2[k], 1e-15);
  two.invalidate();
  EXPECT_EQ(two.energy_forces(data(j.x), f2b.data()), e2);
  EXPECT_EQ(f2, f2b);
}

TEST(SteadyState, AWindowHoldingATransientDoesNotAgreeWithThePlateau) {
  // Window 1 holds a fast relaxation (large block spread), window 2 the plateau: their
  // means differ by far more than the plateau's noise, so they must not agree, however
  // large window 1's own error is.
  SteadyWindow relaxing{0, 0.25, {Estimate{3.0, 0.5, 100}}}, plateau{0.25, 0.5, {Estimate{4.5, 0.01, 100}}};
  EXPECT_FALSE(windows_agree(relaxing, plateau, 3));
  SteadyWindow plateau2{0.5, 0.75, {Estimate{4.52, 0.012, 100}}};
  EXPECT_TRUE(windows_agree(plateau, plateau2, 3));
}

TEST(Harmonic, VectorisedForceLoopIsThePlainPairSumToTheLastBit) {
  // The force loop computes r^2 four pairs at a time from padded positions and the contact
  // law in vector lanes (the widest the processor has). It must equal the plain loop over
  // the listed pairs in list order (same-image pairs, then the others) bit for bit, in a
  // tilted box, for equal and for mixed sizes, with pair counts that are not multiples of 4.
  Box box(5.1, 4.7, 4.9, 0, 1.7, 0);
  for (const bool mixed : {false, true}) {
    for (const int n : {61, 130}) {
      Positions x = random_positions(box, n, 41 + (uint64_t)n);
      std::vector<double> d((size_t)n, 1.1);
      Rng rng(7, "diameters");
      if (mixed)
        for (double& di : d) di = 0.9 + 0.5 * rng.uniform();
      const double eps = 1.7, reach = 1e-5, skin = 0.1;
      HarmonicSpheres sys(box, x, d, eps, reach, skin);
      std::vector<double> f(3 * (size_t)n);
      const double e = sys.energy_forces(data(x), f.data());
      PairList list(*std::max_element(d.begin(), d.end()) + reach, skin);
      list.build(box, x);
      ASSERT_EQ(list.size(), sys.listed_pairs());
      std::vector<double> g(3 * (size_t)n, 0.0);
      double e_plain = 0;
      long touching = 0;
      list.for_each([&](int i, int j, double ox, double oy, double oz) {
        const double dx = x[(size_t)j][0] - x[(size_t)i][0] + ox, dy = x[(size_t)j][1] - x[(size_t)i][1] + oy,
                     dz = x[(size_t)j][2] - x[(size_t)i][2] + oz;
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double sigma = mixed ? 0.5 * (d[(size_t)i] + d[(size_t)j]) : d[0], inv_sigma = 1 / sigma;
        if (!(r2 < sigma * sigma)) return;
        ++touching;
        const double r = std::sqrt(r2), overlap = 1 - r * inv_sigma;
        e_plain += 0.5 * eps * overlap * overlap;
        const double k = eps * overlap * inv_sigma / r;
        g[3 * (size_t)j] += k * dx, g[3 * (size_t)j + 1] += k * dy, g[3 * (size_t)j + 2] += k * dz;
        g[3 * (size_t)i] -= k * dx, g[3 * (size_t)i + 1] -= k * dy, g[3 * (size_t)i + 2] -= k * dz;
      });
      ASSERT_GT(touching, 8) << "n " << n;
      EXPECT_EQ(e, e_plain) << "n " << n << (mixed ? " mixed" : " equal");
      for (size_t k = 0; k < g.size(); ++k) ASSERT_EQ(f[k], g[k]) << "component " << k << ", n " << n;
    }
  }
}
