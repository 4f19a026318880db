#!/usr/bin/python3
"""Table I: steady-state phi, <Z>, Q6, rattler fraction (Z <= 3) and <Z> without rattlers,
from fabric (tol = the paper's 1e-5, --rattlers table1), each with its standard error and
the number of configurations behind it, beside the paper's values (N = 2000, 50-70
configurations)."""
import csv
import json

import sjio
from fabric_stats import pooled_error, seed_error  # noqa: E402

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

nan = float("nan")


num = sjio.none_to_nan


paper = {r["phi"]: r for r in csv.DictReader(l for l in open(snakemake.input.paper) if not l.startswith("#"))}
keys = [("Z", "Z"), ("Q6", "Q6"), ("rattler_fraction", "rattler_fraction"), ("Z_non_rattler", "Z_non_rattler")]
rows = []
for phi in snakemake.params.phis:
    d = json.load(open(sjio.one(snakemake.input.fabric, phi=phi)))   # by each path's phi~, not by position
    row = {"phi": phi, "n": snakemake.params.n, "configurations": d["samples"],
           "seeds": len({r["file"] for r in d.get("per_file", [])})}
    for ours, theirs in keys:
        row[ours] = num(d["mean"][ours]["mean"])
        pooled, seeds = pooled_error(d, ours), seed_error(d.get("per_file", []), ours)
        row[ours + "_err_pooled"], row[ours + "_err_seeds"] = pooled, seeds
        # The error quoted: the larger of the two (pooled snapshots underestimate it when the
        # snapshots are correlated; the seed estimate is noisy with few seeds).
        row[ours + "_err"] = max(pooled, seeds) if seeds == seeds else pooled
        p = paper.get(phi) or paper.get(phi.rstrip("0"))
        row["paper_" + ours] = float(p[theirs]) if p else float("nan")
    rows.append(row)

fields = ["phi", "n", "configurations", "seeds"] + [k for o, _ in keys for k in
                                                   (o, o + "_err", o + "_err_pooled", o + "_err_seeds", "paper_" + o)]
with open(snakemake.output.csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields)
    w.writeheader()
    for r in rows:
        w.writerow(r)

with open(snakemake.output.md, "w") as f:
    f.write("# Table I: steady-state sheared packings (ours: N = %s; paper: N = 2000, 50-70 configurations)\n\n"
            % snakemake.params.n)
    f.write("Contacts: r < sigma + 1e-5; rattlers: Z <= 3 (one pass). Ours: mean over the configurations (seeds x\n"
            "steady-state snapshots) +- the larger of two standard errors: over all configurations (optimistic: the\n"
            "snapshots of one run are correlated along the strain) and over the seed means (independent, but few).\n\n")
    f.write("| phi | configs | <Z> | paper | Q6 | paper | rattlers | paper | <Z_NR> | paper |\n")
    f.write("|---|---:|---|---:|---|---:|---|---:|---|---:|\n")
    for r in rows:
        cells = [r["phi"], str(r["configurations"])]
        for o, _ in keys:
            cells += ["%.3f +- %.3f" % (r[o], r[o + "_err"]), "%.3f" % r["paper_" + o]]
        f.write("| " + " | ".join(cells) + " |\n")
