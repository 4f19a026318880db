#include "dem_run.hpp"

#include <algorithm>
#include <cmath>

#include "errors.hpp"
#include "stats.hpp"

namespace sj {

const std::vector<std::string>& dem_columns() {
  // clang-format off
  static const std::vector<std::string> columns = {
      "shear_stress",   "shear_stress_contact", "shear_stress_zx",  "shear_stress_symmetric",
      "pressure",       "contact_number",       "sliding_fraction", "surviving_contacts",
      "kinetic_energy", "rotational_energy",    "spring_energy",    "energy",
      "dissipated",     "energy_balance",       "msd"};
  // clang-format on
  return columns;
}

double mean_squared_displacement(const DemSystem& s, const Positions& x0) {
  const Positions x = s.positions();  // unwrapped: DemSystem never maps a sphere back into the cell
  double sum = 0;
  for (size_t i = 0; i < x.size(); ++i) sum += (x[i] - x0[i]).squaredNorm();
  return x.empty() ? 0.0 : sum / (double)x.size();
}

std::vector<double> dem_row(const DemSystem& s, double n, const Positions& x0) {
  const DemMeasures m = s.measure();
  const double e0 = s.initial_energy(), w = s.dissipated().total();
  const Mat3 total = m.stress_contact + m.stress_kinetic;
  return {total(0, 2),
          m.stress_contact(0, 2),
          total(2, 0),
          0.5 * (total(0, 2) + total(2, 0)),
          m.pressure,
          2.0 * (double)m.contacts / n,
          m.contacts ? (double)m.sliding / (double)m.contacts : 0.0,
          s.initial_contacts() ? (double)s.surviving() / (double)s.initial_contacts() : 0.0,
          m.kinetic / n,
          m.rotational / n,
          (m.normal_spring + m.tangential_spring) / n,
          m.energy() / n,
          w / n,
          e0 > 0 ? std::abs(m.energy() + w - e0) / e0 : 0.0,
          mean_squared_displacement(s, x0)};
}

Frame dem_frame(const DemSystem& s, bool rotation) {
  Frame f;
  f.step = s.steps();
  f.time = s.time();
  f.box = s.box();
  for (const Vec3& r : s.positions()) f.position.push_back(s.box().wrap(r));
  f.velocity = s.velocities();
  if (rotation) {
    const Positions omega = s.angular_velocities();  // a copy in the caller's order
    for (int a = 0; a < 3; ++a) {
      std::vector<double>& w = f.scalars[std::string("angular_velocity_") + "xyz"[a]];
      for (const Vec3& o : omega) w.push_back(o[a]);
    }
  }
  return f;
}

// Per contact: overlap, normal_force, tangential_force (|F_t|) and sliding; with friction also
// the vector tangential_force_x/_y/_z, the tangential force on the pair's second sphere j from
// i (the convention of force-balance's balance_* data), which force-balance --start dem takes
// as its initial guess.
Contacts dem_contacts(const DemSystem& s, bool tangential_vector) {
  Contacts out;
  out.listed = true;  // also when every contact has opened: the list is then empty
  for (const char* name : {"overlap", "normal_force", "tangential_force", "sliding"}) out.data[name];
  if (tangential_vector)
    for (const char* name : {"tangential_force_x", "tangential_force_y", "tangential_force_z"}) out.data[name];
  for (const DemContact& c : s.contacts()) {
    out.pairs.push_back({c.i, c.j});
    out.data["overlap"].push_back(c.overlap);
    out.data["normal_force"].push_back(c.normal_force);
    out.data["tangential_force"].push_back(c.tangential_force.norm());
    out.data["sliding"].push_back(c.sliding);
    if (tangential_vector)  // DemContact holds the force on i: j receives its opposite
      for (int a = 0; a < 3; ++a)
        out.data[std::string("tangential_force_") + "xyz"[a]].push_back(-c.tangential_force[a]);
  }
  return out;
}

json dem_error_json(const DemSystem& s, double dt, const TimeScales& ts) {
  json parts = json::array();
  for (const TimeScale& t : ts.parts)
    parts.push_back({{"part", t.part}, {"omega", t.omega}, {"rate", t.rate}, {"stability_bound", t.bound}});
  const double e0 = s.initial_energy();
  return json{{"measure", "energy balance max_t |E(t) + W(t) - E(0)| / E(0), checked every step"},
              {"energy_balance", e0 > 0 ? s.max_balance_error() / e0 : 0.0},
              {"at_time", s.max_balance_time()},
              {"initial_energy", e0},
              {"dt", dt},
              {"stability_bound", ts.bound},
              {"limiting", ts.limiting},
              {"time_scales", parts}};
}

json dem_work_json(const DemSystem& s, size_t n, long steps, double dt, bool rotation, const Verdict& v) {
  const DemWork& w = s.dissipated();
  return json{{"n", n},
              {"steps", steps},
              {"time", s.time()},
              {"dt", dt},
              {"list_builds", s.list_builds()},
              {"tangential_springs", s.peak_springs()},
              {"rotation", rotation},
              {"initial_contacts", s.initial_contacts()},
              {"surviving_contacts", s.surviving()},
              {"dissipated", {{"damping", w.damping}, {"sliding", w.sliding}, {"solvent", w.solvent}}},
              {"verdict", v.jammed ? "jammed" : "unjammed"},
              {"criterion",
               {{"window_from", v.window_from},
                {"stress_by", v.by},
                {"stress_initial", v.stress0},
                {"stress_final", v.stress_final},
                {"stress_fraction", Verdict::kStressFraction},
                {"z_initial", v.z0},
                {"z_final", v.z_final},
                {"z_fraction", Verdict::kZFraction}}}};
}

DemTrajectory integrate_dem(const DemStart& start, const DemParams& params, double dt_try, const DemRunSettings& s,
                            ParticleData& out, const DemProgress& progress, const DemSnapshot& snapshot) {
  const double steps_needed = std::ceil(s.duration / dt_try - 1e-9);
  if (!(steps_needed <= kMaxDemSteps))
    throw UsageError("--time " + num(s.duration) + " / dt " + num(dt_try) + " = " + num(steps_needed) +
                     " steps: more than " + num(kMaxDemSteps) + " cannot be run (shorten --time)");
  const long steps = (long)steps_needed;
  const double dt = steps > 0 ? s.duration / (double)steps : dt_try;  // whole steps to --time
  const long stride = std::max(1L, std::lround(s.record_every / dt));
  DemTrajectory run{DemSystem(start.box, start.x, start.diameter, params, dt, s.skin), steps, 0};
  DemSystem& sys = run.system;
  sys.set_balance_limit(s.balance_limit);
  sys.mark_initial_contacts();
  const bool rotation = params.tangential();
  const double n = (double)start.x.size();
  out.frames.assign(1, dem_frame(sys, rotation));
  out.observables.clear();
  const Positions x0 = sys.positions();  // the start: after the strain step, before any dynamics
  auto record = [&]() {
    const std::vector<double> r = dem_row(sys, n, x0);
    for (size_t c = 0; c < dem_columns().size(); ++c)
      out.observables[dem_columns()[c]].push(sys.steps(), sys.time(), r[c]);
  };
  record();
  std::vector<std::pair<long, size_t>> looks;  // (step, index into snapshot_times), ascending
  for (size_t i = 0; i < s.snapshot_times.size(); ++i)
    looks.emplace_back(std::clamp(std::lround(s.snapshot_times[i] / dt), 1L, std::max(1L, steps)), i);
  std::sort(looks.begin(), looks.end());
  size_t next_look = 0;
  for (long k = 1; k <= steps; ++k) {
    sys.step();
    const bool row = k % stride == 0 || k == steps;
    if (row) record();
    if (next_look < looks.size() && looks[next_look].first == k) {
      // A snapshot ends with a row at its own time, as a run of that --time would; the run's
      // own rows do not keep it (they are the same with or without snapshots).
      if (!row) record();
      for (; next_look < looks.size() && looks[next_look].first == k; ++next_look)
        if (snapshot) snapshot(looks[next_look].second, sys, out);
      if (!row)
        for (const std::string& c : dem_columns()) {
          Series& se = out.observables[c];
          se.step.pop_back(), se.time.pop_back(), se.value.pop_back();
        }
    }
    if (k % 1000 == 0) progress(sys, (double)k / (double)steps);
  }
  return run;
}

DemTrajectory integrate_dem_default_step(const DemStart& start, const DemParams& params, double default_dt,
                                         const DemRunSettings& s, ParticleData& out, const DemProgress& progress,
                                         const std::function<void(const std::string&)>& log,
                                         const DemSnapshot& snapshot, int max_halvings) {
  for (int halvings = 0;; ++halvings) {
    const double dt = default_dt / std::ldexp(1.0, halvings);
    try {
      DemTrajectory run = integrate_dem(start, params, dt, s, out, progress, snapshot);
      run.halvings = halvings;
      return run;
    } catch (const NotDoneError& e) {
      if (halvings == max_halvings) throw;
      log("the default step " + num(dt) + " was refused (" + e.what() + "); halved and started again");
    }
  }
}

}  // namespace sj
