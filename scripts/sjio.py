"""sjio: read shearjam's particle files (H5MD) from Python.

    import sjio
    s = sjio.State("steady.h5md")
    s.n, s.n_frames, s.diameter           # particles, frames, diameters [N]
    fr = s.frame(-1)                      # Frame(step, time, strain, edges [3,3] rows a b c, positions [N,3], velocities)
    atoms = s.atoms(-1)                   # ase.Atoms: cell = box rows, pbc, arrays["radius"]
    pairs, data = s.contacts()            # [M,2] index pairs of the last frame, {"force": [M], ...}
    step, time, value = s.series("shear_stress_before")   # a recorded series, full resolution
    z = s.observable("contact_number")    # one value per frame, aligned with s.frame(k)
    s.provenance                          # list of records (tool, options, result, ...), oldest first
    s.options("aqs-shear")                # the options of the last aqs-shear record
    s.state                               # {"complete": True/False/None, "recorded_by": tool, "stopped": why}

Choosing files by what they hold rather than by their position in a list:

    sjio.select(paths, phi=0.61)                  # files whose parameters match (see State.parameters)
    sjio.one(paths, phi=0.61, seed=2)             # the one such file (ValueError if none or several)
    sjio.group_by(paths, "phi")                   # {0.61: [paths...], ...}

Reads files written by 0.1 too (series in /observables, three angular velocity scalars).
Units are the model's reduced units (sigma, epsilon, tau): each dataset's `reduced_unit`
attribute names its unit (see the README, "Particle files"); there are no `unit` labels.
Needs h5py and numpy; ase only for State.atoms.
"""
import json
import sys
import math
import re
from collections import namedtuple

import h5py
import numpy as np

Frame = namedtuple("Frame", "step time strain edges positions velocities")

__all__ = ["State", "Frame", "select", "one", "group_by", "path_parameters"]


class State:
    """One particle file. Opens it, reads what is asked, and closes it again (no handle kept)."""

    def __init__(self, path):
        self.path = str(path)
        with h5py.File(self.path, "r") as f:
            if "particles" not in f:
                raise ValueError("%s: not an H5MD particle file (no /particles)" % self.path)
            groups = list(f["particles"])
            # /particles/trajectory after 0.2.0 (the one group), /particles/all up to 0.2.0
            self._group = next(("particles/" + g for g in ("trajectory", "all") if g in groups), "particles/" + groups[0])
            g = f[self._group]
            self.n = g["position/value"].shape[-2]
            self.n_frames = g["position/value"].shape[0] if g["position/value"].ndim == 3 else 1
            self.diameter = g["diameter"][()] if "diameter" in g else np.ones(self.n)
            self._series_group = "series" if "series" in f else "observables"
            self.provenance = json.loads(f["parameters/provenance"][()]) if "parameters/provenance" in f else []
            if isinstance(self.provenance, dict):
                self.provenance = [self.provenance]

    # ---- frames ----
    def frame(self, k=-1):
        with h5py.File(self.path, "r") as f:
            g = f[self._group]
            k = range(self.n_frames)[k]
            pos = g["position/value"]
            positions = pos[k] if pos.ndim == 3 else pos[()]
            step = int(g["position/step"][k]) if "position/step" in g else 0
            time = float(g["position/time"][k]) if "position/time" in g else 0.0
            edges = g["box/edges/value"]
            edges = edges[k] if edges.ndim == 3 else edges[()]
            if edges.ndim == 1:
                edges = np.diag(edges)
            strain = (float(g["box/shear_strain/value"][k]) if "box/shear_strain" in g
                      else float(edges[2, 0] / edges[2, 2]))
            velocities = g["velocity/value"][k] if "velocity" in g else None
        return Frame(step, time, strain, edges, positions, velocities)

    def frames(self):
        return [self.frame(k) for k in range(self.n_frames)]

    def atoms(self, k=-1):
        """Frame k as ase.Atoms (species X, ASE's dummy atom; radius per atom; periodic)."""
        import ase
        fr = self.frame(k)
        a = ase.Atoms(symbols="X%d" % self.n, positions=fr.positions, cell=fr.edges, pbc=True)
        a.set_array("radius", 0.5 * np.asarray(self.diameter, dtype=float))
        if fr.velocities is not None:
            a.set_velocities(fr.velocities)
        a.info.update(step=fr.step, time=fr.time, shear_strain=fr.strain)
        return a

    def per_particle(self, name, k=-1):
        """A per-particle quantity of frame k: contacts, free_volume, angular_velocity [N,3], ..."""
        with h5py.File(self.path, "r") as f:
            g = f[self._group]
            if name == "angular_velocity" and name not in g and "angular_velocity_x" in g:  # files of 0.1
                return np.stack([g["angular_velocity_%s/value" % c][range(self.n_frames)[k]] for c in "xyz"], axis=-1)
            return g[name + "/value"][range(self.n_frames)[k]]

    # ---- contacts, series, observables ----
    def contacts(self):
        """(pairs [M,2], {name: [M]}) of the last frame; empty when the file has none."""
        with h5py.File(self.path, "r") as f:
            if "connectivity/contacts" not in f:
                return np.zeros((0, 2), dtype=int), {}
            data = {k: v[()] for k, v in f["connectivity/contact_data"].items()} if "connectivity/contact_data" in f else {}
            return f["connectivity/contacts"][()], data

    def series_names(self):
        with h5py.File(self.path, "r") as f:
            return sorted(f[self._series_group]) if self._series_group in f else []

    def series(self, name):
        """(step, time, value) of a recorded series at full resolution. For aqs-shear, time is the strain."""
        with h5py.File(self.path, "r") as f:
            g = f[self._series_group][name]
            return g["step"][()], g["time"][()], g["value"][()]

    def observable(self, name):
        """One value per frame (row k belongs to frame k): the series at the frames' steps."""
        if name == "shear_strain":
            return np.array([self.frame(k).strain for k in range(self.n_frames)])
        step, _, value = self.series(name)
        with h5py.File(self.path, "r") as f:
            frames = f[self._group]["position/step"][()]
        rows = {int(s): i for i, s in enumerate(step)}  # the last row of a step recorded twice
        missing = [int(s) for s in frames if int(s) not in rows]
        if missing:
            raise KeyError("%s: series %s has no row at the steps %s of the frames" % (self.path, name, missing))
        return value[[rows[int(s)] for s in frames]]

    # ---- provenance ----
    def record(self, tool=None):
        """The last provenance record (of `tool`, when given)."""
        recs = [r for r in self.provenance if tool is None or r.get("tool") == tool]
        if not recs:
            raise KeyError("%s: no provenance record of %s" % (self.path, tool))
        return recs[-1]

    def options(self, tool=None):
        return self.record(tool).get("options", {})

    @property
    def state(self):
        """Whether the state is finished: the latest record with result.state decides (None: not recorded)."""
        for r in reversed(self.provenance):
            st = r.get("result", {}).get("state") if isinstance(r.get("result"), dict) else None
            if isinstance(st, dict):
                return {"complete": st.get("complete") is True, "recorded_by": r.get("tool", ""),
                        "stopped": st.get("stopped", "")}
        return {"complete": None, "recorded_by": "", "stopped": ""}

    def parameters(self):
        """What identifies this state: n, phi (from the box and diameters), and the recorded options
        seed, dgamma, mu, damping (of the tools that made it) where present; also any key~value
        parts of the path (results/shear/n~64/phi~0.50/... -> n, phi, ...), which win."""
        fr = self.frame(-1)
        volume = abs(np.linalg.det(fr.edges))
        d = np.asarray(self.diameter, dtype=float)
        p = {"n": self.n, "phi": float(np.pi / 6 * np.sum(d ** 3) / volume), "strain": fr.strain}
        for rec in self.provenance:
            opts = rec.get("options", {}) if isinstance(rec, dict) else {}
            for key in ("seed", "dgamma", "mu", "damping"):
                if key in opts and opts[key] not in (None, ""):
                    p[key] = _number(opts[key])
        p.update(path_parameters(self.path))
        return p


def _number(x):
    """'64' -> 64, '0.50' -> 0.5, '1e-3' -> 0.001; anything else unchanged."""
    if isinstance(x, (int, float)):
        return x
    for kind in (int, float):
        try:
            return kind(str(x))
        except ValueError:
            pass
    return x


def path_parameters(path):
    """key~value parts of a path: 'results/shear/n~64/phi~0.50/seed~1.h5md' -> {n: 64, phi: 0.5, seed: 1}.
    Also the older spellings N64, phi0.61, seed1, gamma0.5."""
    p = {}
    for part in re.split(r"[/_]", re.sub(r"\.(h5md|h5|csv|json|xyz)$", "", str(path))):
        m = re.fullmatch(r"([A-Za-z]+)~(.+)", part) or re.fullmatch(r"(N|phi|seed|gamma)([0-9.eE+-]+)", part)
        if m:
            p[m.group(1).lower()] = _number(m.group(2))
    return p


def _matches(have, want):
    for key, value in want.items():
        if key not in have:
            return False
        a, b = have[key], value
        if isinstance(a, (int, float)) and isinstance(b, (int, float, str)):
            try:
                if not math.isclose(float(a), float(b), rel_tol=1e-6, abs_tol=1e-12):
                    return False
            except ValueError:
                return False
        elif str(a) != str(b):
            return False
    return True


def _parameters(path):
    path = str(path)
    if path.endswith((".h5md", ".h5")):
        try:
            return State(path).parameters()
        except (OSError, ValueError, KeyError):
            pass
    return path_parameters(path)


def select(paths, **want):
    """The paths whose parameters match every key=value given (numbers compared with a relative
    tolerance of 1e-6): the path's key~value parts when they name every key asked for, else
    State.parameters of the file (.h5md or .h5)."""
    out = []
    for p in paths:
        have = path_parameters(p)
        if not all(k in have for k in want):
            have = _parameters(p)
        if _matches(have, want):
            out.append(p)
    return out


def one(paths, **want):
    """The single path select() finds; ValueError naming what was asked when there is none or
    more than one (a figure would otherwise draw the wrong file or silently pool two)."""
    found = select(paths, **want)
    if len(found) != 1:
        asked = ", ".join("%s=%s" % kv for kv in sorted(want.items()))
        raise ValueError("%d input files match %s (expected one): %s" % (len(found), asked, found or list(paths)))
    return found[0]


def group_by(paths, key):
    """{value of `key`: [paths]} in order of first appearance; paths without the key are left out."""
    out = {}
    for p in paths:
        v = _parameters(p).get(key)
        if v is not None:
            out.setdefault(v, []).append(p)
    return out


def log_to_rule(smk):
    """A rule's script: its warnings and tracebacks into the rule's log file (when it has one)."""
    if getattr(smk, "log", None):
        sys.stderr = open(smk.log[0], "w")


def none_to_nan(x):
    """fabric writes null where a mean or error is undefined (no non-rattlers, one sample)."""
    return float("nan") if x is None else x


def wilson(k, n, z=1.0):
    """The Wilson score interval (lo, hi) of k successes in n trials, z standard errors wide
    (z = 1: one standard error; 1.96: 95 %). Unlike the binomial error it is not empty at k = 0
    or k = n. NaNs for n = 0."""
    if n == 0:
        return float("nan"), float("nan")
    p, d = k / n, 1 + z * z / n
    c, h = (p + z * z / (2 * n)) / d, z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)
