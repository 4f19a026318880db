# Shared helpers: the parameter grid and tool paths.
BIN = "bin"

# Wildcards never span a directory or swallow a suffix: "phi0.58/gamma0.1" is not a phi.
wildcard_constraints:
    n=r"\d+",
    seed=r"\d+",
    phi=r"0\.\d+",
    gamma=r"\d+(\.\d+)?",
    rate=r"[0-9.e-]+",
    dg=r"[0-9.e-]+",

def fmt_phi(phi):
    # Densities as written in paths: keep the config's spelling ("0.60", not "0.6").
    return str(phi)

PHIS = [fmt_phi(p) for p in config["initial_states"]["phi"]]
SEEDS = list(range(1, config["initial_states"]["seeds"] + 1))
N = config["initial_states"]["n"]
SHEAR_PHIS = [fmt_phi(p) for p in config["shear"]["phi"]]
if not set(SHEAR_PHIS) <= set(PHIS):
    raise ValueError("config: shear.phi %s must be a subset of initial_states.phi %s" % (SHEAR_PHIS, PHIS))
TOL = config["analysis"]["tol"]

# Route of the initial states (Methods): MC compression of the fluid up to ls_above, LS
# jamming of a fluid at LS_FROM then decompression (gen-hs --from) above it.
LS_ABOVE = float(config["initial_states"].get("ls_above", 0.60))
LS_FROM = "0.45"
MC_PHIS = [p for p in PHIS if float(p) <= LS_ABOVE]
LS_PHIS = [p for p in PHIS if float(p) > LS_ABOVE]

def steady_states(wildcards):
    """Every seed's sheared state at one (N, phi): the inputs of the per-density analyses."""
    return expand("results/shear/N{n}/phi{phi}_seed{seed}.h5", n=wildcards.n, phi=wildcards.phi, seed=SEEDS)

def per_phi(pattern):
    return expand(pattern, n=N, phi=SHEAR_PHIS)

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
    REFINE_STEPS = {str(s["dgamma"]): s for s in REFINE["steps"]}
    if not set(REFINE_PHIS) <= set(SHEAR_PHIS):
        raise ValueError("config: refine.phi %s must be a subset of shear.phi %s" % (REFINE_PHIS, SHEAR_PHIS))
else:
    REFINE_PHIS, REFINE_STEPS = [], {}
# Strain steps the refine rule knows: SI Fig. 2's and that of Fig. 3b (one d_gamma, one recipe).
AQS_STEPS = dict(REFINE_STEPS)

# Fig. 3d and SI Fig. 6: percolation at several system sizes (same shear recipe and seeds; the
# rules are generic in {n}). Table I and the other figures stay at initial_states.n only.
PERC = config.get("percolation") or {}
PERC_SIZES = [int(s) for s in PERC.get("sizes", [N])]
PERC_PHIS = [fmt_phi(p) for p in PERC.get("phi", SHEAR_PHIS)]

def per_size_phi(pattern):
    """Every (N in percolation.sizes, phi in percolation.phi), N outer (the order of the params)."""
    return expand(pattern, n=PERC_SIZES, phi=PERC_PHIS)

# Fig. 3b: contact forces of steady states refined with a small strain step (forces.dgamma),
# then the paper's contact definition (aqs-shear --strain 0 --contacts TOL).
FORCES = config.get("forces")
if FORCES:
    FORCES_PHIS = [fmt_phi(p) for p in FORCES["phi"]]
    FORCES_DG = str(FORCES["dgamma"])
    if not set(FORCES_PHIS) <= set(SHEAR_PHIS):
        raise ValueError("config: forces.phi %s must be a subset of shear.phi %s" % (FORCES_PHIS, SHEAR_PHIS))
    _fs = {"dgamma": FORCES_DG, "strain": FORCES["strain"], "ftol": FORCES["ftol"]}
    if FORCES_DG in AQS_STEPS and (AQS_STEPS[FORCES_DG]["strain"], AQS_STEPS[FORCES_DG]["ftol"]) != (_fs["strain"], _fs["ftol"]):
        raise ValueError("config: forces.dgamma %s is also a refine step, with another strain or ftol (%s against %s)"
                         % (FORCES_DG, AQS_STEPS[FORCES_DG], _fs))
    AQS_STEPS[FORCES_DG] = _fs

def aqs_minutes(n, phi, steps):
    """SLURM runtime (minutes) of an AQS run: 8 ms per step at N = 2000, phi <= 0.58 (bench/RESULTS.md:
    5 ms idle; benchmarks/shear under load), ~N^1.1, x2 at 0.59, x4 above 0.60 (the default study's
    benchmarks: phi = 0.61 costs 4x phi = 0.58 per step), and a safety factor of 3."""
    dens = 4.0 if float(phi) > 0.60 else 2.0 if float(phi) > 0.58 else 1.0
    return max(10, int(3 * steps * 8e-3 * (int(n) / 2000) ** 1.1 * dens / 60))
