# Fig. 4 and SI Figs. 3-5: is a sheared frictionless steady state stable under friction?
# (paper, Methods and SI "Lower limit for shear jamming in the presence of friction"). Every
# grid row with mu > 0 is the frictionless steady state of its (n, phi, dgamma, seed), its
# diameters scaled by 1 + analysis.tol (all geometric neighbours touch), strained by
# dem.strain_step and evolved from rest for dem.time under friction mu and normal damping
# zeta_n = damping (zeta_t = zeta_n / 2) with dem-friction. The result lives in the grid's
# paths like any steady state, so the per-point analyses (fabric, ...) take it as well.

# mu as fmt_coef spells a non-zero number ("0.01", "1", "100", "1e-05"), never "0".
DEM_MU = r"0\.\d*[1-9][0-9e+-]*|[1-9][0-9.e+-]*"

rule dem:
    input: lambda wc: "results/shear/%s/seed~%s.h5" % (point_of(wc.n, wc.phi, wc.dgamma), wc.seed)
    output: "results/shear/%s.h5" % STATE
    log: "logs/dem/%s.log" % STATE
    benchmark: "benchmarks/dem/%s.tsv" % STATE
    wildcard_constraints:
        mu=DEM_MU,
    params: c=lambda wc: config["dem"]
    resources:
        # Measured per 100 time units at N = 2000 (README, dem-friction): 2.5 s at mu = 1, 6 s at
        # zeta_n = 3, 62 s at zeta_n = 30 (the default step shrinks with damping): ~(2.5 + 2 zeta_n) s,
        # ~N, safety factor 3.
        runtime=lambda wc: max(10, int(3 * int(wc.n) / 2000 * config["dem"]["time"] / 100
                                       * (2.5 + 2 * float(wc.damping)) / 60)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "{BIN}/sj-convert --frame -1 --format h5md {input} 2> {log}"
        " | {BIN}/dem-friction --mu {wildcards.mu} --zeta-n {wildcards.damping} --compress {TOL}"
        " --strain-step {params.c[strain_step]} --time {params.c[time]} --record-every {params.c[record_every]}"
        " - -o {output} 2>> {log}"

def dem_states(mus=None, dampings=None, phis=None):
    """DEM results at initial_states.n over dem.phi x dem.mu x dem.damping x dem seeds, in
    that order (the order plot_fig4.py reads them in)."""
    return ["results/shear/%s/seed~%s.h5" % (point_of(N, p, DGAMMA, m, z), s)
            for p in (phis or DEM_PHIS) for m in (mus or DEM_MUS) for z in (dampings or DEM_DAMPINGS)
            for s in DEM_SEEDS]

rule figure_4:  # Fig. 4 (a-d): threshold mu against phi per damping; surviving contacts; Z before/after; anisotropy
    input:
        dem=dem_states(),
        ss_fabric=["results/analysis/%s/fabric.json" % point_of(N, p) for p in DEM_PHIS],
        sj_fabric=["results/analysis/%s/fabric.json" % point_of(N, p, DGAMMA, m, z)
                   for p in DEM_PHIS for m in DEM_MUS for z in DEM_DAMPINGS],
    output:
        png=report("results/figures/fig4.png", caption="../report/fig4.rst", category="Figures"),
        pdf="results/figures/fig4.pdf",
        csv="results/fig4.csv",
    log: "logs/figures/fig4.log"
    params: n=N, phis=DEM_PHIS, mus=DEM_MUS, dampings=DEM_DAMPINGS, seeds=len(DEM_SEEDS)
    script: "../scripts/plot_fig4.py"

# SI Figs. 3-5: stress and Z against time for every mu at one (phi, damping) each.
DEM_SERIES = {v["name"]: (fmt_phi(v["phi"]), fmt_coef(v["damping"])) for v in (DEM or {}).get("series", [])}
for _name, (_phi, _z) in DEM_SERIES.items():
    if _phi not in DEM_PHIS or _z not in DEM_DAMPINGS:
        raise ValueError("config: dem.series %s: phi = %s, damping = %s must be in dem.phi %s and dem.damping %s"
                         % (_name, _phi, _z, DEM_PHIS, DEM_DAMPINGS))

rule figure_dem_series:
    input: lambda wc: dem_states(phis=[DEM_SERIES[wc.name][0]], dampings=[DEM_SERIES[wc.name][1]])
    output:
        png=report("results/figures/{name}.png", caption="../report/si_fig3_5.rst", category="Figures"),
        pdf="results/figures/{name}.pdf",
    wildcard_constraints:
        name="|".join(DEM_SERIES) or "none",
    log: "logs/figures/{name}.log"
    params:
        n=N, mus=DEM_MUS, seeds=len(DEM_SEEDS),
        phi=lambda wc: DEM_SERIES[wc.name][0], damping=lambda wc: DEM_SERIES[wc.name][1],
    script: "../scripts/plot_dem_series.py"
