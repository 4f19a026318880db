#!/usr/bin/env bats
# dem-friction from the command line: the pipe from aqs-shear with provenance and the
# summary's error measure, the paper's two outcomes (a compressed jammed packing keeps its
# stress and contacts under friction; a dilute sheared state at phi = 0.45 loses them for
# any mu), no tangential history without friction, overdamped and mu = 100 runs, the
# refusal of a time step above the stability bound, bad values, the model choices recorded,
# and LAMMPS gran/hooke/history as an oracle (undamped; damped with its sliding rule, and the
# stress component that is its -pxz).

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  mkdir -p "$FIX"
  # A jammed soft-sphere packing (as in aqs-shear.bats): random centres at phi = 0.66, minimised.
  random_centres_xyz 128 0.66 7 "$FIX/random066.xyz"
  aqs-shear --strain 0 --ftol 1e-13 --reproducible "$FIX/random066.xyz" -o "$FIX/jammed066.h5" 2>/dev/null
  # A dilute sheared state: hard-sphere fluid at 0.45, AQS to strain 0.3 (Z ~ 1.5 at tol 1e-5).
  gen-hs -n 128 --phi 0.45 --equil-sweeps 100 --sweeps 20 --seed 5 --reproducible -o "$FIX/hs045.h5" 2>/dev/null
  aqs-shear --dgamma 1e-4 --strain 0.3 --reproducible "$FIX/hs045.h5" -o "$FIX/sheared045.h5" 2>/dev/null
}

setup() {
  load helpers
  cd "$BATS_TEST_TMPDIR"
}

@test "dem-friction: aqs-shear | dem-friction pipe; provenance, frames, velocities, series, summary" {
  run -0 --separate-stderr bash -c "aqs-shear --strain 0 --contacts 1e-5 '$FIX/jammed066.h5' 2>/dev/null | dem-friction --time 5 - -o out.h5 --series rows.csv"
  [ "$(summary_field "d['tool']")" = dem-friction ]
  check --summary "$stderr" "summary['error']['energy_balance'] < 1e-6" \
    "summary['error']['dt'] <= summary['error']['stability_bound']" "summary['wall_s'] > 0" \
    "summary['work']['verdict'] == 'jammed'"
  run -0 h5 out.h5 "
p = json.loads(f['parameters/provenance'][()])
a = f['particles/trajectory']
print([r['tool'] for r in p], 'wall_s' in p[-1]['result'], p[-1]['result']['error']['energy_balance'] < 1e-6)
print(a['position/value'].shape[0], a['velocity/value'].shape == a['position/value'].shape, 'angular_velocity' in a)
t = f['series/energy/time'][:]
print(len(t), t[0], t[-1], f['series/surviving_contacts/value'][0])"
  assert_line --index 0 "['aqs-shear', 'aqs-shear', 'dem-friction'] True True"
  assert_line --index 1 "2 True True"
  assert_line --index 2 "11 0.0 5.0 1.0"
  # The CSV holds the same rows.
  check --csv rows.csv "len(csv) == 11" "csv['time'][-1] == 5.0"
}

@test "dem-friction: a compressed jammed packing (phi = 0.66) keeps its stress and contacts for any mu" {
  for args in "--mu 0.01" "--mu 1" "--mu 100" "--mu 1 --zeta-n 3"; do
    run -0 --separate-stderr t dem-friction $args --time 20 "$FIX/jammed066.h5" -o out.h5
    [ "$(summary_field "d['work']['verdict']")" = jammed ] || { echo "$args: $stderr"; return 1; }
    check --summary "$stderr" "summary['work']['criterion']['z_initial'] > 6" \
      "summary['work']['criterion']['z_final'] > 0.95 * summary['work']['criterion']['z_initial']" \
      "abs(summary['work']['criterion']['stress_final']) > 0.5 * abs(summary['work']['criterion']['stress_initial'])"
  done
}

@test "dem-friction: a dilute sheared state (phi = 0.45) loses every contact and its stress for any mu" {
  for mu in 0.01 1 100; do
    run -0 --separate-stderr t dem-friction --mu $mu --time 20 "$FIX/sheared045.h5" -o out.h5
    [ "$(summary_field "d['work']['verdict']")" = unjammed ]
    check --summary "$stderr" "summary['work']['criterion']['z_initial'] > 0.5" \
      "summary['work']['criterion']['z_final'] == 0" "abs(summary['work']['criterion']['stress_initial']) > 0" \
      "summary['work']['criterion']['stress_final'] == 0" "summary['work']['surviving_contacts'] == 0"
  done
}

@test "dem-friction: msd is the mean squared non-affine displacement: summary, series and the frames agree" {
  # The dilute state flies apart a little (its overlaps push), a jammed one barely moves: the
  # summary's msd must be the mean of |x(T) - x(0)|^2 over the file's first and last frames
  # (minimum image; frame 0 is the start after the strain step), the series must start at 0.
  for state in sheared045 jammed066; do
    run -0 --separate-stderr t dem-friction --mu 1 --time 20 "$FIX/$state.h5" -o $state-out.h5
    msd=$(summary_field "d['work']['msd']['final']")
    run -0 h5 $state-out.h5 "
a = f['particles/trajectory']
x, H = a['position/value'][:], a['box/edges/value'][-1]
s = (x[-1] - x[0]) @ np.linalg.inv(H)
d = (s - np.round(s)) @ H
m = f['series/msd/value'][:]
direct = float((d ** 2).sum(1).mean())
print(direct > 1e-13 and abs(direct - $msd) <= 1e-9 * direct, m[0] == 0, abs(m[-1] - $msd) <= 1e-15 * $msd, '%.1e' % direct)"
    assert_line --index 0 --regexp "^True True True "
    echo "$state: $output" >&3
  done
}

@test "dem-friction: mu = 0 keeps no tangential history and no rotation; mu > 0 does" {
  run -0 --separate-stderr t dem-friction --mu 0 --time 5 "$FIX/jammed066.h5" -o frictionless.h5
  [ "$(summary_field "d['work']['tangential_springs']")" = 0 ]
  [ "$(summary_field "d['work']['rotation']")" = False ]
  run -0 h5 frictionless.h5 "print('angular_velocity' in f['particles/trajectory'], float(np.abs(f['series/rotational_energy/value'][:]).max()))"
  assert_output "False 0.0"
  run -0 --separate-stderr t dem-friction --mu 1 --time 5 "$FIX/jammed066.h5" -o friction.h5
  check --summary "$stderr" "summary['work']['tangential_springs'] > 300"
}

@test "dem-friction: overdamped contacts (zeta_n = 30) and mu = 100 run stably at the default step" {
  run -0 --separate-stderr t dem-friction --mu 1 --zeta-n 30 --time 5 "$FIX/jammed066.h5" -o od.h5
  check --summary "$stderr" "summary['error']['energy_balance'] < 1e-8" "summary['work']['dissipated']['damping'] > 0"
  run -0 --separate-stderr t dem-friction --mu 100 --strain-step 1e-3 --time 10 "$FIX/jammed066.h5" -o hi.h5
  check --summary "$stderr" "summary['error']['energy_balance'] < 1e-6" "summary['work']['verdict'] == 'jammed'"
}

@test "dem-friction: a time step above the stability bound is refused, naming the bound; no output" {
  run -1 --separate-stderr t dem-friction --zeta-n 30 --dt 0.05 "$FIX/jammed066.h5" -o out.h5
  assert_one_line_error dem-friction "stability bound"
  [[ $stderr == *"tangential contact with rotation"* ]]
  assert_no_output out.h5
  run -1 --separate-stderr t dem-friction --mu 0 --dt 1.5 "$FIX/jammed066.h5" -o out.h5
  assert_one_line_error dem-friction "above the explicit stability bound 1 of the normal contact"
  assert_no_output out.h5
}

@test "dem-friction: a default step the energy balance refuses is halved and the run restarted; a given --dt is refused" {
  # With --sliding lammps and zeta_t > 0 at mu = 0.01 the springs absorb the tangential dashpot's
  # force and the balance error is first order in dt (1.1e-3, 6.6e-4, 3.6e-4 at dt, dt/2, dt/4 on
  # this state): a limit of 8e-4 refuses the default step and accepts half of it.
  opts="--mu 0.01 --zeta-n 3 --time 50 --record-every 1 --normal-force linear --sliding lammps --max-balance-error 8e-4"
  run -0 --separate-stderr t dem-friction $opts "$FIX/sheared045.h5" -o full.h5 --max-balance-error 1
  dt0=$(summary_field "d['error']['dt']")
  check --summary "$stderr" "summary['error']['default_step_halvings'] == 0"
  run -0 --separate-stderr t dem-friction $opts "$FIX/sheared045.h5" -o halved.h5
  [[ $stderr == *"was refused (the energy balance is off by"*"halved and started again"* ]]
  check --summary "$stderr" "summary['error']['default_step_halvings'] == 1" \
    "abs(summary['error']['dt'] - $dt0 / 2) < 1e-12 * $dt0" "summary['error']['energy_balance'] < 8e-4" \
    "summary['work']['steps'] == round(50 / summary['error']['dt'])"
  # The file holds the halved run only: its first row at t = 0, its last at --time, and the
  # provenance's dt is the one that ran.
  run -0 h5 halved.h5 "
t = f['series/energy/time'][:]
p = json.loads(f['parameters/provenance'][()])[-1]['result']['error']
print(t[0], round(t[-1], 9), p['default_step_halvings'], p['dt'] == $dt0 / 2)"
  [ "$output" = "0.0 50.0 1 True" ]
  run -1 --separate-stderr t dem-friction $opts --dt "$dt0" "$FIX/sheared045.h5" -o given.h5
  assert_one_line_error dem-friction "the energy balance is off by"
  assert_no_output given.h5
}

@test "dem-friction: bad values and bad input give one line naming the option or file, no output" {
  for bad in "--sliding stick" "--normal-force soft" "--mu -1" "--kn 0" "--kn -2" "--time -1" "--zeta-n -3" "--eta -1" "--dt 0" "--compress 0.5" "--strain-step 1" "--mu nan"; do
    run -2 --separate-stderr t dem-friction $bad "$FIX/jammed066.h5" -o out.h5
    assert_one_line_error dem-friction "${bad%% *}"
    assert_no_output out.h5
  done
  # The file and its series are one output: if either cannot be written, neither is left.
  run -73 --separate-stderr t dem-friction --time 5 "$FIX/jammed066.h5" -o out.h5 --series /nonexistent/s.csv
  assert_no_output out.h5
  run -73 --separate-stderr t dem-friction --time 5 "$FIX/jammed066.h5" -o /nonexistent/o.h5 --series s.csv
  [[ ! -e s.csv ]]
  # The verdict reads the last tenth of the rows: a run shorter than 10 rows is refused.
  run -2 --separate-stderr t dem-friction --time 1 --record-every 0.5 "$FIX/jammed066.h5" -o out.h5
  assert_one_line_error dem-friction "--time must span at least 10 --record-every intervals"
  assert_no_output out.h5
  make_fixtures "$BATS_TEST_TMPDIR/zoo"
  run -65 --separate-stderr t dem-friction "$BATS_TEST_TMPDIR/zoo/nan.xyz" -o out.h5
  assert_one_line_error dem-friction "nan.xyz"
  assert_no_output out.h5
}

@test "dem-friction: tangential springs survive neighbour-list rebuilds (the skin changes nothing)" {
  # A violent start (random overlaps) with friction and damping rebuilds the list often at a
  # small skin and rarely at a large one; springs keyed by (i, j, image) make them identical.
  for s in 0.02 0.5; do
    run -0 --separate-stderr t dem-friction --mu 0.5 --zeta-n 3 --compress 0 --strain-step 0 --time 5 --record-every 0.25 \
      --skin $s "$FIX/random066.xyz" -o "s$s.h5" --series "s$s.csv"
  done
  run -0 $PY -c "
import json, numpy as np
a, b = (np.genfromtxt(f, delimiter=',', names=True, skip_header=1) for f in ['s0.02.csv', 's0.5.csv'])
print(bool((a == b).all()), len(a))"
  assert_output "True 21"
  builds() { h5 "$1" "print(json.loads(f['parameters/provenance'][()])[-1]['result']['work']['list_builds'])"; }
  small=$(builds s0.02.h5) large=$(builds s0.5.h5)
  (( small > 3 * large )) || { echo "list builds: skin 0.02 $small, skin 0.5 $large"; return 1; }
}

@test "dem-friction: LAMMPS gran/hooke/history oracle (30 frictional spheres, tilted box, from rest)" {
  [[ -x /usr/bin/lmp ]] || skip "LAMMPS (/usr/bin/lmp) is not installed"
  # The same model with zeta = 0 (where the Coulomb rules coincide): random overlapping
  # centres at phi = 0.5 in a box of tilt xz = 0.3 L, mu = 0.5, dt = 0.002, t = 2. Final
  # velocities and angular velocities agree to ~1e-5 of their largest value (the difference
  # is first order in dt: LAMMPS projects the spring into the tangent plane, we rotate it).
  run -0 $PY - "$REPO/tests" <<'EOF'
import subprocess, sys, numpy as np, h5py
sys.path.insert(0, sys.argv[1])
import lammps_gran
steps, dt = 1000, 0.002
lammps_gran.random_start(".")
lammps_gran.write_deck(".", mu=0.5, dt=dt, steps=steps, final_dump=True)
lammps_gran.run_lammps(".", timeout=60)
subprocess.run(["timeout", "60", "dem-friction", "--mu", "0.5", "--compress", "0", "--strain-step", "0", "--dt", str(dt),
                "--time", str(steps * dt), "--record-every", "0.1", "start.xyz", "-o", "dem.h5"], check=True, stderr=subprocess.DEVNULL)
lam = np.loadtxt("final.txt", skiprows=9)
a = h5py.File("dem.h5", "r")["particles/trajectory"]
v = a["velocity/value"][-1]
w = a["angular_velocity/value"][-1]
dv = np.abs(v - lam[:, 1:4]).max() / np.abs(lam[:, 1:4]).max()
dw = np.abs(w - lam[:, 4:7]).max() / np.abs(lam[:, 4:7]).max()
print(dv < 1e-4, dw < 1e-4, np.abs(lam[:, 4:7]).max() > 0.1, dv, dw)
EOF
  assert_output --partial "True True True"
}

@test "dem-friction: the model choices (normal force, sliding rule) are recorded in the summary and the file" {
  run -0 --separate-stderr t dem-friction --time 5 "$FIX/jammed066.h5" -o default.h5
  [ "$(summary_field "d['work']['model']['normal_force'] + ' ' + d['work']['model']['sliding']")" = "clipped cap" ]
  run -0 --separate-stderr t dem-friction --time 5 --allow-attraction "$FIX/jammed066.h5" -o a.h5
  [ "$(summary_field "d['work']['model']['normal_force']")" = linear ]
  run -0 --separate-stderr t dem-friction --time 5 --normal-force linear --sliding lammps "$FIX/jammed066.h5" -o l.h5
  [ "$(summary_field "d['work']['model']['normal_force'] + ' ' + d['work']['model']['sliding']")" = "linear lammps" ]
  run -0 h5 l.h5 "m = json.loads(f['parameters/provenance'][()])[-1]['result']['work']['model']; print(m['normal_force'], m['sliding'])"
  assert_output "linear lammps"
  run -2 --separate-stderr t dem-friction --time 5 --allow-attraction --normal-force clipped "$FIX/jammed066.h5" -o c.h5
  assert_one_line_error dem-friction "--allow-attraction contradicts"
  assert_no_output c.h5
}

@test "dem-friction: LAMMPS oracle with damping: --sliding lammps matches gran/hooke/history, cap does not; shear_stress_zx is -pxz" {
  [[ -x /usr/bin/lmp ]] || skip "LAMMPS (/usr/bin/lmp) is not installed"
  # 30 spheres from random overlapping centres (phi = 0.5, tilt 0.3 L), mu = 0.5, zeta_n = 3,
  # zeta_t = 1.5, the normal force not clipped (as LAMMPS), dt = 0.001, t = 2. With the LAMMPS
  # rule velocities and spins agree to ~1e-3 (first order in dt: LAMMPS's dashpot uses the
  # half-step velocity, ours the predicted one; 2.4e-3 at dt = 0.002); with the cap rule they
  # differ by 7 % / 15 % at both dt, the sliding rule's own effect. LAMMPS's -pxz is our S_zx
  # (4e-4), not S_xz (14 % off: the contacts' torque), and the symmetric one is their mean.
  run -0 $PY - "$REPO/tests" <<'EOF'
import subprocess, sys, numpy as np, h5py
sys.path.insert(0, sys.argv[1])
import lammps_gran
steps, dt = 2000, 0.001
lammps_gran.random_start(".")
lammps_gran.write_deck(".", mu=0.5, dt=dt, steps=steps, zeta_n=3.0, zeta_t=1.5, pxz=True, final_dump=True)
minus_pxz = lammps_gran.final_minus_pxz(lammps_gran.run_lammps(".", timeout=60))
lam = np.loadtxt("final.txt", skiprows=9)
res = {}
for rule in ["lammps", "cap"]:
    subprocess.run(["timeout", "60", "dem-friction", "--mu", "0.5", "--zeta-n", "3", "--zeta-t", "1.5", "--normal-force", "linear",
                    "--sliding", rule, "--compress", "0", "--strain-step", "0", "--dt", str(dt), "--time", str(steps * dt),
                    "--record-every", "0.1", "start.xyz", "-o", rule + ".h5"], check=True, stderr=subprocess.DEVNULL)
    f = h5py.File(rule + ".h5", "r")
    a, o = f["particles/trajectory"], f["observables"]
    v = a["velocity/value"][-1]
    w = a["angular_velocity/value"][-1]   # one [N][3] element per frame (H5MD 1.1)
    res[rule] = (np.abs(v - lam[:, 1:4]).max() / np.abs(lam[:, 1:4]).max(), np.abs(w - lam[:, 4:7]).max() / np.abs(lam[:, 4:7]).max(),
                 o["shear_stress/value"][-1], o["shear_stress_zx/value"][-1], o["shear_stress_symmetric/value"][-1])
dv, dw, xz, zx, sym = res["lammps"]
print("lammps", dv < 2e-3, dw < 2e-3, res["cap"][0] > 20 * dv, res["cap"][1] > 20 * dw)
print("stress", abs(zx - minus_pxz) < 2e-3 * abs(minus_pxz), abs(xz - minus_pxz) > 0.05 * abs(minus_pxz), abs(sym - (xz + zx) / 2) < 1e-15)
print(res, minus_pxz)
EOF
  assert_line --index 0 "lammps True True True True"
  assert_line --index 1 "stress True True True"
}

@test "dem-friction: --strain-step is an alias of --dgamma (one name per concept, as in aqs-shear)" {
  run -0 --separate-stderr t dem-friction --dgamma 1e-3 --time 5 --reproducible "$FIX/jammed066.h5" -o a.h5
  run -0 --separate-stderr t dem-friction --strain-step 1e-3 --time 5 --reproducible "$FIX/jammed066.h5" -o b.h5
  cmp <(h5 a.h5 "print(f['particles/trajectory/position/value'][-1].tobytes().hex(), f['observables/shear_stress/value'][:].tobytes().hex())") \
      <(h5 b.h5 "print(f['particles/trajectory/position/value'][-1].tobytes().hex(), f['observables/shear_stress/value'][:].tobytes().hex())")
  check --h5 a.h5 "prov[-1]['options']['dgamma'] == '1e-3'" "'strain-step' not in prov[-1]['options']"
  run -0 --separate-stderr t dem-friction --help
  assert_output --partial "(also --strain-step)"
}

@test "dem-friction: --snapshot-at is the file a shorter run ends with, bit for bit; the run's own file does not change" {
  # sheared045 unjams (chaotic: any difference in the dynamics grows), so equality is a strong test.
  opts="--mu 1 --zeta-n 3 --record-every 0.25 --reproducible"
  run -0 --separate-stderr t dem-friction $opts --time 4 "$FIX/sheared045.h5" -o short.h5
  dt=$(summary_field "d['error']['dt']")
  run -0 --separate-stderr t dem-friction $opts --time 8 --dt "$dt" "$FIX/sheared045.h5" -o plain.h5
  run -0 --separate-stderr t dem-friction $opts --time 8 --dt "$dt" --snapshot-at 4,6.1 --snapshot 'snap{T}.h5' \
    "$FIX/sheared045.h5" -o long.h5
  run -0 $PY - short.h5 snap4.h5 plain.h5 long.h5 snap6.1.h5 "$dt" <<'PY'
import h5py, json, sys
import numpy as np
short, snap, plain, long, snap61 = (h5py.File(p, "r") for p in sys.argv[1:6])
def same(a, b, what):
    for k in ("particles/trajectory/position/value", "particles/trajectory/velocity/value",
              "connectivity/contacts", "connectivity/contact_data/normal_force",
              "connectivity/contact_data/tangential_force_x"):
        if k in a or k in b:
            assert np.array_equal(a[k][()], b[k][()]), (what, k)
    for c in a["series"]:
        assert np.array_equal(a["series/" + c + "/value"][()], b["series/" + c + "/value"][()]), (what, c)
        assert np.array_equal(a["series/" + c + "/time"][()], b["series/" + c + "/time"][()]), (what, c)
work = lambda f: json.loads(f["parameters/provenance"][()])[-1]["result"]["work"]
same(short, snap, "snapshot at 4 against --time 4")
same(plain, long, "the run with snapshots against the run without")
ws, wn = work(short), work(snap)
assert ws["verdict"] == wn["verdict"] and ws["criterion"] == wn["criterion"], (ws, wn)
assert wn["snapshot"]["asked"] == 4 and wn["snapshot"]["of_run"] == 8 and abs(wn["time"] - 4) < 1e-12, wn
es = json.loads(snap["parameters/provenance"][()])[-1]["result"]["error"]
assert es["default_step_halvings"] == 0 and abs(es["dt"] - float(sys.argv[6])) <= 1e-12 * es["dt"], es
w61 = work(snap61)
t = snap61["series/energy/time"][()]
# 6.1 is between rows: the snapshot ends with a row at its own step, the run's rows do not keep it.
assert abs(t[-1] - 6.1) <= 0.5 * w61["dt"] + 1e-12 and w61["snapshot"]["asked"] == 6.1, (t[-3:], w61)
assert t[-1] not in long["series/energy/time"][()] and t[-2] in long["series/energy/time"][()], t[-3:]
print("ok", ws["verdict"], len(short["series/energy/time"][()]))
PY
  assert_output --partial "ok unjammed 17"
}

@test "dem-friction: --snapshot-at refuses times it cannot give, a pattern without {T}, and leaves no file" {
  for bad in "--snapshot-at 1 --snapshot s{T}.h5" "--snapshot-at 30 --snapshot s{T}.h5" "--snapshot-at 6,6 --snapshot s{T}.h5" \
    "--snapshot-at 6,8 --snapshot s.h5" "--snapshot-at 6" "--snapshot s{T}.h5" "--snapshot-at 6,x --snapshot s{T}.h5" \
    "--snapshot-at 6 --snapshot -"; do
    run -2 --separate-stderr t dem-friction --time 20 $bad "$FIX/jammed066.h5" -o out.h5
    assert_one_line_error dem-friction "snapshot"
    assert_no_output out.h5
  done
  run -73 --separate-stderr t dem-friction --time 20 --snapshot-at 6 --snapshot /nonexistent/s{T}.h5 "$FIX/jammed066.h5" -o out.h5
  assert_one_line_error dem-friction "/nonexistent"
  assert_no_output out.h5
  [ -z "$(ls s*.h5 2>/dev/null)" ]
}
