# Seatback component tests and sled validation (the study's second phase), for both seatback models.
defaults:
  - validate_sled_schema                 # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/validate_sled/ (conf/hydra/output/stage.yaml)
  - override hydra/help: validate_sled
  - _self_
models: [global, advanced]      # seatback options compared
severities_kmh: [15.0, 10.0]    # sled runs: the study's 15 km/h pulse and the same shape at a lower severity
fixed: []                       # overrides of every sled run and rig (e.g. ["neck=rid3"])
rigs:
  max_load: 4000.0              # N, seatback part rigs push until the configured law carries this
  speed: 0.02                   # m/s impactor (quasi-static: the parts' inertia and damping stay small)
  dt: 2.5e-4                    # s
n_jobs: -1                      # joblib workers for the rigs and the sled runs (-1: every core)
output_dir: outputs/validation/sled
