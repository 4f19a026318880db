// dem-friction: is a sheared state stable under friction? The paper's SI protocol: the
// input's last frame, diameters scaled by (1 + --compress), an affine strain step
// --dgamma, then frictional linear spring-dashpot dynamics (lib/dem.hpp) from rest at
// a fixed Lees-Edwards box for --time. Records stress, pressure, Z, energies, dissipated
// work and the surviving fraction of the initial contacts; ends with a jammed / unjammed
// verdict and the energy-balance error against wall time.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cli.hpp"
#include "dem.hpp"
#include "dem_options.hpp"
#include "dem_run.hpp"
#include "particle_io.hpp"
#include "stats.hpp"

using namespace sj;

namespace {

// The verdict of the rows recorded so far (dem-friction's rule, lib/dem.hpp).
Verdict verdict_of(const ParticleData& d) {
  const Series& t = d.observables.at("shear_stress_contact");
  return jamming_verdict(t.time, t.value, d.observables.at("pressure").value, d.observables.at("contact_number").value);
}

json msd_json(const ParticleData& d) {
  const std::vector<double>& msd = d.observables.at("msd").value;
  return {{"final", msd.back()}, {"max", *std::max_element(msd.begin(), msd.end())}};
}

json model_json(const DemParams& p) {
  return {{"normal_force", normal_force_name(p.clip_normal)}, {"sliding", sliding_rule_name(p.sliding)}};
}

// --snapshot-at as given (the {T} of --snapshot), each checked: a number in
// [10 --record-every, --time] (the verdict reads the last tenth of >= 10 rows), no time twice,
// and a --snapshot pattern with {T} (or one time) to name the files.
std::vector<std::string> snapshot_times(const Cli& cli, double duration, double record_every) {
  const std::string list = cli.str("snapshot-at"), pattern = cli.str("snapshot");
  if (list.empty() != pattern.empty()) throw UsageError("--snapshot-at and --snapshot go together");
  std::vector<std::string> times;
  if (list.empty()) return times;
  std::stringstream in(list);
  std::vector<double> seen;
  for (std::string t; std::getline(in, t, ',');) {
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError("--snapshot-at: '" + t + "' is not a finite number");
    if (x < 10 * record_every || x > duration)
      throw UsageError("--snapshot-at " + t + " is outside [10 --record-every, --time] = [" + num(10 * record_every) +
                       ", " + num(duration) + "]");
    if (std::find(seen.begin(), seen.end(), x) != seen.end()) throw UsageError("--snapshot-at lists " + t + " twice");
    seen.push_back(x), times.push_back(t);
  }
  if (times.empty()) throw UsageError("--snapshot-at: no time given");
  if (times.size() > 1 && pattern.find("{T}") == std::string::npos)
    throw UsageError("--snapshot " + pattern + " has no {T}: the " + std::to_string(times.size()) +
                     " snapshots would share one file");
  if (pattern == "-") throw UsageError("--snapshot cannot be stdout ('-'): it names one file per time");
  // Checked before the run, as check_outputs checks -o: a file that cannot be written would
  // otherwise fail after the run, with some snapshots written.
  const size_t slash = pattern.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : pattern.substr(0, std::max<size_t>(slash, 1));
  if (::access(dir.c_str(), W_OK) != 0) throw CantCreateError(pattern, "directory " + dir + " is not writable");
  return times;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli(
      "dem-friction", "[options] [FILE] [-o OUT]",
      "Frictional DEM test of a sheared state (the paper's SI): diameters x (1 + --compress), an affine\n"
      "strain step --dgamma (x += dgamma z, the box tilt follows), then Newtonian dynamics from rest\n"
      "at the fixed box for --time. Contacts are linear spring-dashpots: F_n = kn delta + m_eff zeta_n v_n,\n"
      "clipped at 0 or not (--normal-force); tangential F_t = -(kt s + m_eff zeta_t v_t) with a\n"
      "Cundall-Strack spring s, |F_t| <= mu F_n, the spring after a slip by --sliding; solvent drag -eta v.\n"
      "Both choices are recorded (summary and provenance: work.model). Mass 1 per sphere, I = sigma^2/10,\n"
      "m_eff = 1/2. mu = 0 has no tangential force, springs or rotation. Records stress (contact and\n"
      "kinetic), pressure, Z, energies, dissipated work, the surviving fraction of the initial contacts and\n"
      "msd, the mean squared displacement since the start (after the strain step: non-affine; summary\n"
      "work.msd: final and max) every --record-every; verdict jammed iff over the last tenth of the run the contact "
      "shear stress keeps\n"
      ">= 0.1 of its initial value with its sign (the pressure when the initial shear stress is < 1e-3 of\n"
      "the pressure) and Z >= 0.5 of the initial Z; --time must span >= 10 rows. Error measure: the energy balance\n"
      "max_t |E(t) + W(t) - E(0)| / E(0). --dt defaults to 1/50 of the binary contact time pi/omega and 1/10\n"
      "of the damping time (5-10x below where a jammed packing goes unstable); a --dt above the binary\n"
      "stability bound is refused. A run whose energy balance exceeds --max-balance-error stops: at the\n"
      "default step it is started again at half the step (up to 4 times; the summary's\n"
      "error.default_step_halvings counts them), at a given --dt it is refused.");
  cli.positional("FILE", "input particle file (H5MD or extended XYZ), last frame; '-' for stdin")
      .input_options()
      .output_options();
  dem_model_options(cli)
      .option("compress", "TOL", "1e-5", "scale the diameters by 1 + TOL first (0: as they are)")
      .option("dgamma", "DG", "5e-5", "affine shear strain step applied before the dynamics (as in aqs-shear)")
      .alias("strain-step", "dgamma")
      .option("time", "T", "100", "duration of the dynamics")
      .option("dt", "DT", "", "time step (default: see above; refused above the stability bound)")
      .option("max-steps", "K", "1e7", "refuse a run that needs more than K time steps (--time / dt)")
      .option("record-every", "T", "0.5", "time between recorded rows")
      .option("skin", "S", "0.1", "neighbour-list skin (performance only)")
      .option("max-balance-error", "E", "1e-2",
              "stop (exit 1, no output) once |E + W - E(0)| > E x E(0): the step is unstable for this packing")
      .option("series", "CSV", "", "also write the recorded rows as CSV to this path ('-' for stdout)")
      .option("snapshot-at", "T1,T2,..", "",
              "also write the run as it stands at these times (each >= 10 --record-every, <= --time): the file a "
              "run of --time T would end with (frames, rows to T, contacts, verdict at T), one run watched at "
              "several T")
      .option("snapshot", "PATTERN", "", "path of each --snapshot-at file, {T} replaced by the time as given")
      .example("aqs-shear --strain 0 --contacts 1e-5 steady.h5md | dem-friction --mu 10 --zeta-n 3 - -o dem.h5md")
      .example("dem-friction --mu 0.1 --time 50 --series rows.csv steady.h5md -o dem.h5md")
      .example(
          "dem-friction --mu 10 --time 1000 --snapshot-at 20,200 --snapshot 'dem-T{T}.h5md' steady.h5md -o dem.h5md");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const DemParams p = dem_model(cli);
    const double compress = cli.real("compress"), dgamma = cli.real("dgamma"), duration = cli.real("time");
    const double record_every = cli.real("record-every"), skin = cli.real("skin");
    if (!(compress >= 0 && compress < 0.1)) throw UsageError("--compress must be in [0, 0.1)");
    if (!(std::abs(dgamma) <= 0.1)) throw UsageError("--dgamma (--strain-step) must be in [-0.1, 0.1]");
    if (!(duration >= 0)) throw UsageError("--time must be >= 0");
    if (!(record_every > 0)) throw UsageError("--record-every must be positive");
    if (!(skin > 0 && skin <= 1)) throw UsageError("--skin must be in (0, 1]");
    if (cli.has("dt") && !(cli.real("dt") > 0)) throw UsageError("--dt must be positive");
    const double balance_limit = cli.real("max-balance-error");
    if (!(balance_limit > 0)) throw UsageError("--max-balance-error must be positive");
    // The verdict averages the last tenth of the rows: it needs rows to average.
    if (duration < 10 * record_every)
      throw UsageError("--time must span at least 10 --record-every intervals (the verdict reads the last tenth)");

    const std::vector<std::string> snapshot_at = snapshot_times(cli, duration, record_every);

    const std::string out_path = cli.str("output");
    const ParticleData in = read_input(cli, cli.input());
    check_no_coincident(in, display_name(cli.input()));
    const Format format = output_format(out_path, cli.str("format"));
    const size_t n = in.size();
    DemStart st = prepare_start(in.last().box, in.last().position, in.diameter, compress, dgamma);

    const int z_max = max_coordination(st.box, st.x, st.diameter);
    const TimeScales ts = time_scales(p, z_max);
    const bool dt_given = cli.has("dt");
    const double dt_asked = dt_given ? cli.real("dt") : ts.default_dt;
    if (dt_asked > ts.bound)
      throw NotDoneError("--dt " + num(dt_asked) + " is above the explicit stability bound " + num(ts.bound) +
                         " of the " + ts.limiting + " (default here: " + num(ts.default_dt) + ")");
    // The plan, before any work: stiff dashpots (--zeta-n 1e6: dt 6e-8) make a short --time
    // hours long. ~0.5 us per sphere and step (N = 256, bench/RESULTS.md's DEM figures).
    const double planned = std::ceil(duration / dt_asked);
    const double max_steps = positive_real(cli, "max-steps");
    const std::string plan = num(planned) + " steps of dt " + num(dt_asked) + ", about " +
                             num(std::round(planned * (double)n * 5e-7)) + " s at N = " + std::to_string(n);
    if (planned > max_steps)
      throw UsageError("--time " + num(duration) + " needs " + plan + ": above --max-steps " + num(max_steps) +
                       " (raise it to run this)");
    run.progress("plan: " + plan);  // with --progress (a terminal by default)
    const bool rotation = p.tangential();
    ParticleData out = in;
    out.diameter = st.diameter;
    DemRunSettings settings{duration, record_every, skin, balance_limit, {}};
    for (const std::string& t : snapshot_at) settings.snapshot_times.push_back(std::stod(t));
    auto progress = [&](const DemSystem& sys, double fraction) {
      run.progress("t " + num(sys.time()) + "  Z " + num(2.0 * (double)sys.contacts().size() / n), fraction);
    };
    auto log = [&](const std::string& line) { run.log(line); };
    // Snapshots are kept until the run has ended well (a default step refused and started again
    // replaces them; a refused run writes none), then written as the final file is.
    std::vector<ParticleData> snapshots(snapshot_at.size());
    auto snapshot = [&](size_t i, const DemSystem& sys, const ParticleData& so_far) {
      ParticleData& snap = snapshots[i];
      snap = so_far;
      snap.diameter = st.diameter;
      snap.frames.push_back(dem_frame(sys, rotation));
      snap.contacts = dem_contacts(sys, rotation);
      json work = dem_work_json(sys, n, sys.steps(), sys.dt(), rotation, verdict_of(snap));
      work["msd"] = msd_json(snap);
      work["model"] = model_json(p);
      work["snapshot"] = {{"time", sys.time()}, {"asked", std::stod(snapshot_at[i])}, {"of_run", duration}};
      run.stamp(snap, &in, json{{"work", work}, {"error", dem_error_json(sys, sys.dt(), ts)}});
    };
    DemTrajectory traj = [&]() {
      try {
        return dt_given ? integrate_dem(st, p, dt_asked, settings, out, progress, snapshot)
                        : integrate_dem_default_step(st, p, dt_asked, settings, out, progress, log, snapshot);
      } catch (const DataError& e) {
        throw DataError(display_name(cli.input()), e.what());
      }
    }();
    DemSystem& sys = traj.system;
    const long steps = traj.steps;
    const double dt = sys.dt();
    out.frames.push_back(dem_frame(sys, rotation));
    out.contacts = dem_contacts(sys, rotation);

    json error = dem_error_json(sys, dt, ts), work = dem_work_json(sys, n, steps, dt, rotation, verdict_of(out));
    error["default_step_halvings"] = traj.halvings;
    work["msd"] = msd_json(out);
    work["model"] = model_json(p);
    run.stamp(out, &in, json{{"work", work}, {"error", error}});
    const std::string pattern = cli.str("snapshot");
    for (size_t i = 0; i < snapshots.size(); ++i) {
      std::string path = pattern;
      if (const size_t at = path.find("{T}"); at != std::string::npos) path.replace(at, 3, snapshot_at[i]);
      // The step that ran, as the run's own record says it.
      snapshots[i].provenance.back()["result"]["error"]["default_step_halvings"] = traj.halvings;
      write_particles(path, snapshots[i], output_format(path, "auto"));
    }
    if (cli.has("series")) {
      write_particles_with_text(out_path, out, format, cli.str("series"),
                                observables_csv(out, dem_columns(), "time", cli.command_line()));
    } else {
      write_particles(out_path, out, format);
    }
    run.summary(work, error);
  });
}
