#include "msl/recorder/mcap_types.hpp"

#include <zlib.h>

#include <limits>

namespace msl::recorder::mcap {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  // zlib takes uInt lengths: feed very large ranges in pieces.
  while (size > 0) {
    const std::size_t n = std::min<std::size_t>(size, std::numeric_limits<uInt>::max() / 2);
    c = ::crc32(c, p, static_cast<uInt>(n));
    p += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

void Encoder::string_map(const std::map<std::string, std::string>& m) {
  std::uint32_t n = 0;
  for (const auto& [k, v] : m) n += static_cast<std::uint32_t>(8 + k.size() + v.size());
  u32(n);
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
}

void Encoder::u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

std::size_t Encoder::begin_record(Opcode op) {
  const std::size_t pos = out_.size();
  u8(static_cast<std::uint8_t>(op));
  u64(0);
  return pos;
}

void Encoder::end_record(std::size_t pos) {
  const std::uint64_t len = out_.size() - pos - kRecordPrefixSize;
  for (int i = 0; i < 8; ++i) out_[pos + 1 + i] = static_cast<std::uint8_t>(len >> (8 * i));
}

std::uint64_t Decoder::get(int n) {
  if (!ok_ || remaining() < static_cast<std::size_t>(n)) {
    ok_ = false;
    return 0;
  }
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[i]) << (8 * i);
  p_ += n;
  return v;
}

const std::uint8_t* Decoder::bytes(std::size_t n) {
  if (!ok_ || remaining() < n) {
    ok_ = false;
    return nullptr;
  }
  const std::uint8_t* p = p_;
  p_ += n;
  return p;
}

std::string Decoder::str() {
  const std::uint32_t n = u32();
  const auto* p = bytes(n);
  return p ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
}

std::map<std::string, std::string> Decoder::string_map() {
  std::map<std::string, std::string> m;
  const std::uint32_t n = u32();
  const auto* p = bytes(n);
  if (!p) return m;
  Decoder inner(p, n);
  while (inner.ok() && inner.remaining() > 0) {
    std::string k = inner.str();
    std::string v = inner.str();
    if (inner.ok()) m.emplace(std::move(k), std::move(v));
  }
  if (!inner.ok()) ok_ = false;
  return m;
}

std::map<std::uint16_t, std::uint64_t> Decoder::u16_u64_map() {
  std::map<std::uint16_t, std::uint64_t> m;
  const std::uint32_t n = u32();
  const auto* p = bytes(n);
  if (!p) return m;
  Decoder inner(p, n);
  while (inner.ok() && inner.remaining() > 0) {
    const auto k = inner.u16();
    const auto v = inner.u64();
    if (inner.ok()) m.emplace(k, v);
  }
  if (!inner.ok()) ok_ = false;
  return m;
}

Schema decode_schema(Decoder& d) {
  Schema s;
  s.id = d.u16();
  s.name = d.str();
  s.encoding = d.str();
  s.data = d.str();  // uint32 length-prefixed bytes: same layout as a string
  return s;
}

Channel decode_channel(Decoder& d) {
  Channel c;
  c.id = d.u16();
  c.schema_id = d.u16();
  c.topic = d.str();
  c.message_encoding = d.str();
  c.metadata = d.string_map();
  return c;
}

Statistics decode_statistics(Decoder& d) {
  Statistics s;
  s.message_count = d.u64();
  s.schema_count = d.u16();
  s.channel_count = d.u32();
  s.attachment_count = d.u32();
  s.metadata_count = d.u32();
  s.chunk_count = d.u32();
  s.message_start_time = d.u64();
  s.message_end_time = d.u64();
  s.channel_message_counts = d.u16_u64_map();
  return s;
}

ChunkIndex decode_chunk_index(Decoder& d) {
  ChunkIndex c;
  c.message_start_time = d.u64();
  c.message_end_time = d.u64();
  c.chunk_start_offset = d.u64();
  c.chunk_length = d.u64();
  c.message_index_offsets = d.u16_u64_map();
  c.message_index_length = d.u64();
  c.compression = d.str();
  c.compressed_size = d.u64();
  c.uncompressed_size = d.u64();
  return c;
}

void encode_chunk_index(Encoder& e, const ChunkIndex& c) {
  const auto pos = e.begin_record(Opcode::kChunkIndex);
  e.u64(c.message_start_time);
  e.u64(c.message_end_time);
  e.u64(c.chunk_start_offset);
  e.u64(c.chunk_length);
  e.u16_u64_map(c.message_index_offsets);
  e.u64(c.message_index_length);
  e.str(c.compression);
  e.u64(c.compressed_size);
  e.u64(c.uncompressed_size);
  e.end_record(pos);
}

void encode_schema(Encoder& e, const Schema& s) {
  const auto pos = e.begin_record(Opcode::kSchema);
  e.u16(s.id);
  e.str(s.name);
  e.str(s.encoding);
  e.str(s.data);
  e.end_record(pos);
}

void encode_channel(Encoder& e, const Channel& c) {
  const auto pos = e.begin_record(Opcode::kChannel);
  e.u16(c.id);
  e.u16(c.schema_id);
  e.str(c.topic);
  e.str(c.message_encoding);
  e.string_map(c.metadata);
  e.end_record(pos);
}

}  // namespace msl::recorder::mcap
