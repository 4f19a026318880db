#!/usr/bin/env bats
# The Snakemake study: configs validate, dry runs build the DAG (job counts per rule read from
# the job table: assert_jobs; also through the SLURM profile), a target pulls only its
# ancestors, the tiny config runs end to end with well-formed outputs, and a rerun after a
# change rebuilds only what the change touched.
bats_require_minimum_version 1.5.0
setup() {
  load helpers
  command -v /usr/bin/snakemake >/dev/null || skip "snakemake not installed"
  W="$BATS_TEST_TMPDIR/w"
  mkdir -p "$W"
  cp -r "$REPO/Snakefile" "$REPO/rules" "$REPO/config" "$REPO/scripts" "$REPO/report" "$REPO/profiles" "$W/"
  ln -s "$REPO/bin" "$W/bin"
  cd "$W"
}

@test "dry runs of the default and the paper config build the DAG" {
  run -0 /usr/bin/snakemake -n -q
  assert_output --partial "fluid"
  # N = 256 and, for Fig. 3d / SI Fig. 6 only, N = 128 (percolation.sizes).
  assert_jobs jammed 6
  assert_jobs shear 39         # 5 x 3 x 2 sizes + config/points.tsv: 3 x 3
  assert_jobs percolate 10
  assert_jobs percolate_stable4 10
  assert_jobs fabric 37         # 5 densities x N = 256, 128, 3 extra points, 24 DEM points
  assert_jobs dem 72            # Fig. 4: 3 densities x 4 mu x 2 dampings x 3 seeds
  assert_jobs dem_step 30       # SI Fig. 7: 5 strain steps x 2 d_gamma at 0.61 x 3 seeds
  assert_jobs refine 15         # SI Fig. 2: 2 steps x 3 seeds; Fig. 3b: 3 more densities x 3
  assert_jobs contacts 12       # Fig. 3b: 4 densities x 3 seeds
  run -0 /usr/bin/snakemake -n -q --configfile config/paper.yaml
  # N = 2000: 7 MC densities + 0.61, 0.627 by the LS route, 20 seeds (x 50 snapshots) each;
  # N = 256 and 5000 (Fig. 3d): 7 of the 8 (percolation.phi, not 0.627); LS jamming of the 0.45 fluids at every N.
  assert_jobs fluid 460
  assert_jobs jammed 60
  assert_jobs shear 456        # N = 2000: 8 x 20; N = 256, 5000: 7 x 20 (percolation.phi) + points-paper.tsv: 16
  assert_jobs fabric 116       # 8 + 7 + 7 densities over the 3 sizes + 4 points + 6 x 5 x 3 DEM points
  assert_jobs dem_step 120     # SI Fig. 7: 6 strain steps x 2 d_gamma at 0.61 x 10 seeds
  assert_jobs dem 900          # Fig. 4: 6 densities x 5 mu x 3 dampings x 10 seeds
  assert_jobs percolate 21     # 8 densities at N = 2000, 7 at 256 and 5000
  assert_jobs percolate_stable4 21
  assert_jobs ls_jam 480       # 3 rates x 8 densities x 20 seeds (N = 2000 only)
  # 4 strain steps x 3 densities x 20 seeds; Fig. 3b reuses d_gamma = 5e-12 there, adds 0.50, 0.56.
  assert_jobs refine 300       # SI Fig. 2: 3 densities x 4 steps x 20; Fig. 3b: 0.50, 0.56 at 5e-12 x 20; Fig. 4 (c) solvent: 0.59, 0.627 at 5e-12 x 10
  assert_jobs contacts 100     # Fig. 3b: 5 densities x 20 seeds (the paper's 20 configurations)
  assert_jobs strain_frame 160 # 8 strains x 20 seeds
}

@test "the reference config: states continued at 1e-5 from the 5e-5 ones, DEM from the continued states" {
  run -0 /usr/bin/snakemake -n -q --configfile config/reference.yaml
  assert_jobs shear_continue 85   # 9 densities x 5 seeds at N = 2000, and 4 x 5 at N = 500 and 1000 (percolation.continued)
  assert_jobs dem 225             # 5 densities x 5 mu x 3 dampings x 3 seeds
  # A DEM run starts from the continued state, which starts from the 5e-5 steady state.
  local dem=results/shear/n~2000/phi~0.58/dgamma~1e-5/mu~10/damping~3/seed~2.h5md
  run -0 /usr/bin/snakemake -n -p --configfile config/reference.yaml -- "$dem"
  assert_output --partial "rule shear_continue:"
  assert_output --regexp "aqs-shear --dgamma 1e-5 --strain 0.2 .*--snapshot-every 0.02 --snapshot-from 0.1"
  assert_output --partial "sj-convert --frame -1 --format h5md results/shear/n~2000/phi~0.58/dgamma~5e-5/mu~0/damping~0/seed~2.h5md"
  assert_output --partial "sj-convert --frame -1 --format h5md results/shear/n~2000/phi~0.58/dgamma~1e-5/mu~0/damping~0/seed~2.h5md"
  # The continued step is never sheared from the fluid (rule shear does not take it).
  run -0 /usr/bin/snakemake -n -p --configfile config/reference.yaml -- results/shear/n~2000/phi~0.45/dgamma~1e-5/mu~0/damping~0/seed~1.h5md
  assert_jobs shear_continue 1
  assert_jobs shear 1             # only the 5e-5 state it continues
  # Fig. 3d at the continued step: every size's states at percolation.continued.phi, continued.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/reference.yaml -- results/figures/fig3d_continued.png
  assert_jobs shear_continue 60   # 3 sizes x 4 densities x 5 seeds
  assert_jobs percolate 12
  refute_output --regexp "fabric|dem|refine|ls_jam|percolate_stable4"
  # A continued percolation step that is not a shear.continued step is refused, naming both.
  printf 'percolation:\n  sizes: [500, 2000]\n  phi: ["0.58"]\n  continued: {dgamma: 2.0e-6, phi: ["0.58"]}\n' > "$BATS_TEST_TMPDIR/bad.yaml"
  run -1 /usr/bin/snakemake -n -q --configfile config/reference.yaml "$BATS_TEST_TMPDIR/bad.yaml"
  assert_output --partial "percolation.continued dgamma 2e-6 is not a shear.continued step ['1e-5']"
}

@test "a DEM strain step that is not a steady state of the grid is refused naming it" {
  cat > "$BATS_TEST_TMPDIR/c.yaml" <<'YAML'
dem: {phi: ["0.58"], mu: [1], damping: [0], seeds: 1, dgamma: 2.0e-6, strain_step: 5.0e-5, time: 10, record_every: 1}
YAML
  run -1 /usr/bin/snakemake -n -q --configfile config/test.yaml "$BATS_TEST_TMPDIR/c.yaml"
  assert_output --partial "dem.dgamma 2e-6 is neither shear.dgamma"
}

@test "snakemake --lint finds only the conda/container lint justified in the Snakefile" {
  run /usr/bin/snakemake --lint json
  [[ $status -le 1 ]]
  printf '%s\n' "$output" | $PY -c '
import json, sys
text = sys.stdin.read()
d = json.loads(text[text.index("{"):])
titles = [l["title"] for k in ("snakefiles", "rules") for item in d.get(k, []) for l in item["lints"]]
other = sorted(set(t for t in titles if "conda environment or container" not in t))
assert titles and not other, other
print(len(titles), "conda/container lints, nothing else")'
}

@test "the paper config dry-runs through the SLURM profile with per-rule resources" {
  run -0 /usr/bin/snakemake -n --profile profiles/slurm --configfile config/paper.yaml
  assert_jobs shear 456
  # shear: runtime from N, phi, strain and d_gamma (rules/common.smk aqs_minutes); freevol: from the profile.
  grep -A10 "^rule shear:" <<<"$output" | grep -q "runtime=67$"    # phi <= 0.58: 168000 steps
  grep -A10 "^rule shear:" <<<"$output" | grep -q "runtime=268$"   # 0.60 < phi <= 0.62
  grep -A10 "^rule shear:" <<<"$output" | grep -q "runtime=403$"   # phi > 0.62 (0.627)
  grep -A10 "^rule freevol:" <<<"$output" | grep -q "mem_mb=2000"
}

@test "the schema rejects a bad config with a clear message" {
  printf 'initial_states:\n  n: -5\n  phi: ["0.3"]\n  seeds: 1\n  equil_sweeps: 1\n  sweeps: 1\n' > bad.yaml
  run /usr/bin/snakemake -n --configfile bad.yaml
  [[ $status -ne 0 ]]
  assert_output --partial "minimum"
  printf 'jamming:\n  rates: [0.1, -1]\n' > bad.yaml
  run /usr/bin/snakemake -n --configfile bad.yaml
  [[ $status -ne 0 ]]
  assert_output --partial "exclusiveMinimum"
}

# A points table (printf format, then its arguments) must be refused with the message $1.
refuse_points() {
  local msg=$1; shift
  printf "$@" > bad.tsv
  run /usr/bin/snakemake -n --configfile config/test.yaml --config points=bad.tsv
  [[ $status -ne 0 ]] || { echo "accepted: $(cat bad.tsv)"; return 1; }
  assert_output --partial "$msg"
}

@test "the points table: bad rows are refused naming the file and row; a frictional row is a DEM job" {
  refuse_points "bad.tsv row 1: need n >= 1, seeds >= 1" 'n\tphi\tdgamma\tseeds\n64\t0.50\t1e-3\t-2\n'
  refuse_points "mu = 0, damping = 3: need mu = damping = 0 (AQS) or mu > 0" 'n\tphi\tdgamma\tseeds\tmu\tdamping\n64\t0.50\t1e-3\t2\t0\t3\n'
  refuse_points "missing columns ['dgamma']" 'n\tphi\tseeds\n64\t0.50\t2\n'
  # A main-grid point takes its seeds from initial_states.seeds, not from the table.
  refuse_points "is a point of the main grid; its seeds come from initial_states.seeds (2)" 'n\tphi\tdgamma\tseeds\n64\t0.50\t1e-3\t5\n'
  # One spelling per number: 1.0e-3 and 0.5 name the main grid's point, so no job is added.
  printf 'n\tphi\tdgamma\tseeds\n64\t0.5\t1.0e-3\t2\n' > same.tsv
  run -0 /usr/bin/snakemake -n -q --configfile config/test.yaml --config points=same.tsv
  assert_jobs shear 12
  # A frictional row is a DEM job on the frictionless steady state of its (n, phi, dgamma, seed).
  printf 'n\tphi\tdgamma\tseeds\tmu\tdamping\n64\t0.45\t1e-3\t1\t0.5\t30\n' > dem.tsv
  run -0 /usr/bin/snakemake -n -q --configfile config/test.yaml --config points=dem.tsv
  assert_jobs dem 5
  assert_jobs shear 12
}

@test "the cost estimate reads benchmarks of both path layouts and attributes them to the right rule" {
  G=n~256/phi~0.58/dgamma~5e-5/mu~0/damping~0
  mk() { mkdir -p "$(dirname "b/$1")"; printf 's\th:m:s\n%s\t0:00:01\n' "$2" > "b/$1"; }
  mk fluid/N256/phi0.58_seed1.tsv 2.0
  mk jammed/N256/seed1.tsv 3.0
  mk shear/$G/seed~1.tsv 10.0
  mk shear/n~256/phi~0.58/dgamma~1e-4/mu~0/damping~0/seed~1.tsv 5.0   # an extra point's step
  mk shear/N256/phi0.58_seed1.tsv 99.0                                 # stale pre-grid layout: ignored
  mk lsjam/$G/seed~1/rate~0.01.tsv 4.0
  mk refine/$G/seed~1/dg~5e-7.tsv 6.0
  mk contacts/$G/seed~1/dg~5e-7.tsv 0.5
  mk analysis/$G/percolate-stable4.tsv 0.25
  mk strain/N256/phi0.58_seed1_series.tsv 7.0
  run -0 $PY -c "
import sys; sys.path.insert(0, 'scripts')
import estimate_cost as e
e.measured_dgamma = 5e-05
b = e.read_benchmarks('b')
got = {r: sorted((n, k.get('phi'), k.get('rate'), k.get('dg'), s) for n, k, s in v) for r, v in b.items()}
want = {'fluid': [(256, '0.58', None, None, 2.0)], 'jammed': [(256, None, None, None, 3.0)],
        'shear': [(256, '0.58', None, None, 10.0)], 'shear (points)': [(256, '0.58', None, None, 5.0)],
        'lsjam': [(256, '0.58', '0.01', None, 4.0)], 'refine': [(256, '0.58', None, '5e-07', 6.0)],
        'contacts': [(256, '0.58', None, '5e-07', 0.5)], 'percolate-stable4': [(256, '0.58', None, None, 0.25)],
        'strain_series': [(256, '0.58', None, None, 7.0)]}
assert got == want, got
print('ok')"
  assert_output "ok"
}

@test "the cost estimate scales each row from the nearest measured N and counts CPU time, not waits" {
  G=phi~0.58/dgamma~5e-5/mu~0/damping~0
  mkdir -p b/shear/n~2000/$G b/shear/n~256/$G
  printf 's\th:m:s\tcpu_time\n100.0\t0:01:40\t40.0\n' > b/shear/n~2000/$G/seed~1.tsv   # waited 60 s for a core
  printf 's\th:m:s\n4.0\t0:00:04\n' > b/shear/n~256/$G/seed~1.tsv                        # no cpu_time: the wall
  base='initial_states: {n: 2000, phi: ["0.58"], seeds: 1, equil_sweeps: 0, sweeps: 1}
shear: {phi: ["0.58"], dgamma: 5.0e-5, strain: 1.0, ftol: 1.0e-10, snapshot_every: 0.1, snapshot_from: 0.5}
analysis: {tol: 1.0e-5}'
  printf '%s\n' "$base" > m.yaml
  printf '%s\npercolation: {sizes: [256, 500, 2000, 5000]}\n' "$base" > t.yaml
  run -0 $PY -c "
import sys, yaml; sys.path.insert(0, 'scripts')
import estimate_cost as e
e.measured_dgamma = 5e-05
m, t = yaml.safe_load(open('m.yaml')), yaml.safe_load(open('t.yaml'))
rows = {r[0]: r for r in e.estimate_all([(e.read_benchmarks('b'), m, 'b')], t)}
def close(a, b): assert abs(a - b) < 1e-9 * b, (a, b)
close(rows['shear'][2] * 3600, 40.0)                                  # N = 2000 from N = 2000, CPU seconds
assert rows['shear'][4] == 'b, N = 2000', rows['shear']
close(rows['Fig. 3d/SI Fig. 6 at N = 256'][2] * 3600, 4.0)            # from N = 256 itself
close(rows['Fig. 3d/SI Fig. 6 at N = 500'][2] * 3600, 4.0 * (500 / 256) ** 1.1)   # log-nearer 256 than 2000
close(rows['Fig. 3d/SI Fig. 6 at N = 5000'][2] * 3600, 40.0 * 2.5 ** 1.1)
assert rows['Fig. 3d/SI Fig. 6 at N = 5000'][4] == 'b, N = 2000'
print('ok')"
  assert_output "ok"
}

@test "a single target pulls only its own ancestors" {
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/fluid/n~64/phi~0.30/seed~1.xyz
  assert_jobs fluid 1
  refute_output --partial "eos_table"
  refute_output --partial "shear"
  refute_output --partial "jammed"
  # The LS route: phi = 0.61 > ls_above needs the jammed 0.45 fluid of the same seed.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/fluid/n~64/phi~0.61/seed~1.h5md
  assert_jobs fluid 2
  assert_jobs jammed 1
  # Table I needs the sheared states and fabric, not g(r), percolation or the EOS.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/table1.md
  assert_jobs shear 6
  assert_jobs fabric 3
  refute_output --partial "gofr"
  refute_output --partial "percolate"
  refute_output --partial "freevol"
  refute_output --partial "eos_"
  refute_output --partial "ls_jam"
  # Fig. 3c: LS jamming of every sheared state at every rate, no analyses.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig3c.png
  assert_jobs ls_jam 12
  refute_output --partial "fabric"
  refute_output --partial "refine"
  refute_output --partial "strain_"
  # SI Fig. 2: refinement of the refine.phi states only.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/si_fig2.png
  assert_jobs shear 2
  assert_jobs refine 4
  assert_jobs refine_gofr 2
  refute_output --partial "ls_jam"
  refute_output --partial "fabric"
  # Fig. 2 (like Table I and the other figures): initial_states.n only, not percolation.sizes.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig2.png
  assert_jobs shear 6
  refute_output --partial "percolate"
  # Fig. 3d: every size of percolation.sizes (N = 32, 64) x shear density x seed, the z6 rule.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig3d.png
  assert_jobs shear 12
  assert_jobs jammed 4
  assert_jobs percolate 6
  refute_output --partial "stable4"
  refute_output --regexp "fabric|refine|ls_jam|contacts"
  # SI Fig. 6: the same states, the stable4 rule.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/si_fig6.png
  assert_jobs shear 12
  assert_jobs percolate_stable4 6
  refute_output --regexp "percolate +[0-9]"
  # Fig. 4: the DEM runs (dem.phi x mu x damping x seeds) on their frictionless steady states only.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig4.png
  assert_jobs dem 4
  assert_jobs shear 4              # 0.50 and 0.61, seeds 1 (DEM) and 2 (SS anisotropy)
  assert_jobs fabric 6             # (d): 2 frictionless points + 4 DEM points
  assert_jobs iso 1                # (d) ISO: dem.iso.mu x seeds, grown from a fluid
  assert_jobs iso_fabric 1
  assert_jobs dem_solvent 2        # (c) dem.solvent: dem.phi x seeds, from states refined at its step
  assert_jobs refine 2
  refute_output --regexp "gofr|percolate|refine_gofr|ls_jam|contacts|strain_"
  # SI Fig. 3 (dem.series): one density and damping, every mu.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/si_fig3.png
  assert_jobs dem 1
  assert_jobs shear 1
  # Fig. 3b: forces.phi states refined at forces.dgamma, then contact forces; N = 64 only.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig3b.png
  assert_jobs shear 4
  assert_jobs refine 4
  assert_jobs contacts 4
  assert_jobs contacts_rescaled 4  # forces.protocols: both readings by default
  assert_jobs dem 2                # forces.dem: the (mu 1, zeta_n 3) runs at forces.phi x dem.phi, 1 seed
  refute_output --regexp "fabric|percolate|ls_jam|refine_gofr|strain_"
  # force_balance.steady_states false: Fig. 4's static verdicts test the 4 DEM final states, no
  # --find-mu on the 2 steady states; Fig. 3b has no balanced reading (no force_balance job).
  printf 'force_balance:\n  steady_states: false\n' > ss.yaml
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml ss.yaml -- results/figures/fig4.png
  assert_jobs force_balance 4
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig4.png
  assert_jobs force_balance 6
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml ss.yaml -- results/figures/fig3b.png
  refute_output --partial "force_balance"
  # Fig. 1: the strain series at figure1.phi, not the steady-state shear.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/figures/fig1.png
  assert_jobs strain_series 2
  assert_jobs strain_frame 6
  refute_output --regexp "(^| )shear "
  refute_output --partial "ls_jam"
}

# refused BASE_CONFIG OVERRIDE_YAML MESSAGE: a dry run with the override refuses, saying MESSAGE.
refused() {
  printf '%b' "$2" > bad.yaml
  run /usr/bin/snakemake -n --configfile "$1" bad.yaml
  [[ $status -ne 0 ]] || { echo "not refused: $2"; return 1; }
  assert_output --partial "$3"
}

@test "a shear density outside the initial states is refused with a clear message" {
  refused config/test.yaml 'shear:\n  phi: ["0.44"]\n  dgamma: 1.0e-3\n  strain: 0.1\n  ftol: 1.0e-10\n  snapshot_every: 0.05\n  snapshot_from: 0\n' \
    "must be a subset"
  refused config/test.yaml 'figure1:\n  phi: "0.50"\n  snapshot_every: 0.05\n  strains: ["0.07"]\n' \
    "not a multiple of snapshot_every"
  # Fig. 3b's strain step, when also a refine step, must be the same recipe (one file per d_gamma).
  refused config/test.yaml 'forces:\n  phi: ["0.50"]\n  dgamma: "1e-5"\n  strain: 1.0\n  ftol: 1.0e-12\n' \
    "is also a refine step"
  # Fig. 3b's dem reading reads Fig. 4's runs: its (mu, damping) must be a point of that grid.
  refused config/test.yaml 'forces:\n  phi: ["0.50", "0.61"]\n  dgamma: "1e-5"\n  strain: 1.0e-4\n  ftol: 1.0e-12\n  dem: {mu: 10, damping: 3}\n' \
    "forces.dem (mu 10, damping 3) must be a point of dem.mu"
  # Fig. 4's static verdict is force-balance's: without a force_balance section it is refused.
  refused config/reference.yaml 'dem:\n  verdict: static\n' \
    "dem.verdict static tests each DEM final state with force-balance: the config needs a force_balance section"
}

@test "shear.restore: an archived steady state stands in for its AQS run (bit for bit, no ancestors); a state of another recipe is refused naming the option" {
  # Two archived states made by hand with the tools: seed 1 at 0.50 by test.yaml's recipe, seed 2
  # with another strain. Seed 1 restores without its fluid; seed 2 fails naming --strain.
  mkdir -p archive/phi~0.50/seed~1 archive/phi~0.50/seed~2
  for s in 1 2; do
    strain=$([[ $s == 1 ]] && echo 0.2 || echo 0.15)
    gen-hs -n 64 --phi 0.50 --seed $s --equil-sweeps 300 --sweeps 1000 2>/dev/null \
      | aqs-shear --dgamma 1e-3 --strain $strain --ftol 1e-10 --snapshot-every 0.05 --snapshot-from 0.1 - \
          -o archive/phi~0.50/seed~$s/dgamma~1e-3.h5md 2>/dev/null
  done
  printf 'shear:\n  restore: {n: 64, dir: archive}\n' > restore.yaml
  state=results/shear/n~64/phi~0.50/dgamma~1e-3/mu~0/damping~0
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml restore.yaml -- $state/seed~1.h5md $state/seed~2.h5md \
    results/shear/n~64/phi~0.45/dgamma~1e-3/mu~0/damping~0/seed~1.h5md
  assert_jobs restore_state 2
  assert_jobs shear 1     # 0.45 is not in the archive: its AQS runs
  assert_jobs fluid 1     # and only its fluid
  run -0 /usr/bin/snakemake -c1 -q --configfile config/test.yaml restore.yaml -- $state/seed~1.h5md
  cmp $state/seed~1.h5md archive/phi~0.50/seed~1/dgamma~1e-3.h5md
  [[ ! -e results/fluid/n~64/phi~0.50/seed~1.h5md ]]
  run /usr/bin/snakemake -c1 -q --configfile config/test.yaml restore.yaml -- $state/seed~2.h5md
  [[ $status -ne 0 && ! -e $state/seed~2.h5md ]]
  grep -q "archive/phi~0.50/seed~2/dgamma~1e-3.h5md: made with aqs-shear --strain 0.15, the config asks 0.2" logs/restore/n~64/phi~0.50/dgamma~1e-3/mu~0/damping~0/seed~2.log
  # An archived file that keeps only the run's last frame (scripts/pack-states.py, Fig. 4's
  # extra seeds) is not the run: its AQS runs instead (3 snapshots asked, 1 held).
  mkdir -p archive/phi~0.50/seed~3
  gen-hs -n 64 --phi 0.50 --seed 3 --equil-sweeps 300 --sweeps 1000 2>/dev/null \
    | aqs-shear --dgamma 1e-3 --strain 0.2 --ftol 1e-10 --snapshot-every 0.05 --snapshot-from 0.1 - 2>/dev/null \
    | sj-convert --frame -1 --format h5md - -o archive/phi~0.50/seed~3/dgamma~1e-3.h5md 2>/dev/null
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml restore.yaml -- $state/seed~3.h5md
  assert_jobs shear 1
  [[ $output != *restore_state* ]]
}

@test "every report caption exists" {
  for c in $(grep -ho 'caption="[^"]*"' rules/*.smk | sed 's/caption="..\/\(.*\)"/\1/') report/workflow.rst; do
    [[ -s $c ]] || { echo "missing caption $c"; return 1; }
  done
}

@test "the tiny config runs end to end, and a rerun rebuilds only what a change touched" {
  run -0 timeout 300 /usr/bin/snakemake -c2 -q --configfile config/test.yaml
  [[ -s results/eos/eos.csv && -s results/eos/eos.png && -s results/eos/eos.pdf ]]
  for f in si_fig1 si_fig2 si_fig3 si_fig6 si_fig7 fig1 fig2 fig3a fig3b fig3c fig3d fig4; do
    [[ -s results/figures/$f.png && -s results/figures/$f.pdf ]] || { echo "missing $f"; return 1; }
    [[ $(head -c 4 results/figures/$f.png | od -An -c | tr -d ' ') == 211PNG ]] || { echo "$f.png is not a PNG"; return 1; }
    [[ $(head -c 4 results/figures/$f.pdf) == %PDF ]] || { echo "$f.pdf is not a PDF"; return 1; }
  done
  run -0 $PY -c "
import csv, h5py
rows = list(csv.DictReader(open('results/table1.csv')))
assert [r['phi'] for r in rows] == ['0.45', '0.50', '0.61'], rows
assert all(int(r['configurations']) == 6 for r in rows), rows   # 2 seeds x 3 snapshots
assert all(0 <= float(r['Z']) < 12 and float(r['paper_Z']) > 0 for r in rows), rows
# The quoted error is the larger of the pooled and the between-seed standard errors.
assert all(r['seeds'] == '2' and float(r['Z_err']) == max(float(r['Z_err_pooled']), float(r['Z_err_seeds'])) for r in rows), rows
f = h5py.File('results/shear/n~64/phi~0.50/dgamma~1e-3/mu~0/damping~0/seed~1.h5md', 'r')
assert abs(f['particles/trajectory/box/shear_strain/value'][-1] - 0.2) < 1e-12
assert len(f['series/shear_stress_before/value']) == 201
# The LS route: a jammed packing (unit mean diameter) decompressed to exactly 0.61.
j = h5py.File('results/jammed/n~64/seed~1.h5md', 'r')
assert 0.60 < j['series/phi/value'][-1] < 0.66
import json, subprocess
phi = json.loads(subprocess.run(['bin/sj-convert', '--info', 'results/fluid/n~64/phi~0.61/seed~1.h5md'], capture_output=True, text=True).stdout)['phi']
assert abs(phi - 0.61) < 1e-9, phi
# The grid table: every point once, the extra point of config/test-points.tsv sheared at its own step.
g = list(csv.DictReader(open('results/grid.csv')))
keys = [(r['n'], r['phi'], r['dgamma'], r['mu'], r['damping']) for r in g]
assert len(keys) == len(set(keys)) == 11 and ('64', '0.50', '2e-3', '0', '0') in keys, keys
assert [r['configurations'] for r in g if r['dgamma'] == '2e-3'] == ['3'], g   # 1 seed x 3 snapshots
# The DEM rows (dem: 0.50, 0.61 x mu 1 x damping 0, 3, one seed): one final state each.
assert sorted(k[1:] for k in keys if k[3] != '0') == [(p, '1e-3', '1', z) for p in ['0.50', '0.61'] for z in ['0', '3']], keys
assert all(r['configurations'] == '1' for r in g if r['mu'] != '0'), g
e = h5py.File('results/shear/n~64/phi~0.50/dgamma~2e-3/mu~0/damping~0/seed~1.h5md', 'r')
assert len(e['series/shear_stress_before/value']) == 101   # 0.2 / 2e-3 steps + the start
# Fig. 4: one row per (phi, damping, mu); the dilute state loses its contacts under friction
# (the paper: no frictional jamming below ~0.55), and no run gains contacts it did not have.
d = list(csv.DictReader(open('results/fig4.csv')))
assert [(r['phi'], r['damping'], r['mu']) for r in d] == [(p, z, '1') for p in ['0.50', '0.61'] for z in ['0', '3']], d
assert all(r['seeds'] == '1' and float(r['jammed_fraction']) in (0.0, 1.0) for r in d), d
assert all(float(r['jammed_fraction']) == 0 and float(r['z_final']) < 0.5 for r in d if r['phi'] == '0.50'), d
# Fig. 4 and force-balance check each other (force_balance; results/fig4_balance.csv): a row per
# steady state of dem.phi (its mu_min) and per DEM final state (one test at its own mu); a final
# state whose contacts balance at its mu is one the DEM calls jammed; a state whose contacts all opened carries
# nothing; brackets are ordered and within the K = 8 polygon's gap. (The converse, jammed =>
# balanced, holds for the default study's T = 200 runs at N = 256, 20 of 20, but not here: the
# runs of T = 20 are not at rest, kinetic ~ elastic energy at zeta_n = 0, and their contact
# lists balance to no better than 5 % of the mean force; the DEM's verdict is the clock's.)
import math
b = list(csv.DictReader(open('results/fig4_balance.csv')))
ss = {r['phi']: r for r in b if r['state'] == 'steady'}
assert sorted(ss) == ['0.50', '0.61'], b
# At 0.50 (Z ~ 1 at N = 64) no sphere keeps two contacts: nothing to balance; at 0.61 the
# steady contacts balance with a finite mu.
assert ss['0.50']['lp_contacts'] == '0' and ss['0.50']['balance_verdict'] == 'infeasible', ss
assert ss['0.61']['balance_verdict'] == 'feasible' and 0 < float(ss['0.61']['mu_min_hi']) < 100, ss
assert len([r for r in b if r['state'] == 'dem_final']) == 4, b
for r in b:
    if r['state'] == 'dem_final' and r['balances_at_mu'] == 'yes':
        assert r['dem_verdict'] == 'jammed', r
    if int(r['lp_contacts']) == 0:
        assert r['balance_verdict'] == 'infeasible', r
    if r['state'] == 'steady' and r['balance_verdict'] == 'feasible':   # DEM rows: one test at mu, no bracket
        lo, hi = float(r['mu_min_lo']), float(r['mu_min_hi'])
        assert 0 <= lo <= hi and (hi - lo) / hi <= 1 - math.cos(math.pi / 8) + 0.06, r
# dem.verdict static (test.yaml): Fig. 4's jammed fraction is force-balance's verdict on each
# final state, the clock's count kept beside it; each with its Wilson interval around it.
for r in d:
    fin = [x for x in b if x['state'] == 'dem_final' and (x['phi'], x['damping'], x['mu']) == (r['phi'], r['damping'], r['mu'])]
    assert r['verdict'] == 'static' and len(fin) == 1, (r, fin)
    assert float(r['jammed_fraction']) == (fin[0]['balance_verdict'] == 'feasible'), (r, fin)
    assert int(r['jammed_static']) == (fin[0]['balance_verdict'] == 'feasible'), (r, fin)
    assert int(r['jammed_clock']) == (fin[0]['dem_verdict'] == 'jammed'), (r, fin)
    assert 0 <= float(r['jammed_lo']) <= float(r['jammed_fraction']) <= float(r['jammed_hi']) <= 1, r
    assert float(r['jammed_hi']) - float(r['jammed_lo']) > 0.3, r   # one seed says little
fb = h5py.File('results/balance/shear/n~64/phi~0.61/dgamma~1e-3/mu~0/damping~0/seed~1.h5md', 'r')
rec = [r for r in json.loads(fb['parameters/provenance'][()]) if r.get('tool') == 'force-balance'][-1]
assert rec['options']['contacts-from'] == 'geometric' and rec['options']['tol'] == '1e-05', rec['options']
# Fig. 4 (d) ISO: the mu = 10 packing of dem.iso, jammed below random close packing.
iso = list(csv.DictReader(open('results/fig4_iso.csv')))
assert [r['mu'] for r in iso] == ['10'] and 0.5 < float(iso[0]['phi_j']) < 0.63, iso
# SI Fig. 7: the final stress grows with the applied strain step once it exceeds d_gamma.
m = list(csv.DictReader(open('results/si_fig7.csv')))
assert [(r['dgamma'], r['strain_step']) for r in m] == [('1e-3', '1e-5'), ('1e-3', '1e-3')], m
assert abs(float(m[1]['stress_final'])) > abs(float(m[0]['stress_final'])), m
# Fig. 4 (c)'s solvent curve (dem.solvent): the states refined at 1e-5, mu 1, zeta_n 3, eta 3.
sv = list(csv.DictReader(open('results/fig4_solvent.csv')))
assert [(r['phi'], r['dgamma'], r['mu'], r['zeta_n'], r['eta'], r['seeds']) for r in sv] == \
    [(p, '1e-5', '1', '3', '3', '1') for p in ['0.50', '0.61']], sv
assert all(float(r['z_initial']) > 0 and 0 <= float(r['z_final']) < 12 for r in sv), sv
so = h5py.File('results/dem_solvent/n~64/phi~0.61/dg~1e-5/mu~1/zeta~3/eta~3/seed~1.h5md', 'r')
rec = [r for r in json.loads(so['parameters/provenance'][()]) if r.get('tool') == 'dem-friction'][-1]
assert rec['options']['eta'] == '3' and rec['options']['zeta-n'] == '3' and rec['options']['mu'] == '1', rec['options']
assert any(r.get('tool') == 'aqs-shear' and r['options'].get('dgamma') == '1e-5' for r in json.loads(so['parameters/provenance'][()]))
dem = h5py.File('results/shear/n~64/phi~0.61/dgamma~1e-3/mu~1/damping~3/seed~1.h5md', 'r')
rec = [r for r in json.loads(dem['parameters/provenance'][()]) if r.get('tool') == 'dem-friction'][-1]
assert rec['options']['mu'] == '1' and rec['options']['zeta-n'] == '3', rec['options']
assert rec['result']['work']['verdict'] in ('jammed', 'unjammed') and rec['result']['error']['energy_balance'] < 1e-2, rec
# Fig. 3c: one row per (rate, phi), the jammed density at or above the initial one.
c = list(csv.DictReader(open('results/fig3c.csv')))
assert [(r['rate'], r['phi']) for r in c] == [(a, b) for a in ['0.1', '0.01'] for b in ['0.45', '0.50', '0.61']], c
assert all(float(r['phi']) - 1e-6 <= float(r['phi_jammed']) < 0.66 and r['configurations'] == '2' for r in c), c
# Fig. 1 frames: strain 0 is the initial state, the others the series' snapshots.
for g in ['0.05', '0.1']:
    s = h5py.File('results/strain/n~64/phi~0.50/seed~1/gamma~%s.h5md' % g, 'r')
    assert abs(s['particles/trajectory/box/shear_strain/value'][-1] - float(g)) < 1e-9, g
# SI Fig. 2: refined states went the requested extra strain; Z(r) is monotone.
r = h5py.File('results/refine/n~64/phi~0.50/dgamma~1e-3/mu~0/damping~0/seed~1/dg~1e-5.h5md', 'r')
assert abs(r['particles/trajectory/box/shear_strain/value'][-1] - 0.2 - 1e-4) < 1e-9
z = [float(x['z']) for x in csv.DictReader(l for l in open('results/refine/n~64/phi~0.50/dgamma~1e-3/mu~0/damping~0/dg~1e-5_gofr.csv') if l[0] != '#') if x['kind'] == 'log']
assert z == sorted(z) and z[-1] > 0, z
# Table I stays at initial_states.n; Fig. 3d and SI Fig. 6 have one curve per percolation size.
assert all(r['n'] == '64' for r in rows), rows
for name, rule in [('fig3d', 'z6'), ('si_fig6', 'stable4')]:
    p = list(csv.DictReader(open('results/%s.csv' % name)))
    assert [(r['n'], r['phi']) for r in p] == [(n, x) for n in ['32', '64'] for x in ['0.45', '0.5', '0.61']], p
    assert all(r['rule'] == rule and r['configurations'] == '6' and 0 <= float(r['probability']) <= 1 for r in p), p
# Fig. 3b: refined at forces.dgamma, contact forces all positive at 0.61, P(f/<f>) normalised.
import numpy as np
c = h5py.File('results/forces/n~64/phi~0.61/dgamma~1e-3/mu~0/damping~0/seed~1/dg~1e-5.h5md', 'r')
f = c['connectivity/contact_data/force'][...]
assert len(f) > 0 and (f > 0).all() and len(c['connectivity/contacts']) == len(f), f
h = list(csv.DictReader(open('results/fig3b.csv')))
assert sorted(set(r['phi'] for r in h)) == ['0.50', '0.61']
assert all(r['configurations'] == '2' for r in h if r['forces'] != 'dem'), h
assert sorted(set(r['forces'] for r in h)) == ['balanced', 'dem', 'relaxed', 'rescaled'], set(r['forces'] for r in h)
# The dem reading (forces.dem: mu 1, zeta_n 3): the normal forces of the final states of the
# runs that jam, no others; its contact count is theirs, recounted here.
import json
for phi in ['0.50', '0.61']:
    runs = ['results/shear/n~64/phi~%s/dgamma~1e-3/mu~1/damping~3/seed~1.h5md' % phi]
    jammed = [p for p in runs if [r for r in json.loads(h5py.File(p, 'r')['parameters/provenance'][()])
                                  if r['tool'] == 'dem-friction'][-1]['result']['work']['verdict'] == 'jammed']
    bearing = sum(int((h5py.File(p, 'r')['connectivity/contact_data/normal_force'][...] > 0).sum()) for p in jammed)
    d = [r for r in h if r['forces'] == 'dem' and r['phi'] == phi]
    assert d and all(r['configurations'] == str(len(jammed)) and r['contacts'] == str(bearing) for r in d), (phi, d[:1], bearing)
for kind in ['log', 'linear']:
    b = [r for r in h if r['phi'] == '0.61' and r['kind'] == kind and r['forces'] == 'relaxed']
    s = sum(float(r['P']) * (float(r['f_hi']) - float(r['f_lo'])) for r in b)
    assert int(b[0]['contacts']) > 0 and 0.9 < s <= 1 + 1e-6, (kind, s)
# The rescaled state's forces are all its neighbours within tol: at least as many as the
# relaxed state keeps after minimising.
u = {(r['forces'], r['phi']): r for r in csv.DictReader(open('results/fig3b_summary.csv'))}
assert u['dem', '0.61']['runs'] == '1', u['dem', '0.61']
for phi in ['0.50', '0.61']:
    a, b = u['relaxed', phi], u['rescaled', phi]
    assert int(b['contacts']) >= int(a['contacts']) > 0 or phi == '0.50', (a, b)
print('ok')"
  assert_output "ok"
  grep -q "paper" results/table1.md
  # The offline report: every figure embedded (12 + the EOS), Table I, the grid; nothing fetched.
  [[ $(grep -o "data:image/png;base64," results/report.html | wc -l) -eq 13 ]]
  grep -q "<td>0.61</td><td>6</td>" results/report.html                # a Table I row: phi, configurations
  grep -q "<td>64</td><td>0.50</td><td>2e-3</td>" results/report.html   # the extra grid point, spelled as in its path
  grep -q "Configuration: N = 64," results/report.html                   # the caption's fields filled in
  grep -q "Steady state of the sheared states" results/summary.md
  if grep -Eq "(src|href)=['\"]https?:" results/report.html; then echo "report fetches a resource"; return 1; fi
  grep -q "core-hours" results/summary.md
  grep -q "^shear," results/benchmarks.csv
  run -0 $PY -c "
import csv; rows = list(csv.DictReader(open('results/eos/eos.csv')))
assert [r['configurations'] for r in rows] == ['2', '2', '2'], rows   # MC-route densities only
for r in rows:
    p, cs = float(r['reduced_pressure']), float(r['carnahan_starling'])
    assert abs(p - cs) / cs < 0.15, (p, cs)   # 32 spheres, 2000 sweeps: a loose check
print('ok')"
  assert_output "ok"
  ls benchmarks/fluid/n~64/phi~*/seed~*.tsv benchmarks/shear/n~64/phi~*/dgamma~*/mu~0/damping~0/seed~*.tsv benchmarks/lsjam/n~64/*/*/*/*/*/rate~*.tsv benchmarks/refine/n~64/*/*/*/*/*/dg~*.tsv >/dev/null
  # Nothing to do the second time.
  run -0 /usr/bin/snakemake -n -q --configfile config/test.yaml
  refute_output --partial "fluid"
  refute_output --partial "shear"
  # Touching a file is no change (Snakemake 7.21 compares checksums): nothing to do.
  sleep 1; touch results/fluid/n~64/phi~0.61/seed~2.h5md
  run -0 /usr/bin/snakemake -n -q --configfile config/test.yaml
  assert_output --partial "Nothing to be done"
  # Change one initial state (a rewrite adds a provenance record): only its descendants are
  # rebuilt (0.61 seed 2: neither in Fig. 1 nor in SI Fig. 2).
  bin/sj-convert --format h5md results/fluid/n~64/phi~0.61/seed~2.h5md -o new.h5md 2>/dev/null
  mv new.h5md results/fluid/n~64/phi~0.61/seed~2.h5md
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml
  assert_jobs shear 1
  assert_jobs ls_jam 2
  assert_jobs fabric 1
  assert_jobs refine 1       # Fig. 3b's refinement at 0.61 (forces.phi)
  assert_jobs contacts 1
  refute_output --regexp "fluid|jammed |eos_|strain_|refine_gofr"
  # One more compression rate: only the new LS jamming runs and Fig. 3c (and the summary).
  run -0 /usr/bin/snakemake -c2 -q --configfile config/test.yaml   # catch up after the touch
  printf 'jamming:\n  rates: [0.1, 0.01, 0.05]\n' > more.yaml
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml more.yaml
  assert_jobs ls_jam 6
  assert_jobs figure_3c 1
  refute_output --regexp "fluid|shear|fabric|gofr|refine|strain_"
  # One more applied strain step for SI Fig. 7: only that DEM run and the figure, no other DEM.
  printf 'dem:\n  modulus: {phi: "0.61", mu: 1, damping: 3, strain_steps: [1.0e-5, 1.0e-3, 1.0e-2]}\n' > more.yaml
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml more.yaml
  assert_jobs dem_step 1
  assert_jobs figure_si7 1
  refute_output --regexp "dem +|fluid|shear|fabric|figure_4"
}

@test "snakemake --report builds the HTML report (needs network: Snakemake 7.21 fetches its JS and licences)" {
  timeout 10 $PY -c "import urllib.request; urllib.request.urlopen('https://raw.githubusercontent.com', timeout=5)" 2>/dev/null \
    || skip "offline: Snakemake 7.21's --report downloads react/vega and licence texts"
  run -0 timeout 300 /usr/bin/snakemake -c2 -q --configfile config/test.yaml
  run -0 /usr/bin/snakemake --report results/snakemake-report.html --configfile config/test.yaml
  [[ -s results/snakemake-report.html ]]
}

@test "issue 30.4: the config is checked before any job: densities in (0, 0.7405), sizes, unknown and misspelled sections, no fallback" {
  base='initial_states:\n  n: 64\n  phi: ["PHI"]\n  seeds: 1\n  equil_sweeps: 1\n  sweeps: 1\nshear: {phi: ["PHI"], dgamma: 1.0e-3, strain: 0.1, ftol: 1.0e-10, snapshot_every: 0.1, snapshot_from: 0}\nanalysis: {tol: 1.0e-5}\n'
  cd "$BATS_TEST_TMPDIR"
  ln -s "$REPO/Snakefile" "$REPO/rules" "$REPO/config" "$REPO/scripts" "$REPO/report" .
  printf "${base//PHI/0.45}" > ok.yaml
  run -0 /usr/bin/snakemake -n -q --configfile ok.yaml
  for phi in 0.9 0.99999; do
    printf "${base//PHI/$phi}" > c.yaml
    run -1 /usr/bin/snakemake -n -q --configfile c.yaml
    assert_output --partial "config.initial_states.phi $phi is outside (0, 0.7405)"
    refute_output --partial "Job stats"
  done
  printf "${base//PHI/0.0}" > c.yaml
  run -1 /usr/bin/snakemake -n -q --configfile c.yaml
  assert_output --partial "config.initial_states.phi 0.0 is not a density above 0"
  sed 's/n: 64/n: 1000000000/' ok.yaml > c.yaml
  run -1 /usr/bin/snakemake -n -q --configfile c.yaml
  assert_output --partial "1000000000 is greater than the maximum of 10000000"
  { cat ok.yaml; printf 'analysys: {tol: 1.0e-5}\n'; } > c.yaml
  run -1 /usr/bin/snakemake -n -q --configfile c.yaml
  assert_output --partial "unknown section 'analysys' (did you mean 'analysis'?)"
  sed 's/^shear/sheer/' ok.yaml > c.yaml
  run -1 /usr/bin/snakemake -n -q --configfile c.yaml
  assert_output --partial "unknown section 'sheer' (did you mean 'shear'?)"
  # A key the user's file deleted is an error, not config/config.yaml's value (n = 256).
  sed '/n: 64/d' ok.yaml > c.yaml
  run -1 /usr/bin/snakemake -n -q --configfile c.yaml
  assert_output --partial "'n' is a required property"
  # ... and a section it leaves out is not taken from config/config.yaml either (no DEM jobs).
  run -0 /usr/bin/snakemake -n --quiet rules --configfile ok.yaml
  refute_output --regexp "dem_friction|dem_step|iso"
}
