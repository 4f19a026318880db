#include "rigidity.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "errors.hpp"
#include "harmonic.hpp"
#include "minimize.hpp"

namespace sj {

RigidityResult rigidity_test(const Box& box, const Positions& position, const std::vector<double>& diameter,
                             const RigidityOptions& opt) {
  if (!(opt.eps > 0) || !(opt.eps < 0.1)) throw UsageError("the rigidity growth eps must be in (0, 0.1)");
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = position.size();
  std::vector<double> grown = diameter;
  for (double& d : grown) d *= 1 + opt.eps;
  const double mean_d = std::accumulate(grown.begin(), grown.end(), 0.0) / (double)n;
  // A skin of a tenth of a diameter: the relaxation moves spheres by about eps.
  HarmonicSpheres spheres(box, position, grown, 1.0, 0.0, 0.1 * mean_d);
  std::vector<double> x(3 * n);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) x[3 * i + (size_t)a] = position[i][a];
  MinimizeOptions mo;
  mo.method = Method::cg;
  mo.ftol = opt.ftol;
  mo.max_iterations = opt.max_iterations;
  mo.max_displacement = 0.1 * mean_d;
  const MinimizeResult m = minimize(spheres, x.data(), mo);
  const Measures meas = spheres.measure(x.data(), 0.0);
  RigidityResult r;
  r.eps = opt.eps;
  r.pressure = meas.pressure;
  r.energy_per_sphere = meas.energy / (double)n;
  r.residual = m.residual;
  r.iterations = m.iterations;
  r.evaluations = m.evaluations;
  r.converged = m.converged;
  const HarmonicSpheres::ContactList c = spheres.contacts(x.data());
  r.force_bearing = (long)c.pairs.size();
  std::vector<int> z(n, 0);
  for (const auto& p : c.pairs) ++z[(size_t)p[0]], ++z[(size_t)p[1]];
  const long carrying = (long)std::count_if(z.begin(), z.end(), [](int k) { return k > 0; });
  r.z_force_bearing = carrying > 0 ? 2.0 * (double)r.force_bearing / (double)carrying : 0;
  // Zero energy is exact (no pair overlaps any more): unjammed whatever the residual.
  if (meas.energy == 0 || (m.converged && r.pressure < kRigidPressure * opt.eps))
    r.verdict = "unjammed";
  else if (m.converged)
    r.verdict = "jammed";
  else
    r.verdict = "undecided";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace sj
