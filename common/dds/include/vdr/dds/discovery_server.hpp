#pragma once
// Discovery without multicast (docs/deployment.md): Fast DDS's Discovery Server. Participants are
// clients of the servers named in $VDR_DISCOVERY_SERVERS, which the launcher sets for every service
// of a `discovery: server` deployment; vdr-discovery-server runs a server. Participants bind to
// the address in $VDR_DDS_INTERFACE when it is set (the launcher sets the host's address).
//
// $VDR_DISCOVERY_SERVERS: comma-separated "<id>:<segment>@<IPv4 address>:<port>", e.g.
// "0:ground@10.0.0.1:11811,1:space@10.0.0.2:11811"; <segment> is ground, space or none. A server's
// GUID prefix follows from its id and segment, so clients need no more than this list; a server of
// a segment is on the space link like any participant of that segment (docs/space_link.md).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vdr/link/link.hpp>

namespace vdr::dds {

struct DiscoveryServerAddress {
  int id{0};  // 0..255, unique among the servers of a domain
  std::optional<link::LinkSegment> segment;
  std::string address;  // IPv4, dotted
  int port{0};          // UDP, 1..65535
};

// Parses the $VDR_DISCOVERY_SERVERS format; throws DdsError naming `origin` and the bad entry.
std::vector<DiscoveryServerAddress> parse_discovery_servers(const std::string& text,
                                                            const std::string& origin);
// "<id>:<segment>@<address>:<port>", the inverse of one entry of parse_discovery_servers().
std::string to_string(const DiscoveryServerAddress& server);

// The servers of $VDR_DISCOVERY_SERVERS (empty when unset or empty: multicast discovery) and the
// address of $VDR_DDS_INTERFACE (empty: every interface). Throws DdsError on a malformed value.
std::vector<DiscoveryServerAddress> discovery_servers_from_environment();
std::string interface_from_environment();

struct DiscoveryServerConfig {
  std::optional<int> domain_id;  // as ParticipantConfig
  std::string profiles_file;     // as ParticipantConfig; its participant profile gives leases
  DiscoveryServerAddress self;   // its id, segment, and the address and port it listens on
  // The other servers of the deployment, which this one connects to so that clients of
  // different servers discover each other (redundant servers).
  std::vector<DiscoveryServerAddress> peers;
  // The space link of its segment: nullopt: $VDR_LINK, as ParticipantConfig.
  std::optional<link::LinkConfig> link;
};

// A Fast DDS SERVER participant, until destroyed.
class DiscoveryServer {
 public:
  explicit DiscoveryServer(const DiscoveryServerConfig& config);  // throws DdsError
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

  // Participants (clients and peer servers) it knows now, and has ever known.
  int known_participants() const;
  int ever_known_participants() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdr::dds
