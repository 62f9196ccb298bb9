#include "raw_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <stdexcept>

#include "raw_type.hpp"

namespace msl::recorder {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawParticipant::RawParticipant(const runtime::NodeOptions& options, const std::string& name)
    : options_(options), name_(name) {
  create_participant();
  // As the node's participant does (see Node::create_participant): a player's acknowledgement that this
  // participant has matched its writers, so that the recorder gets a replay's first samples too.
  create_reader(kGraphTopic, runtime::graph_type_name(), kGraphQos, nullptr, &graph_reader_);
}

// The slots may be gone already (members of the caller destroyed before this): not touched here.
RawParticipant::~RawParticipant() { delete_participant(false); }

void RawParticipant::create_participant() {
  participant_ =
      runtime::create_domain_participant(options_, name_, recreations_, this, dds::StatusMask::none());
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");
}

void RawParticipant::delete_participant(bool clear_slots) {
  for (auto& e : endpoints_) {
    if (clear_slots && e.reader && *e.reader) (*e.reader)->set_listener(nullptr);
  }
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  if (!clear_slots) return;
  for (auto& e : endpoints_) {
    if (e.reader) *e.reader = nullptr;
    if (e.writer) *e.writer = nullptr;
  }
}

std::optional<std::string> RawParticipant::recover_stuck_handshake() {
  const auto& sec = options_.resolved_security;
  if (!sec || !sec->files || options_.handshake_timeout_s <= 0 ||
      recreations_ >= runtime::PeerWatch::kMaxRecreations)
    return {};
  auto peer = peers_.stuck(std::chrono::steady_clock::now(), options_.handshake_timeout_s);
  if (!peer) return {};
  ++recreations_;
  delete_participant(true);
  peers_.clear();
  create_participant();
  for (const auto& e : endpoints_) create(e);
  return peer;
}

void RawParticipant::on_participant_discovery(dds::DomainParticipant*,
                                              eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  peers_.on_discovery(info);
}

#if HAVE_SECURITY
void RawParticipant::onParticipantAuthentication(
    dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  peers_.on_authentication(info);
}
#endif

void RawParticipant::on_publisher_discovery(dds::DomainParticipant*,
                                            eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status != Status::DISCOVERED_WRITER && info.status != Status::REMOVED_WRITER) return;
  DiscoveredWriter w;
  w.topic_name = info.info.topicName().to_string();
  w.type_name = info.info.typeName().to_string();
  const auto& q = info.info.m_qos;
  w.qos.reliability = q.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS ? Reliability::kReliable
                                                                            : Reliability::kBestEffort;
  w.qos.durability = q.m_durability.kind == dds::TRANSIENT_LOCAL_DURABILITY_QOS ? Durability::kTransientLocal
                                                                                : Durability::kVolatile;
  w.removed = info.status == Status::REMOVED_WRITER;
  std::lock_guard<std::mutex> lock(mutex_);
  discovered_.push_back(std::move(w));
}

std::vector<DiscoveredWriter> RawParticipant::take_discoveries() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<DiscoveredWriter> out;
  out.swap(discovered_);
  return out;
}

dds::Topic* RawParticipant::topic(const std::string& topic_name, const std::string& type_name) {
  if (!participant_->find_type(type_name).get()) {
    dds::TypeSupport support(new RawPubSubType(type_name));
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register DDS type " + type_name);
  }
  if (auto* existing = participant_->lookup_topicdescription(topic_name)) {
    if (existing->get_type_name() != type_name)
      throw std::runtime_error("topic " + topic_name + " already has type " + existing->get_type_name());
    return dynamic_cast<dds::Topic*>(existing);
  }
  auto* t = participant_->create_topic(topic_name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create DDS topic " + topic_name);
  return t;
}

void RawParticipant::create_reader(const std::string& topic_name, const std::string& type_name,
                                   const Qos& qos, dds::DataReaderListener* listener,
                                   dds::DataReader** slot) {
  Endpoint e{topic_name, type_name, qos, listener, slot, nullptr};
  create(e);
  endpoints_.push_back(e);
}

void RawParticipant::create_writer(const std::string& topic_name, const std::string& type_name,
                                   const Qos& qos, dds::DataWriter** slot,
                                   dds::DataWriterListener* listener) {
  Endpoint e{topic_name, type_name, qos, nullptr, nullptr, slot, listener};
  create(e);
  endpoints_.push_back(e);
}

void RawParticipant::create(const Endpoint& e) {
  auto* t = topic(e.topic_name, e.type_name);
  if (e.reader) {
    dds::DataReaderQos rqos = subscriber_->get_default_datareader_qos();
    runtime::apply_qos(e.qos, &rqos);
    *e.reader = subscriber_->create_datareader(t, rqos, e.listener, dds::StatusMask::data_available());
    if (!*e.reader) throw std::runtime_error("cannot create a DDS reader on " + e.topic_name);
  } else {
    dds::DataWriterQos wqos = publisher_->get_default_datawriter_qos();
    runtime::apply_qos(e.qos, &wqos);
    *e.writer = publisher_->create_datawriter(
        t, wqos, e.writer_listener,
        e.writer_listener ? dds::StatusMask::publication_matched() : dds::StatusMask::none());
    if (!*e.writer) throw std::runtime_error("cannot create a DDS writer on " + e.topic_name);
  }
}

void RawParticipant::delete_reader(dds::DataReader** slot) {
  endpoints_.erase(std::remove_if(endpoints_.begin(), endpoints_.end(),
                                  [slot](const Endpoint& e) { return e.reader == slot; }),
                   endpoints_.end());
  if (*slot) subscriber_->delete_datareader(*slot);
  *slot = nullptr;
}

}  // namespace msl::recorder
