// The chaos sweep through the real programs: vdr-experiment --chaos 2 runs the
// ve-in-space topology once at no delay and sends SIGKILL twice to a random stage
// during the carry (from the attach until the cylinder is put down); the
// launcher restarts each. The seed (2, so the run's schedule is seed 3's)
// kills vdr-collision 0.48 s and vdr-grasp 3.94 s after the attach: the two
// stages whose restart must take up the object's state (the grasp service
// from its checkpoint, collision from the grasp service's ObjectState). The test reads runs.csv,
// the run's kills.csv and the launcher's state.json and asserts outcomes: the run ended by itself,
// both kills hit a process and each killed service was restarted as often as it was killed (and
// nothing else), the grasp succeeded (the cylinder placed 100 mm along +x within 2 mm, attached
// once) and the GraspEvents are numbered with no gap and no duplicate. Also: the chaos options
// refuse bad values naming the option, exit 2.

#include "csv.hpp"
#include "process.hpp"

#include <vdr/launcher/state.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;

TEST(ExperimentChaosSweep, TwoKillsPerRunAreSurvivedWithTheSameOutcome) {
  const std::string dir = test::make_temp_dir("vdr-experiment-chaos-test");
  const std::string out = dir + "/out";
  test::Process sweep(
      {VDR_EXPERIMENT, "--delays", "0", "--topologies", "ve-in-space", "--repeats", "1", "--chaos",
       "2", "--chaos-seed", "2", "--out", out, "--bin-dir", VDR_BIN_DIR, "--domain-base",
       std::to_string(VDR_TEST_DOMAIN_BASE), "--timeout", "120"},
      dir + "/experiment.log");
  const auto status = sweep.wait(280s);
  ASSERT_TRUE(status.has_value()) << "vdr-experiment did not finish:\n" << sweep.log();
  std::cout << sweep.log();
  ASSERT_EQ(*status, 0) << sweep.log();

  const auto rows = test::read_csv(out + "/runs.csv");
  ASSERT_EQ(rows.size(), 1U);
  const test::CsvRow& r = rows[0];
  EXPECT_EQ(r.at("ended"), "1");
  EXPECT_EQ(r.at("launcher_exit"), "0");
  EXPECT_EQ(r.at("operator_outcome"), "completed");
  EXPECT_EQ(r.at("chaos_seed"), "3");  // --chaos-seed + the run's index: reproducible
  EXPECT_EQ(r.at("kills_planned"), "2");
  ASSERT_EQ(r.at("kills"), "2") << r.at("kill_list") << " " << r.at("note");

  // Every kill hit a running process of its service, and the launcher
  // restarted exactly the services killed, once per kill.
  const std::string run_dir = out + "/runs/ve-in-space_d0_r1";
  const auto kills = test::read_csv(run_dir + "/kills.csv");
  ASSERT_EQ(kills.size(), 2U);
  std::map<std::string, int> killed;
  for (const auto& k : kills) {
    EXPECT_EQ(k.at("done"), "1") << k.at("service") << ": " << k.at("note");
    EXPECT_GT(std::stoi(k.at("pid")), 0);
    ++killed[k.at("service")];
  }
  const launcher::RunState state = launcher::read_state_file(run_dir);
  int restarts = 0;
  for (const auto& s : state.services) {
    restarts += s.restarts;
    const auto it = killed.find(s.name);
    EXPECT_EQ(s.restarts, it == killed.end() ? 0 : it->second) << s.name;
  }
  EXPECT_EQ(restarts, 2);
  EXPECT_EQ(r.at("restarts"), "2");

  // The outcome an uninterrupted run has.
  EXPECT_EQ(r.at("success"), "1") << r.at("failure");
  EXPECT_EQ(r.at("attach_count"), "1");
  EXPECT_EQ(r.at("spurious_transitions"), "0");
  EXPECT_EQ(r.at("event_sequence_ok"), "1");
  EXPECT_EQ(r.at("event_missing"), "0");
  EXPECT_EQ(r.at("event_duplicates"), "0");
  EXPECT_EQ(r.at("grasp_events"), r.at("event_last"));
  EXPECT_GE(std::stoi(r.at("grasp_events")), 8);  // move .. release, move
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

struct BadOptions {
  std::vector<std::string> args;
  std::string message;  // part of what vdr-experiment prints
};

TEST(ExperimentChaosOptions, BadValuesAreRefusedNamingTheOption) {
  const std::string dir = test::make_temp_dir("vdr-experiment-chaos-options");
  const std::vector<BadOptions> cases{
      {{"--chaos", "-1"}, "--chaos"},
      {{"--chaos", "21"}, "--chaos"},
      {{"--chaos", "two"}, "--chaos"},
      {{"--chaos", "1", "--chaos-seed", "-3"}, "--chaos-seed '-3': not a non-negative integer"},
      {{"--chaos", "1", "--chaos-seed", "x"}, "--chaos-seed 'x': not a non-negative integer"},
      {{"--chaos", "1", "--chaos-services", "grasp,,force"},
       "--chaos-services 'grasp,,force': item 2 is empty"},
      {{"--chaos", "1", "--chaos-services", "glove"},
       "service glove has no restart policy (restart: never)"},
      {{"--chaos", "1", "--chaos-services", "robot"}, "ve-in-space.yaml: no service 'robot'"},
      {{"--chaos", "1", "--chaos-from", "release"}, "--chaos-from"},
      {{"--chaos-from", "contact"}, "--chaos-from: applies only with --chaos N (N > 0)"},
      {{"--chaos-seed", "5"}, "--chaos-seed: applies only with --chaos N (N > 0)"},
      {{"--chaos-services", "grasp"}, "--chaos-services: applies only with --chaos N (N > 0)"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::vector<std::string> argv{VDR_EXPERIMENT, "--out",        dir + "/out",       "--bin-dir",
                                  VDR_BIN_DIR,    "--topologies", "ve-in-space,local"};
    argv.insert(argv.end(), cases[i].args.begin(), cases[i].args.end());
    test::Process p(argv, dir + "/case" + std::to_string(i) + ".log");
    const auto status = p.wait(20s);
    ASSERT_TRUE(status.has_value()) << cases[i].message;
    EXPECT_EQ(*status, 2) << cases[i].message << ":\n" << p.log();
    EXPECT_NE(p.log().find(cases[i].message), std::string::npos)
        << "expected '" << cases[i].message << "' in:\n"
        << p.log();
    // Refused before any run: nothing written.
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/runs.csv")) << cases[i].message;
  }
  test::Process help({VDR_EXPERIMENT, "--help"}, dir + "/help.log");
  ASSERT_EQ(help.wait(20s), std::optional<int>(0));
  for (const char* option : {"--chaos ", "--chaos-services", "--chaos-from", "--chaos-seed"}) {
    EXPECT_NE(help.log().find(option), std::string::npos) << option;
  }
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdr
