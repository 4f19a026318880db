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
