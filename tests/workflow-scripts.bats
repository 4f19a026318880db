#!/usr/bin/env bats
# The workflow's Python helpers: figure scripts select their inputs by the grid point of each
# path (scripts/sjio.py: select), so the order of a rule's inputs cannot mislabel a figure; the
# reference collection (scripts/collect_reference.py) computes its thresholds correctly.
load helpers
# The rules' scripts import sjio from scripts/, which the Snakefile puts on PYTHONPATH; tests/ holds
# the tests' own formulas (wilson.py).
setup() { export PYTHONPATH="$REPO/scripts:$REPO/tests"; }

@test "figure scripts select by the grid point of each path: the order of a rule's inputs does not matter" {
  run -0 $PY - <<'PY'
import sys; sys.path.insert(0, "scripts")
import sjio
p = sjio.path_parameters("results/shear/n~2000/phi~0.627/dgamma~2.5e-5/mu~0.01/damping~30/seed~12/rate~0.1.h5md")
assert p == dict(n=2000, phi=0.627, dgamma=2.5e-5, mu=0.01, damping=30, seed=12, rate=0.1), p
p = sjio.path_parameters("results/dem_step/n~64/phi~0.61/dgamma~1e-3/seed~1/mu~1_damping~3_dstep~1e-5.h5md")
assert (p["mu"], p["damping"], p["dstep"]) == (1, 3, 1e-5), p
# DEM runs listed in any order: select() by (phi, mu, damping) as the config spells them.
paths = ["results/shear/n~64/phi~%s/dgamma~1e-3/mu~%s/damping~%s/seed~%d.h5md" % (phi, mu, z, s)
         for phi in ["0.50", "0.61"] for mu in ["0.1", "1", "10"] for z in ["0", "3"] for s in (1, 2)]
for order in (paths, paths[::-1], sorted(paths)):
    got = sjio.select(order, phi="0.50", mu="1", damping="3")
    assert sorted(got) == ["results/shear/n~64/phi~0.50/dgamma~1e-3/mu~1/damping~3/seed~%d.h5md" % s for s in (1, 2)], got
    assert sjio.select(order, phi="0.61", mu="0.1", damping="0", seed=2) == ["results/shear/n~64/phi~0.61/dgamma~1e-3/mu~0.1/damping~0/seed~2.h5md"]
print("ok")
PY
  assert_output "ok"
}

@test "figure and table scripts read their inputs by the parameters of each path: reversed inputs, the same outputs" {
  # Every script that takes several inputs of one kind (SI Fig. 2, Figs. 1, 2, 3a, Table I, the
  # grid table) on synthetic analysis files whose numbers depend on the point, run with the
  # rule's inputs in expand() order and reversed: the same bytes (a script reading by
  # position would swap the labels of two curves or rows).
  cd "$BATS_TEST_TMPDIR"
  run -0 $PY - "$REPO" <<'PY'
import json, os, runpy, sys, types, filecmp
repo = sys.argv[1]
def gofr(path, a):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("# gofr\nkind,x,r,g,z\n")
        for k in range(1, 8):
            x = 10.0 ** -k
            f.write("log,%r,%r,%r,%r\n" % (x, 1 + x, a * x ** -0.5, 4 + a - k / 10))
        for k in range(9):
            r = 1.5 + 0.1 * k
            f.write("linear,%r,%r,%r,%r\n" % (r - 1, r, 1 + a * (k % 3), 6 + a))
def fabric(path, a):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    q = lambda m: {"mean": m, "stderr": 0.01 * a}
    d = {"samples": 10 + int(10 * a), "mean": {"Z": q(3 + a), "Z_non_rattler": q(4 + a), "Q6": q(0.05 * a),
         "rattler_fraction": q(0.5 / a), "phi": q(0.5 + a / 100), "anisotropy": q(0.1 * a)},
         "per_file": [{"file": "s%d" % s, "Z": 3 + a + s / 10, "Q6": 0.05, "rattler_fraction": 0.2,
                       "Z_non_rattler": 4.4} for s in (1, 2)]}
    for z in range(2, 8):
        d["mean"]["P(Z=%d)" % z] = q(a / (z + a))
    json.dump(d, open(path, "w"))
def freevol(path, a):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("# freevol\nv_lo,v_hi,v,density,density_err\n")
        for k in range(1, 8):
            f.write("%r,%r,%r,%r,0\n" % (10.0 ** -k, 10.0 ** (1 - k), 10.0 ** (0.5 - k), a * 10.0 ** k))
ns = lambda **kw: types.SimpleNamespace(**kw)
point = lambda phi, n=64: "res/analysis/n~%d/phi~%s/dgamma~5e-5/mu~0/damping~0" % (n, phi)
phis, dgs, strains = ["0.55", "0.58", "0.60"], ["1e-6", "5e-7"], ["0", "0.1", "0.5"]
for i, phi in enumerate(phis):
    gofr(point(phi) + "/gofr.csv", 1 + i), fabric(point(phi) + "/fabric.json", 1 + i)
    freevol(point(phi) + "/freevol.csv", 1 + i)
    for j, dg in enumerate(dgs):
        gofr("res/refine/%s/dg~%s_gofr.csv" % (point(phi)[13:], dg), 1 + i + 3 * j)
for i, g in enumerate(strains):
    d = "res/strain/n~64/phi~0.58/gamma~%s/" % g
    gofr(d + "gofr.csv", 2 + i), fabric(d + "fabric.json", 2 + i), freevol(d + "freevol.csv", 2 + i)
gofr("res/jammed/n~64/gofr.csv", 9), fabric("res/jammed/n~64/fabric.json", 9), freevol("res/jammed/n~64/freevol.csv", 9)
jam = dict(jammed_gofr=["res/jammed/n~64/gofr.csv"], jammed_fabric=["res/jammed/n~64/fabric.json"],
           jammed_freevol=["res/jammed/n~64/freevol.csv"])
per_phi = lambda name: [point(p) + "/" + name for p in phis]
fig1 = lambda name: ["res/strain/n~64/phi~0.58/gamma~%s/%s" % (g, name) for g in strains]
points = [dict(n=n, phi=p, dgamma="5e-5", mu="0", damping="0") for n in (64, 128) for p in phis]
iso_paths = ["res/analysis/iso/n~64/mu~%s/seed~%d/fabric.json" % (m, s) for m in ("0.1", "1", "10") for s in (1, 2)]
for k, pth in enumerate(iso_paths):
    fabric(pth, 1 + k)
for pt in points[3:]:
    fabric(point(pt["phi"], 128) + "/fabric.json", 5 + phis.index(pt["phi"]))
cases = {
    "plot_si2.py": (["res/refine/%s/dg~%s_gofr.csv" % (point(p)[13:], dg) for p in phis for dg in dgs], {},
                    ns(n=64, phis=phis, dgs=dgs, seeds=2, tol=1e-5), ["png"]),
    "plot_fig1.py": (None, dict(gofr=fig1("gofr.csv"), fabric=fig1("fabric.json"), freevol=fig1("freevol.csv"), **jam),
                     ns(n=64, phi="0.58", strains=strains, seeds=2), ["png"]),
    "plot_fig2.py": (None, dict(gofr=per_phi("gofr.csv"), fabric=per_phi("fabric.json"), freevol=per_phi("freevol.csv"), **jam),
                     ns(n=64, phis=phis, seeds=2), ["png"]),
    "plot_fig3a.py": (None, dict(fabric=per_phi("fabric.json"), paper=repo + "/config/reference/table1-paper.csv",
                                 iso=iso_paths),
                      ns(n=64, phis=phis), ["png"]),
    "table1.py": (None, dict(fabric=per_phi("fabric.json"), paper=repo + "/config/reference/table1-paper.csv"),
                  ns(n=64, phis=phis), ["csv", "md"]),
    "grid_table.py": (["res/analysis/n~%d/phi~%s/dgamma~5e-5/mu~0/damping~0/fabric.json" % (pt["n"], pt["phi"])
                       for pt in points], {}, ns(points=points), [0]),
}
class Input(list):  # snakemake's named input list: a list with attributes
    pass
os.chdir(repo)  # the scripts find sjio under ./scripts, as under Snakemake
tmp = os.environ["BATS_TEST_TMPDIR"]
for script, (plain, named, params, outs) in cases.items():
    for order in ("given", "reversed"):
        flip = (lambda l: l[::-1]) if order == "reversed" else (lambda l: list(l))
        fix = lambda p: p if os.path.isabs(p) else os.path.join(tmp, p)
        inp = Input(flip([fix(p) for p in plain]) if plain else [])
        for k, v in named.items():
            setattr(inp, k, flip([fix(p) for p in v]) if isinstance(v, list) else v)
        files = {o: "%s/%s.%s.%s" % (tmp, script, order, o if isinstance(o, str) else "csv") for o in outs + ["pdf"]}
        out = Input(files[o] for o in outs) if outs == [0] else ns(**{o: files[o] for o in outs + ["pdf"] if isinstance(o, str)})
        runpy.run_path(repo + "/scripts/" + script, init_globals={"snakemake": ns(input=inp, output=out, params=params)})
    for o in outs:
        a, b = ("%s/%s.%s.%s" % (tmp, script, order, o if isinstance(o, str) else "csv") for order in ("given", "reversed"))
        assert filecmp.cmp(a, b, shallow=False), (script, o, "reversed inputs changed the output")
print("ok", len(cases))
PY
  assert_output "ok 6"
}

@test "every script a rule runs with a log: file sends its stderr there" {
  run -0 $PY - "$REPO" <<'PY'
import glob, re, sys
repo = sys.argv[1]
seen = 0
pending = {"scripts/estimate_cost.py"}   # rule summary's script, being changed on another branch
for smk in glob.glob(repo + "/rules/*.smk"):
    for rule in re.split(r"^rule ", open(smk).read(), flags=re.M)[1:]:
        script = re.search(r'^\s+script:\s*"\.\./(scripts/[^"]+)"', rule, re.M)
        if script and re.search(r"^\s+log:", rule, re.M) and script.group(1) not in pending:
            text = open(repo + "/" + script.group(1)).read()
            assert re.search(r"^\s*sjio\.log_to_rule\(snakemake\)", text, re.M), (rule.split(":")[0], script.group(1))
            seen += 1
assert seen >= 17, seen   # every figure and table script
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
    # The continued states (d_gamma = 1e-5): the same curves shifted down by 0.02 in phi.
    d=res/analysis/n~$n/phi~$($PY -c "print('%.2f' % ($p - 0.02))")/dgamma~1e-5/mu~0/damping~0; mkdir -p $d
    printf 'n,configurations,probability,probability_err\n%s,30,%s,0.01\n' $n $prob > $d/percolation.csv
  done; done
  # Two steady states at 0.60 for the g(r) power law: its row must be gofr's own fit on them.
  d=res/shear/n~2000/phi~0.60/dgamma~5e-5/mu~0/damping~0; mkdir -p $d
  gen-hs -n 128 --phi 0.58 --equil-sweeps 50 --sweeps 10 --seed 3 --reproducible -o fluid.h5md 2>/dev/null
  aqs-shear --dgamma 1e-3 --strain 0.4 --snapshot-every 0.1 --snapshot-from 0.2 fluid.h5md -o $d/seed~1.h5md 2>/dev/null
  aqs-shear --dgamma 1e-3 --strain 0.5 --snapshot-every 0.1 --snapshot-from 0.2 fluid.h5md -o $d/seed~2.h5md 2>/dev/null
  gofr --log-bins --find-tol --format json -o /dev/null $d/seed~1.h5md $d/seed~2.h5md 2> gofr.err
  run -0 $PY "$REPO/scripts/collect_reference.py" res out
  run -0 $PY - <<'PY'
import csv, json
g = list(csv.DictReader(open("out/gofr_power_law.csv")))
direct = json.loads(open("gofr.err").read().strip().splitlines()[-1])
assert [(r["phi"], r["dgamma"], r["seeds"], r["configs"]) for r in g] == [("0.60", "5e-5", "2", str(direct["work"]["frames"]))], g
assert abs(float(g[0]["gamma"]) + direct["error"]["tol_power_law_exponent"]) < 1e-3 * abs(float(g[0]["gamma"])), (g, direct)
rows = {r["quantity"]: r for r in csv.DictReader(open("out/thresholds.csv"))}
z4 = [r for q, r in rows.items() if q.startswith("phi where <Z> = 4")][0]
assert abs(float(z4["ours"]) - 0.55) < 1e-5 and 0 < float(z4["ours_err"]) < 1e-3, z4
assert z4["verdict"].startswith("agrees"), z4
perc = [r for q, r in rows.items() if "Z >= 6" in q][0]
x = 0.55 + 0.2 / 3
assert abs(float(perc["ours"]) - x) < 1e-5, (perc, x)
cont = [r for q, r in rows.items() if "Z >= 6 at d_gamma = 1e-5" in q][0]
assert abs(float(cont["ours"]) - (x - 0.02)) < 1e-5, (cont, x - 0.02)
p = list(csv.DictReader(open("out/percolation.csv")))
assert [(r["dgamma"], r["n"], r["phi"]) for r in p if r["rule"] == "z6"] == \
    [("5e-5", "500", "0.55"), ("5e-5", "500", "0.65"), ("5e-5", "2000", "0.55"), ("5e-5", "2000", "0.65"),
     ("1e-5", "500", "0.53"), ("1e-5", "500", "0.63"), ("1e-5", "2000", "0.53"), ("1e-5", "2000", "0.63")], p
t1 = list(csv.DictReader(open("out/table1.csv")))
assert [r["phi"] for r in t1] == ["0.50", "0.60"] and t1[0]["configs"] == "10" and float(t1[0]["tol"]) == 1e-5
assert set(t1[0]) >= {"phi", "n", "configs", "seeds", "tol", "Z", "Z_err", "Q6", "Q6_err", "rattler_fraction",
                      "rattler_fraction_err", "Z_NR", "Z_NR_err"}
print("ok")
PY
  assert_output "ok"
}

@test "collect_reference --merge: a study collected in two run directories gives the tables and thresholds of one" {
  # A run directory that did not survive the machine is redone in parts: collecting part A,
  # then part B with --merge, must give what collecting A and B together gives, keep A's rows,
  # add B's job times, and never replace a copied output already there.
  cd "$BATS_TEST_TMPDIR"
  mkdir -p config/reference
  cp "$REPO/config/reference/table1-paper.csv" config/reference/
  point() { echo "analysis/n~$1/phi~$2/dgamma~5e-5/mu~0/damping~0"; }
  for part in a b; do
    [[ $part == a ]] && p=0.50 || p=0.60
    for r in res_$part res_all; do
      d=$r/$(point 2000 $p); mkdir -p $d
      printf '{"samples": 10, "mean": {"Z": {"mean": %s, "stderr": 0.01}, "Q6": {"mean": 0.03, "stderr": 0.001}, "rattler_fraction": {"mean": 0.2, "stderr": 0.01}, "Z_non_rattler": {"mean": 5, "stderr": 0.01}}, "per_file": []}' \
        $($PY -c "print(3.5 + ($p - 0.50) * 10)") > $d/fabric.json
      for n in 500 2000; do
        q=$($PY -c "print('%.2f' % ($p + 0.05))")
        d=$r/$(point $n $q); mkdir -p $d
        printf 'n,configurations,probability,probability_err\n%s,100,%s,0.01\n' $n \
          $($PY -c "x = $q - 0.55; print(0.2 + 2 * x if $n == 500 else 5 * x)") > $d/percolation.csv
      done
    done
    mkdir -p benchmarks_$part/shear/n~2000
    printf 's\th:m:s\n%s\t0\n' $([[ $part == a ]] && echo 100 || echo 50) > benchmarks_$part/shear/n~2000/x.tsv
  done
  echo "from part a" > res_a/grid.csv; echo "from part b" > res_b/grid.csv
  rm -rf benchmarks; cp -r benchmarks_a benchmarks
  run -0 $PY "$REPO/scripts/collect_reference.py" res_a out
  rm -rf benchmarks; cp -r benchmarks_b benchmarks
  run -0 $PY "$REPO/scripts/collect_reference.py" --merge res_b out
  run -0 $PY "$REPO/scripts/collect_reference.py" res_all whole
  run -0 $PY - <<'PY'
import csv
t = lambda d, f: list(csv.DictReader(open("%s/%s" % (d, f))))
assert [r["phi"] for r in t("out", "table1.csv")] == ["0.50", "0.60"], t("out", "table1.csv")
assert t("out", "table1.csv") == t("whole", "table1.csv")
assert t("out", "percolation.csv") == t("whole", "percolation.csv"), t("out", "percolation.csv")
th = lambda d: {r["quantity"]: r for r in t(d, "thresholds.csv")}
a, b = th("out"), th("whole")
assert set(a) == set(b), (a, b)
for q in a:
    assert a[q]["verdict"] == b[q]["verdict"], (q, a[q], b[q])
    if a[q]["ours"] and b[q]["ours"][0] not in "(<>":
        assert abs(float(a[q]["ours"]) - float(b[q]["ours"])) < 1e-4, (q, a[q], b[q])
perc = [r for q, r in a.items() if "Z >= 6" in q][0]
assert abs(float(perc["ours"]) - (0.55 + 0.2 / 3)) < 1e-4, perc
assert open("out/grid.csv").read() == "from part a\n"
cost = {r["rule"]: r for r in t("out", "cost.csv")}
assert cost["shear"]["jobs"] == "2" and float(cost["shear"]["seconds"]) == 150, cost
print("ok")
PY
  assert_output "ok"
}

@test "collect_reference: percolation curves that touch at P = 0 or 1 do not cross there; no crossing gives a bound" {
  cd "$BATS_TEST_TMPDIR"
  mkdir -p config/reference
  cp "$REPO/config/reference/table1-paper.csv" config/reference/
  # D + 1 = 4 as measured at N = 500 / 2000: both 0 at 0.45, 0.69 / 0.82 at 0.50, both 1 at 0.54.
  for row in "500 0.45 0" "2000 0.45 0" "500 0.50 0.69" "2000 0.50 0.82" "500 0.54 1" "2000 0.54 1"; do
    set -- $row
    d=res/analysis/n~$1/phi~$2/dgamma~5e-5/mu~0/damping~0; mkdir -p $d
    printf 'n,configurations,probability,probability_err\n%s,55,%s,0.05\n' $1 $3 > $d/percolation_stable4.csv
  done
  run -0 $PY "$REPO/scripts/collect_reference.py" res out
  run -0 $PY - <<'PY'
import csv
rows = {r["quantity"]: r for r in csv.DictReader(open("out/thresholds.csv"))}
d4 = [r for q, r in rows.items() if "D + 1 = 4" in q][0]
assert d4["ours"] == "(0.45, 0.50)" and d4["ours_err"] == "", d4   # P = 0 at both N at 0.45
assert d4["verdict"].startswith("bound only") and "disagrees" in d4["verdict"], d4
z6 = [r for q, r in rows.items() if "Z >= 6" in q][0]
assert z6["verdict"] == "not measured", z6
print("ok")
PY
  assert_output "ok"
}

@test "collect_reference: a verdict allows the paper's rounding (0.55 stands for 0.545-0.555), no more" {
  cd "$BATS_TEST_TMPDIR"
  mkdir -p config/reference
  cp "$REPO/config/reference/table1-paper.csv" config/reference/
  # Z(phi) = 4 + 10 (phi - x): the Z = 4 crossing at x, with a crossing error of about 1e-3,
  # far smaller than the paper's rounding of "~0.55".
  for x in 0.5545 0.5600; do
    for p in 0.50 0.60; do
      d=res$x/analysis/n~2000/phi~$p/dgamma~5e-5/mu~0/damping~0; mkdir -p $d
      z=$($PY -c "print(4 + 10 * ($p - $x))")
      printf '{"samples": 10, "mean": {"Z": {"mean": %s, "stderr": 0.005}, "Q6": {"mean": 0.03, "stderr": 0.001}, "rattler_fraction": {"mean": 0.2, "stderr": 0.01}, "Z_non_rattler": {"mean": 5, "stderr": 0.01}}, "per_file": []}' $z > $d/fabric.json
    done
    run -0 $PY "$REPO/scripts/collect_reference.py" res$x out$x
  done
  run -0 $PY - <<'PY'
import csv
def z4(x):
    rows = [r for r in csv.DictReader(open("out%s/thresholds.csv" % x)) if r["quantity"].startswith("phi where <Z> = 4")]
    return rows[0]
near, far = z4("0.5545"), z4("0.5600")
assert abs(float(near["ours"]) - 0.5545) < 1e-5 and (0.5545 - 0.55) / float(near["ours_err"]) > 3, near
assert near["verdict"].startswith("agrees to the paper's precision"), near
assert far["verdict"].startswith("disagrees"), far
print("ok")
PY
  assert_output "ok"
}

@test "scripts/crossing.py fit_crossing: the root of a known polynomial, an error that scales with the data's, chi2 near 1" {
  # y = 4 + 15 (x - 0.552) + 40 (x - 0.552)^2 crosses 4 at 0.552 exactly. Without noise every fit
  # of degree >= 2 finds it; a line (degree 1) through curved points does not, and its chi^2
  # says so. With noise sigma the crossing's error is ~ sigma / (slope sqrt(points)), and
  # points redrawn within their errors give chi^2/dof near 1.
  cd "$BATS_TEST_TMPDIR"
  run -0 $PY -c "
import sys
sys.path.insert(0, '$REPO/scripts')
import numpy as np
from crossing import fit_crossing
x = np.array([0.50, 0.52, 0.54, 0.55, 0.56, 0.58, 0.59])
y = 4 + 15 * (x - 0.552) + 40 * (x - 0.552) ** 2
e = np.full(len(x), 1e-9)
r, err, chi2 = fit_crossing(x, y, e, 4.0, 2)
assert abs(r - 0.552) < 1e-9 and err < 1e-9 and chi2 < 1e-3, (r, err, chi2)
r, err, chi2 = fit_crossing(x, y, e, 4.0, 1)
assert chi2 > 1e6, chi2                                       # a line misfits the curve
assert fit_crossing(x, y, e, 10.0, 2)[0] is None              # no root in the fitted range
rng = np.random.default_rng(3)
sig = 0.01
chis, roots = [], []
for k in range(200):
    r, err, chi2 = fit_crossing(x, y + rng.normal(0, sig, len(x)), np.full(len(x), sig), 4.0, 2, draws=200)
    chis.append(chi2); roots.append(r)
spread = np.std(roots, ddof=1)
assert 0.7 < np.mean(chis) < 1.3, np.mean(chis)               # chi^2/dof of a right model ~ 1
assert 0.7 < err / spread < 1.4, (err, spread)                # the quoted error is the true scatter
assert abs(np.mean(roots) - 0.552) < 3 * spread / np.sqrt(200), np.mean(roots)
print('ok')"
  assert_output "ok"
}

@test "fidelity_error_bounds: per-seed percolation counts give the seed-block error and a bootstrap crossing" {
  # Two densities, N = 500 and 2000, 5 seeds of 6 snapshots. At 0.59, N = 2000 has 6, 6, 6, 0, 0
  # percolating: the seed fractions 1, 1, 1, 0, 0 have a standard error of the mean of
  # sqrt(0.3 / 5) = 0.2449, against a binomial 0.0894 for 18 of 30. The pooled differences
  # P(500) - P(2000) are +1/6 at 0.58 and 0.5 - 0.6 = -0.1 at 0.59: the curves cross at
  # 0.58 + 0.01 (1/6) / (1/6 + 0.1) = 0.58625.
  val="$BATS_TEST_TMPDIR/val"
  mkdir -p "$val"
  cp "$REPO"/validation/n2000/{table1.csv,table1_dg1e-5.csv,percolation.csv} "$val/"
  {
    $PY "$REPO/bench/percolation_seeds.py" --header-only
    for s in 1 2 3 4 5; do echo "z6,1e-5,500,0.58,$s,6,1,0.2"; echo "z6,1e-5,2000,0.58,$s,6,0,0.2"; done
    for s in 1 2 3 4 5; do echo "z6,1e-5,500,0.59,$s,6,3,0.3"; done
    s=0
    for k in 6 6 6 0 0; do s=$((s + 1)); echo "z6,1e-5,2000,0.59,$s,6,$k,0.3"; done
  } > "$val/percolation_seeds.csv"
  cd "$REPO"
  run -0 $PY scripts/fidelity_error_bounds.py "$val"
  run -0 $PY -c "
import csv
rows = list(csv.DictReader(l for l in open('$val/error_bounds.csv') if not l.startswith('#')))
b = [r for r in rows if r['kind'] == 'perc_block' and r['n'] == '2000' and r['phi'] == '0.59'][0]
assert (b['value'], b['error']) == ('0.6000', '0.2449') and 'binomial error 0.0894' in b['note'], b
z = [r for r in rows if r['kind'] == 'perc_block' and r['n'] == '500' and r['phi'] == '0.58'][0]
assert z['error'] == '0.0000', z
c = [r for r in rows if r['kind'] == 'perc_crossing_block'][0]
assert c['value'] == '0.5862' or c['value'] == '0.5863', c
assert float(c['error']) > 0 and 'of the resamples cross' in c['note'], c
print('ok')"
  assert_output "ok"
}

@test "plot_dem_series (SI Figs. 3-5): seeds whose rows fall at different times are averaged on one time axis" {
  # Two seeds of one mu, 200 and 202 rows to T = 200 (the default step follows each state's
  # largest coordination): Z = 4 and 2 everywhere, so the mean drawn must be 3 at every time.
  cd "$BATS_TEST_TMPDIR"
  run -0 $PY - "$REPO" <<'PY'
import os, runpy, sys, types
import h5py, numpy as np
repo = sys.argv[1]
paths = []
for seed, rows, z in [(1, 200, 4.0), (2, 202, 2.0)]:
    p = "res/n~64/phi~0.58/dgamma~1e-5/mu~10/damping~3/seed~%d.h5md" % seed
    os.makedirs(os.path.dirname(p), exist_ok=True)
    with h5py.File(p, "w") as f:
        f["particles/trajectory/position/value"] = np.zeros((1, 4, 3))
        t = np.linspace(0, 200, rows)
        for k, v in [("contact_number", z), ("shear_stress_contact", 1e-5 * z)]:
            f["series/%s/step" % k], f["series/%s/time" % k], f["series/%s/value" % k] = np.arange(rows), t, np.full(rows, v)
    paths.append(os.path.abspath(p))
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
drawn = []
real_plot = plt.Axes.plot
def spy(self, *a, **k):
    drawn.append(np.asarray(a[1]))
    return real_plot(self, *a, **k)
plt.Axes.plot = spy
ns = types.SimpleNamespace
os.chdir(repo)
runpy.run_path(repo + "/scripts/plot_dem_series.py", init_globals={"snakemake": ns(
    input=paths, output=ns(png=os.environ["BATS_TEST_TMPDIR"] + "/s.png", pdf=os.environ["BATS_TEST_TMPDIR"] + "/s.pdf"),
    params=ns(mus=["10"], phi="0.58", damping="3", seeds=2, n=64), log=[])})
assert len(drawn) == 2 and np.allclose(drawn[1], 3.0) and np.allclose(drawn[0], 3e-5), drawn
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
    with h5py.File('%s/seed~%d.h5md' % (d, seed), 'w') as f:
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
  echo broken > n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0/seed~9.h5md
  run -0 --separate-stderr $PY "$REPO/bench/decorrelation.py" --lags 0.01 n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0/seed~*.h5md
  [[ "$stderr" == *"skipped n~64/phi~0.58/dgamma~1e-3/mu~0/damping~0/seed~9.h5md"* ]]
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

@test "powerlaw: the free-volume tail fit recovers a known exponent over its window only; collect_reference tabulates it" {
  cd "$BATS_TEST_TMPDIR"
  mkdir -p config/reference res/analysis/n~2000/phi~0.58/dgamma~5e-5/mu~0/damping~0
  cp "$REPO/config/reference/table1-paper.csv" config/reference/
  cat > res/analysis/n~2000/phi~0.58/dgamma~5e-5/mu~0/damping~0/fabric.json <<JSON
{"samples": 55, "mean": {"Z": {"mean": 4.4, "stderr": 0.01}, "Q6": {"mean": 0.05, "stderr": 0.001},
 "rattler_fraction": {"mean": 0.2, "stderr": 0.01}, "Z_non_rattler": {"mean": 5, "stderr": 0.01}},
 "per_file": []}
JSON
  # P(v) = v^-0.85 inside the window, v^-3 above 1e-3 (a roll-off the fit must not see), 10 % errors.
  run -0 $PY -c "
import json, sys
sys.path.insert(0, '$REPO/scripts')
import powerlaw
rows = []
for k in range(-100, 0):
    v = 10 ** (k / 4)
    d = v ** -0.85 if v < 1e-3 else 1e-3 ** -0.85 * (v / 1e-3) ** -3
    rows.append({'v': v, 'density': d, 'density_err': 0.1 * d})
f = powerlaw.tail_exponent(rows)
assert abs(f.exponent - 0.85) < 1e-9 and 0 < f.error < 0.01 and f.bins == 41, f
assert powerlaw.tail_exponent(rows, 1e-2, 1).exponent > 2.5   # the roll-off, where it is asked for
with open('res/analysis/n~2000/phi~0.58/dgamma~5e-5/mu~0/damping~0/freevol.csv', 'w') as out:
    out.write('# freevol ...\n# ' + json.dumps({'samples': 55, 'phi': 0.58}) + '\n# P(v_f)\nv_lo,v_hi,v,density,density_err\n')
    for r in rows:
        out.write('%g,%g,%r,%r,%r\n' % (r['v'], r['v'], r['v'], r['density'], r['density_err']))
print('ok')"
  assert_output "ok"
  run -0 $PY "$REPO/scripts/collect_reference.py" res out
  run -0 $PY -c "
import csv
r = list(csv.DictReader(open('out/freevol_tail.csv')))
assert [x['phi'] for x in r] == ['0.58'] and r[0]['samples'] == '55', r
assert abs(float(r[0]['alpha']) - 0.85) < 1e-3 and abs(float(r[0]['alpha_lower_half']) - 0.85) < 1e-3, r
print('ok')"
  assert_output "ok"
}

@test "bench/pf_steady.py: a jammed packing holds the compression with a peak of P(f) at finite f; an unjammed state relaxes to no force" {
  # Random centres minimised: at phi = 0.70 (N = 256) the network is rigid, so after the
  # paper's compression by 1 + 1e-5 and minimisation every sphere but rattlers bears force
  # (Z >= 6, isostatic or above) and P(f / <f>) peaks away from 0; at 0.45 the minimum has no
  # overlap left, so re-minimising leaves no force and the rescaled reading counts only the
  # neighbours within 1e-5.
  cd "$BATS_TEST_TMPDIR"
  $PY "$REPO/scripts/random_centres.py" 256 0.70 3 j.xyz
  $PY "$REPO/scripts/random_centres.py" 256 0.45 3 f.xyz
  mkdir -p n~256/phi~0.70/dgamma~0 n~256/phi~0.45/dgamma~0
  aqs-shear --strain 0 j.xyz -o n~256/phi~0.70/dgamma~0/seed~1.h5md 2>/dev/null
  aqs-shear --strain 0 f.xyz -o n~256/phi~0.45/dgamma~0/seed~1.h5md 2>/dev/null
  run -0 $PY "$REPO/bench/pf_steady.py" pf.csv n~256/phi~0.70/dgamma~0/seed~1.h5md n~256/phi~0.45/dgamma~0/seed~1.h5md
  run -0 $PY -c "
import csv
rows = {(r['forces'], r['phi']): r for r in csv.DictReader(open('pf.csv'))}
j = rows[('relaxed', '0.7')]
assert j['n'] == '256' and j['dgamma'] == '0' and j['configurations'] == '1', j
assert float(j['z_force_bearing']) >= 6.0, j
assert 0.25 <= float(j['mode']) <= 2 and float(j['p_first_bin_over_peak']) < 1, j
assert float(j['residual']) <= 1e-10, j
assert float(j['f_mean_over_tol']) > 1, j     # overlaps of the 0.70 packing (~1e-2) >> the 1e-5 compression
assert rows[('relaxed', '0.45')]['contacts'] == '0', rows[('relaxed', '0.45')]
r = rows[('rescaled', '0.45')]
assert 0 < int(r['contacts']) and float(r['z_force_bearing']) < 1, r
print('ok')"
  assert_output "ok"
}

@test "issue 25: a failed study says which analysis is missing and why (scripts/failure_report.py)" {
  cd "$BATS_TEST_TMPDIR"
  mkdir -p logs
  cat > sm.log <<'LOG'
Building DAG of jobs...
Error in rule freevol:
    jobid: 267
    input: results/shear/a.h5md
    output: results/analysis/n~256/phi~0.45/freevol.csv
    log: logs/freevol.log (check log file(s) for error details)
    shell:
        freevol ...
        (one of the commands exited with non-zero exit code; note that snakemake uses bash strict mode!)

Error in rule gofr:
    jobid: 12
    output: results/analysis/n~256/phi~0.50/gofr.csv
    log: logs/gofr.log (check log file(s) for error details)

Shutting down, this might take some time.
LOG
  printf '{"status":"inaccurate"}\nfreevol: error: error measure 3 at a.h5md frame 4 particle 0 (the s_f check) is above --max-error 0.1\n' > logs/freevol.log
  run -0 /usr/bin/python3 "$REPO/scripts/failure_report.py" sm.log results/failures.md
  assert_output --partial "2 job(s) failed"
  assert_output --partial "freevol -> results/analysis/n~256/phi~0.45/freevol.csv"
  assert_output --partial "a.h5md frame 4 particle 0"
  assert_output --partial "gofr -> results/analysis/n~256/phi~0.50/gofr.csv"
  grep -q '^| freevol | results/analysis/n~256/phi~0.45/freevol.csv | freevol: error: error measure 3 at a.h5md frame 4 particle 0' results/failures.md
  # A log without failures: nothing printed, nothing written.
  printf 'Building DAG of jobs...\nFinished job 0.\n' > ok.log
  run -0 /usr/bin/python3 "$REPO/scripts/failure_report.py" ok.log none.md
  assert_output ""
  [ ! -e none.md ]
}

@test "scripts/migrate-paths.py moves a run directory's old-style paths to key~value and .h5 to .h5md, mtimes kept, nothing overwritten" {
  cd "$BATS_TEST_TMPDIR"
  old=(results/fluid/N64/phi0.30_seed1.h5md logs/fluid/N64/phi0.30_seed1.log benchmarks/fluid/N64/phi0.30_seed1.tsv
       results/fluid/N64/phi0.30_seed1.xyz logs/export/N64/phi0.30_seed1.log
       results/jammed/N64/seed2.h5md logs/jammed/N64/seed2.log results/jammed/N64/gofr.csv logs/jammed/N64_fabric.log
       results/strain/N64/phi0.58_seed1/series.h5md results/strain/N64/phi0.58_seed1/gamma0.05.h5md
       logs/strain/N64/phi0.58_seed1_series.log logs/strain/N64/phi0.58_seed1_gamma0.05.log
       benchmarks/strain/N64/phi0.58_seed1_series.tsv results/strain/N64/phi0.58/gamma0.05/fabric.json
       logs/strain/N64/phi0.58/gamma0.05_gofr.log benchmarks/strain/N64/phi0.58/gamma0.05_freevol.tsv
       results/shear/n~64/phi~0.30/dgamma~1e-3/mu~0/damping~0/seed~1.h5md
       results/fluid/N64/phi0.45_seed1.h5 results/shear/n~64/phi~0.45/dgamma~1e-3/mu~0/damping~0/seed~1.h5
       logs/shear/n~64/phi~0.45/dgamma~1e-3/mu~0/damping~0/seed~1.h5)
  new=(results/fluid/n~64/phi~0.30/seed~1.h5md logs/fluid/n~64/phi~0.30/seed~1.log benchmarks/fluid/n~64/phi~0.30/seed~1.tsv
       results/fluid/n~64/phi~0.30/seed~1.xyz logs/export/n~64/phi~0.30/seed~1.log
       results/jammed/n~64/seed~2.h5md logs/jammed/n~64/seed~2.log results/jammed/n~64/gofr.csv logs/jammed/n~64/fabric.log
       results/strain/n~64/phi~0.58/seed~1/series.h5md results/strain/n~64/phi~0.58/seed~1/gamma~0.05.h5md
       logs/strain/n~64/phi~0.58/seed~1/series.log logs/strain/n~64/phi~0.58/seed~1/gamma~0.05.log
       benchmarks/strain/n~64/phi~0.58/seed~1/series.tsv results/strain/n~64/phi~0.58/gamma~0.05/fabric.json
       logs/strain/n~64/phi~0.58/gamma~0.05/gofr.log benchmarks/strain/n~64/phi~0.58/gamma~0.05/freevol.tsv
       results/shear/n~64/phi~0.30/dgamma~1e-3/mu~0/damping~0/seed~1.h5md
       results/fluid/n~64/phi~0.45/seed~1.h5md results/shear/n~64/phi~0.45/dgamma~1e-3/mu~0/damping~0/seed~1.h5md
       logs/shear/n~64/phi~0.45/dgamma~1e-3/mu~0/damping~0/seed~1.h5)
  for f in "${old[@]}"; do mkdir -p "$(dirname "$f")"; echo "$f" > "$f"; touch -d '2026-01-02 03:04:05' "$f"; done
  # A target that exists already is not overwritten.
  mkdir -p results/jammed/n~64 && echo keep > results/jammed/n~64/gofr.csv
  run -0 --separate-stderr /usr/bin/python3 "$REPO/scripts/migrate-paths.py" --dry-run .
  [[ -f results/fluid/N64/phi0.30_seed1.h5md ]]
  run -0 --separate-stderr /usr/bin/python3 "$REPO/scripts/migrate-paths.py" .
  for k in "${!new[@]}"; do
    [[ ${new[$k]} == results/jammed/n~64/gofr.csv ]] && continue
    [[ -f ${new[$k]} ]] || { echo "missing ${new[$k]}"; false; }
    [[ $(cat "${new[$k]}") == "${old[$k]}" ]]
    [[ $(stat -c %Y "${new[$k]}") == $(date -d '2026-01-02 03:04:05' +%s) ]]
  done
  [[ $(cat results/jammed/n~64/gofr.csv) == keep && -f results/jammed/N64/gofr.csv ]]
  [[ "$stderr" == *"results/jammed/n~64/gofr.csv exists"* ]]
  # The layout the rules write now is the one the migration makes (a dry run names the new paths).
  cd "$REPO"
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/fluid/n~64/phi~0.30/seed~1.xyz
}

@test "bench/q6_estimators.py: FCC gives 0.5745 by every estimator, in any cell; random bonds give Q6^2 = 1/bonds and no coherent part" {
  # Perfect FCC (N = 256, nearest distance sigma) in an orthogonal and in a tilted (sheared)
  # cell: contacts, particle-averaged, 12 nearest and area-weighted Voronoi neighbours all give
  # FCC's 0.5745 (plain Voronoi neighbours do not: FCC's Delaunay is degenerate, which is why
  # the area weighting exists). Three identical crystals are all coherent part, no varying
  # part. Ideal-gas configurations with bonds up to 1.2 sigma have random bond directions:
  # E[Q6^2] = 1 / bonds, and their lab-frame coherent part is ~0.
  cd "$BATS_TEST_TMPDIR"
  run -0 $PY -c "
import h5py, json, numpy as np, os
a = np.sqrt(2.0); m = 4
base = np.array([[0, 0, 0], [.5, .5, 0], [.5, 0, .5], [0, .5, .5]])
fcc = np.array([(np.array([i, j, k]) + b) * a for i in range(m) for j in range(m) for k in range(m) for b in base])
rng = np.random.default_rng(3)
def write(path, x, h, d):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, 'w') as f:
        p = f.create_group('particles/trajectory')
        p['position/value'] = x[None]; p['box/edges/value'] = h[None]; p['diameter'] = d
for s in (1, 2, 3):
    h = np.eye(3) * a * m
    if s == 2: h[2, 0] = a          # the same lattice in a sheared cell
    write('fcc/phi~0.74/seed~%d.h5md' % s, fcc, h, np.full(len(fcc), 1 - 1e-9))
    write('gas/phi~0.05/seed~%d.h5md' % s, rng.uniform(0, 12, (256, 3)), np.eye(3) * 12, np.full(256, 1.2))
print('ok')"
  assert_output "ok"
  run -0 --separate-stderr $PY "$REPO/bench/q6_estimators.py" fcc/phi~0.74/seed~*.h5md
  run -0 $PY -c "
import csv, sys
rows = {r['estimator']: r for r in csv.DictReader(sys.stdin)}
for e in ('contacts', 'contacts_pa', 'nn12', 'voronoi_area'):
    r = rows[e]
    assert abs(float(r['q6']) - 0.5745) < 1e-4 and abs(float(r['coherent']) - 0.5745) < 1e-4, r
    assert float(r['varying']) < 1e-3 and r['configurations'] == '3' and r['seeds'] == '3', r
assert abs(float(rows['voronoi']['q6']) - 0.5745) > 0.05, rows['voronoi']
print('ok')" <<<"$output"
  assert_output "ok"
  run -0 --separate-stderr $PY "$REPO/bench/q6_estimators.py" --tol 0 gas/phi~0.05/seed~*.h5md
  run -0 $PY -c "
import csv, h5py, numpy as np, sys
rows = {r['estimator']: r for r in csv.DictReader(sys.stdin)}
pairs = []
for s in (1, 2, 3):
    x = h5py.File('gas/phi~0.05/seed~%d.h5md' % s)['particles/trajectory/position/value'][0]
    r = x[:, None] - x[None]; r -= 12 * np.round(r / 12)
    pairs.append(((np.sqrt((r ** 2).sum(-1)) < 1.2).sum() - len(x)) / 2)
want = np.mean([1 / np.sqrt(p) for p in pairs])
r = rows['contacts']
assert 0.5 * want < float(r['q6']) < 1.5 * want, (r, want)
assert float(r['coherent']) < 0.5 * want, (r, want)
print('ok')" <<<"$output"
  assert_output "ok"
}

@test "fidelity_fig4_variants: the threshold where the fraction jammed crosses 1/2, by each verdict, and the final-Z table" {
  # Four seeds at one (phi, zeta_n) on mu = 1 and 10: the clock jams 0/4 then 4/4 (threshold
  # sqrt(10), the log midpoint), the static test balances 0/4 then 2/4 (exactly 1/2 at 10), and
  # one run's static test timed out (left out of the static fraction, counted in the Z table).
  cd "$BATS_TEST_TMPDIR"
  mkdir -p v/validation/n2000/figures
  {
    printf 'variant\tphi\tseed\tmu\tzeta_n\tstate_dgamma\tdgamma\tcompress\tverdict\tz_initial\tz_final\tstress_ratio\tsurviving_fraction\tmsd_final\tseconds\tstatic_verdict\n'
    for s in 1 2 3 4; do
      printf 'caption\t0.58\t%d\t1\t30\t1e-5\t5e-05\t1e-05\tunjammed\t4.0\t1.0%d\t0.001\t0.1\t1e-6\t1\tinfeasible\n' "$s" "$s"
    done
    printf 'caption\t0.58\t1\t10\t30\t1e-5\t5e-05\t1e-05\tjammed\t4.0\t4.10\t0.50\t0.8\t1e-7\t1\tfeasible\n'
    printf 'caption\t0.58\t2\t10\t30\t1e-5\t5e-05\t1e-05\tjammed\t4.0\t4.30\t0.40\t0.8\t1e-7\t1\tfeasible\n'
    printf 'caption\t0.58\t3\t10\t30\t1e-5\t5e-05\t1e-05\tjammed\t4.0\t3.50\t0.15\t0.6\t1e-7\t1\tinfeasible\n'
    printf 'caption\t0.58\t4\t10\t30\t1e-5\t5e-05\t1e-05\tjammed\t4.0\t3.60\t0.20\t0.6\t1e-7\t1\tinfeasible\n'
  } > v/validation/n2000/fig4_mu_refine_static.tsv
  cut -f1-15 v/validation/n2000/fig4_mu_refine_static.tsv > v/validation/n2000/fig4_mu_refine.tsv
  # One more seed at mu = 10 whose static test timed out: jammed by the clock, undecided.
  printf 'caption\t0.58\t5\t10\t30\t1e-5\t5e-05\t1e-05\tjammed\t4.0\t3.90\t0.30\t0.7\t1e-7\t1\ttimeout\n' \
    >> v/validation/n2000/fig4_mu_refine_static.tsv
  # mu_min from geometry (bench/n2000_mu_min.py): 0.58 seed 1 by both searches (the witness's,
  # the true cone's bracket, is the one drawn and printed), 0.55 seed 1 balancing at no mu, 0.57
  # seed 7 left undecided above a certified lower end.
  {
    echo '# made up'
    echo 'phi,seed,search,facets,mu_rtol,verdict,mu_lo,mu_hi'
    echo '0.58,1,lp,8,1,feasible,0.45,0.8'
    echo '0.58,1,witness,8,1,feasible,0.37,1'
    echo '0.55,1,witness,8,1,infeasible,100,'
    echo '0.57,7,witness,8,1,undecided,1.00124,'
  } > v/validation/n2000/fig4_mu_min.csv
  # 0.58 seed 1 searched again (fig4_mu_min_fine.csv): each end certified on its own, so the
  # brackets intersect: [max lo, min hi]; 0.57 seed 7's undecided lower end rises too.
  {
    echo 'phi,seed,search,facets,mu_rtol,verdict,mu_lo,mu_hi'
    echo '0.58,1,witness,8,0.1,feasible,0.33,0.6'
    echo '0.57,7,witness,8,0.1,undecided,1.5,'
  } > v/validation/n2000/fig4_mu_min_fine.csv
  cd v
  run -0 $PY "$REPO/scripts/fidelity_fig4_variants.py"
  assert_line --partial "threshold mu (clock), phi 0.58, zeta_n 30: 3.16"
  assert_line --partial "threshold mu (static), phi 0.58, zeta_n 30: 10 "
  assert_line "mu_min from geometry, phi 0.55 seed 1 (witness): none up to 100"
  assert_line "mu_min from geometry, phi 0.58 seed 1 (witness, 2 searches intersected): [0.37, 0.6]"
  # certified infeasible below 1.00124 and (again) below 1.5, no network found up to the ceiling:
  # undecided above the larger
  assert_line "mu_min from geometry, phi 0.57 seed 7 (witness, 2 searches intersected): above 1.5, none found up to 100"
  refute_line --partial "(lp)"
  run -0 $PY - <<'PY'
import csv
rows = {(r["variant"], r["mu"]): r for r in csv.DictReader(open("validation/n2000/fig4_variants.csv"))}
r = rows[("caption", "10")]
assert (r["seeds"], r["jammed"], r["static_decided"], r["static_jammed"]) == ("5", "5", "4", "2"), r
# The 95 % Wilson interval of 2 of 4, from the formula (tests/wilson.py).
from wilson import wilson95
lo, hi = wilson95(2, 4)
assert abs(float(r["static_lo"]) - lo) < 1e-3 and abs(float(r["static_hi"]) - hi) < 1e-3, r
by = {(r["clock_verdict"], r["static_verdict"]): r for r in csv.DictReader(open("validation/n2000/fig4_static_by_z.csv"))}
assert set(by) == {("unjammed", "infeasible"), ("jammed", "feasible"), ("jammed", "infeasible"), ("jammed", "timeout")}, by
assert (by[("jammed", "feasible")]["runs"], by[("jammed", "feasible")]["z_final_min"], by[("jammed", "feasible")]["z_final_max"]) == ("2", "4.100", "4.300")
assert (by[("jammed", "infeasible")]["runs"], by[("jammed", "infeasible")]["z_final_max"]) == ("2", "3.600")
assert by[("unjammed", "infeasible")]["runs"] == "4" and by[("jammed", "timeout")]["runs"] == "1"
# Runs at or above the least Z of a balanced run (4.10): both balanced, neither unbalanced, the undecided 3.90 not.
assert [by[k]["runs_at_or_above_least_balanced_z"] for k in (("jammed", "feasible"), ("jammed", "infeasible"), ("jammed", "timeout"))] == ["2", "0", "0"]
print("ok")
PY
  assert_output "ok"
  [[ -s validation/n2000/figures/fig4a_refined.png ]]
}

@test "fidelity_fig4_seeds: fraction jammed per point by both verdicts, a later row replacing an earlier one, undecided runs left out of the static fraction" {
  # 0.58: seed 1 jammed by the clock with its static test timed out, then decided again
  # (fig4_redecided.tsv, read last) as infeasible: a disagreement; seed 2 unjammed and
  # infeasible; seed 3 unjammed, undecided. 0.59: 3 of 3 jammed and feasible (a T = 100 row of
  # seed 1, unjammed, is not the T = 200 verdict and is ignored).
  cd "$BATS_TEST_TMPDIR"
  mkdir -p v/validation/n2000/figures
  h='n\tphi\tseed\tzeta_n\tmu\ttime\tdem_verdict\tstatic_verdict\n'
  {
    printf "$h"
    printf '2000\t0.58\t1\t3\t10\t200\tjammed\ttimeout\n'
    printf '2000\t0.58\t2\t3\t10\t200\tunjammed\tinfeasible\n'
    printf '2000\t0.58\t3\t3\t10\t200\tunjammed\ttimeout\n'
    printf '2000\t0.59\t1\t3\t10\t100\tunjammed\tinfeasible\n'
    for s in 1 2 3; do printf '2000\t0.59\t%d\t3\t10\t200\tjammed\tfeasible\n' "$s"; done
  } > v/validation/n2000/fig4_seeds.tsv
  { printf "$h"; printf '2000\t0.58\t1\t3\t10\t200\tjammed\tinfeasible\n'; } > v/validation/n2000/fig4_redecided.tsv
  cd v
  run -0 $PY "$REPO/scripts/fidelity_fig4_seeds.py"
  assert_line "disagreements among decided runs: 1 of 5"
  assert_line --partial "mu 10 zeta_n 3 clock: lowest density jammed by at least half the seeds: 0.59 (paper 0.58); seeds per phi: 0.58:1/3, 0.59:3/3"
  assert_line --partial "mu 10 zeta_n 3 static: lowest density jammed by at least half the seeds: 0.59 (paper 0.58); seeds per phi: 0.58:0/2, 0.59:3/3"
  assert_line "| 0.58 | 1/3 (0/2 +1 u) |"
  assert_line "| 0.59 | 3/3 (3/3) |"
  run -0 $PY - <<'PY'
import csv
rows = {r["phi"]: r for r in csv.DictReader(open("validation/n2000/fig4_seeds.csv"))}
r = rows["0.58"]
assert (r["seeds"], r["jammed_clock"], r["static_decided"], r["jammed_static"], r["undecided"], r["disagree"]) == ("3", "1", "2", "0", "1", "1"), r
# The 95 % Wilson interval of 1 of 3 by the clock, from the formula (tests/wilson.py).
from wilson import wilson95
lo, hi = wilson95(1, 3)
assert abs(float(r["clock_lo"]) - lo) < 1e-3 and abs(float(r["clock_hi"]) - hi) < 1e-3, r
assert rows["0.59"]["clock_fraction"] == "1.000" and rows["0.59"]["seeds_list"] == "1 2 3"
print("ok")
PY
  assert_output "ok"
  [[ -s validation/n2000/figures/fig4_seeds.png ]]
}

@test "fidelity_fig4_time: verdict changes with T, agreement with the clock at the longest T, the lower limit per T, REDECIDE rows read last" {
  # zeta_n 3, mu 10, T = 10, 200, 1000, two seeds per density. 0.59: jammed and feasible at
  # every T. 0.58 seed 1: jammed and feasible at T = 10, unjammed and infeasible later (both
  # verdicts change). 0.58 seed 2: jammed by the clock at T = 10 with its static test timed out,
  # re-decided (a later row) as infeasible; unjammed and infeasible later (only the clock changes).
  cd "$BATS_TEST_TMPDIR"
  mkdir -p v/validation/n2000/figures
  row() { printf '%s\t3\t10\t%s\t%s\t0.5\t0.9\t0.8\t1e-12\t%s\t%s\t4000\t%s\t1.0\t10\n' "$@"; }
  {
    printf 'phi\tzeta_n\tmu\tseed\tT\tstress_ratio\tz_ratio\tsurviving_fraction\tkinetic_per_sphere\tverdict\tstatic_verdict\tstatic_contacts\twitness\tstatic_s\tdem_s\n'
    for s in 1 2; do for T in 10 200 1000; do row 0.59 $s $T jammed feasible found; done; done
    row 0.58 1 10 jammed feasible found
    row 0.58 2 10 jammed timeout none
    for s in 1 2; do for T in 200 1000; do row 0.58 $s $T unjammed infeasible certified; done; done
    row 0.58 2 10 jammed infeasible certified
  } > v/validation/n2000/fig4_time_grid.tsv
  cd v
  run -0 $PY "$REPO/scripts/fidelity_fig4_time.py"
  assert_line "fig4_time: 4 runs (points), 12 rows, T = 10, 200, 1000"
  assert_line --partial "clock: the verdict changes with T in 2 of 4 series (0 of them after T = 200); 0 of 12 rows undecided"
  assert_line --partial "static: the verdict changes with T in 1 of 4 series (0 of them after T = 200); 0 of 12 rows undecided"
  assert_line --partial "T =    10: clock 2/4, static 3/4"
  assert_line --partial "T =  1000: clock 4/4, static 4/4"
  assert_line "  limit zeta_n 3 mu 10 (T = 10, 200, 1000): clock 0.58 / 0.59 / 0.59; static 0.58 / 0.59 / 0.59"
  assert_line "| 3, 10 | 0.58 | 0.59 | 0.59 |"
  run -0 $PY - <<'PY'
import csv
rows = list(csv.DictReader(open("validation/n2000/fig4_time.csv")))
assert list(rows[0])[:10] == ["phi", "zeta_n", "mu", "seed", "T", "stress_ratio", "z_ratio", "surviving_fraction",
                              "kinetic_per_sphere", "verdict"], list(rows[0])
assert len(rows) == 12
r = [r for r in rows if (r["phi"], r["seed"], r["T"]) == ("0.58", "2", "10")]
assert len(r) == 1 and r[0]["static_verdict"] == "infeasible", r
print("ok")
PY
  assert_output "ok"
  [[ -s validation/n2000/figures/fig4_time.png && -s validation/n2000/figures/fig4_time_curves.png ]]
}
