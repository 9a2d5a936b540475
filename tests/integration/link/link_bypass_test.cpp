// Nothing bypasses the space link with the project's own profiles and the
// library's default settings (intraprocess delivery on): a ground writer, a
// space reader and a second ground reader, all in one process. A binary of its
// own, so that no other test's library settings are loaded in its process.

#include "link_test_util.hpp"

#include <gtest/gtest.h>

namespace vdr::dds {
namespace {

using namespace std::chrono_literals;
using link_test::Crossing;
using link_test::median;

TEST(SpaceLinkBypass, SameProcessAcrossSegmentsStillCrossesTheLink) {
  constexpr double kDelay_s = 0.1;
  const std::string link = "custom:delay=0.1,seed=2";
  auto config = [&](const std::string& name, const std::string& segment) {
    return link_test::participant_config(name, VDR_TEST_DOMAIN, segment, link,
                                         default_profiles_file(), "vdr.participant");
  };
  // Reader 0 inside the ground segment, reader 1 across the link.
  Crossing dut(config("ground", "ground"),
               {config("ground-viewer", "ground"), config("space", "space")}, "test/link/bypass",
               QosClass::kStream);
  ASSERT_TRUE(dut.matched(15s));

  constexpr std::uint64_t kCount = 100;
  dut.write_and_wait(kCount, 20ms, 2s, 1);

  ASSERT_TRUE(dut.received_most(kCount, 1));
  const auto crossing = dut.log(1).latencies();
  for (const double l : crossing) EXPECT_GE(l, kDelay_s - 0.001) << "a sample bypassed the link";
  EXPECT_NEAR(median(crossing), kDelay_s, 0.005);

  // Inside the ground segment the same process may deliver directly.
  ASSERT_TRUE(dut.received_most(kCount, 0));
  const auto inside = dut.log(0).latencies();
  EXPECT_LT(median(inside), 0.005);
  std::printf(
      "[ measured ] project profile, one process: across median %.4f s, inside median "
      "%.5f s\n",
      median(crossing), median(inside));
}

}  // namespace
}  // namespace vdr::dds
