// MCAP writer: chunked (uncompressed by default, as rosbag2; zstd or lz4 on request), message indexes after
// every chunk, Metadata records at close, summary (schemas, channels, chunk indexes, metadata indexes,
// statistics), summary offsets and footer at close. A
// chunk reaches the sink when it is full or at flush(), as one contiguous block of complete records, so a
// file cut off at any point (SIGKILL, full disk) is readable by a streaming reader up to the last flushed
// chunk. DDS-free; never reads a clock.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "msl/recorder/byte_sink.hpp"
#include "msl/recorder/compression.hpp"
#include "msl/recorder/mcap_types.hpp"

namespace msl::recorder {

struct McapWriterOptions {
  std::string profile = "ros2";             ///< Header profile (rosbag2: "ros2")
  std::string library = "msl_recorder";     ///< Header library string
  std::size_t chunk_size_bytes = 4u << 20;  ///< a chunk is written once its records reach this size [bytes]
  Compression compression = Compression::kNone;  ///< of each chunk's records (rosbag2's default: none)
};

class McapWriter {
 public:
  /// Writes magic and Header at once; check failed() afterwards.
  McapWriter(std::unique_ptr<ByteSink> sink, McapWriterOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Writes a Schema record; returns its id (1, 2, ...), 0 after a failure.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Writes a Channel record; returns its id (1, 2, ...), 0 after a failure.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  /// Adds a message to the current chunk (written when full). `message.channel_id` must come from
  /// add_channel.
  bool write(const mcap::MessageView& message);
  /// A Metadata record (name, key-value pairs), written at close() after the last chunk and indexed in the
  /// summary (rosbag2: "rosbag2" with the bag's serialized metadata.yaml).
  void add_metadata(const std::string& name, std::map<std::string, std::string> metadata);
  /// Writes the current chunk and its message indexes now.
  bool flush();
  /// flush(), then Data End, summary, summary offsets, footer and magic; closes the sink. Idempotent.
  bool close();

  bool failed() const { return failed_; }
  /// Why the writer failed ("write to FILE failed: No space left on device"), empty when it did not.
  const std::string& error() const { return error_; }
  /// Bytes accepted by the sink.
  std::uint64_t bytes_written() const { return offset_; }
  /// Bytes of the chunk not yet written.
  std::size_t pending_bytes() const { return chunk_.size(); }
  const mcap::Statistics& statistics() const { return stats_; }
  const std::string& name() const { return sink_->name(); }

 private:
  bool emit(const void* data, std::size_t size);
  bool emit_data(const std::vector<std::uint8_t>& bytes) { return emit(bytes.data(), bytes.size()); }
  void fail();

  std::unique_ptr<ByteSink> sink_;
  McapWriterOptions options_;
  bool failed_ = false;
  bool closed_ = false;
  std::string error_;
  std::uint64_t offset_ = 0;       // bytes written to the sink
  std::uint64_t good_offset_ = 0;  // end of the last complete record group
  std::uint32_t data_crc_ = 0;     // running CRC of the data section
  std::vector<mcap::Schema> schemas_;
  std::vector<mcap::Channel> channels_;
  // The summary's Chunk Index records, encoded as each chunk is written: a few hundred bytes a chunk held
  // until the file closes (a struct with a map per chunk took about 1.2 KB, 0.5 MB per 300 s file at 2
  // chunks/s).
  std::vector<std::uint8_t> chunk_index_records_;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata_;  // written at close
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes_;
  mcap::Statistics stats_;
  // Current chunk.
  std::vector<std::uint8_t> chunk_;
  // Message index of the current chunk by channel; the vectors are kept (emptied) from chunk to chunk.
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  std::vector<std::uint8_t> scratch_;
  std::vector<std::uint8_t> compressed_;
};

}  // namespace msl::recorder
