#include "dem_options.hpp"

namespace sj {

Cli& dem_model_options(Cli& cli, const std::string& mu_default) {
  return cli.option("mu", "MU", mu_default, "Coulomb friction coefficient (0: frictionless)")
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
              "excess; lammps: reset to -(F_t + m_eff zeta_t v_t)/kt (gran/hooke/history). Equal without zeta_t");
}

DemParams dem_model(const Cli& cli) {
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
  return p;
}

}  // namespace sj
