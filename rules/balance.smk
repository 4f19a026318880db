# Issue 27: can a state's contact network carry load with friction, from geometry alone?
# (force-balance; docs/force-balance.md). Any state file of the study,
# results/<kind>/<path>.h5md -> results/balance/<kind>/<path>.h5md (kind: shear, refine): its last
# frame with a balanced network, the verdict and work in the file's provenance record (record
# "force-balance", result.frame): for a frictionless state the least mu (--find-mu) and its
# bracket, for a DEM final state one test at the run's mu.
# Contacts: a frictionless state (a mu~0 grid row, or a refined state of Fig. 3b) by the
# paper's definition, r < sigma + analysis.tol; a DEM final state (mu > 0) by its own list, as
# dem-friction wrote it, balanced exactly (force_balance.dem_balance_tol: 0 unless set); its
# forces are the witness's guess (force-balance --guess auto): a jammed final state is decided
# from them in seconds at N = 2000, without an LP; the others go to the LP.
# Fig. 4 (a) draws mu_min of the steady states beside the DEM thresholds and checks that each
# jammed DEM run's final state balances at the run's mu (results/fig4_balance.csv); Fig. 3b
# gets P(f) of the networks of the refined states as a third reading ("balanced").
# Without a force_balance section none of this runs.

rule force_balance:
    input: "results/{kind}/{path}.h5md"
    output: "results/balance/{kind}/{path}.h5md"
    wildcard_constraints:
        kind="shear|refine",
    log: "logs/balance/{kind}/{path}.log"
    benchmark: "benchmarks/balance/{kind}/{path}.tsv"
    params: opts=balance_options
    resources:
        # N = 256: 0.2-15 s per state (K = 8 .. 16); a cold frictional LP grows ~N^2 (one at
        # N = 2000 takes 60-100 s, docs/force-balance.md) and --find-mu needs ~10 of them.
        runtime=lambda wc: max(5, int(2 * (balance_n(wc) / 256) ** 2)),
        mem_mb=lambda wc: 200 + balance_n(wc) // 4,
    shell: "force-balance {params.opts} {input} -o {output} 2> {log}"
