#include "raw_type.hpp"

#include <cstring>

namespace msl::recorder {

using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(const std::string& dds_type_name) {
  setName(dds_type_name.c_str());
  // Initial payload size only: readers and writers use PREALLOCATED_WITH_REALLOC and grow per sample.
  m_typeSize = 4096;
  m_isGetKeyDefined = false;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* s = static_cast<const RawSample*>(data);
  const std::size_t n = s->size();
  if (n < 4 || n > payload->max_size) return false;
  std::memcpy(payload->data, s->data(), n);
  payload->length = static_cast<uint32_t>(n);
  // Encapsulation id 0x0000 CDR_BE, 0x0001 CDR_LE (big-endian 16-bit in the header).
  payload->encapsulation = s->data()[1] == 0 ? CDR_BE : CDR_LE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->view = nullptr;
  s->view_size = 0;
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto* s = static_cast<const RawSample*>(data);
  return [s]() { return static_cast<uint32_t>(s->size()); };
}

}  // namespace msl::recorder
