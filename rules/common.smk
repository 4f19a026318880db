# Shared helpers: the parameter grid (a Paramspace table) and tool paths.
import os
import re

import pandas as pd
from snakemake.utils import Paramspace

# Every rule's shell finds the tools of this checkout first: bin/ (built by make) leads PATH
# (Snakefile: shell.prefix), so a job on a cluster node runs the same binaries as a local one.

# Wildcards never span a directory or swallow a suffix: "phi0.58/gamma0.1" is not a phi.
wildcard_constraints:
    n=r"[0-9]+",
    seed=r"[0-9]+",
    phi=r"0\.[0-9]+",
    gamma=r"[0-9]+(\.[0-9]+)?",
    rate=r"[0-9.e-]+",
    dg=r"[0-9.]+e-?[0-9]+",
    dgamma=r"[0-9.]+e-?[0-9]+",
    mu=r"[0-9.e+-]+",
    damping=r"[0-9.e+-]+",

# One spelling per number in paths, so "5e-05" and "5.0e-5" are one grid point, not two.
def fmt_phi(phi):
    """Densities as written in paths: at least two decimals ("0.50", "0.61", "0.627")."""
    s = ("%.6f" % float(phi)).rstrip("0")
    return s.ljust(4, "0")

def fmt_step(x):
    """Strain steps: shortest mantissa, plain exponent ("5e-5", "2.5e-5", "1e-12")."""
    m, e = ("%.12e" % float(x)).split("e")
    return "%se%d" % (m.rstrip("0").rstrip("."), int(e))

def fmt_coef(x):
    """Friction and damping coefficients ("0", "0.5", "100")."""
    return "%g" % float(x)


PHIS = [fmt_phi(p) for p in config["initial_states"]["phi"]]
SEEDS = list(range(1, config["initial_states"]["seeds"] + 1))
N = config["initial_states"]["n"]
SHEAR_PHIS = [fmt_phi(p) for p in config["shear"]["phi"]]
if not set(SHEAR_PHIS) <= set(PHIS):
    raise ValueError("config: shear.phi %s must be a subset of initial_states.phi %s" % (SHEAR_PHIS, PHIS))
TOL = config["analysis"]["tol"]

# Route of the initial states (Methods): MC compression of the fluid up to ls_above, LS
# jamming of a fluid at LS_FROM then decompression (gen-hs --from) above it.
LS_ABOVE = float(config["initial_states"]["ls_above"])  # its default: config/schema.yaml (validate fills it in)
LS_FROM = "0.45"
MC_PHIS = [p for p in PHIS if float(p) <= LS_ABOVE]
LS_PHIS = [p for p in PHIS if float(p) > LS_ABOVE]

# Fig. 3c: LS jamming of the sheared states at several compression rates.
JAM_RATES = [str(r) for r in config.get("jamming", {}).get("rates", [])]

# Fig. 1: snapshots along the strain at one density (strain 0 is the initial state itself).
FIG1 = config.get("figure1")
if FIG1:
    FIG1_PHI = fmt_phi(FIG1["phi"])
    FIG1_STRAINS = [str(g) for g in FIG1["strains"]]
    if FIG1_PHI not in PHIS:
        raise ValueError("config: figure1.phi %s must be one of initial_states.phi %s" % (FIG1_PHI, PHIS))
    for g in FIG1_STRAINS:
        k = float(g) / FIG1["snapshot_every"]
        if abs(k - round(k)) > 1e-6:
            raise ValueError("config: figure1.strains: %s is not a multiple of snapshot_every %s" % (g, FIG1["snapshot_every"]))

def strain_frame_index(gamma):
    """Frame of the strain series holding strain gamma (the series stores snapshot_every, 2x, ...)."""
    return int(round(float(gamma) / FIG1["snapshot_every"])) - 1

# SI Fig. 2: refinement of the steady states with smaller strain steps.
REFINE = config.get("refine")
if REFINE:
    REFINE_PHIS = [fmt_phi(p) for p in REFINE["phi"]]
    REFINE_STEPS = {fmt_step(s["dgamma"]): s for s in REFINE["steps"]}
    if not set(REFINE_PHIS) <= set(SHEAR_PHIS):
        raise ValueError("config: refine.phi %s must be a subset of shear.phi %s" % (REFINE_PHIS, SHEAR_PHIS))
else:
    REFINE_PHIS, REFINE_STEPS = [], {}
# Strain steps the refinement knows (SI Fig. 2's, and the one of Fig. 3b: one d_gamma, one recipe).
AQS_STEPS = dict(REFINE_STEPS)

# Fig. 3d and SI Fig. 6: percolation at several system sizes (same shear recipe and seeds; the
# rules are generic in {n}). Table I and the other figures stay at initial_states.n only.
PERC = config.get("percolation") or {}
PERC_SIZES = [int(s) for s in PERC.get("sizes", [N])]
PERC_PHIS = [fmt_phi(p) for p in PERC.get("phi", SHEAR_PHIS)]

# Fig. 3b: contact forces of steady states refined with a small strain step (forces.dgamma),
# then the paper's contact definition (aqs-shear --strain 0 --contacts TOL), under each of
# forces.protocols: relaxed (minimised after the scaling) and rescaled (the scaled state as it is).
# With force_balance also "balanced": the networks force-balance finds on the refined states
# (rules/balance.smk), at the least mu that balances them.
FORCES = config.get("forces")
BALANCE = config.get("force_balance")
if FORCES:
    FORCES_PHIS = [fmt_phi(p) for p in FORCES["phi"]]
    FORCES_PROTOCOLS = FORCES.get("protocols", ["relaxed", "rescaled"] + (
        ["balanced"] if BALANCE and BALANCE.get("steady_states", True) else []))
    FORCES_UNDER = {"relaxed": "results/forces", "rescaled": "results/forces_rescaled",
                    "balanced": "results/balance/refine"}
    if "balanced" in FORCES_PROTOCOLS and not BALANCE:
        raise ValueError("config: forces.protocols has 'balanced', which needs a force_balance section")
    FORCES_DG = fmt_step(FORCES["dgamma"])
    if not set(FORCES_PHIS) <= set(SHEAR_PHIS):
        raise ValueError("config: forces.phi %s must be a subset of shear.phi %s" % (FORCES_PHIS, SHEAR_PHIS))
    _fs = {"dgamma": FORCES_DG, "strain": FORCES["strain"], "ftol": FORCES["ftol"]}
    if FORCES_DG in AQS_STEPS and (AQS_STEPS[FORCES_DG]["strain"], AQS_STEPS[FORCES_DG]["ftol"]) != (_fs["strain"], _fs["ftol"]):
        raise ValueError("config: forces.dgamma %s is also a refine step, with another strain or ftol (%s against %s)"
                         % (FORCES_DG, AQS_STEPS[FORCES_DG], _fs))
    AQS_STEPS[FORCES_DG] = _fs

# The steady-state grid: one row per sheared state, over system size, density, strain step,
# friction coefficient, damping and seed (a snakemake.utils.Paramspace). Its rows are
#   - Table I and the figures: initial_states.n x shear.phi at shear.dgamma,
#   - Fig. 3d / SI Fig. 6: percolation.sizes x percolation.phi at shear.dgamma,
#   - any extra points of the TSV table `points` (columns n, phi, dgamma, seeds, and mu,
#     damping), each over seeds 1..seeds; their analyses are in results/grid.csv,
#   - Fig. 4 / SI Figs. 3-5 (config `dem`): initial_states.n x dem.phi x dem.mu x dem.damping
#     at shear.dgamma over the first dem.seeds seeds,
# all with the shear recipe of `shear` (strain, ftol, snapshots). mu = damping = 0 is the
# frictionless quasistatic limit (rule shear, aqs-shear); a row with mu > 0 is that steady
# state under friction mu and normal damping zeta_n = damping (rule dem, dem-friction).
# A steady state is results/shear/n~256/phi~0.58/dgamma~5e-5/mu~0/damping~0/seed~1.h5md; what
# is made from it (LS jamming, refinement, contact forces) hangs below that path, and the
# per-point analyses over seeds are results/analysis/n~.../damping~0/<analysis>.
GRID_KEYS = ["n", "phi", "dgamma", "mu", "damping"]
DGAMMA = fmt_step(config["shear"]["dgamma"])

def _grid_rows(ns, phis, dgamma, seeds, mu=0, damping=0):
    return [dict(n=str(int(n)), phi=fmt_phi(p), dgamma=fmt_step(dgamma), mu=fmt_coef(mu),
                 damping=fmt_coef(damping), seed=str(s)) for n in ns for p in phis for s in seeds]

def _points_table(path):
    """Extra grid points from a TSV table; a bad row is a one-line error naming the file."""
    try:
        t = pd.read_csv(path, sep="\t", dtype=str, comment="#").fillna("0")
    except (OSError, ValueError) as e:
        raise ValueError("config points: %s: %s" % (path, e))
    missing = {"n", "phi", "dgamma", "seeds"} - set(t.columns)
    if missing:
        raise ValueError("config points: %s: missing columns %s" % (path, sorted(missing)))
    rows = []
    for i, r in enumerate(t.to_dict("records"), start=1):
        try:
            n, phi, dg, k = int(r["n"]), float(r["phi"]), float(r["dgamma"]), int(r["seeds"])
            mu, damping = float(r.get("mu", 0)), float(r.get("damping", 0))
        except ValueError as e:
            raise ValueError("config points: %s row %d: %s" % (path, i, e))
        if n < 1 or k < 1 or not 0 < phi < 0.74048 or not 0 < dg <= 0.1:
            raise ValueError("config points: %s row %d: need n >= 1, seeds >= 1, 0 < phi < 0.7405, 0 < dgamma <= 0.1" % (path, i))
        if mu < 0 or damping < 0 or (mu == 0 and damping != 0):
            raise ValueError("config points: %s row %d: mu = %g, damping = %g: need mu = damping = 0 (AQS) or "
                             "mu > 0, damping >= 0 (DEM)" % (path, i, mu, damping))
        rows += _grid_rows([n], [phi], dg, range(1, k + 1), mu, damping)
    return rows

_rows = _grid_rows([N], SHEAR_PHIS, DGAMMA, SEEDS) + _grid_rows(PERC_SIZES, PERC_PHIS, DGAMMA, SEEDS)
# Continued steady states (shear.continued): the main steady state at N, phi, seed continued
# with a smaller strain step for a short strain (rule shear_continue), e.g. the d_gamma = 1e-5
# states from which the paper's Fig. 4 starts. They are grid rows like any other (their own
# dgamma), so the per-point analyses, results/grid.csv and the DEM stage take them as well.
CONTINUED = {}
for _c in config["shear"].get("continued", []):
    _dg = fmt_step(_c["dgamma"])
    if _dg == DGAMMA:
        raise ValueError("config: shear.continued dgamma %s is shear.dgamma itself" % _dg)
    _phis = [fmt_phi(p) for p in _c.get("phi", SHEAR_PHIS)]
    if not set(_phis) <= set(SHEAR_PHIS):
        raise ValueError("config: shear.continued %s: phi %s must be a subset of shear.phi %s" % (_dg, _phis, SHEAR_PHIS))
    CONTINUED[_dg] = dict(_c, dgamma=_dg, phi=_phis)
    _rows += _grid_rows([N], _phis, _dg, SEEDS)
# Fig. 3d at a continued step as well (percolation.continued: dgamma, phi): every percolation
# size's states continued like the main ones, so that the N curves can cross at that step too.
PERC_CONT = PERC.get("continued")
if PERC_CONT:
    PERC_CONT_DG = fmt_step(PERC_CONT["dgamma"])
    PERC_CONT_PHIS = [fmt_phi(p) for p in PERC_CONT["phi"]]
    if PERC_CONT_DG not in CONTINUED:
        raise ValueError("config: percolation.continued dgamma %s is not a shear.continued step %s"
                         % (PERC_CONT_DG, sorted(CONTINUED)))
    if not set(PERC_CONT_PHIS) <= set(PERC_PHIS):
        raise ValueError("config: percolation.continued phi %s must be a subset of percolation.phi %s"
                         % (PERC_CONT_PHIS, PERC_PHIS))
    _rows += _grid_rows(PERC_SIZES, PERC_CONT_PHIS, PERC_CONT_DG, SEEDS)
else:
    PERC_CONT_DG, PERC_CONT_PHIS = None, []
# Fig. 4, SI Figs. 3-5: the frictional DEM rows, from the main grid's steady states.
DEM = config.get("dem")
if DEM:
    DEM_PHIS = [fmt_phi(p) for p in DEM["phi"]]
    DEM_MUS = [fmt_coef(m) for m in DEM["mu"]]
    DEM_DAMPINGS = [fmt_coef(z) for z in DEM["damping"]]
    DEM_SEEDS = SEEDS[:DEM.get("seeds", len(SEEDS))]
    # The frictionless steady states the DEM starts from: shear.dgamma, or a continued step.
    DEM_DGAMMA = fmt_step(DEM.get("dgamma", DGAMMA))
    _dem_from = SHEAR_PHIS if DEM_DGAMMA == DGAMMA else CONTINUED.get(DEM_DGAMMA, {}).get("phi", [])
    if not _dem_from:
        raise ValueError("config: dem.dgamma %s is neither shear.dgamma %s nor a shear.continued step %s"
                         % (DEM_DGAMMA, DGAMMA, sorted(CONTINUED)))
    if not set(DEM_PHIS) <= set(_dem_from):
        raise ValueError("config: dem.phi %s must be densities with steady states at d_gamma = %s %s"
                         % (DEM_PHIS, DEM_DGAMMA, _dem_from))
    for m in DEM["mu"]:
        if not float(m) > 0:
            raise ValueError("config: dem.mu: %s is not > 0 (mu = 0 is the frictionless AQS state itself)" % m)
    for m in DEM["mu"]:
        for z in DEM["damping"]:
            _rows += _grid_rows([N], DEM_PHIS, DEM_DGAMMA, DEM_SEEDS, m, z)
else:
    DEM_PHIS, DEM_MUS, DEM_DAMPINGS, DEM_SEEDS, DEM_DGAMMA = [], [], [], [], DGAMMA
# Fig. 4's verdict (dem.verdict): clock, dem-friction's stress-and-Z rule over the last tenth of
# the run, or static, force-balance's test of the final state at the run's mu (docs/fidelity.md,
# "A verdict that does not depend on T"); static needs the force_balance section.
DEM_VERDICT = (DEM or {}).get("verdict", "clock")
if DEM_VERDICT == "static" and not BALANCE:
    raise ValueError("config: dem.verdict static tests each DEM final state with force-balance: the config needs a force_balance section")
# Fig. 3b's "dem" reading (issue 28, experiment 2): the normal forces the DEM runs at
# (forces.dem.mu, forces.dem.damping) end with, at the densities of forces.phi that dem.phi
# also has; only the runs dem-friction judges jammed are pooled (an unjammed final state holds
# collisions, not a network). The runs are Fig. 4's own: nothing extra is computed.
FORCES_DEM = (FORCES or {}).get("dem")
if FORCES and "protocols" not in FORCES and FORCES_DEM:
    FORCES_PROTOCOLS = FORCES_PROTOCOLS + ["dem"]
if FORCES and "dem" in FORCES_PROTOCOLS:
    if not (FORCES_DEM and DEM):
        raise ValueError("config: forces.protocols has 'dem', which needs forces.dem {mu, damping} and a dem section")
    FORCES_DEM_POINT = (fmt_coef(FORCES_DEM["mu"]), fmt_coef(FORCES_DEM["damping"]))
    if FORCES_DEM_POINT[0] not in DEM_MUS or FORCES_DEM_POINT[1] not in DEM_DAMPINGS:
        raise ValueError("config: forces.dem (mu %s, damping %s) must be a point of dem.mu %s x dem.damping %s"
                         % (FORCES_DEM_POINT + (DEM_MUS, DEM_DAMPINGS)))
    FORCES_DEM_PHIS = [p for p in FORCES_PHIS if p in DEM_PHIS]
else:
    FORCES_DEM_POINT, FORCES_DEM_PHIS = None, []
# Fig. 4 (d) ISO: isotropic frictional jammed packings grown from a fluid (dem.iso; rule iso).
ISO = (DEM or {}).get("iso")
ISO_PHI = fmt_phi(ISO["phi"]) if ISO else ""
ISO_MUS = [fmt_coef(m) for m in ISO["mu"]] if ISO else []
ISO_SEEDS = list(range(1, ISO["seeds"] + 1)) if ISO else []

# Fig. 4 (c), the curve "zeta_n = 3, eta = 3": steady states refined with a tiny strain step
# (the caption's 1e-12; a refine.steps dgamma here), then the DEM run with solvent drag eta at a
# mu well above threshold (dem.solvent; rule dem_solvent), at every dem.phi and dem seed.
SOLVENT = (DEM or {}).get("solvent")
if SOLVENT:
    SOLVENT = dict(SOLVENT, dgamma=fmt_step(SOLVENT["dgamma"]), mu=fmt_coef(SOLVENT["mu"]),
                   zeta_n=fmt_coef(SOLVENT["zeta_n"]), eta=fmt_coef(SOLVENT["eta"]))
    if SOLVENT["dgamma"] not in AQS_STEPS:
        raise ValueError("config: dem.solvent.dgamma %s must be one of the refine steps %s"
                         % (SOLVENT["dgamma"], sorted(AQS_STEPS)))

def solvent_states():
    """The DEM runs of dem.solvent, one per dem.phi and dem seed (none without dem.solvent)."""
    if not SOLVENT:
        return []
    return ["results/dem_solvent/n~%s/phi~%s/dg~%s/mu~%s/zeta~%s/eta~%s/seed~%s.h5md"
            % (N, p, SOLVENT["dgamma"], SOLVENT["mu"], SOLVENT["zeta_n"], SOLVENT["eta"], s)
            for p in DEM_PHIS for s in DEM_SEEDS]

def iso_states(kind="h5"):
    """The ISO packings at initial_states.n (kind h5) or their fabric analyses (kind fabric)."""
    pattern = "results/iso/n~%s/mu~%s/seed~%s.h5md" if kind == "h5" else "results/analysis/iso/n~%s/mu~%s/seed~%s/fabric.json"
    return [pattern % (N, m, s) for m in ISO_MUS for s in ISO_SEEDS]
POINTS_TABLE = config.get("points")
if POINTS_TABLE:
    # A row at a point of the main grid may not change its seeds: Table I and the figures
    # would then average over different seed sets. Raise initial_states.seeds instead.
    _main = {tuple(r[k] for k in GRID_KEYS) for r in _rows}
    for r in _points_table(POINTS_TABLE):
        if tuple(r[k] for k in GRID_KEYS) in _main:
            if int(r["seed"]) > len(SEEDS):
                raise ValueError("config points: %s: n = %s, phi = %s, dgamma = %s is a point of the main grid; "
                                 "its seeds come from initial_states.seeds (%d), not the table"
                                 % (POINTS_TABLE, r["n"], r["phi"], r["dgamma"], len(SEEDS)))
            continue
        _rows.append(r)
GRID = Paramspace(pd.DataFrame(_rows, columns=GRID_KEYS + ["seed"]).drop_duplicates().reset_index(drop=True),
                  filename_params=["seed"])
POINTS = Paramspace(GRID.dataframe[GRID_KEYS].drop_duplicates().reset_index(drop=True))
STATE = GRID.wildcard_pattern    # n~{n}/phi~{phi}/dgamma~{dgamma}/mu~{mu}/damping~{damping}/seed~{seed}
POINT = POINTS.wildcard_pattern  # n~{n}/phi~{phi}/dgamma~{dgamma}/mu~{mu}/damping~{damping}

# Only the grid's own spellings match: "dgamma~5.0e-5" or "dg~5e-07" is no job (Snakemake
# says it has no rule for that file) rather than a duplicate run of the same state.
wildcard_constraints:
    dgamma="|".join(sorted(set(GRID.dataframe.dgamma))).replace(".", r"\."),
    dg="|".join(sorted(AQS_STEPS)).replace(".", r"\.") or "none",

def point_of(n, phi, dgamma=DGAMMA, mu=0, damping=0):
    """The grid point's directory, e.g. n~256/phi~0.58/dgamma~5e-5/mu~0/damping~0."""
    return POINT.format(n=n, phi=fmt_phi(phi), dgamma=fmt_step(dgamma), mu=fmt_coef(mu), damping=fmt_coef(damping))

def point_seeds(wc):
    """The seeds of the grid at the point named by wildcards wc."""
    d = GRID.dataframe
    sel = (d.n == wc.n) & (d.phi == wc.phi) & (d.dgamma == wc.dgamma) & (d.mu == wc.mu) & (d.damping == wc.damping)
    if not sel.any():
        raise ValueError("%s is not a point of the grid (rules/common.smk GRID; spell it as point_of does, "
                         "e.g. %s)" % (POINT.format(**dict(wc.items())), point_of(N, SHEAR_PHIS[0])))
    return list(d[sel].seed)

def steady_states(wc):
    """Every seed's sheared state at one grid point: the inputs of the per-point analyses."""
    return ["results/shear/%s/seed~%s.h5md" % (POINT.format(**dict(wc.items())), s) for s in point_seeds(wc)]

def per_phi(name):
    """One analysis file per shear.phi at the main point (initial_states.n, shear.dgamma)."""
    return ["results/analysis/%s/%s" % (point_of(N, p), name) for p in SHEAR_PHIS]

def per_size_phi(name, dgamma=None):
    """Every (N in percolation.sizes, phi in percolation.phi), N outer (the order of the params);
    with dgamma, the continued states of percolation.continued instead."""
    if dgamma is None:
        return ["results/analysis/%s/%s" % (point_of(n, p), name) for n in PERC_SIZES for p in PERC_PHIS]
    return ["results/analysis/%s/%s" % (point_of(n, p, dgamma), name) for n in PERC_SIZES for p in PERC_CONT_PHIS]

def state_of(n, phi, seed, under="results/shear", leaf=None):
    """A steady state at the main strain step, or what hangs below it (leaf, e.g. "rate~0.1")."""
    parts = [under, point_of(n, phi), "seed~%s" % seed] + ([leaf] if leaf else [])
    return "%s.h5md" % os.path.join(*parts)

def aqs_minutes(n, phi, steps):
    """SLURM runtime (minutes) of an AQS run: 8 ms per step at N = 2000, phi <= 0.58 (bench/RESULTS.md:
    5 ms idle; benchmarks/shear under load), ~N^1.1, x2 at 0.59, x4 above 0.60 (the default study's
    benchmarks: phi = 0.61 costs 4x phi = 0.58 per step), x6 above 0.62 (the reference run at
    0.627: 48 ms of CPU per step at N = 2000, 1,150 evaluations), and a safety factor of 3."""
    p = float(phi)
    dens = 6.0 if p > 0.62 else 4.0 if p > 0.60 else 2.0 if p > 0.58 else 1.0
    return max(10, int(3 * steps * 8e-3 * (int(n) / 2000) ** 1.1 * dens / 60))

# freevol's accuracy bound for the figures: its error measures (the s_f = -dv_f/dsigma check
# and the change of v_f under a translation) reach 1e-3 .. 1e-2 on jammed packings at
# pressure 1e12 (cell vertices rounded at 1e-16 of the box; issue 12), harmless for P(v_f)
# over ten decades, so the workflow accepts up to 0.1; every file records the measures.
FREEVOL_MAX_ERROR = 0.1

# Functions of the rule files, kept here so that rule files hold rules only (snakemake --lint).

# --- Initial states (rules/initial_states.smk): the route by density

def initial_route_input(wc):
    return ["results/jammed/n~{n}/seed~{seed}.h5md".format(n=wc.n, seed=wc.seed)] if float(wc.phi) > LS_ABOVE else []

def initial_route_command(wc, input):
    if float(wc.phi) > LS_ABOVE:
        return "gen-hs --from %s --phi %s" % (input[0], wc.phi)
    c = config["initial_states"]
    return "gen-hs -n %s --phi %s --seed %s --equil-sweeps %s --sweeps %s" % (
        wc.n, wc.phi, wc.seed, c["equil_sweeps"], c["sweeps"])

# --- Archived steady states (rules/shear.smk: restore_state)

RESTORE = config["shear"].get("restore")

def restored_state(wc):
    """The archive's file for this state; a path that does not exist when the archive lacks it,
    so that Snakemake takes rule shear (or shear_continue) instead. Also when the archived file
    keeps only some of the run's frames (an sj-convert --frame after its AQS): Fig. 4's extra
    configurations (seeds above 5, scripts/pack-states.py) keep their last frame only, which
    starts the DEM but is not the run's snapshots."""
    path = os.path.join(RESTORE["dir"], "phi~%s" % wc.phi, "seed~%s" % wc.seed, "dgamma~%s.h5md" % wc.dgamma)
    if not os.path.exists(path):
        return path
    import json
    import h5py
    with h5py.File(path, "r") as f:
        prov = json.loads(f["parameters/provenance"][()])
    aqs = max([k for k, r in enumerate(prov) if r.get("tool") == "aqs-shear"], default=-1)
    selected = any(r.get("tool") == "sj-convert" and str(r.get("options", {}).get("frame", "all")) != "all"
                   for r in prov[aqs + 1:])
    return f"{path}.last-frame-only" if selected else path

# --- Per-point analyses (rules/analysis.smk)

def point_frames(wc):
    """AQS states: every steady snapshot; a DEM state (mu > 0): its final frame only (the
    file also holds the start)."""
    return "all" if wc.mu == "0" else "last"

# --- Fig. 1 strain series (rules/strain.smk)

def strain_frame_input(wc):
    if float(wc.gamma) == 0:
        return "results/fluid/n~{n}/phi~{phi}/seed~{seed}.h5md".format(**wc)
    return "results/strain/n~{n}/phi~{phi}/seed~{seed}/series.h5md".format(**wc)

def strain_frames(wc):
    return expand("results/strain/n~{n}/phi~{phi}/seed~{seed}/gamma~{gamma}.h5md", n=wc.n, phi=wc.phi, seed=SEEDS, gamma=wc.gamma)

def fig1_inputs(kind):
    return expand("results/strain/n~{n}/phi~{phi}/gamma~{gamma}/%s" % kind, n=N, phi=FIG1_PHI, gamma=FIG1_STRAINS) if FIG1 else []

# --- Frictional DEM (rules/dem.smk)

def dem_command(mu, damping, strain_step):
    """dem-friction on a steady state's final frame (stdin): diameters x (1 + analysis.tol), a
    strain step, dynamics from rest under friction mu and normal damping zeta_n = damping. It
    holds only the config keys the run uses, so editing dem.series or dem.modulus reruns nothing.
    The contact model is the SI's equation literally (normal force not clipped at zero:
    dem.normal_force = linear) with LAMMPS's gran/hooke/history rule for the spring after a
    slip (dem.sliding = lammps), the code the paper's AQS ran in; both are recorded per run."""
    c = config["dem"]
    return ("dem-friction --mu %s --zeta-n %s --compress %s --dgamma %s --time %s --record-every %s"
            " --normal-force %s --sliding %s"
            % (mu, damping, TOL, strain_step, c["time"], c["record_every"],
               c.get("normal_force", "linear"), c.get("sliding", "lammps")))

# The shell command of both DEM rules (dem: the grid's frictional rows; dem_step: SI Fig. 7's
# strain steps): dem_command on the final frame of a frictionless steady state.
DEM_SHELL = "sj-convert --frame -1 --format h5md {input} 2> {log} | {params.cmd} - -o {output} 2>> {log}"

def dem_minutes(n, damping):
    """SLURM runtime (minutes) of a DEM run. Measured per 100 time units at N = 2000
    (docs/tools/dem-friction.md): 2.5 s at mu = 1, 6 s at zeta_n = 3, 62 s at zeta_n = 30 (the default step
    shrinks with damping): ~(2.5 + 2 zeta_n) s, ~N, safety factor 3."""
    return max(10, int(3 * int(n) / 2000 * config["dem"]["time"] / 100 * (2.5 + 2 * float(damping)) / 60))

def dem_states(mus=None, dampings=None, phis=None):
    """DEM results at initial_states.n over dem.phi x dem.mu x dem.damping x dem seeds, in
    that order (plot_fig4.py reads each run's point from its path)."""
    return ["results/shear/%s/seed~%s.h5md" % (point_of(N, p, DEM_DGAMMA, m, z), s)
            for p in (phis or DEM_PHIS) for m in (mus or DEM_MUS) for z in (dampings or DEM_DAMPINGS)
            for s in DEM_SEEDS]

# force-balance (rules/balance.smk, issue 27).
def balance_options(wc):
    """force-balance options for the state results/<kind>/<path>.h5md. A frictionless state: the
    least mu (--find-mu) on the paper's contacts, r < sigma + analysis.tol. A DEM final state (a
    grid row with mu > 0): one feasibility test at the run's own mu on the file's contact list,
    balanced to force_balance.dem_balance_tol (a --find-mu there costs ~10 tests: an hour and
    more at N = 2000, and the check needs only the one)."""
    if BALANCE is None:
        raise ValueError("%s: the config has no force_balance section (config/schema.yaml)" % wc.path)
    b = BALANCE  # its keys' defaults: config/schema.yaml (validate fills them in)
    mu = re.search(r"(?:^|/)mu~([^/]+)/", wc.path)
    if wc.kind == "shear" and mu and mu.group(1) != "0":
        return "--mu %s --facets %d --contacts-from file --balance-tol %g" % (
            mu.group(1), b["facets"], b["dem_balance_tol"])
    return "--find-mu --facets %d --mu-rtol %g --mu-ceiling %g --contacts-from geometric --tol %g" % (
        b["facets"], b["mu_rtol"], b["mu_ceiling"], TOL)

def balance_n(wc):
    """N of a force_balance job (its path starts with n~N)."""
    return int(re.match(r"n~(\d+)", wc.path).group(1))

def balance_states(states, steady=False):
    """The force-balance outputs of state files results/<kind>/<path>.h5md (none without
    force_balance; frictionless steady states, steady=True, none with steady_states: false)."""
    if not BALANCE or (steady and not BALANCE.get("steady_states", True)):
        return []
    return ["results/balance/%s" % s[len("results/"):] for s in states]
