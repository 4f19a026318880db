"""Where a piecewise-linear y(phi) first crosses a level (the Z = 4 and the percolation
crossings), and its standard error from resampling every y within its error (normal, fixed
RNG seed): shared by collect_reference.py and fidelity_error_bounds.py."""
import math
import random


def first_crossing(xs, ys, level):
    """phi where the line through (xs, ys) first reaches `level`; None if it does not."""
    for i in range(len(xs) - 1):
        a, b = ys[i] - level, ys[i + 1] - level
        if a != b and a * b <= 0 and not (a == 0 and i > 0):
            return xs[i] + (xs[i + 1] - xs[i]) * a / (a - b)
    return None


def crossing(xs, ys, errs, level, draws=2000, with_fraction=False):
    """(crossing, standard error), (None, None) if it does not cross; with_fraction also the
    fraction of the redraws that cross at all (the error is conditional on crossing)."""
    x0 = first_crossing(xs, ys, level)
    if x0 is None:
        return (None, None, 0.0) if with_fraction else (None, None)
    rng = random.Random(1)
    got = [c for c in (first_crossing(xs, [y + rng.gauss(0, e) for y, e in zip(ys, errs)], level)
                       for _ in range(draws)) if c is not None]
    fraction = len(got) / draws if draws else 0.0
    if len(got) < 2:
        err = float("nan")
    else:
        m = sum(got) / len(got)
        err = math.sqrt(sum((g - m) ** 2 for g in got) / (len(got) - 1))
    return (x0, err, fraction) if with_fraction else (x0, err)


def fit_crossing(xs, ys, errs, level, degree, draws=2000):
    """Where a weighted least-squares polynomial of `degree` through all (xs, ys) reaches `level`
    (the root inside [min xs, max xs]; None if none), with its standard error from redrawing
    every y within its error (normal, fixed RNG seed) and refitting, and chi^2 per degree of
    freedom of the fit (near 1: the polynomial describes the points within their errors).
    Returns (crossing, error, chi2_per_dof)."""
    import numpy as np
    x, y, e = np.asarray(xs, float), np.asarray(ys, float), np.asarray(errs, float)
    x0 = x.mean()  # centred, for a well-conditioned fit

    def root(yy):
        c = np.polyfit(x - x0, yy, degree, w=1 / e)
        r = [t.real + x0 for t in np.roots(np.polysub(c, [level])) if abs(t.imag) < 1e-12]
        r = [t for t in r if x.min() <= t <= x.max()]
        return (min(r) if r else None), c

    best, c = root(y)
    if best is None:
        return None, None, None
    dof = len(x) - degree - 1
    chi2 = float((((np.polyval(c, x - x0) - y) / e) ** 2).sum() / dof) if dof > 0 else float("nan")
    rng = np.random.default_rng(1)
    got = [r for r in (root(y + rng.normal(0, e))[0] for _ in range(draws)) if r is not None]
    err = float(np.std(got, ddof=1)) if len(got) > 1 else float("nan")
    return float(best), err, chi2
