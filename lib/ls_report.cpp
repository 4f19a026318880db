#include "ls_report.hpp"

#include <cmath>

#include "table.hpp"

namespace sj {

namespace {

json nullable(double x) { return std::isnan(x) ? json(nullptr) : json(x); }

// Contact statistics by both rattler rules: "iterative" is the load-bearing backbone (empty
// after kinetic arrest at fast rates), "table1" the paper's Table I (Z <= 3, one pass).
json contact_json(const LsResult& r, double tol) {
  const ContactAnalysis& c = r.contacts;
  const ContactAnalysis& t = r.contacts_table1;
  return json{{"tol_relative", tol},
              {"contacts", c.contacts},
              {"z", c.z},
              {"iterative", {{"rattler_fraction", c.rattler_fraction}, {"z_non_rattler", nullable(c.z_non_rattler)}}},
              {"table1", {{"rattler_fraction", t.rattler_fraction}, {"z_non_rattler", nullable(t.z_non_rattler)}}},
              {"q6", r.q6},
              {"q6_bonds", r.q6_bonds},
              {"crystallised", r.crystallised}};
}

json rigidity_json(const LsResult& r) {
  if (!r.rigidity) return json(nullptr);
  const RigidityResult& g = *r.rigidity;
  return json{{"eps", g.eps},
              {"verdict", g.verdict},
              {"pressure", g.pressure},
              {"energy_per_sphere", g.energy_per_sphere},
              {"residual", g.residual},
              {"iterations", g.iterations},
              {"force_bearing_contacts", g.force_bearing},
              {"z_force_bearing", g.z_force_bearing},
              {"wall_s", g.wall_s}};
}

}  // namespace

LsOutput ls_output(const LsResult& r, bool velocities, bool unit_diameter) {
  LsOutput o;
  ParticleData& out = o.data;
  out.diameter = r.diameter;
  Frame fo;
  fo.step = r.collisions;
  fo.time = r.sim_time;
  fo.box = r.box;
  fo.position = r.position;
  if (velocities) fo.velocity = r.velocity;
  if (unit_diameter) {
    double mean = 0;
    for (double d : out.diameter) mean += d;
    o.length_unit = mean / (double)out.diameter.size();
    const double u = o.length_unit;
    const Box& b = r.box;
    Box scaled(b.lx() / u, b.ly() / u, b.lz() / u, b.xy() / u, b.xz() / u, b.yz() / u);
    scaled.attach_shear_strain(b.shear_strain());  // tilt / lz is unchanged by the scaling
    fo.box = scaled;
    for (Vec3& x : fo.position) x /= u;
    for (double& d : out.diameter) d /= u;
  }
  out.frames.push_back(std::move(fo));
  out.contacts.listed = true;
  out.contacts.data["gap"];
  for (const Contact& c : r.contact_list) {
    out.contacts.pairs.push_back({c.i, c.j});
    out.contacts.data["gap"].push_back(c.gap / o.length_unit);
  }
  out.observables["phi"] = r.phi_series;
  out.observables["reduced_pressure"] = r.pressure_series;
  out.observables["relative_growth"] = r.growth_series;
  return o;
}

json ls_work_json(const LsResult& r, const LsRequest& req, double length_unit, long long seed) {
  return json{{"n", r.diameter.size()},
              {"collisions", r.collisions},
              {"collisions_per_s", r.collisions_per_s},
              {"cycles", r.cycles},
              {"sim_time", r.sim_time},
              {"phi_initial", r.phi_initial},
              {"phi", r.phi},
              {"rate_g", req.rate},
              {"rate_g_thermal", req.rate * std::sqrt(3.0)},
              {"dphi_dt_initial", r.dphi_dt_initial},
              {"stop_reason", r.stop_reason},
              {"state", r.state},
              {"rescale", schedule_name(req.rescale)},
              {"rigidity", rigidity_json(r)},
              {"rebuilds", r.rebuilds},
              {"relists", r.relists},
              {"rescales", r.rescales},
              {"stale_events", r.stale_events},
              {"mean_neighbours", r.mean_neighbours},
              {"input_shrink", r.input_shrink},
              {"output_shrink", r.output_shrink},
              {"max_displacement", r.max_displacement},
              {"min_contact_ratio", r.min_contact_ratio},
              {"length_unit", length_unit},
              {"contacts", contact_json(r, req.contact_tol)},
              {"seed", seed}};
}

json ls_error_json(const LsResult& r, const LsRequest& req) {
  json error{{"measure", req.rate > 0 ? "distance from jamming: reduced pressure and relative diameter growth "
                                        "of the last collision cycle (P ~ 3/gap)"
                                      : "equation of state: reduced pressure from the collision virial, block "
                                        "standard error over cycles"},
             {"reduced_pressure", r.reduced_pressure},
             {"relative_growth", r.last_growth},
             {"stop_reason", r.stop_reason}};
  if (req.rate == 0) {
    error["reduced_pressure_mean"] = r.pressure.mean;
    error["reduced_pressure_error"] = nullable(r.pressure.error);
    error["pressure_blocks"] = r.pressure.samples;
  }
  return error;
}

std::string ls_trace_csv(const LsResult& r) {
  Table t({"cycle", "collisions", "time", "wall_s", "phi", "reduced_pressure", "relative_growth"});
  for (const LsTraceRow& row : r.trace)
    t.row({row.cycle, row.collisions, row.time, row.wall_s, row.phi, row.reduced_pressure, row.relative_growth});
  return t.csv();
}

std::string ls_refusal(const LsResult& r, const LsRequest& req, double rate, bool accept_arrest) {
  const std::string at = " after " + std::to_string(r.collisions) + " collisions at phi " + num(r.phi);
  if (req.rate > 0 && !std::isfinite(r.reduced_pressure))
    return "the reduced pressure is infinite" + at + ": the growth at --rate " + num(rate) +
           " outran the collisions; use a smaller --rate (0.1 or below)";
  if (req.phi_target > 0 && r.phi < req.phi_target * (1 - 1e-9))
    return "--phi " + num(req.phi_target) + " was not reached: the run stopped on " + r.stop_reason + at +
           " (P/(rho kT) " + num(r.reduced_pressure) + ": the packing jammed below the requested density)";
  const bool diverged = r.stop_reason == "pressure" || r.stop_reason == "growth";
  if (req.rate > 0 && diverged && r.phi < kFreezingPhi && !accept_arrest)
    return "the pressure diverged" + at + ", below the hard-sphere freezing density " + num(kFreezingPhi) +
           ", where no fluid arrests: the growth at --rate " + num(rate) +
           " outran the collisions; use a smaller --rate, or --accept-arrest to keep the quench";
  return "";
}

}  // namespace sj
