#pragma once
// The check of a QoS profile file (Fast DDS XML) that every participant's
// profiles go through, apart from the rest of the DDS layer so that it can be
// exercised alone (tests/fuzz/fuzz_qos.cpp).

#include <vdr/dds/dds.hpp>

#include <string>

namespace vdr::dds {

// Loads the profiles of `path` into Fast DDS's process-wide registry. Throws
// DdsError naming the file when it is missing, unreadable or not a valid
// Fast DDS XML profile file (Fast DDS logs the parser's reasons).
void load_profiles_file(const std::string& path);

}  // namespace vdr::dds
