#!/usr/bin/python3
"""Issue 28, experiment 3: which Q6 estimator, if any, gives Table I's Q6 column (ours is
1.5-2x the paper's from 0.56 up with the contact bonds)?

On the same snapshots, every estimator is computed from one set of periodic images (the
Lees-Edwards box's rows, a skin of SKIN sigma), so they differ only in the definition:
  contacts      bonds r < sigma + tol, averaged over bonds (Table I's, as gofr/fabric compute it)
  contacts_pa   the same bonds, q6m(i) averaged over each sphere's bonds first, then over the
                spheres that have a bond (particle-averaged global Q6)
  nn12          the 12 nearest neighbours of every sphere (bond-averaged; a pair counts once
                per sphere that lists it)
  voronoi       the Voronoi (Delaunay) neighbours, bond-averaged
  voronoi_area  the same, each bond weighted by its Voronoi facet area (Mickel et al. 2013)
For each: the per-configuration mean, its error with the seed as the independent unit (the
snapshots of one run are correlated), the lab-frame coherent part (|<q6m>| over all
configurations of a density, bias-corrected for the finite number of configurations) and the
part that varies between configurations, sqrt(<Q6^2> - Q6_coherent^2). A shear-set
anisotropy is the same in every run (the shear axes are fixed) and survives the lab-frame
average; crystallites or finite-N noise do not.

Usage: bench/q6_estimators.py [--tol 1e-5] [--skin 2.5] [--frames all|last] FILE...
  FILE: aqs-shear outputs (H5MD); the density and seed are read from the path
  (phi~PHI/seed~S) or the provenance. CSV on stdout, one row per (N, phi, estimator)."""
import argparse
import math
import re
import sys
from collections import defaultdict

import h5py
import numpy as np
from scipy.spatial import Delaunay, Voronoi, cKDTree
from scipy.special import sph_harm

PAPER_Q6 = {"0.45": 0.049, "0.50": 0.054, "0.54": 0.052, "0.56": 0.038, "0.58": 0.028, "0.59": 0.027,
            "0.61": 0.025, "0.627": 0.023}
ESTIMATORS = ["contacts", "contacts_pa", "nn12", "voronoi", "voronoi_area"]


def images(x, h, skin):
    """The spheres and their periodic images within skin (in length) of the cell. Returns the
    points, for each the index of the sphere it images, the index of each sphere's own point
    (the zero shift) and the wrapped positions."""
    inv = np.linalg.inv(h)
    s = x @ inv
    s -= np.floor(s)
    # skin in fractional units along each cell vector: distance between opposite faces
    heights = 1.0 / np.linalg.norm(inv, axis=0)
    fs = skin / heights
    pts, idx, start, home = [], [], 0, None
    for a in (-1, 0, 1):
        for b in (-1, 0, 1):
            for c in (-1, 0, 1):
                t = s + np.array([a, b, c], float)
                keep = np.all((t > -fs) & (t < 1 + fs), axis=1)
                if a == b == c == 0:
                    home = start + np.arange(len(s))  # every sphere is inside its own cell
                pts.append(t[keep] @ h)
                idx.append(np.nonzero(keep)[0])
                start += int(keep.sum())
    return np.concatenate(pts), np.concatenate(idx), home, s @ h


def ylm(u):
    """Y6m(u) for m = -6..6, one row per bond."""
    theta = np.arccos(np.clip(u[:, 2], -1, 1))
    ph = np.arctan2(u[:, 1], u[:, 0])
    return np.stack([sph_harm(m, 6, ph, theta) for m in range(-6, 7)], axis=1)


def q6_of(qm):
    return math.sqrt(4 * math.pi / 13 * float((np.abs(qm) ** 2).sum()))


def polygon_area(p):
    """Area of a planar convex polygon given its vertices in any order."""
    c = p.mean(0)
    n = np.cross(p[1] - p[0], p[2] - p[0])
    if np.linalg.norm(n) < 1e-14:
        for k in range(3, len(p)):
            n = np.cross(p[1] - p[0], p[k] - p[0])
            if np.linalg.norm(n) > 1e-14:
                break
    n /= np.linalg.norm(n)
    e1 = p[0] - c
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    ang = np.arctan2((p - c) @ e2, (p - c) @ e1)
    q = p[np.argsort(ang)]
    return 0.5 * abs(float(np.dot(n, np.cross(q, np.roll(q, -1, axis=0)).sum(0))))


def estimators(x, h, d, tol, skin):
    """{estimator: the 13 bond averages <Y6m>} for one configuration."""
    n = len(x)
    pts, owner, home, xw = images(x, h, skin)
    tree = cKDTree(pts)
    out = {}
    # contacts: pairs (i < owner) at r < (d_i + d_j)/2 + tol
    dmax = d.max()
    pairs = tree.query_ball_point(xw, dmax + tol)
    bi, bu = [], []
    for i in range(n):
        for k in pairs[i]:
            j = owner[k]
            if k == home[i]:
                continue
            r = pts[k] - xw[i]
            dist = math.sqrt(float(r @ r))
            if dist < 0.5 * (d[i] + d[j]) + tol:
                bi.append(i), bu.append(r / dist)
    bi = np.array(bi)
    y = ylm(np.array(bu))
    out["contacts"] = y.mean(0)  # each pair twice (i->j, j->i): Y6m(-u) = Y6m(u), same mean
    per = np.zeros((n, 13), complex)
    np.add.at(per, bi, y)
    cnt = np.bincount(bi, minlength=n)
    has = cnt > 0
    out["contacts_pa"] = (per[has] / cnt[has, None]).mean(0)
    # 12 nearest neighbours of each sphere (the query's first hit is the sphere itself)
    dist, k = tree.query(xw, 13)
    u = pts[k[:, 1:]] - xw[:, None, :]
    u = u.reshape(-1, 3) / dist[:, 1:].reshape(-1, 1)
    out["nn12"] = ylm(u).mean(0)
    # Voronoi neighbours: Delaunay edges from the real spheres
    tri = Delaunay(pts)
    indptr, nb = tri.vertex_neighbor_vertices
    first = {i: int(home[i]) for i in range(n)}
    vi, vu, va = [], [], []
    for i in range(n):
        p0 = first[i]
        for q in nb[indptr[p0]:indptr[p0 + 1]]:
            r = pts[q] - pts[p0]
            dd = math.sqrt(float(r @ r))
            vi.append(i), vu.append(r / dd)
    yv = ylm(np.array(vu))
    out["voronoi"] = yv.mean(0)
    # facet areas from the Voronoi diagram of the same points (scipy's Qhull): ridge (p0, q)
    vor = Voronoi(pts)
    ridge = {}
    realset = {first[i]: i for i in range(n)}
    for (a_, b_), verts in zip(vor.ridge_points, vor.ridge_vertices):
        if -1 in verts:
            continue
        for p_, q_ in ((a_, b_), (b_, a_)):
            if p_ in realset:
                ridge[(p_, q_)] = polygon_area(vor.vertices[verts])
    wsum, acc = 0.0, np.zeros(13, complex)
    for i in range(n):
        p0 = first[i]
        for q in nb[indptr[p0]:indptr[p0 + 1]]:
            area = ridge.get((p0, q), 0.0)
            if area == 0.0:
                continue
            r = pts[q] - pts[p0]
            acc += area * ylm((r / math.sqrt(float(r @ r)))[None, :])[0]
            wsum += area
    out["voronoi_area"] = acc / wsum
    return out


def label(path, f):
    m = re.search(r"phi~([0-9.]+)", path)
    s = re.search(r"seed~([0-9]+)", path)
    return (m.group(1) if m else "?"), (s.group(1) if s else path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tol", type=float, default=1e-5)
    ap.add_argument("--skin", type=float, default=2.5)
    ap.add_argument("--frames", choices=["all", "last"], default="all")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    # (n, phi) -> estimator -> list of (seed, 13-vector)
    data = defaultdict(lambda: defaultdict(list))
    for path in a.files:
        with h5py.File(path, "r") as f:
            p = f["particles/trajectory"]
            d = np.asarray(p["diameter"]["value"][-1] if isinstance(p["diameter"], h5py.Group) else p["diameter"])
            xs, hs = p["position/value"], p["box/edges/value"]
            phi, seed = label(path, f)
            frames = range(xs.shape[0]) if a.frames == "all" else [xs.shape[0] - 1]
            for k in frames:
                h = np.asarray(hs[k])
                h = np.diag(h) if h.ndim == 1 else h
                est = estimators(np.asarray(xs[k]), h, d, a.tol, a.skin)
                for name, qm in est.items():
                    data[(len(d), phi)][name].append((seed, qm))
        print("q6_estimators: %s done" % path, file=sys.stderr)
    print("n,phi,estimator,configurations,seeds,q6,q6_err,coherent,varying,paper")
    for (n, phi), byest in sorted(data.items(), key=lambda t: (t[0][0], float(t[0][1]))):
        for name in ESTIMATORS:
            rows = byest[name]
            q6s = np.array([q6_of(q) for _, q in rows])
            seeds = sorted({s for s, _ in rows})
            means = [q6s[[i for i, (s, _) in enumerate(rows) if s == sd]].mean() for sd in seeds]
            err = np.std(means, ddof=1) / math.sqrt(len(means)) if len(means) > 1 else float("nan")
            qm = np.array([q for _, q in rows])
            m = len(rows)
            # E|mean|^2 = |coherent|^2 + <|q - coherent|^2> / m: remove the finite-sample part
            mean_sq = float((np.abs(qm.mean(0)) ** 2).sum())
            each_sq = float((np.abs(qm) ** 2).sum(1).mean())
            coh_sq = max(0.0, (m * mean_sq - each_sq) / (m - 1)) if m > 1 else float("nan")
            coherent = math.sqrt(4 * math.pi / 13 * coh_sq)
            varying = math.sqrt(max(0.0, float((q6s ** 2).mean()) - coherent ** 2))
            paper = PAPER_Q6.get(phi)
            print("%d,%s,%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%s" % (n, phi, name, m, len(seeds), q6s.mean(), err, coherent,
                                                             varying, "" if paper is None else paper))


if __name__ == "__main__":
    main()
