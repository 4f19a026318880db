#!/usr/bin/python3
"""Is the global Q6 of the sheared steady states order that moves with each configuration
(crystallites, finite-N noise) or a fixed anisotropy of the bond directions set by the shear
(issue 16: our Q6 at phi >= 0.56 is 1.5-2x the paper's)? The shear axes are the same in every
run, so a shear-set l = 6 anisotropy survives when the bond averages <Y6m> of independent
configurations are averaged in the lab frame (Q6_coherent ~ Q6 per frame); order that differs
from one configuration to the next averages out (Q6_coherent ~ Q6 / sqrt(configurations)).

Contact bonds r < sigma + tol of every snapshot (minimum image in the Lees-Edwards box).
Usage: bench/q6_coherence.py [--tol 1e-5] FILE...   (aqs-shear outputs; all frames used)
Prints: configurations, mean per-frame Q6, Q6 of the lab-frame mean of <Y6m> over all of them,
Q6 / sqrt(configurations) (what the coherent value would be for incoherent order), and the
part that varies between configurations, sqrt(<Q6^2> - Q6_coherent^2)."""
import argparse
import math

import h5py
import numpy as np
from scipy.special import sph_harm


def bonds(x, h, d, tol):
    """Unit vectors of the pairs closer than (d_i + d_j)/2 + tol (each pair once)."""
    inv = np.linalg.inv(h)
    s = x @ inv
    out = []
    for i in range(len(x) - 1):
        ds = s[i + 1:] - s[i]
        ds -= np.round(ds)
        r = ds @ h
        dist = np.sqrt((r * r).sum(1))
        cut = 0.5 * (d[i] + d[i + 1:]) + tol
        hit = dist < cut
        out.append(r[hit] / dist[hit, None])
    return np.concatenate(out)


def ylm_mean(u):
    """<Y6m(u)> over the bonds, m = -6..6."""
    theta = np.arccos(np.clip(u[:, 2], -1, 1))
    phi = np.arctan2(u[:, 1], u[:, 0])
    return np.array([sph_harm(m, 6, phi, theta).mean() for m in range(-6, 7)])


def q6(q):
    return math.sqrt(4 * math.pi / 13 * float((np.abs(q) ** 2).sum()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tol", type=float, default=1e-5)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    per, weights, q6s = [], [], []
    for path in a.files:
        with h5py.File(path, "r") as f:
            p = f["particles/trajectory"]
            d = np.asarray(p["diameter"]["value"][-1] if isinstance(p["diameter"], h5py.Group) else p["diameter"])
            xs, hs = p["position/value"], p["box/edges/value"]
            for k in range(xs.shape[0]):
                h = np.asarray(hs[k])
                h = np.diag(h) if h.ndim == 1 else h
                u = bonds(np.asarray(xs[k]), h, d, a.tol)
                q = ylm_mean(u)
                per.append(q), weights.append(len(u)), q6s.append(q6(q))
    w = np.array(weights, float)
    coherent = (np.array(per) * w[:, None]).sum(0) / w.sum()
    n = len(per)
    print("configurations %d, bonds per configuration %.0f" % (n, w.mean()))
    print("Q6 per configuration: mean %.4f (min %.4f, max %.4f)" % (np.mean(q6s), min(q6s), max(q6s)))
    print("Q6 of the lab-frame mean of <Y6m>: %.4f (incoherent order would give ~%.4f)" % (q6(coherent),
                                                                                           np.mean(q6s) / math.sqrt(n)))
    # |<Y>_k|^2 = |coherent|^2 + |<Y>_k - coherent|^2 on average: the part that changes from one
    # configuration to the next.
    varying = math.sqrt(max(0.0, float(np.mean(np.array(q6s) ** 2)) - q6(coherent) ** 2))
    print("configuration-to-configuration part sqrt(<Q6^2> - Q6_coherent^2): %.4f" % varying)


main()
