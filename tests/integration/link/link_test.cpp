// The space link in the DDS transport, measured: a ground and a space
// participant in one process (intraprocess delivery off, from the test's own
// profile file), one DDS domain per test. Latencies are the samples' source
// timestamp to reception on this host's clock; the tests assert them against
// the configured link, never the duration of the test itself.

#include "link_test_util.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

namespace vdr::dds {
namespace {

using namespace std::chrono_literals;
using link_test::Crossing;
using link_test::median;
using link_test::write_periodic;

constexpr int kLatencyDomain = VDR_TEST_DOMAIN;
constexpr int kLossDomain = VDR_TEST_DOMAIN + 1;
constexpr int kSegmentDomain = VDR_TEST_DOMAIN + 2;
constexpr int kReliableDomain = VDR_TEST_DOMAIN + 3;
constexpr int kErrorDomain = VDR_TEST_DOMAIN + 4;
constexpr int kBandwidthDomain = VDR_TEST_DOMAIN + 5;
constexpr int kOutageDomain = VDR_TEST_DOMAIN_OUTAGE;

// Upper allowance over the link's bound for delivery work after the due time:
// the transport's worker waking up, RTPS processing and the listener. Typical
// is 0.3 ms; on a shared 2-core machine under load single deliveries were seen
// 12 ms late (docs/space_link.md). Arrivals are never earlier than the bound,
// except by the difference between the steady clock (link) and the system
// clock (timestamps), kClockTolerance.
constexpr double kProcessingAllowance_s = 0.020;
constexpr double kClockTolerance_s = 0.001;

ParticipantConfig config(const std::string& name, int domain, const std::string& segment,
                         const std::string& link) {
  return link_test::participant_config(name, domain, segment, link, VDR_LINK_TEST_PROFILES,
                                       "link.participant");
}

// A ground writer and a space reader behind `link`, on `domain`.
Crossing ground_to_space(int domain, const std::string& link, const std::string& topic,
                         QosClass qos) {
  return Crossing(config("ground", domain, "ground", link),
                  {config("space", domain, "space", link)}, topic, qos);
}

TEST(SpaceLink, CrossingLatencyFollowsDelayAndJitter) {
  constexpr double kDelay_s = 0.2;
  constexpr double kJitter_s = 0.01;
  const std::string link = "custom:delay=0.2,jitter=0.01,seed=11";
  Crossing dut = ground_to_space(kLatencyDomain, link, "test/link/latency", QosClass::kStream);
  ASSERT_TRUE(dut.matched(15s));

  // 50 Hz: the period exceeds twice the jitter, so the link's no-reordering
  // rule never holds a sample back and the draws show unaltered.
  constexpr std::uint64_t kCount = 300;
  dut.write_and_wait(kCount, 20ms, 2s);

  ASSERT_TRUE(dut.received_most(kCount)) << "no loss configured";
  const auto latencies = dut.log().latencies();
  const double med = median(latencies);
  EXPECT_NEAR(med, kDelay_s, 0.005);
  double lowest = latencies.front();
  double highest = latencies.front();
  for (const double l : latencies) {
    lowest = std::min(lowest, l);
    highest = std::max(highest, l);
    EXPECT_GE(l, kDelay_s - kJitter_s - kClockTolerance_s);
    EXPECT_LE(l, kDelay_s + kJitter_s + kProcessingAllowance_s);
  }
  // The jitter is there: the draws spread over most of the interval.
  EXPECT_LT(lowest, kDelay_s - 0.5 * kJitter_s);
  EXPECT_GT(highest, kDelay_s + 0.5 * kJitter_s);
  std::printf(
      "[ measured ] crossing latency, %zu samples: median %.4f s, min %.4f s, max %.4f s "
      "(configured %.3f s +- %.3f s)\n",
      latencies.size(), med, lowest, highest, kDelay_s, kJitter_s);
}

TEST(SpaceLink, CrossingLossFollowsConfiguredRate) {
  constexpr double kLoss = 0.2;
  // No delay: the loss draws alone, and a short test.
  const std::string link = "custom:loss=0.2,seed=5";
  Crossing dut = ground_to_space(kLossDomain, link, "test/link/loss", QosClass::kStream);
  // Discovery itself crosses the lossy link: give it a few announcements.
  ASSERT_TRUE(dut.matched(15s));

  constexpr std::uint64_t kCount = 5000;
  write_periodic(dut.writer(), kCount, 1ms);
  std::this_thread::sleep_for(500ms);

  const double received = static_cast<double>(dut.log().distinct());
  const double measured_loss = 1.0 - received / static_cast<double>(kCount);
  // 5000 draws at 20 %: one standard deviation is 0.57 points.
  EXPECT_NEAR(measured_loss, kLoss, 0.02);
  for (const auto& [seq, values] : dut.log().samples()) {
    EXPECT_EQ(values.size(), 1u) << "sample " << seq << " delivered more than once";
  }
  std::printf(
      "[ measured ] crossing loss: %.0f of %llu received, loss %.2f %% (configured %.0f "
      "%%)\n",
      received, static_cast<unsigned long long>(kCount), 100.0 * measured_loss, 100.0 * kLoss);
}

TEST(SpaceLink, TrafficInsideASegmentIsNotDelayed) {
  const std::string link = "custom:delay=0.2,jitter=0.01,seed=3";
  // Reader 0 inside the ground segment, reader 1 across the link.
  Crossing dut(config("ground-writer", kSegmentDomain, "ground", link),
               {config("ground-reader", kSegmentDomain, "ground", link),
                config("space-reader", kSegmentDomain, "space", link)},
               "test/link/segment", QosClass::kStream);
  ASSERT_TRUE(dut.matched(15s));

  constexpr std::uint64_t kCount = 200;
  dut.write_and_wait(kCount, 10ms, 2s, 1);

  ASSERT_TRUE(dut.received_most(kCount, 0));
  const auto inside = dut.log(0).latencies();
  const double inside_median = median(inside);
  EXPECT_LT(inside_median, 0.005);
  for (const double l : inside) EXPECT_LT(l, 0.1) << "a sample inside the segment was delayed";

  // The same samples, read across the link, are delayed: the link is on.
  ASSERT_TRUE(dut.received_most(kCount, 1));
  const auto crossing = dut.log(1).latencies();
  const double crossing_median = median(crossing);
  EXPECT_NEAR(crossing_median, 0.2, 0.005);
  std::printf(
      "[ measured ] inside the ground segment: median %.5f s over %zu samples; across: "
      "median %.4f s\n",
      inside_median, inside.size(), crossing_median);
}

TEST(SpaceLink, ReliableTopicDeliversEverySampleOverLossyMoonLink) {
  // The moon preset (1.28 s) with 10 % loss on every datagram: data,
  // heartbeats, acknowledgements and discovery.
  const std::string link = "moon:loss=0.1,seed=17";
  const link::LinkConfig moon = link::parse_link_config(link);
  // Reported, not asserted: how long matching takes across this link.
  const auto created = std::chrono::steady_clock::now();
  Crossing dut = ground_to_space(kReliableDomain, link, "test/link/reliable", QosClass::kLockstep);
  ASSERT_TRUE(dut.matched(20s));
  const double matching_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - created).count();

  constexpr std::uint64_t kCount = 40;
  write_periodic(dut.writer(), kCount, 50ms);
  EXPECT_TRUE(dut.log().wait_for(kCount, 20s))
      << dut.log().distinct() << " of " << kCount << " samples arrived";
  EXPECT_TRUE(dut.writer().wait_for_acknowledgments(10s));

  const auto samples = dut.log().samples();
  ASSERT_EQ(samples.size(), kCount);
  std::uint64_t expected = 1;
  double repaired_max = 0.0;
  for (const auto& [seq, values] : samples) {
    EXPECT_EQ(seq, expected++);
    ASSERT_EQ(values.size(), 1u) << "sample " << seq << " delivered more than once";
    EXPECT_GE(values[0], moon.one_way_delay_s - moon.jitter_s - kClockTolerance_s);
    repaired_max = std::max(repaired_max, values[0]);
  }
  std::printf(
      "[ measured ] reliable over %.2f s with 10 %% loss: matched after %.1f s, %zu of "
      "%llu delivered, slowest %.3f s\n",
      moon.one_way_delay_s, matching_s, samples.size(), static_cast<unsigned long long>(kCount),
      repaired_max);
}

TEST(SpaceLink, BandwidthCapPacesABurst) {
  constexpr double kBandwidth_bps = 2e5;
  // No delay, and a transmitter queue long enough for the whole burst.
  const std::string link = "custom:bw=2e5,queue=5,seed=4";
  Crossing dut = ground_to_space(kBandwidthDomain, link, "test/link/bandwidth", QosClass::kStream);
  ASSERT_TRUE(dut.matched(15s));
  // Let the discovery traffic, which shares the transmitter, drain.
  std::this_thread::sleep_for(1s);

  constexpr std::uint64_t kCount = 50;
  for (std::uint64_t seq = 1; seq <= kCount; ++seq) dut.writer().write(link_test::command(seq));
  ASSERT_TRUE(dut.log().wait_for(kCount, 10s)) << dut.log().distinct() << " of " << kCount;

  // Each sample waits for the ones before it: latency grows by one datagram's
  // transmission time per sample.
  const auto samples = dut.log().samples();
  std::vector<double> steps;
  double previous = samples.begin()->second.at(0);
  for (auto it = std::next(samples.begin()); it != samples.end(); ++it) {
    steps.push_back(it->second.at(0) - previous);
    previous = it->second.at(0);
  }
  const double step = median(steps);
  // At least an RTPS header (20 octets) plus IPv4/UDP (28) per datagram, at
  // most an Ethernet MTU.
  EXPECT_GT(step, (20.0 + 28.0) * 8.0 / kBandwidth_bps);
  EXPECT_LT(step, 1500.0 * 8.0 / kBandwidth_bps);
  std::size_t regular = 0;
  for (const double d : steps) regular += std::abs(d - step) < 0.002 ? 1 : 0;
  // A discovery announcement may slip in between two samples.
  EXPECT_GE(regular, steps.size() * 9 / 10);
  const double spread = previous - samples.begin()->second.at(0);
  EXPECT_GT(spread, 0.9 * step * static_cast<double>(kCount - 1));
  std::printf(
      "[ measured ] %.0f bit/s cap, burst of %llu: %.4f s per sample (a %.0f-octet "
      "datagram), spread %.3f s\n",
      kBandwidth_bps, static_cast<unsigned long long>(kCount), step,
      step * kBandwidth_bps / 8.0 - 28.0, spread);
}

// VDR_LINK_CONTROL (docs/space_link.md, "Outages"): "down" in the file drops
// every crossing datagram, "up" ends the outage; traffic inside a segment is
// never touched.
TEST(SpaceLink, AnOutageByTheControlFileDropsEveryCrossingUntilItIsLifted) {
  const std::string control =
      (std::filesystem::temp_directory_path() / ("vdr-link-control-" + std::to_string(::getpid())))
          .string();
  const auto set_link = [&](const char* word) {
    std::ofstream(control + ".tmp") << word << "\n";
    std::filesystem::rename(control + ".tmp", control);
    // The transport looks at the file at most every 20 ms.
    std::this_thread::sleep_for(100ms);
  };
  set_link("up");
  ::setenv("VDR_LINK_CONTROL", control.c_str(), 1);
  const std::string link = "custom:delay=0.02,seed=9";
  Crossing dut(config("ground-writer", kOutageDomain, "ground", link),
               {config("space-reader", kOutageDomain, "space", link),
                config("ground-reader", kOutageDomain, "ground", link)},
               "test/link/outage", QosClass::kStream);
  ::unsetenv("VDR_LINK_CONTROL");
  ASSERT_TRUE(dut.matched(15s));

  const auto write_range = [&](std::uint64_t first, std::uint64_t last) {
    for (std::uint64_t seq = first; seq <= last; ++seq) {
      dut.writer().write(link_test::command(seq));
      std::this_thread::sleep_for(5ms);
    }
    std::this_thread::sleep_for(300ms);  // more than the delay: everything due has arrived
  };
  const auto received_in = [&](std::size_t reader, std::uint64_t first, std::uint64_t last) {
    std::size_t n = 0;
    for (const auto& [seq, values] : dut.log(reader).samples()) n += seq >= first && seq <= last;
    return n;
  };
  write_range(1, 100);
  set_link("down");
  write_range(101, 200);
  set_link("up");
  write_range(201, 300);

  EXPECT_GE(received_in(0, 1, 100), 95u) << "before the outage";
  EXPECT_EQ(received_in(0, 101, 200), 0u) << "during the outage";
  EXPECT_GE(received_in(0, 201, 300), 95u) << "after the outage";
  EXPECT_GE(received_in(1, 101, 200), 95u)
      << "inside the ground segment, the outage changes nothing";
  std::filesystem::remove(control);
  std::printf(
      "[ measured ] across the link: %zu, %zu, %zu of 100 before, during, after the outage\n",
      received_in(0, 1, 100), received_in(0, 101, 200), received_in(0, 201, 300));
}

TEST(SpaceLink, BadSegmentOrLinkNamesTheInput) {
  ParticipantConfig bad_segment = config("bad", kErrorDomain, "ground", "none");
  bad_segment.segment = "orbit";
  try {
    Participant p(bad_segment);
    FAIL() << "segment 'orbit' was accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("ParticipantConfig.segment='orbit'"), std::string::npos)
        << e.what();
  }

  ParticipantConfig from_env = config("env", kErrorDomain, "space", "none");
  from_env.link.reset();
  ::setenv("VDR_LINK", "mars", 1);
  try {
    Participant p(from_env);
    FAIL() << "VDR_LINK=mars was accepted";
  } catch (const DdsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("VDR_LINK"), std::string::npos) << what;
    EXPECT_NE(what.find("'mars'"), std::string::npos) << what;
  }
  ::unsetenv("VDR_LINK");

  ParticipantConfig no_segment = config("lonely", kErrorDomain, "", "moon");
  ::unsetenv("VDR_SEGMENT");
  EXPECT_THROW(Participant p(no_segment), DdsError);
}

}  // namespace
}  // namespace vdr::dds
