#!/usr/bin/env bats
# The README's Python snippets (h5py, MDAnalysis, ASE, sjio), extracted from README.md and run
# as they are on a sheared state steady.h5 (N = 256, 3 frames: strain 0.002, 0.004, 0.006).
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  $PY "$REPO/scripts/random_centres.py" 256 0.66 3 "$W/rc.xyz"
  aqs-shear --strain 0.006 --dgamma 1e-3 --snapshot-every 0.002 --contacts 1e-5 "$W/rc.xyz" -o "$W/steady.h5" 2>/dev/null
  sj-convert "$W/steady.h5" -o "$W/steady.xyz" 2>/dev/null
}
setup() { load helpers; cd "$W"; }

# The code of the fenced block after "<!-- snippet: NAME -->" in README.md.
snippet() { awk -v name="$1" '$0 == "<!-- snippet: " name " -->" {s = 1; next} s == 1 && /^```/ {s = 2; next} s == 2 && /^```/ {exit} s == 2' "$REPO/README.md"; }

@test "README h5py snippet" {
  [[ $(snippet h5py | wc -l) -gt 3 ]]
  run -0 $PY -c "$(snippet h5py)"
  assert_output "(256, 3) 0.006 7 aqs-shear"
}

@test "README MDAnalysis snippet: one line per frame, observables of that frame" {
  $PY -c "import MDAnalysis" 2>/dev/null || skip "python3-mdanalysis is not installed"
  run -0 --separate-stderr $PY -W ignore -c "$(snippet mdanalysis)"
  [[ ${#lines[@]} -eq 3 ]]
  run -0 $PY - "$output" <<'PY'
import sys, h5py, numpy as np
f = h5py.File("steady.h5")
s = f["series/shear_stress_before"]
for k, line in enumerate(sys.argv[1].splitlines()):
    w = line.replace("[", " ").replace("]", " ").split()
    frame, step, strain, stress = int(w[0]), int(w[1]), float(w[2]), float(w[3])
    assert frame == k and step == f["particles/all/position/step"][k]
    assert strain == f["particles/all/box/shear_strain/value"][k]
    assert stress == s["value"][list(s["step"][:]).index(step)], (k, stress)
    assert np.allclose([float(x) for x in w[4:7]], np.linalg.norm(f["particles/all/box/edges/value"][k], axis=1), rtol=1e-6)
print("ok")
PY
  assert_output ok
}

@test "README ASE snippet" {
  run -0 $PY -c "$(snippet ase)"
  run -0 $PY - "$output" <<'PY'
import sys, h5py, numpy as np
w = sys.argv[1].replace("[", " ").replace("]", " ").split()
f = h5py.File("steady.h5")
e = f["particles/all/box/edges/value"][-1]
assert (int(w[0]), int(w[1])) == (3, 256)
assert np.allclose([float(x) for x in w[2:5]], np.linalg.norm(e, axis=1), rtol=1e-12)
assert np.allclose([float(x) for x in w[5:8]], f["particles/all/diameter"][:3] / 2, rtol=1e-12)
assert float(w[8]) == f["particles/all/box/shear_strain/value"][-1]
print("ok")
PY
  assert_output ok
}

@test "README sjio snippet" {
  run -0 env PYTHONPATH="$REPO/scripts" $PY -c "$(snippet sjio)"
  run -0 $PY - "$output" <<'PY'
import sys, h5py
w = sys.argv[1].split()
f = h5py.File("steady.h5")
assert w[:3] == ["3", "256", "True"] and abs(float(w[3]) - 0.66 * 1.00001 ** 3) < 1e-12, w   # phi after --contacts 1e-5
assert float(w[4]) == f["observables/contact_number/value"][-1]
print("ok")
PY
  assert_output ok
}

@test "README pipes: every line runs, and its numbers make physical sense" {
  cd "$BATS_TEST_TMPDIR"
  snippet pipes > pipes.sh
  [ "$(grep -c . pipes.sh)" -ge 8 ]
  run -0 --separate-stderr bash -euo pipefail pipes.sh
  # fabric of the sheared steady part (the default rattler rule, Table I's): some rattlers,
  # not all, and a finite Z without them above the isostatic 6 of no sphere.
  $PY - "$output" <<'PY'
import sys, math
rows = dict(l.split(",")[:2] for l in sys.argv[1].splitlines() if l and not l.startswith(("#", "{")) and "," in l)
f, z_nr, z = float(rows["rattler_fraction"]), float(rows["Z_non_rattler"]), float(rows["Z"])
assert 0 < f < 1, f
assert math.isfinite(z_nr) and z < z_nr < 6.5, (z, z_nr)
PY
  # Both freevol lines finished (exit 0 above) with their JSON documents; the fluid file and
  # the start state exist; --info printed the state's N.
  [[ "$output" == *'"mean_v_f"'* ]]
  [ -s fluid.xyz ] && [ -s start.h5 ] && [ -s steady.h5 ]
  [[ "$output" == *'"n": 2000'* ]]
}
