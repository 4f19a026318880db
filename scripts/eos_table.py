#!/usr/bin/python3
"""Equation of state of the initial states: mean reduced pressure per density over seeds,
its standard error, and Carnahan-Starling beside it. Run by Snakemake (rule eos_table)."""
import csv, collections, h5py, json, math
import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

def carnahan_starling(phi):
    return (1 + phi + phi**2 - phi**3) / (1 - phi) ** 3

by_phi = collections.defaultdict(list)
for path in snakemake.input:
    with h5py.File(path, "r") as f:
        prov = json.loads(f["parameters/provenance"][()])
        phi = float(prov[-1]["result"]["work"]["phi"])
        g = f["series"] if "series" in f else f["observables"]   # /series since 0.2
        p, _ = g["reduced_pressure/value"][-1]
        by_phi[round(phi, 6)].append(float(p))

with open(snakemake.output[0], "w", newline="") as out:
    w = csv.writer(out)
    w.writerow(["phi", "reduced_pressure", "error", "configurations", "carnahan_starling"])
    for phi in sorted(by_phi):
        ps = by_phi[phi]
        mean = sum(ps) / len(ps)
        err = math.sqrt(sum((x - mean) ** 2 for x in ps) / (len(ps) - 1) / len(ps)) if len(ps) > 1 else float("nan")
        w.writerow([phi, f"{mean:.5f}", f"{err:.5f}", len(ps), f"{carnahan_starling(phi):.5f}"])
