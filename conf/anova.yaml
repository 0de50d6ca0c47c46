# Variance analysis of the 2^4 design matrix: `python -m pipeline.anova matrix=PATH output_dir=DIR`.
# Relative paths are relative to the current working directory (hydra.job.chdir is false).
defaults:
  - anova_schema                 # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/anova/ (conf/hydra/output/stage.yaml)
  - override hydra/help: anova
  - _self_
matrix: outputs/matrix/table1.csv   # CSV with the columns of reference/paper_table1.csv
output_dir: outputs/anova           # effects.csv, significance.csv, anova_tables.csv, metrics.json, *.png
