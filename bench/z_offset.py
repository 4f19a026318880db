#!/usr/bin/python3
"""Experiments on the offset between our Table I <Z> and the paper's (issue 16, item 3), on the
states of the reference study (config/reference.yaml). Each experiment changes one thing and
reports <Z> (r < sigma + tol unless said otherwise) with its error over seeds:

  dgamma       the strain step: full runs at 2.5e-5, 5e-5, 1e-4, 2e-4 (grid points), the
               5e-5 states continued at 1e-5 (shear.continued), the refined states at
               5e-7 ... 5e-12 (rule refine), and the ladder rungs of bench/dgamma-ladder.sh
               (RESULTS/ladder/: the 1e-5 states continued at 2.5e-6), at each --phi
  tol          the contact tolerance: 1e-5 (the paper's), 2.5e-5, 1e-4, 3e-4, and the one
               `gofr --find-tol` reads off g(r) at each density
  compression  the paper's compression by 1 + tol: force-bearing contacts after compressing and
               re-minimising (aqs-shear --strain 0 --contacts tol), against the geometric count
               (equal, by construction, to the contacts of the rescaled configuration itself)
  window       the strain window of the snapshots (first and second half of the steady part)

Usage: bench/z_offset.py RESULTS_DIR OUT.csv [--phi 0.58 ...] [--tol-only 0.50 ...]
(tools from bin/ on PATH). --tol-only densities get the g(r) tolerance row only.
Writes one row per (experiment, phi, variant): experiment, phi, variant, Z, Z_err, configs, note.
Every row of validation/n2000/z_offset.csv comes from this script (validation/n2000/README.md)."""
import argparse
import csv
import glob
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import sjio  # noqa: E402

TOL = 1e-5


def point(phi, dg):
    return "n~%s/phi~%s/dgamma~%s/mu~0/damping~0" % (ARGS.n, phi, dg)


def dgamma_key(path):
    return float(re.search(r"dgamma~([^/]+)", path).group(1))


def seed_mean_err(per_file, key="Z", frames=None):
    """Mean over seeds of the per-seed means, and its standard error (seeds are independent;
    snapshots of one run are not)."""
    by = {}
    for r in per_file:
        if frames is None or r["frame"] in frames:
            by.setdefault(r["file"], []).append(r[key])
    m = [sum(v) / len(v) for v in by.values()]
    if not m:
        return float("nan"), float("nan"), 0
    mu = sum(m) / len(m)
    err = math.sqrt(sum((x - mu) ** 2 for x in m) / (len(m) - 1) / len(m)) if len(m) > 1 else float("nan")
    return mu, err, sum(len(v) for v in by.values())


def fabric(paths, tol, frames="all"):
    out = subprocess.run(["fabric", "--tol", repr(tol), "--rattlers", "table1", "--frames", frames,
                          "--format", "json"] + paths, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def shear_entries(path):
    """The aqs-shear records of the file's provenance chain (scripts/sjio.py), oldest first."""
    return [e for e in sjio.State(path).provenance if e.get("tool") == "aqs-shear"]


def states(res, phi, dg):
    return sorted(glob.glob(os.path.join(res, "shear", point(phi, dg), "seed~*.h5md")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results")
    ap.add_argument("out")
    ap.add_argument("--phi", nargs="+", default=["0.58"])
    ap.add_argument("--tol-only", nargs="*", default=[], help="densities with the g(r) tolerance row only")
    ap.add_argument("--n", default="2000")
    ap.add_argument("--dgamma", default="5e-5", help="the main strain step (the states of Table I)")
    global ARGS
    a = ARGS = ap.parse_args()
    rows = []

    def gofr_tol_row(phi, main_states):
        g = subprocess.run(["gofr", "--log-bins", "--find-tol"] + main_states, capture_output=True, text=True)
        found = json.loads(g.stderr.strip().splitlines()[-1])["error"] if g.returncode == 0 else {}
        if found.get("tol_found"):
            tol = found["tol"]
            z, e, k = seed_mean_err(fabric(main_states, tol)["per_file"])
            add("tol", phi, "tol from g(r) = %.3g" % tol, z, e, k, "gofr --find-tol")

    def add(exp, phi, variant, z, e, k, note=""):
        rows.append({"experiment": exp, "phi": phi, "variant": variant, "Z": "%.4f" % z, "Z_err": "%.4f" % e,
                     "configs": k, "note": note})
        print("%-12s %s %-28s Z = %.4f +- %.4f (%d) %s" % (exp, phi, variant, z, e, k, note), file=sys.stderr)

    for phi in a.phi:
        # d_gamma: every grid point at this phi (a full run from the fluid, or a continuation of
        # the main states: its provenance has two aqs-shear entries), the ladder rungs, and the
        # refined states below the main ones.
        for p in sorted(glob.glob(os.path.join(a.results, "shear", point(phi, "*"))), key=dgamma_key):
            dg = re.search(r"dgamma~([^/]+)", p).group(1)
            s = states(a.results, phi, dg)
            if not s:
                continue
            runs = shear_entries(s[0])
            if len(runs) > 1:
                how = "the %s states continued, strain %s" % (a.dgamma, runs[-1]["options"]["strain"])
            else:
                how = "full run from the fluid" + (", the paper's step" if dg == a.dgamma else "")
            z, e, k = seed_mean_err(fabric(s, TOL)["per_file"])
            add("dgamma", phi, "d_gamma = %s (%s)" % (dg, how), z, e, k, "steady snapshots, %d seeds" % len(s))
        for p in sorted(glob.glob(os.path.join(a.results, "ladder", "n~%s" % a.n, "phi~%s" % phi, "from~*",
                                               "dgamma~*"))):
            s = sorted(glob.glob(os.path.join(p, "seed~*.h5md")))
            if not s:
                continue
            frm, dg = re.search(r"from~([^/]+)/dgamma~([^/]+)$", p).groups()
            opts = shear_entries(s[0])[-1]["options"]
            pf = fabric(s, TOL)["per_file"]
            z, e, k = seed_mean_err(pf)
            more = ", ".join("%s %.4f +- %.4f" % ((name,) + seed_mean_err(pf, key)[:2])
                             for key, name in [("rattler_fraction", "rattler fraction"), ("Z_non_rattler", "Z_NR"),
                                               ("Q6", "Q6")])
            add("dgamma", phi, "d_gamma = %s (the %s states continued, strain %s)" % (dg, frm, opts["strain"]), z, e,
                k, "bench/dgamma-ladder.sh, %d seeds; snapshots from %s every %s; %s"
                % (len(s), opts["snapshot-from"], opts["snapshot-every"], more))
        refined = {}
        for p in glob.glob(os.path.join(a.results, "refine", point(phi, a.dgamma), "seed~*", "dg~*.h5md")):
            refined.setdefault(re.search(r"dg~([^/]+)\.h5md$", p).group(1), []).append(p)
        for dg, ps in sorted(refined.items(), key=lambda kv: -float(kv[0])):
            strain = shear_entries(ps[0])[-1]["options"]["strain"]
            z, e, k = seed_mean_err(fabric(sorted(ps), TOL, "last")["per_file"])
            add("refine", phi, "refined to d_gamma = %s for strain %s (config refine)" % (dg, strain), z, e, k,
                "final frame per seed")
        main_states = states(a.results, phi, a.dgamma)
        if not main_states:
            continue
        # tol: fixed values, and the one read off g(r).
        for tol in [1e-5, 2.5e-5, 1e-4, 3e-4]:
            z, e, k = seed_mean_err(fabric(main_states, tol)["per_file"])
            add("tol", phi, "tol = %g" % tol, z, e, k)
        gofr_tol_row(phi, main_states)
        # Compression by 1 + tol: geometric neighbours vs force-bearing contacts after re-minimising.
        with tempfile.TemporaryDirectory() as tmp:
            fb, geo = [], []
            for s in main_states:
                r = subprocess.run("sj-convert --frame -1 --format h5md %s | aqs-shear --strain 0 --contacts %g "
                                   "--ftol 1e-12 --checkpoint-every 0 - -o %s" % (s, TOL, os.path.join(tmp, "c.h5")),
                                   shell=True, check=True, capture_output=True, text=True)
                c = json.loads(r.stderr.strip().splitlines()[-1])["work"]["contacts"]
                fb.append(c["z_force_bearing"]), geo.append(c["z_geometric_before"])
            for name, zs in [("force-bearing after 1+tol and re-minimising", fb),
                             ("geometric r < sigma + tol (= forces on the rescaled state)", geo)]:
                mu = sum(zs) / len(zs)
                err = math.sqrt(sum((x - mu) ** 2 for x in zs) / (len(zs) - 1) / len(zs)) if len(zs) > 1 else float("nan")
                add("compression", phi, name, mu, err, len(zs), "final frame per seed (aqs-shear --contacts)")
        # Strain window: the two halves of the steady snapshots.
        pf = fabric(main_states, TOL)["per_file"]
        nf = max(r["frame"] for r in pf) + 1
        for name, fr in [("first half of the snapshots", range(0, nf // 2)), ("second half", range(nf // 2, nf))]:
            z, e, k = seed_mean_err(pf, frames=set(fr))
            add("window", phi, name, z, e, k)
    for phi in a.tol_only:
        main_states = states(a.results, phi, a.dgamma)
        if main_states:
            gofr_tol_row(phi, main_states)
    tmp = a.out + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["experiment", "phi", "variant", "Z", "Z_err", "configs", "note"])
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, a.out)


main()
