#pragma once
// Where a scripted glove run is, on disk, so that a vdr-glove killed in the
// middle of a scenario or a recording and started again (restart:
// on-failure) resumes on the same timeline: the ticks' source stamps keep
// their origin, the sample numbers go on from the last one published, and
// the ticks missed while it was down are skipped (docs/reliability.md).
// One fixed-size line, rewritten in place every tick (one pwrite of 256
// bytes, which a kill cannot tear).

#include <cstdint>
#include <optional>
#include <string>

namespace vdr::glove_service {

struct GloveProgress {
  std::string run_id;  // $VDR_RUN_ID: progress of another launcher run is never resumed
  std::string source;  // scenario, replay, udp, operator
  std::uint64_t start_system_ns{0};  // the stamp of tick 0
  std::int64_t period_ns{0};
  std::int64_t tick{0};       // the last tick published
  std::uint64_t sequence{0};  // the last sequence number published
};

std::string to_line(const GloveProgress& progress);
// `source_name` names the text in errors.
GloveProgress parse_progress(const std::string& line, const std::string& source_name);

class ProgressFile {
 public:
  // Opens (creates) `path` for writing; throws glove::GloveError naming it.
  explicit ProgressFile(std::string path);
  ~ProgressFile();
  ProgressFile(const ProgressFile&) = delete;
  ProgressFile& operator=(const ProgressFile&) = delete;

  // False (errno set) when the write failed; the run goes on.
  bool write(const GloveProgress& progress);
  const std::string& path() const { return path_; }

  // nullopt when there is no file or it is empty; throws glove::GloveError
  // naming the file when it cannot be read or parsed.
  static std::optional<GloveProgress> read(const std::string& path);

 private:
  std::string path_;
  int fd_{-1};
};

}  // namespace vdr::glove_service
