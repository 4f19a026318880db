#include "fluid_report.hpp"

#include <cmath>

namespace sj {

namespace {

json nullable(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json md_json(const FluidResult& r) {
  if (!r.md) return json(nullptr);
  const MdStageReport& m = *r.md;
  return json{{"rate_g", m.rate},
              {"phi_from", m.phi_from},
              {"compress_collisions", m.compress_collisions},
              {"relax_collisions", m.relax_collisions},
              {"relax_time", m.relax_time},
              {"msd", m.msd},
              {"msd_reached", m.msd_reached},
              {"wall_s", m.wall_s}};
}

}  // namespace

ParticleData fluid_output(const FluidResult& r) {
  ParticleData out;
  out.diameter = r.diameter;
  Frame f;
  f.box = r.box;
  f.position = r.position;
  f.step = r.sweeps_total;
  out.frames.push_back(std::move(f));
  if (r.pressure) {
    Series p;
    p.width = 2;
    p.step.push_back(r.sweeps_total), p.time.push_back(0);
    p.value = {r.pressure->reduced_pressure, r.pressure->error};
    out.observables["reduced_pressure"] = p;
  }
  return out;
}

json fluid_work_json(const FluidResult& r, double phi, long long seed) {
  return json{{"n", r.diameter.size()},
              {"phi", phi},
              {"sweeps", r.sweeps_total},
              {"compress_sweeps", r.compress_sweeps},
              {"production_sweeps", r.production_sweeps},
              {"acceptance", r.acceptance},
              {"step", r.step},
              {"min_contact_ratio", r.min_contact_ratio},
              {"q6", nullable(r.q6)},
              {"md", md_json(r)},
              {"seed", seed}};
}

json fluid_error_json(const FluidResult& r, double phi) {
  if (!r.pressure) return json{{"measure", "none (no production sweeps)"}};
  const PressureReport& p = *r.pressure;
  json j{{"measure",
          "reduced pressure P/(rho kT) = 1 + 4 phi g(sigma+) over MC samples, initial transient "
          "dropped, Flyvbjerg-Petersen blocking error"},
         {"reduced_pressure", nullable(p.reduced_pressure)},
         {"reduced_pressure_error", nullable(p.error)},
         {"naive_error", nullable(p.naive_error)},
         {"inefficiency", nullable(p.inefficiency)},
         {"blocking_plateau", p.plateau},
         {"drift_sigma", p.drift},
         {"drifting", p.drifting},
         {"g_contact", nullable(p.g_contact)},
         {"g_contact_error", nullable(p.g_error)},
         {"samples", p.samples},
         {"discarded", p.discarded},
         {"carnahan_starling", carnahan_starling(phi)}};
  if (r.md)
    j["md"] = {{"measure", "reduced pressure from the EDMD collision virial during the relaxation at phi"},
               {"reduced_pressure", nullable(r.md->pressure)},
               {"reduced_pressure_error", nullable(r.md->pressure_error)},
               {"cycles", r.md->cycles},
               {"cycles_discarded", r.md->cycles_discarded}};
  return j;
}

}  // namespace sj
