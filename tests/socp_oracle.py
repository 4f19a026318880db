#!/usr/bin/python3
"""An independent oracle for force-balance: frictional force balance in the exact Coulomb cone
by an interior-point second-order-cone solver (cvxopt's conelp, Debian python3-cvxopt), on the
contacts of a particle file, written from the problem's definition and nothing of the tool's.

  socp_oracle.py FILE MU [MU ...]         per mu: "MU feasible|infeasible" (one line each)
  socp_oracle.py FILE --bisect LO HI R    mu_min by bisection in log mu on [LO, HI] to HI/LO <= 1+R

The problem: per contact c between spheres i and j (normal n from i to j, tangents t1, t2) a
force f = f_n n + f_t1 t1 + f_t2 t2 on j (-f on i), with zero net force and zero net torque /
radius (-n x f_t on both spheres) on every sphere, |f_t| <= mu f_n, and sum f_n = the number of
contacts. Every contact of the file is kept and no sphere removed: a sphere no network can load
forces its contacts to zero, so the question "does a loaded network exist" is the tool's with its
rattlers removed (its rule at mu > 0 removes only spheres with fewer than 2 contacts). The
balance equations are solved exactly by parametrising f = N y over a basis N of the null space of
the equilibrium matrix (SVD), which leaves the cones and the one load row for the SOCP.
"""
import sys

import h5py
import numpy as np
from cvxopt import matrix, solvers


def read_contacts(path):
    """Positions, box, contact pairs and their unit normals (minimum image in the box)."""
    if path.endswith(".xyz"):
        raise SystemExit("socp_oracle: give an H5MD file with connectivity/contacts")
    with h5py.File(path, "r") as f:
        x = f["particles/trajectory/position/value"][-1]
        box = f["particles/trajectory/box/edges/value"][-1].T
        pairs = f["connectivity/contacts"][:]
    d = x[pairs[:, 1]] - x[pairs[:, 0]]
    s = d @ np.linalg.inv(box).T
    s -= np.round(s)
    d = s @ box.T
    return len(x), pairs, d / np.linalg.norm(d, axis=1)[:, None]


class Problem:
    def __init__(self, path):
        spheres, pairs, n = read_contacts(path)
        self.contacts = len(pairs)
        # Tangent frames: t1 along the axis least aligned with n, made orthogonal; t2 = n x t1.
        axis = np.eye(3)[np.argmin(np.abs(n), axis=1)]
        t1 = axis - (axis * n).sum(axis=1)[:, None] * n
        t1 /= np.linalg.norm(t1, axis=1)[:, None]
        t2 = np.cross(n, t1)
        a = np.zeros((6 * spheres, 3 * self.contacts))
        for c, (i, j) in enumerate(pairs):
            for k, e in enumerate((n[c], t1[c], t2[c])):
                col = 3 * c + k
                a[3 * j:3 * j + 3, col] += e
                a[3 * i:3 * i + 3, col] -= e
                if k > 0:  # torque / radius of the tangential part, the same on both spheres
                    torque = -np.cross(n[c], e)
                    a[3 * spheres + 3 * j:3 * spheres + 3 * j + 3, col] += torque
                    a[3 * spheres + 3 * i:3 * spheres + 3 * i + 3, col] += torque
        _, sv, vt = np.linalg.svd(a)
        rank = int((sv > 1e-10 * sv[0]).sum())
        self.null = vt[rank:].T  # 3C x nullity, orthonormal columns: every balanced network
        self.load = np.zeros(3 * self.contacts)
        self.load[0::3] = 1.0

    def feasible(self, mu):
        nullity = self.null.shape[1]
        if nullity == 0:
            return False
        load_row = self.load @ self.null
        if np.linalg.norm(load_row) < 1e-12:
            return False  # no balanced network carries a load
        # s = (mu f_n, f_t1, f_t2) per contact in the second-order cone; s = -G y with G = -S N.
        scale = np.ones(3 * self.contacts)
        scale[0::3] = mu
        g = -(scale[:, None] * self.null)
        solvers.options.update({"show_progress": False, "abstol": 1e-10, "reltol": 1e-10, "feastol": 1e-10,
                                "maxiters": 200})
        sol = solvers.conelp(matrix(np.zeros(nullity)), matrix(g), matrix(np.zeros(3 * self.contacts)),
                             {"l": 0, "q": [3] * self.contacts, "s": []}, matrix(load_row[None, :]),
                             matrix([float(self.contacts)]))
        if sol["status"] == "primal infeasible":
            return False
        if sol["status"] != "optimal":
            raise SystemExit("socp_oracle: conelp ended '%s' at mu %g" % (sol["status"], mu))
        f = (self.null @ np.array(sol["x"]).ravel()).reshape(-1, 3)
        # Checked here as the tool checks its own: in the cone to 1e-7 of the mean normal force.
        excess = np.hypot(f[:, 1], f[:, 2]) - mu * f[:, 0]
        if excess.max() > 1e-7 or f[:, 0].min() < -1e-7:
            raise SystemExit("socp_oracle: conelp's network leaves the cone by %g at mu %g" % (excess.max(), mu))
        return True


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    p = Problem(argv[1])
    if argv[2] == "--bisect":
        lo, hi, rtol = map(float, argv[3:6])
        if p.feasible(lo) or not p.feasible(hi):
            raise SystemExit("socp_oracle: [%g, %g] does not bracket mu_min" % (lo, hi))
        while hi > lo * (1 + rtol):
            mid = (lo * hi) ** 0.5
            lo, hi = (lo, mid) if p.feasible(mid) else (mid, hi)
        print("%.6g %.6g" % (lo, hi))
        return
    for mu in argv[2:]:
        print(mu, "feasible" if p.feasible(float(mu)) else "infeasible")


if __name__ == "__main__":
    main(sys.argv)
