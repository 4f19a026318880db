// Frictional DEM (lib/dem): a head-on collision has the analytic restitution coefficient and
// duration of the linear spring-dashpot, energy is conserved without damping with an error
// falling as dt^2, Coulomb sliding sits exactly at mu F_n while a stuck contact stays below,
// mu = 0 has no tangential force and no springs, momentum is conserved in a periodic box,
// the LAMMPS sliding rule closes the balance too, overdamped contacts and mu = 100 run stably, the stability bound is
// where a contact really goes unstable, and the contact shear stress is (1/V) dU/dgamma across Lees-Edwards images.
#include <gtest/gtest.h>

#include <cmath>

#include "dem.hpp"
#include "errors.hpp"
#include "random.hpp"

using namespace sj;

namespace {

// Two unit spheres on the x axis in a large box, `gap` apart, approaching at relative speed v0.
DemSystem pair_collision(const DemParams& p, double dt, double gap, double v0) {
  const Box box = Box::cubic(20);
  Positions x = {Vec3(9.5, 10, 10), Vec3(10.5 + gap, 10, 10)};
  DemSystem s(box, x, {1.0, 1.0}, p, dt);
  s.set_velocities({Vec3(0.5 * v0, 0, 0), Vec3(-0.5 * v0, 0, 0)});
  return s;
}

struct Collision {
  double e;             // restitution: separation speed after / approach speed
  double overlap_time;  // time with delta > 0
  double force_time;    // time with F_n > 0
};

Collision collide(const DemParams& p, double dt) {
  const double v0 = 0.1;
  DemSystem s = pair_collision(p, dt, 1e-3, v0);
  long touching = 0, pushing = 0;
  bool started = false;
  for (long k = 0; k < 2000000; ++k) {
    s.step();
    const bool now = !s.contacts().empty();
    if (now) started = true, ++touching, pushing += s.contacts()[0].normal_force > 0;
    if (started && !now) break;
  }
  EXPECT_TRUE(started);
  const double vsep = s.velocities()[1][0] - s.velocities()[0][0];
  return {vsep / v0, (double)touching * dt, (double)pushing * dt};
}

// N unit spheres at random centres (overlaps allowed) at packing fraction phi.
struct Packing {
  Box box;
  Positions x;
  std::vector<double> d;
};
Packing random_packing(int n, double phi, uint64_t seed, double tilt = 0) {
  const double l = std::cbrt(n * M_PI / 6 / phi);
  Packing p{Box(l, l, l, 0, tilt * l, 0), {}, std::vector<double>((size_t)n, 1.0)};
  Rng rng(seed, "dem-test");
  for (int i = 0; i < n; ++i) p.x.push_back(p.box.cartesian(Vec3(rng.uniform(), rng.uniform(), rng.uniform())));
  return p;
}

Positions random_velocities(size_t n, uint64_t seed, double scale) {
  Rng rng(seed, "dem-velocities");
  Positions v(n);
  Vec3 mean = Vec3::Zero();
  for (Vec3& u : v) u = scale * Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5), mean += u;
  for (Vec3& u : v) u -= mean / (double)n;
  return v;
}

// Relative energy-balance error of a run of `time` from packing pk (velocities v, or rest).
double balance_error(const Packing& pk, const DemParams& p, double dt, double time, const Positions& v = {},
                     long* slides = nullptr, long* opened = nullptr) {
  DemSystem s(pk.box, pk.x, pk.d, p, dt);
  if (!v.empty()) s.set_velocities(v);
  s.mark_initial_contacts();
  const long steps = std::lround(time / dt);
  long sliding = 0;
  for (long k = 0; k < steps; ++k) s.step(), sliding += s.measure().sliding;
  if (slides) *slides = sliding;
  if (opened) *opened = s.initial_contacts() - s.surviving();
  return s.max_balance_error() / s.initial_energy();
}

// A compressed packing at mechanical rest: random centres at phi = 0.75, relaxed by
// overdamped frictionless dynamics (every contact well closed, overlaps ~0.1).
Packing settled_packing() {
  Packing pk = random_packing(64, 0.75, 13);
  DemParams p;
  p.zeta_n = 3, p.eta = 1;
  DemSystem s(pk.box, pk.x, pk.d, p, 0.02);
  for (int k = 0; k < 12000; ++k) s.step();
  EXPECT_LT(s.measure().kinetic, 1e-9);
  pk.x = s.positions();
  return pk;
}

}  // namespace

TEST(Dem, HeadOnRestitutionAndDurationMatchTheLinearSpringDashpot) {
  for (double zeta : {0.5, 1.0, 3.0}) {
    DemParams p;
    p.kn = 2, p.zeta_n = zeta, p.clip_normal = false;  // the paper's equation, literally
    const double omega = std::sqrt(p.kn / p.m_eff()), big = std::sqrt(omega * omega - zeta * zeta / 4);
    const double e_exact = std::exp(-zeta * M_PI / (2 * big)), t_exact = M_PI / big;
    const double dt = 2e-4;
    const Collision c = collide(p, dt);
    EXPECT_NEAR(c.e / e_exact, 1, 2e-3) << "zeta_n " << zeta << ": e " << c.e << " analytic " << e_exact;
    EXPECT_NEAR(c.overlap_time, t_exact, 2 * dt) << "zeta_n " << zeta;
    // With the normal force clipped at zero the contact ends when the force vanishes,
    // at Omega t* = pi - atan(2 beta Omega / (omega^2 - 2 beta^2)) (Schwager & Poeschel
    // 2007), earlier and with less loss; the spheres then part at the speed they had.
    p.clip_normal = true;
    const double beta = zeta / 2;
    const double phase = M_PI - std::atan2(2 * beta * big, omega * omega - 2 * beta * beta);
    const double ts = phase / big;
    const double e_clip = std::exp(-beta * ts) * std::abs(std::cos(phase) - beta / big * std::sin(phase));
    const Collision cc = collide(p, dt);
    EXPECT_NEAR(cc.e / e_clip, 1, 2e-3) << "clipped, zeta_n " << zeta << ": e " << cc.e << " analytic " << e_clip;
    EXPECT_NEAR(cc.force_time, ts, 2 * dt);
    EXPECT_GT(cc.e, c.e);
  }
}

TEST(Dem, UndampedEnergyIsConservedAndTheDriftFallsAsDtSquared) {
  // Normal springs only, a violent start (random overlapping centres): nothing dissipates,
  // so W stays exactly 0 and E(t) - E(0) is the integrator's drift.
  const Packing gas = random_packing(64, 0.55, 11);
  DemParams p;
  const double coarse = balance_error(gas, p, 0.02, 10), fine = balance_error(gas, p, 0.01, 10);
  EXPECT_LT(coarse, 5e-3);
  EXPECT_GT(coarse / fine, 3.2) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 5.0) << coarse << " " << fine;
  // Tangential springs and rotation (mu = 100, no damping) in a packing vibrating about
  // rest: no contact slides or opens, so again nothing dissipates and the drift is dt^2.
  const Packing pk = settled_packing();
  const Positions v = random_velocities(pk.x.size(), 3, 1e-3);
  p.mu = 100;
  long slides = -1, opened = -1;
  const double coarse_t = balance_error(pk, p, 0.02, 20, v, &slides, &opened);
  const double fine_t = balance_error(pk, p, 0.01, 20, v);
  EXPECT_EQ(slides, 0);
  EXPECT_EQ(opened, 0);
  EXPECT_LT(coarse_t, 1e-3);
  EXPECT_GT(coarse_t / fine_t, 3.2) << coarse_t << " " << fine_t;
  EXPECT_LT(coarse_t / fine_t, 5.0) << coarse_t << " " << fine_t;
}

// A grazing contact whose normal turns by 0.02-0.04 rad per step: its spring is rotated with the
// exact length factor (the pair loop's full law; the fast law's series holds below 0.01 rad)
// and stays in the tangent plane, and the energy balance closes and converges. (At first
// order: the contact opens with its spring loaded, and near the opening mu F_n -> 0 makes it
// slide, as in bench/bench-dem.sh's sliding packings.)
TEST(Dem, ASpringWhoseNormalTurnsFastStaysTangentAndTheBalanceConverges) {
  DemParams p;
  p.kn = p.kt = 500, p.mu = 100;
  struct Run {
    double balance, max_spring, max_turn;
  };
  auto run = [&](double dt) {
    // B passes A at speed 40 along x, 0.95 off its centre in y: the contact closes and opens
    // again while the normal turns by ~0.6 rad.
    const Box box = Box::cubic(20);
    DemSystem s(box, {Vec3(10, 10, 10), Vec3(9, 10.95, 10)}, {1.0, 1.0}, p, dt);
    s.set_velocities({Vec3(0, 0, 0), Vec3(40, 0, 0)});
    s.set_balance_limit(1);
    Run r{0, 0, 0};
    Vec3 last_n = Vec3::Zero();
    for (int k = 0; k < (int)std::lround(0.1 / dt); ++k) {
      s.step();
      if (s.contacts().empty()) {
        last_n.setZero();
        continue;
      }
      const Vec3 n = (s.positions()[1] - s.positions()[0]).normalized();
      if (last_n != Vec3::Zero()) r.max_turn = std::max(r.max_turn, std::acos(std::min(1.0, n.dot(last_n))));
      last_n = n;
      const Vec3& spring = s.contacts()[0].spring;
      EXPECT_LT(std::abs(spring.dot(n)), 1e-12 * std::max(1.0, spring.norm())) << "the spring left the tangent plane";
      r.max_spring = std::max(r.max_spring, spring.norm());
    }
    r.balance = s.max_balance_error() / s.initial_energy();
    return r;
  };
  const Run coarse = run(1e-3), fine = run(5e-4);
  EXPECT_GT(fine.max_turn, 0.015);  // every step of both runs takes the full law
  EXPECT_GT(coarse.max_spring, 0.1);
  EXPECT_LT(coarse.balance, 1.6e-3);  // 1.39e-3; 2.1e-3 without the length factor of a large turn
  EXPECT_GT(coarse.balance / fine.balance, 1.7) << coarse.balance << " " << fine.balance;
  EXPECT_LT(coarse.balance / fine.balance, 5.0) << coarse.balance << " " << fine.balance;
}

TEST(Dem, DampedEnergyBalanceIsSecondOrderToo) {
  const Packing gas = random_packing(64, 0.55, 11);
  DemParams p;
  p.zeta_n = 3, p.zeta_t = 1.5, p.mu = 0.5, p.eta = 0.1;
  long slides = 0;
  const double coarse = balance_error(gas, p, 0.02, 10, {}, &slides), fine = balance_error(gas, p, 0.01, 10);
  EXPECT_GT(slides, 0);
  EXPECT_LT(coarse, 5e-3);
  EXPECT_GT(coarse / fine, 3.0) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 5.0) << coarse << " " << fine;
}

// The LAMMPS sliding rule resets the spring from the dashpot's share (it can store energy the
// dashpot took): the balance still closes, with the sliding loss booked from the same
// definition (but converges at first order in dt), and it differs from the cap rule only
// where zeta_t > 0.
TEST(Dem, TheLammpsSlidingRuleKeepsTheEnergyBalanceAndEqualsCapWithoutTangentialDamping) {
  const Packing gas = random_packing(64, 0.55, 11);
  DemParams p;
  p.zeta_n = 3, p.zeta_t = 1.5, p.mu = 0.5, p.sliding = SlidingRule::Lammps;
  long slides = 0;
  const double coarse = balance_error(gas, p, 0.02, 10, {}, &slides), fine = balance_error(gas, p, 0.01, 10);
  EXPECT_GT(slides, 0);
  EXPECT_LT(coarse, 5e-3);
  // First order only (3.4e-3 -> 2.0e-3, 1.7 per halving, against ~4 for the cap rule): the reset puts the
  // dashpot's share, taken at the predicted velocity, into the spring.
  EXPECT_GT(coarse / fine, 1.5) << coarse << " " << fine;
  auto final_velocities = [&](SlidingRule rule, double zeta_t) {
    DemParams q = p;
    q.sliding = rule, q.zeta_t = zeta_t;
    DemSystem s(gas.box, gas.x, gas.d, q, 0.01);
    for (int k = 0; k < 500; ++k) s.step();
    return s.velocities();
  };
  double same = 0, differ = 0, scale = 0;
  const Positions a = final_velocities(SlidingRule::Lammps, 0), b = final_velocities(SlidingRule::Cap, 0);
  const Positions c = final_velocities(SlidingRule::Lammps, 1.5), d = final_velocities(SlidingRule::Cap, 1.5);
  for (size_t i = 0; i < a.size(); ++i)
    same = std::max(same, (a[i] - b[i]).norm()), differ = std::max(differ, (c[i] - d[i]).norm()),
    scale = std::max(scale, d[i].norm());
  EXPECT_EQ(same, 0);
  EXPECT_GT(differ, 1e-3 * scale);
}

// The sliding rules hold in the evaluation at the start too (set_velocities, before any step):
// a contact without a spring whose tangential dashpot alone exceeds mu F_n slides with F_t = 0
// under LAMMPS's rule and at mu F_n under the cap.
TEST(Dem, TheSlidingRuleHoldsInTheFirstEvaluation) {
  for (SlidingRule rule : {SlidingRule::Lammps, SlidingRule::Cap}) {
    DemParams p;
    p.mu = 0.1, p.zeta_n = 1, p.zeta_t = 1, p.sliding = rule;
    const Box box = Box::cubic(20);
    DemSystem s(box, {Vec3(10, 10, 10), Vec3(10.99, 10, 10)}, {1.0, 1.0}, p, 1e-3);
    s.set_velocities({Vec3(0, 1, 0), Vec3(0, -1, 0)});
    ASSERT_EQ(s.contacts().size(), 1u);
    const DemContact& c = s.contacts()[0];
    EXPECT_TRUE(c.sliding);
    if (rule == SlidingRule::Lammps)
      EXPECT_EQ(c.tangential_force.norm(), 0.0);
    else
      EXPECT_NEAR(c.tangential_force.norm(), p.mu * c.normal_force, 1e-15);
  }
}

TEST(Dem, CoulombSlidingSitsAtMuFnAndAStuckContactStaysBelow) {
  // Two spheres pressed together (overlap 0.01) with a tangential relative velocity: the
  // spring loads while stuck (F_t = -kt s, |F_t| < mu F_n), then slides at |F_t| = mu F_n.
  DemParams p;
  p.mu = 0.1;
  const Box box = Box::cubic(20);
  DemSystem s(box, {Vec3(9.5, 10, 10), Vec3(10.49, 10, 10)}, {1.0, 1.0}, p, 1e-3);
  s.set_velocities({Vec3(0, 0.05, 0), Vec3(0, -0.05, 0)});
  long stuck = 0, sliding = 0;
  for (int k = 0; k < 200; ++k) {
    s.step();
    ASSERT_EQ(s.contacts().size(), 1u);
    const DemContact& c = s.contacts()[0];
    const double ft = c.tangential_force.norm(), limit = p.mu * c.normal_force;
    const Vec3 n = (s.positions()[1] - s.positions()[0]).normalized();
    EXPECT_NEAR(c.tangential_force.dot(n), 0, 1e-12 * ft);  // in the tangent plane
    if (c.sliding) {
      ++sliding;
      EXPECT_NEAR(ft, limit, 1e-12 * limit);
    } else {
      ++stuck;
      EXPECT_LE(ft, limit);
      EXPECT_NEAR((c.tangential_force + p.kt * c.spring).norm(), 0, 1e-14);
    }
  }
  EXPECT_GT(stuck, 5);
  EXPECT_GT(sliding, 5);
  EXPECT_GT(s.dissipated().sliding, 0);
  // The tangential force spins the spheres: both the same way (rolling against each other).
  EXPECT_GT(std::abs(s.angular_velocities()[0][2]), 0);
  EXPECT_GT(s.angular_velocities()[0][2] * s.angular_velocities()[1][2], 0);
  EXPECT_LT(s.max_balance_error(), 1e-3 * (s.initial_energy() + s.dissipated().total()));

  // mu = 100: the same contact never reaches the limit in this time.
  p.mu = 100;
  DemSystem t(box, {Vec3(9.5, 10, 10), Vec3(10.49, 10, 10)}, {1.0, 1.0}, p, 1e-3);
  t.set_velocities({Vec3(0, 0.05, 0), Vec3(0, -0.05, 0)});
  for (int k = 0; k < 200; ++k) {
    t.step();
    EXPECT_FALSE(t.contacts()[0].sliding);
  }
  EXPECT_EQ(t.dissipated().total(), 0);
}

TEST(Dem, FrictionlessContactsHaveNoTangentialForceNoSpringsNoRotation) {
  DemParams p;
  p.mu = 0, p.zeta_n = 3, p.zeta_t = 1.5;
  const Box box = Box::cubic(20);
  DemSystem s(box, {Vec3(9.5, 10, 10), Vec3(10.49, 10, 10)}, {1.0, 1.0}, p, 1e-3);
  s.set_velocities({Vec3(0, 0.05, 0), Vec3(0, -0.05, 0)});
  for (int k = 0; k < 100; ++k) {
    s.step();
    for (const DemContact& c : s.contacts()) EXPECT_EQ(c.tangential_force.norm(), 0);
  }
  EXPECT_EQ(s.spring_slots(), 0u);
  EXPECT_EQ(s.peak_springs(), 0);
  EXPECT_EQ(s.angular_velocities()[0].norm(), 0);
  // kt = 0 with friction: a tangential dashpot, still no spring storage.
  p.mu = 1, p.kt = 0;
  DemSystem t(box, {Vec3(9.5, 10, 10), Vec3(10.49, 10, 10)}, {1.0, 1.0}, p, 1e-3);
  t.set_velocities({Vec3(0, 0.05, 0), Vec3(0, -0.05, 0)});
  t.step();
  EXPECT_EQ(t.spring_slots(), 0u);
  EXPECT_GT(t.contacts()[0].tangential_force.norm(), 0);
}

TEST(Dem, MomentumIsConservedInATiltedPeriodicBox) {
  DemParams p;
  p.mu = 0.5, p.zeta_n = 3, p.zeta_t = 1.5;
  Packing pk = random_packing(100, 0.55, 5, 0.3);
  DemSystem s(pk.box, pk.x, pk.d, p, 0.01);
  s.set_velocities(random_velocities(100, 6, 0.5), random_velocities(100, 7, 0.5));
  for (int k = 0; k < 500; ++k) s.step();
  EXPECT_LT(s.momentum().norm(), 1e-12);
  EXPECT_GT(s.dissipated().damping, 0);
  EXPECT_GT(s.dissipated().sliding, 0);
  // Solvent friction is not momentum-conserving: it damps the total momentum.
  p.eta = 1;
  DemSystem t(pk.box, pk.x, pk.d, p, 0.01);
  Positions v(100, Vec3(0.1, 0, 0));
  t.set_velocities(v);
  for (int k = 0; k < 100; ++k) t.step();
  EXPECT_NEAR(t.momentum()[0], 100 * 0.1 * std::exp(-1.0), 1e-3);
}

// With friction and rotation the fastest mode of a contact is the tangential one with the
// spheres' spin (omega^2 = 7 kt / m = 14, rate 3.5 zeta_t = 52.5; the normal one has omega 2,
// rate 30): time_scales names it, takes its bound, and puts the default step ~10 times below.
TEST(Dem, TimeScalesNameTheLimitingContactAndKeepTheDefaultStepWellBelowItsBound) {
  DemParams p;
  p.zeta_n = 30, p.zeta_t = 15, p.mu = 1;
  const TimeScales ts = time_scales(p);
  EXPECT_EQ(ts.limiting, "tangential contact with rotation");
  EXPECT_NEAR(ts.bound, stability_bound(std::sqrt(14.0), 52.5), 1e-15);
  EXPECT_LT(ts.default_dt, 0.11 * ts.bound);
}

TEST(Dem, TheStabilityBoundIsWhereABinaryContactGoesUnstable) {
  // The integrator's bound for one damped mode: 2/omega undamped (omega = 1: 2), 1 for
  // damping alone at rate 1, lower once both act.
  EXPECT_NEAR(stability_bound(1, 0), 2, 1e-9);
  EXPECT_NEAR(stability_bound(0, 1), 1, 1e-9);
  EXPECT_LT(stability_bound(1, 0.5), 1.3);
  DemParams p;
  p.zeta_n = 30, p.zeta_t = 15, p.mu = 1;
  // Overdamped normal contacts (zeta_n = 30, no friction): two spheres on a ring (box 1.9
  // along x), so each touches the other on both sides; the relative coordinate is the mode
  // omega^2 = 2 kn / m_eff, rate 2 zeta_n. Just below its bound it relaxes to rest (both
  // overlaps 0.05); just above, the step-to-step oscillation grows until a contact opens and
  // never dies (the largest kinetic energy of the last 1000 steps is then not small).
  p.mu = 0, p.clip_normal = false;  // linear while both contacts are closed
  const double bound = stability_bound(std::sqrt(2 * p.kn / p.m_eff()), 2 * p.zeta_n);
  auto late_motion = [&](double dt) {
    DemSystem s(Box(1.9, 20, 20), {Vec3(0.5, 10, 10), Vec3(1.42, 10, 10)}, {1.0, 1.0}, p, dt);
    s.set_balance_limit(10);  // this test is about stability, not accuracy, near the bound
    double ke = 0;
    for (int k = 0; k < 10000; ++k) {
      s.step();
      if (k >= 9000) ke = std::max(ke, s.measure().kinetic);
    }
    return ke;
  };
  EXPECT_LT(late_motion(0.9 * bound), 1e-20);
  EXPECT_GT(late_motion(1.1 * bound), 1e-6);
}

TEST(Dem, OverdampedAndHighFrictionPackingsRunStablyAtTheDefaultStep) {
  for (double zeta : {30.0, 0.0}) {
    DemParams p;
    p.zeta_n = zeta, p.zeta_t = zeta / 2, p.mu = zeta > 0 ? 1 : 100;
    Packing pk = random_packing(100, 0.62, 9);
    DemSystem s(pk.box, pk.x, pk.d, p, time_scales(p, max_coordination(pk.box, pk.x, pk.d)).default_dt);
    const double e0 = s.initial_energy();
    const long steps = std::lround(10 / s.dt());
    for (long k = 0; k < steps; ++k) s.step();
    const DemMeasures m = s.measure();
    EXPECT_TRUE(std::isfinite(m.energy()));
    EXPECT_LT(s.max_balance_error() / e0, 5e-3) << "zeta_n " << zeta;
    if (zeta > 0) {
      EXPECT_LT(m.kinetic, 1e-2 * e0);  // overdamped: the motion dies out
    }
  }
}

// The default step keeps a margin below where a compressed frictional packing really goes
// unstable: three times the default still runs with a small energy-balance error (the
// network's Gershgorin bound, which it no longer follows, lies below the default).
TEST(Dem, ThreeTimesTheDefaultStepIsStillStableInACompressedPacking) {
  const Packing pk = settled_packing();
  const Positions v = random_velocities(pk.x.size(), 3, 1e-2);
  for (double zeta : {3.0, 30.0}) {
    DemParams p;
    p.zeta_n = zeta, p.zeta_t = zeta / 2, p.mu = 1;
    const TimeScales ts = time_scales(p, max_coordination(pk.box, pk.x, pk.d));
    EXPECT_GT(ts.default_dt, ts.network_bound) << "zeta_n " << zeta;
    EXPECT_LT(3 * ts.default_dt, ts.bound);
    DemSystem s(pk.box, pk.x, pk.d, p, 3 * ts.default_dt);
    s.set_velocities(v);
    const long steps = std::lround(20 / s.dt());
    EXPECT_NO_THROW(for (long k = 0; k < steps; ++k) s.step()) << "zeta_n " << zeta;
    EXPECT_LT(s.max_balance_error() / s.initial_energy(), 1e-3) << "zeta_n " << zeta;
  }
}

// DemSystem keeps its spheres in a spatial order of its own; what it hands out is in the
// caller's order: positions, diameters and velocities as given, and each contact seen from its
// lower index (i < j, j's image, the tangential force on i), sorted, matching the geometry of
// positions() (mixed sizes, a tilted box, friction, after 200 steps).
TEST(Dem, SpheresAreHandedOutInTheCallersOrderAndContactsFromTheLowerIndex) {
  Packing pk = random_packing(64, 0.7, 5, 0.3);
  Rng rng(7, "dem-sizes");
  for (double& d : pk.d) d = 0.85 + 0.3 * rng.uniform();
  DemParams p;
  p.mu = 1, p.zeta_n = 3, p.zeta_t = 1.5;
  DemSystem s(pk.box, pk.x, pk.d, p, 0.005);
  EXPECT_EQ(s.positions(), pk.x);
  EXPECT_EQ(s.diameter(), pk.d);
  const Positions v = random_velocities(pk.x.size(), 9, 0.1);
  s.set_velocities(v);
  EXPECT_EQ(s.velocities(), v);
  for (int k = 0; k < 200; ++k) s.step();
  const Positions x = s.positions();
  long overlapping = 0;  // counted from positions() over all images within reach
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = i + 1; j < x.size(); ++j)
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            const double sigma = 0.5 * (pk.d[i] + pk.d[j]);
            overlapping += (x[j] - x[i] + pk.box.image(Int3(a, b, c))).norm() < sigma;
          }
  const std::vector<DemContact>& cs = s.contacts();
  ASSERT_GT(cs.size(), 20u);
  EXPECT_EQ((long)cs.size(), overlapping);
  for (size_t k = 0; k < cs.size(); ++k) {
    const DemContact& c = cs[k];
    ASSERT_LT(c.i, c.j);
    if (k > 0) {
      EXPECT_TRUE(cs[k - 1].i < c.i || (cs[k - 1].i == c.i && cs[k - 1].j <= c.j));
    }
    const Vec3 d = x[(size_t)c.j] - x[(size_t)c.i] + pk.box.image(c.shift);
    EXPECT_NEAR(c.overlap, 0.5 * (pk.d[(size_t)c.i] + pk.d[(size_t)c.j]) - d.norm(), 1e-12);
    EXPECT_LE(std::abs(c.tangential_force.dot(d)), 1e-12 * (1 + c.tangential_force.norm()));
    EXPECT_LE(std::abs(c.spring.dot(d)), 1e-12 * (1 + c.spring.norm()));
  }
}

TEST(Dem, InitialContactsAreCountedUntilTheyOpen) {
  DemParams p;
  DemSystem s(Box::cubic(20), {Vec3(9.5, 10, 10), Vec3(10.49, 10, 10)}, {1.0, 1.0}, p, 1e-2);
  s.mark_initial_contacts();
  EXPECT_EQ(s.initial_contacts(), 1);
  EXPECT_EQ(s.surviving(), 1);
  for (int k = 0; k < 500; ++k) s.step();  // the pair springs apart and does not come back
  EXPECT_TRUE(s.contacts().empty());
  EXPECT_EQ(s.initial_contacts(), 1);  // still the count at the mark
  EXPECT_EQ(s.surviving(), 0);
}

// A sphere wider than the periodic box would touch its own images: the configuration is
// refused as bad data (exit 65 in the tools), not run. The same sphere in a box wider than it
// is accepted.
TEST(Dem, ABoxNarrowerThanASphereIsADataError) {
  DemParams p;
  EXPECT_THROW(DemSystem(Box::cubic(0.9), {Vec3(0, 0, 0)}, {1.0}, p, 1e-2), DataError);
  EXPECT_NO_THROW(DemSystem(Box::cubic(1.1), {Vec3(0, 0, 0)}, {1.0}, p, 1e-2));
}

// A negative friction coefficient is a bad request (exit 2), refused before any run; mu = 0
// (frictionless) is allowed.
TEST(Dem, ANegativeFrictionCoefficientIsAUsageError) {
  DemParams p;
  p.mu = 0;
  EXPECT_NO_THROW(check_params(p));
  p.mu = -1;
  EXPECT_THROW(check_params(p), UsageError);
}

TEST(Dem, ContactShearStressIsDUdGammaOverVAcrossLeesEdwardsImages) {
  // The start protocol (prepare_start) strains affinely; the contact stress of the strained
  // state is (1/V) dU/dgamma (the sign convention of aqs-shear), also through a box flip.
  Packing pk = random_packing(80, 0.6, 21, 0.45);
  DemParams p;
  auto energy = [&](double dg) {
    const DemStart st = prepare_start(pk.box, pk.x, pk.d, 1e-3, dg);
    return DemSystem(st.box, st.x, st.diameter, p, 0.01).measure().normal_spring;
  };
  for (double g : {0.0, 0.1}) {  // 0.45 + 0.1 of the box length: the tilt flips
    const DemStart st = prepare_start(pk.box, pk.x, pk.d, 1e-3, g);
    EXPECT_DOUBLE_EQ(st.box.shear_strain(), pk.box.shear_strain() + g);
    EXPECT_DOUBLE_EQ(st.diameter[0], 1 + 1e-3);
    const DemSystem s(st.box, st.x, st.diameter, p, 0.01);
    const double h = 1e-6, dudg = (energy(g + h) - energy(g - h)) / (2 * h);
    ASSERT_GT(std::abs(dudg), 1e-2);
    EXPECT_NEAR(s.measure().stress_contact(0, 2) * st.box.volume(), dudg, 1e-6 * std::abs(dudg));
  }
}

// The verdict: a stress that keeps its sign and size is jammed; one that flips sign, one that
// decays, a run with nothing after the start, and lost contacts are not; a negligible initial
// shear stress hands the stress test to the pressure.
TEST(Dem, VerdictNeedsTheStressKeptWithItsSignAndTheContacts) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<double> p(11, 1.0), z(11, 4.0);
  auto flat = [](double v0, double v) {
    std::vector<double> s(11, v);
    s[0] = v0;
    return s;
  };
  EXPECT_TRUE(jamming_verdict(t, flat(1e-2, 0.5e-2), p, z).jammed);
  EXPECT_TRUE(jamming_verdict(t, flat(-1e-2, -0.5e-2), p, z).jammed);  // negative, kept
  EXPECT_FALSE(jamming_verdict(t, flat(1e-2, -0.5e-2), p, z).jammed);  // flipped
  EXPECT_FALSE(jamming_verdict(t, flat(1e-2, 0.05e-2), p, z).jammed);  // decayed below 0.1
  std::vector<double> z_lost = z;
  z_lost[9] = z_lost[10] = 0;  // the window: the last tenth of the rows, 9 and 10
  EXPECT_FALSE(jamming_verdict(t, flat(1e-2, 0.5e-2), p, z_lost).jammed);  // Z 4 -> 0 in the window
  EXPECT_FALSE(jamming_verdict({0}, {1e-2}, {1.0}, {4.0}).jammed);         // only the start
  // Initial shear stress 1e-6 of the pressure: judged by the pressure.
  const Verdict kept = jamming_verdict(t, flat(1e-6, 0), p, z);
  EXPECT_TRUE(kept.jammed);
  EXPECT_EQ(kept.by, "pressure");
  EXPECT_FALSE(jamming_verdict(t, flat(1e-6, 0), flat(1.0, 0.01), z).jammed);  // pressure lost
}

// Growth (DemSystem::grow, used by lib/dem_compress): two spheres a gap apart that growth
// pushes into contact get the overlap the factor gives (the list is rebuilt as the cutoff
// eats into the skin), the growth work moves E(0) so the balance stays the integration error,
// and after the pair has flown apart the energy is all kinetic and conserved.
TEST(Dem, GrowthMakesTheContactItsFactorGivesAndKeepsTheEnergyBalance) {
  DemParams p;
  p.mu = 0.5;
  const Box box = Box::cubic(20);
  // Centres 1.3 apart: a skin of 0.1 does not list the pair at diameter 1.
  DemSystem s(box, {Vec3(9.35, 10, 10), Vec3(10.65, 10, 10)}, {1.0, 1.0}, p, 1e-3, 0.1);
  EXPECT_EQ(s.measure().contacts, 0);
  for (int k = 0; k < 31; ++k) s.grow(std::pow(1.31, 1.0 / 31));  // to diameter 1.31 in 31 steps
  ASSERT_EQ(s.measure().contacts, 1);
  EXPECT_NEAR(s.diameter()[0], 1.31, 1e-12);
  const double delta = 1.31 - 1.3;
  EXPECT_NEAR(s.measure().normal_spring, 0.5 * p.kn * delta * delta, 1e-15);
  EXPECT_NEAR(s.initial_energy(), 0.5 * p.kn * delta * delta, 1e-15);  // the growth work
  for (int k = 0; k < 20000; ++k) s.step();
  const DemMeasures m = s.measure();
  EXPECT_EQ(m.contacts, 0);
  EXPECT_NEAR(m.kinetic, s.initial_energy(), 1e-3 * s.initial_energy());  // undamped: elastic -> kinetic
  EXPECT_LT(s.max_balance_error(), 1e-3 * s.initial_energy());
}
