// The recorder core: one recording as a series of MCAP files written the way rosbag2 writes them (profile
// ros2, schema pkg/msg/Type in ros2msg, channel = ROS name, cdr, offered_qos_profiles), split by size or
// duration, never overwriting an existing file, with per-topic counters. Time is passed in (log time =
// receive time). DDS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "msl/common/time.hpp"
#include "msl/recorder/byte_sink.hpp"
#include "msl/recorder/mcap_writer.hpp"
#include "msl/recorder/message_definitions.hpp"

namespace msl::recorder {

/// When to start the next file. 0 = no limit.
struct SplitPolicy {
  std::uint64_t max_bytes = 0;  ///< split once a file holds this many bytes [bytes]
  TimeNs max_duration_ns = 0;   ///< split once a file spans this much log time [ns]
};

/// True when a file of `bytes` bytes whose first message was logged at `first_log_time` should be closed
/// before writing a message logged at `log_time`.
bool should_split(const SplitPolicy& policy, std::uint64_t bytes, TimeNs first_log_time, TimeNs log_time);

/// Path of file `index` of a recording: 0 -> `output`; k -> "<stem>_<k><ext>" (run.mcap -> run_1.mcap).
std::string split_file_path(const std::string& output, int index);

/// One topic of a bag's metadata.yaml.
struct BagTopic {
  std::string name, type, offered_qos_profiles;
  std::uint64_t message_count = 0;
};
/// rosbag2's metadata.yaml (rosbag2_bagfile_information, version 5 as Humble writes it) of a bag holding the
/// one MCAP file `file_name`.
std::string bag_metadata_yaml(const std::string& file_name, const std::vector<BagTopic>& topics,
                              std::uint64_t start_ns, std::uint64_t end_ns);

struct RecordingOptions {
  std::string output = "recording.mcap";  ///< path of the first file
  SplitPolicy split;
  McapWriterOptions writer;
};

/// A topic of the recording.
struct RecordedTopic {
  std::string topic;                 ///< ROS name ("/camera/image_raw")
  std::string ros_type;              ///< "sensor_msgs/msg/Image"
  std::string offered_qos_profiles;  ///< channel metadata (qos_profile.hpp)
};

struct TopicCounters {
  std::uint64_t received = 0;  ///< samples handed to the recording
  std::uint64_t written = 0;   ///< accepted by the writer (in a chunk; on disk after the next flush)
  std::uint64_t dropped = 0;   ///< not written (after a write error)
};

class Recording {
 public:
  /// Creates the file at `path`; nullptr with `*error` when it cannot (default: FileSink::create).
  using SinkFactory = std::function<std::unique_ptr<ByteSink>(const std::string& path, std::string* error)>;
  /// Tells whether `path` exists (default: the file system); existing files are skipped, never overwritten.
  using ExistsFn = std::function<bool(const std::string& path)>;

  Recording(RecordingOptions options, MessageDefinitions definitions, SinkFactory sink_factory = {},
            ExistsFn exists = {});
  ~Recording();

  /// Opens the first file; false with error() when it cannot be created.
  bool start();
  /// Adds a topic (schema and channel in the current and every later file); returns its index.
  int add_topic(const RecordedTopic& topic);
  /// Records one serialized message (CDR with encapsulation header); splits first when the policy says so.
  bool write(int topic, TimeNs log_time, TimeNs publish_time, const std::uint8_t* data, std::size_t size);
  /// Writes the pending chunk (call periodically: that bounds what a SIGKILL loses).
  bool flush();
  /// Finishes the current file (summary, footer). Idempotent.
  bool close();

  bool failed() const { return !error_.empty(); }
  /// The first error ("write to FILE failed: No space left on device"); empty when none.
  const std::string& error() const { return error_; }
  /// Non-fatal problems (a type with no known definition is recorded with an empty schema).
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::vector<std::string>& files() const { return files_; }
  const std::vector<RecordedTopic>& topics() const { return topics_; }
  const std::vector<TopicCounters>& counters() const { return counters_; }
  /// Bytes in the current file so far (written and pending).
  std::uint64_t current_file_bytes() const;

 private:
  bool open_next_file();
  /// Closes the current file with rosbag2's Metadata record ("rosbag2": ROS_DISTRO and serialized_metadata,
  /// the metadata.yaml of a bag holding just this file).
  bool close_file();
  bool add_channel_to_writer(std::size_t index);
  void set_error(const std::string& e) {
    if (error_.empty()) error_ = e;
  }

  RecordingOptions options_;
  MessageDefinitions definitions_;
  SinkFactory sink_factory_;
  ExistsFn exists_;
  std::unique_ptr<McapWriter> writer_;
  int next_index_ = 0;
  TimeNs file_first_log_time_ = 0;
  bool file_has_messages_ = false;
  std::vector<RecordedTopic> topics_;
  std::vector<TopicCounters> counters_;
  std::vector<std::uint16_t> channel_ids_;  // in the current file
  std::vector<std::uint32_t> sequences_;
  std::map<std::string, std::uint16_t> schema_ids_;  // in the current file
  std::vector<std::string> files_;
  std::vector<std::string> warnings_;
  std::string error_;
};

}  // namespace msl::recorder
