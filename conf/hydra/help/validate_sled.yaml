# @package hydra.help
app_name: pipeline.validate_sled
header: |
  python -m pipeline.validate_sled [key=value ...]

  Seatback validation: the quasi-static component rigs (upper and lower seatback, recliner, headrest support
  and foam: the simulated response against the configured curve) for both seatback models, and sled runs of
  both models at each severity (time histories overlaid, differences in peak and timing). Writes
  components.csv, components.png, sled_<v>kmh.png, sled_comparison.csv and metrics.json into output_dir.
footer: |
  Example: python -m pipeline.validate_sled severities_kmh=[15] "fixed=['neck=biofidelic']"
  Hydra's flags: --hydra-help.
template: |
  ${hydra.help.header}
  == Options (conf/validate_sled.yaml) ==
    models=[global,advanced]      seatback options compared
    severities_kmh=[15.0,10.0]    velocity changes of the sled runs (the study's pulse shape)
    fixed=[override,...]          overrides of every rig and sled run (e.g. "fixed=['neck=biofidelic']")
    rigs.max_load=4000 rigs.speed=0.02 rigs.dt=2.5e-4
    n_jobs=-1                     joblib workers for the rigs and sled runs (-1: every core)
    output_dir=outputs/validation/sled

  ${hydra.help.footer}
