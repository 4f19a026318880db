#include "hard_sphere_fluid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "bond_order.hpp"
#include "errors.hpp"
#include "event_md.hpp"
#include "random.hpp"
#include "stats.hpp"
#include "time_series.hpp"

namespace sj {

Compression parse_compression(const std::string& name) {
  if (name == "md") return Compression::md;
  if (name == "mc") return Compression::mc;
  throw UsageError("--compress-method must be md or mc, not '" + name + "'");
}

double carnahan_starling(double phi) { return (1 + phi + phi * phi - phi * phi * phi) / std::pow(1 - phi, 3); }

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
    // In sequence (argument order is unspecified: see EventMD's velocities); z, y, x as GCC did.
    const double sz = rng.uniform(), sy = rng.uniform(), sx = rng.uniform();
    const Vec3 r = box.cartesian(Vec3(sx, sy, sz));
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
  const Lattice lattices[] = {
      {{Vec3(0, 0, 0)}, 1.0},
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
      m << "MC compression stalled at phi = " << mc.packing_fraction() << " after " << sweeps << " sweeps (target "
        << phi << "); jam with ls-compress and decompress with gen-hs --from PACKING";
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

MdStageReport md_compress(HardSphereMC& mc, double phi, const MdCompression& opt, uint64_t seed,
                          const ProgressFn& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  MdStageReport r;
  r.rate = opt.rate;
  r.phi_from = mc.packing_fraction();
  const std::vector<double>& diameter = mc.diameters();
  const long long n = (long long)diameter.size();
  const long long cycle = std::max<long long>(50, n / 2);
  Box box = mc.box();
  Positions pos = mc.positions(), vel;
  {
    // Growth to exactly phi: d = d0 s with s^3 = phi / phi_from.
    EventMDOptions grow;
    grow.rate = opt.rate;
    EventMD md(box, pos, diameter, {}, grow, seed);
    const double s_target = std::cbrt(phi / r.phi_from);
    while (md.last_limit() != RunLimit::scale) {
      const WindowStats w = md.run(cycle, s_target);
      if (md.last_limit() == RunLimit::self_contact)
        throw NotDoneError("the box is too small for phi = " + num(phi) + ": spheres touch their own images");
      // Far below jamming a fluid at g <= 0.01 stays at moderate pressure; a diverging one
      // jammed on the way (too fast a rate, or phi beyond what a fluid reaches).
      if (md.last_limit() == RunLimit::none && w.reduced_pressure() > 1e4)
        throw NotDoneError("event-driven compression jammed at phi = " + num(md.packing_fraction()) +
                           " before reaching " + num(phi) + "; lower --md-rate");
    }
    r.compress_collisions = md.collisions();
    const double s = md.scale();
    pos = md.positions();
    vel = md.velocities();
    // Lengths over s: the diameters are the MC's again and phi is the target.
    box = Box(box.lx() / s, box.ly() / s, box.lz() / s, box.xy() / s, box.xz() / s, box.yz() / s);
    for (Vec3& x : pos) x /= s;
  }
  EventMDOptions still;  // rate 0: plain EDMD at phi
  EventMD md(box, pos, diameter, vel, still, seed);
  std::vector<double> z;
  double free_time = 0;
  for (;;) {
    const WindowStats w = md.run(cycle);
    z.push_back(w.reduced_pressure());
    free_time = w.time * (double)n / (2.0 * (double)cycle);  // mean time between a sphere's collisions
    const double per_sphere = (double)md.collisions() / (double)n;
    if (per_sphere >= opt.min_collisions && md.mean_square_displacement() >= opt.msd) {
      r.msd_reached = true;
      break;
    }
    if (per_sphere >= opt.max_collisions) break;
    if (progress && z.size() % 200 == 0) {
      std::ostringstream m;
      m << "relaxing at phi = " << phi << ": " << md.collisions() << " collisions, msd "
        << md.mean_square_displacement() << ", P/(rho kT) " << z.back();
      progress(m.str());
    }
  }
  // End between collisions (a quarter of a free time on), not at one: no pair is left at
  // contact, where round-off could place it a few ulps inside.
  md.run(std::numeric_limits<long long>::max() / 4, 0, md.total_time() + 0.25 * free_time);
  r.relax_collisions = md.collisions();
  r.relax_time = md.total_time();
  r.msd = md.mean_square_displacement();
  const SeriesEstimate p = equilibrated_estimate(z);
  r.pressure = p.blocking.mean;
  r.pressure_error = (long)z.size() >= 2 * kMinBlocks ? p.blocking.error : NAN;
  r.cycles = (long)z.size();
  r.cycles_discarded = p.discarded;
  mc.replace_configuration(box, md.positions());
  if (mc.min_contact_ratio() < 1 - 1e-12) throw InternalError("event-driven compression left an overlap");
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

FluidResult run_production(HardSphereMC& mc, long tune, long sweeps, long sample_every, double acceptance, double step,
                           const ProgressFn& progress) {
  const long n = (long)mc.positions().size();
  for (long k = 0; k < tune; ++k) step = tuned(step, mc.sweep(step), n, acceptance, step_cap(mc.box()));
  FluidResult r;
  r.step = step;
  r.production_sweeps = sweeps;
  const auto& d = mc.diameters();
  const bool mono = std::all_of(d.begin(), d.end(), [&](double x) { return x == d[0]; });
  ContactValueEstimator est(contact_fit_range(mc.packing_fraction()));
  long accepted = 0, samples = 0;
  for (long k = 1; k <= sweeps; ++k) {
    accepted += mc.sweep(step);
    if (mono && k % sample_every == 0) est.add_sample(mc), ++samples;
    if (progress && k % 200 == 0) progress("production sweep " + std::to_string(k) + " of " + std::to_string(sweeps));
  }
  if (sweeps > 0) r.acceptance = (double)accepted / ((double)sweeps * n);
  if (samples > 0) {
    const auto e = est.estimate();
    PressureReport p;
    p.reduced_pressure = e.pressure, p.error = e.pressure_error, p.g_contact = e.g_contact, p.g_error = e.g_error;
    p.samples = e.samples, p.discarded = e.discarded, p.naive_error = e.naive_error;
    p.inefficiency = e.inefficiency, p.plateau = e.plateau, p.drift = e.drift;
    p.drifting = e.drifting;
    r.pressure = p;
  }
  r.box = mc.box();
  r.position = mc.positions();
  r.diameter = mc.diameters();
  r.sweeps_total = mc.sweeps_done();
  r.min_contact_ratio = mc.min_contact_ratio();
  r.q6 = global_bond_order(r.box, r.position, 1.2 * *std::max_element(d.begin(), d.end())).q;
  return r;
}

FluidResult decompress_packing(const ParticleData& in, double phi, long sweeps, long sample_every, double acceptance,
                               uint64_t seed, const ProgressFn& progress) {
  check_no_overlaps(in, in.source);
  const double phi0 = packing_fraction(in.diameter, in.last().box);
  const double s = std::cbrt(phi0 / phi);
  if (s < 1) {
    const double m = min_contact_ratio(in, 1.5);
    if (m * s < 1) {
      std::ostringstream msg;
      msg << "rescaling from phi = " << phi0 << " to " << phi << " would create overlaps (closest pair at " << m
          << " of contact allows phi <= " << phi0 * m * m * m << "); --from only decompresses";
      throw NotDoneError(msg.str(), in.source);
    }
  }
  HardSphereMC mc(in.last().box, in.last().position, in.diameter, seed);
  mc.rescale(s);
  return run_production(mc, sweeps > 0 ? std::min<long>(100, sweeps / 10 + 1) : 0, sweeps, sample_every, acceptance,
                        0.1, progress);
}

FluidCost fluid_cost(const FluidRequest& req) {
  const double n = (double)req.n;
  const bool md = req.compression == Compression::md && req.phi > req.phi_start;
  return FluidCost{n * (md ? kFluidBytesPerSphereMd : kFluidBytesPerSphereMc),
                   n * ((double)req.equil_sweeps + (double)req.sweeps)};
}

namespace {
std::string num3(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}
}  // namespace

void check_fluid_cost(const FluidRequest& req, double memory_bytes) {
  const FluidCost c = fluid_cost(req);
  const std::string n = "-n " + std::to_string(req.n);
  if (c.bytes > memory_bytes)
    throw UsageError(n + " needs about " + num3(c.bytes / 1e9) + " GB of memory (" + num3(c.bytes / (double)req.n) +
                     " bytes a sphere), more than this machine's " + num3(memory_bytes / 1e9) + " GB");
  if (c.moves > kMaxFluidMoves)
    throw UsageError(n + " with " + std::to_string(req.equil_sweeps) + " + " + std::to_string(req.sweeps) +
                     " sweeps is " + num3(c.moves) + " MC moves, about " + num3(c.moves * 400e-9 / 86400) +
                     " days at 400 ns a move: more than " + num(kMaxFluidMoves) +
                     " cannot be run (fewer spheres or sweeps)");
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
  std::optional<MdStageReport> md;
  // (A target equal to phi_start up to round-off is not a compression.)
  if (req.compression == Compression::md && req.phi > mc.packing_fraction() * (1 + 1e-12))
    md = md_compress(mc, req.phi, req.md, req.seed, progress);
  else
    compress += mc_compress(mc, req.phi, req.acceptance, step, req.max_compress_sweeps, progress);
  const long tune = std::min<long>(100, req.sweeps / 10 + 1);
  FluidResult r = run_production(mc, tune, req.sweeps, req.sample_every, req.acceptance, step, progress);
  r.compress_sweeps = compress;
  r.md = md;
  return r;
}

}  // namespace sj
