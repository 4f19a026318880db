// Event-driven MD of growing hard spheres (event_md.hpp) and the LS protocol
// (ls_compress.hpp): analytic collision times for two and three bodies with and without
// growth, conservation laws, the Carnahan-Starling pressure, no overlaps ever, jamming in
// cubic and tilted boxes, and the extreme cases (tiny N, already at contact, overlaps).
#include <gtest/gtest.h>

#include <cmath>

#include "errors.hpp"
#include "event_md.hpp"
#include "event_queue.hpp"
#include "hard_sphere_fluid.hpp"
#include "ls_compress.hpp"
#include "random.hpp"

using namespace sj;

namespace {

// A hard-sphere fluid of n unit spheres at phi by the library's MC route (no overlaps).
FluidResult fluid(long n, double phi, uint64_t seed) {
  FluidRequest req;
  req.n = n;
  req.phi = phi;
  req.phi_start = phi;
  req.equil_sweeps = 100;
  req.sweeps = 0;
  req.seed = seed;
  return generate_fluid(req, [](const std::string&) {});
}

// Random sequential insertion of n unit spheres in any box, checked by brute-force
// minimum image (independent of the cell lists under test).
Positions insert_randomly(const Box& box, int n, uint64_t seed) {
  Rng rng(seed, "test-insertion");
  Positions pos;
  while ((int)pos.size() < n) {
    const Vec3 r = box.cartesian(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
    bool free = true;
    for (const Vec3& q : pos) free = free && box.minimum_image(q - r).norm() > 1;
    if (free) pos.push_back(r);
  }
  return pos;
}

// Smallest distance / contact over all pairs by brute-force minimum image.
double brute_min_ratio(const Box& box, const Positions& pos, const std::vector<double>& d) {
  double best = 1e300;
  for (size_t i = 0; i < pos.size(); ++i)
    for (size_t j = i + 1; j < pos.size(); ++j)
      best = std::min(best, box.minimum_image(pos[j] - pos[i]).norm() / (0.5 * (d[i] + d[j])));
  return best;
}

Positions fcc(int m, double a) {
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  Positions p;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        for (const Vec3& b : basis) p.push_back(a * (Vec3(i, j, k) + b) + Vec3(0.1, 0.1, 0.1));
  return p;
}

EventMDOptions no_rescale(double rate) {
  EventMDOptions o;
  o.rate = rate;
  o.temperature_tol = 1e9;  // analytic tests: no velocity rescaling in between
  return o;
}

}  // namespace

TEST(EventMD, CollisionTimeMatchesClosedForms) {
  // Head-on, no growth: gap 2 closed at speed 2.
  EXPECT_NEAR(collision_time(Vec3(3, 0, 0), Vec3(-2, 0, 0), 1, 0), 1.0, 1e-15);
  // Oblique, impact parameter 0.5: (3 - t)^2 + 0.25 = 1.
  EXPECT_NEAR(collision_time(Vec3(3, 0.5, 0), Vec3(-1, 0, 0), 1, 0), 3 - std::sqrt(0.75), 1e-14);
  // Missing: impact parameter above the diameter.
  EXPECT_EQ(collision_time(Vec3(3, 1.2, 0), Vec3(-1, 0, 0), 1, 0), kNoEvent);
  // Receding, no growth: never.
  EXPECT_EQ(collision_time(Vec3(3, 0, 0), Vec3(1, 0, 0), 1, 0), kNoEvent);
  // Approaching with growth: 3 - 2t = 1 + 0.5 t.
  EXPECT_NEAR(collision_time(Vec3(3, 0, 0), Vec3(-2, 0, 0), 1, 0.5), 0.8, 1e-15);
  // Receding slower than the growth: 2 + 0.1 t = 1 + t.
  EXPECT_NEAR(collision_time(Vec3(2, 0, 0), Vec3(0.1, 0, 0), 1, 1), 1 / 0.9, 1e-14);
  // At rest, growing: 1 + 0.25 t = 2.
  EXPECT_NEAR(collision_time(Vec3(0, 2, 0), Vec3(0, 0, 0), 1, 0.25), 4.0, 1e-14);
  // Touching by round-off: approaching collides now; receding with growth comes back
  // when A t^2 + 2 b t = 0, t = -2b / A (|dr| = sigma: b = 0.1 - 1, A = 0.01 - 1... here
  // dv = 0.1 along dr, a = 1: b = 0.1 - 1 < 0, so it collides now).
  EXPECT_EQ(collision_time(Vec3(1 - 1e-16, 0, 0), Vec3(-0.1, 0, 0), 1, 0), 0.0);
  EXPECT_EQ(collision_time(Vec3(1, 0, 0), Vec3(0.1, 0, 0), 1, 1), 0.0);
  EXPECT_EQ(collision_time(Vec3(1, 0, 0), Vec3(2, 0, 0), 1, 1), kNoEvent);
  const double t = collision_time(Vec3(1, 0, 0), Vec3(0.5, 0.5, 0), 1, 1.5);  // b = 0.5 - 1.5 < 0
  EXPECT_EQ(t, 0.0);
  // The prune never drops an event earlier than the limit.
  EXPECT_NEAR(collision_time(Vec3(3, 0, 0), Vec3(-2, 0, 0), 1, 0.5, 0.81), 0.8, 1e-15);
  EXPECT_EQ(collision_time(Vec3(3, 0, 0), Vec3(-2, 0, 0), 1, 0, 0.5), kNoEvent);
  EXPECT_NEAR(shell_exit_time(Vec3(0, 0, 0), Vec3(2, 0, 0), 0.5), 0.25, 1e-15);
}

TEST(EventMD, QueueAlwaysYieldsTheEarliest) {
  for (int n : {1, 2, 3, 7, 64, 1000}) {
    EventQueue q(n);
    std::vector<double> t((size_t)n);
    Rng rng(3, "queue", (uint64_t)n);
    for (int i = 0; i < n; ++i) t[(size_t)i] = rng.uniform();
    q.assign(t);
    for (int step = 0; step < 5000; ++step) {
      const int i = (int)rng.below((uint64_t)n);
      t[(size_t)i] = rng.uniform() < 0.05 ? EventQueue::kNever : rng.uniform();
      q.set(i, t[(size_t)i]);
      const int best = (int)(std::min_element(t.begin(), t.end()) - t.begin());
      ASSERT_EQ(q.top_time(), t[(size_t)best]);
      ASSERT_EQ(t[(size_t)q.top()], t[(size_t)best]);
    }
  }
}

TEST(EventMD, TwoBodiesHeadOnWithAndWithoutGrowth) {
  const Box box = Box::cubic(20);
  for (double g : {0.0, 0.25}) {
    // Velocities +-1 along x already have v_rms = 1 and zero momentum: kept as given.
    EventMD md(box, {Vec3(5, 10, 10), Vec3(8, 10, 10)}, {1, 1}, {Vec3(1, 0, 0), Vec3(-1, 0, 0)}, no_rescale(g));
    std::vector<CollisionRecord> hits;
    md.on_collision = [&](const CollisionRecord& c) { hits.push_back(c); };
    md.run(1);
    ASSERT_EQ(hits.size(), 1u);
    const double a = 2 * g;        // d(sigma)/dt for unit diameters
    const double t = 2 / (2 + a);  // 3 - 2t = 1 + a t
    EXPECT_NEAR(hits[0].time, t, 1e-14) << "g = " << g;
    // LS rule: normal relative velocity -2 -> 2a + 2; each sphere gets 1 + a back.
    EXPECT_NEAR(md.velocities()[0][0], -(1 + a), 1e-14);
    EXPECT_NEAR(md.velocities()[1][0], 1 + a, 1e-14);
    EXPECT_NEAR(md.scale(), 1 + a * t, 1e-14);
  }
}

TEST(EventMD, TwoBodiesAtRestMeetByGrowthAlone) {
  // Two spheres at rest 3 apart, diameters 1 + 2 g t: contact at t = 1 / g. A single
  // sphere would have no frame to move in; two at rest keep v = 0 (nothing to rescale).
  const double g = 0.5;
  EventMD md(Box::cubic(20), {Vec3(5, 10, 10), Vec3(8, 10, 10)}, {1, 1}, {Vec3::Zero(), Vec3::Zero()}, no_rescale(g));
  double when = -1;
  md.on_collision = [&](const CollisionRecord& c) { when = c.time; };
  md.run(1);
  EXPECT_NEAR(when, 1 / g, 1e-13);
  // Afterwards they separate at the growth rate a = 2g in the frame of the surfaces.
  EXPECT_NEAR(md.velocities()[1][0] - md.velocities()[0][0], 2 * (2 * g), 1e-13);
}

TEST(EventMD, ThreeBodiesInALine) {
  // A at 0 hits B at 2, which then hits C at 4.5. Input velocities (1, 0, 0) become
  // (2/3, -1/3, -1/3) lambda after the momentum is removed; times follow from lambda.
  const Box box = Box::cubic(30);
  for (double g : {0.0, 0.05}) {
    const Positions pos = {Vec3(10, 15, 15), Vec3(12, 15, 15), Vec3(14.5, 15, 15)};
    EventMD md(box, pos, {1, 1, 1}, {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0)}, no_rescale(g));
    const double lambda = md.velocities()[0][0] - md.velocities()[1][0];
    ASSERT_NEAR(lambda, 3 / std::sqrt(2.0), 1e-14);  // v_rms = 1
    std::vector<CollisionRecord> hits;
    md.on_collision = [&](const CollisionRecord& c) { hits.push_back(c); };
    md.run(2);
    ASSERT_EQ(hits.size(), 2u);
    const double a = 2 * g;
    const double t1 = 1 / (lambda + a);  // 2 - lambda t = 1 + a t
    // After it B moves at 2 lambda / 3 + a, C at -lambda / 3, 2.5 apart at t1.
    const double t2 = t1 + (1.5 - a * t1) / (lambda + 2 * a);
    EXPECT_EQ(std::min(hits[0].i, hits[0].j), 0);
    EXPECT_NEAR(hits[0].time, t1, 1e-14) << "g = " << g;
    EXPECT_EQ(std::min(hits[1].i, hits[1].j), 1);
    EXPECT_NEAR(hits[1].time, t2, 1e-14) << "g = " << g;
  }
}

TEST(EventMD, MomentumAndEnergyConservation) {
  const FluidResult f = fluid(256, 0.45, 5);
  for (double g : {0.0, 0.01}) {
    EventMDOptions o;
    o.rate = g;
    EventMD md(f.box, f.position, f.diameter, {}, o, 7);
    const double k0 = md.kinetic_energy();
    EXPECT_NEAR(k0, 128, 1e-10);  // v_rms = 1
    for (int c = 0; c < 100; ++c) {
      md.run(128);
      ASSERT_LT(md.momentum().norm(), 1e-11);
      ASSERT_GT(md.min_contact_ratio(), 1 - 1e-13);
    }
    if (g == 0)
      EXPECT_NEAR(md.kinetic_energy() / k0, 1, 1e-12) << "energy drift at zero growth";
    else
      EXPECT_GT(md.rescales(), 0);
  }
}

// Spheres are renumbered internally (spatial sorting at every list rebuild): whatever
// comes out must still be in the input order.
TEST(EventMD, OutputsStayInInputOrderDespiteSpatialSorting) {
  const FluidResult f = fluid(500, 0.3, 11);
  std::vector<double> d(f.diameter);
  for (size_t i = 0; i < d.size(); ++i) d[i] *= 1 - 0.2 * (double)(i % 7) / 7;  // polydisperse: order visible
  Positions v(f.position.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = Vec3((double)i, -(double)i, 0.5 * (double)i);
  EventMD md(f.box, f.position, d, v, no_rescale(0), 1);
  const Positions p = md.positions(), w = md.velocities();
  const std::vector<double> d_out = md.diameters();
  Vec3 mean = Vec3::Zero();
  for (const Vec3& x : v) mean += x;
  mean /= (double)v.size();
  double vscale = 0;
  for (const Vec3& x : v) vscale += (x - mean).squaredNorm();
  vscale = std::sqrt(v.size() / vscale);
  for (size_t i = 0; i < d.size(); ++i) {
    ASSERT_EQ(d_out[i], d[i]);
    ASSERT_LT(f.box.minimum_image(p[i] - f.position[i]).norm(), 1e-12);
    ASSERT_LT((w[i] - (v[i] - mean) * vscale).norm(), 1e-12);
  }
  // And collision records name input indices: sphere i's partner is a true neighbour.
  md.on_collision = [&](const CollisionRecord& c) {
    const Positions now = md.positions();
    const double r = f.box.minimum_image(now[(size_t)c.j] - now[(size_t)c.i]).norm();
    EXPECT_NEAR(r, 0.5 * (d[(size_t)c.i] + d[(size_t)c.j]), 1e-9);
  };
  md.run(50);
}

TEST(EventMD, CarnahanStarlingPressureAtZeroGrowth) {
  // Collision virial at phi = 0.45, N = 500: CS 9.3847; finite-N effects are far below
  // the error bar here.
  const FluidResult f = fluid(500, 0.45, 11);
  LsRequest req;
  req.rate = 0;
  req.cycles = 3000;
  req.equil_cycles = 300;
  const LsResult r = ls_compress(f.box, f.position, f.diameter, {}, req, "test");
  EXPECT_EQ(r.stop_reason, "cycles");
  EXPECT_NEAR(r.phi, 0.45, 1e-12);
  EXPECT_LT(r.pressure.error, 0.05);
  EXPECT_NEAR(r.pressure.mean, carnahan_starling(0.45), 3 * r.pressure.error) << "+- " << r.pressure.error;
}

TEST(EventMD, JamsNearRandomCloseWithoutOverlap) {
  // From a random (lattice-free) start at phi = 0.3: a short MC fluid of N = 256 can
  // remember its start lattice and jam as a crystal.
  const int n = 256;
  const Box box = Box::cubic(std::cbrt(n * M_PI / 6 / 0.3));
  LsRequest req;
  req.rate = 0.01;
  const LsResult r = ls_compress(box, insert_randomly(box, n, 21), std::vector<double>(n, 1.0), {}, req, "test");
  EXPECT_EQ(r.stop_reason, "pressure");
  EXPECT_GT(r.reduced_pressure, 1e12);
  EXPECT_GT(r.phi, 0.62);
  EXPECT_LT(r.phi, 0.65);
  EXPECT_FALSE(r.crystallised);
  EXPECT_GE(brute_min_ratio(r.box, r.position, r.diameter), 1.0);
  EXPECT_GE(r.min_contact_ratio, 1.0);
  // Near contacts are at gaps ~ 3/P: Z by the paper's rule close to 5.5 at this rate.
  EXPECT_GT(r.contacts_table1.z_non_rattler, 5.0);
  EXPECT_LT(r.contacts_table1.z_non_rattler, 6.1);
}

TEST(EventMD, TiltedBoxAtAnyTilt) {
  // A tilted box (xz = 0.3 L, and the same lattice written with xz = L, a flip away):
  // random insertion at phi = 0.3, then jamming; no overlap by brute force.
  const int n = 200;
  const double l = std::cbrt(n * M_PI / 6 / 0.3);
  for (double tilt : {0.3, 0.5, 1.0}) {
    const Box box(l, l, l, 0, tilt * l, 0);
    const Positions pos = insert_randomly(box, n, 4);
    LsRequest req;
    req.rate = 0.02;
    const LsResult r = ls_compress(box, pos, std::vector<double>((size_t)n, 1.0), {}, req, "test");
    EXPECT_EQ(r.stop_reason, "pressure") << "tilt " << tilt;
    EXPECT_GT(r.phi, 0.60) << "tilt " << tilt;
    EXPECT_LT(r.phi, 0.65) << "tilt " << tilt;
    EXPECT_GE(brute_min_ratio(box, r.position, r.diameter), 1.0) << "tilt " << tilt;
    EXPECT_EQ(r.box.xz(), box.xz());
  }
}

TEST(EventMD, SmallSystemsAndExtremeRates) {
  for (int n : {2, 4, 13}) {
    const double l = std::cbrt(n * M_PI / 6 / 0.2);
    const Box box = Box::cubic(l);
    const Positions pos = insert_randomly(box, n, 9);
    for (double g : {1.0, n == 2 ? 1e-5 : 1e-4}) {
      LsRequest req;
      req.rate = g;
      req.max_collisions = 20000000;
      const LsResult r = ls_compress(box, pos, std::vector<double>((size_t)n, 1.0), {}, req, "test");
      EXPECT_TRUE(r.stop_reason == "pressure" || r.stop_reason == "growth")
          << "n " << n << " g " << g << ": " << r.stop_reason;
      EXPECT_GE(brute_min_ratio(box, r.position, r.diameter), 1.0) << "n " << n << " g " << g;
      // Tiny periodic boxes jam early: a chain of a sphere and its images (2 d = L for
      // N = 2) stops the growth, so only "denser than the start" is certain.
      EXPECT_GT(r.phi, 0.2) << "n " << n << " g " << g;
      EXPECT_LT(r.phi, 0.7405) << "n " << n << " g " << g;
    }
  }
}

TEST(EventMD, AlreadyAtContactAndShrinkOverlaps) {
  // FCC at close packing: every sphere touches 12 others. It is jammed already; LS must
  // stop at once, overlap nothing, and call it a crystal.
  const double a = std::sqrt(2.0);
  const Box box = Box::cubic(4 * a);
  const Positions pos = fcc(4, a);
  LsRequest req;
  req.rate = 0.1;
  const LsResult r = ls_compress(box, pos, std::vector<double>(pos.size(), 1.0), {}, req, "test");
  EXPECT_NEAR(r.phi, M_PI / std::sqrt(18.0), 1e-9);
  EXPECT_LT(r.collisions, 200000);
  EXPECT_TRUE(r.crystallised);
  EXPECT_EQ(r.state, "crystallised");
  EXPECT_GE(r.min_contact_ratio, 1.0);
  // Overlapping input (diameters 1.001 in the same lattice): refused unless shrunk.
  const std::vector<double> big(pos.size(), 1.001);
  EXPECT_THROW(ls_compress(box, pos, big, {}, req, "test"), DataError);
  req.shrink_overlaps = true;
  const LsResult s = ls_compress(box, pos, big, {}, req, "test");
  EXPECT_NEAR(s.input_shrink, 1 - 1 / 1.001, 1e-9);
  EXPECT_LT(s.max_displacement, 1e-6);
  EXPECT_GE(brute_min_ratio(box, s.position, s.diameter), 1.0);
}

TEST(Rigidity, ClosePackedCrystalIsJammedAFluidIsNot) {
  // FCC at close packing (touching spheres) in a fixed periodic box cannot make room for
  // larger spheres: the relaxed pressure stays of order eps. A fluid at phi = 0.45 has room:
  // its overlaps relax away (pressure at the minimiser's residual, ~1e-18).
  const int m = 3;
  const double a = std::sqrt(2.0);  // cubic cell of FCC with nearest neighbours at 1
  Positions fcc;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        for (const Vec3& b : {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)})
          fcc.push_back(a * (Vec3(i, j, k) + b));
  RigidityOptions opt;
  opt.eps = 1e-4;
  const RigidityResult c = rigidity_test(Box::cubic(m * a), fcc, std::vector<double>(fcc.size(), 1.0), opt);
  EXPECT_EQ(c.verdict, "jammed");
  EXPECT_GT(c.pressure, 0.1 * opt.eps);
  EXPECT_EQ(c.force_bearing, 6 * (long)fcc.size());  // 12 neighbours each
  EXPECT_NEAR(c.z_force_bearing, 12, 1e-12);

  const FluidResult f = fluid(200, 0.45, 3);
  const RigidityResult u = rigidity_test(f.box, f.position, f.diameter, opt);
  EXPECT_EQ(u.verdict, "unjammed");
  // Relaxed to the minimiser's tolerance: at most a few overlaps of ~1e-14 are left.
  EXPECT_LT(u.force_bearing, 5);
  EXPECT_LT(u.pressure, 1e-12);
}

TEST(LsCompress, RescaleSchedulesAndRigidityLabels) {
  // cycle: exactly one rescale per N/2 collisions; heating: whenever K grew by 10 %
  // (at g = 0.1 more often than once per cycle). Every diverged state carries a rigidity verdict
  // and its label follows it.
  FluidRequest fr;  // long enough MC that no memory of the start lattice is left
  fr.n = 256;
  fr.equil_sweeps = 1000;
  fr.sweeps = 0;
  fr.seed = 5;
  const FluidResult f = generate_fluid(fr, nullptr);
  LsRequest req;
  req.rate = 0.1;
  req.rescale = RescaleSchedule::cycle;
  const LsResult c = ls_compress(f.box, f.position, f.diameter, {}, req, "test");
  EXPECT_EQ(c.rescales, c.collisions / 128);
  req.rescale = RescaleSchedule::heating;
  const LsResult h = ls_compress(f.box, f.position, f.diameter, {}, req, "test");
  EXPECT_GT(h.rescales, h.collisions / 128);  // g = 0.1 heats by more than 10 % per cycle
  for (const LsResult* r : {&c, &h}) {
    ASSERT_EQ(r->stop_reason, "pressure");
    ASSERT_TRUE(r->rigidity.has_value());
    const bool rigid = r->rigidity->pressure > kRigidPressure * r->rigidity->eps;
    EXPECT_EQ(r->state, rigid ? "jammed" : "arrested") << r->rigidity->pressure;
  }
  req.rigidity_eps = 0;
  EXPECT_EQ(ls_compress(f.box, f.position, f.diameter, {}, req, "test").state, "diverged");
}
