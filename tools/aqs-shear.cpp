// aqs-shear: athermal quasistatic shear of harmonic spheres in a Lees-Edwards box (the
// paper's Methods): affine strain steps in xz, each followed by energy minimisation, to a
// given strain or until the steady state is detected. Records the time series (stress
// before and after minimisation, pressure, energy, contact numbers, minimiser work and
// residual force) and snapshots; checkpoints to its output and resumes from it.
#include "aqs.hpp"
#include "cli.hpp"
#include "particle_io.hpp"
#include "stats.hpp"
#include "steady_state.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <sstream>

using namespace sj;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

// The recorded columns, in order (H5MD observables; "time" of each row is the strain).
const std::vector<std::string> kColumns = {
    "shear_stress_before", "shear_stress", "pressure_before", "pressure", "energy_before", "energy",
    "contact_number", "contact_number_geometric", "max_overlap", "residual_force", "max_force", "iterations",
    "evaluations"};

size_t column(const std::string& name) {
  return (size_t)(std::find(kColumns.begin(), kColumns.end(), name) - kColumns.begin());
}

std::vector<double> row(const AqsStep& s, size_t n) {
  const double per = 1.0 / (double)n;
  return {s.before.stress(0, 2), s.after.stress(0, 2), s.before.pressure, s.after.pressure,
          s.before.energy * per, s.after.energy * per, 2.0 * (double)s.after.overlapping * per,
          2.0 * (double)s.after.geometric * per, s.after.max_overlap, s.min.residual, s.min.max_force,
          (double)s.min.iterations, (double)s.min.evaluations};
}

// Physics options: fixed for a run chain, so --resume takes them from the file (threads and
// line-tol too: they change the last bits). --max-iterations may be raised on resume.
const std::vector<std::string> kPhysics = {"dgamma", "strain", "ftol", "min", "tol", "eps", "skin",
                                           "threads", "line-tol", "fire-dt", "fire-dt-max", "record-every",
                                           "snapshot-every", "snapshot-from", "until-steady", "steady-window", "steady-passes",
                                           "contacts"};

struct Settings {
  double dgamma, strain, contacts_tol;
  long record_every;
  double snapshot_every, snapshot_from;
  bool until_steady;
  AqsOptions aqs;
  SteadyRule steady;
  double eps, skin;
  int threads;
};

// Reads the settings from the command line, or (resume) from the record of the run.
Settings settings(const Cli& cli, const json* stored) {
  auto real = [&](const std::string& k) {
    if (!stored) return cli.real(k);
    const json& v = (*stored)[k];
    return v.is_string() ? std::stod(v.get<std::string>()) : v.get<double>();
  };
  auto text = [&](const std::string& k) { return stored ? (*stored)[k].get<std::string>() : cli.str(k); };
  Settings s;
  s.dgamma = real("dgamma");
  s.strain = real("strain");
  s.eps = real("eps");
  s.skin = real("skin");
  s.threads = stored && !stored->contains("threads") ? 1 : (int)real("threads");
  s.record_every = (long)real("record-every");
  s.snapshot_every = real("snapshot-every");
  s.snapshot_from = stored && !stored->contains("snapshot-from") ? 0.0 : real("snapshot-from");
  s.until_steady = stored ? (*stored)["until-steady"].get<bool>() : cli.on("until-steady");
  s.contacts_tol = text("contacts").empty() ? -1 : real("contacts");
  s.aqs.dgamma = s.dgamma;
  s.aqs.contact_tol = real("tol");
  s.aqs.min.method = parse_method(text("min"));
  s.aqs.min.ftol = real("ftol");
  // Not physics (a converged step does not depend on it): may be raised on --resume.
  s.aqs.min.max_iterations = (long)(stored && !cli.has("max-iterations") ? real("max-iterations")
                                                                          : cli.real("max-iterations"));
  s.aqs.min.fire_dt = real("fire-dt");
  s.aqs.min.line_tol = real("line-tol");
  s.aqs.min.fire_dt_max = real("fire-dt-max");
  s.steady.window = real("steady-window");
  s.steady.passes = (int)real("steady-passes");
  if (!(s.strain >= 0) || !std::isfinite(s.strain)) throw UsageError("--strain must be >= 0 and finite");
  if (!(s.aqs.min.ftol > 0)) throw UsageError("--ftol must be positive");
  if (!(s.aqs.contact_tol >= 0) || s.aqs.contact_tol > 0.1) throw UsageError("--tol must be in [0, 0.1]");
  if (!(s.eps > 0)) throw UsageError("--eps must be positive");
  if (s.threads < 1 || s.threads > 64) throw UsageError("--threads must be in 1..64");
  if (!(s.skin > 0) || s.skin > 1) throw UsageError("--skin must be in (0, 1]");
  if (!(s.aqs.min.line_tol > 0 && s.aqs.min.line_tol < 1)) throw UsageError("--line-tol must be in (0, 1)");
  if (s.record_every < 1) throw UsageError("--record-every must be a positive integer");
  if (s.aqs.min.max_iterations < 1) throw UsageError("--max-iterations must be a positive integer");
  if (!(s.aqs.min.fire_dt > 0) || s.aqs.min.fire_dt_max < s.aqs.min.fire_dt)
    throw UsageError("FIRE needs 0 < --fire-dt <= --fire-dt-max");
  if (!(s.snapshot_every >= 0) || !(s.snapshot_from >= 0))
    throw UsageError("--snapshot-every and --snapshot-from must be >= 0");
  if (s.contacts_tol != -1 && !(s.contacts_tol >= 0 && s.contacts_tol < 0.1))
    throw UsageError("--contacts must be in [0, 0.1)");
  return s;
}

json estimate_json(const Estimate& e) { return json{{"mean", e.mean}, {"error", e.error}, {"samples", e.samples}}; }

}  // namespace

int main(int argc, char** argv) {
  Cli cli("aqs-shear", "[options] [FILE] [-o OUT]",
          "Athermal quasistatic shear of harmonic spheres, v(r) = eps/2 (1 - r/sigma)^2 for r < sigma,\n"
          "in a Lees-Edwards box sheared in xz (x velocity grows with z). Each step: affine strain\n"
          "--dgamma, then minimisation (--min cg or fire) until |F|_2, the 2-norm of the 3N force\n"
          "vector, is at most --ftol. Stress is sigma_xz = (1/V) dU/dgamma (positive in steady shear),\n"
          "recorded before minimisation (as in the paper) and after. Contacts: r < sigma (force-bearing)\n"
          "and r < sigma + --tol (geometric). --until-steady stops at the steady state: windows of\n"
          "--steady-window strain, means of Z_geometric and stress-before from 10 block averages;\n"
          "--steady-passes consecutive window pairs agreeing within 3 sqrt(2) x the smaller standard error.\n"
          "--contacts TOL ends with the paper's contact definition: diameters scaled by (1 + TOL),\n"
          "minimised, and the contact list with forces written. Checkpoints go to OUT every\n"
          "--checkpoint-every seconds and on SIGTERM/SIGINT; --resume continues from OUT's state and\n"
          "gives the same result as an uninterrupted run.");
  cli.positional("FILE", "input particle file (H5MD or extended XYZ); '-' for stdin")
      .output_options()
      .option("dgamma", "DG", "5e-5", "strain step (down to ~1e-13 at N = 2000)")
      .option("strain", "S", "1", "total strain to apply in this run")
      .flag("until-steady", "stop when the steady state is detected (at most --strain)")
      .option("steady-window", "W", "0.25", "strain per window of the steady-state test")
      .option("steady-passes", "K", "2", "consecutive agreeing window pairs that make a steady state")
      .option("min", "METHOD", "cg", "minimiser: cg (Polak-Ribiere+, force-only line search) or fire (FIRE 2.0)")
      .option("ftol", "F", "1e-10", "force tolerance on |F|_2, the 2-norm of the 3N force vector")
      .option("max-iterations", "N", "200000", "minimiser iterations per step before giving up")
      .option("line-tol", "ETA", "0.1", "CG line search: stop when |F.d| <= ETA |F0.d|")
      .option("fire-dt", "DT", "0.1", "FIRE initial time step")
      .option("fire-dt-max", "DT", "1", "FIRE largest time step")
      .option("tol", "TOL", "1e-5", "geometric contact tolerance: r < sigma + TOL")
      .option("eps", "EPS", "1", "harmonic energy scale")
      .option("threads", "T", "1", "threads for force evaluations (2 pays for one long run on idle cores)")
      .option("skin", "S", "0.05", "Verlet skin (performance only: results do not depend on it)")
      .option("record-every", "K", "1", "record the time series every K steps")
      .option("snapshot-every", "S", "0", "store a frame every S strain (0: only the final state)")
      .option("snapshot-from", "S", "0", "store snapshots only from strain S of this run on (the steady part)")
      .option("contacts", "TOL", "", "at the end: scale diameters by 1 + TOL, minimise, write contact forces")
      .option("series", "CSV", "", "also write the time series as CSV to this path ('-' for stdout)")
      .option("checkpoint-every", "SEC", "300", "seconds between checkpoints written to OUT (0: none)")
      .flag("resume", "FILE is an interrupted aqs-shear output: continue its run (physics options from FILE)")
      .example("gen-hs -n 2000 --phi 0.58 --seed 1 | aqs-shear --strain 3 --until-steady -o steady.h5")
      .example("aqs-shear --dgamma 5e-12 --strain 1e-8 --ftol 1e-14 steady.h5 -o refined.h5")
      .example("aqs-shear --strain 0 --contacts 1e-5 steady.h5 -o contacts.h5");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const std::string out_path = cli.str("output");
    ParticleData in = read_particles(cli.input());
    const Format format = output_format(out_path, cli.str("format"));
    const size_t n = in.size();

    // ---- settings, and the state to continue from when resuming ----
    ParticleData base = in;  // what this run continues: frames, observables, provenance chain
    const json* stored = nullptr;
    json resumed_state;
    if (cli.on("resume")) {
      if (in.provenance.empty() || in.provenance.back().value("tool", "") != "aqs-shear" ||
          !in.provenance.back()["result"].contains("state"))
        throw DataError(in.source, "--resume needs an aqs-shear output (its last provenance record is not one)");
      for (const std::string& k : kPhysics)
        if (cli.has(k)) throw UsageError("--resume takes the physics options from the file; drop --" + k);
      resumed_state = in.provenance.back()["result"]["state"];
      if (resumed_state.value("complete", false))
        throw NotDoneError("the run in this file is complete: nothing to resume", in.source);
      stored = &in.provenance.back()["options"];
      base.provenance.erase(base.provenance.size() - 1);
    }
    const Settings s = settings(cli, stored);
    const double checkpoint_every = cli.real("checkpoint-every");

    long step0 = 0;
    double strain0 = in.last().box.shear_strain();
    if (stored) {
      step0 = resumed_state["steps_done"].get<long>();
      strain0 = resumed_state["start_strain"].get<double>();
      base.frames.pop_back();  // the checkpoint state itself; the rest are snapshots
    } else {
      base.frames.clear();
      base.observables.clear();
      base.contacts = Contacts{};
    }
    const Frame& start = in.last();
    const long total_steps = std::llround(s.strain / s.dgamma);
    if (std::abs((double)total_steps * s.dgamma - s.strain) > 1e-9 * std::max(s.strain, s.dgamma))
      run.log("--strain is not a whole number of steps; shearing " + num((double)total_steps * s.dgamma));

    const long steps_total = stored ? resumed_state.value("steps_total", total_steps) : total_steps;
    Positions x = start.position;
    HarmonicSpheres system(start.box, x, in.diameter, s.eps, s.aqs.contact_tol, s.skin);
    system.set_threads(s.threads);
    AqsShear aqs(system, x, s.aqs, strain0, step0);

    // The steady-state detector sees every recorded row (also those before a resume).
    SteadyStateDetector steady(s.steady, {"contact_number_geometric", "shear_stress_before"}, strain0);
    const size_t z_col = column("contact_number_geometric"), stress_col = column("shear_stress_before");
    auto feed = [&](double strain, const std::vector<double>& r) { steady.add(strain, {r[z_col], r[stress_col]}); };
    if (stored && base.observables.count(kColumns[0])) {
      const Series& z = base.observables.at("contact_number_geometric");
      const Series& sb = base.observables.at("shear_stress_before");
      for (size_t k = 0; k < z.size(); ++k) steady.add(z.time[k], {z.value[k], sb.value[k]});
    }

    long evaluations = 0, iterations = 0, worst_step = -1;
    double worst_residual = 0;
    auto record = [&](const AqsStep& st) {
      evaluations += st.min.evaluations, iterations += st.min.iterations;
      if (st.min.residual >= worst_residual) worst_residual = st.min.residual, worst_step = st.step;
      if (st.step % s.record_every != 0) return;
      const std::vector<double> r = row(st, n);
      for (size_t c = 0; c < kColumns.size(); ++c) base.observables[kColumns[c]].push(st.step, st.strain, r[c]);
      feed(st.strain, r);
    };
    auto frame_now = [&]() {
      Frame f;
      f.step = aqs.steps();
      f.time = system.box().shear_strain();
      f.box = system.box();
      f.position = x;
      return f;
    };

    // Builds the output (complete or checkpoint) and writes it atomically.
    double last_checkpoint = run.wall_seconds();
    // The state after the last converged step: what a checkpoint holds.
    Frame good;
    auto write = [&](bool complete, const std::string& stopped, const json& extra) {
      ParticleData out = base;
      out.frames.push_back(good);
      json state{{"complete", complete},
                 {"stopped", stopped},
                 {"steps_done", good.step},
                 {"steps_total", steps_total},
                 {"start_strain", strain0},
                 {"strain", good.box.shear_strain()}};
      json result = extra;
      result["state"] = state;
      if (stored) result["resumed_at_step"] = step0;
      run.stamp(out, &base, result);
      if (stored) {
        // The record must carry the physics options of the chain, for a further resume.
        json& rec = out.provenance.back();
        for (const std::string& k : kPhysics) rec["options"][k] = (*stored)[k];
      }
      if (cli.has("series") && complete) {
        write_particles_with_text(out_path, out, format, cli.str("series"),
                                  observables_csv(out, kColumns, "strain", cli.command_line()));
      } else {
        write_particles(out_path, out, format);
      }
    };

    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);

    // ---- relax the input (soft input may overlap), then shear ----
    if (!stored) record(aqs.relax());
    good = frame_now();
    long next_snapshot_step = 0;
    const long snapshot_stride =
        s.snapshot_every > 0 ? std::max(1L, (long)std::llround(s.snapshot_every / s.dgamma)) : 0;
    if (snapshot_stride) next_snapshot_step = (aqs.steps() / snapshot_stride + 1) * snapshot_stride;
    std::string stopped = "strain reached";
    while (aqs.steps() < steps_total) {
      if (s.until_steady && steady.reached()) {
        stopped = "steady state";
        break;
      }
      try {
        record(aqs.step());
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
      if (snapshot_stride && aqs.steps() == next_snapshot_step) {
        const bool steady_part = (double)aqs.steps() * s.dgamma >= s.snapshot_from * (1 - 1e-12);
        if (aqs.steps() < steps_total && steady_part) base.frames.push_back(frame_now());
        next_snapshot_step += snapshot_stride;
      }
      if (g_stop_signal) break;
      if (checkpoint_every > 0 && out_path != "-" && run.wall_seconds() - last_checkpoint > checkpoint_every) {
        write(false, "checkpoint", json{});
        last_checkpoint = run.wall_seconds();
      }
      run.progress("strain " + num(aqs.last().strain) + "  Z " + num(2.0 * (double)aqs.last().after.geometric / n));
    }

    json steady_json{{"rule", {{"window", s.steady.window}, {"blocks", s.steady.blocks},
                               {"sigmas", s.steady.sigmas}, {"passes", s.steady.passes},
                               {"quantities", steady.names()}}},
                     {"reached", steady.reached()}};
    if (steady.reached()) steady_json["since_strain"] = steady.since();
    if (!steady.windows().empty()) {
      const SteadyWindow& w = steady.windows().back();
      steady_json["last_window"] = {{"start", w.start}, {"end", w.end},
                                    {"contact_number_geometric", estimate_json(w.values[0])},
                                    {"shear_stress_before", estimate_json(w.values[1])}};
    }
    json error{{"measure", "|F|_2 after minimisation (2-norm of the 3N force vector), worst step"},
               {"ftol", s.aqs.min.ftol},
               {"max_residual", worst_residual},
               {"worst_step", worst_step},
               {"steady_state", steady_json}};
    json work{{"steps", aqs.steps() - step0}, {"evaluations", evaluations}, {"iterations", iterations},
              {"list_builds", system.list_builds()}, {"n", n}, {"method", method_name(s.aqs.min.method)},
              {"threads", s.threads}};

    if (g_stop_signal) {
      write(false, "signal", json{{"error", error}, {"work", work}});
      run.summary(work, error, "interrupted");
      throw NotDoneError("interrupted by signal " + std::to_string((int)g_stop_signal) + " at strain " +
                             num(system.box().shear_strain()) + "; state saved, continue with --resume",
                         display_name(out_path, true));
    }

    // ---- the paper's contact definition: compress by (1 + tol), minimise, list forces ----
    if (s.contacts_tol >= 0) {
      const Measures before = system.measure(x[0].data(), std::max(s.contacts_tol, 0.0));
      system.scale_diameters(1 + s.contacts_tol);
      const MinimizeResult m = minimize(system, x[0].data(), s.aqs.min);
      if (!m.converged) throw NotDoneError("contact minimisation did not reach --ftol: " + m.stopped);
      const HarmonicSpheres::ContactList c = system.contacts(x[0].data());
      base.diameter = system.diameter();
      base.contacts = Contacts{};
      base.contacts.pairs = c.pairs;
      std::vector<double> gap(c.pairs.size());
      for (size_t k = 0; k < c.pairs.size(); ++k)
        gap[k] = c.distance[k] - 0.5 * (in.diameter[(size_t)c.pairs[k][0]] + in.diameter[(size_t)c.pairs[k][1]]);
      base.contacts.data["force"] = c.force;
      base.contacts.data["distance"] = c.distance;
      base.contacts.data["gap"] = gap;
      work["contacts"] = {{"tol", s.contacts_tol},
                          {"diameter_scale", 1 + s.contacts_tol},
                          {"z_geometric_before", 2.0 * (double)before.geometric / n},
                          {"z_force_bearing", 2.0 * (double)c.pairs.size() / n},
                          {"residual", m.residual},
                          {"evaluations", m.evaluations}};
      evaluations += m.evaluations;
    }
    if (steady.reached() && s.until_steady) stopped = "steady state";
    write(true, stopped, json{{"error", error}, {"work", work}});
    run.summary(work, error);
  });
}
