// The DEM's integrator passes (lib/dem_integrator.hpp) on systems with known answers: a
// harmonic oscillator's orbit and energy under velocity Verlet, the dissipated work a linear
// dashpot's force books, and the fixed-order sums against a plain sum.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem_integrator.hpp"

using namespace sj;

namespace {

// m independent oscillators x'' = -w^2 x - c x' (unit mass), integrated as DemSystem::step()
// does: kick_drift, the force at the new position and predicted velocity, second_kick.
struct Oscillators {
  double w2, c, h;
  std::vector<double> x, v, v_old, vp, f, g, g_old;  // g: the dashpot's force
  Oscillators(size_t m, double w, double c_, double h_)
      : w2(w * w), c(c_), h(h_), x(m), v(m), v_old(m), vp(m), f(m), g(m), g_old(m) {
    for (size_t k = 0; k < m; ++k) x[k] = 1 + 0.1 * (double)k;  // different amplitudes
    force();
  }
  void force() {
    for (size_t k = 0; k < x.size(); ++k) g[k] = -c * vp[k], f[k] = -w2 * x[k] + g[k];
  }
  KickSums step() {
    const size_t m = x.size();
    g.swap(g_old);
    kick_drift(m, h, 0.5 * h, 1.0, f.data(), v.data(), v_old.data(), x.data(), vp.data());
    force();
    return second_kick<false>(m, 0.5 * h, nullptr, nullptr, f.data(), v.data(), v_old.data(), g.data(), g_old.data());
  }
};

}  // namespace

TEST(DemIntegrator, VelocityVerletFollowsAHarmonicOrbitAndKeepsItsEnergy) {
  // w = 1, h = 0.05: after one period x returns to its start to O(h^2) (phase error w^3 h^2 T / 24),
  // and the energy never drifts (a symplectic integrator: bounded error ~ (w h)^2 / 8).
  const double w = 1, h = 0.05, period = 2 * M_PI / w;
  Oscillators o(7, w, 0, h);  // 7: one vector of four and a scalar tail of three
  const std::vector<double> x0 = o.x;
  const long steps = std::lround(period / h);
  double worst = 0;
  for (long s = 0; s < steps; ++s) {
    o.step();
    for (size_t k = 0; k < o.x.size(); ++k) {
      const double e = 0.5 * o.v[k] * o.v[k] + 0.5 * o.x[k] * o.x[k], e0 = 0.5 * x0[k] * x0[k];
      worst = std::max(worst, std::abs(e - e0) / e0);
    }
  }
  EXPECT_LT(worst, 0.5 * (w * h) * (w * h));
  EXPECT_GT(worst, 0.01 * (w * h) * (w * h));  // and it is Verlet's error, not zero
  const double t = (double)steps * h;
  for (size_t k = 0; k < o.x.size(); ++k) EXPECT_NEAR(o.x[k], x0[k] * std::cos(w * t), 2e-3 * x0[k]) << k;
}

TEST(DemIntegrator, TheDashpotsBookedWorkIsTheEnergyTheOscillatorsLose) {
  // With a dashpot, E(t) + W(t) = E(0): second_kick's work term, (h/2) sum (g_old + g) . vbar,
  // is exactly the kinetic energy change that the dashpot's force causes, so the balance of
  // DemSystem closes to the integrator's own error, not to the damping's size.
  Oscillators o(9, 1.0, 0.3, 0.02);
  double e0 = 0;
  for (size_t k = 0; k < o.x.size(); ++k) e0 += 0.5 * o.x[k] * o.x[k];
  double lost = 0;
  for (int s = 0; s < 2000; ++s) lost -= 0.5 * o.h * o.step().work;
  double e = 0;
  for (size_t k = 0; k < o.x.size(); ++k) e += 0.5 * o.v[k] * o.v[k] + 0.5 * o.x[k] * o.x[k];
  EXPECT_GT(lost, 0.9 * e0);  // 40 time units at c = 0.3: most of the energy is gone
  EXPECT_NEAR(e + lost, e0, 2e-4 * e0);
}

TEST(DemIntegrator, FixedOrderSumsAreThePlainSumsToRoundOffAndDoNotDependOnTheTail) {
  for (size_t m : {1u, 3u, 4u, 5u, 12u, 13u, 301u}) {
    std::vector<double> v(m), wgt(m);
    double plain = 0, weighted = 0;
    for (size_t k = 0; k < m; ++k) {
      v[k] = std::sin(0.7 * (double)k + 0.1), wgt[k] = 1 + 0.01 * (double)k;
      plain += v[k] * v[k], weighted += wgt[k] * (v[k] * v[k]);
    }
    EXPECT_NEAR(sum_squares<false>(m, v.data(), nullptr), plain, 1e-14 * plain) << m;
    EXPECT_NEAR(sum_squares<true>(m, v.data(), wgt.data()), weighted, 1e-14 * weighted) << m;
    // second_kick's square term is the same sum (measure() relies on equal bits).
    std::vector<double> zero(m, 0.0), vv = v;
    const KickSums s =
        second_kick<false>(m, 0.0, nullptr, nullptr, zero.data(), vv.data(), v.data(), zero.data(), zero.data());
    EXPECT_EQ(s.square, sum_squares<false>(m, v.data(), nullptr)) << m;
    EXPECT_EQ(s.work, 0.0);
  }
}

TEST(DemIntegrator, AConstantTorqueSpinsARotorUpLinearly) {
  // kick_rotation then second_kick<true> (scale (h/2)/I per component, weight I): w(t) = t tau / I,
  // and the weighted square is sum I w^2.
  const size_t m = 6;
  const double h = 0.01;
  std::vector<double> torque(m), inv_i(m), half_inv_i(m), inertia(m), w(m, 0.0), w_old(m), wp(m), zero(m, 0.0);
  for (size_t k = 0; k < m; ++k)
    torque[k] = 1e-3 * (double)(k + 1), inertia[k] = 0.1 * (double)(k + 1), inv_i[k] = 1 / inertia[k],
    half_inv_i[k] = 0.5 * h / inertia[k];
  KickSums s;
  const int steps = 500;
  for (int n = 0; n < steps; ++n) {
    kick_rotation(m, 0.5 * h, torque.data(), inv_i.data(), w.data(), w_old.data(), wp.data());
    s = second_kick<true>(m, 0.5 * h, half_inv_i.data(), inertia.data(), torque.data(), w.data(), w_old.data(),
                          zero.data(), zero.data());
  }
  double square = 0;
  for (size_t k = 0; k < m; ++k) {
    const double want = steps * h * torque[k] / inertia[k];
    EXPECT_NEAR(w[k], want, 1e-12 * want) << k;
    EXPECT_NEAR(wp[k], w[k], 0.5 * h * torque[k] / inertia[k] * (1 + 1e-9)) << k;  // predicted: half a kick ahead
    square += inertia[k] * w[k] * w[k];
  }
  EXPECT_NEAR(s.square, square, 1e-13 * square);
}
