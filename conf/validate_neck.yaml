# Neck validation stage (python -m pipeline.validate_neck): the rigs of models/neck_rigs.py for every variant.
defaults:
  - validate_neck_schema         # its keys' types (pipeline/frame/configs.py); the values are here
  - override hydra/output: stage   # Hydra's record under outputs/.hydra-runs/validate_neck/ (conf/hydra/output/stage.yaml)
  - override hydra/help: validate_neck
  - _self_
variants: [rid3, biofidelic, hybrid3]
calibrate: false          # true: rerun the biofidelic calibration first and rewrite conf/neck/biofidelic.yaml
tune_hybrid3: false       # true: rerun the Hybrid III neck tuning; rewrites conf/neck/hybrid3.yaml if all checks pass
hybrid3_start: null       # [k1_ext, k3_ext, k1_flex, k3_flex, damping, oc_scale]; null: the record in hybrid3.yaml
calibration:
  start: {c_scale: 1.0, h_scale: 1.0, rom_ext_deg: 10.0}   # the RID3 laws (the calibration's start point)
  maxiter: 60             # Nelder-Mead iterations
  tarriere_weight: 1.0
  # ASSUMPTION: the calibration keeps each joint's extension range of motion between 8 and 20 deg. Below 8 deg
  #   the RID stops would be met earlier than in RID3; above 20 deg a cervical level would extend more than a
  #   human one (cervical levels extend by about 5-15 deg each, and the sum of 8 levels plus Head/C1 would pass
  #   160 deg).
  rom_bounds_deg: [8.0, 20.0]
output_dir: outputs/validation/neck
n_jobs: -1               # joblib workers for the mini-sled's sled runs (-1: every core)
rig:
  dt: 5.0e-5              # s (see models/neck_rigs.run)
  settle_time: 0.3        # s under gravity before the pulse

mertz:
  # Mertz & Patrick 1971 (SAE 710855, "Strength and response of the human neck"): volunteer sled tests, mean
  # 3.2 g over 130 ms; the study adds 5 g over the same time.
  # ASSUMPTION: the rig's pulse is a half-sine of the stated mean, because only the mean and the duration are
  #   given. [source: Mertz & Patrick 1971 (SAE 710855); the study]
  severities_g: [3.2, 5.0]
  pulse_duration: 0.13    # s
  duration: 0.25          # s simulated
  # APPROXIMATION, NOT PUBLISHED DATA: the corridor's digitised points are not in this repository and could not
  # be retrieved with the search tools available. Replace with digitised points of Mertz & Patrick 1971
  # Figure (extension, moment vs head-torso angle) when available.
  # ASSUMPTION: the Mertz corridor is an approximate reconstruction, not the published points, and the biofidelic
  #   neck is calibrated to it. The band (occipital-condyle extension moment against head-to-thorax extension on
  #   the loading branch) is drawn from what is stated publicly: the volunteers' non-injurious extension moment of
  #   47.5 N m reached late in their range, near 80-95 deg, and the Hybrid III neck, designed to this corridor,
  #   certifying at 53-80 N m for 81-106 deg of head rotation. Its intermediate points are ours: a soft toe to
  #   about 20 deg, progressive beyond. [source: Mertz & Patrick 1971 (SAE 710855) as cited; 49 CFR 572.33]
  #   [unit: deg, N m] [impact: high]
  corridor:
    angle_deg: [0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
    lower_Nm:  [0.0, 0.0, 3.0, 10.0, 25.0, 45.0]
    upper_Nm:  [0.0, 8.0, 18.0, 32.0, 55.0, 80.0]

tarriere:
  # Tarriere et al. 1969 volunteers as reported by the study: 2-3 g at shoulder level over 120 ms (about
  # 10 km/h); peak head-to-torso extension 26, 49, 49, 35 deg reached at 100-130 ms; the study's model 43 deg
  # at 130 ms.
  # ASSUMPTION: the rig's pulse is a half-sine of 2.5 g mean, the middle of the reported 2-3 g.
  #   [source: Tarriere et al. 1969 as reported by the study]
  mean_g: 2.5
  pulse_duration: 0.12
  duration: 0.2
  volunteers_deg: [26.0, 49.0, 49.0, 35.0]
  time_range_s: [0.100, 0.130]
  study_model: {peak_deg: 43.0, time_s: 0.130}

hybrid3_certification:
  # 49 CFR 572.33 (Hybrid III 50th neck), numbers as in ../shared/notes/model.md. Moments about the occipital
  # condyle (J211: flexion +), head rotation relative to the pendulum.
  extension:
    delta_v: 6.07                  # m/s pendulum impact speed
    rotation_deg: [81.0, 106.0]    # peak head rotation
    rotation_time_s: [0.072, 0.082]
    moment_Nm: [-80.0, -52.9]      # peak moment
    moment_time_s: [0.065, 0.079]
    zero_time_s: [0.120, 0.148]    # moment back to zero
  flexion:
    delta_v: 7.01
    rotation_deg: [64.0, 78.0]
    rotation_time_s: [0.057, 0.064]
    moment_Nm: [88.1, 108.5]
    moment_time_s: [0.047, 0.058]
  duration: 0.2

minisled:
  # The study's mini-sled headrest-sensitivity tests (its Figures 1-2): about 15 km/h, three headrests (a
  # production one, the same locked for translation, one rigid to the mini-sled), the Hybrid III neck against the
  # RID neck; occipital Fx and My, head acceleration and head extension angle (models/minisled.py). Each test is
  # a sled run (models.scene) with the sled's own parts.
  necks: [hybrid3, rid3]
  modes: [production, locked, rigid]
  # ASSUMPTION: the mini-sled is the sled seat at its stiffest settings, because the study does not describe
  #   the mini-sled's seat or headrest position. The stiff recliner and stiff upper and lower frame (global
  #   model) stand for a test bench, the headrest stands at the near distance (5 cm) so that every headrest is
  #   met early, and the pulse is the study's 15 km/h pulse.
  overrides: [seatback=global, k_joint=stiff, k_upper=stiff, k_lower=stiff, d_x=near, pulse=study_15kmh]
  # ASSUMPTION: how far the finding rests on the mini-sled's unpublished seat is shown by running the same tests
  #   on other seats, reported beside the set-up above and not checked. rigid_seat: a recliner of 1 MN m/rad, so
  #   that the seatback does not turn under the sled-fixed (rigid) headrest and only the headrest's own mounting
  #   tells the three headrests apart, as on a test bench whose seat is part of the sled (the study's rigid
  #   headrest has "no possible relative movement with respect to the mini-sled"). [unit: N m/rad]
  alternatives:
    rigid_seat: [seatback.recliner_stiffness=1.0e6]
  duration: 0.25          # s simulated after the pulse starts
