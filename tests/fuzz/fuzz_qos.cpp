// The QoS profile file check (common/dds, load_profiles_file): what every
// program does with --qos-file before it creates a participant. Fast DDS keeps
// what it loaded (and the names of the files) in a process-wide registry,
// emptied after each input so that every input is parsed afresh.

#include "fuzz_support.hpp"

#include <vdr/dds/profiles_file.hpp>

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/log/Log.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Fast DDS logs every parse error on a thread of its own; the messages would
  // swamp the run.
  static const bool quiet = [] {
    eprosima::fastdds::dds::Log::ClearConsumers();
    return true;
  }();
  (void)quiet;
  const std::string path = vdr::fuzz::write_input_file(data, size, ".xml");
  try {
    vdr::dds::load_profiles_file(path);
  } catch (const vdr::dds::DdsError&) {
  }
  eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
  return 0;
}
