#!/usr/bin/python3
"""Fig. 3c at N = 2000 (issue 28): LS jamming of the committed sheared steady states.

For every state in validation/n2000/states (phi~PHI/seed~S/dgamma~5e-5.h5md, its last frame: the
reference study's 5e-5 steady state at strain 2), as the workflow's rule ls_jam runs it:
  sj-convert --frame -1 | ls-compress --shrink-overlaps --rate G --seed S
at each compression rate G, and one more run that only undoes the shrink (the Methods: "the small
overlaps ... removed by decreasing the diameter by a small amount (~1e-9) which is then increased
to unity through the LS protocol with a fast compression rate of 0.1, involving negligible
displacements of spheres (~1e-16)"): --rate 0.1 --phi PHI, stopped when the diameters are back to
the state's, with the largest displacement that took.

Writes OUT/fig3c.csv (one row per state and rate: phi_J, Z and Z_NR of the jammed packing, the
stop reason, the input shrink, the largest displacement, collisions, seconds),
OUT/fig3c_summary.csv (per rate and density: mean phi_J, its standard error with the seed as the
unit, the number of states) and OUT/figures/fig3c.png.
Usage: /usr/bin/python3 bench/fig3c_n2000.py [STATES] [OUT] [RATES]
  defaults validation/n2000/states validation/n2000 "0.1 0.01 0.001"; SEEDS="1 2 3" limits seeds."""
import csv
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BIN = os.path.join(HERE, "..", "bin")
STATES = sys.argv[1] if len(sys.argv) > 1 else "validation/n2000/states"
OUT = sys.argv[2] if len(sys.argv) > 2 else "validation/n2000"
RATES = (sys.argv[3] if len(sys.argv) > 3 else "0.1 0.01 0.001").split()
SEEDS = os.environ.get("SEEDS", "").split()


def ls_jam(path, seed, args):
    """The last frame of `path` through ls-compress with `args`; its JSON summary and seconds."""
    t0 = time.time()
    conv = subprocess.Popen([os.path.join(BIN, "sj-convert"), "--frame", "-1", "--format", "h5md", path],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    ls = subprocess.run([os.path.join(BIN, "ls-compress"), "--shrink-overlaps", "--seed", str(seed)] + args +
                        ["-", "-o", os.devnull], stdin=conv.stdout, stdout=subprocess.DEVNULL,
                        stderr=subprocess.PIPE, text=True)
    conv.stdout.close()
    if conv.wait() != 0 or ls.returncode != 0:
        raise SystemExit("fig3c_n2000: %s %s failed: %s" % (path, " ".join(args), ls.stderr.strip()[-300:]))
    return json.loads(ls.stderr.strip().splitlines()[-1]), time.time() - t0


states = []
for d in sorted(os.listdir(STATES)):
    if not d.startswith("phi~"):
        continue
    for s in sorted(os.listdir(os.path.join(STATES, d)), key=lambda x: int(x.split("~")[1])):
        path = os.path.join(STATES, d, s, "dgamma~5e-5.h5md")
        seed = s.split("~")[1]
        if os.path.exists(path) and (not SEEDS or seed in SEEDS):
            states.append((d.split("~")[1], int(seed), path))

rows = []
for phi, seed, path in states:
    for rate in ["restore"] + RATES:
        args = ["--rate", "0.1", "--phi", phi] if rate == "restore" else ["--rate", rate]
        summary, sec = ls_jam(path, seed, args)
        w = summary["work"]
        c = w["contacts"]
        rows.append({"phi": phi, "seed": seed, "rate": rate, "phi_J": "%.5f" % w["phi"], "z": "%.3f" % c["z"],
                     "z_non_rattler": "%.3f" % (c["table1"]["z_non_rattler"] or float("nan")),
                     "rattler_fraction": "%.4f" % c["table1"]["rattler_fraction"], "q6": "%.4f" % c["q6"],
                     "crystallised": c["crystallised"], "stop": w["stop_reason"],
                     "state": w.get("state", ""), "input_shrink": "%.3g" % w["input_shrink"],
                     "max_displacement": "%.3g" % w["max_displacement"], "collisions": w["collisions"],
                     "seconds": "%.2f" % sec})
        print("fig3c_n2000: phi %s seed %d rate %s: phi_J %s, max displacement %s (%.1f s)" %
              (phi, seed, rate, rows[-1]["phi_J"], rows[-1]["max_displacement"], sec), file=sys.stderr)

with open(os.path.join(OUT, "fig3c.csv"), "w", newline="") as f:
    wr = csv.DictWriter(f, fieldnames=list(rows[0]))
    wr.writeheader()
    wr.writerows(rows)

summary = []
for rate in ["restore"] + RATES:
    for phi in sorted({r["phi"] for r in rows}, key=float):
        v = [float(r["phi_J"] if rate != "restore" else r["max_displacement"]) for r in rows
             if r["rate"] == rate and r["phi"] == phi]
        m = sum(v) / len(v)
        se = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) if len(v) > 1 else float("nan")
        zs = [float(r["z"]) for r in rows if r["rate"] == rate and r["phi"] == phi]
        summary.append({"rate": rate, "phi": phi, "quantity": "max_displacement" if rate == "restore" else "phi_J",
                        "mean": "%.5g" % m, "stderr": "%.2g" % se, "max": "%.5g" % max(v),
                        "z_mean": "%.3f" % (sum(zs) / len(zs)), "states": len(v)})
with open(os.path.join(OUT, "fig3c_summary.csv"), "w", newline="") as f:
    wr = csv.DictWriter(f, fieldnames=list(summary[0]))
    wr.writeheader()
    wr.writerows(summary)

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(4.8, 3.8))
for rate, marker in zip(RATES, "osd^v"):
    pts = [r for r in summary if r["rate"] == rate]
    ax.errorbar([float(r["phi"]) for r in pts], [float(r["mean"]) for r in pts],
                yerr=[0 if r["stderr"] == "nan" else float(r["stderr"]) for r in pts], fmt=marker + "-", ms=4,
                capsize=2, label="CR = %s" % rate)
phis = [float(r["phi"]) for r in summary if r["rate"] == RATES[0]]
ax.plot([min(phis), max(phis)], [min(phis), max(phis)], "k:", lw=0.8, label=r"$\phi_J = \phi$")
ax.axhline(0.64, color="0.6", lw=0.8, ls="--", label="0.64 (paper: slow rates)")
ax.set_xlabel(r"$\phi$ of the sheared steady state ($d\gamma = 5\times10^{-5}$)")
ax.set_ylabel(r"$\phi_J$ after LS compression")
ns = sorted({r["states"] for r in summary})
ax.set_title("Fig. 3c, N = 2000, %s states per density (mean $\\pm$ s.e.)" % "-".join(map(str, (ns[0], ns[-1]))),
             fontsize=8)
ax.legend(frameon=False, fontsize=7)
fig.tight_layout()
os.makedirs(os.path.join(OUT, "figures"), exist_ok=True)
fig.savefig(os.path.join(OUT, "figures", "fig3c.png"), dpi=150)
