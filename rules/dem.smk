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
    input: lambda wc: "results/shear/%s/seed~%s.h5md" % (point_of(wc.n, wc.phi, wc.dgamma), wc.seed)
    output: "results/shear/%s.h5md" % STATE
    log: "logs/dem/%s.log" % STATE
    benchmark: "benchmarks/dem/%s.tsv" % STATE
    wildcard_constraints:
        mu=DEM_MU,
    resources:
        runtime=lambda wc: dem_minutes(wc.n, wc.damping),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    params:  # only what the run uses, so editing dem.series or dem.modulus reruns nothing here
        cmd=lambda wc: dem_command(wc.mu, wc.damping, config["dem"]["strain_step"]),
    shell: DEM_SHELL

# Fig. 4 (c), "zeta_n = 3, eta = 3": "configurations ... obtained with d_gamma = 1e-12, for
# friction coefficients well above threshold, and finite solvent friction eta" (the caption),
# where "overdamping results in cessation of particle motion before all contacts are lost".
# The steady state refined with dem.solvent.dgamma (rule refine, from the shear.dgamma state),
# then dem-friction as in rule dem with --eta added.
rule dem_solvent:
    input: lambda wc: state_of(wc.n, wc.phi, wc.seed, "results/refine", "dg~%s" % wc.dg)
    output: "results/dem_solvent/n~{n}/phi~{phi}/dg~{dg}/mu~{mu}/zeta~{zeta}/eta~{eta}/seed~{seed}.h5md"
    log: "logs/dem_solvent/n~{n}/phi~{phi}/dg~{dg}/mu~{mu}/zeta~{zeta}/eta~{eta}/seed~{seed}.log"
    benchmark: "benchmarks/dem_solvent/n~{n}/phi~{phi}/dg~{dg}/mu~{mu}/zeta~{zeta}/eta~{eta}/seed~{seed}.tsv"
    wildcard_constraints:
        mu=DEM_MU,
    resources:
        runtime=lambda wc: dem_minutes(wc.n, wc.zeta),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    params:
        cmd=lambda wc: dem_command(wc.mu, wc.zeta, config["dem"]["strain_step"]) + " --eta " + wc.eta,
    shell: DEM_SHELL

# Fig. 4 (d) ISO: isotropic frictional jamming (Silbert 2010's protocol, whose threshold
# friction Fig. 4 (a) compares with): a fluid at dem.iso.phi grown under friction mu with
# contact and solvent damping until it holds dem.iso.pressure at rest (dem-compress), then its
# fabric. Not a grid row: it has no steady state, d_gamma or seed of the shear study.
rule iso:
    input: lambda wc: "results/fluid/n~%s/phi~%s/seed~%s.h5md" % (wc.n, ISO_PHI, wc.seed)
    output: "results/iso/n~{n}/mu~{mu}/seed~{seed}.h5md"
    log: "logs/iso/n~{n}/mu~{mu}/seed~{seed}.log"
    benchmark: "benchmarks/iso/n~{n}/mu~{mu}/seed~{seed}.tsv"
    wildcard_constraints:
        mu=DEM_MU,
    params:
        c=ISO,
    resources:
        # N = 256: 5-40 s (mu = 10 ... 0.1; bench/RESULTS.md), ~N; safety factor 10
        runtime=lambda wc: max(10, int(10 * 40 * int(wc.n) / 256 / 60)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "dem-compress --mu {wildcards.mu} --zeta-n {params.c[zeta_n]} --eta {params.c[eta]}"
        " --growth-rate {params.c[growth_rate]} --pressure {params.c[pressure]} {input} -o {output} 2> {log}"

rule iso_fabric:
    input: "results/iso/n~{n}/mu~{mu}/seed~{seed}.h5md"
    output: "results/analysis/iso/n~{n}/mu~{mu}/seed~{seed}/fabric.json"
    log: "logs/analysis/iso/n~{n}/mu~{mu}/seed~{seed}/fabric.log"
    params: tol=TOL
    shell: "fabric --tol {params.tol} --format json {input} -o {output} 2> {log}"

rule figure_4:  # Fig. 4 (a-d): threshold mu against phi per damping; surviving contacts; Z before/after; anisotropy
    input:
        dem=dem_states(),
        ss_fabric=["results/analysis/%s/fabric.json" % point_of(N, p, DEM_DGAMMA) for p in DEM_PHIS],
        sj_fabric=["results/analysis/%s/fabric.json" % point_of(N, p, DEM_DGAMMA, m, z)
                   for p in DEM_PHIS for m in DEM_MUS for z in DEM_DAMPINGS],
        iso_fabric=iso_states("fabric"),
        solvent=solvent_states(),
        # force-balance (rules/balance.smk): the steady states' mu_min, and the DEM final states'
        balance_ss=balance_states(["results/shear/%s/seed~%s.h5md" % (point_of(N, p, DEM_DGAMMA), s)
                                   for p in DEM_PHIS for s in DEM_SEEDS], steady=True),
        balance_dem=balance_states(dem_states()),
    output:
        png=report("results/figures/fig4.png", caption="../report/fig4.rst", category="Figures"),
        pdf="results/figures/fig4.pdf",
        csv="results/fig4.csv",
        iso_csv="results/fig4_iso.csv",
        solvent_csv="results/fig4_solvent.csv",
        balance_csv="results/fig4_balance.csv",
    log: "logs/figures/fig4.log"
    params: n=N, phis=DEM_PHIS, mus=DEM_MUS, dampings=DEM_DAMPINGS, seeds=len(DEM_SEEDS), solvent=SOLVENT or {},
            verdict=DEM_VERDICT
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

# SI Fig. 7: stress against the applied strain step Delta gamma of frictional states that jam
# (dem.modulus: one phi, mu, damping; its strain steps), from the steady states of every
# d_gamma the grid has at that phi: linear in Delta gamma once Delta gamma exceeds d_gamma,
# a plateau set by the (1 + tol) compression below it (the SI's finite-precision argument).
MOD = (DEM or {}).get("modulus")
if MOD:
    MOD_PHI, MOD_MU, MOD_Z = fmt_phi(MOD["phi"]), fmt_coef(MOD["mu"]), fmt_coef(MOD["damping"])
    MOD_STEPS = [fmt_step(x) for x in MOD["strain_steps"]]
    _g = GRID.dataframe
    MOD_DGS = sorted(set(_g[(_g.n == str(N)) & (_g.phi == MOD_PHI) & (_g.mu == "0")].dgamma), key=float)
    if not MOD_DGS:
        raise ValueError("config: dem.modulus.phi %s has no frictionless steady state at N = %s in the grid" % (MOD_PHI, N))

rule dem_step:
    input: "results/shear/n~{n}/phi~{phi}/dgamma~{dgamma}/mu~0/damping~0/seed~{seed}.h5md"
    output: "results/dem_step/n~{n}/phi~{phi}/dgamma~{dgamma}/seed~{seed}/mu~{fmu}_damping~{fz}_dstep~{dstep}.h5md"
    log: "logs/dem_step/n~{n}/phi~{phi}/dgamma~{dgamma}/seed~{seed}/mu~{fmu}_damping~{fz}_dstep~{dstep}.log"
    benchmark: "benchmarks/dem/n~{n}/phi~{phi}/dgamma~{dgamma}/seed~{seed}/mu~{fmu}_damping~{fz}_dstep~{dstep}.tsv"
    wildcard_constraints:
        fmu=r"[0-9.e+-]+", fz=r"[0-9.e+-]+", dstep=r"[0-9.]+e-?[0-9]+",
    params: cmd=lambda wc: dem_command(wc.fmu, wc.fz, wc.dstep),
    resources:
        runtime=lambda wc: dem_minutes(wc.n, wc.fz),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell: DEM_SHELL

rule figure_si7:  # SI Fig. 7: final contact shear stress against Delta gamma, one curve per d_gamma
    input:
        ["results/dem_step/n~%s/phi~%s/dgamma~%s/seed~%s/mu~%s_damping~%s_dstep~%s.h5md" % (N, MOD_PHI, dg, s, MOD_MU, MOD_Z, x)
         for dg in MOD_DGS for x in MOD_STEPS for s in DEM_SEEDS] if MOD else []
    output:
        png=report("results/figures/si_fig7.png", caption="../report/si_fig7.rst", category="Figures"),
        pdf="results/figures/si_fig7.pdf",
        csv="results/si_fig7.csv",
    log: "logs/figures/si_fig7.log"
    params:
        n=N, phi=MOD_PHI if MOD else "", mu=MOD_MU if MOD else "", damping=MOD_Z if MOD else "",
        dgs=MOD_DGS if MOD else [], steps=MOD_STEPS if MOD else [], seeds=len(DEM_SEEDS),
    script: "../scripts/plot_si_fig7.py"
