#include <vdr/mcap/mcap.hpp>

#include "records.hpp"

#include <zstd.h>

#include <cerrno>
#include <cstring>

namespace vdr::mcap {

using detail::Decoder;

namespace {

constexpr std::uint64_t kFooterBytes = 1 + 8 + 20;
constexpr std::uint64_t kRecordHeaderBytes = 1 + 8;

std::string at(const std::string& path, std::uint64_t offset) {
  return "'" + path + "' at offset " + std::to_string(offset);
}

Schema parse_schema(Decoder& d) {
  Schema s;
  s.id = d.uint<std::uint16_t>();
  s.name = d.string();
  s.encoding = d.string();
  s.data = d.string();
  return s;
}

Channel parse_channel(Decoder& d) {
  Channel c;
  c.id = d.uint<std::uint16_t>();
  c.schema_id = d.uint<std::uint16_t>();
  c.topic = d.string();
  c.message_encoding = d.string();
  const auto n = d.uint<std::uint32_t>();
  Decoder map(d.take(n), n, "channel metadata");
  while (map.left() > 0) {
    std::string key = map.string();
    c.metadata[key] = map.string();
  }
  return c;
}

// A Schema or Channel record into the tables; false for any other record.
bool add_definition(std::uint8_t op, Decoder& r, std::map<std::uint16_t, Schema>& schemas,
                    std::map<std::uint16_t, Channel>& channels) {
  if (op == detail::kSchema) {
    Schema s = parse_schema(r);
    schemas[s.id] = s;
    return true;
  }
  if (op == detail::kChannel) {
    Channel c = parse_channel(r);
    channels[c.id] = c;
    return true;
  }
  return false;
}

}  // namespace

Reader::Reader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) throw McapError("cannot open '" + path + "': " + std::strerror(errno));
  auto read_at = [&](std::uint64_t offset, std::size_t n) {
    std::vector<std::uint8_t> b(n);
    if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0 ||
        std::fread(b.data(), 1, n, file_) != n) {
      throw McapError("cannot read '" + path + "': " + std::strerror(errno));
    }
    return b;
  };
  std::fseek(file_, 0, SEEK_END);
  size_ = static_cast<std::uint64_t>(std::ftell(file_));
  const auto head = read_at(0, static_cast<std::size_t>(std::min<std::uint64_t>(size_, 8)));
  if (head.size() < 8 || std::memcmp(head.data(), detail::kMagic, 8) != 0) {
    throw McapError("'" + path + "' is not an MCAP file (no MCAP magic at its start)");
  }
  const std::uint64_t tail_bytes = kFooterBytes + 8;
  if (size_ < 8 + tail_bytes) {
    throw McapError("'" + path + "' is truncated: " + std::to_string(size_) +
                    " bytes, too short for a Footer and the closing magic");
  }
  const auto tail = read_at(size_ - tail_bytes, static_cast<std::size_t>(tail_bytes));
  if (std::memcmp(tail.data() + kFooterBytes, detail::kMagic, 8) != 0 ||
      tail[0] != detail::kFooter) {
    throw McapError("'" + path +
                    "' is truncated: no Footer and closing magic at its end (was the recording "
                    "cut off before it finished?)");
  }
  Decoder footer(tail.data() + kRecordHeaderBytes, 20, "Footer");
  summary_start_ = footer.uint<std::uint64_t>();
  const auto summary_offset_start = footer.uint<std::uint64_t>();
  const auto summary_crc = footer.uint<std::uint32_t>();
  const std::uint64_t footer_start = size_ - tail_bytes;
  if (summary_start_ > footer_start || summary_offset_start > footer_start) {
    throw McapError("'" + path + "': Footer points past the end of the file");
  }
  {
    const auto header = read_at(8, kRecordHeaderBytes);
    Decoder h(header.data(), header.size(), "Header");
    const auto op = h.uint<std::uint8_t>();
    const auto len = h.uint<std::uint64_t>();
    if (op != detail::kHeader || len > size_) {
      throw McapError(at(path, 8) + ": the first record is not a Header");
    }
    const auto content = read_at(8 + kRecordHeaderBytes, static_cast<std::size_t>(len));
    Decoder c(content.data(), content.size(), at(path, 8) + " Header");
    profile_ = c.string();
    library_ = c.string();
  }
  data_end_ = summary_start_ != 0 ? summary_start_ : footer_start;
  if (summary_start_ == 0) return;

  const auto summary =
      read_at(summary_start_, static_cast<std::size_t>(footer_start - summary_start_));
  if (summary_crc != 0) {
    std::uint32_t crc = crc32(summary.data(), summary.size());
    crc = crc32(tail.data(), kRecordHeaderBytes + 16, crc);
    if (crc != summary_crc) {
      throw McapError("'" + path + "': bad summary CRC (the file is corrupt)");
    }
  }
  Decoder d(summary.data(), summary.size(), "'" + path + "' summary");
  while (d.left() > 0) {
    const std::uint64_t offset = summary_start_ + (d.here() - summary.data());
    const auto op = d.uint<std::uint8_t>();
    const auto len = d.uint<std::uint64_t>();
    Decoder r(d.take(len), static_cast<std::size_t>(len), at(path, offset));
    if (add_definition(op, r, schemas_, channels_)) continue;
    if (op == detail::kStatistics) {
      Statistics s;
      s.message_count = r.uint<std::uint64_t>();
      s.schema_count = r.uint<std::uint16_t>();
      s.channel_count = r.uint<std::uint32_t>();
      r.uint<std::uint32_t>();
      r.uint<std::uint32_t>();
      s.chunk_count = r.uint<std::uint32_t>();
      s.message_start_time_ns = r.uint<std::uint64_t>();
      s.message_end_time_ns = r.uint<std::uint64_t>();
      const auto n = r.uint<std::uint32_t>();
      Decoder m(r.take(n), n, at(path, offset) + " Statistics");
      while (m.left() > 0) {
        const auto channel = m.uint<std::uint16_t>();
        s.channel_message_counts[channel] = m.uint<std::uint64_t>();
      }
      statistics_ = s;
    }
  }
}

Reader::~Reader() {
  if (file_ != nullptr) std::fclose(file_);
}

void Reader::messages(const std::function<bool(const MessageView&)>& on_message) {
  if (std::fseek(file_, 8, SEEK_SET) != 0) {
    throw McapError("cannot read '" + path_ + "': " + std::strerror(errno));
  }
  std::uint32_t crc = crc32(detail::kMagic, 8);
  std::uint64_t offset = 8;
  std::vector<std::uint8_t> content;
  std::vector<std::uint8_t> uncompressed;

  // Records of one chunk's uncompressed data, or of the data section.
  auto handle = [&](std::uint8_t op, Decoder& r, std::uint64_t where) -> bool {
    if (add_definition(op, r, schemas_, channels_)) return true;
    if (op == detail::kMessage) {
      MessageView m;
      m.channel_id = r.uint<std::uint16_t>();
      m.sequence = r.uint<std::uint32_t>();
      m.log_time_ns = r.uint<std::uint64_t>();
      m.publish_time_ns = r.uint<std::uint64_t>();
      m.size = r.left();
      m.data = r.take(m.size);
      if (channels_.count(m.channel_id) == 0) {
        throw McapError(at(path_, where) + ": Message of unknown channel " +
                        std::to_string(m.channel_id));
      }
      return on_message(m);
    }
    return true;
  };

  for (;;) {
    std::uint8_t head[kRecordHeaderBytes];
    if (offset + kRecordHeaderBytes > size_ ||
        std::fread(head, 1, sizeof head, file_) != sizeof head) {
      throw McapError(at(path_, offset) + ": data section ends without a DataEnd record");
    }
    Decoder h(head, sizeof head, at(path_, offset));
    const auto op = h.uint<std::uint8_t>();
    const auto len = h.uint<std::uint64_t>();
    if (len > size_ - offset - kRecordHeaderBytes) {
      throw McapError(at(path_, offset) + ": record of " + std::to_string(len) +
                      " bytes runs past the end of the file (truncated or corrupt)");
    }
    content.resize(static_cast<std::size_t>(len));
    if (std::fread(content.data(), 1, content.size(), file_) != content.size()) {
      throw McapError("cannot read '" + path_ + "': " + std::strerror(errno));
    }
    const std::string where = at(path_, offset);
    if (op == detail::kDataEnd) {
      Decoder r(content.data(), content.size(), where + " DataEnd");
      const auto stored = r.uint<std::uint32_t>();
      if (stored != 0 && stored != crc) {
        throw McapError("'" + path_ + "': bad data section CRC (the file is corrupt)");
      }
      return;
    }
    crc = crc32(head, sizeof head, crc);
    crc = crc32(content.data(), content.size(), crc);
    Decoder r(content.data(), content.size(), where);
    if (op == detail::kChunk) {
      r.uint<std::uint64_t>();
      r.uint<std::uint64_t>();
      const auto uncompressed_size = r.uint<std::uint64_t>();
      const auto chunk_crc = r.uint<std::uint32_t>();
      const std::string compression = r.string();
      const auto n = r.uint<std::uint64_t>();
      const std::uint8_t* records = r.take(n);
      if (uncompressed_size > (std::uint64_t{1} << 32)) {
        throw McapError(where + ": Chunk claims " + std::to_string(uncompressed_size) +
                        " uncompressed bytes");
      }
      if (compression == "zstd") {
        // Before allocating: a corrupt size field must not ask for gigabytes.
        const unsigned long long frame = ZSTD_getFrameContentSize(records, n);
        if (frame != ZSTD_CONTENTSIZE_UNKNOWN && frame != uncompressed_size) {
          throw McapError(where + ": Chunk declares " + std::to_string(uncompressed_size) +
                          " uncompressed bytes, its zstd frame " +
                          (frame == ZSTD_CONTENTSIZE_ERROR ? std::string("is not zstd")
                                                           : std::to_string(frame)));
        }
      }
      uncompressed.resize(static_cast<std::size_t>(uncompressed_size));
      if (compression.empty()) {
        if (n != uncompressed_size) {
          throw McapError(where + ": uncompressed Chunk of " + std::to_string(n) +
                          " bytes declares " + std::to_string(uncompressed_size));
        }
        std::memcpy(uncompressed.data(), records, static_cast<std::size_t>(n));
      } else if (compression == "zstd") {
        const std::size_t got = ZSTD_decompress(uncompressed.data(), uncompressed.size(), records,
                                                static_cast<std::size_t>(n));
        if (ZSTD_isError(got) != 0 || got != uncompressed_size) {
          throw McapError(
              where + ": Chunk does not decompress (zstd: " +
              (ZSTD_isError(got) != 0 ? std::string(ZSTD_getErrorName(got)) : "wrong size") + ")");
        }
      } else {
        throw McapError(where + ": Chunk compression '" + compression +
                        "' is not supported (only zstd and none)");
      }
      if (chunk_crc != 0 && crc32(uncompressed.data(), uncompressed.size()) != chunk_crc) {
        throw McapError(where + ": bad Chunk CRC (the file is corrupt)");
      }
      Decoder c(uncompressed.data(), uncompressed.size(), where + " Chunk");
      while (c.left() > 0) {
        const auto inner_at = offset + (c.here() - uncompressed.data());
        const auto inner_op = c.uint<std::uint8_t>();
        const auto inner_len = c.uint<std::uint64_t>();
        Decoder inner(c.take(inner_len), static_cast<std::size_t>(inner_len),
                      where + " Chunk, record at " + std::to_string(inner_at - offset));
        if (!handle(inner_op, inner, inner_at)) return;
      }
    } else if (!handle(op, r, offset)) {
      return;
    }
    offset += kRecordHeaderBytes + len;
  }
}

}  // namespace vdr::mcap
