#include <vdr/dds/profiles_file.hpp>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <filesystem>
#include <fstream>
#include <system_error>

namespace vdr::dds {

void load_profiles_file(const std::string& path) {
  namespace fdds = eprosima::fastdds::dds;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw DdsError("QoS profile file '" + path + "': no such file");
  }
  if (!std::ifstream(path).good()) {
    throw DdsError("QoS profile file '" + path + "': cannot be read");
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw DdsError("QoS profile file '" + path +
                   "': not a valid Fast DDS XML profile file (the parser's messages above "
                   "give the line)");
  }
}

}  // namespace vdr::dds
