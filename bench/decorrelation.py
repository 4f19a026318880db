#!/usr/bin/python3
"""Decorrelation strain of the sheared steady state, from aqs-shear runs (H5MD).

For each (N, phi, d_gamma) group of the run files given: the normalised autocorrelation
C(Delta gamma) of the per-step series (shear stress and energy after the affine step, before
minimisation; the geometric contact number Z) over the steady window of each run, pooled over the runs (each run's own
mean removed), and from it
  gamma_int = d_gamma (1/2 + sum_{k=1}^{M} C(k))   integrated correlation strain, window M
              chosen self-consistently (Sokal: the smallest M >= 6 gamma_int / d_gamma);
  g         = 2 gamma_int                          strain between effectively independent
              samples (the statistical inefficiency, in strain): a window of strain X holds
              X / g independent samples;
  gamma_1/e = the first lag where C < 1/e;
  C(0.1)    = C at the snapshot spacing of config/reference.yaml and config/paper.yaml.
The error of gamma_int is Sokal's estimate sqrt(2 (2M + 1) / n) gamma_int (n: samples pooled).
Subtracting each run's mean biases C low by about g / (window) (runs with window ~1 strain and
g ~ 0.1 underestimate gamma_int by ~10 %).

The steady window of a run starts at its aqs-shear record's --snapshot-from, counted from the
series' first strain (so a run continued from strain 2 with --snapshot-from 0.1 starts at 2.1),
unless --from is given (also counted from the first strain). Files that fail to open (being
written) are skipped with a warning.

  bench/decorrelation.py [--from STRAIN] [--lags 0.05,0.1,0.2] results/shear/n~2000/*/*/mu~0/damping~0/seed~*.h5md
"""
import argparse
import collections
import json
import math
import re
import sys

import h5py
import numpy as np

# Below shear jamming the minimised states are unjammed (energy ~1e-24, stress ~1e-13: the
# minimiser's residual, uncorrelated from step to step), so the structure is read from the
# state after the affine step and before minimisation (stress, energy) and from the geometric
# contacts (gaps < tol, aqs-shear's Z_geometric), which is Table I's Z.
QUANTITIES = [("shear_stress_before", "stress"), ("contact_number_geometric", "Z"), ("energy_before", "energy")]


def run_info(path, f):
    """(n, phi, d_gamma string, start of the steady window in strain) of one run file."""
    prov = json.loads(f["parameters/provenance"][()])
    aqs = [r for r in prov if r.get("tool") == "aqs-shear"][-1]
    m = re.search(r"n~(\d+)/phi~([0-9.]+)/dgamma~([^/]+)/", path)
    if m:
        n, phi, dg = int(m.group(1)), m.group(2), m.group(3)
    else:
        gen = [r for r in prov if r.get("tool") == "gen-hs"]
        n = int(aqs["result"]["work"]["n"])
        phi = gen[0]["options"]["phi"] if gen else "?"
        dg = aqs["options"]["dgamma"]
    return n, phi, dg, float(aqs["options"]["snapshot-from"])


def autocovariance(x, maxlag):
    """Sum over i of x_i x_{i+k} for k = 0 .. maxlag (x: mean removed), by FFT."""
    n = len(x)
    size = 1 << (2 * n - 1).bit_length()
    fx = np.fft.rfft(x, size)
    return np.fft.irfft(fx * np.conj(fx), size)[:maxlag + 1]


def integrated(c, dgamma):
    """gamma_int, window M (steps) by Sokal's rule M >= 6 tau."""
    tau = 0.5
    for m in range(1, len(c)):
        tau += c[m]
        if m >= 6 * tau:
            return tau * dgamma, m, True
    return tau * dgamma, len(c) - 1, False   # window not reached: a lower bound


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("--from", dest="start", type=float, help="steady window from this strain past the series start")
    ap.add_argument("--lags", default="0.05,0.1,0.2", help="strains at which C is printed")
    a = ap.parse_args()
    lags = [float(x) for x in a.lags.split(",")]
    groups = collections.OrderedDict()
    for path in a.files:
        try:
            with h5py.File(path, "r") as f:
                n, phi, dg, start = run_info(path, f)
                if a.start is not None:
                    start = a.start
                series = {}
                for q, _ in QUANTITIES:
                    t = f["series/%s/time" % q][...]
                    v = f["series/%s/value" % q][...]
                    series[q] = v[t >= t[0] + start - 1e-9].astype(float)
        except (OSError, KeyError, IndexError, ValueError) as e:
            print("decorrelation: skipped %s: %s" % (path, e), file=sys.stderr)
            continue
        groups.setdefault((n, phi, dg), []).append(series)
    print("| N | phi | d_gamma | runs | window | quantity | gamma_int | g = 2 gamma_int | gamma_1/e | "
          + " | ".join("C(%g)" % l for l in lags) + " |")
    print("|---:|---|---|---:|---:|---|---:|---:|---:|" + "---:|" * len(lags))
    for (n, phi, dg), runs in sorted(groups.items(), key=lambda kv: (kv[0][0], float(kv[0][2]), kv[0][1])):
        dgamma = float(dg)
        length = min(len(r[QUANTITIES[0][0]]) for r in runs)
        maxlag = length // 2
        for q, label in QUANTITIES:
            acov = np.zeros(maxlag + 1)
            pairs = np.zeros(maxlag + 1)
            samples = 0
            for r in runs:
                x = r[q] - r[q].mean()
                acov += autocovariance(x, maxlag)
                pairs += len(x) - np.arange(maxlag + 1)
                samples += len(x)
            cov = acov / pairs
            if cov[0] <= 0:
                continue
            c = cov / cov[0]
            gint, m, reached = integrated(c, dgamma)
            err = math.sqrt(2.0 * (2 * m + 1) / samples) * gint
            below = np.nonzero(c < 1 / math.e)[0]
            g1e = "%.4f" % (below[0] * dgamma) if len(below) else "> %.2f" % (maxlag * dgamma)
            cells = [str(n), phi, dg, str(len(runs)), "%.2f" % (length * dgamma), label,
                     ("%.4f +- %.4f" if reached else ">= %.4f (window short)") % ((gint, err) if reached else (gint,)), "%.3f" % (2 * gint), g1e]
            for l in lags:
                k = int(round(l / dgamma))
                cells.append("%.2f" % c[k] if k <= maxlag else "-")
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
