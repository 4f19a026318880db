#!/usr/bin/env bats
# scripts/sjio.py, the Python reader for users of the outputs, against h5py and ASE directly;
# and a figure script choosing its inputs by the parameters in their paths, not their order.
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  for phi in 0.66 0.70; do
    for seed in 1 2; do
      d="$W/results/shear/n~40/phi~$phi/dgamma~1e-3/mu~0/damping~0"
      mkdir -p "$d"
      $PY "$REPO/scripts/random_centres.py" 40 $phi $seed "$W/rc.xyz"
      aqs-shear --strain 0.006 --dgamma 1e-3 --snapshot-every 0.002 --contacts 1e-5 "$W/rc.xyz" -o "$d/seed~$seed.h5" 2>/dev/null
    done
  done
  export A="$W/results/shear/n~40/phi~0.66/dgamma~1e-3/mu~0/damping~0/seed~1.h5"
  dem-friction --mu 0.5 --time 2 --record-every 0.2 "$A" -o "$W/dem.h5" 2>/dev/null
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; export PYTHONPATH="$REPO/scripts"; }

@test "sjio: frames, ASE atoms, contacts, series and frame-aligned observables agree with h5py" {
  run -0 $PY - "$A" <<'PY'
import sys, h5py, numpy as np, sjio
path = sys.argv[1]
s, f = sjio.State(path), h5py.File(path, "r")
g = f["particles/trajectory"]
assert (s.n, s.n_frames) == (40, 3) and np.array_equal(s.diameter, g["diameter"][:])
for k in range(s.n_frames):
    fr = s.frame(k)
    assert np.array_equal(fr.positions, g["position/value"][k]) and np.array_equal(fr.edges, g["box/edges/value"][k])
    assert fr.step == g["position/step"][k] and fr.strain == g["box/shear_strain/value"][k] == fr.time
a = s.atoms(1)
assert np.array_equal(a.cell[:], g["box/edges/value"][1]) and all(a.pbc) and a.info["shear_strain"] == s.frame(1).strain
assert np.array_equal(a.positions, g["position/value"][1]) and np.array_equal(a.arrays["radius"], g["diameter"][:] / 2)
pairs, data = s.contacts()
assert np.array_equal(pairs, f["connectivity/contacts"][:]) and np.array_equal(data["force"], f["connectivity/contact_data/force"][:])
step, strain, z = s.series("contact_number")
assert list(step) == list(range(7)) and np.allclose(strain, np.arange(7) * 1e-3, atol=1e-15)
zk = s.observable("contact_number")
assert np.array_equal(zk, [z[list(step).index(st)] for st in g["position/step"][:]])
assert np.array_equal(zk, f["observables/contact_number/value"][:])   # the file's own frame-aligned rows
assert s.record("aqs-shear")["tool"] == "aqs-shear" and s.options("aqs-shear")["dgamma"] == "1e-3"
assert s.state == {"complete": True, "recorded_by": "aqs-shear", "stopped": "strain reached"}, s.state
p = s.parameters()
assert (p["n"], p["phi"], p["seed"], p["dgamma"], p["mu"]) == (40, 0.66, 1, 0.001, 0), p
print("ok")
PY
  assert_output ok
}

@test "sjio: an incomplete state says so; angular velocity; files of 0.1" {
  cp "$A" part.h5
  run -0 $PY - part.h5 "$W/dem.h5" "$REPO/tests/data/legacy-0.1-dem.h5" <<'PY'
import sys, json, h5py, numpy as np, sjio
with h5py.File(sys.argv[1], "r+") as f:          # mark the aqs-shear record as a checkpoint
    prov = json.loads(f["parameters/provenance"][()])
    prov[-1]["result"]["state"].update(complete=False, stopped="checkpoint")
    del f["parameters/provenance"]
    f["parameters/provenance"] = json.dumps(prov)
assert sjio.State(sys.argv[1]).state == {"complete": False, "recorded_by": "aqs-shear", "stopped": "checkpoint"}
new, old = sjio.State(sys.argv[2]), sjio.State(sys.argv[3])
w = new.per_particle("angular_velocity")
assert w.shape == (40, 3) and np.array_equal(w, h5py.File(sys.argv[2])["particles/trajectory/angular_velocity/value"][-1])
w0 = old.per_particle("angular_velocity")         # three scalars in 0.1
f0 = h5py.File(sys.argv[3])
assert np.array_equal(w0[:, 2], f0["particles/all/angular_velocity_z/value"][-1])   # 0.1: /particles/all
t, v = old.series("energy")[1:]                  # 0.1: series in /observables
assert np.array_equal(v, f0["observables/energy/value"][:]) and len(v) == 11
assert new.parameters()["mu"] == 0.5 and new.state["recorded_by"] == "aqs-shear"   # the chain's last state
print("ok")
PY
  assert_output ok
}

@test "sjio.select / group_by choose files by their parameters; a figure script does not depend on input order" {
  run -0 $PY - "$W" <<'PY'
import glob, sys, sjio
paths = sorted(glob.glob(sys.argv[1] + "/results/shear/**/*.h5", recursive=True))
assert len(paths) == 4
assert [p.split("/")[-1] for p in sjio.select(paths, phi="0.70")] == ["seed~1.h5", "seed~2.h5"]
assert sjio.select(paths, phi=0.66, seed=2) == [p for p in paths if "phi~0.66" in p and "seed~2" in p]
assert list(sjio.group_by(paths, "phi")) == [0.66, 0.7]
# parameters from the file itself when the path does not name them
import shutil; shutil.copy(paths[0], "anonymous.h5")
assert sjio.select(["anonymous.h5"], dgamma=1e-3, n=40) == ["anonymous.h5"] and not sjio.select(["anonymous.h5"], n=41)
print("ok")
PY
  assert_output ok
  # SI Fig. 1 from the inputs in two orders: the same figure bytes.
  for order in sorted shuffled; do
    run -0 $PY - "$W" "$order" "$REPO/scripts/plot_si_fig1.py" <<'PY'
import glob, sys, types, runpy
paths = sorted(glob.glob(sys.argv[1] + "/results/shear/**/*.h5", recursive=True))
if sys.argv[2] == "shuffled":
    paths = paths[::-1]
out = types.SimpleNamespace(png=sys.argv[2] + ".png", pdf=sys.argv[2] + ".pdf")
sm = types.SimpleNamespace(input=paths, output=out, params=types.SimpleNamespace(phis=["0.66", "0.70"], seeds=2, n=40))
runpy.run_path(sys.argv[3], init_globals={"snakemake": sm})
print("drawn")
PY
    assert_output drawn
  done
  cmp sorted.png shuffled.png
}
