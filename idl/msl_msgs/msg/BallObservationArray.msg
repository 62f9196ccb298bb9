# The ball candidates of one robot's image with the camera's world pose (/ball/observations under the robot's
# namespace; best effort, a few hundred bytes at 30 Hz): what the team estimator fuses across robots.
# Same fields, order and types as BallObservationArray.idl beside this file.

std_msgs/Header header                      # stamp = image exposure time (robot clock), frame_id = "world"
string robot_id                             # the robot (its namespace, "" = none)
string camera_frame                         # the camera optical frame (tf name)
geometry_msgs/PoseWithCovariance camera_pose  # T_world_camera (optical frame) at the stamp; covariance row-major
                                            # 6x6 (x, y, z, rot x, rot y, rot z): odometry plus
                                            # self-localisation [m^2, rad^2]
BallObservation[] observations              # may be empty (the camera saw no candidate)
