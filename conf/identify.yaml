# Identification of inputs the study does not publish (pipeline/identify.py): a few bounded parameters fitted on
# one half fraction of the study's 2^4 matrix, the other half predicted without being seen. The study's stated
# values (yields 700 / 1700 N m, 5 / 10 cm, 87.5 / 350 N/cm, the RID geometry) are never fitted.
defaults:
  - identify_schema         # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/identify/
  - override hydra/help: identify
  - _self_
target: study        # study: fit to the study's Table 1 on one half of its matrix; test: fit to ISO-MME tests (`test`)
fit: even            # the half the fit sees: even (tests 1 4 6 7 10 11 13 16, an even number of high levels) or odd
# Each parameter: the config keys it sets (one value for all), its bounds, whether it is searched on a log scale,
# and why those bounds. Start: the value the YAML holds without identification (identified=none).
parameters:
  frame_depth:
    keys: [seatback.upper.frame_depth, seatback.lower.frame_depth]
    bounds: [0.01, 0.06]
    log: false
    unit: m
    reason: foam and wire suspension in front of a seatback frame are 2 to 8 cm thick, less what the seated
      occupant already presses
  seat_foam:
    keys: [seatback.upper.foam.scale, seatback.lower.foam.scale]
    bounds: [0.5, 2.0]
    log: true
    unit: "-"
    reason: the seatback foam curves (Figure 12 a, b) are not published; half to twice the assumed level spans
      soft to firm seatback pads
  foam_loss:
    keys: [seatback.upper.foam_loss, seatback.lower.foam_loss, seatback.cushion.contact.loss,
           headrest.contact.loss]
    bounds: [0.2, 0.8]
    log: false
    unit: "-"
    reason: polyurethane foam loses 20 % (high-resilience, quasi-static) to 80 % (impact rates) of the energy it
      takes
  k_lower:
    keys: [design.k_lower.curve.scale]
    bounds: [0.25, 2.0]
    log: true
    unit: "-"
    reason: the study's K-lower curves (Figure 15) are not published; the level of both assumed curves (their
      ratio kept) from a quarter to twice, lower frames of 250 to 8000 N/cm at first (the curves start at 1000
      and 4000 N/cm; a tubular lower cross member of 25 mm bends at some 8000 N/cm)
  headrest_foam:
    keys: [headrest.foam.scale]
    bounds: [0.5, 3.0]
    log: true
    unit: "-"
    reason: the headrest foam curve (Figure 12 e) is not published; soft comfort foam to a firm pad over its
      core
  headrest_support:
    keys: [headrest.support_stiffness]
    bounds: [2.0e4, 2.0e5]
    log: true
    unit: N/m
    reason: production headrest posts and their seatback mounting deflect 20 to 200 N/mm (the curve of Figure
      12 d is not published)
  recliner_stiffness:
    keys: [seatback.recliner_stiffness]
    bounds: [3.0e3, 3.0e4]
    log: true
    unit: N m/rad
    reason: recliner and seatback frame rotate elastically 1.3 to 13 deg before the 700 N m yield (Figure 14
      gives the yield only)
  frame_unloading:
    keys: [seatback.upper.frame_unloading, seatback.lower.frame_unloading]
    bounds: [1.0, 10.0]
    log: true
    unit: "-"
    reason: a seatback frame unloads at least as steeply as it loads (1, no set beyond the curve's own) and up
      to ten times as steeply (a frame that bent plastically keeps most of its deflection)
# Not identified, on purpose: the pulse duration (it would apply to every pulse, the consumer-test ones too, and
# the objective barely depends on it), and the recliner pivot's height. Raised to 5 cm above the H-point it keeps the soft
# recliner from yielding at all, which removes the K-joint effect (whose sign this model does not reproduce:
# README, "The design trends") instead of reproducing it; a fit should not switch a design factor off.
objective:           # J = cells * mean ((y - y_study) / s)^2 + effects * mean ((e - e_study) / s)^2 over the fit half:
  cells: 1.0         # y the five criteria of each cell, e the main effects estimated from the half, s the spread
  effects: 1.0       # (standard deviation) of each criterion over the half's cells of the study
search:
  initial: 32        # scrambled Sobol points in the bounds (scipy.stats.qmc), run as one sweep, and the start
  local: 48          # Nelder-Mead evaluations from the best of them (scipy.optimize, in the unit box)
  seed: 1
write: false         # true: write conf/identified/study.yaml when the fit improves on the start and the component
                     # rigs still pass
rig_tolerance: 0.05  # relative error a component rig may show against its configured curve for the write
rigs:                # the write check's component rigs: validate_sled's (conf/validate_sled.yaml, rigs), but where
  max_load: null     # a value is given here (a short test: rigs.max_load=1000 rigs.speed=0.05)
  speed: null
  dt: null
write_to: conf/identified/study.yaml   # where write=true puts the values fitted to the study (relative to the
                                       # repository); a seat fitted to a test goes to identified.yaml beside it
matrix: matrix       # the matrix config whose fixed (and extra) overrides, launcher and n_jobs the cells use
extra: []            # more overrides for every cell, after the matrix's (e.g. extra=['cache.dir=/scratch/c'])
output_dir: outputs/identify
reference: ""        # the study's tables; empty: reference/
# target=test (pipeline/study/seat_fit.py): the parameters of `parameters` named in test_parameters fitted to
# maximise the ISO/TS 18571 rating over the fit channels of the test sets `test` (read as pipeline.correlate reads
# them: its config `correlate`, the seat of seat.yaml beside each test set); the held-out channels and test sets are
# rated at the start and at the fitted values, never fitted. write=true puts the seat (its overrides and the fitted
# values) into identified.yaml beside the first test set, never into conf/identified/.
test: []                   # the test sets the fit sees: one path or a list (e.g. two severities)
held_out_test: []          # test sets rated, never fitted (e.g. another severity)
correlate: correlate       # the correlate config that maps the tests' channels
fit_channels: [head_ax, oc_my, recliner_rot]
held_out_channels: [t1_ax, c7t1_fx, c7t1_my, head_angle]
channel_weights: {}        # fit channel -> weight in the mean rating (default 1)
test_parameters: [recliner_stiffness, headrest_support]
sensitivity:               # before the search: each parameter moved by `step` of its box, one at a time; one whose
  step: 0.25               # fit channels' mean rating against the start run stays above 1 - min_effect is not
  min_effect: 0.005        # fitted (the fit channels cannot see it)
test_search:               # Sobol points and the start as one step, then Nelder-Mead (as `search`)
  initial: 8
  local: 24
  seed: 1
n_jobs: -1                 # joblib workers for a step's runs (target=test)
