#pragma once
// Little-endian encoding of MCAP's field types (spec, "Serialization").

#include <vdr/mcap/mcap.hpp>

#include <cstring>
#include <string>
#include <vector>

namespace vdr::mcap::detail {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

class Encoder {
 public:
  std::vector<std::uint8_t> bytes;

  template <class T>
  void uint(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void raw(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
  }
  void string(const std::string& s) {
    uint(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  // Overwrites a uint32 (a map's or array's byte length) at `at`.
  void patch_u32(std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
};

// One record: opcode, uint64 length, content.
inline std::vector<std::uint8_t> record(Opcode op, const std::vector<std::uint8_t>& content) {
  Encoder e;
  e.uint(static_cast<std::uint8_t>(op));
  e.uint(static_cast<std::uint64_t>(content.size()));
  e.raw(content.data(), content.size());
  return e.bytes;
}

// Reads fields from a record's content; throws McapError(`what_` + ...) when
// a field runs past the end.
class Decoder {
 public:
  Decoder(const std::uint8_t* data, std::size_t size, std::string what)
      : p_(data), end_(data + size), what_(std::move(what)) {}

  template <class T>
  T uint() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(p_[i]) << (8 * i));
    p_ += sizeof(T);
    return v;
  }
  std::string string() {
    const auto n = uint<std::uint32_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  const std::uint8_t* take(std::uint64_t n) {
    need(n);
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* here() const { return p_; }

 private:
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end_ - p_)) throw McapError(what_ + ": record too short");
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  std::string what_;
};

}  // namespace vdr::mcap::detail
