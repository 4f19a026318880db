#!/usr/bin/python3
"""mu_min from geometry of the N = 2000 frictionless steady states (issues 27.5 and 26.5): for each
committed state STATES/phi~PHI/seed~S/dgamma~1e-5.h5md (the DEM's input of Fig. 4), the least
friction coefficient at which its contacts (r < sigma + 1e-5: the paper's, what the DEM starts
from once the diameters are scaled by 1 + 1e-5) carry a balanced network, by
  force-balance --find-mu --facets K --mu-rtol R --mu-ceiling 100 --contacts-from geometric --tol 1e-5
on the last snapshot (SEARCH=lp), or the same search with every test a witness from uniform normal
forces in the true cone (SEARCH=witness, the default: --mu-search witness --guess uniform; no LP,
a test the witness leaves open decides nothing). The true mu_min lies in [mu_lo, mu_hi]: by LP
mu_lo is the circumscribed K-gon's infeasible end and mu_hi the inscribed one's feasible end; by
witnesses both are the true cone's (a certificate that no network exists up to mu_lo, a network
that needs only mu_hi). One CSV row per (phi, seed, SEARCH), appended to OUT as each state
finishes; a rerun skips the states OUT holds. Each force-balance JSON is kept in WORK (default
results/mu_min_json, not committed) and reused when present.
Cost at N = 2000 (2026-12-25, with two other jobs on the two cores): one cold frictional LP test
3.5-6 min (K = 8, 4,500-5,200 contacts, 36,000-39,000 dual simplex iterations); a witness test
10-50 s where it finds a network, up to ~160 s (3,000 rounds) where it does not.
Usage (from the repository root):
  /usr/bin/python3 bench/n2000_mu_min.py OUT.csv "PHIS" "SEEDS"
  e.g. ... validation/n2000/fig4_mu_min.csv "0.58 0.61" "1"
Environment: SEARCH (witness or lp), STATES (validation/n2000/states), FACETS (8), RTOL (1.0),
LIMIT (LP seconds per state, 3000; beyond, the row says timeout), ROUNDS (witness: the most
Douglas-Rachford rounds of a test and of its search for a certificate, 3000; the JSON's name
carries it when not 3000), BIN (bin)."""
import csv
import json
import os
import subprocess
import sys
import time

out, phis, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
STATES = os.environ.get("STATES", "validation/n2000/states")
FACETS = int(os.environ.get("FACETS", "8"))
RTOL = float(os.environ.get("RTOL", "1.0"))
LIMIT = float(os.environ.get("LIMIT", "3000"))
SEARCH = os.environ.get("SEARCH", "witness")
ROUNDS = os.environ.get("ROUNDS", "3000")  # witness: --witness-rounds and --dual-rounds per test
if SEARCH not in ("lp", "witness"):
    sys.exit("n2000_mu_min: SEARCH must be lp or witness, not %r" % SEARCH)
WORK = os.environ.get("WORK", "results/mu_min_json")
BIN = os.path.abspath(os.environ.get("BIN", "bin"))
COLS = ["phi", "seed", "search", "facets", "mu_rtol", "rounds", "verdict", "mu_lo", "mu_hi", "relative_gap",
        "contacts", "z",
        "lp_spheres", "lp_contacts", "z_lp", "geometric_rattlers", "wrap_rank", "tests", "found", "certified",
        "lp_solves", "iterations", "lp_seconds", "witness_seconds", "wall_s"]

done = set()
if os.path.exists(out):
    done = {(r["phi"], r["seed"], r["search"]) for r in csv.DictReader(l for l in open(out) if not l.startswith("#"))}
else:
    with open(out, "w") as f:
        f.write("# bench/n2000_mu_min.py: mu_min from geometry of the N = 2000 steady states "
                "(force-balance --find-mu on the 1e-5 states' last snapshot, contacts r < sigma + 1e-5)\n")
        f.write(",".join(COLS) + "\n")
os.makedirs(WORK, exist_ok=True)


def fmt(x):
    return "" if x is None else ("%.6g" % x if isinstance(x, float) else str(x))


for phi in phis:
    for seed in seeds:
        if (phi, seed, SEARCH) in done:
            continue
        state = os.path.join(STATES, "phi~%s" % phi, "seed~%s" % seed, "dgamma~1e-5.h5md")
        if not os.path.exists(state):
            print("skipped: no %s" % state, file=sys.stderr)
            continue
        js = os.path.join(WORK, "mu_min_%s_s%s_%s_K%d_r%g%s.json" % (
            phi, seed, SEARCH, FACETS, RTOL, "" if ROUNDS == "3000" or SEARCH == "lp" else "_R" + ROUNDS))
        timeout = False
        if not os.path.exists(js):
            cmd = [os.path.join(BIN, "force-balance"), "--find-mu", "--facets", str(FACETS), "--mu-rtol", str(RTOL),
                   "--mu-ceiling", "100", "--contacts-from", "geometric", "--tol", "1e-5", "--time-limit", str(LIMIT),
                   "--format", "json", state, "-o", js + ".tmp"]
            if SEARCH == "witness":
                cmd[2:2] = ["--mu-search", "witness", "--guess", "uniform", "--witness-rounds", ROUNDS,
                            "--dual-rounds", ROUNDS]
            t0 = time.time()
            p = subprocess.run(cmd, stderr=subprocess.PIPE, text=True)
            with open(js + ".wall", "w") as f:
                f.write("%.1f\n" % (time.time() - t0))
            if p.returncode == 0:
                os.replace(js + ".tmp", js)
            elif p.returncode == 1 and "--time-limit" in p.stderr:  # force-balance: "no verdict within --time-limit"
                timeout = True
            else:
                sys.exit("n2000_mu_min: %s: force-balance failed (%d): %s" % (state, p.returncode,
                                                                             p.stderr.strip().splitlines()[-1:]))
        if timeout:
            row = dict(phi=phi, seed=seed, search=SEARCH, facets=FACETS, mu_rtol=RTOL, verdict="timeout",
                       rounds=ROUNDS if SEARCH == "witness" else "")
        else:
            doc = json.load(open(js))
            fr = doc["frames"][-1]
            exact = fr["mu_search"] is not None
            lo = fr["exact" if exact else "circumscribed"]["lo"]
            hi = fr["exact" if exact else "inscribed"]["hi"]
            ms = fr["mu_search"] or {}
            wall = js + ".wall"
            row = dict(phi=phi, seed=seed, search=SEARCH, facets=FACETS, mu_rtol=RTOL,
                       rounds=ROUNDS if SEARCH == "witness" else "", verdict=fr["verdict"], mu_lo=lo, mu_hi=hi,
                       relative_gap=fr["mu_min_relative_gap"], contacts=fr["contacts"],
                       z=2.0 * fr["contacts"] / fr["n"], lp_spheres=fr["lp_spheres"], lp_contacts=fr["lp_contacts"],
                       z_lp=(2.0 * fr["lp_contacts"] / fr["lp_spheres"]) if fr["lp_spheres"] else None,
                       geometric_rattlers=fr["geometric_rattlers"], wrap_rank=fr["wrap_rank"],
                       tests=ms.get("tests"), found=ms.get("found"), certified=ms.get("certified"),
                       lp_solves=fr["lp_solves"], iterations=fr["iterations"], lp_seconds=fr["lp_seconds"],
                       witness_seconds=ms.get("witness_seconds"),
                       wall_s=float(open(wall).read()) if os.path.exists(wall) else None)
        with open(out, "a") as f:
            f.write(",".join(fmt(row.get(c)) for c in COLS) + "\n")
        print("%s seed %s: %s [%s, %s]" % (phi, seed, row["verdict"], fmt(row.get("mu_lo")), fmt(row.get("mu_hi"))),
              file=sys.stderr)
