# msl_team_estimator parameters (components/team_estimator/node/team_node.hpp, TeamNodeParams). Every value
# equals the in-code default. The estimation keys (measurement, physics, motion_model, ml, ekf, tracker) are
# those of config/trajectory_estimator.yaml, with the same defaults but the two below; set them here to differ
# from the robots'.
# Runs in namespace "": the robots' topics are named with their namespaces.

robots: [/robot1, /robot2]  # namespaces whose /ball/observations and /camera/camera_info are fused
clock_offsets_s: []         # per robot: its clock minus the team clock [s] (chrony/PTP residual); [] = all 0
latency_s: 0.1              # frames wait this long (image stamps) for the other robots' frames [s]
robot_timeout_s: 1.0        # a robot silent this long is dropped from the fusion until it sends again [s]
world_frame: world          # frame id of /team/ball/tracks and /team/ball/markers
marker_points: 30           # points per predicted-trajectory line strip

ml:
  ekf_handoff_measurements: 20  # the EKF takes over after this many (two robots: 10 frames); the ML fit
                                # estimates each robot's pose error, the filter only considers it

physics:
  learn_drag_coefficient: true  # a team's bearings measure range, so its Cd of a flight is unbiased: each
                                # finished flight narrows the prior of the next (one ball per match)
