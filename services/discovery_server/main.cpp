// vdr-discovery-server: one Fast DDS Discovery Server (a SERVER participant) on an address and
// port, until SIGINT or SIGTERM. Clients are the participants of common/dds that get this server
// in $VDR_DISCOVERY_SERVERS. The launcher passes the other servers of the deployment the same
// way: this one connects to them (redundant servers share what they know).

#include <vdr/dds/dds.hpp>
#include <vdr/dds/discovery_server.hpp>
#include <vdr/dds/shutdown.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{"Runs a Fast DDS Discovery Server for the participants of a VDR deployment.",
               "vdr-discovery-server"};
  int id = 0;
  std::string address;
  int port = 11811;
  std::optional<int> domain;
  std::string segment;
  std::string profiles;
  double report_period_s = 10.0;
  app.add_option("--id", id, "Server id, 0..255 (its GUID prefix follows from it)")
      ->check(CLI::Range(0, 255));
  app.add_option("--address", address, "IPv4 address to listen on (one of this machine's)")
      ->required();
  app.add_option("--port", port, "UDP port to listen on (default 11811)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--domain", domain, "DDS domain id (default $VDR_DOMAIN, else 0)");
  app.add_option("--segment", segment,
                 "Space-link segment, ground or space (default $VDR_SEGMENT, else none)");
  app.add_option("--qos-file", profiles,
                 "XML profiles (default $VDR_QOS_FILE, else the project's)");
  app.add_option("--report-period", report_period_s,
                 "Seconds between lines with the number of known participants (0: none)")
      ->check(CLI::Range(0.0, 3600.0));
  app.footer(
      "Peers: the other servers of $VDR_DISCOVERY_SERVERS (<id>:<segment>@<address>:<port>, "
      "comma-separated); this server's own id is left out.");
  CLI11_PARSE(app, argc, argv);

  dds::install_shutdown_handlers();
  try {
    dds::DiscoveryServerConfig config;
    config.domain_id = domain;
    config.profiles_file = profiles;
    config.self.id = id;
    config.self.address = address;
    config.self.port = port;
    if (segment.empty()) {
      if (const char* env = std::getenv("VDR_SEGMENT"); env != nullptr) segment = env;
    }
    if (!segment.empty()) {
      config.self.segment = link::link_segment_from_string(segment);
      if (!config.self.segment) {
        std::cerr << "vdr-discovery-server: error: segment '" << segment
                  << "': expected ground or space\n";
        return 2;
      }
    }
    for (const auto& server : dds::discovery_servers_from_environment()) {
      if (server.id != id) config.peers.push_back(server);
    }
    dds::DiscoveryServer server(config);
    std::cout << "[vdr-discovery-server] serving " << dds::to_string(config.self) << " on domain "
              << dds::resolve_domain_id(domain) << " (" << config.peers.size() << " peers)"
              << std::endl;
    const auto period = std::chrono::duration<double>(report_period_s);
    while (!dds::shutdown_requested()) {
      if (report_period_s <= 0.0) {
        dds::sleep_or_shutdown(std::chrono::hours(1));
        continue;
      }
      if (dds::sleep_or_shutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(period)))
        break;
      std::cout << "[vdr-discovery-server] participants known: " << server.known_participants()
                << std::endl;
    }
    std::cout << "[vdr-discovery-server] summary: participants_known="
              << server.known_participants() << " ever=" << server.ever_known_participants()
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "vdr-discovery-server: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
