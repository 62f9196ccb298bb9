# One tracked ball hypothesis of the trajectory estimator.
# All positions/velocities in the "world" frame (field centre, x towards the opponent goal,
# z up), [m] and [m/s]; covariances row-major, [m^2] / [m^2/s] / [m^2/s^2].
# Same fields, order and types as BallTrack.idl beside this file.

uint8 PHASE_TENTATIVE=0   # collecting measurements, no fit yet
uint8 PHASE_ML=1          # initial state from the Maximum Likelihood batch fit
uint8 PHASE_EKF=2         # Extended Kalman Filter running
uint8 PHASE_LOST=3        # no longer updated (last message for this id)
uint8 MOTION_AERIAL=0     # ballistic flight
uint8 MOTION_ROLLING=1    # on the ground

uint32 id                                   # track id, unique while the estimator runs
uint8 phase                                 # PHASE_*
uint8 motion                                # MOTION_*
builtin_interfaces/Time reference_time      # time at which initial_state holds: the fit's reference (first measurement, or last bounce)
float64[6] initial_state                    # x0, y0, z0 [m], vx, vy, vz [m/s] at reference_time, world: the ML fit / EKF state (paper 3.5)
float64[36] initial_covariance              # 6x6 row-major covariance of initial_state
geometry_msgs/Point position                # [m] at header.stamp of the array, world
geometry_msgs/Vector3 velocity              # [m/s] at header.stamp of the array, world
float64[9] position_covariance              # [m^2] 3x3 row-major covariance of position
uint32 measurement_count                    # [-] image measurements used so far
float64 last_nis                            # [-] normalised innovation squared of the last update (dof = measurement size)
bool has_impact                             # impact_* valid: predicted ground contact
geometry_msgs/Point impact_point            # [m] ball centre at predicted first ground contact (z ~ ball radius), world
builtin_interfaces/Time impact_time         # predicted landing time
float64[4] impact_covariance                # [m^2] 2x2 row-major covariance of impact (x, y)
bool has_goal_crossing                      # goal_crossing_* valid: predicted to cross a goal line
float64 goal_crossing_y                     # [m] world y where the ball crosses the goal line
float64 goal_crossing_z                     # [m] world z (height) at the crossing
builtin_interfaces/Time goal_crossing_time  # predicted crossing time
float64[4] goal_crossing_covariance         # [m^2] 2x2 row-major covariance of (y, z)
bool has_apex                               # apex_height valid: the ball is still rising
float64 apex_height                         # [m] predicted maximum height of the flight, world z
float64 confidence                          # [0..1] that this track is the real ball
float64 drag_coefficient                    # [-] Cd of the flight: estimated with the trajectory, else the prior (0: drag-free model)
float64 drag_coefficient_sigma              # [-] 1-sigma of drag_coefficient (0: not estimated)
