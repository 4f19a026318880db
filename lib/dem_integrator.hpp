// The DEM's integrator: velocity Verlet's passes over flat arrays (three numbers per sphere,
// m = 3N), in vector lanes (internal to lib/dem.cpp; included by
// tests/unit/test_dem_integrator.cpp). DemSystem::step() calls them in the order kick_drift
// (and kick_rotation), force evaluation, second_kick; measure() uses sum_squares. Not a public
// interface: everything is in an unnamed namespace, so each includer gets its own copy.
#pragma once
#include <cstddef>

#include "simd.hpp"

namespace sj {
namespace {

// The integrator's passes over the flat arrays (three numbers per sphere, m = 3N), in vector
// lanes. Element by element the arithmetic is the scalar one; the sums keep four partial sums
// in a fixed order, so every clone gives the same bits.

// First half kick and drift: v += (h/2) a, x += h v, and the predicted velocity v + (h/2) a
// for the velocity-dependent forces; v(t) kept for the dissipated work. (Rotation: the same
// without the drift, scale = 1/I per component.)
SJ_VECTOR_CLONES void kick_drift(size_t m, double h, double half, double inv_m, const double* f, double* v,
                                 double* v_old, double* x, double* vp) {
#pragma omp simd
  for (size_t k = 0; k < m; ++k) {
    const double a = f[k] * inv_m;
    v_old[k] = v[k];
    const double vk = v[k] + half * a;
    v[k] = vk;
    x[k] += h * vk;
    vp[k] = vk + half * a;
  }
}
SJ_VECTOR_CLONES void kick_rotation(size_t m, double half, const double* torque, const double* inv_i, double* w,
                                    double* w_old, double* wp) {
#pragma omp simd
  for (size_t k = 0; k < m; ++k) {
    const double alpha = torque[k] * inv_i[k];
    w_old[k] = w[k];
    const double wk = w[k] + half * alpha;
    w[k] = wk;
    wp[k] = wk + half * alpha;
  }
}
// Second half kick, v += scale f (scale = h/2m, or (h/2)/I per component), with the sums of
// the balance: sum (g_old + g) . (v_old + v) / 2 (g the non-spring force: dissipated work) and
// sum weight v^2 (weight 1, or I per component).
struct KickSums {
  double work = 0, square = 0;
};
template <bool kPerComponent>
SJ_VECTOR_CLONES KickSums second_kick(size_t m, double scale0, const double* scale, const double* weight,
                                      const double* f, double* v, const double* v_old, const double* g,
                                      const double* g_old) {
  Lanes4 work = {0, 0, 0, 0}, square = work;
  size_t k = 0;
  for (; k + 4 <= m; k += 4) {
    Lanes4 vf, vv, vo, vg, vgo, sc = {scale0, scale0, scale0, scale0}, wt = {1, 1, 1, 1};
    load4(f + k, vf), load4(v + k, vv), load4(v_old + k, vo), load4(g + k, vg), load4(g_old + k, vgo);
    if (kPerComponent) load4(scale + k, sc), load4(weight + k, wt);
    vv += sc * vf;
    store4(v + k, vv);
    work += (vgo + vg) * (0.5 * (vo + vv));
    square += kPerComponent ? wt * (vv * vv) : vv * vv;
  }
  double w0 = work[0], w1 = work[1], w2 = work[2], w3 = work[3];
  double s0 = square[0], s1 = square[1], s2 = square[2], s3 = square[3];
  for (; k < m; ++k) {
    v[k] += (kPerComponent ? scale[k] : scale0) * f[k];
    w0 += (g_old[k] + g[k]) * (0.5 * (v_old[k] + v[k]));
    s0 += kPerComponent ? weight[k] * (v[k] * v[k]) : v[k] * v[k];
  }
  return {fixed_sum(w0, w1, w2, w3), fixed_sum(s0, s1, s2, s3)};
}

// sum weight v^2 over m numbers (weight 1 without kWeighted), in second_kick's four partial
// sums: measure()'s kinetic energies are then bitwise those of the balance.
template <bool kWeighted>
SJ_VECTOR_CLONES double sum_squares(size_t m, const double* v, const double* weight) {
  Lanes4 square = {0, 0, 0, 0};
  size_t k = 0;
  for (; k + 4 <= m; k += 4) {
    Lanes4 vv, wt = {1, 1, 1, 1};
    load4(v + k, vv);
    if (kWeighted) load4(weight + k, wt);
    square += kWeighted ? wt * (vv * vv) : vv * vv;
  }
  double s0 = square[0], s1 = square[1], s2 = square[2], s3 = square[3];
  for (; k < m; ++k) s0 += kWeighted ? weight[k] * (v[k] * v[k]) : v[k] * v[k];
  return fixed_sum(s0, s1, s2, s3);
}

}  // namespace
}  // namespace sj
