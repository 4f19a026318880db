#include "ls_compress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "errors.hpp"

namespace sj {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ParticleData as_data(const Box& box, const Positions& pos, const std::vector<double>& diameter) {
  ParticleData d;
  d.diameter = diameter;
  Frame f;
  f.box = box;
  f.position = pos;
  d.frames.push_back(std::move(f));
  return d;
}

// The equation of state at g = 0: Z over all cycles after the equilibration ones, with the
// standard error of (up to) 16 consecutive blocks of cycles.
Estimate pressure_estimate(const std::vector<WindowStats>& w, long long skip) {
  Estimate e;
  if ((long long)w.size() <= skip) return e;
  const size_t first = (size_t)skip, m = w.size() - first;
  double vir = 0, kin = 0;
  for (size_t k = first; k < w.size(); ++k) vir += w[k].virial, kin += w[k].kinetic_integral;
  const size_t blocks = std::min<size_t>(16, m);
  std::vector<double> z;
  for (size_t b = 0; b < blocks; ++b) {
    double bv = 0, bk = 0;
    for (size_t k = first + b * m / blocks; k < first + (b + 1) * m / blocks; ++k)
      bv += w[k].virial, bk += w[k].kinetic_integral;
    if (bk > 0) z.push_back(1 + bv / (2 * bk));
  }
  e = estimate(z);
  if (kin > 0) e.mean = 1 + vir / (2 * kin);
  return e;
}

// The steps of ls_compress, in order.

// Overlaps in the input: refused, or (soft-sphere input, --shrink-overlaps) shrunk away.
void remove_input_overlaps(const Box& box, const Positions& position, std::vector<double>& diameter,
                           const LsRequest& req, const std::string& where, LsResult& res) {
  const double ratio = min_contact_ratio(as_data(box, position, diameter), 1.5);
  if (ratio >= 1) return;
  if (!req.shrink_overlaps && ratio < 1 - 1e-12) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "hard spheres overlap (closest pair at " << ratio
        << " of contact); use --shrink-overlaps for soft-sphere input";
    throw DataError(where, msg.str());
  }
  if (!(ratio > 0)) throw DataError(where, "two spheres sit at the same position");
  res.input_shrink = 1 - ratio;
  for (double& d : diameter) d *= ratio;
}

EventMDOptions event_md_options(const LsRequest& req) {
  EventMDOptions opt;
  opt.rate = req.rate;
  opt.temperature_tol = req.temperature_tol;
  opt.rescale = req.rescale;
  opt.shell = req.shell;
  return opt;
}

// Collision cycles (N/2 collisions, at least kMinCycle) until a stop rule fires; the reason
// goes to res.stop_reason, the recorded series and trace to res, every cycle's window
// statistics are returned (the equation of state at g = 0 is made from them).
std::vector<WindowStats> run_cycles(EventMD& md, const LsRequest& req, double s_target,
                                    std::chrono::steady_clock::time_point wall0, const LsProgress& progress,
                                    LsResult& res) {
  const long long cycle = std::max<long long>(kMinCycle, md.size() / 2);
  std::vector<WindowStats> windows;
  double last_recorded_p = 0;
  auto record = [&](const WindowStats& w, double z) {
    const double t = md.total_time(), phi = md.packing_fraction();
    res.phi_series.push(md.collisions(), t, phi);
    res.pressure_series.push(md.collisions(), t, z);
    res.growth_series.push(md.collisions(), t, w.relative_growth());
    res.trace.push_back({res.cycles, md.collisions(), t, seconds_since(wall0), phi, z, w.relative_growth()});
    last_recorded_p = z;
  };
  double next_progress = 1;
  for (;;) {
    long long chunk = cycle;
    if (req.max_collisions > 0) {
      chunk = std::min(chunk, req.max_collisions - md.collisions());
      if (chunk <= 0) {
        res.stop_reason = "max-collisions";
        break;
      }
    }
    const WindowStats w = md.run(chunk, s_target, req.max_time);
    ++res.cycles;
    windows.push_back(w);
    const bool full = w.collisions == cycle;
    const double z = w.reduced_pressure();
    if (full || res.cycles == 1) res.reduced_pressure = z, res.last_growth = w.relative_growth();
    // Keep the series short: every cycle at first, then every 100th, and whenever the
    // pressure moved by 10^0.05 (so the approach to jamming is resolved on a log scale).
    if (res.cycles <= 100 || res.cycles % 100 == 0 || !(std::fabs(std::log10(z / last_recorded_p)) < 0.05))
      record(w, z);
    if (md.last_limit() == RunLimit::scale) {
      res.stop_reason = "phi-target";
      break;
    }
    if (md.last_limit() == RunLimit::time) {
      res.stop_reason = "max-time";
      break;
    }
    if (md.last_limit() == RunLimit::self_contact) {
      res.stop_reason = "self-contact";
      break;
    }
    if (req.rate > 0 && full) {
      if (z > req.max_pressure) {
        res.stop_reason = "pressure";
        break;
      }
      if (w.relative_growth() < req.min_growth) {
        res.stop_reason = "growth";
        break;
      }
    }
    if (req.cycles > 0 && res.cycles >= req.cycles) {
      res.stop_reason = "cycles";
      break;
    }
    if (progress && seconds_since(wall0) >= next_progress) {
      next_progress += 1;
      std::ostringstream msg;
      msg << "cycle " << res.cycles << ", " << md.collisions() << " collisions, phi " << md.packing_fraction()
          << ", P/(rho kT) " << z;
      progress(msg.str());
    }
  }
  if (res.trace.empty() || res.trace.back().cycle != res.cycles) record(windows.back(), res.reduced_pressure);
  return windows;
}

// What the run cost and measured, and its final state.
void collect_run(const EventMD& md, const std::vector<WindowStats>& windows, const LsRequest& req,
                 std::chrono::steady_clock::time_point wall0, LsResult& res) {
  res.wall_s = seconds_since(wall0);
  res.collisions = md.collisions();
  res.collisions_per_s = res.wall_s > 0 ? (double)res.collisions / res.wall_s : 0;
  res.rebuilds = md.rebuilds();
  res.relists = md.relists();
  res.rescales = md.rescales();
  res.stale_events = md.stale_events();
  res.sim_time = md.total_time();
  res.max_displacement = md.max_displacement();
  res.mean_neighbours = md.mean_neighbours();
  res.shell = md.shell();
  res.pressure = pressure_estimate(windows, req.equil_cycles);
  res.position = md.positions();
  res.velocity = md.velocities();
  res.diameter = md.diameters();
}

// No pair may overlap in the output: shrink by the closest pair's ratio (round-off of the
// last collisions and of wrapping) and a margin of a few ulps, so that any other way of
// computing the distances (minimum image, another cell search) agrees; checked again by the
// independent cell search of particles.hpp.
void remove_output_overlaps(LsResult& res) {
  double kept = 1;
  for (int pass = 0; pass < 4; ++pass) {
    const double r = min_contact_ratio(as_data(res.box, res.position, res.diameter), 1.5);
    res.min_contact_ratio = r;
    if (r >= 1 + kOutputMargin) break;
    const double f = r / (1 + 2 * kOutputMargin);
    for (double& d : res.diameter) d *= f;
    kept *= f;
  }
  if (res.min_contact_ratio < 1) throw InternalError("ls-compress: could not remove the round-off overlaps");
  res.output_shrink = 1 - kept;
  res.phi = packing_fraction(res.diameter, res.box);
}

// Contacts, Q6 and the label of the final state (the rigidity test decides between jammed
// and arrested when the pressure diverged).
void label_state(const LsRequest& req, const LsProgress& progress, LsResult& res) {
  const int n = (int)res.diameter.size();
  const double d_final = std::accumulate(res.diameter.begin(), res.diameter.end(), 0.0) / n;
  const double tol = req.contact_tol * d_final;
  const Box& box = res.box;
  res.contacts = analyse_contacts(box, res.position, res.diameter, tol, RattlerRule::iterative, 1.2 * d_final);
  res.contacts_table1 = analyse_contacts(box, res.position, res.diameter, tol, RattlerRule::table1, 1.2 * d_final);
  res.contact_list = find_contacts(box, res.position, res.diameter, tol);
  res.q6 = res.contacts.q6;
  res.q6_bonds = res.contacts.q6_bonds;
  res.crystallised = res.q6 > kCrystalQ6;
  const bool diverged = res.stop_reason == "pressure" || res.stop_reason == "growth";
  if (diverged && req.rigidity_eps > 0) {
    if (progress) progress("rigidity test: diameters x (1 + " + num(req.rigidity_eps) + "), harmonic relaxation");
    RigidityOptions ro;
    ro.eps = req.rigidity_eps;
    res.rigidity = rigidity_test(box, res.position, res.diameter, ro);
  }
  if (res.crystallised)
    res.state = "crystallised";
  else if (!diverged)
    res.state = "fluid";
  else if (!res.rigidity)
    res.state = "diverged";  // not tested
  else if (res.rigidity->verdict == "jammed")
    res.state = "jammed";
  else if (res.rigidity->verdict == "unjammed")
    res.state = "arrested";
  else
    res.state = "undecided";
}

}  // namespace

LsResult ls_compress(const Box& box, const Positions& position, std::vector<double> diameter, const Positions& velocity,
                     const LsRequest& req, const std::string& where, const LsProgress& progress) {
  if (!(req.rate >= 0) || !std::isfinite(req.rate)) throw UsageError("--rate must be finite and >= 0");
  if (req.rate == 0 && req.cycles <= 0 && req.max_time <= 0 && req.max_collisions <= 0)
    throw UsageError("at rate 0 nothing jams: give --cycles, --time or --max-collisions");
  const auto wall0 = std::chrono::steady_clock::now();
  LsResult res;
  res.phi_initial = packing_fraction(diameter, box);
  remove_input_overlaps(box, position, diameter, req, where, res);
  if (req.phi_target > 0 && req.phi_target <= packing_fraction(diameter, box))
    throw UsageError("--phi is not above the input's packing fraction: ls-compress only compresses");

  EventMD md(box, position, diameter, velocity, event_md_options(req), req.seed);
  res.dphi_dt_initial = 6 * req.rate * md.packing_fraction() / md.mean_initial_diameter();
  // phi(s) = phi0 s^3 for the common scale s of the diameters.
  const double s_target = req.phi_target > 0 ? std::cbrt(req.phi_target / md.packing_fraction()) : 0;
  const std::vector<WindowStats> windows = run_cycles(md, req, s_target, wall0, progress, res);
  res.box = box;
  collect_run(md, windows, req, wall0, res);
  remove_output_overlaps(res);
  label_state(req, progress, res);
  return res;
}

}  // namespace sj
