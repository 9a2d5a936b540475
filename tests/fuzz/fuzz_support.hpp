#pragma once
// Helpers shared by the libFuzzer harnesses (one program per input parser).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace vdr::fuzz {

// The input as text (it may hold NUL bytes).
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// For parsers that only read files: the input written to one file per process
// (overwritten by each run), whose path is returned.
inline std::string write_input_file(const std::uint8_t* data, std::size_t size,
                                    const std::string& extension) {
  static const std::string path =
      "/tmp/vdr-fuzz-" + std::to_string(::getpid()) + "-input" + extension;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace vdr::fuzz
