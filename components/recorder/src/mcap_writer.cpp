#include "msl/recorder/mcap_writer.hpp"

#include <algorithm>

namespace msl::recorder {

using mcap::Encoder;
using mcap::Opcode;

McapWriter::McapWriter(std::unique_ptr<ByteSink> sink, McapWriterOptions options)
    : sink_(std::move(sink)), options_(std::move(options)) {
  chunk_.reserve(options_.chunk_size_bytes + (1u << 20));
  scratch_.clear();
  Encoder e(scratch_);
  e.bytes(mcap::kMagic, mcap::kMagicSize);
  const auto pos = e.begin_record(Opcode::kHeader);
  e.str(options_.profile);
  e.str(options_.library);
  e.end_record(pos);
  if (emit_data(scratch_)) good_offset_ = offset_;
}

McapWriter::~McapWriter() { close(); }

void McapWriter::fail() {
  if (failed_) return;
  failed_ = true;
  error_ = sink_->error().empty() ? "write to " + sink_->name() + " failed" : sink_->error();
  // Keep the file a clean sequence of complete records: a streaming reader then stops without complaint.
  sink_->truncate(good_offset_);
  offset_ = good_offset_;
}

bool McapWriter::emit(const void* data, std::size_t size) {
  if (failed_ || closed_) return false;
  if (!sink_->write(data, size)) {
    fail();
    return false;
  }
  data_crc_ = mcap::crc32(data, size, data_crc_);
  offset_ += size;
  return true;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  if (failed_ || closed_) return 0;
  mcap::Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  scratch_.clear();
  Encoder e(scratch_);
  mcap::encode_schema(e, s);
  if (!emit_data(scratch_)) return 0;
  good_offset_ = offset_;
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (failed_ || closed_) return 0;
  mcap::Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding,
                  metadata};
  scratch_.clear();
  Encoder e(scratch_);
  mcap::encode_channel(e, c);
  if (!emit_data(scratch_)) return 0;
  good_offset_ = offset_;
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

bool McapWriter::write(const mcap::MessageView& m) {
  if (failed_ || closed_) return false;
  if (m.channel_id == 0 || m.channel_id > channels_.size()) return false;
  if (chunk_.empty()) chunk_start_time_ = chunk_end_time_ = m.log_time;
  chunk_index_[m.channel_id].emplace_back(m.log_time, chunk_.size());
  Encoder e(chunk_);
  e.u8(static_cast<std::uint8_t>(Opcode::kMessage));
  e.u64(2 + 4 + 8 + 8 + m.size);
  e.u16(m.channel_id);
  e.u32(m.sequence);
  e.u64(m.log_time);
  e.u64(m.publish_time);
  e.bytes(m.data, m.size);
  chunk_start_time_ = std::min(chunk_start_time_, m.log_time);
  chunk_end_time_ = std::max(chunk_end_time_, m.log_time);
  if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = m.log_time;
  stats_.message_start_time = std::min(stats_.message_start_time, m.log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, m.log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[m.channel_id];
  if (chunk_.size() >= options_.chunk_size_bytes) return flush();
  return true;
}

bool McapWriter::flush() {
  if (failed_ || closed_) return false;
  if (chunk_.empty()) return true;
  const std::uint32_t crc = mcap::crc32(chunk_.data(), chunk_.size());
  const std::string compression = compression_field(options_.compression);
  const std::vector<std::uint8_t>* records = &chunk_;
  if (options_.compression != Compression::kNone) {
    std::string err;
    if (!compress(options_.compression, chunk_.data(), chunk_.size(), &compressed_, &err)) {
      failed_ = true;
      error_ = sink_->name() + ": " + err;
      return false;
    }
    records = &compressed_;
  }
  mcap::ChunkIndex index;
  index.message_start_time = chunk_start_time_;
  index.message_end_time = chunk_end_time_;
  index.chunk_start_offset = offset_;
  index.compression = compression;
  index.compressed_size = records->size();
  index.uncompressed_size = chunk_.size();

  scratch_.clear();
  Encoder e(scratch_);
  e.u8(static_cast<std::uint8_t>(Opcode::kChunk));
  e.u64(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + records->size());
  e.u64(chunk_start_time_);
  e.u64(chunk_end_time_);
  e.u64(chunk_.size());
  e.u32(crc);
  e.str(compression);
  e.u64(records->size());
  index.chunk_length = scratch_.size() + records->size();
  // Message indexes, one per channel, entries in log_time order.
  std::vector<std::uint8_t> indexes;
  Encoder ie(indexes);
  std::uint64_t pos = offset_ + index.chunk_length;
  for (auto& [channel, entries] : chunk_index_) {
    if (entries.empty()) continue;
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    index.message_index_offsets[channel] = pos + indexes.size();
    const auto rec = ie.begin_record(Opcode::kMessageIndex);
    ie.u16(channel);
    ie.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      ie.u64(t);
      ie.u64(off);
    }
    ie.end_record(rec);
  }
  index.message_index_length = indexes.size();
  if (!emit_data(scratch_) || !emit_data(*records) || !emit_data(indexes)) return false;
  good_offset_ = offset_;
  Encoder ci(chunk_index_records_);
  mcap::encode_chunk_index(ci, index);
  ++stats_.chunk_count;
  chunk_.clear();
  for (auto& [channel, entries] : chunk_index_) entries.clear();
  return true;
}

void McapWriter::add_metadata(const std::string& name, std::map<std::string, std::string> metadata) {
  metadata_.emplace_back(name, std::move(metadata));
}

bool McapWriter::close() {
  if (closed_) return !failed_;
  if (failed_) {
    closed_ = true;
    sink_->close();
    return false;
  }
  if (!flush()) {
    closed_ = true;
    sink_->close();
    return false;
  }
  for (const auto& [name, map] : metadata_) {
    scratch_.clear();
    Encoder m(scratch_);
    const auto r = m.begin_record(Opcode::kMetadata);
    m.str(name);
    m.string_map(map);
    m.end_record(r);
    const std::uint64_t at = offset_;
    if (!emit_data(scratch_)) {
      closed_ = true;
      sink_->close();
      return false;
    }
    metadata_indexes_.push_back({at, scratch_.size(), name});
    ++stats_.metadata_count;
  }
  good_offset_ = offset_;
  scratch_.clear();
  Encoder e(scratch_);
  auto rec = e.begin_record(Opcode::kDataEnd);
  e.u32(data_crc_);
  e.end_record(rec);
  if (!emit_data(scratch_)) {
    closed_ = true;
    sink_->close();
    return false;
  }

  // Summary section, grouped by opcode, then one Summary Offset per group.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> summary;
  Encoder s(summary);
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& body) {
    const std::size_t begin = summary.size();
    body();
    if (summary.size() > begin) groups.push_back({op, summary_start + begin, summary.size() - begin});
  };
  group(Opcode::kSchema, [&] {
    for (const auto& x : schemas_) mcap::encode_schema(s, x);
  });
  group(Opcode::kChannel, [&] {
    for (const auto& x : channels_) mcap::encode_channel(s, x);
  });
  group(Opcode::kChunkIndex,
        [&] { summary.insert(summary.end(), chunk_index_records_.begin(), chunk_index_records_.end()); });
  group(Opcode::kMetadataIndex, [&] {
    for (const auto& m : metadata_indexes_) {
      const auto r = s.begin_record(Opcode::kMetadataIndex);
      s.u64(m.offset);
      s.u64(m.length);
      s.str(m.name);
      s.end_record(r);
    }
  });
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  group(Opcode::kStatistics, [&] {
    const auto r = s.begin_record(Opcode::kStatistics);
    s.u64(stats_.message_count);
    s.u16(stats_.schema_count);
    s.u32(stats_.channel_count);
    s.u32(stats_.attachment_count);
    s.u32(stats_.metadata_count);
    s.u32(stats_.chunk_count);
    s.u64(stats_.message_start_time);
    s.u64(stats_.message_end_time);
    s.u16_u64_map(stats_.channel_message_counts);
    s.end_record(r);
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    const auto r = s.begin_record(Opcode::kSummaryOffset);
    s.u8(static_cast<std::uint8_t>(g.op));
    s.u64(g.start);
    s.u64(g.length);
    s.end_record(r);
  }
  // Footer: the CRC covers the summary up to and including summary_offset_start.
  s.u8(static_cast<std::uint8_t>(Opcode::kFooter));
  s.u64(8 + 8 + 4);
  s.u64(summary_start);
  s.u64(summary_offset_start);
  s.u32(mcap::crc32(summary.data(), summary.size()));
  s.bytes(mcap::kMagic, mcap::kMagicSize);
  const bool ok = emit_data(summary);
  if (ok) good_offset_ = offset_;
  closed_ = true;
  if (!sink_->close() && ok) {
    failed_ = true;
    error_ = sink_->error();
    return false;
  }
  return ok;
}

}  // namespace msl::recorder
