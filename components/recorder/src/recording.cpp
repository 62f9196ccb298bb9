#include "msl/recorder/recording.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

namespace msl::recorder {

bool should_split(const SplitPolicy& policy, std::uint64_t bytes, TimeNs first_log_time, TimeNs log_time) {
  if (policy.max_bytes > 0 && bytes >= policy.max_bytes) return true;
  return policy.max_duration_ns > 0 && log_time - first_log_time >= policy.max_duration_ns;
}

std::string split_file_path(const std::string& output, int index) {
  if (index == 0) return output;
  const std::filesystem::path p(output);
  const std::string ext = p.extension().string();
  return (p.parent_path() / (p.stem().string() + "_" + std::to_string(index) + ext)).string();
}

Recording::Recording(RecordingOptions options, MessageDefinitions definitions, SinkFactory sink_factory,
                     ExistsFn exists)
    : options_(std::move(options)),
      definitions_(std::move(definitions)),
      sink_factory_(std::move(sink_factory)),
      exists_(std::move(exists)) {
  if (!sink_factory_)
    sink_factory_ = [](const std::string& path, std::string* error) -> std::unique_ptr<ByteSink> {
      return FileSink::create(path, error);
    };
  if (!exists_) exists_ = [](const std::string& path) { return std::filesystem::exists(path); };
}

std::string bag_metadata_yaml(const std::string& file_name, const std::vector<BagTopic>& topics,
                              std::uint64_t start_ns, std::uint64_t end_ns) {
  std::uint64_t total = 0;
  for (const auto& t : topics) total += t.message_count;
  const std::uint64_t duration = end_ns > start_ns ? end_ns - start_ns : 0;
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "version" << YAML::Value << 5;
  y << YAML::Key << "storage_identifier" << YAML::Value << "mcap";
  y << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
    << duration << YAML::EndMap;
  y << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
    << YAML::Value << start_ns << YAML::EndMap;
  y << YAML::Key << "message_count" << YAML::Value << total;
  y << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : topics) {
    y << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "name" << YAML::Value << t.name;
    y << YAML::Key << "type" << YAML::Value << t.type;
    y << YAML::Key << "serialization_format" << YAML::Value << "cdr";
    y << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted << t.offered_qos_profiles;
    y << YAML::EndMap << YAML::Key << "message_count" << YAML::Value << t.message_count << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << "";
  y << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << "";
  y << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq << file_name << YAML::EndSeq;
  y << YAML::Key << "files" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
  y << YAML::Key << "path" << YAML::Value << file_name;
  y << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
    << YAML::Value << start_ns << YAML::EndMap;
  y << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
    << duration << YAML::EndMap;
  y << YAML::Key << "message_count" << YAML::Value << total;
  y << YAML::EndMap << YAML::EndSeq;
  y << YAML::EndMap << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

Recording::~Recording() { close(); }

bool Recording::close_file() {
  const mcap::Statistics& st = writer_->statistics();
  std::vector<BagTopic> topics;
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (!channel_ids_[i]) continue;
    const auto n = st.channel_message_counts.find(channel_ids_[i]);
    topics.push_back({topics_[i].topic, topics_[i].ros_type, topics_[i].offered_qos_profiles,
                      n == st.channel_message_counts.end() ? 0 : n->second});
  }
  const std::string file = files_.back().substr(files_.back().find_last_of('/') + 1);
  writer_->add_metadata(
      "rosbag2",
      {{"ROS_DISTRO", "humble"},
       {"serialized_metadata", bag_metadata_yaml(file, topics, st.message_start_time, st.message_end_time)}});
  return writer_->close();
}

bool Recording::start() { return open_next_file(); }

std::uint64_t Recording::current_file_bytes() const {
  return writer_ ? writer_->bytes_written() + writer_->pending_bytes() : 0;
}

bool Recording::open_next_file() {
  std::string path;
  for (int tries = 0; tries < 100000; ++tries) {
    path = split_file_path(options_.output, next_index_++);
    if (!exists_(path)) break;
    path.clear();
  }
  if (path.empty()) {
    set_error("no free file name for " + options_.output);
    return false;
  }
  std::string err;
  auto sink = sink_factory_(path, &err);
  if (!sink) {
    set_error(err.empty() ? "cannot create " + path : err);
    return false;
  }
  writer_ = std::make_unique<McapWriter>(std::move(sink), options_.writer);
  files_.push_back(path);
  file_has_messages_ = false;
  channel_ids_.assign(topics_.size(), 0);
  schema_ids_.clear();
  for (std::size_t i = 0; i < topics_.size(); ++i)
    if (!add_channel_to_writer(i)) break;
  if (writer_->failed()) {
    set_error(writer_->error());
    return false;
  }
  return true;
}

bool Recording::add_channel_to_writer(std::size_t i) {
  const RecordedTopic& t = topics_[i];
  auto it = schema_ids_.find(t.ros_type);
  std::uint16_t schema_id = 0;
  if (it != schema_ids_.end()) {
    schema_id = it->second;
  } else {
    std::string missing;
    auto text = definitions_.ros2msg(t.ros_type, &missing);
    if (!text && files_.size() == 1)
      warnings_.push_back("no message definition of " + missing + " (topic " + t.topic +
                          "): its schema is recorded empty");
    schema_id = writer_->add_schema(t.ros_type, "ros2msg", text.value_or(""));
    if (schema_id == 0) {
      set_error(writer_->error());
      return false;
    }
    schema_ids_[t.ros_type] = schema_id;
  }
  const std::uint16_t channel =
      writer_->add_channel(schema_id, t.topic, "cdr", {{"offered_qos_profiles", t.offered_qos_profiles}});
  if (channel == 0) {
    set_error(writer_->error());
    return false;
  }
  channel_ids_[i] = channel;
  return true;
}

int Recording::add_topic(const RecordedTopic& topic) {
  topics_.push_back(topic);
  counters_.emplace_back();
  sequences_.push_back(0);
  channel_ids_.push_back(0);
  const int index = static_cast<int>(topics_.size() - 1);
  if (writer_ && !writer_->failed()) add_channel_to_writer(static_cast<std::size_t>(index));
  return index;
}

bool Recording::write(int topic, TimeNs log_time, TimeNs publish_time, const std::uint8_t* data,
                      std::size_t size) {
  if (topic < 0 || static_cast<std::size_t>(topic) >= topics_.size()) return false;
  TopicCounters& c = counters_[static_cast<std::size_t>(topic)];
  ++c.received;
  if (failed() || !writer_) {
    ++c.dropped;
    return false;
  }
  if (file_has_messages_ &&
      should_split(options_.split, current_file_bytes() + size, file_first_log_time_, log_time)) {
    if (!close_file()) {
      set_error(writer_->error());
      ++c.dropped;
      return false;
    }
    if (!open_next_file()) {
      ++c.dropped;
      return false;
    }
  }
  if (!file_has_messages_) {
    file_first_log_time_ = log_time;
    file_has_messages_ = true;
  }
  mcap::MessageView m;
  m.channel_id = channel_ids_[static_cast<std::size_t>(topic)];
  m.sequence = ++sequences_[static_cast<std::size_t>(topic)];
  m.log_time = static_cast<std::uint64_t>(std::max<TimeNs>(0, log_time));
  m.publish_time =
      static_cast<std::uint64_t>(std::max<TimeNs>(0, publish_time > 0 ? publish_time : log_time));
  m.data = data;
  m.size = size;
  if (!writer_->write(m)) {
    set_error(writer_->error());
    ++c.dropped;
    return false;
  }
  ++c.written;
  return true;
}

bool Recording::flush() {
  if (!writer_ || failed()) return false;
  if (!writer_->flush()) {
    set_error(writer_->error());
    return false;
  }
  return true;
}

bool Recording::close() {
  if (!writer_) return !failed();
  const bool ok = close_file();
  if (!ok && !writer_->error().empty()) set_error(writer_->error());
  writer_.reset();
  return ok && !failed();
}

}  // namespace msl::recorder
