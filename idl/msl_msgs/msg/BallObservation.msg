# One ball candidate of one image as a team estimator fuses it: the bearing of the ball centre from the
# camera in the world frame, the range from the apparent radius, their sigmas, and the raw candidate.
# Same fields, order and types as BallObservation.idl beside this file.

geometry_msgs/Vector3 bearing   # [-] unit vector, camera centre -> ball centre, world frame
float64 bearing_sigma           # [rad] 1-sigma angle of the bearing, per axis (camera pose excluded)
float64 range                   # [m] camera centre to ball centre, from the apparent radius
float64 range_sigma             # [m] 1-sigma of range
float64 u                       # [px] candidate centre column (as on /ball/candidates)
float64 v                       # [px] candidate centre row
float64 radius                  # [px] apparent radius
float64 centre_sigma            # [px] 1-sigma of u and v
float64 radius_sigma            # [px] 1-sigma of radius
float64 score                   # [0..1] detector confidence
