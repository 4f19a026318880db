#!/usr/bin/env bats
# The README's examples, extracted from README.md by their "<!-- snippet: NAME -->" markers and
# run as they are, their output checked for physical sense, not only their exit status:
# - the newcomer's part at the top (PATH, the first result's pipe, opening it in h5py, ASE and
#   MDAnalysis), run in one directory in the order a reader types them;
# - "More pipes", run after the first result (it reads its steady.h5md);
# - "Reading them from Python" (h5py, MDAnalysis, ASE, sjio) on a small sheared state
#   steady.h5md (N = 256, 3 frames: strain 0.002, 0.004, 0.006).
# The top's one block that is not run here is `make study` / `make test`: the study is
# tests/study.bats's (its tiny config), the tests are this run itself; `make install PREFIX=`
# is run for real by tests/install.bats, here only its recipe is checked (make -n).
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w" F="$BATS_FILE_TMPDIR/first"
  mkdir -p "$W" "$F"
  $PY "$REPO/scripts/random_centres.py" 256 0.66 3 "$W/rc.xyz"
  aqs-shear --strain 0.006 --dgamma 1e-3 --snapshot-every 0.002 --contacts 1e-5 "$W/rc.xyz" -o "$W/steady.h5md" 2>/dev/null
  sj-convert "$W/steady.h5md" -o "$W/steady.xyz" 2>/dev/null
  # The first result, once (the tests below read its files): stdout, stderr and exit status kept.
  snippet first > "$F/first.sh"
  (cd "$F" && bash -euo pipefail first.sh > fabric.csv 2> first.err; echo $? > first.rc)
}
setup() { load helpers; cd "$W"; }

# The code of the fenced block after "<!-- snippet: NAME -->" in README.md.
snippet() { awk -v name="$1" '$0 == "<!-- snippet: " name " -->" {s = 1; next} s == 1 && /^```/ {s = 2; next} s == 2 && /^```/ {exit} s == 2' "$REPO/README.md"; }

@test "README top: about 60 lines to a first result, and every code block there is run by this file" {
  run -0 $PY - "$REPO/README.md" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
end = lines.index("## The tools")                      # the newcomer's part ends at the tools' table
run_here = {"path", "first", "first-python", "first-mdanalysis"}
blocks, fence, seen = [], None, set()
for i, l in enumerate(lines[:end]):
    if l.startswith("```"):
        if fence is None:
            fence = i
        else:
            blocks.append((fence, i)); fence = None
for a, b in blocks:
    marker = lines[a - 1]
    code = "\n".join(lines[a + 1:b])
    if marker.startswith("<!-- snippet: "):
        name = marker[len("<!-- snippet: "):-len(" -->")]
        assert name in run_here, ("a snippet of the top that no test here runs", name)
        seen.add(name)
    else:
        assert "make study" in code and "make test" in code, ("a code block of the top without a snippet marker", a + 1, code)
assert seen == run_here, run_here - seen
first_end = next(b for a, b in blocks if lines[a - 1] == "<!-- snippet: first -->")
assert first_end < 60, ("the first result's pipe ends at line", first_end + 1)
assert end < 80, ("the newcomer's part is", end, "lines")
print("ok")
PY
  assert_output ok
}

@test "README PATH: 'export PATH=\$PWD/bin:\$PATH' from the top directory finds the tools; make install PREFIX= installs to PREFIX/bin" {
  snippet path > path.sh
  export_line=$(grep '^export PATH=' path.sh)
  install_line=$(grep '^make install PREFIX=' path.sh)
  [[ $export_line == 'export PATH=$PWD/bin:$PATH'* ]]
  export_line=${export_line%%#*}                                # the command without its comment
  # A login without bin/ on PATH: command not found (the newcomer's complaint), then found.
  run -1 env -i HOME="$HOME" PATH=/usr/bin:/bin bash -c "cd '$REPO' && command -v gen-hs"
  run -0 env -i HOME="$HOME" PATH=/usr/bin:/bin bash -c "cd '$REPO' && $export_line && command -v gen-hs && gen-hs --version"
  [[ ${lines[0]} == "$REPO/bin/gen-hs" && ${lines[1]} == "gen-hs "* ]] || { echo "$output"; false; }
  # The install line: the Makefile's variable is PREFIX, the tools go to PREFIX/bin and sjio.py to
  # PREFIX/lib/python3/dist-packages, as the line's comment says (the recipe only, not run).
  [[ $install_line == 'make install PREFIX=$HOME/.local '* ]]
  [[ $install_line == *'~/.local/bin'* && $install_line == *'~/.local/lib/python3/dist-packages'* ]]
  p="$BATS_TEST_TMPDIR/prefix"
  run -0 make -C "$REPO" --no-print-directory -n install PREFIX="$p"
  for tool in $(all_tools); do [[ $output == *"bin/$tool"*"$p/bin"* ]] || { echo "make install does not install $tool to $p/bin"; false; }; done
  [[ $output == *"install -m 644 scripts/sjio.py $p/lib/python3/dist-packages"* ]]
}

@test "README first result: the pipe runs; fabric's rattler fraction is in (0, 1) and Z_NR finite; freevol's free volumes are positive" {
  cd "$F"
  [[ $(cat first.rc) == 0 ]] || { cat first.err; false; }
  # fabric over the six steady snapshots, Table I's rattler rule: some rattlers, not all, and a
  # finite Z without them, above the full Z and below the isostatic 6 of frictionless spheres.
  run -0 $PY - <<'PY'
import csv, math
rows = {r["quantity"]: r for r in csv.DictReader(l for l in open("fabric.csv") if not l.startswith("#"))}
f, z_nr, z, phi = (float(rows[k]["mean"]) for k in ("rattler_fraction", "Z_non_rattler", "Z", "phi"))
assert rows["Z"]["samples"] == "6", rows["Z"]
assert abs(phi - 0.58) < 1e-12, phi
assert 0 < f < 1, f
assert math.isfinite(z_nr) and 0 < z < z_nr < 6.5, (z, z_nr)
print("ok")
PY
  assert_output ok
  # freevol exited 0 (set -e above) with one JSON document: every cavity closed, every mean > 0.
  run -0 $PY - <<'PY'
import json, math
d = json.load(open("freevol.json"))
assert d["samples"] == 6 and d["open"] == 0 and d["closed"] == 6 * 500, d
assert math.isfinite(d["mean_v_f"]) and d["mean_v_f"] > 0 and d["mean_s_f"] > 0, d["mean_v_f"]
assert all(fr["mean_v_f"] > 0 for fr in d["per_frame"])
print("ok")
PY
  assert_output ok
  [ -s steady.h5md ] && [ -s steady.xyz ]
  # Every tool of the pipe ended with its one-line JSON summary, status ok.
  for tool in gen-hs aqs-shear fabric freevol sj-convert; do
    grep -q "\"tool\":\"$tool\"" first.err || { echo "no summary of $tool: $(cat first.err)"; false; }
  done
}

@test "README first result in h5py and ASE: six frames of 500 unit spheres, strain 0.5 to 1" {
  cd "$F"
  run -0 $PY -c "$(snippet first-python)"
  [[ ${#lines[@]} -eq 2 ]]
  [[ ${lines[0]} == "(6, 500, 3)" ]]
  run -0 $PY - "${lines[1]}" <<'PY'
import sys, h5py, numpy as np
w = sys.argv[1].replace("[", " ").replace("]", " ").split()
f = h5py.File("steady.h5md", "r")
assert int(w[0]) == 6
assert np.allclose([float(x) for x in w[1:4]], 0.5, rtol=0, atol=1e-12)       # radius: unit diameters
assert float(w[4]) == f["particles/trajectory/box/shear_strain/value"][-1] == 1.0
print("ok")
PY
  assert_output ok
}

@test "README first result in MDAnalysis: one line per frame, the frame's strain and box" {
  $PY -c "import MDAnalysis" 2>/dev/null || skip "python3-mdanalysis is not installed"
  cd "$F"
  run -0 --separate-stderr $PY -W ignore -c "$(snippet first-mdanalysis)"
  run -0 $PY - "$output" <<'PY'
import sys, h5py, numpy as np
f = h5py.File("steady.h5md", "r")
strain = f["particles/trajectory/box/shear_strain/value"][:]
lines = sys.argv[1].splitlines()
assert len(lines) == 6, lines
for k, line in enumerate(lines):
    w = line.replace("[", " ").replace("]", " ").split()
    assert int(w[0]) == k and float(w[1]) == strain[k], (k, line)
    dims = np.array([float(x) for x in w[2:5]])
    assert np.all(np.isfinite(dims)) and np.all(dims > 0)
    assert np.allclose(dims, np.linalg.norm(f["particles/trajectory/box/edges/value"][k], axis=1), rtol=1e-6)
assert np.allclose(strain, [0.5, 0.6, 0.7, 0.8, 0.9, 1.0], rtol=0, atol=1e-12)
print("ok")
PY
  assert_output ok
}

@test "README more pipes: every line runs, on the first result's steady.h5md, and its numbers make sense" {
  cd "$BATS_TEST_TMPDIR"
  [ -s "$F/steady.h5md" ] || { echo "the first result did not run"; false; }
  cp "$F/steady.h5md" .
  snippet pipes > pipes.sh
  [ "$(grep -c . pipes.sh)" -ge 6 ]
  run -0 --separate-stderr bash -euo pipefail pipes.sh
  # stdout: ls-compress | freevol's JSON, then --info's.
  run -0 $PY - "$output" <<'PY'
import sys, json, math
dec = json.JSONDecoder(); s = sys.argv[1].strip(); docs = []
while s:
    d, k = dec.raw_decode(s); docs.append(d); s = s[k:].strip()
fv, info = docs
assert fv["open"] == 0 and math.isfinite(fv["mean_v_f"]) and fv["mean_v_f"] > 0, fv["mean_v_f"]
assert 0.57 < fv["phi"] < 0.66, fv["phi"]                 # LS-jammed from the 0.58 steady state
assert info["n"] == 2000 and abs(info["phi"] - 0.58) < 1e-9, info
print("ok")
PY
  assert_output ok
  [ -s fluid.xyz ] && [ -s start.h5md ]
  [[ $(head -1 fluid.xyz) == 2000 ]]
}

@test "README force-balance: the first result's last snapshot cannot balance without friction, balances at mu = 10, and that network is balanced" {
  cd "$BATS_TEST_TMPDIR"
  [ -s "$F/steady.h5md" ] || { echo "the first result did not run"; false; }
  cp "$F/steady.h5md" .
  snippet force-balance > fb.sh
  [ "$(grep -c '^force-balance' fb.sh)" -eq 2 ]
  run -0 --separate-stderr bash -euo pipefail fb.sh
  # stdout: the --mu 0 CSV (a row per frame, the verdict column), then h5ls's lines.
  run -0 $PY - "$output" net.h5md <<'PY'
import sys, csv, io, h5py, numpy as np
lines = [l for l in sys.argv[1].splitlines() if not l.startswith("#")]
rows = list(csv.DictReader(io.StringIO("\n".join(l for l in lines if not l.startswith("/")))))
assert len(rows) == 1 and rows[0]["verdict"] == "infeasible", rows
assert sum("balance_normal_force" in l for l in lines) == 1, lines
# The network at mu = 10, recomputed here: every non-rattler sphere's net force and torque vanish,
# f_n >= 0 on every contact and > 0 on a system-spanning share of them, |f_t| <= 10 f_n.
f = h5py.File(sys.argv[2])
x = f["particles/trajectory/position/value"][-1]; H = f["particles/trajectory/box/edges/value"][-1].T
pairs = f["connectivity/contacts"][:]; cd = f["connectivity/contact_data"]
fn = cd["balance_normal_force"][:]; ft = np.stack([cd["balance_tangential_force_" + a][:] for a in "xyz"], axis=1)
d = x[pairs[:, 1]] - x[pairs[:, 0]]
s = d @ np.linalg.inv(H).T; s -= np.round(s); d = s @ H.T
n = d / np.linalg.norm(d, axis=1)[:, None]
on_j = fn[:, None] * n + ft
force = np.zeros_like(x); torque = np.zeros_like(x)
np.add.at(force, pairs[:, 1], on_j); np.add.at(force, pairs[:, 0], -on_j)
np.add.at(torque, pairs[:, 1], -np.cross(n, ft)); np.add.at(torque, pairs[:, 0], -np.cross(n, ft))
assert fn.min() >= 0 and (fn > 0).sum() > 0.3 * len(x), ((fn > 0).sum(), len(x))
assert np.abs(np.einsum("ij,ij->i", n, ft)).max() < 1e-9   # f_t is tangential
assert (np.linalg.norm(ft, axis=1) <= 10 * fn * (1 + 1e-9) + 1e-12).all()
assert np.linalg.norm(force, axis=1).max() < 1e-8 and np.linalg.norm(torque, axis=1).max() < 1e-8
print("ok")
PY
  assert_output ok
}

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
f = h5py.File("steady.h5md")
s = f["series/shear_stress_before"]
for k, line in enumerate(sys.argv[1].splitlines()):
    w = line.replace("[", " ").replace("]", " ").split()
    frame, step, strain, stress = int(w[0]), int(w[1]), float(w[2]), float(w[3])
    assert frame == k and step == f["particles/trajectory/position/step"][k]
    assert strain == f["particles/trajectory/box/shear_strain/value"][k]
    assert stress == s["value"][list(s["step"][:]).index(step)], (k, stress)
    assert np.allclose([float(x) for x in w[4:7]], np.linalg.norm(f["particles/trajectory/box/edges/value"][k], axis=1), rtol=1e-6)
print("ok")
PY
  assert_output ok
}

@test "README ASE snippet" {
  run -0 $PY -c "$(snippet ase)"
  run -0 $PY - "$output" <<'PY'
import sys, h5py, numpy as np
w = sys.argv[1].replace("[", " ").replace("]", " ").split()
f = h5py.File("steady.h5md")
e = f["particles/trajectory/box/edges/value"][-1]
assert (int(w[0]), int(w[1])) == (3, 256)
assert np.allclose([float(x) for x in w[2:5]], np.linalg.norm(e, axis=1), rtol=1e-12)
assert np.allclose([float(x) for x in w[5:8]], f["particles/trajectory/diameter"][:3] / 2, rtol=1e-12)
assert float(w[8]) == f["particles/trajectory/box/shear_strain/value"][-1]
print("ok")
PY
  assert_output ok
}

@test "README sjio snippet" {
  run -0 env PYTHONPATH="$REPO/scripts" $PY -c "$(snippet sjio)"
  run -0 $PY - "$output" <<'PY'
import sys, h5py
w = sys.argv[1].split()
f = h5py.File("steady.h5md")
assert w[:3] == ["3", "256", "True"] and abs(float(w[3]) - 0.66 * 1.00001 ** 3) < 1e-12, w   # phi after --contacts 1e-5
assert float(w[4]) == f["observables/contact_number/value"][-1]
print("ok")
PY
  assert_output ok
}
