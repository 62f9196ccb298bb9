# Ground-truth ball state from the simulator (/sim/ball_truth).
# Same fields, order and types as BallState.idl beside this file.

std_msgs/Header header          # stamp = simulation time of the state, frame_id = "world"
geometry_msgs/Point position    # [m] ball centre, world
geometry_msgs/Vector3 velocity  # [m/s] ball centre, world
bool in_flight                  # true while airborne (not touching the ground)
uint8 ball_id                   # which ball: 0 the first, 1, 2, ... balls in flight at once
