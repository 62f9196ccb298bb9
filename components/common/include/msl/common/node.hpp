// The one DDS runtime every process uses: a participant, typed publishers and subscriptions with ROS 2 naming
// and QoS, readers and timers served on the node's own thread (a WaitSet, so user callbacks never run on Fast
// DDS threads), a /diagnostics heartbeat and an orderly shutdown.
#pragma once

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "msl/common/log.hpp"
#include "msl/common/params.hpp"
#include "msl/common/time.hpp"
#include "msl/common/topics.hpp"
#include "msl/security/security.hpp"

namespace msl::runtime {

/// How a node joins DDS. Parameters under `node.` in every component's YAML (declare_node_options).
struct NodeOptions {
  std::string name;                   ///< node name; participant name and diagnostics name
  std::string ns;                     ///< ROS namespace, e.g. "/robot1" ("" = none)
  int domain_id = 0;                  ///< DDS domain; default ROS_DOMAIN_ID when set
  std::string transport = "default";  ///< default (SHM + UDPv4) | udp | shm | profile (XML default)
  bool localhost_only = false;        ///< UDP on 127.0.0.1 only
  std::uint32_t shm_segment_bytes =
      16u << 20;  ///< SHM segment; 1 MB images need far more than the 512 KiB default
  std::uint32_t udp_buffer_bytes = 4u << 20;  ///< UDP socket buffers; 4 MiB keeps 640x480 frames at 30 fps
  double diagnostics_period_s = 1.0;          ///< /diagnostics heartbeat period
  std::string enclave;  ///< DDS Security enclave ("" = "/<namespace>/<node name>"), announced in USER_DATA
  /// With DDS Security: a participant discovered this long ago that is neither authenticated nor refused
  /// makes the node re-create its participant (Fast DDS 2.9 can lose a handshake for good); 0 = never.
  double handshake_timeout_s = 6.0;
  /// A subscription that was receiving, went silent, and got a new writer that sends nothing this long makes
  /// the node re-create its participant (Fast DDS 2.9's shared memory can stay stuck after the previous
  /// writer's process was killed with SIGKILL); in a process msl-launch respawned (MSL_RESPAWN set), any
  /// matched writer that sends nothing this long does (the killed process's shared memory, the other way
  /// round). 0 = never.
  double stream_timeout_s = 3.0;
  std::optional<security::Settings>
      security;  ///< DDS Security; unset: the ROS_SECURITY_* environment (SROS2)
  /// The enclave's files checked and chosen (load_parameters does it, so a bad keystore is a configuration
  /// error); unset: the participant resolves them itself.
  std::optional<security::Resolution> resolved_security;
};

/// The node's enclave: `enclave`, else "/<namespace>/<node name>".
std::string enclave_of(const NodeOptions& options);
/// Resolves options->security for the node's enclave into options->resolved_security (a Permissive fallback's
/// warning on stderr). Throws security::SecurityError (Enforce, unusable files) naming the file.
void resolve_security(NodeOptions* options);

/// Participant QoS for `options` (name, USER_DATA enclave, transports). Shared with components that open a
/// raw participant of their own (the recorder).
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const NodeOptions& options,
                                                             const std::string& name);
/// Creates a participant with participant_qos(options, name). `recreation` counts the earlier participants of
/// this node: a re-created participant, or the first one in a process msl-launch respawned (MSL_RESPAWN),
/// takes a participant id from 30 up, so that its ports are not those of a participant killed before it (see
/// node.cpp). Throws std::runtime_error naming the domain if no participant can be created.
eprosima::fastdds::dds::DomainParticipant* create_domain_participant(
    const NodeOptions& options, const std::string& name, int recreation,
    eprosima::fastdds::dds::DomainParticipantListener* listener,
    const eprosima::fastdds::dds::StatusMask& mask);
/// DDS type name of ros_discovery_info (kGraphTopic), for raw endpoints on it.
std::string graph_type_name();
/// CDR (with its encapsulation) of a ros_discovery_info sample of `participant` hosting no ROS node: what a
/// raw participant of ours (the recorder's, the player's) announces.
std::vector<std::uint8_t> graph_sample_without_nodes(const eprosima::fastrtps::rtps::GUID_t& participant);
/// Our QoS in Fast DDS terms, plus the memory policy and data-sharing choice every endpoint uses.
void apply_qos(const Qos& qos, eprosima::fastdds::dds::DataWriterQos* out);
void apply_qos(const Qos& qos, eprosima::fastdds::dds::DataReaderQos* out);

/// Declares the `node.*` parameters bound to `options` (defaults: the struct's, domain from ROS_DOMAIN_ID).
void declare_node_options(params::ParameterSet& params, NodeOptions* options);

/// Exit code of a process whose configuration is wrong: the launcher does not respawn it.
inline constexpr int kConfigurationErrorExit = 2;

/// Standard process start: parses `--config FILE`, repeated `--set key=value`, `--help`, `--check-params`;
/// loads the component parameters plus `node.*`, then runs `finish` (the component's own checks and derived
/// values: files it needs, combinations of keys; it throws std::exception with the reason). Returns an exit
/// code when the process should stop now (help printed or `--check-params` passed: 0; bad arguments or
/// configuration: kConfigurationErrorExit, with the reason on stderr), std::nullopt to go on.
/// `--check-params` never touches DDS or devices: msl-launch runs it for every process before it starts any.
std::optional<int> load_parameters(int argc, char** argv, params::ParameterSet& params, NodeOptions* options,
                                   const std::function<void()>& finish = {});

/// diagnostic_msgs/DiagnosticStatus levels.
enum class Level : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

/// The node's status and counters, published by the heartbeat. Use from the node thread only.
class Diagnostics {
 public:
  void set_status(Level level, std::string message);
  void set(const std::string& key, std::string value);
  void increment(const std::string& key, std::uint64_t n = 1);
  std::uint64_t counter(const std::string& key) const;
  Level level() const { return level_; }
  const std::string& message() const { return message_; }
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  Level level_ = Level::kOk;
  std::string message_ = "starting";
  std::map<std::string, std::string> values_;
  std::map<std::string, std::uint64_t> counters_;
  friend class Node;
};

/// The type support a node registers for PubSubType. fastddsgen's deserialize catches only fastcdr's
/// NotEnoughMemoryException: any other malformed payload from the network (a bool byte of 2, an unknown
/// encapsulation, a sequence longer than memory) threw out of take_next_sample and terminated the node. Here
/// it is a dropped sample, as Fast DDS drops every sample that does not deserialize.
template <class PubSubType>
class ReceivedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {
      return false;
    }
  }
};

/// Metadata of a received sample.
struct SampleMeta {
  TimeNs source_time = 0;     ///< writer's source timestamp
  TimeNs reception_time = 0;  ///< local reception timestamp
};

template <class PubSubType>
class Publisher {
 public:
  using Message = typename PubSubType::type;
  /// `writer` is the node's slot for the writer (the node replaces it when it re-creates its participant).
  explicit Publisher(std::shared_ptr<eprosima::fastdds::dds::DataWriter*> writer)
      : writer_(std::move(writer)) {}
  /// Writes one sample; false (and counted) when DDS refuses it.
  bool publish(const Message& message) {
    const bool ok = (*writer_)->write(const_cast<Message*>(&message));
    ok ? ++published_ : ++failed_;
    return ok;
  }
  /// Number of matched subscriptions right now.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    (*writer_)->get_publication_matched_status(status);
    return status.current_count;
  }
  std::uint64_t published() const { return published_; }
  std::uint64_t failed() const { return failed_; }

 private:
  std::shared_ptr<eprosima::fastdds::dds::DataWriter*> writer_;
  std::uint64_t published_ = 0;
  std::uint64_t failed_ = 0;
};

class Node {
 public:
  explicit Node(NodeOptions options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// A publisher on ROS topic `name` (under the node namespace) with the topic's QoS.
  template <class PubSubType>
  std::shared_ptr<Publisher<PubSubType>> create_publisher(const std::string& name, const Qos& qos) {
    auto writer = make_writer(name, qos, [] { return std::make_unique<ReceivedType<PubSubType>>(); });
    return std::make_shared<Publisher<PubSubType>>(std::move(writer));
  }
  template <class PubSubType>
  std::shared_ptr<Publisher<PubSubType>> create_publisher(const TopicSpec& topic) {
    return create_publisher<PubSubType>(topic.name, topic.qos);
  }

  /// Calls `callback` on the node thread (inside spin) for every sample received on ROS topic `name`.
  template <class PubSubType>
  void create_subscription(
      const std::string& name, const Qos& qos,
      std::function<void(const typename PubSubType::type&, const SampleMeta&)> callback) {
    auto sub = std::make_unique<TypedSubscription<PubSubType>>(std::move(callback));
    sub->ros_name = name;
    sub->qos = qos;
    sub->type = [] { return std::make_unique<ReceivedType<PubSubType>>(); };
    add_subscription(std::move(sub));
  }
  template <class PubSubType>
  void create_subscription(
      const TopicSpec& topic,
      std::function<void(const typename PubSubType::type&, const SampleMeta&)> callback) {
    create_subscription<PubSubType>(topic.name, topic.qos, std::move(callback));
  }

  /// Calls `callback` on the node thread every `period_s` seconds (wall clock), first after one period.
  void create_timer(double period_s, std::function<void()> callback);
  /// Calls `callback` once per wake-up after every subscription was drained, when any sample was taken.
  /// Readers are drained one after the other, and again until a round finds them all empty (at most 16
  /// more rounds): a node that fuses several streams in stamp order takes their samples in the callbacks and
  /// fuses here, so that after a stall (the node descheduled for 100 ms, even between two readers) one
  /// stream's backlog does not run ahead of the others'.
  void set_drained_callback(std::function<void()> callback) { drained_ = std::move(callback); }

  /// Serves subscriptions and timers until request_shutdown(); then publishes a final diagnostics status.
  void spin();
  /// Serves what is ready, waiting at most `timeout`; false once shutdown was requested.
  bool spin_once(std::chrono::nanoseconds timeout);
  /// Thread-safe (signal watcher, other threads): spin() returns soon after.
  void request_shutdown();
  bool ok() const { return !shutdown_.load(); }

  Diagnostics& diagnostics() { return diagnostics_; }
  const Logger& log() const { return log_; }
  const NodeOptions& options() const { return options_; }
  /// Wall clock (CLOCK_REALTIME) in ns: stamps for samples this node originates. Core code never calls it.
  static TimeNs now();
  /// The participant, for components that need raw DDS (the recorder).
  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  /// DDS topic name of a ROS topic under this node's namespace.
  std::string topic_name(const std::string& ros_name) const { return dds_topic_name(options_.ns, ros_name); }
  /// Publishes the diagnostics now (the heartbeat does it every period).
  void publish_diagnostics();
  /// A new participant (a new GUID, so new discovery and handshakes) with every writer and reader of the
  /// node; publishers and subscriptions stay valid. Samples in flight are lost.
  void recreate_participant();

 private:
  using TypeFactory = std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()>;
  struct Subscription {
    virtual ~Subscription() = default;
    virtual std::size_t drain() = 0;
    std::string ros_name;
    Qos qos;
    TypeFactory type;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    // For the stuck-stream check (updated every spin, so their order is the order of events): when a sample
    // last came, how many writers ever matched and are matched now, when one last matched.
    std::optional<std::chrono::steady_clock::time_point> last_sample;
    std::int32_t writers_matched = 0;
    std::int32_t writers_now = 0;
    std::optional<std::chrono::steady_clock::time_point> writer_matched_at;
  };
  /// What re-creates a writer with the participant.
  struct WriterSpec {
    std::string ros_name;
    Qos qos;
    TypeFactory type;
    std::shared_ptr<eprosima::fastdds::dds::DataWriter*> slot;
  };
  template <class PubSubType>
  struct TypedSubscription : Subscription {
    using Message = typename PubSubType::type;
    explicit TypedSubscription(std::function<void(const Message&, const SampleMeta&)> cb)
        : callback(std::move(cb)) {}
    std::size_t drain() override {
      std::size_t n = 0;
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) ==
             eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++n;
        callback(sample, SampleMeta{to_ns(info.source_timestamp), to_ns(info.reception_timestamp)});
      }
      return n;
    }
    std::function<void(const Message&, const SampleMeta&)> callback;
    Message sample;  // reused: images are not reallocated per frame
  };
  struct Timer {
    std::chrono::steady_clock::duration period;
    std::chrono::steady_clock::time_point next;
    std::function<void()> callback;
  };

  static TimeNs to_ns(const eprosima::fastrtps::rtps::Time_t& t);
  eprosima::fastdds::dds::Topic* find_or_create_topic(
      const std::string& dds_name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type);
  /// ros_discovery_info (rmw_dds_common): this participant's GID and the node with its endpoints' GIDs, so
  /// `ros2 node list/info` and `ros2 topic info -v` see the node. Republished at every new endpoint.
  void publish_graph();
  std::shared_ptr<eprosima::fastdds::dds::DataWriter*> make_writer(const std::string& ros_name,
                                                                   const Qos& qos, TypeFactory type);
  eprosima::fastdds::dds::DataWriter* create_writer(const WriterSpec& spec);
  /// Why an endpoint may have been refused (": the enclave's permissions ..." with DDS Security), else "".
  std::string refusal(const char* action) const;
  eprosima::fastdds::dds::DataReader* create_reader(const Subscription& sub);
  void add_subscription(std::unique_ptr<Subscription> sub);
  /// Participant, publisher, subscriber and the graph writer (the constructor, and a re-creation).
  void create_participant();
  /// Deletes every DDS entity and the participant (the destructor, and a re-creation).
  void delete_participant();
  /// recreate_participant() when a peer's DDS Security handshake is stuck or a stream is (see
  /// stream_timeout_s); checked once a second from spin_once, at most kMaxRecreations times in all.
  void recover_stuck_participant();
  /// Takes every reader's samples into its callback and updates its matched writers and last sample time;
  /// returns how many samples.
  std::size_t drain_subscriptions();
  /// Why the participant needs re-creating, or "" (each cause).
  std::string stuck_handshake(std::chrono::steady_clock::time_point now) const;
  std::string stuck_stream(std::chrono::steady_clock::time_point now) const;

  NodeOptions options_;
  Logger log_;
  Diagnostics diagnostics_;
  std::atomic<bool> shutdown_{false};
  struct ParticipantListener;  // participant discovery and authentication (a PeerWatch), on DDS threads
  std::unique_ptr<ParticipantListener> peers_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition wake_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::vector<Timer> timers_;
  std::function<void()> drained_;
  struct DiagnosticsWriter;
  std::unique_ptr<DiagnosticsWriter> diagnostics_writer_;
  eprosima::fastdds::dds::DataWriter* graph_writer_ = nullptr;
  std::vector<WriterSpec> writers_;
  int recreations_ = 0;
  bool respawned_ = false;  // MSL_RESPAWN: started by msl-launch into a running system
  std::chrono::steady_clock::time_point next_recovery_check_{};
  std::vector<eprosima::fastrtps::rtps::GUID_t> reader_guids_, writer_guids_;
};

}  // namespace msl::runtime
