#!/usr/bin/python3
"""Read Z(r) off the committed SI Fig. 2 (validation/n2000/figures/si_fig2.png, panel b: the
N = 2000, phi = 0.58 steady states at d_gamma = 5e-5 sheared on for 2,000 steps at 5e-7, 5e-9
and 5e-12; 5 configurations per curve). The gofr tables behind the figure
(results/refine/n~2000/phi~0.58/.../dg~{5e-7,5e-9,5e-12}_gofr.csv of the reference run
directory) are not committed, so this is the only committed source of those curves.

Method: the axes are calibrated from the figure's own tick marks (x: the ticks 1e-13 ... 1e-1,
log scale; y: the ticks 1 ... 7), each curve is found by its matplotlib colour (tab:blue,
tab:orange, tab:green in the order of config/reference.yaml's refine steps), and Z is the
mean row of that colour's pixels in a column, over +-1 column around each decade x = 1e-14 ...
1e-2. One pixel is 0.021 in Z and 0.027 decades in x. Check: docs/fidelity.md quotes six values
read from the gofr tables in session 11, Z(1e-8) = 3.76 / 4.01 / 2.72 and Z(1e-11) = 2.25 /
3.02 / 2.28 for 5e-7 / 5e-9 / 5e-12; this reading gives 3.78 / 4.00 / 2.73 and 2.19 / 2.98 /
2.26, so a reading is good to +-0.06 (most on the steep parts, where 0.1 decade of x is 0.05
of Z). Where the colour is hidden under a curve drawn later (green is drawn last) the reading
is empty.

Usage: /usr/bin/python3 scripts/fidelity_si_fig2_read.py [PNG] [OUT.csv]
(defaults: validation/n2000/figures/si_fig2.png, validation/n2000/si_fig2_read.csv)."""
import csv
import sys

import matplotlib.image as mpimg
import numpy as np

png = sys.argv[1] if len(sys.argv) > 1 else "validation/n2000/figures/si_fig2.png"
out = sys.argv[2] if len(sys.argv) > 2 else "validation/n2000/si_fig2_read.csv"
img = mpimg.imread(png)[..., :3]
dark = img.mean(axis=2) < 0.5

# Panel (b): the right-hand axes. Spines are the long dark lines; take the right-most pair.
cols = [c for c in range(img.shape[1]) if dark[:, c].sum() > 200]
rows = [r for r in range(img.shape[0]) if dark[r, :].sum() > 400]
spines_x = sorted({c for c in cols})
left, right = spines_x[-4], spines_x[-1]           # e.g. 719..1238 (two pixels per spine)
top, bottom = rows[0], rows[-1]


def runs(idx):
    """Centres of runs of consecutive indices."""
    out, cur = [], [idx[0]]
    for i in idx[1:]:
        if i == cur[-1] + 1:
            cur.append(i)
        else:
            out.append(np.mean(cur))
            cur = [i]
    out.append(np.mean(cur))
    return out


# x ticks: short dark marks just below the bottom spine; labelled 1e-13, 1e-11, ..., 1e-1.
xt = runs(list(np.where(dark[bottom + 3, left - 2:right + 3])[0] + left - 2))
assert len(xt) == 7, xt
slope_x, icpt_x = np.polyfit(xt, np.arange(-13, 0, 2), 1)   # log10 x per pixel
# y ticks: short marks just left of the left spine, labelled 7 (top) ... 1 (bottom).
yt = runs(list(np.where(dark[top - 2:bottom + 3, left - 4])[0] + top - 2))
assert len(yt) == 7, yt
slope_y, icpt_y = np.polyfit(yt, np.arange(7, 0, -1), 1)

colours = {"5e-7": (0.122, 0.467, 0.706), "5e-9": (1.0, 0.498, 0.055), "5e-12": (0.173, 0.627, 0.173)}
rows_out = []
for dg, rgb in colours.items():
    match = np.linalg.norm(img - np.array(rgb), axis=2) < 0.12
    for e in range(-14, -1):
        col = int(round((e - icpt_x) / slope_x))
        ys = [r for c in (col - 1, col, col + 1) for r in np.where(match[top + 2:bottom - 1, c])[0] + top + 2]
        z = slope_y * np.mean(ys) + icpt_y if ys else float("nan")
        rows_out.append({"dgamma": dg, "x": "1e%d" % e, "Z_read": "" if z != z else "%.2f" % z,
                         "pixels": len(ys)})
with open(out, "w", newline="") as f:
    f.write("# Z(r) read off %s panel (b) (scripts/fidelity_si_fig2_read.py); +-0.06; empty: hidden under another curve\n" % png)
    w = csv.DictWriter(f, fieldnames=["dgamma", "x", "Z_read", "pixels"])
    w.writeheader()
    w.writerows(rows_out)
for r in rows_out:
    print(r)
