#include <vdr/dds/dds.hpp>
#include <vdr/dds/discovery_server.hpp>
#include <vdr/dds/profiles_file.hpp>

#include "link_transport.hpp"
#include "network.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <arpa/inet.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <set>

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace vdr::dds {

namespace {

bool is_ipv4(const std::string& text) {
  in_addr parsed{};
  return ::inet_pton(AF_INET, text.c_str(), &parsed) == 1;
}

std::optional<int> integer(const std::string& text, int lo, int hi) {
  if (text.empty() || text.size() > 6 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  const int value = std::stoi(text);
  if (value < lo || value > hi) return std::nullopt;
  return value;
}

DiscoveryServerAddress parse_entry(const std::string& entry, const std::string& origin) {
  const auto fail = [&](const std::string& problem) -> DdsError {
    return DdsError(origin + ": '" + entry + "': " + problem +
                    " (expected <id>:<segment>@<IPv4 address>:<port>)");
  };
  const std::size_t at = entry.find('@');
  if (at == std::string::npos) throw fail("no '@'");
  const std::string who = entry.substr(0, at);
  const std::string where = entry.substr(at + 1);
  const std::size_t colon = who.find(':');
  const std::size_t port_colon = where.rfind(':');
  if (colon == std::string::npos) throw fail("no ':' between id and segment");
  if (port_colon == std::string::npos) throw fail("no ':' before the port");
  DiscoveryServerAddress out;
  const auto id = integer(who.substr(0, colon), 0, 255);
  if (!id) throw fail("the id must be an integer in 0..255");
  out.id = *id;
  const std::string segment = who.substr(colon + 1);
  if (segment != "none") {
    out.segment = link::link_segment_from_string(segment);
    if (!out.segment) throw fail("the segment must be ground, space or none");
  }
  out.address = where.substr(0, port_colon);
  if (!is_ipv4(out.address)) throw fail("'" + out.address + "' is not an IPv4 address");
  const auto port = integer(where.substr(port_colon + 1), 1, 65535);
  if (!port) throw fail("the port must be an integer in 1..65535");
  out.port = *port;
  return out;
}

std::string getenv_string(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

rtps::Locator_t udp_locator(const std::string& address, int port) {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(locator, address);
  locator.port = static_cast<std::uint32_t>(port);
  return locator;
}

frtps::RemoteServerAttributes remote_server(const DiscoveryServerAddress& server) {
  frtps::RemoteServerAttributes out;
  out.guidPrefix = detail::discovery_server_prefix(server);
  out.metatrafficUnicastLocatorList.push_back(udp_locator(server.address, server.port));
  return out;
}

}  // namespace

std::vector<DiscoveryServerAddress> parse_discovery_servers(const std::string& text,
                                                            const std::string& origin) {
  std::vector<DiscoveryServerAddress> out;
  std::set<int> ids;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find(',', begin);
    if (end == std::string::npos) end = text.size();
    const std::string entry = text.substr(begin, end - begin);
    if (entry.empty()) throw DdsError(origin + ": an empty entry in '" + text + "'");
    out.push_back(parse_entry(entry, origin));
    if (!ids.insert(out.back().id).second) {
      throw DdsError(origin + ": server id " + std::to_string(out.back().id) + " appears twice");
    }
    begin = end + 1;
  }
  return out;
}

std::string to_string(const DiscoveryServerAddress& server) {
  return std::to_string(server.id) + ":" +
         (server.segment ? std::string(link::to_string(*server.segment)) : std::string("none")) +
         "@" + server.address + ":" + std::to_string(server.port);
}

std::vector<DiscoveryServerAddress> discovery_servers_from_environment() {
  const std::string text = getenv_string("VDR_DISCOVERY_SERVERS");
  if (text.empty()) return {};
  return parse_discovery_servers(text, "VDR_DISCOVERY_SERVERS");
}

std::string interface_from_environment() {
  const std::string text = getenv_string("VDR_DDS_INTERFACE");
  if (!text.empty() && !is_ipv4(text)) {
    throw DdsError("VDR_DDS_INTERFACE='" + text + "': not an IPv4 address");
  }
  return text;
}

namespace detail {

rtps::GuidPrefix_t discovery_server_prefix(const DiscoveryServerAddress& server) {
  const rtps::octet mark = !server.segment                                 ? '-'
                           : *server.segment == link::LinkSegment::kGround ? 'G'
                                                                           : 'S';
  rtps::GuidPrefix_t prefix;
  prefix.value[0] = rtps::c_VendorId_eProsima[0];
  prefix.value[1] = rtps::c_VendorId_eProsima[1];
  prefix.value[2] = 'D';
  prefix.value[3] = 'S';
  prefix.value[4] = static_cast<rtps::octet>(server.id);
  prefix.value[5] = 0;
  prefix.value[6] = 0;
  prefix.value[7] = mark;
  prefix.value[8] = 0xFF;
  prefix.value[9] = 0xFF;
  prefix.value[10] = 'V';
  prefix.value[11] = mark;
  return prefix;
}

void apply_network_setup(const std::string& interface,
                         const std::vector<DiscoveryServerAddress>& servers,
                         fdds::DomainParticipantQos& qos) {
  if (!interface.empty()) {
    bool any_udp = false;
    for (auto& descriptor : qos.transport().user_transports) {
      if (auto udp = std::dynamic_pointer_cast<frtps::UDPv4TransportDescriptor>(descriptor)) {
        auto bound = std::make_shared<frtps::UDPv4TransportDescriptor>(*udp);
        bound->interfaceWhiteList = {interface};
        descriptor = bound;
        any_udp = true;
      }
    }
    if (!any_udp) {
      // The builtin transports would add shared memory, which no other host can reach.
      auto udp = std::make_shared<frtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList = {interface};
      qos.transport().user_transports.push_back(udp);
      qos.transport().use_builtin_transports = false;
    }
  }
  if (servers.empty()) return;
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol::CLIENT;
  discovery.m_DiscoveryServers.clear();
  for (const auto& server : servers) discovery.m_DiscoveryServers.push_back(remote_server(server));
}

std::string describe_servers(const std::vector<DiscoveryServerAddress>& servers) {
  std::string out = "discovery servers ";
  for (std::size_t i = 0; i < servers.size(); ++i)
    out += (i ? ", " : "") + dds::to_string(servers[i]);
  return out;
}

}  // namespace detail

// ----------------------------------------------------------- DiscoveryServer

struct DiscoveryServer::Impl : public fdds::DomainParticipantListener {
  fdds::DomainParticipant* participant{nullptr};
  std::mutex mutex;
  std::set<rtps::GuidPrefix_t> known;  // guarded by mutex
  std::atomic<int> ever{0};

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex);
    const auto& prefix = info.info.m_guid.guidPrefix;
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
        if (known.insert(prefix).second) ever.fetch_add(1);
        break;
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
        known.erase(prefix);
        break;
      default:
        break;
    }
  }
};

DiscoveryServer::DiscoveryServer(const DiscoveryServerConfig& config)
    : impl_(std::make_unique<Impl>()) {
  const int domain = resolve_domain_id(config.domain_id);
  std::string profiles = config.profiles_file;
  if (profiles.empty()) profiles = getenv_string("VDR_QOS_FILE");
  if (profiles.empty()) profiles = getenv_string("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (profiles.empty()) profiles = default_profiles_file();
  load_profiles_file(profiles);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("vdr.participant", qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("participant profile 'vdr.participant' not found in '" + profiles + "'");
  }
  const std::string name = "vdr-discovery-server-" + std::to_string(config.self.id);
  qos.name(name);
  detail::apply_network_setup(config.self.address, {}, qos);
  try {
    const std::string segment =
        config.self.segment ? std::string(link::to_string(*config.self.segment)) : std::string();
    // A server without a segment stays outside the link even with $VDR_LINK set.
    const link::LinkSetup link =
        config.self.segment ? link::resolve_link_setup(config.link, segment) : link::LinkSetup{};
    detail::apply_link_setup(link, name, qos);
  } catch (const link::LinkError& e) {
    throw DdsError(name + ": " + e.what());
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol::SERVER;
  discovery.m_DiscoveryServers.clear();
  for (const auto& peer : config.peers) discovery.m_DiscoveryServers.push_back(remote_server(peer));
  qos.wire_protocol().prefix = detail::discovery_server_prefix(config.self);
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(
      udp_locator(config.self.address, config.self.port));
  impl_->participant =
      factory->create_participant(domain, qos, impl_.get(), fdds::StatusMask::none());
  if (impl_->participant == nullptr) {
    throw DdsError("cannot create discovery server " + to_string(config.self) + " on domain " +
                   std::to_string(domain) + " (address not on this machine, or port in use?)");
  }
}

DiscoveryServer::~DiscoveryServer() {
  if (impl_->participant == nullptr) return;
  impl_->participant->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

int DiscoveryServer::known_participants() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return static_cast<int>(impl_->known.size());
}

int DiscoveryServer::ever_known_participants() const { return impl_->ever.load(); }

}  // namespace vdr::dds
