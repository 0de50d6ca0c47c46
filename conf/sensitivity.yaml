# Global sensitivity of the neck criteria over the seat's parameter ranges (pipeline/sensitivity.py): every
# sample point is a sled run through the matrix's result cache and launcher; indices, a response surface with
# its cross-validated error, design maps against the rating limits and, with optimise=true, the surface's
# optimum checked by a sled run.
defaults:
  - sensitivity_schema      # its keys' types (pipeline/frame/configs.py); the values are here
  - space: seat                    # the parameters: conf/space/seat.yaml (space=study: the study's four factors)
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/sensitivity/
  - override hydra/help: sensitivity
  - _self_
evaluator: sled      # sled: every point a sled run; function: the Python function `function` (a test function)
function: ""         # evaluator=function: module:name of Y = f(X), e.g. SALib.test_functions.Ishigami:evaluate
# The parameters and their ranges: a config group, conf/space/ (seat: six seat and pulse parameters over the
# ranges of seats in use; study: the study's four factors over its two levels). A parameter's range:
# parameters.<name>.bounds=[lo,hi].
hold:                # parameters the optimum holds (not design choices of the seat): name -> value
  delta_v: 15.0      # the study's pulse
method:
  name: morris       # morris (screening: mu*, sigma) or sobol (Saltelli's sample: S1, ST, S2)
  n: 8               # Morris trajectories (n (d + 1) runs) or Sobol's base sample N (N (2d + 2) runs, a power of 2)
  levels: 4          # Morris grid levels (even)
  second_order: true # sobol: second-order indices too
  seed: 1            # the sample's seed: the samples of one seed nest, so a larger n reuses the runs it has
  bootstrap: 1000    # bootstrap resamples of the confidence intervals
  confidence: 0.95   # confidence level of the intervals
# The study's discrete factors that no parameter varies are taken from this cell (a parameter's keys override
# its values: with the defaults above only the k_lower curve's shape, soft, is taken from it).
base: [k_joint=soft, d_x=near, k_lower=soft, k_upper=soft]
matrix: matrix       # the matrix config whose fixed (and extra) overrides, launcher and n_jobs the runs use
extra: []            # more overrides for every run, after the matrix's and base (e.g. extra=['cache.dir=/scratch/c'])
launcher: ""         # hydra/launcher of the sweep; empty: the matrix's (joblib on every core); slurm for a cluster
n_jobs: null         # joblib workers; null: the matrix's
# The outputs whose indices and surfaces are computed (the surfaces are fitted for the rating's criteria too).
outputs: [head_angle, my_inf, fx_inf, my_sup, fx_sup, nic, nkm, rebound_velocity, t1_ax_max,
          headrest_contact_start, headrest_contact_end]
ratings:
  file: ""           # empty: conf/ratings/euroncap.yaml
  severity: medium
  limit: capping     # which limit each criterion must stay under: capping, lpl or hpl (a criterion without a
                     # sliding scale is held to its capping limit)
  criteria: all      # all, or a list of the rating's criteria names
surface:
  kind: gp           # gp (Gaussian process, scikit-learn) or poly (polynomial of `degree`, least squares)
  degree: 2
  folds: 5           # k-fold cross-validation of every output's surface
  max_samples: 300   # a surface is fitted on at most this many points (a random subset of a larger sample:
                     # a Gaussian process costs about n^3; 300 points fit 19 outputs in under a minute)
  seed: 0
maps:
  pairs: []          # [[a, b], ...] parameter pairs; empty: the pairs of the three most influential parameters
  grid: 40           # points per axis
  at: {}             # values of the parameters a map holds (name: value); the others at the optimum
                     # (optimise=true) or at the centre of their range
optimise: false      # true: the surface's optimum within the bounds, subject to the limits, checked by a sled run
objective: rating    # rating (maximise the rating's points), indicators (minimise the indicators' sum below) or an
                     # output to minimise (e.g. nic, my_inf)
# objective=indicators minimises the sum over these outputs of each one over its mean over the samples (each
# indicator weighs by its size relative to its mean, so none counts more for its unit): the study's five indicators
indicators: [head_angle, my_inf, fx_inf, my_sup, fx_sup]
compare:             # optimise=true: the rating's criteria are not the study's indicators, so the two objectives
                     # may want different seats. Each objective here is optimised too, on the same surfaces, and
                     # checked by a sled run; every optimum's run (the first one's alone with both lists empty) is
                     # rated criterion by criterion (breakdown.csv)
  objectives: [indicators]
  swap: [upper_frame]  # and the first optimum run with each of these parameters at each compared optimum's value
                       # and at the end of its range farther from the optimum (one sled run each): the criteria
                       # that one parameter moves, the others held (a name that is not a parameter of the space
                       # is not swapped, as `hold`)
  across:              # and, at each value of this parameter, the first optimum with each swapped parameter at the
                       # optimum's value and at the far end (two sled runs a value): whether the swapped
                       # parameter's effect on the indicators turns with this one (empty, or a name that is not
                       # a parameter of the space: none). The matrix's headrest distances are 5 and 10 cm, the
                       # optimum's at its bound, 0.5 cm
    parameter: headrest_distance
    values: [0.005, 0.02, 0.035, 0.05, 0.10]
output_dir: outputs/sensitivity
