#include "progress.hpp"

#include <vdr/glove/error.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace vdr::glove_service {
namespace {

constexpr const char* kMagic = "vdr-glove-progress";
constexpr std::size_t kLineSize = 256;  // including the newline

std::uint64_t unsigned_field(const std::map<std::string, std::string>& fields, const char* key,
                             const std::string& source_name) {
  const auto it = fields.find(key);
  if (it == fields.end()) throw glove::GloveError(source_name + ": " + key + ": missing");
  const std::string& text = it->second;
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 19) {
    throw glove::GloveError(source_name + ": " + key + ": '" + text +
                            "' is not a whole number >= 0");
  }
  return std::stoull(text);
}

}  // namespace

std::string to_line(const GloveProgress& p) {
  std::ostringstream line;
  line << kMagic << " 1 run=" << (p.run_id.empty() ? "-" : p.run_id) << " source=" << p.source
       << " start_ns=" << p.start_system_ns << " period_ns=" << p.period_ns << " tick=" << p.tick
       << " sequence=" << p.sequence;
  std::string text = line.str();
  if (text.size() > kLineSize - 1) text.resize(kLineSize - 1);
  text.resize(kLineSize - 1, ' ');
  return text + "\n";
}

GloveProgress parse_progress(const std::string& line, const std::string& source_name) {
  std::istringstream in(line);
  std::string magic, version;
  in >> magic >> version;
  if (magic != kMagic || version != "1") {
    throw glove::GloveError(source_name + ": not a glove progress file (expected '" +
                            std::string(kMagic) + " 1 ...')");
  }
  std::map<std::string, std::string> fields;
  for (std::string word; in >> word;) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) {
      throw glove::GloveError(source_name + ": '" + word + "' is not key=value");
    }
    fields[word.substr(0, eq)] = word.substr(eq + 1);
  }
  GloveProgress p;
  const auto text = [&](const char* key) {
    const auto it = fields.find(key);
    if (it == fields.end()) throw glove::GloveError(source_name + ": " + key + ": missing");
    return it->second;
  };
  p.run_id = text("run");
  if (p.run_id == "-") p.run_id.clear();
  p.source = text("source");
  p.start_system_ns = unsigned_field(fields, "start_ns", source_name);
  p.period_ns = static_cast<std::int64_t>(unsigned_field(fields, "period_ns", source_name));
  p.tick = static_cast<std::int64_t>(unsigned_field(fields, "tick", source_name));
  p.sequence = unsigned_field(fields, "sequence", source_name);
  if (p.period_ns <= 0) throw glove::GloveError(source_name + ": period_ns: must be > 0");
  return p;
}

ProgressFile::ProgressFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw glove::GloveError(path_ + ": cannot open the progress file: " + std::strerror(errno));
  }
}

ProgressFile::~ProgressFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool ProgressFile::write(const GloveProgress& progress) {
  const std::string line = to_line(progress);
  return ::pwrite(fd_, line.data(), line.size(), 0) == static_cast<ssize_t>(line.size());
}

std::optional<GloveProgress> ProgressFile::read(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  std::ifstream in(path);
  if (!in) throw glove::GloveError(path + ": cannot read the progress file");
  std::string line;
  std::getline(in, line);
  if (line.find_first_not_of(" \t") == std::string::npos) return std::nullopt;
  return parse_progress(line, path);
}

}  // namespace vdr::glove_service
