#!/usr/bin/python3
"""Fig. 4's verdict against observation time (issue 26.1), one DEM run per point: for each (phi,
zeta_n, mu, seed) whose committed N = 2000 state exists (STATES/phi~PHI/seed~S/dgamma~1e-5.h5md,
the DEM input of config/reference.yaml), dem-friction as the study runs it (diameters x (1 +
1e-5), strain step 5e-5, from rest, rows every 0.5) for the longest T, with --snapshot-at the
shorter ones: each snapshot is what a run of --time T ends with (bit for bit only at the same dt:
the default step is T over a whole number of steps; the same rows up to T, the
state and the contacts at T, dem-friction's verdict over the last tenth of those rows). Then both
verdicts at every T:
  clock:  dem-friction's (stress over the last tenth >= 0.1 of the initial, Z >= 0.5 Z0);
  static: force-balance --mu MU on the snapshot's own contacts (witness from the DEM forces,
          infeasibility certificate, DUAL rounds of the search for one (default 3000), then the
          LP; LIMIT seconds, default 30, else "timeout").
One TSV row per (phi, zeta_n, mu, seed, T), appended to OUT as each point finishes; a rerun skips
the points OUT holds. The run's rows, thinned to about 60 log-spaced times, go to SERIES (CSV,
appended): the series of every run kept.
Usage (from the repository root):
  STATES=validation/n2000/states /usr/bin/python3 bench/fig4_time_grid.py OUT.tsv SERIES.csv \\
      "PHIS" "DAMPINGS" "MUS" "SEEDS" ["TIMES"]
  e.g. ... fig4_time_grid.tsv fig4_time_series.csv "0.57 0.58" "0 3" "10 100" "1" "10 20 50 100 200 500 1000"
REDECIDE=1: instead, every point OUT holds with a static verdict "timeout" is run again (the DEM
is deterministic: the same states) and force-balance given LIMIT seconds on those T only; their
rows are appended to OUT again (scripts/fidelity_fig4_time.py keeps the last row per key), the
series not. TIMES picks the open T decided (e.g. "10 20 50"); the DEM still runs to the T the
point was first run to (1000): dt is that T over a whole number of steps, so a run to 50 has
another dt and, the dynamics being chaotic, other states (session 25 tried it: 11 of the 290
T = 10 rows then disagreed with the clock at T = 1000, against 2 of 244; discarded).
scripts/fidelity_fig4_time.py reads OUT and SERIES."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import h5py

out, series_out = sys.argv[1], sys.argv[2]
phis, dampings, mus, seeds = (a.split() for a in sys.argv[3:7])
times = (sys.argv[7] if len(sys.argv) > 7 else "10 20 50 100 200 500 1000").split()
times.sort(key=float)
STATES = os.environ.get("STATES", "validation/n2000/states")
LIMIT = float(os.environ.get("LIMIT", "30"))
# Where the witness ends undecided, the rounds of the search for the motion that certifies no
# network exists before the LP (force-balance --dual-rounds; 0 before session 25, when 164 of
# 2198 rows were left undecided in 30 s; a T = 10 transient at 0.59, zeta_n 30, mu 0.01 is then
# certified in 18 dual rounds, 8.8 s in all).
DUAL = os.environ.get("DUAL", "3000")
BIN = os.path.abspath("bin")
COLS = ["phi", "zeta_n", "mu", "seed", "T", "stress_ratio", "z_ratio", "surviving_fraction", "kinetic_per_sphere",
        "verdict", "static_verdict", "static_contacts", "witness", "static_s", "dem_s", "dem_steps", "energy_balance"]
SERIES_COLS = ["phi", "zeta_n", "mu", "seed", "time", "stress_ratio", "z_ratio", "surviving_fraction",
               "kinetic_per_sphere", "sliding_fraction"]

REDECIDE = os.environ.get("REDECIDE") == "1"
done, last, run_length = set(), {}, {}
if os.path.exists(out):
    for r in csv.DictReader(open(out), delimiter="\t"):
        done.add((r["phi"], r["zeta_n"], r["mu"], r["seed"]))
        last[(r["phi"], r["zeta_n"], r["mu"], r["seed"], r["T"])] = r["static_verdict"]
        k = (r["phi"], r["zeta_n"], r["mu"], r["seed"])
        if k not in run_length or float(r["T"]) > float(run_length[k]):
            run_length[k] = r["T"]  # the longest T held: the --time the point was run to
# REDECIDE: the T still undecided per point.
open_times = {}
for (phi, z, mu, seed, T), v in last.items():
    if v == "timeout":
        open_times.setdefault((phi, z, mu, seed), set()).add(T)
if not os.path.exists(out):  # never opened for writing otherwise: rows are only appended
    with open(out, "w") as f:
        f.write("\t".join(COLS) + "\n")
if not os.path.exists(series_out):
    with open(series_out, "w") as f:
        f.write(",".join(SERIES_COLS) + "\n")


def static(path, mu):
    """force-balance on the file's own contacts at the run's mu: (verdict, contacts, witness, seconds)."""
    t0 = time.time()
    js = path + ".json"
    try:
        subprocess.run([BIN + "/force-balance", "--mu", mu, "--contacts-from", "file", "--guess", "auto",
                        "--dual-rounds", DUAL, "--format", "json", path, "-o", js], check=True, capture_output=True,
                       timeout=LIMIT)
        b = json.load(open(js))["frames"][0]
    except subprocess.TimeoutExpired:
        return "timeout", "-1", "none", "%.1f" % (time.time() - t0)
    except subprocess.CalledProcessError as e:  # a refusal: its message on stderr, the grid goes on
        print("fig4_time_grid: force-balance refused %s: %s" % (path, e.stderr.decode().strip()), file=sys.stderr)
        return "error", "-1", "none", "%.1f" % (time.time() - t0)
    w = b.get("witness") or {}
    how = "found" if w.get("found") else "certified" if w.get("infeasible") else "lp" if w else "none"
    return b["verdict"], str(b["contacts"]), how, "%.2f" % (time.time() - t0)


def point(phi, z, mu, seed, state, tmp, only=None, run_to=None):
    # run_to: the --time of the run (REDECIDE: the one the point was run to, whatever TIMES says:
    # dt = T / steps depends on it, so a shorter run is another trajectory).
    run_to = run_to or times[-1]
    snaps = [t for t in times if float(t) < float(run_to) and (only is None or t in only)]
    cmd = [BIN + "/dem-friction", "--mu", mu, "--zeta-n", z, "--compress", "1e-05", "--dgamma", "5e-05", "--time",
           run_to, "--record-every", "0.5", "--normal-force", "linear", "--sliding", "lammps", state,
           "-o", tmp + "/T" + run_to + ".h5md"]
    if snaps:
        cmd += ["--snapshot-at", ",".join(snaps), "--snapshot", tmp + "/T{T}.h5md"]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    dem_s = time.time() - t0
    if r.returncode < 0:  # killed (a signal), not refused: no row
        sys.exit("fig4_time_grid: dem-friction killed by signal %d at phi %s zeta_n %s mu %s seed %s"
                 % (-r.returncode, phi, z, mu, seed))
    if r.returncode != 0:
        # dem-friction refused the run (e.g. an energy balance it cannot hold at any halving of the
        # default step): a row per T saying so, its message on stderr.
        print("fig4_time_grid: phi %s zeta_n %s mu %s seed %s refused: %s" % (phi, z, mu, seed, r.stderr.strip()),
              file=sys.stderr)
        return [[phi, z, mu, seed, T] + ["nan"] * 4 + ["refused", "-", "-1", "none", "nan", "%.1f" % dem_s, "0", "nan"]
                for T in times if only is None or T in only]
    rows = []
    for T in times:
        if only is not None and T not in only:
            continue
        path = tmp + "/T" + T + ".h5md"
        with h5py.File(path, "r") as d:
            rec = [r for r in json.loads(d["parameters/provenance"][()]) if r.get("tool") == "dem-friction"][-1]
            w, e = rec["result"]["work"], rec["result"]["error"]
            c = w["criterion"]
            obs = d["series"]
            ke = obs["kinetic_energy/value"][-1] + obs["rotational_energy/value"][-1]
            if T == times[-1] and only is None:
                keep_series(phi, z, mu, seed, obs, c)
        verdict, contacts, how, st = static(path, mu)
        ratio = lambda a, b: "%.4g" % (a / b) if b else "nan"
        rows.append([phi, z, mu, seed, T, ratio(c["stress_final"], c["stress_initial"]),
                     ratio(c["z_final"], c["z_initial"]), ratio(w["surviving_contacts"], w["initial_contacts"]),
                     "%.3g" % ke, w["verdict"], verdict, contacts, how, st, "%.1f" % dem_s, str(w["steps"]),
                     "%.3g" % e["energy_balance"]])
    return rows


def keep_series(phi, z, mu, seed, obs, c):
    """The run's rows at ~60 log-spaced times (and the first), as ratios to the start."""
    t = obs["shear_stress_contact/time"][()]
    s = obs["shear_stress_contact/value"][()] if c["stress_by"] == "shear stress" else obs["pressure/value"][()]
    zz, surv = obs["contact_number/value"][()], obs["surviving_contacts/value"][()]
    ke = obs["kinetic_energy/value"][()] + obs["rotational_energy/value"][()]
    sl = obs["sliding_fraction/value"][()]
    picks, last = [0], -1
    for k in range(1, 61):
        target = 0.5 * (t[-1] / 0.5) ** (k / 60.0)
        i = min(range(len(t)), key=lambda j: abs(t[j] - target))
        if i != last and i != 0:
            picks.append(i)
            last = i
    with open(series_out, "a") as f:
        for i in picks:
            f.write(",".join([phi, z, mu, seed, "%g" % t[i], "%.4g" % (s[i] / s[0]) if s[0] else "nan",
                              "%.4g" % (zz[i] / zz[0]) if zz[0] else "nan", "%.4g" % surv[i], "%.3g" % ke[i],
                              "%.3g" % sl[i]]) + "\n")


for mu in mus:
    for z in dampings:
        for phi in phis:
            for seed in seeds:
                key = (phi, z, mu, seed)
                if REDECIDE != (key in done) or (REDECIDE and not open_times.get(key, set()) & set(times)):
                    continue  # (REDECIDE: a point whose open T are all outside TIMES is left)
                state = "%s/phi~%s/seed~%s/dgamma~1e-5.h5md" % (STATES, phi, seed)
                if not os.path.exists(state):
                    print("fig4_time_grid: no %s, skipped" % state, file=sys.stderr)
                    continue
                with tempfile.TemporaryDirectory() as tmp:
                    rows = point(phi, z, mu, seed, state, tmp, open_times.get(key) if REDECIDE else None,
                                 run_length.get(key) if REDECIDE else None)
                with open(out, "a") as f:
                    for r in rows:
                        f.write("\t".join(r) + "\n")
                print("fig4_time_grid: phi %s zeta_n %s mu %s seed %s: %s (DEM %s s)" % (
                    phi, z, mu, seed, " ".join("%s%s/%s" % (r[4], r[9][0].upper(), r[10][:3]) for r in rows),
                    rows[0][14]), file=sys.stderr, flush=True)
