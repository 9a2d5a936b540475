#pragma once
// MCAP files (https://mcap.dev/spec, version 0): the records a recorder
// needs and nothing else. The writer puts Schema and Channel records in the
// data section, Message records in zstd-compressed (or uncompressed) Chunks,
// each chunk followed by its MessageIndex records, then DataEnd (CRC32 of the
// data section), a summary (Schema, Channel, Statistics, ChunkIndex) with
// one SummaryOffset per group, the Footer (CRC32 of the summary) and the
// closing magic. The reader checks every CRC on the way.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::mcap {

// A file that cannot be opened, written or read, or is not valid MCAP.
// what() names the file, and the offset and record for bad content.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// CRC-32 (ISO-HDLC, as zlib), continued from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

enum class Compression { kNone, kZstd };
// "" and "zstd", the strings MCAP stores in a Chunk record.
const char* to_string(Compression compression);

struct Schema {
  std::uint16_t id{0};  // > 0; 0 means "no schema" in a Channel
  std::string name;
  std::string encoding;  // e.g. "omgidl"
  std::string data;
};

struct Channel {
  std::uint16_t id{0};
  std::uint16_t schema_id{0};
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

// A message as read; `data` points into the reader's buffer and is valid
// only during the callback.
struct MessageView {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time_ns{0};
  std::uint64_t publish_time_ns{0};
  const std::uint8_t* data{nullptr};
  std::size_t size{0};
};

struct Statistics {
  std::uint64_t message_count{0};
  std::uint16_t schema_count{0};
  std::uint32_t channel_count{0};
  std::uint32_t chunk_count{0};
  std::uint64_t message_start_time_ns{0};
  std::uint64_t message_end_time_ns{0};
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct WriterOptions {
  Compression compression{Compression::kZstd};
  // A chunk is closed once its uncompressed records reach this many bytes.
  std::size_t chunk_size_bytes{1 << 20};
  int zstd_level{3};
  std::string profile;  // Header.profile; "" for none
  std::string library{"vdr_mcap"};
};

// Writes one MCAP file. Not thread-safe: callers serialise write().
class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and Header. Throws
  // McapError naming the path when it cannot be created.
  Writer(const std::string& path, const WriterOptions& options);
  // Closes the file as close() does; errors are swallowed here.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids are assigned from 1 (schemas) and 0 (channels) in call order.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  // Times in ns since the Unix epoch. Throws McapError on a write failure or
  // an unknown channel.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  // Writes the last chunk, DataEnd, the summary, the Footer and the magic,
  // and closes the file. Idempotent. Throws McapError on a write failure.
  void close();

  const Statistics& statistics() const { return stats_; }
  std::uint64_t uncompressed_chunk_bytes() const { return uncompressed_chunk_bytes_; }
  std::uint64_t compressed_chunk_bytes() const { return compressed_chunk_bytes_; }
  // Bytes in the file so far.
  std::uint64_t file_bytes() const { return offset_; }
  const std::string& path() const { return path_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time{0}, end_time{0}, chunk_start{0}, chunk_length{0};
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length{0}, compressed_size{0}, uncompressed_size{0};
  };
  void write_bytes(const std::vector<std::uint8_t>& bytes);
  void flush_chunk();

  std::string path_;
  WriterOptions options_;
  std::FILE* file_{nullptr};  // null once closed
  std::uint64_t offset_{0};
  std::uint32_t data_crc_{0};  // of every byte written before DataEnd
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // The open chunk: its records, uncompressed, and per channel the
  // (log time, offset in `chunk_`) of each message.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_time_{0}, chunk_end_time_{0};
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics stats_;
  std::uint64_t uncompressed_chunk_bytes_{0}, compressed_chunk_bytes_{0};
};

// Reads an MCAP file written by anyone (unknown records are skipped, as the
// spec requires). The constructor checks both magics and the Footer and
// reads the summary; messages() walks the data section and checks every CRC.
class Reader {
 public:
  // Throws McapError: not MCAP (bad magic), truncated (no closing magic or
  // Footer), bad summary CRC, or a summary record that does not parse.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& header_profile() const { return profile_; }
  const std::string& header_library() const { return library_; }
  // From the summary (empty when the file has none).
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::optional<Statistics>& statistics() const { return statistics_; }

  // Calls `on_message` for every Message record in file order (inside
  // chunks and out), after checking each chunk's CRC; checks the data
  // section's CRC at DataEnd. `on_message` returning false stops the walk.
  // Schema and Channel records met on the way are added to schemas() and
  // channels(). Throws McapError naming the offset of a bad record.
  void messages(const std::function<bool(const MessageView&)>& on_message);

 private:
  std::string path_;
  std::FILE* file_{nullptr};
  std::uint64_t size_{0};
  std::uint64_t summary_start_{0};  // 0: no summary
  std::uint64_t data_end_{0};       // offset of the first byte after the data section
  std::string profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::optional<Statistics> statistics_;
};

}  // namespace vdr::mcap
