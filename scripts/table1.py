#!/usr/bin/python3
"""Table I: steady-state phi, <Z>, Q6, rattler fraction (Z <= 3) and <Z> without rattlers,
from fabric (tol = the paper's 1e-5, --rattlers table1), each with its standard error and
the number of configurations behind it, beside the paper's values (N = 2000, 50-70
configurations)."""
import csv
import json

nan = float("nan")


def num(x):
    """fabric writes null where a mean or error is undefined (no non-rattlers, one sample)."""
    return nan if x is None else x


paper = {r["phi"]: r for r in csv.DictReader(l for l in open(snakemake.input.paper) if not l.startswith("#"))}
keys = [("Z", "Z"), ("Q6", "Q6"), ("rattler_fraction", "rattler_fraction"), ("Z_non_rattler", "Z_non_rattler")]
rows = []
for phi, path in zip(snakemake.params.phis, snakemake.input.fabric):
    d = json.load(open(path))
    row = {"phi": phi, "n": snakemake.params.n, "configurations": d["samples"]}
    for ours, theirs in keys:
        row[ours] = num(d["mean"][ours]["mean"])
        row[ours + "_err"] = num(d["mean"][ours]["stderr"])
        p = paper.get(phi) or paper.get(phi.rstrip("0"))
        row["paper_" + ours] = float(p[theirs]) if p else float("nan")
    rows.append(row)

fields = ["phi", "n", "configurations"] + [k for o, _ in keys for k in (o, o + "_err", "paper_" + o)]
with open(snakemake.output.csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields)
    w.writeheader()
    for r in rows:
        w.writerow(r)

with open(snakemake.output.md, "w") as f:
    f.write("# Table I: steady-state sheared packings (ours: N = %s; paper: N = 2000, 50-70 configurations)\n\n"
            % snakemake.params.n)
    f.write("Contacts: r < sigma + 1e-5; rattlers: Z <= 3 (one pass). Ours: mean +- standard error over the\n"
            "configurations (seeds x steady-state snapshots, which are correlated along the strain).\n\n")
    f.write("| phi | configs | <Z> | paper | Q6 | paper | rattlers | paper | <Z_NR> | paper |\n")
    f.write("|---|---:|---|---:|---|---:|---|---:|---|---:|\n")
    for r in rows:
        cells = [r["phi"], str(r["configurations"])]
        for o, _ in keys:
            cells += ["%.3f +- %.3f" % (r[o], r[o + "_err"]), "%.3f" % r["paper_" + o]]
        f.write("| " + " | ".join(cells) + " |\n")
