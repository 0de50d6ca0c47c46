# @package hydra.help
app_name: pipeline.trends
header: |
  python -m pipeline.trends [points=N] [seed=S] [more.<input>.bounds=[lo,hi]]

  How far the design trends depend on the inputs the study does not publish: a Latin hypercube (SALib) over
  those inputs within their argued bounds (conf/identify.yaml's parameters and conf/trends.yaml's `more`), the
  study's sixteen cells at every point (through the result cache and the matrix's launcher), and for each of
  the twenty main effects its spread, the share of points with the study's sign and with the model's (the
  matrix's table1.csv), and the input that decides it most (Spearman). Nothing is fitted. Writes samples.csv,
  effects.csv, drivers.csv, details.json, metrics.json and trends.png into output_dir.
footer: |
  Example: python -m pipeline.trends points=64 seed=2     (16 x points sled runs; about 5 s a point on 2 cores)
  Hydra's flags: --hydra-help.
template: |
  ${hydra.help.header}
  == Options (conf/trends.yaml) ==
    parameters_from=identify      the identification's parameters and bounds; "" for only `more`
    more.<input>.bounds=[lo,hi]   a further input's bounds (keys, log, unit, reason alongside); ~more.<input> drops it
    points=32  seed=1             the Latin hypercube
    robust=0.9                    the share of the points at which an effect's sign must hold to be robust
    model_table=outputs/matrix/table1.csv   the model's matrix at its configured values
    extra=[override,...]          more overrides of every cell, after the matrix's
    output_dir=outputs/trends     reference=PATH (the study's tables)

  ${hydra.help.footer}
