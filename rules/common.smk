# Shared helpers: the parameter grid and tool paths.
BIN = "bin"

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

def steady_states(wildcards):
    """Every seed's sheared state at one (N, phi): the inputs of the per-density analyses."""
    return expand("results/shear/N{n}/phi{phi}_seed{seed}.h5", n=wildcards.n, phi=wildcards.phi, seed=SEEDS)

def per_phi(pattern):
    return expand(pattern, n=N, phi=SHEAR_PHIS)
