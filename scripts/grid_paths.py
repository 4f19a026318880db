"""The grid point a workflow file belongs to, read from its path: every path component or
file name of the form key~value (rules/common.smk spells the grid that way, e.g.
results/shear/n~2000/phi~0.58/dgamma~5e-5/mu~0/damping~0/seed~1/rate~0.1.h5). Figure
scripts select their inputs with it, so reordering a rule's inputs cannot mislabel a figure."""
import os
import re

_KEY = re.compile(r"(?:^|_)([a-z]+)~([^_]+)")   # values are numbers: they hold no "_"


def point_of_path(path):
    """{key: value} of every key~value in the path (values as strings, spelled as in the path)."""
    out = {}
    for part in path.split(os.sep):
        part = re.sub(r"\.(h5|csv|json|tsv|xyz)$", "", part)
        for k, v in _KEY.findall(part):
            out[k] = v
    return out


def by_point(paths, *keys):
    """{(value of keys[0], ...): [paths]} for the given paths."""
    out = {}
    for p in paths:
        pt = point_of_path(p)
        out.setdefault(tuple(pt[k] for k in keys), []).append(p)
    return out
