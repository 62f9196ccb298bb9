# kick_series.yaml seen by a second robot from the side of the field, 7.9 m from the keeper and looking across
# the flights (keeper_lob_side.yaml's place): with kick_series, a match of six lobs for a team of two.
extends: kick_series.yaml
name: kick_series_side
seed: 18
robot:
  initial_pose: {x_m: -6.0, y_m: -7.5, theta_deg: 71.6}
