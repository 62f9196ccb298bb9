// msl_slow_reader: a reader of /camera/image_raw (best effort, as the detector reads it) whose participant
// learns of the player's writers late: its UDP transport loses every announcement of them (SEDP DATA(w)) from
// the participant named "*_raw" (the player's) for delay_s after the first, as a lost discovery packet on a
// loaded machine or the wifi would, and Fast DDS repairs that at the player's next heartbeat. The player has
// matched this reader long before, and every image it writes meanwhile is dropped here unless it waits. With
// graph=true it also reads ros_discovery_info, as every ROS 2 participant (and every msl node) does.
// Prints "slow_reader: received N" once no image came for idle_s after the first, then exits 0 (1: none
// came within timeout_s).
#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>

#include "msl/common/node.hpp"
#include "msl/common/signals.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::octet;

/// The player's participant (from discovery) and the drops made so far; shared by listener and transport.
struct LossState {
  std::mutex mutex;
  GuidPrefix_t player = eprosima::fastrtps::rtps::c_GuidPrefix_Unknown;
  std::optional<std::chrono::steady_clock::time_point> first_drop;
  std::atomic<int> dropped{0};
  double delay_s = 1.5;
};

/// True for an RTPS message from `from` with a DATA or DATA_FRAG of the SEDP publications writer (entity
/// 0x000003c2): a participant's announcement of its writers.
bool announces_writers(const octet* b, std::uint32_t n, const GuidPrefix_t& from) {
  if (n < 20 || std::memcmp(b, "RTPS", 4) != 0 || std::memcmp(b + 8, from.value, 12) != 0) return false;
  for (std::uint32_t i = 20; i + 4 <= n;) {
    const octet id = b[i];
    const bool little = (b[i + 1] & 1) != 0;
    const std::uint32_t length = little ? b[i + 2] | b[i + 3] << 8 : b[i + 2] << 8 | b[i + 3];
    const octet* writer = b + i + 4 + 8;  // DATA / DATA_FRAG: extra flags, inline QoS offset, reader id
    if ((id == 0x15 || id == 0x16) && i + 4 + 12 <= n && writer[0] == 0 && writer[1] == 0 && writer[2] == 3 &&
        writer[3] == 0xc2)
      return true;
    if (length == 0) break;
    i += 4 + length;
  }
  return false;
}

struct LosingDescriptor : frtps::ChainingTransportDescriptor {
  LosingDescriptor(std::shared_ptr<frtps::TransportDescriptorInterface> low, std::shared_ptr<LossState> s)
      : ChainingTransportDescriptor(std::move(low)), state(std::move(s)) {}
  frtps::TransportInterface* create_transport() const override;
  std::shared_ptr<LossState> state;
};

/// UDP that loses the player's writer announcements for delay_s after the first: the lost packet the player
/// has to survive. Fast DDS repairs it at the player's next heartbeat after that.
class LosingTransport : public frtps::ChainingTransport {
 public:
  explicit LosingTransport(const LosingDescriptor& d)
      : ChainingTransport(d), descriptor_(d), state_(d.state) {}
  frtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }
  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, std::uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low->send(buffer, size, begin, end, timeout);
  }
  void receive(frtps::TransportReceiverInterface* next, const octet* buffer, std::uint32_t size,
               const eprosima::fastrtps::rtps::Locator_t& local,
               const eprosima::fastrtps::rtps::Locator_t& remote) override {
    if (drop(buffer, size)) return;
    next->OnDataReceived(buffer, size, local, remote);
  }

 private:
  bool drop(const octet* buffer, std::uint32_t size) {
    std::lock_guard<std::mutex> lock(state_->mutex);
    if (!announces_writers(buffer, size, state_->player)) return false;
    const auto now = std::chrono::steady_clock::now();
    if (!state_->first_drop) state_->first_drop = now;
    if (now - *state_->first_drop > std::chrono::duration<double>(state_->delay_s)) return false;
    ++state_->dropped;
    return true;
  }
  LosingDescriptor descriptor_;
  std::shared_ptr<LossState> state_;
};

frtps::TransportInterface* LosingDescriptor::create_transport() const { return new LosingTransport(*this); }

/// Learns the player's participant: the one named "*_raw".
class PlayerFinder : public fdds::DomainParticipantListener {
 public:
  explicit PlayerFinder(std::shared_ptr<LossState> state) : state_(std::move(state)) {}
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string name = info.info.m_participantName.to_string();
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
        name.size() < 4 || name.compare(name.size() - 4, 4, "_raw") != 0)
      return;
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->player = info.info.m_guid.guidPrefix;
  }

 private:
  std::shared_ptr<LossState> state_;
};

class Counter : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&image_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) count.fetch_add(1);
  }
  std::atomic<std::uint64_t> count{0};

 private:
  sensor_msgs::msg::Image image_;
};

}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  double delay_s = 1.5, idle_s = 2.0, timeout_s = 60.0;
  bool graph = true;
  msl::params::ParameterSet params("slow_reader");
  params.declare("delay_s", &delay_s, "how late the player's writers are discovered [s]").range(0, 60);
  params.declare("idle_s", &idle_s, "exit once no image came for this long after the first [s]")
      .range(0.1, 60);
  params.declare("timeout_s", &timeout_s, "exit 1 if no image came by then [s]").range(1, 600);
  params.declare("graph", &graph, "read ros_discovery_info like a ROS 2 participant");
  msl::runtime::NodeOptions options;
  options.name = "slow_reader";
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;
  std::atomic<bool> stop{false};
  const auto on_signal = signals.on_signal([&stop](int) { stop = true; });

  auto state = std::make_shared<LossState>();
  state->delay_s = delay_s;
  PlayerFinder finder(state);
  Counter counter;
  fdds::DomainParticipantQos pqos = msl::runtime::participant_qos(options, "slow_reader");
  auto udp = std::make_shared<frtps::UDPv4TransportDescriptor>();
  pqos.transport().use_builtin_transports = false;  // UDP only, so every message passes the loss
  pqos.transport().user_transports = {std::make_shared<LosingDescriptor>(udp, state)};
  auto* participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(options.domain_id), pqos, &finder, fdds::StatusMask::none());
  if (!participant) {
    std::fprintf(stderr, "slow_reader: cannot create a participant\n");
    return 1;
  }
  auto* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  const auto add_reader = [&](fdds::TopicDataType* type, const std::string& topic_name, const msl::Qos& qos,
                              fdds::DataReaderListener* listener) {
    fdds::TypeSupport support(type);
    support.register_type(participant);
    auto* topic = participant->create_topic(topic_name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReaderQos reader_qos = subscriber->get_default_datareader_qos();
    msl::runtime::apply_qos(qos, &reader_qos);
    subscriber->create_datareader(topic, reader_qos, listener,
                                  listener ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
  };
  msl::Qos image_qos = msl::topics::kImageRaw.qos;
  image_qos.depth = 1000;  // the listener takes every sample; depth only guards against a slow take
  add_reader(new sensor_msgs::msg::ImagePubSubType(), msl::dds_topic_name("", msl::topics::kImageRaw.name),
             image_qos, &counter);
  // Also /diagnostics, the other topic the test plays (its writer is the player's first).
  add_reader(new diagnostic_msgs::msg::DiagnosticArrayPubSubType(),
             msl::dds_topic_name("", msl::topics::kDiagnostics.name), msl::topics::kDiagnostics.qos, nullptr);
  if (graph)
    add_reader(new rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType(), msl::kGraphTopic, msl::kGraphQos,
               nullptr);
  std::printf("slow_reader: ready\n");
  std::fflush(stdout);

  const auto t0 = std::chrono::steady_clock::now();
  auto last_change = t0;
  std::uint64_t last = 0;
  int rc = 0;
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto now = std::chrono::steady_clock::now();
    const std::uint64_t n = counter.count.load();
    if (n != last) {
      last = n;
      last_change = now;
    }
    if (n > 0 && now - last_change > std::chrono::duration<double>(idle_s)) break;
    if (n == 0 && now - t0 > std::chrono::duration<double>(timeout_s)) {
      rc = 1;
      break;
    }
  }
  std::printf("slow_reader: dropped %d announcements of the player's writers\n", state->dropped.load());
  std::printf("slow_reader: received %llu\n", static_cast<unsigned long long>(counter.count.load()));
  std::fflush(stdout);
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return rc;
}
