# msl_player parameters (components/recorder/node/player_node.hpp, PlayerParams). Every value equals the
# in-code default; `input` has none and must be given (here or with --set input=FILE).

# input: /tmp/msl/recordings/recording.mcap   # MCAP file to play (required)
topics: []                    # ROS topics to play; [] = all recorded topics
exclude: []                   # ROS topics not played
rate: 1.0                     # playback speed factor (2 = twice as fast)
as_fast_as_possible: false    # ignore the recorded timing
start_offset_s: 0.0           # skip this much of the recording [s] (log time)
loop: false                   # start over at the end
wait_for_subscribers: 0       # matched readers each played topic needs before playing starts (then confirmed)
match_timeout_s: 10.0         # give up waiting for them after [s]
confirm_timeout_s: 5.0        # then wait this long for their participants to confirm they matched the player too [s]
default_depth: 10             # writer history depth when the recording has none [samples]
linger_s: 1.0                 # keep the writers after the last message, for reliable delivery [s]
