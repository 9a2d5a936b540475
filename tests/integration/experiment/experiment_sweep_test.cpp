// The space-link experiment, short: vdr-experiment runs the ve-in-space and the
// local topology at one-way delays of 0 and 0.5 s (one repeat each) through
// the real services, and the test reads its runs.csv. It asserts outcomes:
// every run ends by itself; the local topology (the operator beside the
// virtual environment) succeeds at both delays with the same force overshoot;
// the ve-in-space topology (the operator a round trip away from it) overshoots
// more at 0.5 s than at 0.

#include "csv.hpp"
#include "process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;

using Row = test::CsvRow;
using test::read_csv;

double number(const Row& row, const std::string& key) {
  const auto it = row.find(key);
  if (it == row.end() || it->second.empty()) return std::nan("");
  return std::stod(it->second);
}

TEST(ExperimentShortSweep, VeInSpaceOvershootGrowsWithDelayLocalDoesNot) {
  const std::string dir = test::make_temp_dir("vdr-experiment-test");
  const std::string out = dir + "/out";
  test::Process sweep({VDR_EXPERIMENT, "--delays", "0,0.5", "--topologies", "ve-in-space,local",
                       "--repeats", "1", "--out", out, "--bin-dir", VDR_BIN_DIR, "--domain-base",
                       std::to_string(VDR_TEST_DOMAIN_BASE), "--timeout", "120"},
                      dir + "/experiment.log");
  const auto status = sweep.wait(280s);
  ASSERT_TRUE(status.has_value()) << "vdr-experiment did not finish:\n" << sweep.log();
  std::cout << sweep.log();
  // Exit 0: every run ended by itself (the operator finished, the glove
  // exited, the launcher stopped the rest cleanly).
  ASSERT_EQ(*status, 0) << sweep.log();

  const auto rows = read_csv(out + "/runs.csv");
  ASSERT_EQ(rows.size(), 4U);
  std::map<std::pair<std::string, double>, Row> by_run;
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("ended"), "1") << r.at("topology") << " " << r.at("delay_s");
    EXPECT_EQ(r.at("launcher_exit"), "0");
    EXPECT_EQ(r.at("operator_outcome"), "completed") << r.at("topology") << " " << r.at("delay_s");
    by_run[{r.at("topology"), number(r, "delay_s")}] = r;
  }
  ASSERT_EQ(by_run.size(), 4U);
  const Row& local0 = by_run.at({"local", 0.0});
  const Row& local5 = by_run.at({"local", 0.5});
  const Row& remote0 = by_run.at({"ve-in-space", 0.0});
  const Row& remote5 = by_run.at({"ve-in-space", 0.5});
  for (const Row* r : {&local0, &local5, &remote0, &remote5}) {
    std::cout << r->at("topology") << " delay " << r->at("delay_s") << " s: success "
              << r->at("success") << ", force overshoot " << r->at("force_overshoot_n")
              << " N, penetration overshoot " << r->at("penetration_overshoot_mm")
              << " mm, stop closure " << r->at("stop_closure") << ", feedback delay "
              << r->at("feedback_delay_s") << " s\n";
  }

  // The local topology: the grasp succeeds at both delays (the cylinder
  // rests 100 mm along +x within 2 mm, attached once), and the delay does not
  // change the overshoot. Tolerance 12 N. Near the target the fingertip force
  // rises about 44 N/s while the operator closes (0.05 closure/s, about 880 N
  // per unit of closure), so 12 N is 0.27 s more or less of perceived delay.
  // Locally the feedback takes 5-10 ms, but on the shared 2-core machine at
  // load averages of 8-13 a stage sometimes stalls: in 36 local runs of the
  // full sweep the overshoot spread over 8.8-17.5 N, the worst a 0.3 s stall
  // of the force service right at the target (docs/experiments.md). A 0.5 s
  // link in the operator's loop adds 1 s of closing, +29 N: far outside.
  constexpr double kToleranceN = 12.0;
  EXPECT_EQ(local0.at("success"), "1") << local0.at("failure");
  EXPECT_EQ(local5.at("success"), "1") << local5.at("failure");
  const double local_overshoot0 = number(local0, "force_overshoot_n");
  const double local_overshoot5 = number(local5, "force_overshoot_n");
  ASSERT_FALSE(std::isnan(local_overshoot0));
  ASSERT_FALSE(std::isnan(local_overshoot5));
  EXPECT_NEAR(local_overshoot5, local_overshoot0, kToleranceN);
  EXPECT_EQ(local0.at("spurious_transitions"), "0");
  EXPECT_EQ(local5.at("spurious_transitions"), "0");

  // Without a delay the two topologies are the same system.
  EXPECT_EQ(remote0.at("success"), "1") << remote0.at("failure");
  EXPECT_NEAR(number(remote0, "force_overshoot_n"), local_overshoot0, kToleranceN);

  // The ve-in-space topology at 0.5 s: the operator perceives the force a round
  // trip late and keeps closing meanwhile: a larger overshoot, by more than
  // the tolerance above.
  const double remote_overshoot5 = number(remote5, "force_overshoot_n");
  ASSERT_FALSE(std::isnan(remote_overshoot5));
  EXPECT_GT(remote_overshoot5, number(remote0, "force_overshoot_n") + kToleranceN);
  EXPECT_GT(number(remote5, "penetration_overshoot_mm"),
            number(remote0, "penetration_overshoot_mm"));
  EXPECT_GT(number(remote5, "stop_closure"), number(remote0, "stop_closure"));

  // The summary and the plots are there.
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/force_overshoot_n.svg"));
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdr
