#!/usr/bin/env bats
# The counts docs/fidelity.md quotes from the committed N = 2000 tables, recomputed here from the
# tables themselves: a table that gains rows (a new seed, a re-decided verdict) and a document
# that is not brought along fail here, instead of drifting apart unnoticed (session 23 found six
# such numbers). Each check names the table, the number and the sentence that quotes it.
bats_require_minimum_version 1.5.0
setup() { load helpers; cd "$REPO"; }

@test "docs/fidelity.md quotes the counts of fig4_seeds, fig4_time, fig4_static_by_z and dem_msd, and the brackets of fig4_mu_min, as the tables have them" {
  run -0 $PY - <<'PY'
import csv, re
from collections import defaultdict
doc = " ".join(open("docs/fidelity.md").read().split())   # line breaks as spaces
V = "validation/n2000/"
def table(name, delim=","):
    return list(csv.DictReader((l for l in open(V + name) if not l.startswith("#")), delimiter=delim))
missing = []
def quoted(text, source):
    if text not in doc:
        missing.append("%s: docs/fidelity.md does not say '%s'" % (source, text))

# fig4_seeds.csv: the 10-seed set, both verdicts.
seeds = table("fig4_seeds.csv")
runs = sum(int(r["seeds"]) for r in seeds)
decided = sum(int(r["static_decided"]) for r in seeds)
agree = decided - sum(int(r["disagree"]) for r in seeds)
quoted("agree in %d of the %d states both decide" % (agree, decided), "fig4_seeds.csv")
quoted("%d of %d decided, %d as dem-friction decides" % (decided, runs, agree), "fig4_seeds.csv (row 44)")

# fig4_time.csv: series whose verdict changes with T, undecided rows, how the static test decided.
rows = table("fig4_time.csv")
JAM = {"jammed": 1, "unjammed": 0, "feasible": 1, "infeasible": 0}
for col, name in (("verdict", "clock"), ("static_verdict", "static")):
    series = defaultdict(set)
    for r in rows:
        if r[col] in JAM:
            series[(r["phi"], r["zeta_n"], r["mu"], r["seed"])].add(JAM[r[col]])
    changes = sum(len(v) > 1 for v in series.values())
    quoted("%d of %d series" % (changes, len(series)), "fig4_time.csv (%s changes with T)" % name)
undecided = sum(r["static_verdict"] not in JAM for r in rows)
quoted("%d of %d)" % (undecided, len(rows)), "fig4_time.csv (rows undecided)")
how = defaultdict(int)
for r in rows:
    how[r["witness"]] += 1
quoted("The witness decided %d of the %d decided rows (the certificate %d" % (
    how["certified"] + how["found"], len(rows) - undecided, how["certified"]), "fig4_time.csv (witness)")
quoted("a network found %d," % how["found"], "fig4_time.csv (witness)")

# fig4_static_by_z.csv: the final Z of every run with both verdicts.
by = {(r["clock_verdict"], r["static_verdict"]): r for r in table("fig4_static_by_z.csv")}
n = lambda k: int(by[k]["runs"]) if k in by else 0
total = sum(int(r["runs"]) for r in by.values())
jf, ji, jt, ui = n(("jammed", "feasible")), n(("jammed", "infeasible")), n(("jammed", "timeout")), n(("unjammed", "infeasible"))
quoted("with a final Z, %d runs)" % total, "fig4_static_by_z.csv (runs)")
quoted("(%d of %d decided: infeasible" % (ui, ui + n(("unjammed", "feasible"))), "fig4_static_by_z.csv (unjammed)")
quoted("Of the %d clock-jammed runs the static test decides, the %d that balance" % (jf + ji, jf), "fig4_static_by_z.csv")
quoted("the %d that do not" % ji, "fig4_static_by_z.csv")
above = int(by[("jammed", "timeout")]["runs_at_or_above_least_balanced_z"]) if jt else 0
quoted("Of the %d clock-jammed runs left undecided, %d end at or above" % (jt, above), "fig4_static_by_z.csv (undecided)")

# dem_msd.tsv: the DEM runs that jam.
msd = [r for r in table("dem_msd.tsv", "\t") if r["run"] == "dem"]
quoted("in the %d runs that jam" % sum(r["verdict"] == "jammed" for r in msd), "dem_msd.tsv")

# fig4_mu_min.csv: every state's bracket of mu_min from geometry, as the section's table gives it;
# fig4_mu_min_fine.csv: the states searched again, as the second table gives them.
for r in table("fig4_mu_min.csv") + table("fig4_mu_min_fine.csv"):
    b = ("none up to 100" if r["verdict"] == "infeasible" else
         "[%.3g, %.3g]" % (float(r["mu_lo"]), float(r["mu_hi"])) if r["verdict"] == "feasible" else
         "above %.3g, none found up to 100" % float(r["mu_lo"]) if r["verdict"] == "undecided" and r["mu_lo"] else
         r["verdict"])
    quoted("| %s | %s | %.2f | %s | %s |" % (r["phi"], r["seed"], float(r["z"]), r["lp_spheres"], b), "fig4_mu_min.csv")

print("\n".join(missing) if missing else "ok")
PY
  assert_output "ok"
}

@test "validation/n2000/states/README.md gives the archive's size in file bytes, within 0.05 MB, under the issue's 60 MB" {
  size=$(find validation/n2000/states -type f -printf '%s\n' | awk '{s += $1} END {print s}')
  run -0 $PY - "$size" <<'PY'
import re, sys
size = int(sys.argv[1]) / 1e6
m = re.search(r"\*\*Size: ([0-9.]+) MB", open("validation/n2000/states/README.md").read())
assert m, "no '**Size: X MB' in states/README.md"
assert abs(float(m.group(1)) - size) <= 0.05, "README says %s MB, the files hold %.2f MB" % (m.group(1), size)
assert size < 60, size
print("ok")
PY
  assert_output "ok"
}
