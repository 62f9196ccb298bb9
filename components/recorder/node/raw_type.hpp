// A DDS type support that does not know the type: samples are the serialized payload bytes exactly as
// received (CDR with its 4-byte encapsulation header), so the recorder and player handle any topic whose type
// name they learn at run time.
#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace msl::recorder {

/// One sample: either owned bytes (what a reader takes) or a view of bytes owned elsewhere (what the player
/// writes straight from the mapped file).
struct RawSample {
  std::vector<std::uint8_t> bytes;
  const std::uint8_t* view = nullptr;
  std::size_t view_size = 0;
  const std::uint8_t* data() const { return view ? view : bytes.data(); }
  std::size_t size() const { return view ? view_size : bytes.size(); }
};

/// Registered under the real DDS type name ("sensor_msgs::msg::dds_::Image_"), so endpoints match the typed
/// ones of other processes. Unkeyed, not plain (no data sharing), no type object.
class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawPubSubType(const std::string& dds_type_name);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace msl::recorder
