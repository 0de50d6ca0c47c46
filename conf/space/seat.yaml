# @package parameters
# The default parameters of pipeline.sensitivity: six seat and pulse parameters over the ranges of seats in use.
# Each parameter: the config keys its value sets (or `blend`: a weight between two options of a load-curve
# group, 0 the first, 1 the second, e.g. {key: design.k_lower.curve, group: k_lower, ends: [soft, stiff]}),
# its range, its unit and its label (the reader's name, which the report shows). The ranges span seats in
# use, wider than the study's two levels.
recliner_yield:
  label: recliner yield
  keys: [design.k_joint.yield_moment]
  bounds: [500.0, 2500.0]
  unit: N m
headrest_distance:
  label: head-to-headrest distance
  keys: [design.d_x.distance]
  bounds: [0.005, 0.12]    # the schema refuses 0 (the head resting on the headrest has no distance)
  unit: m
upper_frame:
  label: upper frame stiffness
  keys: [design.k_upper.stiffness]
  bounds: [5000.0, 50000.0]  # 50 to 500 N/cm
  unit: N/m
lower_frame_scale:
  label: lower frame curve level
  keys: [design.k_lower.curve.scale]   # the level of the lower frame's curve (the base's soft curve)
  bounds: [0.5, 2.0]
  unit: "-"
headrest_support:
  label: headrest support stiffness
  keys: [headrest.support_stiffness]
  bounds: [20000.0, 200000.0]  # 20 to 200 N/mm
  unit: N/m
delta_v:
  label: pulse delta-v
  keys: [pulse.delta_v_kmh]
  bounds: [10.0, 24.0]
  unit: km/h
