# The model against a physical sled test (pipeline/correlate.py): an ISO-MME test set read, its channels mapped onto
# the model's, the model run with the test's own pulse and the seat's configuration, every mapped channel rated by
# ISO/TS 18571 (objective_rating_metrics). Relative paths are relative to the current working directory.
defaults:
  - correlate_schema                 # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/correlate/
  - override hydra/help: correlate
  - _self_
test: ""              # the ISO-MME test set: a folder holding its .mme file, or a .zip archive of one
seat: ""              # the seat's overrides (YAML, a list `overrides`); empty: seat.yaml beside the test set
extra: []             # more overrides of the model's run, after the seat's (e.g. ['solver.dt=2.5e-5'])
# model channel (models/channels.py) -> the test's ISO-MME channel code; null: the catalogue's own code. Codes match
# on their first 15 characters (the 16th is the lab's filter class); a divergent direction (1/2/3 against X/Y/Z)
# flips the sign; the unit converts to the catalogue's.
channels:
  head_ax: null
  t1_ax: null
  oc_fx: null
  oc_my: null
  c7t1_fx: null
  c7t1_my: null
  head_angle: null
  recliner_rot: null
sled: sled_ax         # the channel whose test signal is the pulse (checked as every pulse file is)
time_zero: 0.0        # s: the test time that is the model's pulse start (0: the test's own time zero, T0)
unclassed_cfc: 180    # CFC of a channel the catalogue gives no filter class (angles, rotations), for both signals
end_fraction: 0.03    # the interval of evaluation ends where the test signal last stands at this share of its peak
output_dir: outputs/correlate
