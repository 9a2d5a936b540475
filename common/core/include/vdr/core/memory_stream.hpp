// A FILE* that writes into memory: where a C library reports to a stream
// (Qhull's diagnostics), its messages are collected for an exception or a note
// instead of reaching stderr.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace vdr::core {

class MemoryStream {
 public:
  MemoryStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~MemoryStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;

  // Null when the stream could not be opened.
  FILE* file() const { return file_; }
  // Everything written so far.
  std::string text() {
    if (file_ == nullptr) return {};
    std::fflush(file_);
    return buffer_ == nullptr ? std::string{} : std::string(buffer_, size_);
  }
  // Its first line, for a short message.
  std::string first_line() {
    const std::string all = text();
    return all.substr(0, all.find('\n'));
  }

 private:
  char* buffer_{nullptr};
  std::size_t size_{0};
  FILE* file_{nullptr};
};

}  // namespace vdr::core
