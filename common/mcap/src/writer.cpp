#include <vdr/mcap/mcap.hpp>

#include "records.hpp"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace vdr::mcap {

using detail::Encoder;
using detail::record;

namespace {

std::vector<std::uint8_t> schema_record(const Schema& s) {
  Encoder e;
  e.uint(s.id);
  e.string(s.name);
  e.string(s.encoding);
  e.string(s.data);  // uint32 length-prefixed bytes: the same layout as a string
  return record(detail::kSchema, e.bytes);
}

std::vector<std::uint8_t> channel_record(const Channel& c) {
  Encoder e;
  e.uint(c.id);
  e.uint(c.schema_id);
  e.string(c.topic);
  e.string(c.message_encoding);
  const std::size_t at = e.bytes.size();
  e.uint(std::uint32_t{0});
  for (const auto& [key, value] : c.metadata) {
    e.string(key);
    e.string(value);
  }
  e.patch_u32(at, static_cast<std::uint32_t>(e.bytes.size() - at - 4));
  return record(detail::kChannel, e.bytes);
}

}  // namespace

Writer::Writer(const std::string& path, const WriterOptions& options)
    : path_(path), options_(options) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw McapError("cannot create '" + path + "': " + std::strerror(errno));
  }
  Encoder magic;
  magic.raw(detail::kMagic, sizeof detail::kMagic);
  write_bytes(magic.bytes);
  Encoder header;
  header.string(options_.profile);
  header.string(options_.library);
  write_bytes(record(detail::kHeader, header.bytes));
}

Writer::~Writer() {
  try {
    close();
  } catch (const McapError&) {
    if (file_ != nullptr) std::fclose(file_);
  }
}

void Writer::write_bytes(const std::vector<std::uint8_t>& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw McapError("cannot write '" + path_ + "': " + std::strerror(errno));
  }
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  write_bytes(schema_record(s));
  schemas_.push_back(s);
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return s.id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) {
    throw McapError("'" + path_ + "': channel '" + topic + "' names unknown schema " +
                    std::to_string(schema_id));
  }
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding,
            metadata};
  write_bytes(channel_record(c));
  channels_.push_back(c);
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats_.channel_message_counts[c.id] = 0;
  return c.id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  if (file_ == nullptr) throw McapError("'" + path_ + "': write after close");
  if (channel_id >= channels_.size()) {
    throw McapError("'" + path_ + "': unknown channel " + std::to_string(channel_id));
  }
  if (chunk_index_.empty() && chunk_.empty()) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Encoder e;
  e.uint(static_cast<std::uint8_t>(detail::kMessage));
  e.uint(static_cast<std::uint64_t>(2 + 4 + 8 + 8 + size));
  e.uint(channel_id);
  e.uint(sequence);
  e.uint(log_time_ns);
  e.uint(publish_time_ns);
  chunk_.insert(chunk_.end(), e.bytes.begin(), e.bytes.end());
  chunk_.insert(chunk_.end(), data, data + size);

  if (stats_.message_count == 0) {
    stats_.message_start_time_ns = stats_.message_end_time_ns = log_time_ns;
  }
  stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, log_time_ns);
  stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size_bytes) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::vector<std::uint8_t> compressed;
  const std::vector<std::uint8_t>* payload = &chunk_;
  if (options_.compression == Compression::kZstd) {
    compressed.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(),
                                        chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n) != 0) {
      throw McapError("'" + path_ + "': zstd: " + ZSTD_getErrorName(n));
    }
    compressed.resize(n);
    payload = &compressed;
  }
  ChunkIndex index;
  index.start_time = chunk_start_time_;
  index.end_time = chunk_end_time_;
  index.chunk_start = offset_;
  index.uncompressed_size = chunk_.size();
  index.compressed_size = payload->size();

  Encoder e;
  e.uint(chunk_start_time_);
  e.uint(chunk_end_time_);
  e.uint(static_cast<std::uint64_t>(chunk_.size()));
  e.uint(crc32(chunk_.data(), chunk_.size()));
  e.string(to_string(options_.compression));
  e.uint(static_cast<std::uint64_t>(payload->size()));
  e.raw(payload->data(), payload->size());
  const auto chunk = record(detail::kChunk, e.bytes);
  write_bytes(chunk);
  index.chunk_length = chunk.size();

  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Encoder m;
    m.uint(channel);
    m.uint(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      m.uint(time);
      m.uint(at);
    }
    index.message_index_offsets[channel] = offset_;
    write_bytes(record(detail::kMessageIndex, m.bytes));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(index);
  uncompressed_chunk_bytes_ += chunk_.size();
  compressed_chunk_bytes_ += payload->size();
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::close() {
  if (file_ == nullptr) return;
  flush_chunk();
  {
    Encoder e;
    e.uint(data_crc_);
    write_bytes(record(detail::kDataEnd, e.bytes));
  }
  // The summary's CRC covers everything from its first byte through the
  // Footer's summary_offset_start field.
  const std::uint64_t summary_start = offset_;
  const std::uint32_t crc_before_summary = data_crc_;
  data_crc_ = 0;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, const std::function<void()>& body) {
    const std::uint64_t start = offset_;
    body();
    if (offset_ > start) groups.push_back({opcode, start, offset_ - start});
  };
  group(detail::kSchema, [&] {
    for (const auto& s : schemas_) write_bytes(schema_record(s));
  });
  group(detail::kChannel, [&] {
    for (const auto& c : channels_) write_bytes(channel_record(c));
  });
  group(detail::kStatistics, [&] {
    Encoder e;
    e.uint(stats_.message_count);
    e.uint(stats_.schema_count);
    e.uint(stats_.channel_count);
    e.uint(std::uint32_t{0});  // attachments
    e.uint(std::uint32_t{0});  // metadata
    e.uint(stats_.chunk_count);
    e.uint(stats_.message_start_time_ns);
    e.uint(stats_.message_end_time_ns);
    e.uint(static_cast<std::uint32_t>(stats_.channel_message_counts.size() * 10));
    for (const auto& [channel, count] : stats_.channel_message_counts) {
      e.uint(channel);
      e.uint(count);
    }
    write_bytes(record(detail::kStatistics, e.bytes));
  });
  group(detail::kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      Encoder e;
      e.uint(c.start_time);
      e.uint(c.end_time);
      e.uint(c.chunk_start);
      e.uint(c.chunk_length);
      e.uint(static_cast<std::uint32_t>(c.message_index_offsets.size() * 10));
      for (const auto& [channel, at] : c.message_index_offsets) {
        e.uint(channel);
        e.uint(at);
      }
      e.uint(c.message_index_length);
      e.string(to_string(options_.compression));
      e.uint(c.compressed_size);
      e.uint(c.uncompressed_size);
      write_bytes(record(detail::kChunkIndex, e.bytes));
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Encoder e;
    e.uint(g.opcode);
    e.uint(g.start);
    e.uint(g.length);
    write_bytes(record(detail::kSummaryOffset, e.bytes));
  }
  Encoder footer;
  footer.uint(static_cast<std::uint8_t>(detail::kFooter));
  footer.uint(std::uint64_t{20});
  footer.uint(summary_start);
  footer.uint(summary_offset_start);
  const std::uint32_t summary_crc = crc32(footer.bytes.data(), footer.bytes.size(), data_crc_);
  footer.uint(summary_crc);
  footer.raw(detail::kMagic, sizeof detail::kMagic);
  write_bytes(footer.bytes);
  data_crc_ = crc_before_summary;
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    throw McapError("cannot write '" + path_ + "': " + std::strerror(errno));
  }
}

}  // namespace vdr::mcap
