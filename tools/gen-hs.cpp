// gen-hs: equilibrated hard-sphere fluids by Monte Carlo, at any density from 0.05 to
// where MC compression still works (0.60), or lower-density states by rescaling the box
// of an existing packing (--from). The initial configurations of the paper's Methods.
#include <cmath>

#include "cli.hpp"
#include "fluid_report.hpp"
#include "hard_sphere_fluid.hpp"
#include "particle_io.hpp"

using namespace sj;

int main(int argc, char** argv) {
  Cli cli(
      "gen-hs", "[-n N] --phi PHI [options] [-o OUT]",
      "Equilibrated hard-sphere fluid of N unit-diameter spheres: a start at --phi-start (0.45), MC\n"
      "equilibration there, compression to --phi by event-driven LS growth and an EDMD relaxation at\n"
      "--phi (--compress-method md, default; or MC compression, --compress-method mc), or expansion, then --sweeps\n"
      "MC production sweeps that measure the pressure from the contact value of g(r) (initial\n"
      "transient dropped, blocking error) beside EDMD's collision-virial pressure.\n"
      "With --from, rescale the box of an existing packing to a lower density instead.");
  cli.option("number", "N", "", "number of spheres", 'n')
      .option("phi", "PHI", "", "target packing fraction (0 < PHI <= 0.60 by MC; up to 0.64 with --from)")
      .option("phi-start", "PHI", "0.45", "density at which the fluid is equilibrated first")
      .option("equil-sweeps", "K", "1000", "MC sweeps at --phi-start before moving to --phi")
      .option("sweeps", "K", "1000", "production sweeps at --phi (pressure sampled); with --from default 0")
      .option("sample-every", "K", "1", "sweeps between pressure samples")
      .option("acceptance", "A", "0.4", "target acceptance ratio for the step-size tuning")
      .option("compress-method", "HOW", "md",
              "md: event-driven LS growth to --phi, then EDMD relaxation there; mc: MC compression")
      .deprecated_alias("compress", "compress-method")  // issue 29.3: dem-friction's --compress is a tolerance
      .option("md-rate", "G", "0.001", "LS growth rate g = (dR/dt)/v_rms of the md compression")
      .option("md-msd", "X", "1", "md: relax at --phi until the mean square displacement is X diameters^2")
      .option("md-min-collisions", "K", "200", "md: relax at least K collisions per sphere")
      .option("md-max-collisions", "K", "1000", "md: relax at most K collisions per sphere")
      .option("max-compress-sweeps", "K", "200000", "give up (exit 1) when MC compression needs more sweeps")
      .option("seed", "S", "1", "random seed (recorded in the output)")
      .option("from", "PACKING", "",
              "rescale the box of this packing ('-' for stdin) instead of running MC from scratch")
      .input_options()
      .output_options()
      .example("gen-hs -n 2000 --phi 0.58 --seed 7 -o fluid.h5md")
      .example("gen-hs --from jammed.h5md --phi 0.61 -o start.h5md")
      .example("gen-hs -n 500 --phi 0.45 | sj-convert --format xyz > fluid.xyz");
  return run_tool(cli, argc, argv, [&](Run& run) {
    if (!cli.has("phi")) throw UsageError("--phi is required");
    const double phi = positive_real(cli, "phi");
    const long long seed = cli.integer("seed");
    if (seed < 0) throw UsageError("--seed must be non-negative");
    const long sample_every = (long)positive_integer(cli, "sample-every");
    const double acceptance = positive_real(cli, "acceptance");
    if (acceptance >= 1) throw UsageError("--acceptance must be below 1");
    if (phi > kRandomClosePacking)
      throw UsageError("--phi " + cli.str("phi") +
                       " is above random close packing (0.64): no disordered packing exists");
    const std::string out_path = cli.str("output");
    const Format format = output_format(out_path, cli.str("format"));

    ParticleData in, out;
    FluidResult r;
    const bool from = cli.has("from");
    if (from) {
      if (cli.has("number")) throw UsageError("--from takes N from the packing; drop -n");
      const long sweeps = cli.has("sweeps") ? (long)cli.integer("sweeps") : 0;
      if (sweeps < 0) throw UsageError("--sweeps must be non-negative");
      in = read_input(cli, cli.str("from"));
      r = decompress_packing(in, phi, sweeps, sample_every, acceptance, (uint64_t)seed,
                             [&](const std::string& m) { run.progress(m); });
    } else {
      if (!cli.has("number")) throw UsageError("-n/--number is required (or --from PACKING)");
      FluidRequest req;
      req.n = (long)positive_integer(cli, "number");
      req.phi = phi;
      req.phi_start = positive_real(cli, "phi-start");
      req.equil_sweeps = (long)cli.integer("equil-sweeps");
      req.sweeps = (long)cli.integer("sweeps");
      if (req.equil_sweeps < 0 || req.sweeps < 0) throw UsageError("sweep counts must be non-negative");
      req.sample_every = sample_every;
      req.acceptance = acceptance;
      req.max_compress_sweeps = (long)positive_integer(cli, "max-compress-sweeps");
      req.seed = (uint64_t)seed;
      req.compression = parse_compression(cli.str("compress-method"));
      req.md.rate = positive_real(cli, "md-rate");
      if (req.md.rate > 0.1) throw UsageError("--md-rate above 0.1 jams the fluid on the way");
      req.md.msd = cli.real("md-msd");
      if (!(req.md.msd >= 0) || !std::isfinite(req.md.msd)) throw UsageError("--md-msd must be a finite number >= 0");
      req.md.min_collisions = cli.real("md-min-collisions");
      req.md.max_collisions = positive_real(cli, "md-max-collisions");
      if (!(req.md.min_collisions >= 0) || req.md.min_collisions > req.md.max_collisions)
        throw UsageError("--md-min-collisions must be in [0, --md-max-collisions]");
      if (phi > kMaxMcPhi || req.phi_start > kMaxMcPhi)
        throw NotDoneError(
            "MC compression of a monodisperse fluid beyond phi = 0.60 is impractically slow and "
            "crystallises; jam with ls-compress, then decompress: gen-hs --from PACKING --phi " +
            cli.str("phi"));
      // One sphere has no collision partner (its images move with it): event-driven growth
      // and relaxation would wait for a collision that never comes.
      if (req.n < 2 && req.compression == Compression::md && phi > req.phi_start)
        throw UsageError(
            "-n 1 has no collisions to compress by (its periodic images move with it): use -n >= 2, or "
            "--compress-method mc");
      check_fluid_cost(req, physical_memory_bytes());
      r = generate_fluid(req, [&](const std::string& m) { run.progress(m); });
    }

    out = fluid_output(r);
    out.source = out_path;
    const double phi_out = packing_fraction(out.diameter, out.last().box);
    const json work = fluid_work_json(r, phi_out, seed);
    const json error = fluid_error_json(r, phi_out);
    run.stamp(out, from ? &in : nullptr, json{{"work", work}, {"error", error}});
    write_particles(out_path, out, format);
    run.summary(work, error);
  });
}
