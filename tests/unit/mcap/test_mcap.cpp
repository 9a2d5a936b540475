// The MCAP writer against its own reader, and the reader against files that
// are not MCAP, cut off or corrupt. The reference readers from npm check the
// same files in tests/integration/mcap.

#include <vdr/mcap/mcap.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace vdr::mcap {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vdr-mcap-unit-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_all(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

struct Sent {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::vector<std::uint8_t> data;
};

// Writes `count` messages of pseudo-random size and content on two channels;
// a small chunk size gives several chunks.
std::vector<Sent> write_file(const std::string& path, Compression compression, int count,
                             std::size_t chunk_size) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = chunk_size;
  Writer dut(path, options);
  const auto schema = dut.add_schema("vdr::msg::Thing", "omgidl", "struct Thing { long x; };");
  const auto a = dut.add_channel(schema, "vdr/A", "cdr", {{"qos_class", "stream"}});
  const auto b = dut.add_channel(schema, "vdr/B", "cdr", {});
  std::mt19937 rng(7);
  std::vector<Sent> sent;
  for (int i = 0; i < count; ++i) {
    Sent s;
    s.channel = i % 3 == 0 ? b : a;
    s.sequence = static_cast<std::uint32_t>(i);
    s.log_time = 1'700'000'000'000'000'000ULL + static_cast<std::uint64_t>(i) * 10'000'000ULL;
    s.publish_time = s.log_time - 1000;
    s.data.resize(rng() % 300);
    // Repetitive content compresses, as CDR samples of one type do.
    for (std::size_t k = 0; k < s.data.size(); ++k) s.data[k] = static_cast<std::uint8_t>(k % 7);
    if (!s.data.empty()) s.data[0] = static_cast<std::uint8_t>(i);
    dut.write(s.channel, s.sequence, s.log_time, s.publish_time, s.data.data(), s.data.size());
    sent.push_back(std::move(s));
  }
  dut.close();
  return sent;
}

TEST(McapCrc32, MatchesTheCheckValueOfIsoHdlc) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32(text.data(), text.size()), 0xCBF43926U);
  // Continued in two parts: the same value.
  EXPECT_EQ(crc32(text.data() + 4, 5, crc32(text.data(), 4)), 0xCBF43926U);
  EXPECT_EQ(crc32(nullptr, 0), 0U);
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, ReaderGetsEveryMessageChannelAndTheSummary) {
  const std::string path = temp_path(std::string("round_trip_") + to_string(GetParam()) + ".mcap");
  const auto sent = write_file(path, GetParam(), 500, 8 * 1024);

  const auto bytes = read_all(path);
  ASSERT_GT(bytes.size(), 16U);
  const std::vector<std::uint8_t> magic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), bytes.begin()));
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), bytes.end() - 8));

  Reader dut(path);
  EXPECT_EQ(dut.header_library(), "vdr_mcap");
  ASSERT_EQ(dut.schemas().size(), 1U);
  EXPECT_EQ(dut.schemas().at(1).name, "vdr::msg::Thing");
  EXPECT_EQ(dut.schemas().at(1).encoding, "omgidl");
  ASSERT_EQ(dut.channels().size(), 2U);
  EXPECT_EQ(dut.channels().at(0).topic, "vdr/A");
  EXPECT_EQ(dut.channels().at(0).metadata.at("qos_class"), "stream");
  EXPECT_EQ(dut.channels().at(1).schema_id, 1);
  ASSERT_TRUE(dut.statistics().has_value());
  const Statistics& s = *dut.statistics();
  EXPECT_EQ(s.message_count, 500U);
  EXPECT_EQ(s.channel_message_counts.at(0), 333U);
  EXPECT_EQ(s.channel_message_counts.at(1), 167U);
  EXPECT_GT(s.chunk_count, 3U);
  EXPECT_EQ(s.message_start_time_ns, sent.front().log_time);
  EXPECT_EQ(s.message_end_time_ns, sent.back().log_time);

  std::size_t i = 0;
  dut.messages([&](const MessageView& m) {
    EXPECT_LT(i, sent.size());
    if (i >= sent.size()) return false;
    const Sent& e = sent[i++];
    EXPECT_EQ(m.channel_id, e.channel);
    EXPECT_EQ(m.sequence, e.sequence);
    EXPECT_EQ(m.log_time_ns, e.log_time);
    EXPECT_EQ(m.publish_time_ns, e.publish_time);
    EXPECT_EQ(std::vector<std::uint8_t>(m.data, m.data + m.size), e.data);
    return true;
  });
  EXPECT_EQ(i, sent.size());
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kZstd, Compression::kNone));

TEST(McapWriter, CompressesRepetitiveChunks) {
  const std::string path = temp_path("ratio.mcap");
  WriterOptions options;
  Writer dut(path, options);
  const auto ch = dut.add_channel(dut.add_schema("T", "omgidl", "x"), "t", "cdr", {});
  std::vector<std::uint8_t> sample(2000, 0x2A);
  for (int i = 0; i < 200; ++i) dut.write(ch, i, i, i, sample.data(), sample.size());
  dut.close();
  EXPECT_GT(dut.uncompressed_chunk_bytes(), 400'000U);
  EXPECT_LT(dut.compressed_chunk_bytes() * 20, dut.uncompressed_chunk_bytes());
}

TEST(McapWriter, AnEmptyRecordingIsStillAValidFile) {
  const std::string path = temp_path("empty.mcap");
  {
    Writer dut(path, WriterOptions{});
    dut.add_channel(dut.add_schema("T", "omgidl", "x"), "t", "cdr", {});
  }  // closed by the destructor
  Reader dut(path);
  ASSERT_TRUE(dut.statistics().has_value());
  EXPECT_EQ(dut.statistics()->message_count, 0U);
  EXPECT_EQ(dut.channels().size(), 1U);
  int n = 0;
  dut.messages([&](const MessageView&) { return ++n, true; });
  EXPECT_EQ(n, 0);
}

TEST(McapWriter, UnwritablePathNamesThePath) {
  try {
    Writer dut("/nonexistent-dir/x.mcap", WriterOptions{});
    FAIL() << "no error";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

std::string error_of(const std::string& path) {
  try {
    Reader dut(path);
    dut.messages([](const MessageView&) { return true; });
  } catch (const McapError& e) {
    return e.what();
  }
  return "";
}

TEST(McapReader, RefusesAFileThatIsNotMcap) {
  const std::string path = temp_path("not.mcap");
  std::ofstream(path) << "name: grasp\ndomain: 0\nservices: []\n# padding padding padding\n";
  EXPECT_NE(error_of(path).find("is not an MCAP file"), std::string::npos) << error_of(path);
}

TEST(McapReader, RefusesATruncatedFile) {
  const std::string path = temp_path("cut.mcap");
  write_file(path, Compression::kZstd, 200, 4096);
  auto bytes = read_all(path);
  bytes.resize(bytes.size() / 2);
  write_all(path, bytes);
  EXPECT_NE(error_of(path).find("is truncated"), std::string::npos) << error_of(path);
}

TEST(McapReader, RefusesABadChunkCrcAndABadDataSectionCrc) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    const std::string path = temp_path("crc.mcap");
    write_file(path, c, 100, 1 << 20);  // one chunk
    auto bytes = read_all(path);
    // A byte in the middle of the only chunk's records: for uncompressed
    // data the chunk CRC catches it; compressed data may fail to decompress
    // first, which is also an error naming the chunk.
    const std::size_t middle = bytes.size() / 3;
    bytes[middle] ^= 0x40;
    write_all(path, bytes);
    const std::string error = error_of(path);
    EXPECT_TRUE(error.find("bad Chunk CRC") != std::string::npos ||
                error.find("does not decompress") != std::string::npos)
        << to_string(c) << ": " << error;
  }
  // A byte outside every chunk (the Schema record's text) is caught by the
  // data section CRC.
  const std::string path = temp_path("crc2.mcap");
  write_file(path, Compression::kZstd, 10, 1 << 20);
  auto bytes = read_all(path);
  const std::string needle = "struct Thing";
  auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  *it = 'S';
  write_all(path, bytes);
  EXPECT_NE(error_of(path).find("bad data section CRC"), std::string::npos) << error_of(path);
}

TEST(McapReader, RefusesABadSummaryCrc) {
  const std::string path = temp_path("summary.mcap");
  write_file(path, Compression::kZstd, 10, 1 << 20);
  auto bytes = read_all(path);
  // The topic name in the summary's copy of the Channel record (the last one).
  const std::string needle = "vdr/B";
  auto it = std::find_end(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  it[4] = 'C';
  write_all(path, bytes);
  EXPECT_NE(error_of(path).find("bad summary CRC"), std::string::npos) << error_of(path);
}

}  // namespace
}  // namespace vdr::mcap
