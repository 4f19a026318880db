#!/usr/bin/python3
"""Fig. 4 (a-c): frictional DEM of the sheared steady states (dem-friction, rules/dem.smk).
(a) threshold friction coefficient mu_c against phi, one curve per normal damping zeta_n:
    the smallest mu of dem.mu at which at least half of the seeds are jammed (by dem.verdict:
    static, or the clock, dem-friction's: over the last tenth of the run the mean contact shear
    stress keeps >= 0.1 of its initial value, with its sign, and the mean Z >= 0.5 Z0);
    a density jammed at no mu of the list is drawn as an open triangle above the largest mu.
(b) fraction of the initial contacts that survive against time, zeta_n = the first damping,
    at mu_c (or the largest mu where there is none, as the paper's mu = 10 at 0.55, 0.58).
(c) Z of the initial (compressed, strained) and of the final state against phi, at the same mu;
    with dem.solvent also the caption's "zeta_n = 3, eta = 3" curve: the states refined with a
    tiny strain step, under solvent drag at a mu well above threshold (rule dem_solvent).
    With force_balance (rules/balance.smk) also mu_min from geometry alone: the least mu at
    which the contacts of the frictionless steady state (r < sigma + tol) can carry a balanced
    network (force-balance --find-mu; the bar spans the seeds' brackets, the marker is the median
    of their upper ends; open diamonds at the top: no balanced network up to the ceiling for
    at least half the seeds). It is a necessary condition for a static jammed state on those
    contacts, not a sufficient one (force balance is not rigidity).
(d) fabric anisotropy (fabric: from the eigenvalues of the contact fabric tensor) of the
    frictionless steady states (SS), of the final states at mu_c where they are jammed (SJ), and
    of isotropic frictional jammed packings (ISO, dem-compress: rule iso) at their phi_J per mu.
The tables behind it: results/fig4.csv (one row per phi, damping, mu), results/fig4_iso.csv
(the ISO packings: phi_J and anisotropy per mu, over the seeds) and results/fig4_solvent.csv
(the solvent curve per phi; only a header without dem.solvent) and results/fig4_balance.csv (one
row per steady state and per DEM final state: force-balance's verdict and mu_min bracket beside
the DEM verdict; the check: every DEM run called jammed must leave a final state that balances
at its own mu, mu_min <= mu; only a header without force_balance)."""
import collections
import csv
import json

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file
P = snakemake.params


# The verdict that counts a run as jammed (dem.verdict, named in every panel title and table):
#   clock:  dem-friction's own: over the last tenth of the run the mean contact shear stress keeps
#           >= 0.1 of its initial value (with its sign) and the mean Z >= 0.5 Z0 (lib/dem.hpp, Verdict)
#           (how long the run is watched enters: docs/fidelity.md, "The verdict against
#           observation time");
#   static: the final state's contacts carry a balanced network with |f_t| <= mu f_n at the run's
#           mu (force-balance, rules/balance.smk): a property of the state alone. Undecided
#           (between the inscribed and the circumscribed cone) counts as not jammed and is
#           tallied. A run without a balance file (the solvent runs) keeps the clock verdict.
RULE = getattr(P, "verdict", "clock")
RULE_TEXT = {"clock": "jammed: over the last tenth, stress $\\geq 0.1\\,\\sigma_0$ and $Z \\geq 0.5\\,Z_0$ (dem-friction)",
             "static": "jammed: the final contacts balance with $|f_t| \\leq \\mu f_n$ (force-balance)"}
static_of = {}
for path in getattr(snakemake.input, "balance_dem", []):
    static_of[path.split("results/balance/", 1)[1]] = sjio.State(path).record("force-balance")["result"]["frame"]["verdict"]
if RULE == "static" and not static_of:
    raise ValueError("dem.verdict static: no force-balance verdicts of the DEM final states (the config needs force_balance)")
Run = collections.namedtuple("Run", "jammed obs clock static")


def read(path):
    s = sjio.State(path)
    obs = {k: s.series(k)[1:] for k in ["contact_number", "surviving_contacts", "shear_stress_contact"]}
    clock = s.record("dem-friction")["result"]["work"]["verdict"] == "jammed"
    static = static_of.get(path.split("results/", 1)[1])
    return Run(static == "feasible" if RULE == "static" and static is not None else clock, obs, clock, static)


runs = {}
for phi in P.phis:
    for mu in P.mus:
        for z in P.dampings:
            # each run's (phi, mu, damping) from its path, not its position in the list
            runs[(phi, mu, z)] = [read(p) for p in sjio.select(snakemake.input.dem, phi=phi, mu=mu, damping=z)]

SUMMARY_COLUMNS = ["seeds", "verdict", "jammed_fraction", "jammed_lo", "jammed_hi", "jammed_clock",
                   "jammed_static", "undecided_static", "z_initial", "z_final", "stress_initial",
                   "stress_final", "surviving_final"]


def summary(rs):
    """The seed averages of a set of runs (read()'s Runs) for the tables: the fraction jammed by
    the rule in use with its Wilson interval (one standard error), and the counts by each rule."""
    zc = [r.obs["contact_number"][1] for r in rs]
    st = [r.obs["shear_stress_contact"][1] for r in rs]
    k = sum(r.jammed for r in rs)
    lo, hi = sjio.wilson(k, len(rs))
    has_static = any(r.static is not None for r in rs)
    return {"seeds": len(rs), "verdict": RULE if has_static or RULE == "clock" else "clock",
            "jammed_fraction": "%.4g" % (k / len(rs)), "jammed_lo": "%.4g" % lo, "jammed_hi": "%.4g" % hi,
            "jammed_clock": sum(r.clock for r in rs),
            "jammed_static": sum(r.static == "feasible" for r in rs) if has_static else "",
            "undecided_static": sum(r.static == "undecided" for r in rs) if has_static else "",
            "z_initial": np.mean([c[0] for c in zc]), "z_final": np.mean([c[-1] for c in zc]),
            "stress_initial": np.mean([s[0] for s in st]), "stress_final": np.mean([s[-1] for s in st]),
            "surviving_final": np.mean([r.obs["surviving_contacts"][1][-1] for r in rs])}


rows = [dict({"phi": phi, "damping": z, "mu": mu}, **summary(rs)) for (phi, mu, z), rs in runs.items()]
with open(snakemake.output.csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)


def threshold(phi, z):
    """Smallest mu of the list with at least half the seeds jammed (None: none)."""
    for mu in sorted(P.mus, key=float):
        rs = runs[(phi, mu, z)]
        if sum(r.jammed for r in rs) >= 0.5 * len(rs):
            return mu
    return None


fig, ax = plt.subplots(1, 4, figsize=(17, 4))
phis = [float(p) for p in P.phis]
top = max(float(m) for m in P.mus)
for k, z in enumerate(P.dampings):
    th = [threshold(p, z) for p in P.phis]
    x = [f for f, t in zip(phis, th) if t is not None]
    y = [float(t) for t in th if t is not None]
    line, = ax[0].plot(x, y, "o-", label=r"$\zeta_n = %s$" % z)
    none = [f for f, t in zip(phis, th) if t is None]   # offset per damping so none hides another
    ax[0].plot(none, [2 * top * 1.25 ** k] * len(none), "^", mfc="none", color=line.get_color())
# Force balance from geometry (force-balance --find-mu on the steady states and the DEM final states).
def balance(path):
    fr = sjio.State(path).record("force-balance")["result"]["frame"]
    return fr["verdict"], fr["circumscribed"]["lo"], fr["inscribed"]["hi"], fr["lp_contacts"]


balance_rows = []
for path in getattr(snakemake.input, "balance_ss", []):
    q = sjio.path_parameters(path)
    v, lo, hi, c = balance(path)
    balance_rows.append({"state": "steady", "phi": P.phis[[float(x) for x in P.phis].index(q["phi"])], "mu": "0",
                         "damping": "", "seed": q["seed"], "dem_verdict": "", "balance_verdict": v,
                         "mu_min_lo": lo, "mu_min_hi": hi, "lp_contacts": c, "balances_at_mu": ""})
dem_verdict = {}
for path in snakemake.input.dem:
    dem_verdict[path.split("results/", 1)[1]] = sjio.State(path).record("dem-friction")["result"]["work"]["verdict"]
for path in getattr(snakemake.input, "balance_dem", []):
    q = sjio.path_parameters(path)
    v, lo, hi, c = balance(path)
    # one test at the run's mu (rules/balance.smk): feasible, infeasible or undecided (between
    # the inscribed and the circumscribed polygon: friction mobilised to about mu itself)
    at_mu = {"feasible": "yes", "infeasible": "no"}.get(v, "undecided")
    balance_rows.append({"state": "dem_final", "phi": "%s" % path.split("phi~")[1].split("/")[0],
                         "mu": path.split("mu~")[1].split("/")[0], "damping": path.split("damping~")[1].split("/")[0],
                         "seed": q["seed"], "dem_verdict": dem_verdict[path.split("results/balance/", 1)[1]],
                         "balance_verdict": v, "mu_min_lo": lo, "mu_min_hi": hi, "lp_contacts": c,
                         "balances_at_mu": at_mu})
with open(snakemake.output.balance_csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=["state", "phi", "mu", "damping", "seed", "dem_verdict", "balance_verdict",
                                      "mu_min_lo", "mu_min_hi", "lp_contacts", "balances_at_mu"])
    w.writeheader()
    w.writerows(balance_rows)
steady = [r for r in balance_rows if r["state"] == "steady"]
if steady:
    ceiling = 2 * top * 1.25 ** len(P.dampings)
    for phi, f in zip(P.phis, phis):
        rs = [r for r in steady if r["phi"] == phi]
        ok = [r for r in rs if r["balance_verdict"] == "feasible"]
        label = "force balance of the SS contacts (geometry)" if phi == P.phis[0] else None
        if len(ok) * 2 >= len(rs) and ok:
            lo, hi = min(r["mu_min_lo"] for r in ok), max(r["mu_min_hi"] for r in ok)
            ax[0].plot([f, f], [lo, hi], "k-", lw=3, alpha=0.4)
            ax[0].plot([f], [float(np.median([r["mu_min_hi"] for r in ok]))], "kD", ms=5, label=label)
        else:
            ax[0].plot([f], [ceiling], "kD", mfc="none", ms=5, label=label)
balance_note = ""
if balance_rows:
    final = [r for r in balance_rows if r["state"] == "dem_final"]
    jammed = [r for r in final if r["dem_verdict"] == "jammed"]
    loose = [r for r in final if r["dem_verdict"] != "jammed"]
    balance_note = ("\nDEM final states that balance at their own $\\mu$: jammed %d of %d, unjammed %d of %d"
                    % (sum(r["balances_at_mu"] == "yes" for r in jammed), len(jammed),
                       sum(r["balances_at_mu"] == "yes" for r in loose), len(loose)))
ax[0].axhline(top, color="0.7", lw=0.5, ls=":")
ax[0].set_yscale("log")
ax[0].set_ylim(min(float(m) for m in P.mus) / 3, 4 * top * 1.25 ** len(P.dampings))
ax[0].set_xlabel(r"$\phi$"), ax[0].set_ylabel(r"$\mu_c$")
ax[0].set_title(r"(a) threshold $\mu$ (open: unjammed at every $\mu \leq %g$)" % top + "\n" + RULE_TEXT[RULE]
                + balance_note, fontsize=8)
ax[0].legend(frameon=False, fontsize=7, loc="center left")

z0 = P.dampings[0]
for phi in P.phis:
    mu = threshold(phi, z0) or max(P.mus, key=float)
    rs = runs[(phi, mu, z0)]
    t = rs[0].obs["surviving_contacts"][0]
    s = np.mean([r.obs["surviving_contacts"][1] for r in rs], axis=0)
    ax[1].plot(t, s, label=r"$\phi = %s$, $\mu = %s$" % (phi, mu))
ax[1].set_xscale("symlog", linthresh=1)
ax[1].set_xlabel(r"time (units $m = \sigma = 1$, $k_n = 2$)"), ax[1].set_ylabel("surviving fraction of initial contacts")
ax[1].set_title(r"(b) $\zeta_n = %s$" % z0, fontsize=9)
ax[1].legend(frameon=False, fontsize=7)

for z in P.dampings:
    zi, zf = [], []
    for phi in P.phis:
        mu = threshold(phi, z) or max(P.mus, key=float)
        r = [x for x in rows if x["phi"] == phi and x["damping"] == z and x["mu"] == mu][0]
        zi.append(r["z_initial"]), zf.append(r["z_final"])
    line, = ax[2].plot(phis, zf, "o-", label=r"final, $\zeta_n = %s$" % z)
ax[2].plot(phis, zi, "ks--", mfc="none", label="initial")
# The solvent curve: its own initial states (refined with a tiny step), so its own initial Z.
solvent_rows = []
if P.solvent:
    sv = P.solvent
    for phi in P.phis:
        rs = [read(p) for p in snakemake.input.solvent if "/phi~%s/" % phi in p]
        solvent_rows.append(dict({"phi": phi, "dgamma": sv["dgamma"], "mu": sv["mu"], "zeta_n": sv["zeta_n"],
                                  "eta": sv["eta"]}, **summary(rs)))
    line, = ax[2].plot(phis, [r["z_final"] for r in solvent_rows], "D-",
                       label=r"final, $\zeta_n = %s$, $\eta = %s$ ($d\gamma = %s$, $\mu = %s$)"
                       % (sv["zeta_n"], sv["eta"], sv["dgamma"], sv["mu"]))
    ax[2].plot(phis, [r["z_initial"] for r in solvent_rows], "D:", mfc="none", color=line.get_color(),
               label=r"initial, $d\gamma = %s$" % sv["dgamma"])
with open(snakemake.output.solvent_csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=["phi", "dgamma", "mu", "zeta_n", "eta"] + SUMMARY_COLUMNS)
    w.writeheader()
    w.writerows(solvent_rows)
ax[2].set_xlabel(r"$\phi$"), ax[2].set_ylabel(r"$Z$")
ax[2].set_title(r"(c) $Z$ at $\mu_c$ (or the largest $\mu$)", fontsize=9)
ax[2].legend(frameon=False, fontsize=7)
def anisotropy(path):
    a = json.load(open(path))["mean"]["anisotropy"]
    return a["mean"], a["stderr"] or 0.0


ss = [anisotropy(sjio.select(snakemake.input.ss_fabric, phi=phi)[0]) for phi in P.phis]
ax[3].errorbar(phis, [a for a, _ in ss], [e for _, e in ss], fmt="ks-", mfc="none", capsize=2, label="SS (frictionless)")
sj = {(phi, mu, z): sjio.select(snakemake.input.sj_fabric, phi=phi, mu=mu, damping=z)[0]
      for phi in P.phis for mu in P.mus for z in P.dampings}
for z in P.dampings:
    x, y, e = [], [], []
    for f, phi in zip(phis, P.phis):
        mu = threshold(phi, z)
        if mu is not None:
            a, s = anisotropy(sj[(phi, mu, z)])
            x.append(f), y.append(a), e.append(s)
    ax[3].errorbar(x, y, e, fmt="o", capsize=2, label=r"SJ, $\zeta_n = %s$" % z)
# ISO: isotropic frictional jammed packings (dem-compress), one point per mu at its phi_J,
# mean and standard error over the seeds.
iso, iso_rows = {}, []
for path in snakemake.input.iso_fabric:
    d = json.load(open(path))["mean"]
    mu = sjio.path_parameters(path)["mu"]
    iso.setdefault(mu, []).append((d["phi"]["mean"], d["anisotropy"]["mean"]))
for mu in sorted(iso, key=float):
    v = np.array(iso[mu])
    err = v.std(axis=0, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else np.zeros(2)
    ax[3].errorbar([v[:, 0].mean()], [v[:, 1].mean()], [err[1]], [err[0]], fmt="^", capsize=2,
                   label=r"ISO, $\mu = %g$" % mu)
    iso_rows.append({"mu": "%g" % mu, "phi_j": v[:, 0].mean(), "phi_j_err": err[0], "anisotropy": v[:, 1].mean(),
                     "anisotropy_err": err[1], "seeds": len(v)})
if iso_rows:  # (a) beside the thresholds: the isotropic frictional jamming line phi_J(mu) (Silbert's comparison)
    ax[0].plot([r["phi_j"] for r in iso_rows], [float(r["mu"]) for r in iso_rows], "k^--", ms=4, lw=0.8,
               label=r"ISO $\phi_J(\mu)$ (dem-compress)")
    ax[0].legend(frameon=False, fontsize=7, loc="center left")
with open(snakemake.output.iso_csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=["mu", "phi_j", "phi_j_err", "anisotropy", "anisotropy_err", "seeds"])
    w.writeheader()
    w.writerows(iso_rows)
ax[3].set_xlabel(r"$\phi$"), ax[3].set_ylabel("fabric anisotropy")
ax[3].set_title("(d) steady (SS), shear-jammed (SJ), isotropic frictional (ISO)", fontsize=9)
ax[3].legend(frameon=False, fontsize=7)
model = sjio.State(snakemake.input.dem[0]).record("dem-friction")["result"]["work"].get("model", {})
fig.suptitle("Frictional DEM of sheared steady states, N = %s, %d seeds per point; normal force %s, sliding rule %s; "
             "verdict: %s" % (P.n, P.seeds, model.get("normal_force", "?"), model.get("sliding", "?"), RULE), fontsize=10)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
