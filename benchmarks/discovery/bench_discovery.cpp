// bench_discovery: how long N participants take to discover each other, with multicast (Fast
// DDS's simple discovery) and with a discovery server on 127.0.0.1 (common/dds's client mode).
// Each participant has one writer and one reader of one topic; discovery is complete when every
// writer has matched all N readers. Each round creates the participants at once, times that, and
// deletes them; prints one line per mode with the median and the extremes over the rounds.

#include <vdr/dds/dds.hpp>
#include <vdr/dds/discovery_server.hpp>
#include <vdr/stats/stats.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/grasp.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace vdr;
using Clock = std::chrono::steady_clock;

struct Member {
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Writer<msg::GraspEvent>> writer;
  std::unique_ptr<dds::Reader<msg::GraspEvent>> reader;
};

// Seconds from the first participant's creation until every writer matched `n` readers;
// negative when `timeout_s` passed first.
double discover(int n, int domain, double timeout_s) {
  std::vector<Member> members(static_cast<std::size_t>(n));
  const auto start = Clock::now();
  for (int i = 0; i < n; ++i) {
    dds::ParticipantConfig config;
    config.domain_id = domain;
    config.name = "bench-discovery-" + std::to_string(i);
    auto& m = members[static_cast<std::size_t>(i)];
    m.participant = std::make_unique<dds::Participant>(config);
    m.writer = std::make_unique<dds::Writer<msg::GraspEvent>>(*m.participant, "bench/Discovery",
                                                              dds::QosClass::kEvent);
    m.reader = std::make_unique<dds::Reader<msg::GraspEvent>>(*m.participant, "bench/Discovery",
                                                              dds::QosClass::kEvent);
  }
  const auto deadline = start + std::chrono::duration<double>(timeout_s);
  for (auto& m : members) {
    while (m.writer->stats().matched_readers < n) {
      if (Clock::now() > deadline) return -1.0;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Discovery time of N participants, multicast vs a discovery server.",
               "bench_discovery"};
  std::vector<int> counts{7, 50};
  int rounds = 5;
  int domain = 107;
  int port = 11911;
  double timeout_s = 60.0;
  std::string mode = "both";
  app.add_option("--participants", counts, "Participant counts (default 7 50)")->delimiter(',');
  app.add_option("--rounds", rounds, "Rounds per count and mode (default 5)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--domain", domain, "DDS domain (default 107)")->check(CLI::Range(0, 232));
  app.add_option("--port", port, "UDP port of the discovery server on 127.0.0.1 (default 11911)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--timeout", timeout_s, "Seconds a round may take (default 60)")
      ->check(CLI::PositiveNumber);
  app.add_option("--mode", mode, "multicast, server or both (default)")
      ->check(CLI::IsMember({"multicast", "server", "both"}));
  CLI11_PARSE(app, argc, argv);
  for (const int n : counts) {
    if (n < 1 || n > 500) {
      std::cerr << "bench_discovery: --participants " << n << ": expected 1..500\n";
      return 2;
    }
  }
  try {
    for (const bool server_mode : {false, true}) {
      if (mode != "both" && (mode == "server") != server_mode) continue;
      std::unique_ptr<dds::DiscoveryServer> server;
      if (server_mode) {
        dds::DiscoveryServerConfig config;
        config.domain_id = domain;
        config.self.address = "127.0.0.1";
        config.self.port = port;
        server = std::make_unique<dds::DiscoveryServer>(config);
        ::setenv("VDR_DISCOVERY_SERVERS", ("0:none@127.0.0.1:" + std::to_string(port)).c_str(), 1);
        // The clients on the server's interface: their announced locators must be ones the
        // server's loopback-bound transport can reach.
        ::setenv("VDR_DDS_INTERFACE", "127.0.0.1", 1);
      } else {
        ::unsetenv("VDR_DISCOVERY_SERVERS");
        ::unsetenv("VDR_DDS_INTERFACE");
      }
      for (const int n : counts) {
        std::vector<double> times;
        int timeouts = 0;
        for (int r = 0; r < rounds; ++r) {
          const double t = discover(n, domain, timeout_s);
          if (t < 0) {
            ++timeouts;
          } else {
            times.push_back(t);
          }
          // Let the deleted participants' goodbyes pass before the next round.
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
        }
        std::cout << std::fixed << std::setprecision(3) << (server_mode ? "server   " : "multicast")
                  << " participants=" << n << " rounds=" << rounds;
        if (!times.empty()) {
          const stats::Summary summary = stats::summarize(times);
          std::cout << " median_s=" << *stats::median(times) << " min_s=" << summary.min
                    << " max_s=" << summary.max;
        }
        std::cout << " timeouts=" << timeouts << std::endl;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_discovery: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
