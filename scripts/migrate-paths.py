#!/usr/bin/python3
"""Moves a run directory's initial states, LS packings and Fig. 1 strain series from the old
path style (results/fluid/N2000/phi0.58_seed1.h5md) to the key~value style every other rule
uses (results/fluid/n~2000/phi~0.58/seed~1.h5md), with their logs and benchmarks, and every
particle file of results/ from the old extension .h5 to .h5md (0.2.0 wrote .h5), so that
Snakemake finds them instead of remaking them (and, with --rerun-triggers mtime, everything
after them). A rename keeps the files' modification times. Nothing is overwritten: a target
that exists is reported and left alone.

    scripts/migrate-paths.py [RUN_DIR]          # default: the current directory
    scripts/migrate-paths.py --dry-run RUN_DIR  # only print what would move
"""
import os
import re
import sys

N, PHI, SEED = r"N(\d+)", r"phi([0-9.]+)", r"seed(\d+)"
RULES = [  # (old path below RUN_DIR, as a regex) -> new path
    (rf"(results|logs|benchmarks)/(fluid|export)/{N}/{PHI}_{SEED}(\.\w+)$", r"\1/\2/n~\3/phi~\4/seed~\5\6"),
    (rf"(results|logs|benchmarks)/jammed/{N}/{SEED}(\.\w+)$", r"\1/jammed/n~\2/seed~\3\4"),
    (rf"(results)/jammed/{N}/(gofr\.csv|fabric\.json|freevol\.csv)$", r"\1/jammed/n~\2/\3"),
    (rf"(logs)/jammed/{N}_(\w+)\.log$", r"\1/jammed/n~\2/\3.log"),
    (rf"(results|logs|benchmarks)/strain/{N}/{PHI}_{SEED}/(series|gamma)([0-9.e-]*)(\.\w+)$", None),
    (rf"(logs|benchmarks)/strain/{N}/{PHI}_{SEED}_(series|gamma)([0-9.e-]*)(\.\w+)$", None),
    (rf"(results)/strain/{N}/{PHI}/gamma([0-9.e-]+)/(\w+\.\w+)$", r"\1/strain/n~\2/phi~\3/gamma~\4/\5"),
    (rf"(logs|benchmarks)/strain/{N}/{PHI}/gamma([0-9.e-]+)_(\w+)(\.\w+)$", r"\1/strain/n~\2/phi~\3/gamma~\4/\5\6"),
]


def strain_target(m):
    top, n, phi, seed, kind, gamma, ext = m.groups()
    leaf = "series" if kind == "series" else "gamma~" + gamma
    return "%s/strain/n~%s/phi~%s/seed~%s/%s%s" % (top, n, phi, seed, leaf, ext)


def target(rel):
    new = None
    for pattern, repl in RULES:
        m = re.match(pattern, rel)
        if m:
            new = strain_target(m) if repl is None else m.expand(repl)
            break
    path = new or rel
    if path.startswith("results/") and path.endswith(".h5"):  # every HDF5 file the rules wrote
        path += "md"
    return path if path != rel else None


def main(argv):
    dry = "--dry-run" in argv
    args = [a for a in argv if a != "--dry-run"]
    root = args[0] if args else "."
    moved = kept = 0
    for top in ("results", "logs", "benchmarks"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in files:
                rel = os.path.relpath(os.path.join(dirpath, name), root)
                new = target(rel)
                if new is None:
                    continue
                if os.path.exists(os.path.join(root, new)):
                    print("migrate-paths: %s exists; %s left where it is" % (new, rel), file=sys.stderr)
                    kept += 1
                    continue
                print("%s -> %s" % (rel, new))
                if not dry:
                    os.makedirs(os.path.dirname(os.path.join(root, new)), exist_ok=True)
                    os.rename(os.path.join(root, rel), os.path.join(root, new))
                moved += 1
    print("migrate-paths: %d %s, %d left (target exists)" % (moved, "to move" if dry else "moved", kept), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
