#include "hard_sphere_fluid.hpp"

#include "errors.hpp"
#include "random.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sj {

double carnahan_starling(double phi) {
  return (1 + phi + phi * phi - phi * phi * phi) / std::pow(1 - phi, 3);
}

namespace {

double tuned(double step, long accepted, long attempts, double target, double cap) {
  const double acc = (double)accepted / (double)attempts;
  const double factor = std::clamp(acc / target, 0.7, 1.3);
  return std::clamp(step * factor, 1e-6, cap);
}

double step_cap(const Box& box) { return 0.25 * box.perpendicular_widths().minCoeff(); }

// Random sequential insertion of n unit spheres at packing fraction phi.
Positions insert_randomly(const Box& box, long n, uint64_t seed) {
  Rng rng(seed, "placement");
  CellGrid grid(box, 1.0);
  grid.assign({});
  Positions pos;
  pos.reserve((size_t)n);
  const long max_attempts = 10000 * n + 1000;
  long attempts = 0;
  while ((long)pos.size() < n) {
    if (++attempts > max_attempts)
      throw InternalError("random insertion did not place all spheres; lower the insertion density");
    const Vec3 r = box.cartesian(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
    bool overlap = false;
    grid.for_each_near(r, -1, [&](int, const Vec3&, double) { overlap = true; });
    if (overlap) continue;
    grid.add(r);
    pos.push_back(r);
  }
  return pos;
}

// A lattice start at packing fraction phi when one fits (simple cubic, then BCC, then
// FCC, the first whose nearest-neighbour distance is >= 1 with at least n sites), with n
// sites chosen at random. SC and BCC are mechanically unstable for hard spheres and the
// vacancies speed melting, so the equilibration sweeps erase the lattice (tests check Q6).
std::optional<Positions> lattice_start(const Box& box, long n, uint64_t seed) {
  const double l = box.lx();
  struct Lattice {
    std::vector<Vec3> basis;
    double nn;  // nearest-neighbour distance in units of the cubic cell
  };
  const Lattice lattices[] = {{{Vec3(0, 0, 0)}, 1.0},
                              {{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5)}, std::sqrt(3.0) / 2},
                              {{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)}, std::sqrt(0.5)}};
  for (const Lattice& lat : lattices) {
    const long m = (long)std::floor(l * lat.nn / (1 + 1e-9));
    if (m < 1 || (long)lat.basis.size() * m * m * m < n) continue;
    const double a = l / m;
    Positions sites;
    for (long i = 0; i < m; ++i)
      for (long j = 0; j < m; ++j)
        for (long k = 0; k < m; ++k)
          for (const Vec3& b : lat.basis) sites.push_back(a * (Vec3((double)i, (double)j, (double)k) + b));
    Rng rng(seed, "lattice-sites");
    for (size_t i = sites.size() - 1; i > 0; --i) std::swap(sites[i], sites[rng.below(i + 1)]);
    sites.resize((size_t)n);
    return sites;
  }
  return std::nullopt;
}

}  // namespace

long mc_compress(HardSphereMC& mc, double phi, double acceptance, double& step, long max_sweeps,
                 const ProgressFn& progress) {
  long sweeps = 0;
  const long n = (long)mc.positions().size();
  if (phi <= mc.packing_fraction()) {
    // Expansion never creates an overlap: one rescale.
    mc.rescale(std::cbrt(mc.packing_fraction() / phi));
    return 0;
  }
  while (mc.packing_fraction() < phi) {
    if (sweeps >= max_sweeps) {
      std::ostringstream m;
      m << "MC compression stalled at phi = " << mc.packing_fraction() << " after " << sweeps
        << " sweeps (target " << phi << "); jam with ls-compress and decompress with gen-hs --from PACKING";
      throw NotDoneError(m.str());
    }
    const long acc = mc.sweep(step);
    ++sweeps;
    step = tuned(step, acc, n, acceptance, step_cap(mc.box()));
    const double m = mc.min_contact_ratio();
    const double s_target = std::cbrt(mc.packing_fraction() / phi);
    // The closest pair keeps half its gap. Gaps below 1e-12 are left to the next sweep:
    // halving them would be lost in the round-off of rescaled, rewrapped coordinates.
    const double s_gap = m - 1 > 1e-12 ? (1 + 0.5 * (m - 1)) / m : 1.0;
    const double s = std::max(s_target, s_gap);
    if (s < 1) mc.rescale(s);
    if (s == s_target) break;
    if (progress && sweeps % 100 == 0) {
      std::ostringstream msg;
      msg << "compressing: phi = " << mc.packing_fraction() << " after " << sweeps << " sweeps";
      progress(msg.str());
    }
  }
  return sweeps;
}

FluidResult run_production(HardSphereMC& mc, long tune, long sweeps, long sample_every, double acceptance,
                           double step, const ProgressFn& progress) {
  const long n = (long)mc.positions().size();
  for (long k = 0; k < tune; ++k) step = tuned(step, mc.sweep(step), n, acceptance, step_cap(mc.box()));
  FluidResult r;
  r.step = step;
  r.production_sweeps = sweeps;
  const auto& d = mc.diameters();
  const bool mono = std::all_of(d.begin(), d.end(), [&](double x) { return x == d[0]; });
  ContactValueEstimator est;
  long accepted = 0, samples = 0;
  for (long k = 1; k <= sweeps; ++k) {
    accepted += mc.sweep(step);
    if (mono && k % sample_every == 0) est.add_sample(mc), ++samples;
    if (progress && k % 200 == 0) progress("production sweep " + std::to_string(k) + " of " + std::to_string(sweeps));
  }
  if (sweeps > 0) r.acceptance = (double)accepted / ((double)sweeps * n);
  if (samples > 0) {
    const auto e = est.estimate();
    r.pressure = PressureReport{e.pressure, e.pressure_error, e.g_contact, e.g_error, e.samples, e.blocks};
  }
  r.box = mc.box();
  r.position = mc.positions();
  r.diameter = mc.diameters();
  r.sweeps_total = mc.sweeps_done();
  r.min_contact_ratio = mc.min_contact_ratio();
  return r;
}

FluidResult generate_fluid(const FluidRequest& req, const ProgressFn& progress) {
  // Start on a lattice at phi_start if one fits, else by random insertion at a density
  // where that is quick, and compress by MC.
  const Box start_box = Box::cubic(std::cbrt(req.n * M_PI / 6 / req.phi_start));
  std::optional<Positions> lattice = lattice_start(start_box, req.n, req.seed);
  const double phi_insert = std::min({req.phi_start, req.phi, 0.30});
  const Box box = lattice ? start_box : Box::cubic(std::cbrt(req.n * M_PI / 6 / phi_insert));
  HardSphereMC mc(box, lattice ? *lattice : insert_randomly(box, req.n, req.seed),
                  std::vector<double>((size_t)req.n, 1.0), req.seed);
  double step = 0.1;
  long compress = mc_compress(mc, req.phi_start, req.acceptance, step, req.max_compress_sweeps, progress);
  for (long k = 0; k < req.equil_sweeps; ++k) {
    step = tuned(step, mc.sweep(step), req.n, req.acceptance, step_cap(mc.box()));
    if (progress && k % 200 == 0) progress("equilibrating at phi_start: sweep " + std::to_string(k));
  }
  compress += mc_compress(mc, req.phi, req.acceptance, step, req.max_compress_sweeps, progress);
  const long tune = std::min<long>(100, req.sweeps / 10 + 1);
  FluidResult r = run_production(mc, tune, req.sweeps, req.sample_every, req.acceptance, step, progress);
  r.compress_sweeps = compress;
  return r;
}

}  // namespace sj
