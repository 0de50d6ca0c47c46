# @package hydra.help
app_name: pipeline.matrix
header: |
  python -m pipeline.matrix [key=value ...]

  The study's factorial matrix (its Table 1): every cell of the design (factor -> levels, the full product,
  the last factor varying fastest) runs as one Hydra multirun of pipeline.simulate through the result cache,
  with progress on stderr. Writes table1.csv (the columns of the study's Table 1, then every indicator),
  comparison.csv, main_effects.csv, comparison.png and metrics.json into output_dir; failed cells go to
  failed.csv by their overrides. The same cells then run once more with the headrest out of the head's
  reach (out_of_reach.csv: what the factors do through the torso alone). Cells already in the cache are not
  run again, so an interrupted matrix resumes with its missing cells.
footer: |
  Examples:
    python -m pipeline.matrix design.k_joint=[stiff] design.d_x=[near,far]
    python -m pipeline.matrix +design.pulse.scale=[0.8,1.0]          # a fifth factor: a config key's values
    python -m pipeline.matrix "extra=['cache.dir=/scratch/cache','solver.duration=0.1']"  launcher=submitit_local
  The whole configuration: python -m pipeline.matrix --cfg job.  Hydra's flags: --hydra-help.
template: |
  ${hydra.help.header}
  == Options (conf/matrix.yaml) ==
    design.<factor>=[level,...]   a factor's levels: an option of a config group (k_joint, d_x, k_lower,
                                  k_upper, neck, seatback, headrest, pulse) or a value of a config key
                                  (e.g. pulse.scale)
    fixed=[override,...]          the matrix's own overrides of every cell (seatback and neck choice)
    extra=[override,...]          more overrides of every cell, after fixed (quote the list: "extra=['k=v']")
    out_of_reach=0.3              m behind the head for the cells without the headrest (null: not run)
    launcher=joblib               hydra/launcher of the sweep: basic, joblib, submitit_local, submitit_slurm, slurm
    n_jobs=-1                     joblib workers (-1: every core)
    chunk_size=null               cells a sweep job runs in one process (null: from the cells and workers)
    output_dir=outputs/matrix     reference=PATH (the study's Table 1 CSV)   figures=false (per-cell figures)

  == Current values ==
  $CONFIG
  ${hydra.help.footer}
