// msl_recorder's DDS side: raw readers for the configured (or every discovered rt/) topic with the discovered
// type name and adapted QoS; listener callbacks only move the payload into a queue; the node thread writes
// the queue into the Recording, flushes it periodically and publishes per-topic counters on /diagnostics.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/recorder/recording.hpp"
#include "raw_participant.hpp"
#include "raw_type.hpp"

namespace msl::recorder {

/// Parameters of msl_recorder (config/recorder.yaml).
struct RecorderParams {
  std::string output = "/tmp/msl/recordings/recording.mcap";  ///< first file; later ones get _1, _2, ...
  std::vector<std::string> topics;    ///< ROS names to record; empty = every discovered rt/ topic
  std::vector<std::string> exclude;   ///< ROS names never recorded
  std::uint64_t split_max_bytes = 0;  ///< start a new file at this size [bytes]; 0 = never
  double split_max_duration_s =
      300.0;  ///< start a new file after this much time [s]; 0 = never. A file keeps
              ///< its chunk index in memory until closed: 5 min bounds it (0.3 MB)
  std::uint64_t chunk_size_bytes = 4u << 20;  ///< MCAP chunk size [bytes]
  std::string compression = "none";           ///< chunk compression: none (rosbag2's default), zstd, lz4
  double flush_period_s = 0.5;  ///< write the pending chunk at least this often [s] (bounds a SIGKILL's loss)
  std::uint32_t reader_depth = 100;            ///< keep-last depth of each reader [samples]
  std::uint64_t max_queue_bytes = 512u << 20;  ///< receive queue bound; beyond it samples are dropped [bytes]
};

void declare_recorder_params(params::ParameterSet& set, RecorderParams* p);

class RecorderNode {
 public:
  RecorderNode(runtime::Node& node, RecorderParams params);
  ~RecorderNode();
  /// Runs until shutdown; returns the process exit code (0, or 1 after a write error).
  int run();

 private:
  struct Received {
    int topic;
    TimeNs log_time;
    TimeNs publish_time;
    std::vector<std::uint8_t> bytes;
  };
  class Listener;
  struct Subscription {
    std::string ros_name;
    std::string dds_type;
    int index = -1;
    std::unique_ptr<Listener> listener;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> queue_dropped{0};
  };

  bool wanted(const std::string& ros_name) const;
  void handle_discoveries();
  void push(Received r, Subscription& s);
  std::size_t drain(std::chrono::milliseconds wait);
  void update_diagnostics();
  void summary_to_stdout() const;

  runtime::Node& node_;
  RecorderParams params_;
  RawParticipant raw_;
  Recording recording_;
  std::map<std::string, std::vector<OfferedQos>> pending_;     // discovered, not yet subscribed
  std::map<std::string, std::unique_ptr<Subscription>> subs_;  // by DDS topic name
  std::vector<Subscription*> by_index_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Received> queue_;
  std::size_t queue_bytes_ = 0;
  bool error_reported_ = false;
};

}  // namespace msl::recorder
