#!/usr/bin/python3
"""The grid table: one row per grid point (system size, density, strain step, friction,
damping; rules/common.smk GRID) with the steady-state structure from fabric over its seeds
and snapshots: <Z>, Q6, rattler fraction and <Z_NR>, each with its standard error, the
measured density and the number of configurations. Table I is the slice at
initial_states.n and shear.dgamma; this table also holds Fig. 3d's other sizes and the
extra points of the config's `points` table."""
import csv
import json

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

nan = float("nan")


num = sjio.none_to_nan


quantities = ["phi", "Z", "Q6", "rattler_fraction", "Z_non_rattler"]
keys = ["n", "phi", "dgamma", "mu", "damping"]
rows = []
for point in snakemake.params.points:
    row = {k: point[k] for k in keys}
    d = json.load(open(sjio.one(snakemake.input, **row)))   # by each path's grid point, not by position
    row["configurations"] = d["samples"]
    for q in quantities:
        name = "phi_measured" if q == "phi" else q
        row[name] = num(d["mean"][q]["mean"])
        row[name + "_err"] = num(d["mean"][q]["stderr"])
    rows.append(row)
rows.sort(key=lambda r: (float(r["mu"]), float(r["damping"]), int(r["n"]), float(r["dgamma"]), float(r["phi"])))
fields = keys + ["configurations"] + [k for q in quantities for k in
                                      (("phi_measured", "phi_measured_err") if q == "phi" else (q, q + "_err"))]
with open(snakemake.output[0], "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields)
    w.writeheader()
    w.writerows(rows)
