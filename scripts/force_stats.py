"""Contact-force statistics of Fig. 3b, shared by scripts/plot_fig3b.py and bench/pf_steady.py.

    import force_stats
    x, configurations, contacts, spheres = force_stats.forces_of(paths)   # f / <f>, pooled
    mode, p0_over_peak, tail = force_stats.shape(x)

<f> is the mean over the force-bearing contacts of each file (one configuration each, as
aqs-shear --contacts writes them); the normalised forces of all files are pooled. shape()
gives what the paper's "a peak at finite values" can be checked against: the mode of the
linear histogram (bins of 0.125 <f> on [0, 5]), P in the first bin over P at the mode (1
when the distribution is largest at f -> 0, small for a peak at finite f) and the weight of
the tail f > 2 <f>. With fewer than MIN_CONTACTS forces the three are NaN."""
import numpy as np

import sjio

LIN_EDGES = np.linspace(0, 5, 41)
MIN_CONTACTS = 20


def contact_forces(path):
    """The positive contact forces of one file, in the file's units: aqs-shear --contacts' force,
    force-balance's balance_normal_force (the network it returns), or dem-friction's
    normal_force (a DEM final state's)."""
    data = sjio.State(path).contacts()[1]
    f = next((data[k] for k in ("force", "balance_normal_force", "normal_force") if k in data), np.zeros(0))
    return f[f > 0]


def forces_of(paths):
    """Normalised forces pooled over the files, the count of configurations, of contacts and of spheres."""
    fs, contacts, n = [], 0, 0
    for path in paths:
        st = sjio.State(path)
        f = contact_forces(path)
        contacts += len(f)
        n += st.n
        if len(f):
            fs.append(f / f.mean())
    return (np.concatenate(fs) if fs else np.zeros(0)), len(paths), contacts, n


def shape(x):
    """Mode of the linear histogram, P(first bin) / P(mode), share of f/<f> > 2."""
    if len(x) < MIN_CONTACTS:
        return float("nan"), float("nan"), float("nan")
    p, _ = np.histogram(x, bins=LIN_EDGES, density=True)
    k = int(np.argmax(p))
    return 0.5 * (LIN_EDGES[k] + LIN_EDGES[k + 1]), p[0] / p[k], float(np.mean(x > 2))
