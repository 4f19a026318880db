#!/usr/bin/python3
"""P(f) of Fig. 3b on steady states as they are, without the refinement to d_gamma = 5e-12
(issue 16, P(f)), and whether the compressed state is rigid. The paper's Fig. 3b refines
every state with d_gamma = 5e-12 first, which costs 30-60 min of CG to |F|_2 <= 1e-14 per
configuration at phi >= 0.61; this asks the question of Fig. 3b, "is there a peak at finite
f?", of the sheared states themselves (their last frame, |F|_2 <= 1e-10 at d_gamma = 5e-5),
with both readings of the paper's compression by 1 + tol (scripts/plot_fig3b.py): "relaxed"
(aqs-shear --strain 0 --contacts TOL: scaled, minimised again) and "rescaled"
(--contact-forces rescaled: scaled, not minimised).

The relaxed reading is also a rigidity test: a jammed state holds the compression, so its
mean contact force is of the order of the overlap it was given (f_mean_over_tol ~ 0.1-1 and
above); an unjammed one relaxes to forces at the minimiser's residual (|F|_2 <= ftol: f_mean
~ 1e-12, f_mean_over_tol ~ 1e-7), whose "contacts" are round-off overlaps, not a network.

Usage: bench/pf_steady.py OUT.csv STATE.h5 ... [--tol 1e-5] [--ftol 1e-10]
       (tools from bin/ on PATH; the last frame of each file is used, one configuration each)
Writes one row per (protocol, n, phi, dgamma): configurations, force-bearing contacts, their
Z, the mode of P(f/<f>), P(first bin) / P(mode), the weight above 2 <f>, the mean force over
tol, the minimiser's residual and the wall time (the error and run time of this measurement)."""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import force_stats  # noqa: E402
import sjio  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("out")
ap.add_argument("files", nargs="+")
ap.add_argument("--tol", default="1e-5")
ap.add_argument("--ftol", default="1e-10")
args = ap.parse_args()

PROTOCOLS = {"relaxed": ["--ftol", args.ftol], "rescaled": ["--contact-forces", "rescaled"]}
groups = {}
for path in args.files:
    p = sjio.path_parameters(path)   # results/shear/n~2000/phi~0.627/dgamma~5e-5/...; "-" if a path has none
    key = tuple(("%g" % p[k]) if isinstance(p.get(k), (int, float)) else "-" for k in ("n", "phi", "dgamma"))
    groups.setdefault(key, []).append(path)

rows = []
with tempfile.TemporaryDirectory() as tmp:
    for (n, phi, dg), paths in sorted(groups.items()):
        for how, extra in PROTOCOLS.items():
            outs, residual, wall = [], 0.0, 0.0
            for k, path in enumerate(paths):
                out = os.path.join(tmp, "%s_%s_%s_%d.h5" % (how, phi, dg, k))
                t0 = time.time()
                r = subprocess.run(["aqs-shear", "--strain", "0", "--contacts", args.tol, "--checkpoint-every", "0"]
                                   + extra + [path, "-o", out], capture_output=True, text=True)
                wall += time.time() - t0
                if r.returncode:
                    sys.exit("pf_steady: aqs-shear failed on %s: %s" % (path, r.stderr.strip().splitlines()[-1]))
                c = json.loads(r.stderr.strip().splitlines()[-1])["work"]["contacts"]
                residual = max(residual, float(c.get("residual", c.get("net_force_norm", 0.0))))
                outs.append(out)
            x, confs, contacts, spheres = force_stats.forces_of(outs)
            mode, p0, tail = force_stats.shape(x)
            f_mean = float(np.concatenate([force_stats.contact_forces(o) for o in outs]).mean()) if contacts else 0.0
            rows.append([how, n, phi, dg, confs, contacts, "%.4f" % (2.0 * contacts / spheres), "%.4g" % mode,
                         "%.4g" % p0, "%.4g" % tail, "%.3g" % (f_mean / float(args.tol)), "%.3g" % residual,
                         "%.1f" % wall])
            print(",".join(map(str, rows[-1])), flush=True)
with open(args.out, "w") as f:
    w = csv.writer(f)
    w.writerow(["forces", "n", "phi", "dgamma", "configurations", "contacts", "z_force_bearing", "mode",
                "p_first_bin_over_peak", "tail_above_2", "f_mean_over_tol", "residual", "wall_s"])
    w.writerows(rows)
