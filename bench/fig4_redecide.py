#!/usr/bin/python3
"""Fig. 4's static verdicts that were left undecided (issue 26/27): every (phi, seed, zeta_n, mu, T)
whose last row in the given bench/fig4-static-verdict.sh tables has static_verdict timeout or
undecided is run again by that script with today's force-balance (since session 19 it certifies
infeasibility without the LP, lib/force_witness.hpp), one run at a time, each row appended to OUT
as it finishes (a rerun skips the keys OUT already decides). The DEM is deterministic, so the
state is the same; only the static test is new.
Usage: STATES=validation/n2000/states LIMIT=240 /usr/bin/python3 bench/fig4_redecide.py OUT.tsv SOURCE.tsv...
(from the repository root; OUT is read by scripts/fidelity_fig4_seeds.py after its sources)."""
import csv
import os
import subprocess
import sys

out, sources = sys.argv[1], sys.argv[2:]
HEADER = None
last = {}
for path in sources:
    with open(path) as f:
        r = csv.DictReader(f, delimiter="\t")
        HEADER = HEADER or r.fieldnames
        for row in r:
            last[(row["n"], row["phi"], row["seed"], row["zeta_n"], row["mu"], row["time"])] = row
done = set()
if os.path.exists(out):
    for row in csv.DictReader(open(out), delimiter="\t"):
        if row["static_verdict"] in ("feasible", "infeasible"):
            done.add((row["n"], row["phi"], row["seed"], row["zeta_n"], row["mu"], row["time"]))
todo = [k for k, row in last.items() if row["static_verdict"] in ("timeout", "undecided") and k not in done]
print("fig4_redecide: %d undecided, %d already redecided in %s" % (len(todo), len(done), out), file=sys.stderr)
if not os.path.exists(out):
    with open(out, "w") as f:
        f.write("\t".join(HEADER) + "\n")
for n, phi, seed, z, mu, t in todo:
    r = subprocess.run(["bench/fig4-static-verdict.sh", n, phi, mu, z, t, seed], check=True, capture_output=True, text=True)
    rows = r.stdout.strip().splitlines()[1:]
    with open(out, "a") as f:
        for line in rows:
            f.write(line + "\n")
    for line in rows:
        c = line.split("\t")
        print("fig4_redecide: phi %s seed %s zeta_n %s mu %s T %s: clock %s, static %s (%s s, witness %s)"
              % (phi, seed, z, mu, t, c[6], c[7], c[15], c[16]), file=sys.stderr)
