#include "recorder_node.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace msl::recorder {

namespace dds = eprosima::fastdds::dds;

void declare_recorder_params(params::ParameterSet& s, RecorderParams* p) {
  s.declare("output", &p->output,
            "path of the first MCAP file; later files get _1, _2, ... (never overwritten)");
  s.declare("topics", &p->topics,
            "ROS topics to record (under node.namespace); empty = every discovered one");
  s.declare("exclude", &p->exclude, "ROS topics never recorded");
  s.declare("split.max_bytes", &p->split_max_bytes, "start a new file at this size [bytes]; 0 = never");
  s.declare("split.max_duration_s", &p->split_max_duration_s, "start a new file after [s]; 0 = never")
      .range(0, 1e7);
  s.declare("chunk_size_bytes", &p->chunk_size_bytes, "MCAP chunk size [bytes]").range(1024, 1u << 30);
  s.declare("compression", &p->compression,
            "MCAP chunk compression: none (rosbag2's default), zstd (level 1) or lz4 (frame format)")
      .choices({"none", "zstd", "lz4"});
  s.declare("flush_period_s", &p->flush_period_s, "write the pending chunk at least this often [s]")
      .range(0.01, 60);
  s.declare("reader_depth", &p->reader_depth, "keep-last depth of each DDS reader [samples]")
      .range(1, 100000);
  s.declare("max_queue_bytes", &p->max_queue_bytes,
            "receive queue bound; beyond it samples are dropped [bytes]")
      .range(1 << 20, 1ull << 40);
}

/// Fast DDS thread: take every sample, stamp it, queue it. Nothing else.
class RecorderNode::Listener : public dds::DataReaderListener {
 public:
  Listener(RecorderNode& owner, Subscription& sub) : owner_(owner), sub_(sub) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto to_ns = [](const eprosima::fastrtps::rtps::Time_t& t) {
        return static_cast<TimeNs>(t.seconds()) * kNsPerSecond + static_cast<TimeNs>(t.nanosec());
      };
      TimeNs log_time = to_ns(info.reception_timestamp);
      if (log_time <= 0) log_time = runtime::Node::now();
      sub_.received.fetch_add(1, std::memory_order_relaxed);
      owner_.push(Received{sub_.index, log_time, to_ns(info.source_timestamp), std::move(sample_.bytes)},
                  sub_);
      sample_.bytes = {};
    }
  }

 private:
  RecorderNode& owner_;
  Subscription& sub_;
  RawSample sample_;
};

namespace {
RecordingOptions recording_options(const RecorderParams& p) {
  RecordingOptions o;
  o.output = p.output;
  o.split.max_bytes = p.split_max_bytes;
  o.split.max_duration_ns = from_seconds(p.split_max_duration_s);
  o.writer.chunk_size_bytes = p.chunk_size_bytes;
  parse_compression(p.compression, &o.writer.compression);  // the parameter's choices are exactly these
  return o;
}
}  // namespace

RecorderNode::RecorderNode(runtime::Node& node, RecorderParams params)
    : node_(node),
      params_(std::move(params)),
      raw_(node.options(), qualified_name(node.options().ns, node.options().name) + "_raw"),
      recording_(recording_options(params_), MessageDefinitions::builtin()) {
  for (auto& t : params_.topics) t = qualified_name(node_.options().ns, t);
  for (auto& t : params_.exclude) t = qualified_name(node_.options().ns, t);
}

RecorderNode::~RecorderNode() {
  for (auto& [name, s] : subs_) {
    if (s->reader) {
      s->reader->set_listener(nullptr);
      raw_.delete_reader(&s->reader);
    }
  }
}

bool RecorderNode::wanted(const std::string& ros_name) const {
  if (std::find(params_.exclude.begin(), params_.exclude.end(), ros_name) != params_.exclude.end())
    return false;
  return params_.topics.empty() ||
         std::find(params_.topics.begin(), params_.topics.end(), ros_name) != params_.topics.end();
}

void RecorderNode::push(Received r, Subscription& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_bytes_ + r.bytes.size() > params_.max_queue_bytes) {
      s.queue_dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    queue_bytes_ += r.bytes.size();
    queue_.push_back(std::move(r));
  }
  cv_.notify_one();
}

void RecorderNode::handle_discoveries() {
  for (auto& w : raw_.take_discoveries()) {
    if (w.removed || w.topic_name.rfind("rt/", 0) != 0) continue;
    const std::string ros_name = w.topic_name.substr(2);
    if (!wanted(ros_name)) continue;
    auto it = subs_.find(w.topic_name);
    if (it != subs_.end()) {
      if (it->second->dds_type != w.type_name)
        node_.log().warn("topic " + ros_name + " also offered with type " + w.type_name + "; recording " +
                         it->second->dds_type + " only");
      continue;
    }
    pending_[w.topic_name].push_back(w.qos);
    const std::string ros_type = ros_type_from_dds(w.type_name);
    if (ros_type.empty()) {
      node_.log().warn("topic " + ros_name + ": type " + w.type_name + " is not a ROS 2 type name; skipped");
      pending_.erase(w.topic_name);
      continue;
    }
    auto sub = std::make_unique<Subscription>();
    sub->ros_name = ros_name;
    sub->dds_type = w.type_name;
    const auto& offered = pending_[w.topic_name];
    sub->index = recording_.add_topic({ros_name, ros_type, offered_qos_profiles_yaml(offered)});
    for (const auto& warning : recording_.warnings()) node_.log().warn(warning);
    sub->listener = std::make_unique<Listener>(*this, *sub);
    const Qos qos = adapted_qos(offered, params_.reader_depth);
    by_index_.resize(static_cast<std::size_t>(sub->index) + 1, nullptr);
    by_index_[static_cast<std::size_t>(sub->index)] = sub.get();
    Subscription* raw_sub = sub.get();
    subs_[w.topic_name] = std::move(sub);
    raw_.create_reader(w.topic_name, w.type_name, qos, raw_sub->listener.get(), &raw_sub->reader);
    node_.log().info("recording " + ros_name + " [" + ros_type + "] " +
                     (qos.reliability == Reliability::kReliable ? "reliable" : "best effort") +
                     (qos.durability == Durability::kTransientLocal ? " transient local" : ""));
    pending_.erase(w.topic_name);
  }
}

std::size_t RecorderNode::drain(std::chrono::milliseconds wait) {
  std::deque<Received> batch;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (queue_.empty()) cv_.wait_for(lock, wait);
    batch.swap(queue_);
    queue_bytes_ = 0;
  }
  for (auto& r : batch) recording_.write(r.topic, r.log_time, r.publish_time, r.bytes.data(), r.bytes.size());
  return batch.size();
}

void RecorderNode::update_diagnostics() {
  auto& d = node_.diagnostics();
  const auto& counters = recording_.counters();
  std::uint64_t lost = 0;
  for (std::size_t i = 0; i < by_index_.size() && i < counters.size(); ++i) {
    const Subscription* s = by_index_[i];
    if (!s) continue;
    const std::uint64_t queue_dropped = s->queue_dropped.load();
    d.set(s->ros_name + " received", std::to_string(s->received.load()));
    d.set(s->ros_name + " written", std::to_string(counters[i].written));
    d.set(s->ros_name + " dropped", std::to_string(counters[i].dropped + queue_dropped));
    lost += counters[i].dropped + queue_dropped;
  }
  d.set("topics", std::to_string(subs_.size()));
  d.set("files", std::to_string(recording_.files().size()));
  d.set("file", recording_.files().empty() ? "" : recording_.files().back());
  d.set("file_bytes", std::to_string(recording_.current_file_bytes()));
  if (recording_.failed()) {
    d.set("error", recording_.error());
    d.set_status(runtime::Level::kError, "recording stopped: " + recording_.error());
    if (!error_reported_) {
      node_.log().error("recording stopped: " + recording_.error() + " (what was written stays readable)");
      error_reported_ = true;
    }
  } else if (lost > 0) {
    d.set_status(runtime::Level::kWarn, "recording, " + std::to_string(lost) + " messages dropped");
  } else {
    d.set_status(runtime::Level::kOk, "recording " + std::to_string(subs_.size()) + " topics");
  }
}

void RecorderNode::summary_to_stdout() const {
  const auto& counters = recording_.counters();
  for (std::size_t i = 0; i < by_index_.size() && i < counters.size(); ++i) {
    const Subscription* s = by_index_[i];
    if (!s) continue;
    std::printf("recorder: %s received %llu written %llu dropped %llu\n", s->ros_name.c_str(),
                static_cast<unsigned long long>(s->received.load()),
                static_cast<unsigned long long>(counters[i].written),
                static_cast<unsigned long long>(counters[i].dropped + s->queue_dropped.load()));
  }
  for (const auto& f : recording_.files()) std::printf("recorder: file %s\n", f.c_str());
  std::fflush(stdout);
}

int RecorderNode::run() {
  std::error_code ec;
  const auto dir = std::filesystem::path(params_.output).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (!recording_.start()) {
    node_.log().error(recording_.error());
    node_.diagnostics().set_status(runtime::Level::kError, recording_.error());
    node_.publish_diagnostics();
    return 1;
  }
  node_.log().info("recording to " + recording_.files().front() +
                   (params_.topics.empty() ? " (every discovered topic)" : ""));
  node_.create_timer(1.0, [this] {
    update_diagnostics();
    if (auto peer = raw_.recover_stuck_handshake())
      node_.log().warn("recording participant: " + *peer +
                       " is neither authenticated nor refused (a lost DDS Security handshake): re-created it "
                       "with its readers");
  });
  update_diagnostics();
  node_.publish_diagnostics();
  const auto flush_period = std::chrono::duration<double>(params_.flush_period_s);
  auto next_flush = std::chrono::steady_clock::now() + flush_period;
  while (node_.ok()) {
    handle_discoveries();
    drain(std::chrono::milliseconds(10));
    if (std::chrono::steady_clock::now() >= next_flush) {
      recording_.flush();
      next_flush = std::chrono::steady_clock::now() + flush_period;
    }
    if (recording_.failed() && !error_reported_) {
      update_diagnostics();
      node_.publish_diagnostics();
    }
    node_.spin_once(std::chrono::nanoseconds(0));
  }
  // Stop the readers, write what is queued, finish the file.
  for (auto& [name, s] : subs_) s->reader->set_listener(nullptr);
  for (int i = 0; i < 3; ++i) drain(std::chrono::milliseconds(20));  // callbacks still running finish here
  recording_.close();
  update_diagnostics();
  node_.diagnostics().set_status(recording_.failed() ? runtime::Level::kError : runtime::Level::kStale,
                                 recording_.failed() ? recording_.error() : "stopped");
  node_.publish_diagnostics();
  summary_to_stdout();
  return recording_.failed() ? 1 : 0;
}

}  // namespace msl::recorder
