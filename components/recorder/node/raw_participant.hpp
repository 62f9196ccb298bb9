// A DDS participant of its own for raw (type-agnostic) endpoints. The node's participant already registers
// typed supports for some names (DiagnosticArray for /diagnostics); a raw support cannot share a type name
// with them in one participant, so recorder and player keep their raw readers and writers here.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <mutex>
#include <string>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/recorder/qos_profile.hpp"

namespace msl::recorder {

/// A remote DDS writer seen by discovery.
struct DiscoveredWriter {
  std::string topic_name;  ///< DDS name, "rt/camera/image_raw"
  std::string type_name;   ///< DDS type name
  OfferedQos qos;
  bool removed = false;
};

class RawParticipant : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// Same domain and transports as the node (options.transport, SHM segment, UDP buffers).
  RawParticipant(const runtime::NodeOptions& options, const std::string& name);
  ~RawParticipant() override;
  RawParticipant(const RawParticipant&) = delete;
  RawParticipant& operator=(const RawParticipant&) = delete;

  /// Writers discovered since the last call (thread-safe).
  std::vector<DiscoveredWriter> take_discoveries();

  eprosima::fastdds::dds::DataReader* create_reader(const std::string& topic_name,
                                                    const std::string& type_name, const Qos& qos,
                                                    eprosima::fastdds::dds::DataReaderListener* listener);
  eprosima::fastdds::dds::DataWriter* create_writer(const std::string& topic_name,
                                                    const std::string& type_name, const Qos& qos);
  void delete_reader(eprosima::fastdds::dds::DataReader* reader);
  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name, const std::string& type_name);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::vector<DiscoveredWriter> discovered_;
};

}  // namespace msl::recorder
