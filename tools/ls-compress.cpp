// ls-compress: Lubachevsky-Stillinger jamming by event-driven MD of growing hard spheres
// (the paper's Methods, "LS procedure"), in cubic or sheared (tilted) periodic boxes, and
// plain hard-sphere EDMD at --rate 0. Writes the final packing with its contacts (gaps).
#include <cmath>

#include "cli.hpp"
#include "ls_compress.hpp"
#include "ls_report.hpp"
#include "particle_io.hpp"

using namespace sj;

int main(int argc, char** argv) {
  Cli cli("ls-compress", "[options] [INPUT] [-o OUT]",
          "Lubachevsky-Stillinger jamming: event-driven MD of hard spheres whose diameters grow linearly\n"
          "in time, in cubic or tilted periodic boxes, until the reduced pressure exceeds --max-pressure or\n"
          "the diameters grow by less than --min-growth (relative) per collision cycle (N/2 collisions, at\n"
          "least 50), or a requested limit (--phi, --cycles, --time, --max-collisions) is reached; the stop\n"
          "reason, final phi, pressure, contact statistics (both rattler rules) and a crystal flag (Q6) are\n"
          "reported. The paper's rule, 1e-10 between successive collisions, is 1e-10 N/2 per cycle.\n"
          "Rate unit (Skoge et al. 2006): g = (dR/dt) / v_rms, R the mean radius, v_rms = sqrt(<|v|^2>)\n"
          "held at 1 by rescaling (unit masses): d<D>/dt = 2 g and d(phi)/dt = 6 g phi / <D>.\n"
          "Output: the final packing (diameters as grown; --unit-diameter rescales lengths so <D> = 1),\n"
          "contacts with gap < --contact-tol * <D> and their gaps under /connectivity, and the time series\n"
          "phi, reduced_pressure, relative_growth under /observables. --rate 0 is plain hard-sphere EDMD\n"
          "(the equation of state from the collision virial).\n"
          "Refused (exit 1, nothing written): an infinite pressure; --phi not reached (the packing jammed\n"
          "first); a state arrested below the hard-sphere freezing density 0.494, where no fluid arrests:\n"
          "the growth outran the collisions (from a phi = 0.30 fluid, N = 256: --rate 0.2 arrests at 0.52,\n"
          "0.3 at 0.48, 1 at 0.35; --accept-arrest keeps such a quench).");
  cli.positional("INPUT", "hard-sphere packing or fluid (H5MD or extended XYZ); '-' for stdin")
      .option("rate", "G", "0.01", "compression rate g = (dR/dt)/v_rms (0: no growth)")
      .option("rate-unit", "U", "vrms",
              "unit of --rate: vrms (dR/dt over v_rms) or thermal (over sqrt(kT/m) = v_rms/sqrt(3))")
      .option("max-pressure", "P", "1e12", "stop when the reduced pressure P/(rho kT) of a cycle exceeds P")
      .option("min-growth", "X", "1e-15", "stop when the diameters grow by less than X (relative) in a cycle")
      .option("phi", "PHI", "", "stop when the packing fraction reaches PHI (compress to a density)")
      .option("cycles", "K", "", "stop after K collision cycles (N/2 collisions each, at least 50)")
      .option("time", "T", "", "stop at simulation time T")
      .option("max-collisions", "K", "", "stop after K collisions")
      .option("equil-cycles", "K", "0", "cycles left out of the mean pressure (rate 0)")
      .option("rescale", "HOW", "heating",
              "velocity rescaling to v_rms = 1: heating (when K grew by --temperature-tol) or cycle (once per N/2 "
              "collisions, Skoge et al.)")
      .option("temperature-tol", "X", "0.1", "heating: rescale when the kinetic energy grew by this fraction")
      .option("rigidity-eps", "EPS", "1e-4",
              "rigidity test of a diverged state: grow by 1 + EPS, relax harmonically (0: none)")
      .option("shell", "D", "0", "neighbour-list shell radius in mean diameters (0: automatic)")
      .option("contact-tol", "TOL", "1e-9", "contact gap tolerance relative to the mean diameter")
      .flag("shrink-overlaps", "shrink the diameters by the smallest factor that removes every overlap first")
      .flag("unit-diameter", "rescale lengths in the output so that the mean diameter is 1")
      .flag("velocities", "write the final velocities")
      .flag("accept-arrest",
            "write a state arrested below the freezing density 0.494 (a quench that outran the collisions)")
      .option("trace", "FILE", "", "CSV of the recorded cycles with wall time (for error against run time)")
      .option("seed", "S", "1", "random seed of the initial velocities (when the input has none)")
      .input_options()
      .output_options()
      .example("ls-compress fluid.h5md --rate 0.01 -o jammed.h5md")
      .example("gen-hs -n 2000 --phi 0.45 | ls-compress --rate 0.001 - -o jammed.h5md")
      .example("ls-compress --shrink-overlaps --rate 0.1 aqs-steady.h5md -o jammed.h5md")
      .example("ls-compress --rate 0 --cycles 2000 --equil-cycles 200 fluid.h5md -o md.h5md");
  return run_tool(cli, argc, argv, [&](Run& run) {
    LsRequest req;
    req.rate = cli.real("rate");
    if (!(req.rate >= 0) || !std::isfinite(req.rate)) throw UsageError("--rate must be a finite number >= 0");
    // g >= 1: the surfaces grow faster than the spheres move (v_rms = 1); from a phi = 0.30
    // fluid g = 1 arrests at 0.35, and g >= 100 never gets through its first collisions.
    if (req.rate >= 1)
      throw UsageError("--rate " + num(req.rate) +
                       " grows the spheres faster than they move (v_rms = 1): LS compression needs g << 1 "
                       "(0.1 arrests at phi ~0.57, 0.001-0.01 reach ~0.64)");
    const std::string rate_unit = cli.str("rate-unit");
    if (rate_unit == "thermal")
      req.rate /= std::sqrt(3.0);  // dR/dt = g sqrt(kT/m), and v_rms = sqrt(3 kT/m)
    else if (rate_unit != "vrms")
      throw UsageError("--rate-unit must be vrms or thermal");
    req.max_pressure = positive_real(cli, "max-pressure");
    req.min_growth = cli.real("min-growth");
    if (!(req.min_growth >= 0)) throw UsageError("--min-growth must be >= 0");
    if (cli.has("phi")) req.phi_target = positive_real(cli, "phi");
    if (req.phi_target >= 0.7405) throw UsageError("--phi must be below close packing (0.7405)");
    if (cli.has("cycles")) req.cycles = positive_integer(cli, "cycles");
    if (cli.has("time")) req.max_time = positive_real(cli, "time");
    if (cli.has("max-collisions")) req.max_collisions = positive_integer(cli, "max-collisions");
    req.equil_cycles = cli.integer("equil-cycles");
    if (req.equil_cycles < 0) throw UsageError("--equil-cycles must be >= 0");
    req.temperature_tol = positive_real(cli, "temperature-tol");
    req.rescale = parse_rescale_schedule(cli.str("rescale"));
    req.rigidity_eps = cli.real("rigidity-eps");
    if (!(req.rigidity_eps >= 0) || !(req.rigidity_eps < 0.1)) throw UsageError("--rigidity-eps must be in [0, 0.1)");
    req.shell = cli.real("shell");
    if (!(req.shell >= 0) || req.shell > 1) throw UsageError("--shell must be in [0, 1] mean diameters");
    req.contact_tol = cli.real("contact-tol");
    if (!(req.contact_tol >= 0) || !std::isfinite(req.contact_tol)) throw UsageError("--contact-tol must be >= 0");
    req.shrink_overlaps = cli.on("shrink-overlaps");
    const long long seed = cli.integer("seed");
    if (seed < 0) throw UsageError("--seed must be non-negative");
    req.seed = (uint64_t)seed;
    const std::string out_path = cli.str("output");
    const Format format = output_format(out_path, cli.str("format"));

    const ParticleData in = read_input(cli, cli.input());
    const Frame& f = in.last();
    const LsResult r = ls_compress(f.box, f.position, in.diameter, f.velocity, req, in.source,
                                   [&](const std::string& m) { run.progress(m); });

    LsOutput o = ls_output(r, cli.on("velocities"), cli.on("unit-diameter"));
    ParticleData& out = o.data;
    out.source = out_path;
    const json work = ls_work_json(r, req, o.length_unit, seed);
    const json error = ls_error_json(r, req);
    run.log(r.stop_reason + " after " + std::to_string(r.collisions) + " collisions: phi " + num(r.phi) +
            ", P/(rho kT) " + num(r.reduced_pressure) + ", state " + r.state);
    // No success without the physics: an infinite pressure, a requested density that was not
    // reached, or an arrest below the hard-sphere freezing density (no fluid arrests there:
    // the growth outran the collisions) is refused, nothing written.
    const std::string refusal = ls_refusal(r, req, cli.real("rate"), cli.on("accept-arrest"));
    if (!refusal.empty()) {
      run.summary(work, error, "refused");
      throw NotDoneError(refusal + " (nothing written)");
    }
    run.stamp(out, &in, json{{"work", work}, {"error", error}});
    // The trace is committed with the packing (temp files + renames): a failed write of either
    // leaves neither, and a write error is exit 74 naming the file.
    if (cli.has("trace"))
      write_particles_with_text(out_path, out, format, cli.str("trace"), ls_trace_csv(r));
    else
      write_particles(out_path, out, format);
    run.summary(work, error);
  });
}
