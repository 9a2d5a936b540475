// udp-capture: what crosses the wire, for the DDS Security tests. Captures
// every IPv4 UDP datagram on every interface (an AF_PACKET socket: needs
// CAP_NET_RAW) whose source or destination port is in [--port-min,
// --port-max] (a DDS domain's RTPS ports) for --duration seconds, and writes
// their payloads, one after the other, to --out. Prints
// "captured <datagrams> <bytes>" at the end.
// Exit codes: 0 done, 1 socket or file error, 2 bad options.

#include <CLI/CLI.hpp>

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"Captures the UDP payloads of a port range (tests/integration/security).",
               "udp-capture"};
  int port_min = 0, port_max = 0;
  double duration_s = 1.0;
  std::string out_path;
  app.add_option("--port-min", port_min, "Lowest port")->required()->check(CLI::Range(1, 65535));
  app.add_option("--port-max", port_max, "Highest port")->required()->check(CLI::Range(1, 65535));
  app.add_option("--duration", duration_s, "Seconds of capture")
      ->required()
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_path, "File for the payloads")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  // SOCK_DGRAM: the link-layer header is removed, every packet starts at its IP header.
  const int fd = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
  if (fd < 0) {
    std::cerr << "udp-capture: error: AF_PACKET socket: " << std::strerror(errno)
              << " (needs CAP_NET_RAW)\n";
    return 1;
  }
  std::ofstream out(out_path, std::ios::binary);
  if (!out) {
    std::cerr << "udp-capture: error: cannot write " << out_path << "\n";
    return 1;
  }
  std::cout << "capturing" << std::endl;
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::duration<double>(duration_s));
  std::uint64_t datagrams = 0, bytes = 0;
  static unsigned char buffer[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n < static_cast<ssize_t>(sizeof(iphdr))) continue;
    const auto* ip = reinterpret_cast<const iphdr*>(buffer);
    const std::size_t ip_len = ip->ihl * 4u;
    if (ip->version != 4 || ip->protocol != IPPROTO_UDP ||
        static_cast<std::size_t>(n) < ip_len + sizeof(udphdr)) {
      continue;
    }
    const auto* udp = reinterpret_cast<const udphdr*>(buffer + ip_len);
    const int src = ntohs(udp->source), dst = ntohs(udp->dest);
    const bool ours = (src >= port_min && src <= port_max) || (dst >= port_min && dst <= port_max);
    if (!ours) continue;
    const std::size_t payload = static_cast<std::size_t>(n) - ip_len - sizeof(udphdr);
    out.write(reinterpret_cast<const char*>(buffer + ip_len + sizeof(udphdr)),
              static_cast<std::streamsize>(payload));
    ++datagrams;
    bytes += payload;
  }
  ::close(fd);
  out.close();
  std::cout << "captured " << datagrams << " " << bytes << std::endl;
  return out ? 0 : 1;
}
