# The whole study: `dvc repro` rebuilds exactly what changed; `dvc metrics show`, `dvc plots show` (into
# outputs/dvc_plots, .dvc/config), `dvc exp run -S conf/matrix.yaml:design.k_joint=[stiff]`, `dvc exp show`.
# Metrics files hold the headline numbers; the detail is in the tables.
#
# Shared through DVC (issue 39, README "Sharing results"): dvc.lock is committed, and every output is in DVC's
# cache (the default `cache: true`), so `dvc push` carries a whole study to the remote (.dvc/config: `local`, a
# folder) and a clone's `dvc pull` gets it instead of rerunning it; `dvc status` then says whether the pulled
# results are of the clone's code and config. The runs themselves are cached too, by pipeline/runs/cache.py under
# outputs/cache (that cache is not pushed: see the README on sharing it). The exceptions are identify's outputs,
# checked into git (frozen, cache: false).
# A lock's hash means "made from these inputs" only if an output's bytes depend on its inputs alone: no output
# holds a date, a host, a commit or its uncommitted-changes flag, an elapsed time or a count of cache hits. Those
# go to the terminal and to an untracked run log, outputs/.runlog/<stage>.json (pipeline/frame/runlog.py); the
# report's provenance gives the digest of its code and config instead (pipeline/frame/digest.py), its PDF is
# written in ReportLab's invariant mode (no creation date, no random id), its SVG with a fixed id salt.
# Machine-dependent outputs: on one machine and one installed environment, none (tests/test_dvc_share.py: the
# matrix and its analysis recomputed on an empty result cache give the pulled bytes; every stage rebuilt with
# `dvc repro -f -s` gave its locked bytes, 2026-12-25; CI rebuilds the report). Across machines every output may
# be: numba compiles the step for the host's CPU (its vector and fused multiply-add instructions round differently
# in the last bits, which a sled run's integration carries on), and the PNG figures are rasterised by the
# installed matplotlib and FreeType. So a result pulled from another machine stands as that machine made it; `dvc status`
# on the puller's side still checks it against the inputs, which is what a shared lock promises.
# Not outputs: the ISO-MME sets of single runs (outputs/runs/<time>/isomme, pipeline.simulate) carry the run's
# timestamp, as ISO-MME asks; no stage here writes or tracks them.
vars:
  - conf/correlate_tests.yaml   # the sled tests the correlate stage rates (empty by default)
stages:
  sled_inputs:
    # The sled model's code and config, read by every stage that runs sled simulations: listed once here; the
    # stages depend on their digest (pipeline/inputs.py: dvc.yaml cannot splice one list into several stages).
    cmd: python -m pipeline.inputs sled_inputs outputs/sled_inputs.json
    deps:
      - pipeline/inputs.py
      - pipeline/frame/digest.py
      - models
      - conf/config.yaml
      - conf/occupant
      - conf/neck
      - conf/seatback
      - conf/headrest
      - conf/pulse/study_15kmh.yaml
      - conf/k_joint
      - conf/d_x
      - conf/k_lower
      - conf/k_upper
      - conf/identified
    outs:
      - outputs/sled_inputs.json

  identify:
    # Inputs the study does not publish, fitted on one half fraction of its matrix and tested on the other
    # (pipeline/identify.py). Frozen: `dvc repro` keeps the checked-in conf/identified/study.yaml, the stage's
    # output. To fit again: dvc unfreeze identify && dvc repro identify && dvc freeze identify
    cmd: python -m pipeline.identify write=true
    frozen: true
    deps:
      - pipeline/identify.py
      - pipeline/runs
      - hydra_plugins                  # the cells sweeper: the sweeps' chunk jobs
      - pipeline/study
      - models
      - conf/config.yaml
      - conf/occupant
      - conf/neck
      - conf/seatback
      - conf/headrest
      - conf/pulse/study_15kmh.yaml
      - conf/k_joint
      - conf/d_x
      - conf/k_lower
      - conf/k_upper
      - conf/matrix.yaml
      - reference/paper_table1.csv
    params:
      - conf/identify.yaml:
          - fit
          - parameters
          - objective
          - search
    outs:  # checked in: the values every run composes and their record (the report reads it)
      - conf/identified/study.yaml:
          cache: false
          persist: true
      - conf/identified/study.json:
          cache: false
          persist: true

  validate_neck:
    cmd: python -m pipeline.validate_neck
    deps:
      - pipeline/document/glossary.py
      - pipeline/document/neck_figures.py
      - pipeline/document/study_figures.py   # its figures drawn for print, in the reader's names
      - pipeline/study/design.py
      - pipeline/validate_neck.py
      - pipeline/runs                  # the mini-sled's runs go through the result cache
      - outputs/sled_inputs.json       # the sled model's code and config (stage sled_inputs)
    params:
      - conf/validate_neck.yaml:
          - variants
          - rig
          - mertz
          - tarriere
          - hybrid3_certification
          - minisled
    outs:
      - outputs/validation/neck/table.csv
      - outputs/validation/neck/details.json
      - outputs/validation/neck/minisled.csv
    metrics:
      - outputs/validation/neck/metrics.json
    plots:
      - outputs/validation/neck/mertz.png
      - outputs/validation/neck/tarriere.png
      - outputs/validation/neck/pendulum.png
      - outputs/validation/neck/minisled.png
      - outputs/validation/neck/minisled_separation.png

  validate_sled:
    cmd: python -m pipeline.validate_sled
    deps:
      - pipeline/document/glossary.py
      - pipeline/document/study_figures.py   # its figures drawn for print, in the reader's names
      - pipeline/study/design.py
      - pipeline/validate_sled.py
      - pipeline/runs
      - pipeline/study/iso18571.py   # the ISO/TS 18571 rating of one seatback model against the other
      - outputs/sled_inputs.json
    params:
      - conf/validate_sled.yaml:
          - models
          - severities_kmh
          - fixed
          - rigs
    outs:
      - outputs/validation/sled/components.csv
      - outputs/validation/sled/sled_comparison.csv
    metrics:
      - outputs/validation/sled/metrics.json
    plots:
      - outputs/validation/sled/components.png
      - outputs/validation/sled/sled_15kmh.png
      - outputs/validation/sled/sled_10kmh.png

  matrix:
    cmd: python -m pipeline.matrix
    deps:
      - pipeline/matrix.py
      - pipeline/runs
      - hydra_plugins                  # the cells sweeper: the sweeps' chunk jobs
      - pipeline/study
      - pipeline/simulate.py
      - outputs/sled_inputs.json       # the sled model's code and config (stage sled_inputs)
      - reference/paper_table1.csv
    params:
      - conf/matrix.yaml:
          - design
          - fixed
          - extra
          - launcher
          - out_of_reach
    outs:
      - outputs/matrix/table1.csv
      - outputs/matrix/comparison.csv
      - outputs/matrix/main_effects.csv
      - outputs/matrix/histories.csv   # a few channels of every cell at 1 ms, for the report
      - outputs/matrix/out_of_reach.csv  # the same cells with the headrest out of the head's reach
      - outputs/matrix/neck_histories.csv   # head-torso angle and neck loads of every cell at 1 ms
      - outputs/matrix/poses.json   # every cell's geometry at three instants, for the report's side view
    metrics:
      - outputs/matrix/metrics.json
    plots:
      - outputs/matrix/comparison.png

  anova:
    cmd: python -m pipeline.anova matrix=outputs/matrix/table1.csv output_dir=outputs/anova
    deps:
      - pipeline/anova.py
      - pipeline/study
      - pipeline/runs/cells.py   # the design's cells (study.design)
      - conf/anova.yaml
      - outputs/matrix/table1.csv
    outs:
      - outputs/anova/effects.csv
      - outputs/anova/significance.csv
      - outputs/anova/anova_tables.csv
    metrics:
      - outputs/anova/metrics.json
    plots:
      - outputs/anova/main_effects.png
      - outputs/anova/interactions.png

  trends:
    # How far the matrix's design trends depend on the inputs the study does not publish (pipeline/trends.py):
    # a Latin hypercube over them within their argued bounds, the sixteen cells at every point through the result
    # cache (32 points: 512 sled runs, about four minutes on two cores); nothing is fitted.
    cmd: python -m pipeline.trends
    deps:
      - pipeline/document/glossary.py
      - pipeline/document/study_figures.py   # its figure drawn for print, in the reader's names
      - pipeline/trends.py
      - pipeline/study
      - pipeline/runs
      - hydra_plugins                  # the cells sweeper: the sweeps' chunk jobs
      - outputs/sled_inputs.json       # the sled model's code and config (stage sled_inputs)
      - outputs/matrix/table1.csv      # the model's matrix at its configured values
      - reference/paper_table1.csv
      - conf/matrix.yaml
    params:
      - conf/identify.yaml:
          - parameters
      - conf/trends.yaml:
          - parameters_from
          - more
          - points
          - seed
          - robust
    outs:
      - outputs/trends/samples.csv
      - outputs/trends/effects.csv
      - outputs/trends/drivers.csv
      - outputs/trends/details.json
    metrics:
      - outputs/trends/metrics.json
    plots:
      - outputs/trends/trends.png

  sensitivity:
    # Morris screening of six seat and pulse parameters over their ranges (conf/sensitivity.yaml, conf/space),
    # every point a sled run through the result cache; the surface's optimum checked by a sled run. About two
    # minutes on two cores; a Sobol study: `dvc exp run sensitivity -S conf/sensitivity.yaml:method.name=sobol
    # -S conf/sensitivity.yaml:method.n=512` (see the README for its time).
    cmd: python -m pipeline.sensitivity optimise=true
    deps:
      - pipeline/document/gsa_figures.py     # its figures
      - pipeline/document/glossary.py
      - pipeline/document/study_figures.py   # its figures drawn for print, in the reader's names
      - pipeline/sensitivity.py
      - pipeline/study
      - pipeline/runs
      - hydra_plugins                  # the cells sweeper: the sweeps' chunk jobs
      - outputs/sled_inputs.json       # the sled model's code and config (stage sled_inputs)
      - conf/space
      - conf/ratings
      - conf/matrix.yaml
    params:
      - conf/sensitivity.yaml:
          - method
          - base          # (not `extra`: the matrix's params have that name, dvc exp show would rename both)
          - hold
          - outputs
          - ratings
          - surface
          - maps
          - objective
          - indicators
          - compare
    outs:
      - outputs/sensitivity/samples.csv
      - outputs/sensitivity/details.json
      - outputs/sensitivity/indices.csv
      - outputs/sensitivity/rankings.csv
      - outputs/sensitivity/surface.csv
      - outputs/sensitivity/optimum.csv
      - outputs/sensitivity/breakdown.csv
      - outputs/sensitivity/maps
    metrics:
      - outputs/sensitivity/metrics.json
    plots:
      - outputs/sensitivity/indices.png
      - outputs/sensitivity/surface.png

  correlate:
    # The model against the sled tests a team lists in conf/correlate_tests.yaml (name -> ISO-MME test set), one
    # stage each (DVC's foreach): empty by default, so the study's main job runs none, and a test added to the list
    # runs alone, as its own stage, when its data or the model change. The shipped synthetic twin is not listed: it
    # is no physical test, and the study's report should not rate the model against itself.
    foreach: ${correlate_tests}
    do:
      cmd: python -m pipeline.correlate test=${item} output_dir=outputs/correlate/${key}
      deps:
        - pipeline/correlate.py
        - pipeline/study/correlation.py
        - pipeline/study/iso18571.py
        - pipeline/runs
        - outputs/sled_inputs.json
        - conf/correlate.yaml
        - ${item}
      outs:
        - outputs/correlate/${key}/ratings.csv
        - outputs/correlate/${key}/overlay.png
        - outputs/correlate/${key}/overlay.svg
      metrics:
        - outputs/correlate/${key}/metrics.json

  report:
    # It also reads outputs/correlate/<test> of every test conf/correlate_tests.yaml lists (a section and a first-page
    # line): that list is a dependency, so adding or removing a test reruns the report; a test's own outputs are not
    # (with none listed the folder does not exist, and DVC refuses a missing dependency).
    cmd: python -m pipeline.report
    deps:
      - conf/correlate_tests.yaml
      - pipeline/report.py
      - pipeline/frame/digest.py        # the provenance's digest of the report's code and config
      - pipeline/sections               # one module per section (ORDER, the assembler)
      - pipeline/study
      - pipeline/runs/cells.py   # the design's cells (study.design)
      - pipeline/document
      - conf
      - outputs/validation/neck/table.csv
      - outputs/validation/neck/details.json
      - outputs/validation/neck/metrics.json
      - outputs/validation/neck/mertz.png
      - outputs/validation/neck/tarriere.png
      - outputs/validation/neck/pendulum.png
      - outputs/validation/neck/minisled.png
      - outputs/validation/neck/minisled_separation.png
      - outputs/validation/sled/components.csv
      - outputs/validation/sled/sled_comparison.csv
      - outputs/validation/sled/components.png
      - outputs/validation/sled/sled_15kmh.png
      - outputs/validation/sled/sled_10kmh.png
      - outputs/matrix/table1.csv
      - outputs/matrix/histories.csv
      - outputs/matrix/out_of_reach.csv
      - outputs/matrix/poses.json
      - outputs/matrix/neck_histories.csv
      - outputs/anova/effects.csv
      - outputs/anova/significance.csv
      - reference/paper_table1.csv
      - reference/paper_table2.csv
      - outputs/sensitivity/metrics.json
      - outputs/sensitivity/details.json    # the comparison of the optima (compare), which metrics.json does not hold
      - outputs/sensitivity/breakdown.csv
      - outputs/trends/details.json
      - outputs/trends/trends.png
    params:
      - conf/report.yaml:
          - matrix_overrides
          - rating_severity
          - vector_stage_figures
    outs:
      - outputs/report/report.html
      - outputs/report/report.pdf
