// A DDS participant of its own for raw (type-agnostic) endpoints. The node's participant already registers
// typed supports for some names (DiagnosticArray for /diagnostics); a raw support cannot share a type name
// with them in one participant, so recorder and player keep their raw readers and writers here.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <mutex>
#include <string>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/common/peer_watch.hpp"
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

  /// Creates a reader (writer) into *slot, and again into *slot whenever the participant is re-created: the
  /// slot must stay where it is until delete_reader(slot) or the end of this object.
  void create_reader(const std::string& topic_name, const std::string& type_name, const Qos& qos,
                     eprosima::fastdds::dds::DataReaderListener* listener,
                     eprosima::fastdds::dds::DataReader** slot);
  /// `listener` (optional) gets the writer's publication-matched events.
  void create_writer(const std::string& topic_name, const std::string& type_name, const Qos& qos,
                     eprosima::fastdds::dds::DataWriter** slot,
                     eprosima::fastdds::dds::DataWriterListener* listener = nullptr);
  void delete_reader(eprosima::fastdds::dds::DataReader** slot);
  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  /// With DDS Security: when a peer is neither authenticated nor refused options.handshake_timeout_s after
  /// its discovery (see PeerWatch), a new participant with every reader and writer; returns the peer then.
  /// Call from the thread that uses the slots, about once a second.
  std::optional<std::string> recover_stuck_handshake();
  const runtime::PeerWatch& peers() const { return peers_; }

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif

 private:
  struct Endpoint {
    std::string topic_name, type_name;
    Qos qos;
    eprosima::fastdds::dds::DataReaderListener* listener = nullptr;
    eprosima::fastdds::dds::DataReader** reader = nullptr;  // one of reader / writer
    eprosima::fastdds::dds::DataWriter** writer = nullptr;
    eprosima::fastdds::dds::DataWriterListener* writer_listener = nullptr;
  };
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name, const std::string& type_name);
  void create_participant();
  /// clear_slots: stop the readers' listeners first and null every slot (a re-creation).
  void delete_participant(bool clear_slots);
  void create(const Endpoint& e);

  runtime::NodeOptions options_;
  std::string name_;
  runtime::PeerWatch peers_;
  std::vector<Endpoint> endpoints_;
  int recreations_ = 0;

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::vector<DiscoveredWriter> discovered_;
  eprosima::fastdds::dds::DataReader* graph_reader_ = nullptr;  // see the constructor
};

}  // namespace msl::recorder
