// MCAP records as plain data (MCAP specification, major version 0): opcodes, the records this project writes
// and reads, and the little-endian field encoding. DDS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace msl::recorder::mcap {

/// Leading and trailing magic: 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'.
constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
constexpr std::size_t kMagicSize = 8;
/// opcode (1) + content length (8).
constexpr std::size_t kRecordPrefixSize = 9;

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// A message type description (id != 0).
struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< e.g. "sensor_msgs/msg/Image"
  std::string encoding;  ///< e.g. "ros2msg"
  std::string data;      ///< the definition text
};

/// A stream of messages on one topic.
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;             ///< ROS name, e.g. "/camera/image_raw"
  std::string message_encoding;  ///< e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

/// One message; `data` points into a buffer owned by whoever produced the view.
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< [ns] time the recorder received it
  std::uint64_t publish_time = 0;  ///< [ns] time the publisher sent it (source timestamp)
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// Statistics record (summary section).
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// Chunk Index record (summary section).
struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

/// CRC-32 (IEEE 802.3, the zlib one) of `size` bytes, continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

/// Appends little-endian fields to a byte buffer.
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    out_.insert(out_.end(), p, p + size);
  }
  void string_map(const std::map<std::string, std::string>& m);
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m);
  /// Starts a record: opcode + 8-byte length placeholder; returns the position to pass to end_record.
  std::size_t begin_record(Opcode op);
  /// Fills in the length of the record started at `pos`.
  void end_record(std::size_t pos);
  std::size_t size() const { return out_.size(); }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

/// Reads little-endian fields from a byte range; every read checks the bounds (ok() turns false, values 0).
class Decoder {
 public:
  Decoder(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  std::string str();
  /// `n` bytes; nullptr (and !ok()) when fewer remain.
  const std::uint8_t* bytes(std::size_t n);
  std::map<std::string, std::string> string_map();
  std::map<std::uint16_t, std::uint64_t> u16_u64_map();
  bool ok() const { return ok_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* position() const { return p_; }

 private:
  std::uint64_t get(int n);
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  bool ok_ = true;
};

Schema decode_schema(Decoder& d);
Channel decode_channel(Decoder& d);
Statistics decode_statistics(Decoder& d);
ChunkIndex decode_chunk_index(Decoder& d);
void encode_chunk_index(Encoder& e, const ChunkIndex& c);
void encode_schema(Encoder& e, const Schema& s);
void encode_channel(Encoder& e, const Channel& c);

}  // namespace msl::recorder::mcap
