# The keeper lob (keeper_lob.yaml) seen by a second robot from the side of the field: 7.9 m from the keeper,
# looking across the flight. The ball, its kick and the field are keeper_lob's; team.yaml runs both robots'
# pipelines, each under its namespace, and fuses them.
extends: keeper_lob.yaml
name: keeper_lob_side
seed: 12
robot:
  initial_pose: {x_m: -6.0, y_m: -7.5, theta_deg: 71.6}
