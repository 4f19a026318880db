"""Errors of the per-point fabric averages (fabric --format json), shared by Table I
(scripts/table1.py) and the reference collection (scripts/collect_reference.py)."""

nan = float("nan")


def seed_error(per_file, q):
    """Standard error from the per-file (per-seed) means: the seeds are independent, the
    snapshots of one run are not (correlated along the strain), so with several seeds this is
    the honest error; nan with fewer than two files."""
    by = {}
    for r in per_file:
        if r.get(q) is not None:
            by.setdefault(r["file"], []).append(r[q])
    m = [sum(v) / len(v) for v in by.values()]
    if len(m) < 2:
        return nan
    mu = sum(m) / len(m)
    return (sum((x - mu) ** 2 for x in m) / (len(m) - 1) / len(m)) ** 0.5


def pooled_error(d, q):
    e = d["mean"][q]["stderr"]
    return nan if e is None else e


def quoted_error(d, q):
    """The error quoted for quantity q of a fabric JSON d: the larger of the pooled standard
    error (optimistic: snapshots of one run are correlated) and the seed one (independent but
    few); the pooled one alone with fewer than two seeds."""
    pooled, seeds = pooled_error(d, q), seed_error(d.get("per_file", []), q)
    return max(pooled, seeds) if seeds == seeds else pooled
