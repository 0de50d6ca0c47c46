# The study report: one self-contained HTML file and a PDF, from the outputs of the other stages.
defaults:
  - report_schema                 # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/report/ (conf/hydra/output/stage.yaml)
  - override hydra/help: report
  - _self_
inputs:
  neck: outputs/validation/neck        # pipeline.validate_neck (optional: reported as not run when absent)
  sled: outputs/validation/sled        # pipeline.validate_sled
  matrix: outputs/matrix               # pipeline.matrix
  anova: outputs/anova                 # pipeline.anova on the matrix
  sensitivity: outputs/sensitivity     # pipeline.sensitivity (optional: reported as not run when absent)
  identify: conf/identified            # pipeline.identify's record, checked in with its values (optional)
  trends: outputs/trends               # pipeline.trends (optional: reported as not run when absent)
  correlate: outputs/correlate         # pipeline.correlate, one folder per test (optional: left out when absent)
reference: ""                          # the study's Table 1 and 2 folder; empty: reference/
output_dir: outputs/report
rating_severity: medium                # conf/ratings/euroncap.yaml severity the cells are rated against (section 7)
matrix_overrides: null               # the matrix's configuration for the model section; null: conf/matrix.yaml fixed
vector_stage_figures: false          # true: the stages' SVG figures as vector graphics in the PDF too (slower, about
                                     # 2 s more); false: their PNG (the report's own figures are vector either way)
