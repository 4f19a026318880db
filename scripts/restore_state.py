#!/usr/bin/python3
"""Rule restore_state (rules/shear.smk): a steady state from the committed archive
(shear.restore: validation/n2000/states) instead of an AQS run, after checking that the
archived state was made by the recipe this config asks for: its last aqs-shear record's strain
step, strain, ftol, snapshot_every and snapshot_from, its N and packing fraction, and the seed
of its first gen-hs record (the fluid, or the 0.45 fluid the LS route of 0.61 and 0.627 starts from). A mismatch fails the job with one
line naming the file and the option: the archive does not stand in for another protocol.
The file is copied as it is (bitwise: positions, contacts and the whole provenance chain)."""
import json
import math
import shutil
import sys

import h5py
import numpy as np

import sjio

sjio.log_to_rule(snakemake)
src, out = snakemake.input[0], snakemake.output[0]
wc, want = snakemake.wildcards, snakemake.params.recipe


def same(a, b):
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return str(a) == str(b)


with h5py.File(src, "r") as f:
    prov = json.loads(f["parameters/provenance"][()])
aqs = [r for r in prov if r.get("tool") == "aqs-shear"]
if not aqs:
    sys.exit("%s: no aqs-shear record in its provenance: not a steady state" % src)
opts = aqs[-1]["options"]
for key, option in [("dgamma", "dgamma"), ("strain", "strain"), ("ftol", "ftol"),
                    ("snapshot_every", "snapshot-every"), ("snapshot_from", "snapshot-from")]:
    if not same(opts.get(option), want[key]):
        sys.exit("%s: made with aqs-shear --%s %s, the config asks %s (shear.restore stands in only for the same recipe: remove it to run the AQS)"
                 % (src, option, opts.get(option), want[key]))
gen = [r for r in prov if r.get("tool") == "gen-hs"]
seeds = [r["options"].get("seed") for r in gen if r["options"].get("seed")]
if seeds and not same(seeds[0], wc.seed):
    sys.exit("%s: generated with seed %s, the path asks seed~%s" % (src, seeds[0], wc.seed))
state = sjio.State(src)
last = state.frame(-1)
phi = math.pi / 6 * float((state.diameter ** 3).sum()) / abs(float(np.linalg.det(last.edges)))
if state.n != int(wc.n) or abs(phi - float(wc.phi)) > 5e-4:
    sys.exit("%s: %d spheres at packing fraction %.4f, the path asks n~%s phi~%s" % (src, state.n, phi, wc.n, wc.phi))
shutil.copyfile(src, out)
print("restore_state: %s -> %s (%d frames)" % (src, out, state.n_frames), file=sys.stderr)
