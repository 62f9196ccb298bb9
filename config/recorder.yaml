# msl_recorder parameters (components/recorder/node/recorder_node.hpp, RecorderParams). Every value equals the
# in-code default except where a comment says otherwise. Topic names are ROS names under node.namespace.

output: /tmp/msl/recordings/recording.mcap  # first file; later ones get _1, _2, ...; an existing file is never overwritten
topics: []                    # ROS topics to record; [] = every discovered topic (rt/...) with its type and QoS
exclude: []                   # ROS topics never recorded
split:
  max_bytes: 0                # start a new file at this size [bytes]; 0 = never
  max_duration_s: 300.0       # start a new file after this much log time [s]; 0 = never (each file keeps its
                              # chunk index in memory until it is closed: about 250 bytes per chunk)
chunk_size_bytes: 4194304     # MCAP chunk size [bytes]
compression: none             # chunk compression: none (rosbag2 default) | zstd (level 1) | lz4 (frame format)
flush_period_s: 0.5           # write the pending chunk at least this often [s]; a SIGKILL loses at most this much
reader_depth: 100             # keep-last depth of each DDS reader [samples]
max_queue_bytes: 536870912    # receive queue bound [bytes]; beyond it samples are dropped (and counted)
