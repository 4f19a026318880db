// dem-friction: is a sheared state stable under friction? The paper's SI protocol: the
// input's last frame, diameters scaled by (1 + --compress), an affine strain step
// --strain-step, then frictional linear spring-dashpot dynamics (lib/dem.hpp) from rest at
// a fixed Lees-Edwards box for --time. Records stress, pressure, Z, energies, dissipated
// work and the surviving fraction of the initial contacts; ends with a jammed / unjammed
// verdict and the energy-balance error against wall time.
#include "cli.hpp"
#include "dem.hpp"
#include "particle_io.hpp"
#include "stats.hpp"

#include <cmath>
#include <sstream>

using namespace sj;

namespace {

// The recorded columns (H5MD observables, "time" of each row is the DEM time). Energies and
// dissipated work per particle; stresses in the convention of aqs-shear (positive in steady
// shear): shear_stress = S_xz = (1/V) sum F_x d_z + kinetic, its contact part, the transposed
// component S_zx = (1/V) sum F_z d_x + kinetic (= -pxz of LAMMPS) and the symmetric
// (S_xz + S_zx)/2; they differ by the contacts' total torque (DemMeasures).
const std::vector<std::string> kColumns = {
    "shear_stress",   "shear_stress_contact", "shear_stress_zx", "shear_stress_symmetric", "pressure",
    "contact_number", "sliding_fraction",     "surviving_contacts", "kinetic_energy",      "rotational_energy",
    "spring_energy",  "energy",               "dissipated",         "energy_balance"};

std::vector<double> row(const DemSystem& s, double n) {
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
          e0 > 0 ? std::abs(m.energy() + w - e0) / e0 : 0.0};
}

Frame frame_of(const DemSystem& s, bool rotation) {
  Frame f;
  f.step = s.steps();
  f.time = s.time();
  f.box = s.box();
  for (const Vec3& r : s.positions()) f.position.push_back(s.box().wrap(r));
  f.velocity = s.velocities();
  if (rotation)
    for (int a = 0; a < 3; ++a) {
      std::vector<double>& w = f.scalars[std::string("angular_velocity_") + "xyz"[a]];
      for (const Vec3& o : s.angular_velocities()) w.push_back(o[a]);
    }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli("dem-friction", "[options] [FILE] [-o OUT]",
          "Frictional DEM test of a sheared state (the paper's SI): diameters x (1 + --compress), an affine\n"
          "strain step --strain-step (x += dgamma z, the box tilt follows), then Newtonian dynamics from rest\n"
          "at the fixed box for --time. Contacts are linear spring-dashpots: F_n = kn delta + m_eff zeta_n v_n,\n"
          "clipped at 0 or not (--normal-force); tangential F_t = -(kt s + m_eff zeta_t v_t) with a\n"
          "Cundall-Strack spring s, |F_t| <= mu F_n, the spring after a slip by --sliding; solvent drag -eta v.\n"
          "Both choices are recorded (summary and provenance: work.model). Mass 1 per sphere, I = sigma^2/10,\n"
          "m_eff = 1/2. mu = 0 has no tangential force, springs or rotation. Records stress (contact and\n"
          "kinetic), pressure, Z, energies, dissipated work and the surviving fraction of the initial contacts\n"
          "every --record-every; verdict jammed iff over the last tenth of the run the contact shear stress keeps\n"
          ">= 0.1 of its initial value with its sign (the pressure when the initial shear stress is < 1e-3 of\n"
          "the pressure) and Z >= 0.5 of the initial Z; --time must span >= 10 rows. Error measure: the energy balance\n"
          "max_t |E(t) + W(t) - E(0)| / E(0). --dt defaults to 1/50 of the binary contact time pi/omega and 1/10\n"
          "of the damping time (5-10x below where a jammed packing goes unstable); a --dt above the binary\n"
          "stability bound is refused, and a run whose energy balance exceeds --max-balance-error stops.");
  cli.positional("FILE", "input particle file (H5MD or extended XYZ), last frame; '-' for stdin")
      .output_options()
      .option("mu", "MU", "1", "Coulomb friction coefficient (0: frictionless)")
      .option("kn", "K", "2", "normal spring constant")
      .option("kt", "K", "2", "tangential spring constant (0: no tangential spring)")
      .option("zeta-n", "Z", "0", "normal damping rate (the paper: 0, 3, 30)")
      .option("zeta-t", "Z", "", "tangential damping rate (default zeta-n / 2)")
      .option("eta", "ETA", "0", "solvent friction: F = -eta v on every sphere")
      .option("normal-force", "MODEL", "clipped",
              "clipped: F_n = max(0, kn delta + m_eff zeta_n v_n), no attraction as spheres part; linear: not\n"
              "clipped (the SI's equation literally, LAMMPS's gran/hooke/history)")
      .flag("allow-attraction", "the same as --normal-force linear")
      .option("sliding", "RULE", "cap",
              "the spring after a slip: cap: rescaled to kt |s| <= mu F_n, kept when the dashpot alone made the\n"
              "excess; lammps: reset to -(F_t + m_eff zeta_t v_t)/kt (gran/hooke/history). Equal without zeta_t")
      .option("compress", "TOL", "1e-5", "scale the diameters by 1 + TOL first (0: as they are)")
      .option("strain-step", "DG", "5e-5", "affine shear strain step applied before the dynamics")
      .option("time", "T", "100", "duration of the dynamics")
      .option("dt", "DT", "", "time step (default: see above; refused above the stability bound)")
      .option("record-every", "T", "0.5", "time between recorded rows")
      .option("skin", "S", "0.1", "neighbour-list skin (performance only)")
      .option("max-balance-error", "E", "1e-2",
              "stop (exit 1, no output) once |E + W - E(0)| > E x E(0): the step is unstable for this packing")
      .option("series", "CSV", "", "also write the recorded rows as CSV to this path ('-' for stdout)")
      .example("aqs-shear --strain 0 --contacts 1e-5 steady.h5 | dem-friction --mu 10 --zeta-n 3 - -o dem.h5")
      .example("dem-friction --mu 0.1 --time 50 --series rows.csv steady.h5 -o dem.h5");
  return run_tool(cli, argc, argv, [&](Run& run) {
    DemParams p;
    p.mu = cli.real("mu"), p.kn = cli.real("kn"), p.kt = cli.real("kt"), p.eta = cli.real("eta");
    p.zeta_n = cli.real("zeta-n");
    p.zeta_t = cli.str("zeta-t").empty() ? 0.5 * p.zeta_n : cli.real("zeta-t");
    const std::string normal = cli.str("normal-force");
    if (normal != "clipped" && normal != "linear")
      throw UsageError("--normal-force must be clipped or linear (got '" + normal + "')");
    if (cli.on("allow-attraction") && cli.has("normal-force") && normal != "linear")
      throw UsageError("--allow-attraction contradicts --normal-force " + normal);
    p.clip_normal = normal == "clipped" && !cli.on("allow-attraction");
    p.sliding = sliding_rule(cli.str("sliding"));
    check_params(p);
    const double compress = cli.real("compress"), dgamma = cli.real("strain-step"), duration = cli.real("time");
    const double record_every = cli.real("record-every"), skin = cli.real("skin");
    if (!(compress >= 0 && compress < 0.1)) throw UsageError("--compress must be in [0, 0.1)");
    if (!(std::abs(dgamma) <= 0.1)) throw UsageError("--strain-step must be in [-0.1, 0.1]");
    if (!(duration >= 0)) throw UsageError("--time must be >= 0");
    if (!(record_every > 0)) throw UsageError("--record-every must be positive");
    if (!(skin > 0 && skin <= 1)) throw UsageError("--skin must be in (0, 1]");
    if (cli.has("dt") && !(cli.real("dt") > 0)) throw UsageError("--dt must be positive");
    const double balance_limit = cli.real("max-balance-error");
    if (!(balance_limit > 0)) throw UsageError("--max-balance-error must be positive");
    // The verdict averages the last tenth of the rows: it needs rows to average.
    if (duration < 10 * record_every)
      throw UsageError("--time must span at least 10 --record-every intervals (the verdict reads the last tenth)");

    const std::string out_path = cli.str("output");
    const ParticleData in = read_particles(cli.input());
    const Format format = output_format(out_path, cli.str("format"));
    const size_t n = in.size();
    DemStart st = prepare_start(in.last().box, in.last().position, in.diameter, compress, dgamma);

    const int z_max = max_coordination(st.box, st.x, st.diameter);
    const TimeScales ts = time_scales(p, z_max);
    const double dt_asked = cli.has("dt") ? cli.real("dt") : ts.default_dt;
    if (dt_asked > ts.bound)
      throw NotDoneError("--dt " + num(dt_asked) + " is above the explicit stability bound " + num(ts.bound) +
                         " of the " + ts.limiting + " (default here: " + num(ts.default_dt) + ")");
    const long steps = (long)std::ceil(duration / dt_asked - 1e-9);
    const double dt = steps > 0 ? duration / (double)steps : dt_asked;  // whole steps to --time
    const long stride = std::max(1L, std::lround(record_every / dt));

    auto make_system = [&]() {
      try {
        return DemSystem(st.box, st.x, st.diameter, p, dt, skin);
      } catch (const DataError& e) {
        throw DataError(display_name(cli.input()), e.what());
      }
    };
    DemSystem sys = make_system();
    sys.set_balance_limit(balance_limit);
    sys.mark_initial_contacts();
    ParticleData out = in;
    out.diameter = st.diameter;
    out.frames.clear();
    out.observables.clear();
    out.contacts = Contacts{};
    const bool rotation = p.tangential();
    out.frames.push_back(frame_of(sys, rotation));
    auto record = [&]() {
      const std::vector<double> r = row(sys, (double)n);
      for (size_t c = 0; c < kColumns.size(); ++c) out.observables[kColumns[c]].push(sys.steps(), sys.time(), r[c]);
    };
    record();
    for (long k = 1; k <= steps; ++k) {
      sys.step();
      if (k % stride == 0 || k == steps) record();
      if (k % 1000 == 0) run.progress("t " + num(sys.time()) + "  Z " + num(2.0 * (double)sys.contacts().size() / n));
    }
    out.frames.push_back(frame_of(sys, rotation));
    for (const DemContact& c : sys.contacts()) {
      out.contacts.pairs.push_back({c.i, c.j});
      out.contacts.data["overlap"].push_back(c.overlap);
      out.contacts.data["normal_force"].push_back(c.normal_force);
      out.contacts.data["tangential_force"].push_back(c.tangential_force.norm());
      out.contacts.data["sliding"].push_back(c.sliding);
    }

    const Series& t = out.observables.at("shear_stress_contact");
    const Verdict v = jamming_verdict(t.time, t.value, out.observables.at("pressure").value,
                                      out.observables.at("contact_number").value);
    const DemWork& w = sys.dissipated();
    json parts = json::array();
    for (const TimeScale& s : ts.parts)
      parts.push_back({{"part", s.part}, {"omega", s.omega}, {"rate", s.rate}, {"stability_bound", s.bound}});
    const double e0 = sys.initial_energy();
    json error{{"measure", "energy balance max_t |E(t) + W(t) - E(0)| / E(0), checked every step"},
               {"energy_balance", e0 > 0 ? sys.max_balance_error() / e0 : 0.0},
               {"at_time", sys.max_balance_time()},
               {"initial_energy", e0},
               {"dt", dt},
               {"stability_bound", ts.bound},
               {"limiting", ts.limiting},
               {"time_scales", parts}};
    json work{{"n", n},
              {"model", {{"normal_force", normal_force_name(p.clip_normal)}, {"sliding", sliding_rule_name(p.sliding)}}},
              {"steps", steps},
              {"time", sys.time()},
              {"dt", dt},
              {"list_builds", sys.list_builds()},
              {"tangential_springs", sys.peak_springs()},
              {"rotation", rotation},
              {"initial_contacts", sys.initial_contacts()},
              {"surviving_contacts", sys.surviving()},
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
    run.stamp(out, &in, json{{"work", work}, {"error", error}});
    if (cli.has("series")) {
      write_particles_with_text(out_path, out, format, cli.str("series"),
                                observables_csv(out, kColumns, "time", cli.command_line()));
    } else {
      write_particles(out_path, out, format);
    }
    run.summary(work, error);
  });
}
