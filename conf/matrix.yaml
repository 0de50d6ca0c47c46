# The study's simulation matrix (its Table 1) as data: each factor lists its levels, each level an option of
# the factor's config group (k_joint=soft ...) or a value of a config key (pulse.scale: [0.8, 1.0] adds a fifth
# factor). Cells are the full product, numbered with the last factor varying fastest, as in the study.
defaults:
  - matrix_schema           # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/matrix/ (conf/hydra/output/stage.yaml)
  - override hydra/help: matrix
  - _self_
design:
  k_joint: [soft, stiff]
  d_x: [near, far]
  k_lower: [soft, stiff]
  k_upper: [soft, stiff]
# Overrides applied to every cell. The study's matrix used the advanced global seatback (by inference: its
# factors are frame stiffnesses, which only the advanced model separates from the foam) and its neck model, the
# RID-based biofidelic neck ("the influences ... were analysed with this model").
fixed: [seatback=advanced, neck=biofidelic]
# The same cells once more with the headrest this far behind the head (m; at most the 0.3 m design.d_x.distance
# accepts), where the head never reaches it: what the design factors do through the torso alone, beside what they
# do with the headrest (out_of_reach.csv; the report takes the seatback joint's effect apart with it). null: not run.
out_of_reach: 0.30
extra: []             # more overrides for every cell, after `fixed` (e.g. extra=['cache.dir=/scratch/c'])
launcher: joblib      # hydra/launcher of the sweep: joblib, submitit_local, slurm (conf/hydra/launcher), basic
n_jobs: -1            # joblib launcher workers (-1: every core)
chunk_size: null      # cells a sweep job runs in one process (null: from the number of cells and the workers;
                      # 1: one job a cell)
output_dir: outputs/matrix
reference: ""         # the study's Table 1 CSV; empty: reference/paper_table1.csv
figures: false        # per-cell summary.png and kinematics.png (slow: off for the matrix)
