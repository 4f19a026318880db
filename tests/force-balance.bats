#!/usr/bin/env bats
# force-balance: static force balance with Coulomb friction from geometry alone (issue 27).
# Physics: a jammed harmonic packing (ls-compress, then aqs-shear minimisation above contact)
# balances without friction, its own harmonic forces being one balanced network, checked in
# numpy outside our code; a dilute fluid carries no load at any mu; a zig-zag chain needs
# mu_min = tan(beta), bracketed by the two polygons; the forces written are balanced when
# recomputed from the file. Then pipes, the summary, and refusals.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export D="$BATS_FILE_TMPDIR"
  gen-hs -n 256 --phi 0.45 --equil-sweeps 1000 --sweeps 0 --seed 5 -o "$D/fluid045.h5" 2>/dev/null
  ls-compress --rate 0.01 "$D/fluid045.h5" -o "$D/ls.h5" 2>/dev/null
  # LS states are arrested, not jammed: grow the diameters by 1e-3 (aqs-shear --contacts), then
  # minimise at those diameters; --contacts 0 lists the overlapping pairs with their forces.
  aqs-shear --strain 0 --tol 1e-3 --contacts 1e-3 "$D/ls.h5" 2>/dev/null |
    aqs-shear --strain 0 --contacts 0 - -o "$D/jammed.h5" 2>/dev/null
  gen-hs -n 128 --phi 0.30 --equil-sweeps 50 --sweeps 0 --seed 3 -o "$D/dilute.h5" 2>/dev/null
  # A zig-zag chain wrapping the box along x, bonds at beta = 0.4 rad to x, in a tilted plane.
  $PY - "$D/zigzag.xyz" <<'PY'
import math, sys
beta, phi = 0.4, 0.7
s, h = math.cos(beta), 0.5 * math.sin(beta)
w = (0, math.sin(phi), math.cos(phi))
with open(sys.argv[1], "w") as f:
    f.write('4\nLattice="%r 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3:diameter:R:1 pbc="T T T"\n' % (4 * s))
    for k in range(4):
        z = h if k % 2 else -h
        f.write("X %r %r %r 1\n" % (k * s, 2 + z * w[1], 2 + z * w[2]))
PY
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

# Net force and torque/radius per sphere of the network in FILE, recomputed here from its
# positions and per-contact data (normal force NAME_N along the branch vector, tangential
# vector NAME_T_x/y/z, or none), over the mean normal force: prints the two maxima.
balance_py() {
  $PY - "$@" <<'PY'
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1]); fn_name = sys.argv[2]; ft_name = sys.argv[3] if len(sys.argv) > 3 else ""
x = f["particles/trajectory/position/value"][-1]; H = f["particles/trajectory/box/edges/value"][-1].T
dia = f["particles/trajectory/diameter"][:]
pairs = f["connectivity/contacts"][:]; cd = f["connectivity/contact_data"]
fn = cd[fn_name][:]
d = x[pairs[:, 1]] - x[pairs[:, 0]]
s = d @ np.linalg.inv(H).T; s -= np.round(s); d = s @ H.T
n = d / np.linalg.norm(d, axis=1)[:, None]
ft = np.stack([cd[ft_name + "_" + a][:] for a in "xyz"], axis=1) if ft_name else np.zeros_like(n)
on_j = fn[:, None] * n + ft
force = np.zeros_like(x); torque = np.zeros_like(x)
np.add.at(force, pairs[:, 1], on_j); np.add.at(force, pairs[:, 0], -on_j)
t = -np.cross(n, ft)  # (contact point - centre) x force, over the radius, at both ends
np.add.at(torque, pairs[:, 1], t); np.add.at(torque, pairs[:, 0], t)
mean = fn[fn > 0].mean()
print(np.linalg.norm(force, axis=1).max() / mean, np.linalg.norm(torque, axis=1).max() / mean)
PY
}

@test "a jammed harmonic packing balances without friction; its harmonic forces are one such network" {
  # The certificate, outside our code: the harmonic forces balance every sphere.
  read -r fres tres < <(balance_py "$D/jammed.h5" force)
  $PY -c "assert $fres < 1e-6, $fres"
  run -0 --separate-stderr t force-balance --mu 0 --guess none --format json "$D/jammed.h5" -o fb.json
  check --json fb.json --summary "$stderr" "js['frames'][0]['verdict'] == 'feasible'" \
    "js['frames'][0]['contact_source'] == 'file'" "js['frames'][0]['lp_solves'] == 1" \
    "js['frames'][0]['wrap_rank'] == 3" "summary['error']['residual_force'] < 1e-9" \
    "summary['work']['verdict'] == 'feasible'" "js['frames'][0]['witness'] is None"
  # From the file's harmonic forces (--guess auto): the balanced network nearest them, no LP.
  run -0 --separate-stderr t force-balance --mu 0 --format json "$D/jammed.h5" -o near.json
  check --json near.json --summary "$stderr" "js['frames'][0]['verdict'] == 'feasible'" \
    "js['frames'][0]['lp_solves'] == 0" "js['frames'][0]['witness']['found']" \
    "js['frames'][0]['witness']['guess_residual_force'] < 1e-6" "summary['error']['residual_force'] < 1e-12" \
    "summary['work']['witnesses_found'] == 1" "js['frames'][0]['wrap_rank'] == 3"
  # mu_min = 0 exactly: the frictionless LP answers first.
  run -0 --separate-stderr t force-balance --find-mu --format json "$D/jammed.h5" -o mu.json
  check --json mu.json "js['frames'][0]['mu'] == 0" "js['frames'][0]['inscribed']['hi'] == 0" \
    "js['frames'][0]['mu_min_relative_gap'] == 0"
  # The backbone holds every sphere the harmonic forces load.
  run -0 --separate-stderr t force-balance --mu 0 --backbone --format json "$D/jammed.h5" -o bb.json
  loaded=$($PY -c "
import h5py, numpy as np; f = h5py.File('$D/jammed.h5'); p = f['connectivity/contacts'][:]
print(len(np.unique(p[f['connectivity/contact_data/force'][:] > 0])))")
  check --json bb.json "js['frames'][0]['backbone'] >= $loaded" \
    "js['frames'][0]['backbone'] <= js['frames'][0]['lp_spheres']"
}

@test "the network written balances when recomputed from the file, in the layout dem-friction uses" {
  run -0 --separate-stderr t force-balance --mu 0.2 "$D/jammed.h5" -o forces.h5
  read -r fres tres < <(balance_py forces.h5 balance_normal_force balance_tangential_force)
  $PY -c "assert $fres < 1e-8 and $tres < 1e-8, ($fres, $tres)"
  check --h5 forces.h5 "prov[-1]['tool'] == 'force-balance'" "prov[-2]['tool'] == 'aqs-shear'" \
    "len(h5['connectivity/contact_data/balance_normal_force']) == len(h5['connectivity/contacts'])" \
    "abs(h5['connectivity/contact_data/balance_normal_force'][:].mean() - 1) < 1e-9" \
    "'force' in h5['connectivity/contact_data']" \
    "(h5['connectivity/contact_data/balance_tangential_force'][:] <= 0.2 * h5['connectivity/contact_data/balance_normal_force'][:] + 1e-9).all()" \
    "'balance_load' in h5['particles/trajectory'] and 'balance_rattler' in h5['particles/trajectory']" \
    "h5['particles/trajectory/position/value'].shape[0] == 1"
  # Extended XYZ keeps the per-sphere part.
  run -0 --separate-stderr t force-balance --mu 0.2 "$D/jammed.h5" -o forces.xyz
  head -n 2 forces.xyz | tail -n 1 | grep -q "balance_load:R:1"
}

@test "a dilute fluid carries no load at any friction" {
  run -0 --separate-stderr t force-balance --tol 1e-5 --mu 1 --format json "$D/dilute.h5" -o d.json
  check --json d.json "js['frames'][0]['verdict'] == 'infeasible'" "js['frames'][0]['wrap_rank'] == 0"
  run -0 --separate-stderr t force-balance --find-mu --contacts-from geometric --tol 1e-3 --format json "$D/dilute.h5" -o f.json
  check --json f.json "js['frames'][0]['verdict'] == 'infeasible'" "js['frames'][0]['inscribed']['lo'] == 1000"
}

@test "a zig-zag chain needs mu_min = tan(beta), between the circumscribed and inscribed brackets" {
  run -0 --separate-stderr t force-balance --tol 1e-5 --find-mu --mu-rtol 1e-3 --format json "$D/zigzag.xyz" -o z.json
  check --json z.json --summary "$stderr" "js['frames'][0]['circumscribed']['lo'] <= np.tan(0.4) <= js['frames'][0]['inscribed']['hi']" \
    "js['frames'][0]['inscribed']['hi'] / js['frames'][0]['inscribed']['lo'] <= 1.001 + 1e-12" \
    "abs(js['frames'][0]['friction_ratio_max'] - np.tan(0.4)) < 1e-9" \
    "summary['work']['lp_solves'] > 3" "summary['error']['mu_min_relative_gap'] < 1 - np.cos(np.pi / 16) + 3e-3"
  # The circumscribed polygon alone, by its own bisection: the inscribed bracket times cos(pi/K).
  run -0 --separate-stderr t force-balance --tol 1e-5 --find-mu --cone circumscribed --mu-rtol 1e-3 --format json "$D/zigzag.xyz" -o c.json
  check --json c.json "js['frames'][0]['circumscribed']['lo'] <= np.tan(0.4) <= js['frames'][0]['circumscribed']['hi'] / np.cos(np.pi / 16)"
  # More facets, a smaller gap.
  run -0 --separate-stderr t force-balance --tol 1e-5 --find-mu --facets 4 --mu-rtol 1e-3 "$D/zigzag.xyz" -o k4.csv
  run -0 --separate-stderr t force-balance --tol 1e-5 --find-mu --facets 32 --mu-rtol 1e-3 "$D/zigzag.xyz" -o k32.csv
  check --csv k4.csv "csv['mu_min_relative_gap'] > 0.25"
  check --csv k32.csv "csv['mu_min_relative_gap'] < 0.007"
  # At one mu: feasible above tan(beta) / cos(pi/K) = 0.4311 (the inscribed polygon holds that
  # disc), infeasible below tan(beta) cos(pi/K) = 0.4147 (the circumscribed one lies in that
  # disc), undecided where only the circumscribed polygon balances (the inscribed bracket's lo).
  run -0 --separate-stderr t force-balance --tol 1e-5 --mu 0.432 "$D/zigzag.xyz" -o a.csv
  check --csv a.csv "csv['verdict'] == 'feasible'"
  run -0 --separate-stderr t force-balance --tol 1e-5 --mu 0.414 "$D/zigzag.xyz" -o b.csv
  check --csv b.csv "csv['verdict'] == 'infeasible'"
  lo=$($PY -c "import json; print(repr(json.load(open('z.json'))['frames'][0]['inscribed']['lo']))")
  run -0 --separate-stderr t force-balance --tol 1e-5 --mu "$lo" "$D/zigzag.xyz" -o u.csv
  check --csv u.csv "csv['verdict'] == 'undecided'" "csv['solution_cone'] == 'circumscribed'"
}

@test "a bent chain wrapping the box (an arch's shape, chords that turn) balances at no mu, where the zig-zag needs only tan(beta): the torque rows make each sphere a two-force member" {
  # Centres at heights 0, h, h, 0 per period (bonds at 30 deg, flat, -30 deg, flat): each
  # sphere's two contact forces must lie along its chord (zero force and torque), and the chords
  # of neighbours are not parallel, so only the zero network balances, at any mu; force balance
  # alone (no torque rows) would allow it from mu = tan(30 deg) (one force along the chain axis,
  # checked with the oracle's torque rows removed). No external load, no supports:
  # docs/force-balance.md, "Why no frictional arch".
  $PY - bent.xyz <<'PY'
import math, sys
h = 0.5
a = math.sqrt(1 - h * h)
with open(sys.argv[1], "w") as f:
    f.write('4\nLattice="%r 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3:diameter:R:1 pbc="T T T"\n' % (2 * a + 2))
    for x, y in zip((0, a, a + 1, 2 * a + 1), (0, h, h, 0)):
        f.write("X %r %r 2 1\n" % (x, 2 + y))
PY
  for mu in 1 1000; do
    run -0 --separate-stderr t force-balance --tol 1e-5 --mu $mu --format json bent.xyz -o b$mu.json
    check --json b$mu.json "js['frames'][0]['verdict'] == 'infeasible'" "js['frames'][0]['lp_contacts'] == 4" \
      "js['frames'][0]['geometric_rattlers'] == 0"
  done
  run -0 --separate-stderr t force-balance --tol 1e-5 --find-mu --format json bent.xyz -o bf.json
  check --json bf.json "js['frames'][0]['verdict'] == 'infeasible'"
  # The conic oracle agrees (tests/socp_oracle.py, the exact cone, its own balance equations).
  run -0 --separate-stderr t force-balance --tol 1e-5 --mu 1 bent.xyz -o bent.h5
  run -0 $PY "$REPO/tests/socp_oracle.py" bent.h5 1 1000
  assert_output $'1 infeasible\n1000 infeasible'
}

@test "reads a pipe, writes CSV to stdout, ends with a JSON summary with work and error parts" {
  run -0 --separate-stderr bash -c "cat '$D/jammed.h5' | force-balance --mu 0 --guess none -"
  [[ ${lines[0]} == "# force-balance --mu 0 --guess none -" ]]
  assert_line --regexp '^frame,n,contacts,contact_source,'
  check --summary "$stderr" "summary['tool'] == 'force-balance'" "summary['work']['lp_solves'] == 1" \
    "summary['work']['iterations'] > 0" "'lp_seconds' in summary['work']" \
    "'residual_torque' in summary['error']" "summary['status'] == 'ok'"
}

@test "refusals: bad values, impossible combinations, a file without contacts, all with one line" {
  run -2 --separate-stderr t force-balance --mu -1 "$D/jammed.h5"
  assert_one_line_error force-balance "--mu"
  run -2 --separate-stderr t force-balance --mu 1 --find-mu "$D/jammed.h5"
  assert_one_line_error force-balance "--find-mu"
  run -2 --separate-stderr t force-balance --facets 2 "$D/jammed.h5"
  assert_one_line_error force-balance "--facets"
  run -2 --separate-stderr t force-balance --cone round "$D/jammed.h5"
  assert_one_line_error force-balance "--cone"
  run -2 --separate-stderr t force-balance --certificate-every -1 "$D/jammed.h5"
  assert_one_line_error force-balance "--certificate-every"
  run -2 --separate-stderr t force-balance --anderson -1 "$D/jammed.h5"
  assert_one_line_error force-balance "--anderson must be in [0, 50]"
  run -2 --separate-stderr t force-balance --anderson 51 "$D/jammed.h5"
  assert_one_line_error force-balance "--anderson must be in [0, 50]"
  run -2 --separate-stderr t force-balance --backbone --balance-tol 1e-3 "$D/jammed.h5"
  assert_one_line_error force-balance "--balance-tol"
  run -2 --separate-stderr t force-balance --frames all "$D/jammed.h5" -o out.h5
  assert_one_line_error force-balance "--frames all"
  assert_no_output out.h5
  # a guess nothing would use: the LP search over mu, an LP's least-friction network
  run -2 --separate-stderr t force-balance --find-mu --guess uniform --tol 1e-6 "$D/jammed.h5" -o out.csv
  assert_one_line_error force-balance "--guess uniform seeds a witness search"
  assert_no_output out.csv
  run -2 --separate-stderr t force-balance --mu 1 --guess file --network least-friction "$D/jammed.h5"
  assert_one_line_error force-balance "--guess file cannot give --network least-friction"
  # Geometric contacts need a tolerance, as fabric's and percolate's do (no default: issue 29.3).
  run -2 --separate-stderr t force-balance --mu 1 "$D/dilute.h5" -o out.csv
  assert_one_line_error force-balance "--tol is required for geometric contacts"
  assert_no_output out.csv
  run -65 --separate-stderr t force-balance --contacts-from file "$D/dilute.h5" -o out.csv
  assert_one_line_error force-balance "dilute.h5: --contacts-from file: the file has no contact list"
  assert_no_output out.csv
}

@test "an empty contact list (every contact open) is a list: infeasible, not refused" {
  # aqs-shear --contacts on the dilute fluid lists no pair within 1e-9: an empty [0, 2] list,
  # as a DEM run whose contacts all opened writes it (before, the file had no list at all and
  # force-balance --contacts-from file refused it, failing the study's rule on unjammed DEM states).
  t aqs-shear --strain 0 --contacts 1e-9 "$D/dilute.h5" -o listed.h5 2>/dev/null
  run -0 $PY -c "import h5py; print(h5py.File('listed.h5')['connectivity/contacts'].shape)"
  assert_output "(0, 2)"
  run -0 --separate-stderr t force-balance --find-mu --contacts-from file --format json listed.h5 -o out.json
  run -0 $PY -c "
import json; fr = json.load(open('out.json'))['frames'][0]
assert fr['contact_source'] == 'file' and fr['contacts'] == 0 and fr['verdict'] == 'infeasible', fr
print('ok')"
  assert_output "ok"
}

@test "--time-limit: a network the LP cannot decide in time is refused (exit 1, named, nothing written); in time, the same answer as without" {
  # The jammed 256-sphere packing with friction and 64 facets: seconds of simplex here; 1 ms is not enough.
  run -1 --separate-stderr force-balance --mu 0.5 --facets 64 --time-limit 0.001 --guess none --format json "$D/jammed.h5" -o tl.json
  assert_one_line_error force-balance
  [[ "$stderr" == *"no verdict within --time-limit 0.001 s of LP solving"*"contacts"* ]]
  [[ ! -e tl.json ]]
  run -0 --separate-stderr force-balance --mu 0.5 --facets 8 --guess none --format json "$D/jammed.h5" -o free.json
  run -0 --separate-stderr force-balance --mu 0.5 --facets 8 --guess none --time-limit 600 --format json "$D/jammed.h5" -o limited.json
  run -0 $PY -c "
import json
a, b = (json.load(open(f))['frames'][0] for f in ('free.json', 'limited.json'))
assert a['verdict'] == b['verdict'] and a['contacts'] == b['contacts'], (a, b)
print(a['verdict'])"
  assert_output feasible
  run -2 --separate-stderr force-balance --mu 0.5 --time-limit -1 "$D/jammed.h5" -o x.json
}

@test "a DEM final state: the balanced network nearest its own forces, or the certificate that none exists, agrees with the LP at every mu" {
  # dem-friction writes the tangential force vector (on j), so its forces can be checked here,
  # outside our code: they balance to the state's kinetic residue. Then force-balance --guess
  # file finds a balanced network near them wherever it can; it may fail to find one (the LP
  # then decides), but must never find one where the LP says there is none.
  t dem-friction --mu 1 --zeta-n 3 --time 50 "$D/jammed.h5" -o dem.h5 2>/dev/null
  read -r fres tres < <(balance_py dem.h5 normal_force tangential_force)
  $PY -c "assert $fres < 1e-4 and $tres < 1e-4, ($fres, $tres)"
  t dem-compress --mu 1 --zeta-n 3 "$D/fluid045.h5" -o compressed.h5 2>/dev/null
  found=0 certified=0
  for f in dem compressed; do
    for mu in 0.05 0.2 1; do
      force-balance --mu "$mu" --guess file --facets 8 --format json "$f.h5" -o near.json 2>/dev/null
      force-balance --mu "$mu" --guess none --facets 8 --format json "$f.h5" -o lp.json 2>/dev/null
      read -r a b < <($PY - <<'PY'
import json
near, lp = (json.load(open(f))["frames"][0] for f in ("near.json", "lp.json"))
w = near["witness"]
if w["found"]:  # a certificate: the LP (inscribed or circumscribed polygon) agrees
    assert lp["verdict"] in ("feasible", "undecided"), (near, lp)
    assert near["verdict"] == "feasible" and near["lp_solves"] == 0 and near["residual_force"] < 1e-9, near
    assert near["friction_ratio_max"] <= near["mu"] * (1 + 1e-12), near
elif w["infeasible"]:  # the opposite certificate (a motion opening every contact): the LP agrees
    assert lp["verdict"] in ("infeasible", "undecided"), (near, lp)
    assert near["verdict"] == "infeasible" and near["lp_solves"] == 0 and w["certificate_margin"] > 1e-9, near
else:
    assert near["verdict"] == lp["verdict"], (near, lp)
print(int(w["found"]), int(w["infeasible"]))
PY
)
      found=$((found + a)) certified=$((certified + b))
    done
  done
  # At its own mu the DEM state's network is found (its forces are inside the cone already).
  force-balance --mu 1 --format json dem.h5 -o own.json 2>/dev/null
  check --json own.json "js['frames'][0]['witness']['found']" "js['frames'][0]['witness']['rounds'] <= 5"
  [[ $found -ge 2 ]]
  # The frictional packing (Z ~ 4.5) at mu = 0.05 and 0.2 has no network: the search's steps
  # certify it without the LP (a virtual motion opening every contact by more than mu |slip|).
  [[ $certified -ge 1 ]]
  # --certificate-every 0: the same verdict from the LP.
  force-balance --mu 0.05 --guess file --certificate-every 0 --facets 8 --format json compressed.h5 -o off.json 2>/dev/null
  check --json off.json "js['frames'][0]['verdict'] == 'infeasible'" "not js['frames'][0]['witness']['infeasible']" \
    "js['frames'][0]['lp_solves'] >= 1" "js['frames'][0]['witness']['certificate_tries'] == 0"
}

@test "--mu --dual-rounds: below mu_min, where the witness stalls, a searched motion certifies that no network exists, as the LP says" {
  # The frictional packing's mu_min is about 0.5 (the test below). At 0.45 the primal witness
  # search stalls undecided (neither a network nor a certificate from its steps) and, by
  # default, the LP decides: infeasible. With --dual-rounds the search for the motion itself
  # (lib/force_witness.hpp) finds one that opens every contact by more than mu |slip|, checked
  # in double: the same verdict with no LP solve.
  t dem-compress --mu 1 --zeta-n 3 "$D/fluid045.h5" -o compressed.h5 2>/dev/null
  force-balance --mu 0.45 --facets 16 --format json compressed.h5 -o lp.json 2>/dev/null
  force-balance --mu 0.45 --dual-rounds 3000 --facets 16 --format json compressed.h5 -o dual.json 2>/dev/null
  check --json lp.json "js['frames'][0]['verdict'] == 'infeasible'" "js['frames'][0]['lp_solves'] >= 1" \
    "not js['frames'][0]['witness']['found'] and not js['frames'][0]['witness']['infeasible']" \
    "js['frames'][0]['witness']['dual_rounds'] == 0"
  # The dual search starts where the primal one stopped: the same primal rounds in both runs.
  rounds=$(/usr/bin/python3 -c "import json; print(json.load(open('lp.json'))['frames'][0]['witness']['rounds'])")
  check --json dual.json "js['frames'][0]['verdict'] == 'infeasible'" "js['frames'][0]['lp_solves'] == 0" \
    "js['frames'][0]['witness']['infeasible']" "0 < js['frames'][0]['witness']['dual_rounds'] <= 3000" \
    "js['frames'][0]['witness']['certificate_margin'] > 1e-9" "js['frames'][0]['witness']['rounds'] == $rounds"
  # Above mu_min the dual search never runs (the network is found first) and cannot certify.
  force-balance --mu 1 --dual-rounds 3000 --format json compressed.h5 -o own.json 2>/dev/null
  check --json own.json "js['frames'][0]['verdict'] == 'feasible'" "js['frames'][0]['witness']['dual_rounds'] == 0"
  run -2 --separate-stderr force-balance --mu 0.45 --dual-rounds -1 compressed.h5 -o x.json
  assert_one_line_error force-balance "--dual-rounds"
  [[ ! -e x.json ]]
}

@test "--guess uniform: a state without forces (geometric contacts) gets the witness from geometry alone, and it agrees with the LP" {
  # The frictional packing's geometric contacts (r < sigma + 1e-4) carry no forces, so the
  # file cannot seed the witness; --guess uniform starts Douglas-Rachford from the same normal
  # force on every contact. Above mu_min (about 0.5: the LP's bracket below) it finds a network
  # that balances, checked in double, inside the true cone at mu; well below, its steps certify
  # that none exists; no LP either way. The LP says the same.
  t dem-compress --mu 1 --zeta-n 3 "$D/fluid045.h5" -o compressed.h5 2>/dev/null
  G=(--contacts-from geometric --tol 1e-4)
  force-balance --find-mu "${G[@]}" --format json compressed.h5 -o lp.json 2>/dev/null
  for mu in 1 0.25; do
    force-balance --mu $mu --guess uniform "${G[@]}" --format json compressed.h5 -o u$mu.json 2>/dev/null
    force-balance --mu $mu "${G[@]}" --format json compressed.h5 -o l$mu.json 2>/dev/null
  done
  run -0 $PY - <<'PY'
import json
lp = json.load(open("lp.json"))["frames"][0]
lo, hi = lp["circumscribed"]["lo"], lp["inscribed"]["hi"]
assert 0.25 < lo < hi < 1, (lo, hi)
u1, l1, u2, l2 = (json.load(open(f))["frames"][0] for f in ("u1.json", "l1.json", "u0.25.json", "l0.25.json"))
assert u1["guess"] == "uniform normal forces" and u1["witness"]["found"], u1["witness"]
assert u1["verdict"] == l1["verdict"] == "feasible" and u1["lp_solves"] == 0, (u1, l1)
assert u1["residual_force"] < 1e-9 and u1["residual_torque"] < 1e-9 and u1["friction_ratio_max"] <= 1 + 1e-12, u1
assert u2["witness"]["infeasible"] and u2["witness"]["certificate_margin"] > 1e-9, u2["witness"]
assert u2["verdict"] == l2["verdict"] == "infeasible" and u2["lp_solves"] == 0, (u2, l2)
print("ok")
PY
  assert_output ok
  # --find-mu from the uniform guess: the true cone's bracket, no LP, overlapping the LP's.
  run -0 --separate-stderr t force-balance --find-mu --mu-search witness --guess uniform "${G[@]}" --format json \
    compressed.h5 -o w.json
  run -0 $PY -c "
import json
lp, w = (json.load(open(f))['frames'][0] for f in ('lp.json', 'w.json'))
lo, hi = w['exact']['lo'], w['exact']['hi']
assert w['lp_solves'] == 0 and w['mu_search']['found'] >= 1 and w['mu_search']['certified'] >= 1, w['mu_search']
assert 0.25 < lo < hi < 1 and lo <= lp['inscribed']['hi'] and lp['circumscribed']['lo'] <= hi, (w['exact'], lp)
print('ok')"
  assert_output ok
  run -2 --separate-stderr force-balance --mu 1 --guess everything "${G[@]}" compressed.h5 -o x.json
  assert_one_line_error force-balance "--guess"
  [[ ! -e x.json ]]
}

@test "at N = 2000, a Fig. 4 steady state (0.61, the committed state) balances from geometry alone at mu = 1, recomputed from the file, and is certified unbalanceable at mu = 0.05, in seconds and with no LP" {
  # The paper's test at its own size: the frictionless steady state's geometric contacts (r <
  # sigma + 1e-5, 5,218 of them, 5,203 once the geometric rattlers go; mean f_n 1 over those) carry a network in the true cone at mu = 1 (mu_min is bracketed
  # in [0.10, 1] in validation/n2000/fig4_mu_min.csv), and at mu = 0.05 a virtual motion opens
  # every contact by more than mu |slip|. --time-limit 1 keeps the LP out: were the witness to
  # fail, the LP could not decide in 1 s and the tool would exit 1. (~2 s each, ~6 s at mu = 0.05.)
  S="$REPO/validation/n2000/states/phi~0.61/seed~1/dgamma~1e-5.h5md"
  G=(--guess uniform --contacts-from geometric --tol 1e-5 --time-limit 1)
  run -0 --separate-stderr t force-balance --mu 1 "${G[@]}" "$S" -o forces.h5
  read -r fres tres < <(balance_py forces.h5 balance_normal_force balance_tangential_force)
  $PY -c "assert $fres < 1e-9 and $tres < 1e-9, ($fres, $tres)"
  check --h5 forces.h5 "len(h5['connectivity/contacts']) == 5218" \
    "abs(h5['connectivity/contact_data/balance_normal_force'][:].sum() / 5203 - 1) < 1e-9" \
    "(h5['connectivity/contact_data/balance_normal_force'][:] >= 0).all()" \
    "(h5['connectivity/contact_data/balance_tangential_force'][:] <= 1.0 * h5['connectivity/contact_data/balance_normal_force'][:] + 1e-9).all()" \
    "h5['connectivity/contact_data/balance_tangential_force'][:].max() > 0.1"
  # Anderson acceleration (the default, --anderson 5) against the plain Douglas-Rachford rounds:
  # the same verdict from fewer rounds (79 against 157), each network checked the same way.
  for m in 0 5; do
    run -0 --separate-stderr t force-balance --mu 1 "${G[@]}" --anderson $m --format json "$S" -o aa$m.json
  done
  run -0 $PY -c "
import json
plain, fast = (json.load(open(f))['frames'][0] for f in ('aa0.json', 'aa5.json'))
for b in plain, fast:
    assert b['verdict'] == 'feasible' and b['witness']['found'] and b['residual_force'] < 1e-9, b['witness']
assert plain['witness']['anderson_rejected'] == 0
assert fast['witness']['rounds'] < 0.6 * plain['witness']['rounds'], (fast['witness'], plain['witness'])
print('ok')"
  assert_output ok
  # 0.627 seed 5 at mu = 1: found (plain rounds: at round 89) only if the projections near
  # acceptance are exact (with |A x| <= 1e-12 |x| they plateau at a violation of 1.3e-10, just
  # above the 1e-10 accepted)
  run -0 --separate-stderr t force-balance --mu 1 "${G[@]}" --format json \
    "$REPO/validation/n2000/states/phi~0.627/seed~5/dgamma~1e-5.h5md" -o dense.json
  run -0 $PY -c "
import json
b = json.load(open('dense.json'))['frames'][0]
assert b['verdict'] == 'feasible' and b['lp_solves'] == 0 and b['witness']['found'], b['witness']
assert b['residual_force'] < 1e-9 and b['friction_ratio_max'] <= 1 + 1e-12, b
print('ok')"
  assert_output ok
  run -0 --separate-stderr t force-balance --mu 0.05 "${G[@]}" --format json "$S" -o low.json
  run -0 $PY -c "
import json
b = json.load(open('low.json'))['frames'][0]
assert b['verdict'] == 'infeasible' and b['lp_solves'] == 0 and b['witness']['infeasible'], b
assert b['witness']['certificate_margin'] > 1e-9, b['witness']
print('ok')"
  assert_output ok
}

@test "at N = 2000, the slowest steady state (0.58) balances from geometry at mu = 1 with about one solve per Douglas-Rachford round: each projection refined from the last" {
  # Each round projects z onto the balanced networks by solves with the factor of A A^T;
  # refined from the last round's projection (P_S is linear, and what a solve leaves lies in
  # the range of A^T, which the next projection removes), the first solve leaves the residual of
  # one round's change of z, so one solve a round suffices where refining from z took two
  # (measured: 1,216 solves in 1,069 rounds, against 2,174 in 1,008). --time-limit 1 keeps the LP
  # out. (~8 s.)
  S="$REPO/validation/n2000/states/phi~0.58/seed~1/dgamma~1e-5.h5md"
  run -0 --separate-stderr t force-balance --mu 1 --guess uniform --contacts-from geometric --tol 1e-5 --time-limit 1 \
    --format json "$S" -o hard.json
  run -0 $PY -c "
import json
b = json.load(open('hard.json'))['frames'][0]
w = b['witness']
assert b['verdict'] == 'feasible' and b['lp_solves'] == 0 and w['found'], w
assert b['residual_force'] < 1e-9 and b['residual_torque'] < 1e-9 and b['friction_ratio_max'] <= 1 + 1e-12, b
assert 500 < w['rounds'] < 2000 and w['solves'] < 1.3 * w['rounds'], w
print('ok')"
  assert_output ok
}

@test "--mu-search witness: the true cone's bracket from the DEM's own forces holds the LP's, with no LP; --lp-fallback narrows it" {
  # A frictional packing (dem-compress, mu = 1): mu_min is a number between 0.05 and 1 (the
  # witness test above). Each witness test either finds a network (hi = its own |f_t| / f_n) or
  # certifies none (lo = the motion's reach), in the true cone; the LP search brackets the same
  # mu_min between its polygons. Both hold it, so the intervals must overlap.
  t dem-compress --mu 1 --zeta-n 3 "$D/fluid045.h5" -o compressed.h5 2>/dev/null
  run -0 --separate-stderr t force-balance --find-mu --format json compressed.h5 -o lp.json
  run -0 --separate-stderr t force-balance --find-mu --mu-search witness --format json compressed.h5 -o w.json
  check --json w.json --summary "$stderr" "js['frames'][0]['verdict'] == 'feasible'" \
    "js['frames'][0]['lp_solves'] == 0" "js['frames'][0]['mu_search']['found'] >= 1" \
    "js['frames'][0]['mu_search']['certified'] >= 2" "js['frames'][0]['residual_force'] < 1e-9" \
    "js['frames'][0]['friction_ratio_max'] <= js['frames'][0]['exact']['hi'] * (1 + 1e-12)" \
    "js['frames'][0]['inscribed']['hi'] is None" "summary['error']['mu_min_relative_gap'] > 0"
  run -0 $PY -c "
import json
lp, w = (json.load(open(f))['frames'][0] for f in ('lp.json', 'w.json'))
lo, hi = w['exact']['lo'], w['exact']['hi']
assert 0.05 < lo < hi < 1, w['exact']
assert lo <= lp['inscribed']['hi'] and lp['circumscribed']['lo'] <= hi, (w['exact'], lp['inscribed'], lp['circumscribed'])
print('ok')"
  assert_output ok
  # The LP deciding the tests the witness leaves open: a bracket at the polygons' resolution.
  run -0 --separate-stderr t force-balance --find-mu --mu-search witness --lp-fallback --format json compressed.h5 -o f.json
  run -0 $PY -c "
import json, math
lp, w, f = (json.load(open(x))['frames'][0] for x in ('lp.json', 'w.json', 'f.json'))
assert f['mu_search']['lp_tests'] >= 1 and f['lp_solves'] >= 1, f['mu_search']
assert w['exact']['lo'] <= f['exact']['lo'] <= f['exact']['hi'] <= w['exact']['hi'], (w['exact'], f['exact'])
assert f['mu_min_relative_gap'] < 2 * (1 - math.cos(math.pi / 16)) + 0.02, f['mu_min_relative_gap']
assert f['exact']['lo'] <= lp['inscribed']['hi'] and lp['circumscribed']['lo'] <= f['exact']['hi']
print('ok')"
  assert_output ok
  # Refusals: not a --mu option, needs the file's forces.
  run -2 --separate-stderr force-balance --mu 1 --mu-search witness compressed.h5 -o x.json
  assert_one_line_error force-balance "--mu-search witness"
  run -2 --separate-stderr force-balance --find-mu --lp-fallback compressed.h5 -o x.json
  assert_one_line_error force-balance "--lp-fallback"
  run -65 --separate-stderr force-balance --find-mu --mu-search witness --contacts-from geometric --tol 1e-3 "$D/dilute.h5" -o x.json
  assert_one_line_error force-balance "dilute.h5: --mu-search witness"
  [[ ! -e x.json ]]
}

@test "an independent interior-point solver in the exact Coulomb cone (cvxopt's SOCP) finds the same mu_min: tan(beta) on the zig-zag chain, and inside the polygon bracket on a frictional packing" {
  # tests/socp_oracle.py: the balance equations and the true cone |f_t| <= mu f_n written from
  # their definition (null space of the equilibrium matrix by SVD, every contact kept), solved
  # by cvxopt's conelp, its network checked in the cone; mu_min by bisection of its verdicts.
  # The zig-zag chain: mu_min = tan(0.4) = 0.42279 exactly.
  run -0 --separate-stderr t force-balance --tol 1e-5 --mu 1 "$D/zigzag.xyz" -o zigzag.h5
  run -0 $PY "$REPO/tests/socp_oracle.py" zigzag.h5 0.4225 0.4231 0
  assert_output $'0.4225 infeasible\n0.4231 feasible\n0 infeasible'
  # The frictional packing (dem-compress, mu = 1; 443 contacts): the LP's bracket from the
  # circumscribed 16-gon's lo to the inscribed one's hi holds mu_min (0.4996-0.5140); the SOCP's
  # own bisection to 0.2 % must overlap it (measured: [0.50295, 0.50352], K = 64's bracket
  # [0.50307, 0.50396]).
  t dem-compress --mu 1 --zeta-n 3 "$D/fluid045.h5" -o compressed.h5 2>/dev/null
  run -0 --separate-stderr t force-balance --find-mu --facets 16 --format json compressed.h5 -o lp.json
  run -0 --separate-stderr t force-balance --mu 1 compressed.h5 -o contacts.h5
  read -r lo hi < <($PY "$REPO/tests/socp_oracle.py" contacts.h5 --bisect 0.2 0.9 2e-3)
  run -0 $PY -c "
import json
lp = json.load(open('lp.json'))['frames'][0]
c_lo, i_hi = lp['circumscribed']['lo'], lp['inscribed']['hi']
assert $lo <= i_hi and c_lo <= $hi, ($lo, $hi, c_lo, i_hi)
assert $hi / $lo < 1.003 and 0.3 < $lo < 0.8, ($lo, $hi)
print('ok')"
  assert_output ok
}
