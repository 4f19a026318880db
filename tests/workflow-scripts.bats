#!/usr/bin/env bats
# The workflow's Python helpers: figure scripts select their inputs by the grid point of each
# path (scripts/sjio.py: select), so the order of a rule's inputs cannot mislabel a figure; the
# reference collection (scripts/collect_reference.py) computes its thresholds correctly.
load helpers

@test "figure scripts select by the grid point of each path: the order of a rule's inputs does not matter" {
  run -0 $PY - <<'PY'
import sys; sys.path.insert(0, "scripts")
import sjio
p = sjio.path_parameters("results/shear/n~2000/phi~0.627/dgamma~2.5e-5/mu~0.01/damping~30/seed~12/rate~0.1.h5")
assert p == dict(n=2000, phi=0.627, dgamma=2.5e-5, mu=0.01, damping=30, seed=12, rate=0.1), p
p = sjio.path_parameters("results/dem_step/n~64/phi~0.61/dgamma~1e-3/seed~1/mu~1_damping~3_dstep~1e-5.h5")
assert (p["mu"], p["damping"], p["dstep"]) == (1, 3, 1e-5), p
# DEM runs listed in any order: select() by (phi, mu, damping) as the config spells them.
paths = ["results/shear/n~64/phi~%s/dgamma~1e-3/mu~%s/damping~%s/seed~%d.h5" % (phi, mu, z, s)
         for phi in ["0.50", "0.61"] for mu in ["0.1", "1", "10"] for z in ["0", "3"] for s in (1, 2)]
for order in (paths, paths[::-1], sorted(paths)):
    got = sjio.select(order, phi="0.50", mu="1", damping="3")
    assert sorted(got) == ["results/shear/n~64/phi~0.50/dgamma~1e-3/mu~1/damping~3/seed~%d.h5" % s for s in (1, 2)], got
    assert sjio.select(order, phi="0.61", mu="0.1", damping="0", seed=2) == ["results/shear/n~64/phi~0.61/dgamma~1e-3/mu~0.1/damping~0/seed~2.h5"]
print("ok")
PY
  assert_output "ok"
}

@test "collect_reference: Z = 4 crossing and the percolation crossing of the smallest and largest N" {
  cd "$BATS_TEST_TMPDIR"
  mkdir -p config/reference
  cp "$REPO/config/reference/table1-paper.csv" config/reference/
  # Z(phi) linear through 3.5 at 0.50 and 4.5 at 0.60: Z = 4 at 0.55 exactly.
  for p in 0.50 0.60; do
    d=res/analysis/n~2000/phi~$p/dgamma~5e-5/mu~0/damping~0; mkdir -p $d
    z=$($PY -c "print(3.5 + ($p - 0.50) * 10)")
    cat > $d/fabric.json <<JSON
{"samples": 10, "mean": {"Z": {"mean": $z, "stderr": 0.01}, "Q6": {"mean": 0.03, "stderr": 0.001},
 "rattler_fraction": {"mean": 0.2, "stderr": 0.01}, "Z_non_rattler": {"mean": 5, "stderr": 0.01}},
 "per_file": []}
JSON
  done
  # Percolation: N = 500 rises slowly, N = 2000 steeply; they cross where 0.2 + 2 x = 5 x, x = phi - 0.55.
  for n in 500 2000; do for p in 0.55 0.65; do
    d=res/analysis/n~$n/phi~$p/dgamma~5e-5/mu~0/damping~0; mkdir -p $d
    prob=$($PY -c "x = $p - 0.55; print(0.2 + 2 * x if $n == 500 else 5 * x)")
    printf 'n,configurations,probability,probability_err\n%s,100,%s,0.01\n' $n $prob > $d/percolation.csv
  done; done
  run -0 $PY "$REPO/scripts/collect_reference.py" res out
  run -0 $PY - <<'PY'
import csv
rows = {r["quantity"]: r for r in csv.DictReader(open("out/thresholds.csv"))}
z4 = [r for q, r in rows.items() if q.startswith("phi where <Z> = 4")][0]
assert abs(float(z4["ours"]) - 0.55) < 1e-5 and 0 < float(z4["ours_err"]) < 1e-3, z4
assert z4["verdict"].startswith("agrees"), z4
perc = [r for q, r in rows.items() if "Z >= 6" in q][0]
x = 0.55 + 0.2 / 3
assert abs(float(perc["ours"]) - x) < 1e-5, (perc, x)
t1 = list(csv.DictReader(open("out/table1.csv")))
assert [r["phi"] for r in t1] == ["0.50", "0.60"] and t1[0]["configs"] == "10" and float(t1[0]["tol"]) == 1e-5
assert set(t1[0]) >= {"phi", "n", "configs", "seeds", "tol", "Z", "Z_err", "Q6", "Q6_err", "rattler_fraction",
                      "rattler_fraction_err", "Z_NR", "Z_NR_err"}
print("ok")
PY
  assert_output "ok"
}

@test "bench/decorrelation.py: the integrated correlation strain of an AR(1) series is its known value" {
  # x_{k+1} = a x_k + noise has C(k) = a^k, so gamma_int = d_gamma (1/2 + a / (1 - a)):
  # a = 0.9, d_gamma = 1e-3: 0.0095. 4 runs x 20,000 steps: Sokal's error ~5 %.
  cd "$BATS_TEST_TMPDIR"
  run -0 $PY -c "
import h5py, json, numpy as np, os
rng = np.random.default_rng(7)
for seed in range(1, 5):
    d = 'n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0'
    os.makedirs(d, exist_ok=True)
    with h5py.File('%s/seed~%d.h5' % (d, seed), 'w') as f:
        prov = [{'tool': 'aqs-shear', 'options': {'snapshot-from': '0.5', 'dgamma': '1e-3'}, 'result': {'work': {'n': 64}}}]
        f['parameters/provenance'] = json.dumps(prov)
        n = 20500
        t = np.arange(n) * 1e-3
        for q, a in [('shear_stress_before', 0.9), ('contact_number_geometric', 0.9), ('energy_before', 0.5)]:
            x = np.zeros(n); e = rng.normal(size=n)
            for k in range(1, n):
                x[k] = a * x[k - 1] + e[k]
            f['series/%s/time' % q] = t
            f['series/%s/value' % q] = x + (3.0 if q == 'shear_stress_before' else 0.0)
print('ok')"
  assert_output "ok"
  echo broken > n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0/seed~9.h5
  run -0 --separate-stderr $PY "$REPO/bench/decorrelation.py" --lags 0.01 n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0/seed~*.h5
  [[ "$stderr" == *"skipped n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0/seed~9.h5"* ]]
  run -0 $PY -c "
import re, sys
rows = [l.split('|')[1:-1] for l in sys.stdin.read().splitlines() if l.startswith('| 64 ')]
got = {r[5].strip(): r for r in rows}
assert set(got) == {'stress', 'Z', 'energy'} and all(r[3].strip() == '4' for r in rows), rows
for q, want in [('stress', 0.0095), ('Z', 0.0095), ('energy', 1e-3 * (0.5 + 1.0))]:
    g, err = (float(v) for v in re.findall(r'[0-9.]+', got[q][6])[:2])
    assert abs(g - want) < 3 * err + 1e-12 and err < 0.1 * want, (q, g, err, want)
c = float(got['stress'][9])            # C(0.01) = 0.9^10 = 0.349
assert abs(c - 0.349) < 0.05, c
print('ok')" <<<"$output"
  assert_output "ok"
}
