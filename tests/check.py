#!/usr/bin/python3
"""Checks named quantities of shearjam tool outputs (run with /usr/bin/python3: needs h5py).

    check.py [--summary TEXT] [--h5 FILE] [--csv FILE] [--json FILE] CHECK...

Loads what it is given under these names, then asserts every CHECK, a Python expression:
  summary  the JSON run summary: the last line of TEXT (a tool's whole stderr)
  h5       the H5MD file (h5py.File); prov = its provenance records (list of dicts)
  csv      the CSV table as a numpy structured array (columns by name, '#' lines skipped)
  js       the JSON document
  np       numpy
A failed check prints the expression and, for a comparison, the values on each side, then
exits 1; a check that cannot be evaluated (a missing key) also fails, naming the error.
"""
import ast
import json
import sys

import numpy as np


def load(args):
    env = {"np": np}
    checks = []
    it = iter(args)
    for a in it:
        if a == "--summary":
            lines = [l for l in next(it).splitlines() if l.strip()]
            env["summary"] = json.loads(lines[-1])
        elif a == "--h5":
            import h5py
            env["h5"] = h5py.File(next(it), "r")
            if "parameters/provenance" in env["h5"]:
                env["prov"] = json.loads(env["h5"]["parameters/provenance"][()])
        elif a == "--csv":
            # '#' lines first: genfromtxt would take names from a leading comment line.
            with open(next(it)) as f:
                rows = [l for l in f if not l.startswith("#")]
            env["csv"] = np.genfromtxt(rows, delimiter=",", names=True, dtype=None, encoding="utf-8")
        elif a == "--json":
            with open(next(it)) as f:
                env["js"] = json.load(f)
        else:
            checks.append(a)
    return env, checks


def explain(expr, env):
    """The values on both sides of a comparison, for the failure message."""
    node = ast.parse(expr, mode="eval").body
    if not isinstance(node, ast.Compare):
        return ""
    parts = [node.left] + node.comparators
    vals = [eval(compile(ast.Expression(p), "<check>", "eval"), env) for p in parts]
    return "  (" + " | ".join(repr(v) for v in vals) + ")"


def main():
    env, checks = load(sys.argv[1:])
    if not checks:
        sys.exit("check.py: no checks given")
    failed = 0
    for c in checks:
        try:
            ok = bool(eval(c, env))
        except Exception as e:  # noqa: BLE001 - any error is a failed check
            print("check failed: %s: %s: %s" % (c, type(e).__name__, e))
            failed += 1
            continue
        if not ok:
            print("check failed: %s%s" % (c, explain(c, env)))
            failed += 1
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
