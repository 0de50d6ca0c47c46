# How far do the design trends depend on the inputs the study does not publish? (pipeline/trends.py)
# A Latin hypercube (SALib) over those inputs, each within bounds a physical argument gives it: at every point
# the study's sixteen cells run (through the matrix's result cache and launcher) and give the twenty main
# effects (four factors x five criteria). For every effect: its spread over the points, the share of points at
# which it has the study's sign and the share at which it has this model's (the matrix at its configured
# values, outputs/matrix/table1.csv), and the input that decides it most (Spearman's rank correlation).
# Nothing is fitted here: the study's Table 1 is only compared with.
defaults:
  - trends_schema           # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/trends/
  - override hydra/help: trends
  - _self_
parameters_from: identify   # the identification's parameters and bounds (conf/identify.yaml, their reasons there);
                            # "" for none
more:                       # further unpublished inputs: the config keys each sets (one value for all), bounds, why
  seatback_mass:
    keys: [seatback.mass]
    bounds: [8.0, 14.0]
    log: false
    unit: kg
    reason: a front seatback with its frame, foam, trim and headrest weighs some 8 to 14 kg (10 kg assumed); the
      parts the model carries on their own weigh 6.2 kg
  lumbar_stiffness:
    keys: [occupant.joints.lumbar.stiffness]
    bounds: [300.0, 5000.0]
    log: true
    unit: N m/rad
    reason: the Hybrid III lumbar column's bending stiffness in this planar model (1000 N m/rad assumed) is not
      in the study; from a column that lets the torso straighten to one that keeps it rigid on the pelvis
  seat_friction:
    keys: [seatback.upper.contact.mu, seatback.lower.contact.mu, seatback.beams.upper.contact.mu,
           seatback.beams.lower.contact.mu]
    bounds: [0.2, 0.7]
    log: false
    unit: "-"
    reason: the study estimated its occupant-seatback friction without giving it (0.4 assumed); dummy jacket and
      clothing on seat trim fabric span about 0.2 to 0.7
  headrest_friction:
    keys: [headrest.contact.mu]
    bounds: [0.1, 0.6]
    log: false
    unit: "-"
    reason: the head's skin and hair (a dummy's vinyl skin) on headrest trim (0.3 assumed)
  headrest_face:
    keys: [headrest.face_angle_deg]
    bounds: [-5.0, 20.0]
    log: false
    unit: deg
    reason: the study meshed its real headrest and gives its shape only as a figure (a vertical face assumed);
      production headrest faces range from a few degrees forward of the vertical to about parallel to the
      seatback (20 deg behind the vertical); where the face meets the head decides how the headrest's push
      turns the head about its condyles
  pulse_duration:
    keys: [pulse.duration]
    bounds: [0.08, 0.13]
    log: false
    unit: s
    reason: the study's pulse shape (Figure 12 a) is not published; half-sines of 80 to 130 ms for its 15 km/h
      (8.3 to 5.1 g peak, 5.3 to 3.3 g mean) span car rear-impact pulses of this velocity change (100 ms assumed)
points: 32         # Latin hypercube points (SALib.sample.latin), each the sixteen cells: 16 x points sled runs
seed: 1            # the sample's seed
robust: 0.9        # an effect's sign is robust when at least this share of the points gives it
matrix: matrix     # the matrix config whose fixed (and extra) overrides, launcher and n_jobs the cells use
extra: []          # more overrides for every cell, after the matrix's (e.g. extra=['cache.dir=/scratch/c'])
model_table: outputs/matrix/table1.csv   # the model's matrix at its configured values (pipeline.matrix)
output_dir: outputs/trends
reference: ""      # the study's tables; empty: reference/
