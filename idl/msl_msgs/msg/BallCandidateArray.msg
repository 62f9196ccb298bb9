# All ball candidates of one camera image (/ball/candidates).
# Same fields, order and types as BallCandidateArray.idl beside this file.

std_msgs/Header header          # stamp = image exposure time, frame_id = camera optical frame
string camera_id                # which camera produced the image
uint64 frame_index              # [-] image counter of that camera, from 0
BallCandidate[] candidates      # may be empty
