# All current ball tracks (/ball/tracks).
# Same fields, order and types as BallTrackArray.idl beside this file.

std_msgs/Header header    # stamp = exposure time of the image this update used, frame_id = "world"
BallTrack[] tracks        # may be empty
