"""The power-law tail of a log-binned distribution, as freevol writes P(v_f): a weighted
straight-line fit of log10 P against log10 v over a fixed window of v.

    import powerlaw
    fit = powerlaw.tail_exponent(rows)    # rows: dicts with v, density, density_err
    fit.exponent, fit.error, fit.bins     # P ~ v^-exponent over [fit.v_lo, fit.v_hi]

The window is fixed rather than chosen per curve so that exponents at different densities
are measured over the same decades: 1e-14 to 1e-4 sigma^3 lies inside the straight part of
every N = 2000 steady state (0.45-0.59: free volumes from ~1e-26 to ~1e-2, the large-v_f
roll-off above ~1e-3, round-off gaps below ~1e-20).
Each bin's weight is 1 / (its standard error over samples in log10); bins with no count or no
error are left out. The exponent's error is the fit's standard error scaled by the root of
the reduced chi-square when that exceeds 1 (scatter beyond the bins' own errors)."""
import math
from collections import namedtuple

Fit = namedtuple("Fit", "exponent error bins v_lo v_hi chi2_reduced")

V_LO, V_HI = 1e-14, 1e-4


def tail_exponent(rows, v_lo=V_LO, v_hi=V_HI):
    """Fit P(v) ~ v^-exponent to rows (v, density, density_err) with v_lo <= v <= v_hi."""
    xs, ys, ws = [], [], []
    for r in rows:
        v, d, e = float(r["v"]), float(r["density"]), float(r["density_err"])
        if not (v_lo <= v <= v_hi) or d <= 0 or e <= 0:
            continue
        s = e / (d * math.log(10))   # the standard error of log10 d
        xs.append(math.log10(v)), ys.append(math.log10(d)), ws.append(1 / (s * s))
    if len(xs) < 3:
        return Fit(float("nan"), float("nan"), len(xs), v_lo, v_hi, float("nan"))
    sw = sum(ws)
    mx = sum(w * x for w, x in zip(ws, xs)) / sw
    my = sum(w * y for w, y in zip(ws, ys)) / sw
    sxx = sum(w * (x - mx) ** 2 for w, x in zip(ws, xs))
    slope = sum(w * (x - mx) * (y - my) for w, x, y in zip(ws, xs, ys)) / sxx
    resid = [y - my - slope * (x - mx) for x, y in zip(xs, ys)]
    chi2 = sum(w * r * r for w, r in zip(ws, resid)) / (len(xs) - 2)
    err = math.sqrt(1 / sxx) * math.sqrt(max(chi2, 1.0))
    return Fit(-slope, err, len(xs), v_lo, v_hi, chi2)
