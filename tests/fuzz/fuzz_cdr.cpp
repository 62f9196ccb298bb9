// libFuzzer: the CDR of each message type our nodes receive, deserialised as a reader does (the type support
// the runtime registers, from a serialized payload with its encapsulation header), then serialised back. The
// first byte picks the type. A malformed payload is a dropped sample, never an exception or a crash.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <builtin_interfaces/msg/TimePubSubTypes.h>
#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <msl_msgs/msg/BallStatePubSubTypes.h>
#include <msl_msgs/msg/BallObservationArrayPubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include "msl/common/node.hpp"

namespace {

template <class PubSubType>
void round_trip(const std::uint8_t* data, std::size_t size) {
  msl::runtime::ReceivedType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename PubSubType::type message;
  if (!type.deserialize(&payload, &message)) return;
  const std::uint32_t out_size = type.getSerializedSizeProvider(&message)();
  eprosima::fastrtps::rtps::SerializedPayload_t out(out_size);
  (void)type.serialize(&message, &out);
}

using Fn = void (*)(const std::uint8_t*, std::size_t);
const Fn kTypes[] = {
    round_trip<sensor_msgs::msg::ImagePubSubType>,
    round_trip<sensor_msgs::msg::CameraInfoPubSubType>,
    round_trip<sensor_msgs::msg::ImuPubSubType>,
    round_trip<sensor_msgs::msg::JointStatePubSubType>,
    round_trip<msl_msgs::msg::BallCandidateArrayPubSubType>,
    round_trip<msl_msgs::msg::BallTrackArrayPubSubType>,
    round_trip<msl_msgs::msg::BallStatePubSubType>,
    round_trip<nav_msgs::msg::OdometryPubSubType>,
    round_trip<tf2_msgs::msg::TFMessagePubSubType>,
    round_trip<visualization_msgs::msg::MarkerArrayPubSubType>,
    round_trip<diagnostic_msgs::msg::DiagnosticArrayPubSubType>,
    round_trip<rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType>,
    round_trip<msl_msgs::msg::BallObservationArrayPubSubType>,  // last: the seeds' first bytes keep their types
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  kTypes[data[0] % std::size(kTypes)](data + 1, size - 1);
  return 0;
}
