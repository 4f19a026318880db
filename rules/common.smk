# Shared helpers: the parameter grid and tool paths.
BIN = "bin"

def fmt_phi(phi):
    # Densities as written in paths: keep the config's spelling ("0.60", not "0.6").
    return str(phi)

PHIS = [fmt_phi(p) for p in config["initial_states"]["phi"]]
SEEDS = list(range(1, config["initial_states"]["seeds"] + 1))
N = config["initial_states"]["n"]
