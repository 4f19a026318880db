// aqs-shear: athermal quasistatic shear of harmonic spheres in a Lees-Edwards box (the
// paper's Methods): affine strain steps in xz, each followed by energy minimisation, to a
// given strain or until the steady state is detected. Records the time series (stress
// before and after minimisation, pressure, energy, contact numbers, minimiser work and
// residual force) and snapshots; checkpoints to its output and resumes from it.
#include <algorithm>
#include <cmath>
#include <csignal>

#include "aqs.hpp"
#include "aqs_run.hpp"
#include "cli.hpp"
#include "particle_io.hpp"
#include "stats.hpp"
#include "steady_state.hpp"

using namespace sj;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

}  // namespace

int main(int argc, char** argv) {
  Cli cli("aqs-shear", "[options] [FILE] [-o OUT]",
          "Athermal quasistatic shear of harmonic spheres, v(r) = eps/2 (1 - r/sigma)^2 for r < sigma,\n"
          "in a Lees-Edwards box sheared in xz (x velocity grows with z). Each step: affine strain\n"
          "--dgamma, then minimisation (--min cg, pcg or fire) until |F|_2, the 2-norm of the 3N force\n"
          "vector, is at most --ftol. Stress is sigma_xz = (1/V) dU/dgamma (positive in steady shear),\n"
          "recorded before minimisation (as in the paper) and after. Contacts: r < sigma (force-bearing)\n"
          "and r < sigma + --tol (geometric). --until-steady stops at the steady state: windows of\n"
          "--steady-window strain, means of Z_geometric and stress-before from 10 block averages;\n"
          "--steady-passes consecutive window pairs agreeing within 3 sqrt(2) x the smaller standard error.\n"
          "--contacts TOL ends with the paper's contact definition: diameters scaled by (1 + TOL),\n"
          "minimised (--contact-forces rescaled: not minimised), and the contact list with forces\n"
          "written. Checkpoints go to OUT every\n"
          "--checkpoint-every seconds and on SIGTERM/SIGINT; --resume continues from OUT's state and\n"
          "gives the same result as an uninterrupted run.");
  cli.positional("FILE", "input particle file (H5MD or extended XYZ); '-' for stdin").input_options().output_options();
  aqs_run_options(cli)
      .option("series", "CSV", "", "also write the time series as CSV to this path ('-' for stdout)")
      .option("checkpoint-every", "SEC", "300", "seconds between checkpoints written to OUT (0: none)")
      .flag("resume", "FILE is an interrupted aqs-shear output: continue its run (physics options from FILE)")
      .example("gen-hs -n 2000 --phi 0.58 --seed 1 | aqs-shear --strain 3 --until-steady -o steady.h5md")
      .example("aqs-shear --dgamma 5e-12 --strain 1e-8 --ftol 1e-14 steady.h5md -o refined.h5md")
      .example("aqs-shear --strain 0 --contacts 1e-5 steady.h5md -o contacts.h5md");
  cli.output_may_overwrite_input_with("resume");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const std::string out_path = cli.str("output");
    const std::vector<std::string> physics = cli.physics_options();
    // An unfinished state is what --resume continues; anything else must be complete.
    const ParticleData in = cli.on("resume") ? read_particles(cli.input()) : read_input(cli, cli.input());
    check_no_coincident(in, display_name(cli.input()));
    const Format format = output_format(out_path, cli.str("format"));
    const size_t n = in.size();

    // ---- settings, and the state to continue from when resuming ----
    AqsRunStart start =
        aqs_run_start(in, cli.on("resume"), cli.effective(), physics, [&](const std::string& k) { return cli.has(k); });
    ParticleData& base = start.base;
    const AqsRunSettings s = aqs_run_settings(start.options);
    const double checkpoint_every = cli.real("checkpoint-every");
    const long step0 = start.step0;
    const double strain0 = start.strain0;
    const long total_steps = strain_steps(s.strain, s.dgamma);
    if (std::abs((double)total_steps * s.dgamma - s.strain) > 1e-9 * std::max(s.strain, s.dgamma))
      run.log("--strain is not a whole number of steps; shearing " + num((double)total_steps * s.dgamma));
    const long steps_total = start.chain_steps(s);

    const Frame& first = in.last();
    Positions x = first.position;
    HarmonicSpheres system(first.box, x, in.diameter, s.eps, s.aqs.contact_tol, s.skin);
    system.set_threads(s.threads);
    AqsShear aqs(system, x, s.aqs, strain0, step0);

    AqsRecorder rec(base, s, strain0, start.resumed, n);
    auto frame_now = [&]() { return aqs_frame(aqs, system, x); };

    // Builds the output (complete or checkpoint) from the state after the last converged
    // step and writes it atomically (with the --series table when complete).
    double last_checkpoint = run.wall_seconds();
    Frame good;
    auto write = [&](bool complete, const std::string& stopped, const json& extra) {
      ParticleData out = base;
      out.frames.push_back(good);
      json result = extra;
      result["state"] = aqs_state(complete, stopped, good.step, steps_total, strain0, good.box.shear_strain());
      if (start.resumed) result["resumed_at_step"] = step0;
      run.stamp(out, &base, result);
      restore_physics_options(out.provenance.back()["options"], start, physics);
      if (cli.has("series") && complete) {
        write_particles_with_text(out_path, out, format, cli.str("series"),
                                  observables_csv(out, aqs_columns(), "strain", cli.command_line()));
      } else {
        write_particles(out_path, out, format);
      }
    };

    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);

    // ---- relax the input (soft input may overlap), then shear ----
    if (!start.resumed) rec.add(aqs.relax());
    good = frame_now();
    SnapshotSchedule snapshots(s, aqs.steps());
    std::string stopped = "strain reached";
    while (aqs.steps() < steps_total) {
      if (s.until_steady && rec.steady().reached()) {
        stopped = "steady state";
        break;
      }
      try {
        rec.add(aqs.step());
      } catch (const NotDoneError& e) {
        // Keep what was done: the last converged state becomes a checkpoint (marked
        // incomplete), so a hard step near jamming does not cost the whole run.
        if (out_path == "-") throw;
        write(false, "minimisation failed", json{});
        throw NotDoneError(std::string(e.what()) + "; the state after step " + std::to_string(good.step) +
                               " is saved: continue with --resume --max-iterations N",
                           display_name(out_path, true));
      }
      good = frame_now();
      if (snapshots.due(aqs.steps(), steps_total)) base.frames.push_back(frame_now());
      if (g_stop_signal) break;
      if (checkpoint_every > 0 && out_path != "-" && run.wall_seconds() - last_checkpoint > checkpoint_every) {
        write(false, "checkpoint", json{});
        last_checkpoint = run.wall_seconds();
      }
      run.progress("strain " + num(aqs.last().strain) + "  Z " + num(2.0 * (double)aqs.last().after.geometric / n),
                   (double)(aqs.steps() - step0) / (double)std::max(1L, steps_total - step0));
    }

    json error = rec.error_json(s);
    json work = rec.work_json(s, aqs.steps() - step0, system.list_builds());

    if (g_stop_signal) {
      write(false, "signal", json{{"error", error}, {"work", work}});
      run.summary(work, error, "interrupted");
      throw NotDoneError("interrupted by signal " + std::to_string((int)g_stop_signal) + " at strain " +
                             num(system.box().shear_strain()) + "; state saved, continue with --resume",
                         display_name(out_path, true));
    }
    if (s.contacts_tol >= 0) {
      const ClosingContacts c = closing_contacts(system, x, s.contacts_tol, s.aqs.min, in.diameter, s.contacts_relaxed);
      base.diameter = c.diameter;
      base.contacts = c.contacts;
      work["contacts"] = c.work;
    }
    if (rec.steady().reached() && s.until_steady) stopped = "steady state";
    write(true, stopped, json{{"error", error}, {"work", work}});
    run.summary(work, error);
  });
}
