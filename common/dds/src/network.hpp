#pragma once
// Interface binding and discovery-server clients for a participant's QoS. Private to vdr_dds.

#include <vdr/dds/discovery_server.hpp>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <string>
#include <vector>

namespace vdr::dds::detail {

// The GUID prefix of discovery server `server.id`, marked with its segment like every participant
// of that segment (link_transport.hpp; no mark without a segment):
//   [0..1] eProsima vendor id  [2..3] "DS"  [4] id  [5..6] 0  [7] segment mark
//   [8..9] 0xFF  [10] 'V'  [11] segment mark
eprosima::fastrtps::rtps::GuidPrefix_t discovery_server_prefix(
    const DiscoveryServerAddress& server);

// Applies to a QoS loaded from its profile, before the link setup: with `interface`, every UDPv4
// transport of the profile (or a new one) listens and sends on that address only; with `servers`,
// the participant is a CLIENT of each of them. Descriptors are copied, never changed in place
// (the profile's are shared by every participant of the process).
void apply_network_setup(const std::string& interface,
                         const std::vector<DiscoveryServerAddress>& servers,
                         eprosima::fastdds::dds::DomainParticipantQos& qos);

// "discovery servers 0:ground@10.0.0.1:11811, ..." for messages.
std::string describe_servers(const std::vector<DiscoveryServerAddress>& servers);

}  // namespace vdr::dds::detail
