# Every output of the workflow, as data. One entry per notebook:
#   notebook:  the parameterised notebook (first code cell tagged `parameters`)
#   outputs:   files the notebook writes, relative to figures/ (provenance is added)
#   params:    papermill parameters, injected as `-p name value` (values are YAML)
#   resources: threads / mem_mb / runtime (minutes), used by the SLURM profile
# Mixtures (d = 2 throughout) use the names of deltamix.segregation.mixture_grid:
#   mass_ratio = m1/m2, diameter_ratio = sigma1/sigma2, x1 = mole fraction of species 1,
#   alpha (all alpha_ij equal) or alpha11, alpha22, alpha12; alpha12_rule: mean sets
#   alpha12 = (alpha11 + alpha22)/2 (Figs. 1(c) and 3). A mixture swept in alpha is
#   {fixed: {...}, alpha: <name of the swept coefficient>, alpha12_rule: <rule or absent>}.
#   category:  paper figure, table, simulation or check (the Snakemake report's sections)
#   dims:      the dimensions it is built for (default: every dimension whose overlay
#              `build` takes it, see `dimensions` below; workflow/scripts/dimension.py)
# `targets` lists the entries `snakemake` (rule all) builds; an entry enters it when its
# notebook runs against the library. The end-to-end test checks every output of every target.

targets:
  - fig_sketch
  - fig1_B
  - fig2_modes
  - fig2_modes_sonine
  - fig2_modes_converged
  - fig_g0
  - fig3
  - fig4
  - fig_g0_sonine
  - fig3_sonine
  - fig4_sonine
  - table_hss
  - table_smallk
  - table_heat_flux
  - table_stability_scan
  - precision_report
  - fig_dsmc_hss
  - table_dsmc
  - fig_dsmc_finite_n
  - fig_dsmc_modes
  - fig_segregation_dsmc
  - table_sonine_vs_dsmc

# The dimension `snakemake` (rule all) builds: 2, the paper's (everything in this file is for
# d = 2), or 3 (hard spheres): `snakemake --config dim=3` builds every entry that depends on d
# into figures/d3/ (and results/d3/) with the overlay `dimensions: 3` below applied; the
# notebooks then report which of the paper's claims hold instead of asserting them. The site
# (`snakemake site`) shows both.
dim: 2

# One overlay per dimension (workflow/scripts/dimension.py, apply_overlay): everything that
# changes with d. The rules of both dimensions are always defined (the site shows both).
#   figures, results: the folders of its curated outputs and of everything else
#   rule_suffix:      appended to rule names (fig3 -> fig3_d3, dsmc_point -> dsmc_point_d3)
#   build:            which entries: all, or dimension-dependent (a `dim` parameter or
#                     campaigns; an entry's `dims` can still exclude a dimension)
#   params:           entry parameters replaced in every entry that has them
#   run:              keywords set in the `run` of every campaign parameter set
# The d = 2 overlay repeats the values used above and below: applying it changes nothing.
dimensions:
  2:
    figures: figures
    results: results
    rule_suffix: ""
    build: all
    params: {dim: 2, results_dir: ../results/dsmc, reference_dir: ../figures/data/dsmc}
    run: {dim: 2}
  3:
    figures: figures/d3
    results: results/d3
    rule_suffix: _d3
    build: dimension-dependent
    params: {dim: 3, results_dir: ../results/d3/dsmc, reference_dir: ../figures/d3/data/dsmc}
    run: {dim: 3}

# Which parameter set of the simulation campaigns runs: `ci` (minutes) or `reference` (hours,
# SLURM). Override with `snakemake --config dsmc_set=reference`.
dsmc_set: ci

default_resources:
  threads: 1
  mem_mb: 2000
  runtime: 10

figures:
  fig_sketch:
    notebook: notebooks/fig_sketch.ipynb
    category: paper figure
    caption: Fig. sketch (segregation geometry)
    outputs: [fig_sketch.pdf, fig_sketch.png, data/fig_sketch_disks.csv]
    params:
      n_large: 7          # red disks (species 1, larger)
      n_small: 16         # blue disks (species 2, smaller)
      diameter_ratio: 2.0 # sigma1/sigma2 drawn
      seed: 7             # placement of the disks

  fig1_B:
    notebook: notebooks/fig1_B.ipynb
    category: paper figure
    caption: Fig. 1 (eigenvalue B versus alpha)
    outputs: [fig1_B.pdf, fig1_B.png, data/fig1_B.csv]
    params:
      dim: 2
      alpha_min: 0.1
      alpha_max: 1.0
      n_alpha: 91
      mixtures:
        a: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 4.0}, alpha: alpha}
        b: {fixed: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}, alpha: alpha}
        c: {fixed: {x1: 0.2, diameter_ratio: 1.0, mass_ratio: 1.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}

  fig2_modes:
    notebook: notebooks/fig2_modes.ipynb
    category: paper figure
    caption: Fig. 2 (real parts of the longitudinal eigenvalues versus k)
    outputs: [fig2_modes.pdf, fig2_modes.png, data/fig2_modes.csv]
    params:
      dim: 2
      x1: 0.5
      diameter_ratio: 0.2
      mass_ratio: 0.5
      alpha: 0.5
      variant: derived    # stability matrices: derived, or printed (Eqs. 2.6-2.8 as printed)
      k_max: 0.5
      n_k: 101
      name: fig2_modes
      sonine_order: null  # the paper's coefficients

  # The corrected Fig. 2 (issue 17): the modes with the converged Sonine coefficients (all seven,
  # docs/sonine_galerkin.md; quadrature path, two mixtures) against the paper's, per case
  fig2_modes_converged:
    notebook: notebooks/fig2_modes.ipynb
    category: paper figure
    caption: Fig. 2 corrected (Re s_n(k) with the converged Sonine coefficients, solid, vs the paper's, dashed)
    outputs: [fig2_modes_converged.pdf, fig2_modes_converged.png, data/fig2_modes_converged.csv]
    params:
      dim: 2
      x1: 0.5
      diameter_ratio: 0.2
      mass_ratio: 0.5
      alpha: 0.5
      variant: derived
      k_max: 0.5
      n_k: 101
      name: fig2_modes_converged
      sonine_order: converged

  # Fig. 2's mixture with the first-Sonine heat flux (docs/heat_flux.md) next to Eq. (a6)
  fig2_modes_sonine:
    notebook: notebooks/fig2_modes_sonine.ipynb
    caption: Fig. 2 with heat conduction (first-Sonine heat flux, solid, vs Eq. (a6), dashed)
    category: paper figure
    outputs: [fig2_modes_sonine.pdf, fig2_modes_sonine.png, data/fig2_modes_sonine.csv]
    params:
      dim: 2
      x1: 0.5
      diameter_ratio: 0.2
      mass_ratio: 0.5
      alpha: 0.5
      variant: derived
      k_max: 0.5
      n_k: 101

  # Marginal curves Lambda = 0: deltamix.segregation.marginal_curves(x.name, grid, y.name,
  # grid, fixed, g_star, alpha12_rule); grids are linear, or logarithmic with `log: true`.
  # One notebook for the three figures; `figure` names its outputs and selects the paper's
  # caption and claims (deltamix.marginal_figures).
  fig_g0:
    notebook: notebooks/marginal_curves.ipynb
    category: paper figure
    caption: Fig. figg0 (Lambda = 0 in the (sigma1/sigma2, m1/m2) plane, g* = 0)
    outputs: [fig_g0.pdf, fig_g0.png, data/fig_g0.csv, data/fig_g0_grid.csv]
    params: &fig_g0_params
      figure: fig_g0
      dim: 2
      fixed: {x1: 0.5, alpha: 0.5}
      alpha12_rule: null
      g_star: 0.0
      x: {name: diameter_ratio, min: 1.0, max: 4.0, log: false}
      y: {name: mass_ratio, min: 0.1, max: 10.0, log: true}
      n_grid: 41
      name: null          # the outputs' stem: the figure
      sonine_orders: null # the paper's D*, D_p*, D_T*
      dsmc_points: null

  fig3:
    notebook: notebooks/marginal_curves.ipynb
    category: paper figure
    caption: Fig. 3 (Lambda = 0 versus alpha11, |g*| -> infinity)
    outputs: [fig3.pdf, fig3.png, data/fig3.csv, data/fig3_grid.csv]
    params: &fig3_params
      figure: fig3
      dim: 2
      fixed: {x1: 0.5, diameter_ratio: 2.0, alpha22: 0.9}
      alpha12_rule: mean  # alpha12 = (alpha11 + alpha22)/2 (the caption's typo corrected)
      g_star: -.inf       # |g*| -> infinity with g* < 0: sign(Lambda) = sign(D_p*)
      x: {name: alpha11, min: 0.1, max: 1.0, log: false}
      y: {name: mass_ratio, min: 0.1, max: 10.0, log: true}
      n_grid: 41
      name: null          # the outputs' stem: the figure
      sonine_orders: null # the paper's D*, D_p*, D_T*
      dsmc_points: null

  fig4:
    notebook: notebooks/marginal_curves.ipynb
    category: paper figure
    caption: Fig. 4 (Lambda = 0 versus common alpha, |g*| = 2)
    outputs: [fig4.pdf, fig4.png, data/fig4.csv, data/fig4_grid.csv]
    params: &fig4_params
      figure: fig4
      dim: 2
      fixed: {x1: 0.5, diameter_ratio: 2.0}
      alpha12_rule: null
      g_star: -2.0        # hot plate at the bottom, gravity down: g* < 0
      x: {name: alpha, min: 0.1, max: 1.0, log: false}
      y: {name: mass_ratio, min: 0.1, max: 10.0, log: true}
      n_grid: 41
      name: null          # the outputs' stem: the figure
      sonine_orders: null # the paper's D*, D_p*, D_T*
      dsmc_points: null

  # The corrected Figs. figg0, 3, 4 (issue 17): the same notebook with the order-N Sonine Galerkin
  # (docs/sonine_galerkin.md, fast path) drawn over the paper's curve, with the DSMC signs of
  # fig_segregation_dsmc (d = 2); the paper's claims re-evaluated, not asserted
  # (docs/what_converges.md). sonine_orders and dsmc_points by dimension: N = 4 in d = 2, N = 3
  # in d = 3 (the fast path's tables for higher orders take minutes to build,
  # docs/sonine_galerkin.md Sec. 8); no segregation DSMC in d = 3. The paper's entries pass null.
  fig_g0_sonine:
    notebook: notebooks/marginal_curves.ipynb
    category: paper figure
    caption: Fig. figg0 corrected (Lambda = 0 with the order-N Sonine Galerkin, the paper's curve dashed, DSMC signs)
    outputs: [fig_g0_sonine.pdf, fig_g0_sonine.png, data/fig_g0_sonine.csv, data/fig_g0_sonine_grid.csv]
    extra_inputs: [figures/data/fig_segregation_dsmc.csv]
    params:
      <<: *fig_g0_params
      name: fig_g0_sonine
      sonine_orders: {2: 4, 3: 3}
      dsmc_points: {2: ../figures/data/fig_segregation_dsmc.csv}

  fig3_sonine:
    notebook: notebooks/marginal_curves.ipynb
    category: paper figure
    caption: Fig. 3 corrected (Lambda = 0 with the order-N Sonine Galerkin, the paper's curve dashed, DSMC signs)
    outputs: [fig3_sonine.pdf, fig3_sonine.png, data/fig3_sonine.csv, data/fig3_sonine_grid.csv]
    extra_inputs: [figures/data/fig_segregation_dsmc.csv]
    params:
      <<: *fig3_params
      name: fig3_sonine
      sonine_orders: {2: 4, 3: 3}
      dsmc_points: {2: ../figures/data/fig_segregation_dsmc.csv}

  fig4_sonine:
    notebook: notebooks/marginal_curves.ipynb
    category: paper figure
    caption: Fig. 4 corrected (Lambda = 0 with the order-N Sonine Galerkin, the paper's curve dashed, DSMC signs)
    outputs: [fig4_sonine.pdf, fig4_sonine.png, data/fig4_sonine.csv, data/fig4_sonine_grid.csv]
    extra_inputs: [figures/data/fig_segregation_dsmc.csv]
    params:
      <<: *fig4_params
      name: fig4_sonine
      sonine_orders: {2: 4, 3: 3}
      dsmc_points: {2: ../figures/data/fig_segregation_dsmc.csv}

  table_hss:
    notebook: notebooks/table_hss.ipynb
    category: table
    caption: HSS and reduced Navier-Stokes coefficients for the mixtures of the figures
    outputs: [table_hss.md, table_hss.tex, data/table_hss.csv]
    params:
      dim: 2
      dps: 30
      alphas: [0.5, 0.7, 0.9]
      mixtures:
        fig1a: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 4.0}, alpha: alpha}
        fig1b: {fixed: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}, alpha: alpha}
        fig1c: {fixed: {x1: 0.2, diameter_ratio: 1.0, mass_ratio: 1.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
        fig3_m0.5: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.5, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
        fig3_m2: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 2.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
        fig4_m0.5: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.5}, alpha: alpha}
        fig4_m2: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 2.0}, alpha: alpha}
        mono: {fixed: {x1: 0.5, diameter_ratio: 1.0, mass_ratio: 1.0}, alpha: alpha}

  table_heat_flux:
    notebook: notebooks/table_heat_flux.ipynb
    caption: Heat-flux coefficients D''*, L*, lambda* by Eq. (a6) and by the first-Sonine heat flux
    category: table
    outputs: [table_heat_flux.md, table_heat_flux.tex, data/table_heat_flux.csv]
    params:
      dim: 2
      dps: 30
      alphas: [0.5, 0.7, 0.9]
      mixtures:
        fig1a: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 4.0}, alpha: alpha}
        fig1b: {fixed: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}, alpha: alpha}
        fig1c: {fixed: {x1: 0.2, diameter_ratio: 1.0, mass_ratio: 1.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
        fig3_m0.5: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.5, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
        fig3_m2: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 2.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
        fig4_m0.5: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.5}, alpha: alpha}
        fig4_m2: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 2.0}, alpha: alpha}
        mono: {fixed: {x1: 0.5, diameter_ratio: 1.0, mass_ratio: 1.0}, alpha: alpha}
      moment_dps: 60

  # The stability scan of docs/findings.md entry 10, with Eq. (a6) and with the first-Sonine heat flux
  table_stability_scan:
    notebook: notebooks/table_stability_scan.ipynb
    caption: Linear stability of the HSS over 1050 grid mixtures, with Eq. (a6) and with the first-Sonine heat flux
    category: table
    outputs: [table_stability_scan.md, table_stability_scan.tex, data/table_stability_scan.csv, data/table_stability_scan_grid.csv]
    params:
      dim: 2
      mass_ratios: [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0]
      diameter_ratios: [0.2, 0.5, 1.0, 2.0, 5.0]
      x1s: [0.1, 0.3, 0.5, 0.7, 0.9]
      alphas: [0.1, 0.3, 0.5, 0.7, 0.9, 0.99]
      k_max: 5.0
      n_k: 250
      k_small: 2.0
      tol: 1.0e-12

  table_smallk:
    notebook: notebooks/table_smallk.ipynb
    category: table
    caption: Appendix B small-k coefficients versus fits to the eigenvalues of M(k)
    outputs: [table_smallk.md, table_smallk.tex, data/table_smallk.csv]
    params:
      dim: 2
      x1: 0.5
      diameter_ratio: 0.2
      mass_ratio: 0.5
      alpha: 0.5
      k_min: 0.004
      k_max: 0.04
      n_fit: 12
      fit_degree: 5

  precision_report:
    notebook: notebooks/precision_report.ipynb
    category: check
    caption: high-precision checks (HSS roots, derivatives, Sonine closed forms vs quadrature)
    outputs: [precision_report.md, precision_report.tex, data/precision_report.csv]
    params:
      dim: 2
      dps: 40
      alphas: [0.2, 0.5, 0.8, 0.95]
      mixtures:
        fig1a: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 4.0}, alpha: alpha}
        fig1b: {fixed: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}, alpha: alpha}
        fig1c: {fixed: {x1: 0.2, diameter_ratio: 1.0, mass_ratio: 1.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
      n_hss: 60
      n_derivatives: 4
      n_quadrature: 3
      quadrature_dps: 25
      seed: 2024

  # DSMC entries: notebooks that read simulation campaigns (dsmc_campaigns below). `campaigns`
  # lists the campaigns they read; the workflow adds two parameters: `dsmc_set` (ci or
  # reference) and `campaigns` (those campaigns' definitions). Every point of the active set is
  # its own job (results/dsmc/<set>/<campaign>/<point>.json); the committed reference results
  # (figures/data/dsmc/<campaign>/) are inputs of the ci build.
  fig_dsmc_hss:
    notebook: notebooks/fig_dsmc_hss.ipynb
    category: simulation
    caption: DSMC of the HSS (T1/T2 and Delta*) versus the Maxwellian theory
    outputs: [fig_dsmc_hss.pdf, fig_dsmc_hss.png, data/fig_dsmc_hss.csv, data/fig_dsmc_hss_checks.csv]
    campaigns: [hss, hss_same_n]
    params:
      dim: 2
      theory_alpha_min: 0.25
      theory_n_alpha: 76
      transient: {mixture: a, alpha: 0.9}
      results_dir: ../results/dsmc
      reference_dir: ../figures/data/dsmc

  table_dsmc:
    notebook: notebooks/table_dsmc.ipynb
    category: simulation
    caption: DSMC temperature ratio and Delta* of the HSS versus the Maxwellian theory, table
    outputs: [table_dsmc.md, table_dsmc.tex, data/table_dsmc.csv]
    campaigns: [hss, hss_same_n]
    params:
      dim: 2
      alpha: 0.5
      results_dir: ../results/dsmc
      reference_dir: ../figures/data/dsmc

  fig_dsmc_modes:
    notebook: notebooks/fig_dsmc_modes.ipynb
    caption: Hydrodynamic modes of the HSS measured by spatial DSMC versus the linear stability theory (Fig. 2 mixture, monodisperse gas; table of transport coefficients)
    category: simulation
    dims: [2]   # the modes campaigns are d = 2 runs (reference: 52 min); d = 3 not run yet
    outputs: [fig_dsmc_modes.pdf, fig_dsmc_modes.png, fig_dsmc_modes_more.pdf, fig_dsmc_modes_more.png,
              table_dsmc_transport.md, table_dsmc_transport.tex, data/table_dsmc_transport.csv,
              data/fig_dsmc_modes.csv, data/fig_dsmc_modes_checks.csv]
    campaigns: [modes, modes_same_n, modes_checks, modes_unstable, spatial_discretisation, hss]
    params:
      results_dir: ../results/dsmc
      reference_dir: ../figures/data/dsmc

  fig_dsmc_finite_n:
    notebook: notebooks/fig_dsmc_finite_n.ipynb
    category: simulation
    caption: Finite-N bias of the homogeneous DSMC (T1/T2 and Delta* versus 1/N)
    outputs: [fig_dsmc_finite_n.pdf, fig_dsmc_finite_n.png, data/fig_dsmc_finite_n.csv]
    campaigns: [hss_finite_n]
    params:
      results_dir: ../results/dsmc
      reference_dir: ../figures/data/dsmc

  # Segregation by DSMC (docs/dsmc_segregation.md): the zero-flux ratios a = D_p*/D* and
  # b = D_T*/D* measured in gravity (G) and hot/cold-wall (T) columns at points of Figs.
  # figg0, 3, 4 (`panels`: the planes of those figures, their own parameters), the sign of
  # Lambda there (figure) and every number with the checks of the simulation (table);
  # exclusion(s) = the Knudsen layers left out of the fits, in mean free paths; check_point =
  # the point of campaign segregation_checks.
  fig_segregation_dsmc:
    notebook: notebooks/fig_segregation_dsmc.ipynb
    caption: DSMC of zero-flux segregation at points of Figs. figg0, 3, 4 (sign and value of Lambda; D_p*/D*, D_T*/D* against the theory)
    category: simulation
    dims: [2]   # the segregation columns are d = 2 runs (reference: 38 points); d = 3 not run yet
    outputs: [fig_segregation_dsmc.pdf, fig_segregation_dsmc.png, fig_g0_dsmc.pdf, fig_g0_dsmc.png,
              fig3_dsmc.pdf, fig3_dsmc.png, fig4_dsmc.pdf, fig4_dsmc.png, data/fig_segregation_dsmc.csv,
              data/fig_segregation_dsmc_checks.csv, table_dsmc_segregation.md, table_dsmc_segregation.tex,
              data/table_dsmc_segregation.csv]
    campaigns: [segregation, segregation_weak, segregation_checks, segregation_hss, segregation_strip, segregation_ci]
    params:
      dim: 2
      exclusion: 2.0
      exclusions: [1.0, 2.0, 3.0]
      n_grid: 41
      panels: {fig_g0: *fig_g0_params, fig3: *fig3_params, fig4: *fig4_params}
      check_point: {mixture: g0_s2_m4, alpha: 0.5}
      results_dir: ../results/dsmc
      reference_dir: ../figures/data/dsmc

  # The converged Sonine transport against the simulation (issue 17 item 4, docs/findings.md 30):
  # every coefficient of table_dsmc_transport and table_dsmc_segregation against the paper's
  # theory, the order-N Galerkin (N = 1..8) and its converged value, at the Maxwellian and the
  # Sonine HSS (deltamix.dsmc.sonine_comparison). Reads the committed measurements (the outputs of
  # fig_dsmc_modes and fig_segregation_dsmc); mode_systems = the modes campaign's mixtures.
  table_sonine_vs_dsmc:
    notebook: notebooks/table_sonine_vs_dsmc.ipynb
    caption: The converged Sonine transport against the simulation (modes and segregation; each Sonine order, Maxwellian and Sonine HSS; the goal of issue 17)
    category: simulation
    dims: [2]   # the simulated references are d = 2 only
    outputs: [table_sonine_vs_dsmc.md, table_sonine_vs_dsmc.tex, data/table_sonine_vs_dsmc.csv]
    extra_inputs: [figures/data/fig_dsmc_modes.csv, figures/data/table_dsmc_segregation.csv,
                   figures/data/fig_segregation_dsmc.csv]
    params:
      dim: 2
      modes_csv: ../figures/data/fig_dsmc_modes.csv
      segregation_csv: ../figures/data/table_dsmc_segregation.csv
      strip_csv: ../figures/data/fig_segregation_dsmc.csv
      exclusion: 2.0
      mode_systems:
        fig2: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}
        mono: {x1: 0.5, diameter_ratio: 1.0, mass_ratio: 1.0}
        disparate: {x1: 0.5, diameter_ratio: 3.0, mass_ratio: 10.0}
      sonine_path: quadrature

# ------------------------------------------------------------------------ simulation campaigns
# deltamix.dsmc.campaigns: each campaign names its engine, its mixtures (as in the figures) and,
# per parameter set, its points: every mixture at `alphas` (or explicit `points`), one point
# per entry of `sizes` (overrides of `run`). `run` holds the keywords of the engine
# (deltamix.dsmc.simulate_hss). Seeds: seed + 1000 (mixture index) + round(1000 alpha) + 10^6
# (size index). `ci`: run by every build; `reference`: run on a cluster with
# `snakemake --config dsmc_set=reference`, published to figures/data/dsmc/ with the target
# `publish_dsmc_reference` and committed. `resources` per job (threads = n_workers, default 1).
dsmc_campaigns:
  hss:
    engine: homogeneous
    description: HSS of the three Fig. 1 mixtures (T1/T2, Delta*, a2_i) versus alpha
    mixtures: &fig1_mixtures
      a: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 4.0}, alpha: alpha}
      b: {fixed: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}, alpha: alpha}
      c: {fixed: {x1: 0.2, diameter_ratio: 1.0, mass_ratio: 1.0, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
    sets:
      ci:
        alphas: [0.5, 0.7, 0.9]
        run: {dim: 2, n_particles: 1000, n_collisions_per_particle: 200, n_replicas: 16}
        seed: 20260
        resources: {threads: 1, mem_mb: 1000, runtime: 5}
      reference:
        alphas: [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
        run: {dim: 2, n_particles: 10000, n_collisions_per_particle: 1000, n_replicas: 16}
        seed: 20270
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  hss_same_n:
    engine: homogeneous
    description: reference of the CI run at the CI's N (like with like for the consistency check)
    mixtures: *fig1_mixtures
    sets:
      reference:
        alphas: [0.5, 0.7, 0.9]
        run: {dim: 2, n_particles: 1000, n_collisions_per_particle: 200, n_replicas: 256}
        seed: 20280
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  hss_finite_n:
    engine: homogeneous
    description: finite-N bias of T1/T2 and Delta* (N = 500 ... 10^4, equal cost per N)
    mixtures: *fig1_mixtures
    sets:
      ci:
        points: [{mixture: a, alpha: 0.5}, {mixture: b, alpha: 0.7}]
        run: {dim: 2, n_collisions_per_particle: 200}
        sizes: [{n_particles: 500, n_replicas: 64}, {n_particles: 2000, n_replicas: 16}]
        seed: 20290
        resources: {threads: 1, mem_mb: 1000, runtime: 5}
      reference:
        points: [{mixture: a, alpha: 0.5}, {mixture: b, alpha: 0.7}]
        run: {dim: 2, n_collisions_per_particle: 1000}
        sizes: [{n_particles: 500, n_replicas: 512}, {n_particles: 1000, n_replicas: 256},
                {n_particles: 2000, n_replicas: 128}, {n_particles: 4000, n_replicas: 64},
                {n_particles: 10000, n_replicas: 32}]
        seed: 20300
        resources: {threads: 1, mem_mb: 2000, runtime: 60}
  # hydrodynamic modes (issue 9): imposed waves in a periodic box (deltamix.dsmc.spatial.simulate_modes)
  modes:
    engine: modes
    description: hydrodynamic modes s_n(k) and s_perp(k) of the HSS (Fig. 2 mixture, monodisperse gas, a disparate mixture)
    mixtures: &modes_mixtures
      fig2: {fixed: {x1: 0.5, diameter_ratio: 0.2, mass_ratio: 0.5}, alpha: alpha}
      mono: {fixed: {x1: 0.5, diameter_ratio: 1.0, mass_ratio: 1.0}, alpha: alpha}
      disparate: {fixed: {x1: 0.5, diameter_ratio: 3.0, mass_ratio: 10.0}, alpha: alpha}
      unstable: {fixed: {x1: 0.9, diameter_ratio: 2.0, mass_ratio: 0.25}, alpha: alpha}
    sets:
      ci:
        points: [{mixture: fig2, alpha: 0.5}, {mixture: mono, alpha: 0.5}]
        run: {dim: 2, n_particles: 4000, k_min: 0.1, modes: [1, 2, 3], amplitude: 0.1, n_replicas: 4, run_time: 30}
        seed: 30100
        resources: {threads: 1, mem_mb: 1000, runtime: 5}
      reference:
        points: [{mixture: fig2, alpha: 0.5}, {mixture: mono, alpha: 0.5}, {mixture: disparate, alpha: 0.7}]
        run: {dim: 2, n_particles: 20000, k_min: 0.05, modes: [1, 2, 4, 6, 10], amplitude: 0.05, n_replicas: 48, run_time: 100}
        seed: 30200
        resources: {threads: 1, mem_mb: 2000, runtime: 60}
  modes_same_n:
    engine: modes
    description: reference of the CI modes run with its own parameters (like with like), 64 replicas
    mixtures: *modes_mixtures
    sets:
      reference:
        points: [{mixture: fig2, alpha: 0.5}, {mixture: mono, alpha: 0.5}]
        run: {dim: 2, n_particles: 4000, k_min: 0.1, modes: [1, 2, 3], amplitude: 0.1, n_replicas: 64, run_time: 30}
        seed: 30300
        resources: {threads: 1, mem_mb: 1000, runtime: 20}
  modes_checks:
    engine: modes
    description: discretisation (cell width and time step halved) and linearity (amplitude doubled) of the Fig. 2 reference point
    mixtures: *modes_mixtures
    sets:
      reference:
        points: [{mixture: fig2, alpha: 0.5}]
        run: {dim: 2, n_particles: 20000, k_min: 0.05, modes: [1, 2, 4, 6, 10], amplitude: 0.05, n_replicas: 48, run_time: 100}
        sizes: [{tag: halved, cell_fraction: 0.125, dt_fraction: 0.125}, {tag: amplitude0.1, amplitude: 0.1}]
        seed: 30400
        resources: {threads: 1, mem_mb: 2000, runtime: 120}
  modes_unstable:
    engine: modes
    description: the findings-10 mixture predicted to grow at finite k (k = 0.25 ... 1.5)
    mixtures: *modes_mixtures
    sets:
      reference:
        points: [{mixture: unstable, alpha: 0.1}]
        run: {dim: 2, n_particles: 20000, k_min: 0.25, modes: [1, 2, 3, 4, 5, 6], amplitude: 0.05, n_replicas: 32, run_time: 40}
        seed: 30500
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  spatial_discretisation:
    engine: periodic
    description: the spatially resolved HSS of the Fig. 2 mixture against cell width, time step and particles per cell
    mixtures: *modes_mixtures
    sets:
      reference:
        points: [{mixture: fig2, alpha: 0.5}]
        run: {dim: 2, n_particles: 20000, box_length: 125.66370614359172, n_replicas: 16, run_time: 60}
        sizes: [{tag: default}, {tag: halved, cell_fraction: 0.125, dt_fraction: 0.125},
                {tag: halved_2N, cell_fraction: 0.125, dt_fraction: 0.125, n_particles: 40000},
                {tag: dt_halved, dt_fraction: 0.125}, {tag: dx_halved, cell_fraction: 0.125},
                {tag: dx_halved_2N, cell_fraction: 0.125, n_particles: 40000}]
        seed: 30600
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  # Segregation (docs/dsmc_segregation.md): steady columns of the engine `profiles`
  # (deltamix.dsmc.profiles). Every point is run twice, as the two `sizes` (tags): G, a
  # gravity column between specular walls (scale height H = gravity_height l_H, ln p varies,
  # T follows the composition), and T, a column between a hot (bottom) and a cold (top)
  # thermal wall without gravity (ln T varies, p is uniform). Together they give a = D_p*/D*
  # and b = D_T*/D* from the zero-flux condition (3.3) (deltamix.dsmc.zero_flux). Reference
  # only: the CI-sized set is campaign segregation_ci.
  segregation:
    engine: profiles
    description: zero-flux segregation in gravity (G) and temperature (T) columns at the points of Figs. figg0, 3, 4
    mixtures: &segregation_mixtures
      f3_m0.5: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.5, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
      f3_m0.7: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.7, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
      f3_m1.2: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 1.2, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
      f4_m0.6: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 0.6}, alpha: alpha}
      f4_m1.5: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 1.5}, alpha: alpha}
      g0_s2_m4: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 4.0}, alpha: alpha}
      g0_s1.1_m0.5: {fixed: {x1: 0.5, diameter_ratio: 1.1, mass_ratio: 0.5}, alpha: alpha}
      g0_s1.5_m8: {fixed: {x1: 0.5, diameter_ratio: 1.5, mass_ratio: 8.0}, alpha: alpha}
    sets:
      reference:
        points: [{mixture: f3_m0.5, alpha: 0.5}, {mixture: f3_m1.2, alpha: 0.5},
                 {mixture: f3_m0.7, alpha: 0.9}, {mixture: f3_m1.2, alpha: 0.9},
                 {mixture: f4_m0.6, alpha: 0.5}, {mixture: f4_m1.5, alpha: 0.5},
                 {mixture: g0_s2_m4, alpha: 0.5}, {mixture: g0_s1.1_m0.5, alpha: 0.5},
                 {mixture: g0_s1.5_m8, alpha: 0.5}]
        run: {dim: 2, n_replicas: 16, run_time: 2000.0}
        sizes:
          - &segregation_G {tag: G, gravity_height: 10.0, box_length: 10.0, n_particles: 2000, n_bins: 40}
          - &segregation_T {tag: T, walls: [thermal, thermal], wall_temperature_ratios: [1.5, 0.6667],
                            box_length: 6.0, n_particles: 1200, n_bins: 24, run_time: 4000.0}
        seed: 20320
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  # The thin strip of Fig. 3 (docs/findings.md entry 11): for alpha11 > alpha22 the marginal
  # curve of D_p* lies slightly above m1/m2 = 1 (1.049 at alpha11 = 1), so the theory has
  # Lambda > 0 with m1 > m2 there. Two G columns at alpha11 = 1 straddle its edge, m1/m2 = 1.01
  # (inside: a = D_p*/D* = +0.009) and 1.1 (outside: a = -0.012); the sign of a needs no T
  # column (|b kappa| << 1, docs/dsmc_segregation.md Sec. 1), and a is ten times smaller than
  # at the other Fig. 3 points, hence 64 replicas.
  segregation_strip:
    engine: profiles
    description: G columns on both sides of the thin strip of Fig. 3 (alpha11 = 1, m1/m2 = 1.01 and 1.1)
    mixtures: &strip_mixtures
      f3_m1.01: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 1.01, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
      f3_m1.1: {fixed: {x1: 0.5, diameter_ratio: 2.0, mass_ratio: 1.1, alpha22: 0.9}, alpha: alpha11, alpha12_rule: mean}
    sets:
      reference:
        points: [{mixture: f3_m1.01, alpha: 1.0}, {mixture: f3_m1.1, alpha: 1.0}]
        run: {dim: 2, n_replicas: 64, run_time: 2000.0}
        sizes: [*segregation_G]
        seed: 20360
        resources: {threads: 1, mem_mb: 2000, runtime: 60}
  # The same two experiments near the elastic limit (alpha = 0.95), where a temperature
  # gradient reaches further from the walls (the heat mode decays at the rate |B| ~ 1 - alpha):
  # a longer T column.
  segregation_weak:
    engine: profiles
    description: the G and T columns of the Fig. 1(a) mixture at alpha = 0.95 (long thermal layers)
    mixtures: *segregation_mixtures
    sets:
      reference:
        points: [{mixture: g0_s2_m4, alpha: 0.95}]
        run: {dim: 2, n_replicas: 16, run_time: 2000.0}
        sizes:
          - *segregation_G
          - {tag: T, walls: [thermal, thermal], wall_temperature_ratios: [1.5, 0.6667],
             box_length: 12.0, n_particles: 2400, n_bins: 48, run_time: 4000.0}
        seed: 20330
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  # Discretisation, finite-N, Knudsen-number and linearity checks of the segregation runs at
  # the Fig. 1(a) mixture (alpha = 0.5): each variant changes one thing of the G or T run of
  # campaign `segregation` (cell width and time step halved, N doubled at the same box,
  # gravity halved, wall temperatures closer to the HSS).
  segregation_checks:
    engine: profiles
    description: variants of the G and T runs of the Fig. 1(a) mixture at alpha = 0.5
    mixtures: *segregation_mixtures
    sets:
      reference:
        points: [{mixture: g0_s2_m4, alpha: 0.5}]
        run: {dim: 2, n_replicas: 16, run_time: 2000.0}
        sizes:
          - {tag: G_fine, gravity_height: 10.0, box_length: 10.0, n_particles: 2000, n_bins: 40,
             cell_fraction: 0.125, dt_fraction: 0.125}
          - {tag: G_N4000, gravity_height: 10.0, box_length: 10.0, n_particles: 4000, n_bins: 40}
          - {tag: G_H20, gravity_height: 20.0, box_length: 10.0, n_particles: 2000, n_bins: 40}
          - {tag: T_fine, walls: [thermal, thermal], wall_temperature_ratios: [1.5, 0.6667],
             box_length: 6.0, n_particles: 1200, n_bins: 24, run_time: 4000.0,
             cell_fraction: 0.125, dt_fraction: 0.125}
          - {tag: T_N2400, walls: [thermal, thermal], wall_temperature_ratios: [1.5, 0.6667],
             box_length: 6.0, n_particles: 2400, n_bins: 24, run_time: 4000.0}
          - {tag: T_r1.25, walls: [thermal, thermal], wall_temperature_ratios: [1.25, 0.8],
             box_length: 6.0, n_particles: 1200, n_bins: 24, run_time: 4000.0}
        seed: 20340
        resources: {threads: 1, mem_mb: 2000, runtime: 60}
  # The homogeneous steady state of the segregation mixtures (engine homogeneous, as campaign
  # hss): the simulated T1/T2 and Delta* that the Maxwellian theory (n1) misses, to say how much
  # of a deviation of D_p*/D* the HSS error alone explains.
  segregation_hss:
    engine: homogeneous
    description: HSS (T1/T2, Delta*) of the segregation mixtures
    mixtures: *segregation_mixtures
    sets:
      reference:
        points: [{mixture: f3_m0.5, alpha: 0.5}, {mixture: f3_m1.2, alpha: 0.5},
                 {mixture: f3_m0.7, alpha: 0.9}, {mixture: f3_m1.2, alpha: 0.9},
                 {mixture: f4_m0.6, alpha: 0.5}, {mixture: f4_m1.5, alpha: 0.5},
                 {mixture: g0_s2_m4, alpha: 0.5}, {mixture: g0_s1.1_m0.5, alpha: 0.5},
                 {mixture: g0_s1.5_m8, alpha: 0.5}, {mixture: g0_s2_m4, alpha: 0.95}]
        run: {dim: 2, n_particles: 10000, n_collisions_per_particle: 1000, n_replicas: 16}
        seed: 20350
        resources: {threads: 1, mem_mb: 2000, runtime: 30}
  # The CI-sized set of the segregation runs: the G column of one point with the reference's
  # column (same particles, box, gravity, bins, relaxation), 4 replicas and a shorter
  # production (about 2 s, plus 6 s of numba compilation in a fresh clone). Every ci build
  # runs it as its own job, and fig_segregation_dsmc compares it with the committed reference
  # of the same column (like with like, in the check family); tests/test_dsmc_profiles.py
  # makes the same comparison in the test suite.
  segregation_ci:
    engine: profiles
    description: CI-sized G column of point A (run by the test suite against the reference)
    mixtures: *segregation_mixtures
    sets:
      ci:
        points: [{mixture: f3_m0.5, alpha: 0.5}]
        run: {dim: 2, n_replicas: 4, run_time: 300.0}
        sizes: [*segregation_G]
        seed: 20310
        resources: {threads: 1, mem_mb: 1000, runtime: 5}
