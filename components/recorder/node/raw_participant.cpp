#include "raw_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <stdexcept>

#include "raw_type.hpp"

namespace msl::recorder {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawParticipant::RawParticipant(const runtime::NodeOptions& options, const std::string& name) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::StatusMask mask = dds::StatusMask::none();
  participant_ =
      factory->create_participant(options.domain_id, runtime::participant_qos(options, name), this, mask);
  if (!participant_)
    throw std::runtime_error("cannot create a DDS participant on domain " +
                             std::to_string(options.domain_id));
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");
}

RawParticipant::~RawParticipant() {
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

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

dds::DataReader* RawParticipant::create_reader(const std::string& topic_name, const std::string& type_name,
                                               const Qos& qos, dds::DataReaderListener* listener) {
  auto* t = topic(topic_name, type_name);
  dds::DataReaderQos rqos = subscriber_->get_default_datareader_qos();
  runtime::apply_qos(qos, &rqos);
  auto* reader = subscriber_->create_datareader(t, rqos, listener, dds::StatusMask::data_available());
  if (!reader) throw std::runtime_error("cannot create a DDS reader on " + topic_name);
  return reader;
}

dds::DataWriter* RawParticipant::create_writer(const std::string& topic_name, const std::string& type_name,
                                               const Qos& qos) {
  auto* t = topic(topic_name, type_name);
  dds::DataWriterQos wqos = publisher_->get_default_datawriter_qos();
  runtime::apply_qos(qos, &wqos);
  auto* writer = publisher_->create_datawriter(t, wqos);
  if (!writer) throw std::runtime_error("cannot create a DDS writer on " + topic_name);
  return writer;
}

void RawParticipant::delete_reader(dds::DataReader* reader) { subscriber_->delete_datareader(reader); }

}  // namespace msl::recorder
