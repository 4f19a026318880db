#!/usr/bin/env bats
# aqs-shear from the command line: pipes, the recorded series, resume after SIGTERM giving
# the same bits, refusal of what cannot be done stably, the contact definition, the
# steady-state stop, dilute states, and (when /usr/bin/lmp exists) LAMMPS agreement.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  mkdir -p "$FIX"
  gen-hs -n 128 --phi 0.58 --equil-sweeps 100 --sweeps 50 --seed 3 --reproducible -o "$FIX/hs058.h5" 2>/dev/null
  gen-hs -n 64 --phi 0.26 --equil-sweeps 50 --sweeps 20 --seed 4 --reproducible -o "$FIX/hs026.h5" 2>/dev/null
  # A jammed soft-sphere packing: random centres at phi = 0.66, minimised (step 0 only).
  random_centres_xyz 128 0.66 7 "$FIX/random066.xyz"
  aqs-shear --strain 0 --ftol 1e-13 --reproducible "$FIX/random066.xyz" -o "$FIX/jammed066.h5" 2>/dev/null
}

setup() {
  load helpers
  cd "$BATS_TEST_TMPDIR"
}

@test "aqs-shear: gen-hs | aqs-shear | fabric pipe, with provenance of both tools" {
  run -0 --separate-stderr bash -c "gen-hs -n 64 --phi 0.5 --equil-sweeps 50 --sweeps 20 --seed 1 2>/dev/null | aqs-shear --strain 0.01 - | fabric --tol 1e-5 -"
  assert_output --partial "Z"
  t aqs-shear --strain 0.01 "$FIX/hs058.h5" -o out.h5 2>err
  run -0 h5 out.h5 "p = json.loads(f['parameters/provenance'][()]); print([r['tool'] for r in p])"
  assert_output "['gen-hs', 'aqs-shear']"
}

@test "aqs-shear: the series has one row per step, strain exact, stress and Z recorded" {
  run -0 --separate-stderr t aqs-shear --dgamma 1e-3 --strain 0.2 "$FIX/hs058.h5" -o out.h5 --series s.csv
  [ "$(summary_field "d['work']['steps']")" = 200 ]
  run -0 h5 out.h5 "o = f['series']; t = o['shear_stress_before/time'][:]; print(len(t), t[-1], f['particles/trajectory/box/shear_strain/value'][-1])"
  assert_output "201 0.2 0.2"
  # CSV: header + 201 rows; the residual never exceeds ftol.
  run -0 $PY -c "import numpy as np; d = np.genfromtxt('s.csv', delimiter=',', names=True, skip_header=1); print(len(d), bool((d['residual_force'] <= 1e-10).all()), bool((d['contact_number_geometric'] >= d['contact_number']).all()))"
  assert_output "201 True True"
  # The file and its series are one output: if either cannot be written, neither is left.
  run -73 --separate-stderr t aqs-shear --dgamma 1e-3 --strain 0.01 "$FIX/hs058.h5" -o out2.h5 --series /nonexistent/s.csv
  [[ ! -e out2.h5 ]]
  run -73 --separate-stderr t aqs-shear --dgamma 1e-3 --strain 0.01 "$FIX/hs058.h5" -o /nonexistent/o.h5 --series s2.csv
  [[ ! -e s2.csv ]]
}

@test "aqs-shear: SIGTERM leaves a checkpoint; --resume gives the same bits as an uninterrupted run" {
  # Strain 1.2 takes ~3.7 s here (0.4 took 0.6 s, too close to the 0.5 s before the signal).
  t aqs-shear --strain 1.2 --reproducible "$FIX/hs058.h5" -o full.h5 2>/dev/null
  aqs-shear --strain 1.2 --reproducible --checkpoint-every 0 "$FIX/hs058.h5" -o part.h5 2>part.err &
  local pid=$!
  sleep 0.5
  kill -TERM $pid 2>/dev/null || true   # already finished: the skip below says so
  local rc=0
  wait $pid || rc=$?
  if [ "$rc" -eq 0 ]; then skip "the run finished before the signal (machine too fast for this check)"; fi
  [ "$rc" -eq 1 ]
  grep -q "interrupted by signal 15" part.err
  run -0 h5 part.h5 "print(json.loads(f['parameters/provenance'][()])[-1]['result']['state']['complete'])"
  assert_output "False"
  run -0 t aqs-shear --resume --reproducible part.h5 -o part.h5
  run -0 $PY -c "
import h5py, numpy as np
a, b = h5py.File('full.h5', 'r'), h5py.File('part.h5', 'r')
same = np.array_equal(a['particles/trajectory/position/value'][-1], b['particles/trajectory/position/value'][-1])
obs = all(np.array_equal(a['series'][k]['value'][:], b['series'][k]['value'][:]) for k in a['series'])
print(same, obs)"
  assert_output "True True"
  # Physics options cannot change on resume; a complete run cannot be resumed.
  run -2 --separate-stderr t aqs-shear --resume --dgamma 1e-4 part.h5 -o x.h5
  assert_one_line_error aqs-shear "--dgamma"
  run -1 --separate-stderr t aqs-shear --resume part.h5 -o x.h5
  assert_one_line_error aqs-shear "complete"
}

@test "aqs-shear: a step that cannot converge keeps the last converged state; --resume --max-iterations finishes it" {
  t aqs-shear --dgamma 1e-4 --strain 1e-3 --ftol 1e-13 --reproducible "$FIX/jammed066.h5" -o full.h5 2>/dev/null
  run -1 --separate-stderr t aqs-shear --dgamma 1e-4 --strain 1e-3 --ftol 1e-13 --max-iterations 3 --reproducible "$FIX/jammed066.h5" -o part.h5
  assert_one_line_error aqs-shear "continue with --resume --max-iterations"
  run -0 h5 part.h5 "s = json.loads(f['parameters/provenance'][()])[-1]['result']['state']; print(s['complete'], s['stopped'], s['steps_done'])"
  assert_output "False minimisation failed 0"
  run -0 t aqs-shear --resume --max-iterations 200000 --reproducible part.h5 -o part.h5
  run -0 $PY -c "
import h5py, numpy as np
a, b = h5py.File('full.h5', 'r'), h5py.File('part.h5', 'r')
print(np.array_equal(a['particles/trajectory/position/value'][-1], b['particles/trajectory/position/value'][-1]))"
  assert_output "True"
}

@test "aqs-shear: strain steps below position resolution and tolerances below round-off are refused" {
  run -1 --separate-stderr t aqs-shear --dgamma 1e-17 --strain 1e-15 "$FIX/hs058.h5" -o out.h5
  assert_one_line_error aqs-shear "round-off"
  assert_no_output out.h5
  run -1 --separate-stderr t aqs-shear --strain 0 --ftol 1e-30 --max-iterations 2000 "$FIX/jammed066.h5" -o out.h5
  assert_one_line_error aqs-shear "raise --ftol"
  assert_no_output out.h5
  run -2 --separate-stderr t aqs-shear --min newton "$FIX/hs058.h5" -o out.h5
  assert_one_line_error aqs-shear "cg or fire"
}

@test "aqs-shear: strain steps of 5e-12 on a jammed packing, stress linear in strain" {
  run -0 --separate-stderr t aqs-shear --dgamma 5e-12 --strain 5e-11 --ftol 1e-14 "$FIX/jammed066.h5" -o fine.h5 --series s.csv
  run -0 $PY -c "
import numpy as np
d = np.genfromtxt('s.csv', delimiter=',', names=True, skip_header=1)
inc = np.diff(d['shear_stress']) / 5e-12
print(inc.min() > 0, np.ptp(inc) / inc.mean() < 1e-2, d['pressure'][0] > 1e-3)"
  assert_output "True True True"
}

@test "aqs-shear: phi = 0.26 shears through two box flips cheaply: rare collisions, few evaluations" {
  # A dilute fluid under shear: a few pairs touch at any time (Z ~ 0.1), each step needs
  # a short minimisation, never the hundreds of evaluations of a dense state.
  run -0 --separate-stderr t aqs-shear --dgamma 1e-3 --strain 2.2 "$FIX/hs026.h5" -o out.h5 --series s.csv
  run -0 $PY -c "
import numpy as np
d = np.genfromtxt('s.csv', delimiter=',', names=True, skip_header=1)
print(np.median(d['evaluations']) < 20, d['evaluations'].mean() < 25, d['contact_number_geometric'].mean() < 0.5)"
  assert_output "True True True"
  run -0 h5 out.h5 "e = f['particles/trajectory/box/edges/value'][-1]; print(f['particles/trajectory/box/shear_strain/value'][-1], abs(e[2][0]) <= e[0][0] / 2)"
  assert_output "2.2 True"
}

@test "aqs-shear: --contacts makes every geometric neighbour force-bearing, forces written" {
  run -0 --separate-stderr t aqs-shear --strain 0 --contacts 1e-5 --tol 1e-5 "$FIX/jammed066.h5" -o c.h5
  local zg zf
  zg=$(summary_field "d['work']['contacts']['z_geometric_before']")
  zf=$(summary_field "d['work']['contacts']['z_force_bearing']")
  # Compressing by 1 + tol brings every pair within sigma + tol into contact (it may add
  # none beyond: jammed state, gaps above tol are much larger than tol).
  run -0 $PY -c "print($zf >= $zg and $zf - $zg < 0.05)"
  assert_output "True"
  run -0 h5 c.h5 "c = f['connectivity/contact_data']; print(len(f['connectivity/contacts']) == len(c['force']), bool((c['force'][:] > 0).all()), bool((c['gap'][:] < 1e-5).all()))"
  assert_output "True True True"
}

@test "aqs-shear: --contact-forces rescaled keeps the scaled state; relaxed unjams a hypostatic one" {
  # A sheared phi = 0.58 state: Z ~ 4.4 geometric neighbours, below jamming (no rigid network).
  t aqs-shear --dgamma 1e-3 --strain 0.5 "$FIX/hs058.h5" -o s.h5 2>/dev/null
  run -0 --separate-stderr t aqs-shear --strain 0 --contacts 1e-3 --tol 1e-3 --contact-forces rescaled s.h5 -o r.h5
  local zg zf
  zg=$(summary_field "d['work']['contacts']['z_geometric_before']")
  zf=$(summary_field "d['work']['contacts']['z_force_bearing']")
  [ "$zf" = "$zg" ]   # unit diameters: r < sigma (1 + tol) is r < sigma + tol, pair for pair
  run -0 $PY -c "print($(summary_field "d['work']['contacts']['net_force_norm']") > 1e-4)"   # not a minimum
  assert_output "True"
  # Positions as they were; each force is the harmonic law at the scaled diameter.
  run -0 h5 r.h5 "
import h5py
x = f['particles/trajectory/position/value'][-1]
with h5py.File('s.h5', 'r') as g: x0 = g['particles/trajectory/position/value'][-1]
c = f['connectivity/contact_data']; s = 1 + 1e-3
print(bool((x == x0).all()), bool(np.allclose(c['force'][:], (1 - c['distance'][:] / s) / s, rtol=0, atol=1e-15)), bool((c['gap'][:] < 1e-3).all()))"
  assert_output "True True True"
  # Relaxed: minimising after the scaling removes almost every overlap (the paper's Table I
  # counts could not come from these).
  run -0 --separate-stderr t aqs-shear --strain 0 --contacts 1e-3 --tol 1e-3 s.h5 -o m.h5
  zf=$(summary_field "d['work']['contacts']['z_force_bearing']")
  run -0 $PY -c "print($zf < 0.1 * $zg)"
  assert_output "True"
  run -2 --separate-stderr t aqs-shear --strain 0 --contacts 1e-3 --contact-forces both s.h5 -o x.h5
  [[ $stderr == *"--contact-forces must be relaxed or rescaled"* ]]
  [ ! -e x.h5 ]
}

@test "aqs-shear: --until-steady stops at a detected steady state (phi = 0.26), before the strain limit" {
  run -0 --separate-stderr t aqs-shear --until-steady --steady-window 0.05 --dgamma 1e-3 --strain 5 "$FIX/hs026.h5" -o out.h5
  [ "$(summary_field "d['error']['steady_state']['reached']")" = True ]
  run -0 h5 out.h5 "print(json.loads(f['parameters/provenance'][()])[-1]['result']['state']['stopped'], f['particles/trajectory/box/shear_strain/value'][-1] < 5)"
  assert_output "steady state True"
}

@test "aqs-shear: FIRE, PCG and CG give the same first steps on a jammed packing" {
  for m in cg fire pcg; do
    t aqs-shear --min $m --dgamma 1e-6 --strain 1e-5 --ftol 1e-13 "$FIX/jammed066.h5" -o $m.h5 --series $m.csv 2>/dev/null
  done
  run -0 $PY -c "
import numpy as np
a = np.genfromtxt('cg.csv', delimiter=',', names=True, skip_header=1)
for m in ('fire', 'pcg'):
    b = np.genfromtxt(m + '.csv', delimiter=',', names=True, skip_header=1)
    print(m, np.allclose(a['shear_stress'], b['shear_stress'], rtol=1e-8, atol=1e-14), np.allclose(a['energy'], b['energy'], rtol=1e-8))"
  assert_line "fire True True"
  assert_line "pcg True True"
}

@test "aqs-shear: agrees with LAMMPS on the first steps from the same jammed start (oracle)" {
  [ -x /usr/bin/lmp ] || skip "LAMMPS not installed (scripts/install-deps.sh --oracles)"
  t "$REPO/scripts/lammps_aqs.py" "$FIX/jammed066.h5" --dgamma 1e-5 --steps 20 --ftol 1e-12 --out lmp.csv >/dev/null
  t aqs-shear --dgamma 1e-5 --strain 2e-4 --ftol 1e-12 "$FIX/jammed066.h5" -o ours.h5 --series ours.csv 2>/dev/null
  run -0 $PY -c "
import numpy as np
l = np.genfromtxt('lmp.csv', delimiter=',', names=True)
o = np.genfromtxt('ours.csv', delimiter=',', names=True, skip_header=1)
for k in ('shear_stress_before', 'shear_stress', 'energy'):
    err = np.abs(l[k] - o[k]).max() / np.abs(o[k]).max()
    print(k, err < 1e-6, err)"
  assert_line --partial "shear_stress_before True"
  assert_line --partial "shear_stress True"
  assert_line --partial "energy True"
}
