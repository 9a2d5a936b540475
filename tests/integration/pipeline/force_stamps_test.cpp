// vdr-force as a process, fed ContactSets by this test: one set stamped 10^6 s
// in the future used to make every later set stale for good (ContactForces
// stopped, silently), and a depth of 1e30 m became 2.5e35 N. Both sets must be
// rejected and counted, and every other set must give its ContactForces.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;

const std::string kBin = VDR_BIN_DIR;
const std::string kCylinder = std::string(VDR_MODELS_DIR) + "/cylinder.urdf";
constexpr std::uint64_t kFutureSequence = 6;
constexpr std::uint64_t kDeepSequence = 21;
constexpr std::uint64_t kSets = 30;

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

// index_tip pressing 1 mm into the cylinder along world +z.
msg::ContactSet contact_set(std::uint64_t sequence, std::uint64_t stamp_ns, double depth_m) {
  msg::ContactSet s;
  s.source_id("collision");
  s.header().sequence_number(sequence);
  s.header().source_stamp_ns(stamp_ns);
  msg::Contact c;
  c.link("index_tip");
  c.object("cylinder");
  c.normal_world().z(1.0);
  c.depth_m(depth_m);
  c.T_object_link().orientation().w(1.0);
  c.T_object_link().position_m().z(0.03);
  c.T_world_object().orientation().w(1.0);
  s.contacts().push_back(c);
  return s;
}

TEST(ForceStamps, AFutureStampOrAnAbsurdDepthIsRejectedAndLaterSetsAreComputed) {
  const std::string dir = test::make_temp_dir("vdr-force-stamps-test");
  dds::ParticipantConfig config;
  config.domain_id = VDR_TEST_DOMAIN;
  config.name = "force-stamps-test";
  dds::Participant participant(config);
  std::mutex mutex;
  std::vector<msg::ContactForces> forces;  // guarded by mutex
  dds::Reader<msg::ContactForces> reader(participant, topics::kContactForces,
                                         dds::QosClass::kLockstep,
                                         [&](const msg::ContactForces& f, const dds::SampleInfo&) {
                                           std::lock_guard<std::mutex> lock(mutex);
                                           forces.push_back(f);
                                         });
  dds::Writer<msg::ContactSet> writer(participant, topics::kContactSet, dds::QosClass::kLockstep);
  test::Process force({kBin + "/vdr-force", "--object", kCylinder, "--qos", "lockstep", "--domain",
                       std::to_string(VDR_TEST_DOMAIN)},
                      dir + "/force.log");
  ASSERT_TRUE(writer.wait_for_readers(1, 20s)) << force.log();
  ASSERT_TRUE(reader.wait_for_writers(1, 20s)) << force.log();

  for (std::uint64_t seq = 1; seq <= kSets; ++seq) {
    std::uint64_t stamp = now_ns();
    double depth_m = 1e-3;
    if (seq == kFutureSequence) stamp += 1'000'000ULL * 1'000'000'000ULL;  // 10^6 s ahead
    if (seq == kDeepSequence) depth_m = 1e30;
    ASSERT_TRUE(writer.write(contact_set(seq, stamp, depth_m)));
    std::this_thread::sleep_for(10ms);
  }
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  const auto received = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return forces.size();
  };
  while (received() < kSets - 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);  // nothing more may come
  force.signal(SIGINT);
  const auto status = force.wait(20s);
  ASSERT_TRUE(status.has_value()) << force.log();
  EXPECT_EQ(*status, 0) << force.log();

  const std::string log = force.log();
  std::lock_guard<std::mutex> lock(mutex);
  std::set<std::uint64_t> sequences;
  for (const auto& f : forces) {
    sequences.insert(f.header().sequence_number());
    ASSERT_EQ(f.forces().size(), 1U);
    const double n = f.forces()[0].normal_force_n();
    ASSERT_TRUE(std::isfinite(n) && n < 1e4) << "set " << f.header().sequence_number() << ": " << n;
  }
  std::set<std::uint64_t> expected;
  for (std::uint64_t seq = 1; seq <= kSets; ++seq) {
    if (seq != kFutureSequence && seq != kDeepSequence) expected.insert(seq);
  }
  EXPECT_EQ(sequences, expected) << log;
  EXPECT_EQ(forces.size(), expected.size()) << log;
  EXPECT_EQ(test::summary_value(log, "future"), "1") << log;
  EXPECT_EQ(test::summary_value(log, "too_deep"), "1") << log;
  EXPECT_EQ(test::summary_value(log, "stale"), "0") << log;
  EXPECT_EQ(test::summary_value(log, "processed"), std::to_string(expected.size())) << log;
  EXPECT_NE(log.find("ContactSet 6 rejected: source stamp"), std::string::npos) << log;
  EXPECT_NE(
      log.find("ContactSet 21 rejected: contacts[0] (index_tip/cylinder): deformation 1e+30 m "
               "exceeds max_deformation_m (0.1 m)"),
      std::string::npos)
      << log;
}

}  // namespace
}  // namespace vdr
