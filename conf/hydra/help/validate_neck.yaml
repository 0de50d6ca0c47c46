# @package hydra.help
app_name: pipeline.validate_neck
header: |
  python -m pipeline.validate_neck [key=value ...]

  Neck validation: for every neck variant (rid3, biofidelic, hybrid3) the Mertz rig at 3.2 g and 5 g (against
  an APPROXIMATE reconstruction of the Mertz corridor, not published points), the Tarriere volunteers' rig and
  the Hybrid III (Part 572.33) pendulum in extension and flexion; then the mini-sled headrest-sensitivity tests
  of the study's Figures 1-2. Writes table.csv/table.md (pass/fail with the margin), metrics.json (headline
  numbers), details.json, minisled.csv and the figures into output_dir.
footer: |
  Example: python -m pipeline.validate_neck variants=[rid3] minisled.necks=[]
  The whole configuration: python -m pipeline.validate_neck --cfg job.  Hydra's flags: --hydra-help.
template: |
  ${hydra.help.header}
  == Main options (conf/validate_neck.yaml) ==
    variants=[rid3,biofidelic,hybrid3]   neck options to validate
    calibrate=false       true: rerun the biofidelic calibration first (rewrites conf/neck/biofidelic.yaml)
    tune_hybrid3=false    true: rerun the Hybrid III neck tuning (rewrites conf/neck/hybrid3.yaml if it passes)
    rig.dt, rig.settle_time          the rigs' step and settling
    minisled.necks=[hybrid3,rid3] minisled.modes=[production,locked,rigid] minisled.duration=0.25
    n_jobs=-1                 joblib workers for the mini-sled's sled runs (-1: every core)
    output_dir=outputs/validation/neck

  ${hydra.help.footer}
