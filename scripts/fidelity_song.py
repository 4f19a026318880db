#!/usr/bin/python3
"""Fig. 3a's comparison with frictional packings, in numbers: the density that Song, Wang &
Makse's mean-field relation phi = Z / (Z + 2 sqrt(3)) (Nature 453, 629 (2008); the relation
scripts/plot_fig3a.py draws) assigns to each measured Z, against the density the Z was
measured at. For our Table I at both strain steps (validation/n2000/table1.csv,
table1_dg1e-5.csv) and for the paper's own Table I (config/reference/table1-paper.csv), so
that "closely matches" can be judged on the paper's data and ours alike. The relation is
defined for 4 <= Z <= 6 (RLP to RCP); rows with Z outside it are marked.

Usage: /usr/bin/python3 scripts/fidelity_song.py [VALIDATION_DIR] (default validation/n2000);
writes VALIDATION_DIR/fig3a_song.csv."""
import csv
import math
import os
import sys

VAL = sys.argv[1] if len(sys.argv) > 1 else "validation/n2000"


def rows(path):
    return list(csv.DictReader(l for l in open(path) if not l.startswith("#")))


def song(z):
    return z / (z + 2 * math.sqrt(3))


out = []
for source, path, zerr in [("ours, d_gamma = 5e-5", os.path.join(VAL, "table1.csv"), "Z_err"),
                           ("ours, continued at 1e-5", os.path.join(VAL, "table1_dg1e-5.csv"), "Z_err"),
                           ("paper Table I", "config/reference/table1-paper.csv", None)]:
    for r in rows(path):
        z, phi = float(r["Z"]), float(r["phi"])
        e = float(r[zerr]) if zerr else 0.0
        ps = song(z)
        # d phi_song / dZ = 2 sqrt(3) / (Z + 2 sqrt(3))^2
        pe = e * 2 * math.sqrt(3) / (z + 2 * math.sqrt(3)) ** 2
        out.append({"source": source, "phi": r["phi"], "Z": "%.4f" % z, "Z_err": "%.4f" % e if zerr else "",
                    "phi_song": "%.4f" % ps, "phi_song_err": "%.4f" % pe if zerr else "",
                    "phi_minus_phi_song": "%+.4f" % (phi - ps),
                    "in_range": "yes" if 4 <= z <= 6 else "no (Z outside 4-6)"})
path = os.path.join(VAL, "fig3a_song.csv")
with open(path, "w", newline="") as f:
    f.write("# scripts/fidelity_song.py: Song et al.'s phi = Z/(Z + 2 sqrt 3) for each measured Z\n")
    w = csv.DictWriter(f, fieldnames=list(out[0]))
    w.writeheader()
    w.writerows(out)
for r in out:
    print(",".join(r.values()))
