// dem-compress: isotropic frictional jamming (the ISO reference of the paper's Fig. 4 (d)).
// The input's last frame, at rest, in its fixed box; every diameter grows at --growth-rate
// under the frictional DEM dynamics of dem-friction until the packing holds --pressure at
// rest (lib/dem_compress.hpp). Writes the jammed state with its contacts; reports phi_J, Z and
// the residual kinetic energy (the convergence of the run) against wall time.
#include "cli.hpp"
#include "dem.hpp"
#include "dem_compress.hpp"
#include "dem_options.hpp"
#include "dem_run.hpp"
#include "particle_io.hpp"
#include "stats.hpp"

using namespace sj;

int main(int argc, char** argv) {
  Cli cli("dem-compress", "[options] [FILE] [-o OUT]",
          "Isotropic frictional jamming by growth (Silbert 2010; the paper's Fig. 4 (d) ISO packings): the\n"
          "spheres of FILE's last frame start at rest in its fixed box; every diameter grows as\n"
          "d ln(sigma)/dt = --growth-rate under the contact model of dem-friction (same options) until the\n"
          "contact pressure reaches --pressure, slowing as it approaches it (rate x (1 - P / --pressure)); the\n"
          "run ends jammed once P >= --pressure / 2 with the translational kinetic energy below --ke-tol times\n"
          "the elastic energy. Writes that state (grown diameters, contacts with forces). Convergence:\n"
          "phi_J -> its limit as the growth rate and the pressure go to 0 (bench/bench-dem-compress.sh); error\n"
          "measures: kinetic/elastic energy at the end, the energy balance of the integrator (growth work\n"
          "counted as external). Needs dissipation (zeta-n, eta or mu > 0).");
  cli.positional("FILE", "input particle file (H5MD or extended XYZ), last frame; '-' for stdin")
      .input_options()
      .output_options();
  dem_model_options(cli)
      .option("growth-rate", "G", "1e-4", "d ln(sigma) / dt while growing")
      .option("pressure", "P", "1e-4", "contact pressure at which growth stops (units kn / sigma)")
      .option("ke-tol", "R", "1e-4",
              "jammed once the translational kinetic energy < R x elastic energy, holding pressure")
      .option("max-time", "T", "1e5", "give up (exit 1) after this time")
      .option("dt", "DT", "", "time step (default as dem-friction's; refused above the stability bound)")
      .option("record-every", "T", "10", "time between recorded rows")
      .option("skin", "S", "0.1", "neighbour-list skin (performance only)")
      .option("max-balance-error", "E", "1e-2", "stop (exit 1) once |E + W - E(0)| > E x E(0)")
      .example("gen-hs -n 2000 --phi 0.45 --seed 1 | dem-compress --mu 1 --zeta-n 3 --eta 0.3 - -o iso.h5md");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const DemParams p = dem_model(cli);
    IsoParams iso;
    iso.growth_rate = cli.real("growth-rate"), iso.p_target = cli.real("pressure"), iso.ke_tol = cli.real("ke-tol");
    iso.max_time = cli.real("max-time");
    check_iso_params(iso, p);
    const double record_every = cli.real("record-every"), skin = cli.real("skin");
    if (!(record_every > 0)) throw UsageError("--record-every must be positive");
    if (!(skin > 0 && skin <= 1)) throw UsageError("--skin must be in (0, 1]");
    if (cli.has("dt") && !(cli.real("dt") > 0)) throw UsageError("--dt must be positive");

    const std::string out_path = cli.str("output");
    const ParticleData in = read_input(cli, cli.input());
    check_no_coincident(in, display_name(cli.input()));
    const Format format = output_format(out_path, cli.str("format"));
    const size_t n = in.size();
    const Frame& start = in.last();
    // The network bound is for a packing near jamming: the most contacts any sphere will have
    // there (12 is the most a monodisperse sphere can touch).
    const TimeScales ts = time_scales(p, 12);
    const double dt = cli.has("dt") ? cli.real("dt") : ts.default_dt;
    if (dt > ts.bound)
      throw NotDoneError("--dt " + num(dt) + " is above the explicit stability bound " + num(ts.bound) + " of the " +
                         ts.limiting + " (default here: " + num(ts.default_dt) + ")");
    DemSystem sys = [&]() {
      try {
        return DemSystem(start.box, start.position, in.diameter, p, dt, skin);
      } catch (const DataError& e) {
        throw DataError(display_name(cli.input()), e.what());
      }
    }();
    sys.set_balance_limit(cli.real("max-balance-error"));

    ParticleData out = in;
    out.frames.clear();
    out.observables.clear();
    const bool rotation = p.tangential();
    double next_record = 0, next_progress = 0;
    const Positions x0 = sys.positions();  // msd: the rearrangement the compression takes
    auto record = [&](const DemSystem& s, double phi, double pressure) {
      if (s.time() >= next_progress)
        run.progress("t " + num(s.time()) + "  phi " + num(phi) + "  P " + num(pressure), -1), next_progress += 100;
      if (s.time() + 1e-12 < next_record) return;
      const std::vector<double> r = dem_row(s, (double)n, x0);
      for (size_t c = 0; c < dem_columns().size(); ++c)
        out.observables[dem_columns()[c]].push(s.steps(), s.time(), r[c]);
      out.observables["packing_fraction"].push(s.steps(), s.time(), phi);
      next_record += record_every;
    };
    const IsoResult r = [&]() {
      try {
        return compress_to_jamming(sys, iso, record);
      } catch (const DataError& e) {  // e.g. the largest sphere outgrew the box before jamming
        throw DataError(display_name(cli.input()), e.what());
      }
    }();
    out.diameter = sys.diameter();
    out.frames.push_back(dem_frame(sys, rotation));
    out.contacts = dem_contacts(sys, rotation);

    json work{
        {"n", n},
        {"phi_j", r.phi},
        {"pressure", r.pressure},
        {"contact_number", r.contact_number},
        {"time", r.time},
        {"growth_time", r.growth_time},
        {"steps", r.steps},
        {"holds", r.holds},
        {"dt", dt},
        {"list_builds", sys.list_builds()},
        {"rotation", rotation},
        {"growth_rate", iso.growth_rate},
        {"msd", mean_squared_displacement(sys, x0)},  // sigma^2, from the input to the jammed packing
        {"model", {{"normal_force", normal_force_name(p.clip_normal)}, {"sliding", sliding_rule_name(p.sliding)}}}};
    json error = dem_error_json(sys, dt, ts);
    error["measure"] =
        "translational kinetic / elastic energy at the end (jammed below --ke-tol); energy balance of the integrator";
    error["kinetic_ratio"] = r.kinetic_ratio;
    error["ke_tol"] = iso.ke_tol;
    run.stamp(out, &in, json{{"work", work}, {"error", error}});
    write_particles(out_path, out, format);
    run.summary(work, error);
  });
}
