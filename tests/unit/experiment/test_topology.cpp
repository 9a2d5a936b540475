// The topologies vdr-experiment accepts and the vdr-launch command of a run,
// against the shipped deployments, with stand-in programs in a bin folder of
// the test's own (planning a deployment only checks that they are
// executable).

#include <vdr/experiment/chaos.hpp>
#include <vdr/experiment/topology.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace vdr::experiment {
namespace {

namespace fs = std::filesystem;

class Topologies : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        ("vdr-topology-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "bin");
    for (const char* p : {"vdr-glove", "vdr-kinematics", "vdr-collision", "vdr-force", "vdr-grasp",
                          "vdr-monitor", "vdr-robot", "vdr-launch"}) {
      std::ofstream(root_ / "bin" / p) << "#!/bin/sh\n";
      fs::permissions(root_ / "bin" / p, fs::perms::owner_all);
    }
    folders_.deploy_dir = fs::path(VDR_SOURCE_DIR) / "deploy";
    folders_.bin_dir = root_ / "bin";
    folders_.out = root_ / "out";
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path root_;
  Folders folders_;
  const std::map<std::string, std::string> env_{{"HOME", "/tmp"}, {"VDR_SEGMENT", "ground"}};
};

TEST_F(Topologies, ShippedTopologiesAreOperatorExperiments) {
  const Topology remote = load_topology("ve-in-space", folders_, env_);
  EXPECT_EQ(remote.file, folders_.deploy_dir / "deployments" / "ve-in-space.yaml");
  EXPECT_EQ(remote.recorder_segment, "space");
  EXPECT_FALSE(remote.operator_file.empty());
  EXPECT_GT(remote.task.target_force_n, 0.0);
  EXPECT_EQ(remote.task.target_force_n, remote.op.target_force_n);
  const Topology local = load_topology("local", folders_, env_);
  EXPECT_EQ(local.recorder_segment, "ground");
}

TEST_F(Topologies, RefusesWhatIsNoOperatorExperiment) {
  try {
    load_topology("no-such", folders_, env_);
    ADD_FAILURE() << "no error for a missing deployment";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("no deployment 'no-such'"), std::string::npos);
  }
  // The section 7.2 grasp: a scripted glove, not the operator model.
  try {
    load_topology("grasp", folders_, env_);
    ADD_FAILURE() << "grasp.yaml accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp.yaml: "), std::string::npos) << e.what();
  }
  // Direct teleoperation of the robot: no VE, so no grasp service whose truth the recorder reads.
  try {
    load_topology("direct", folders_, env_);
    ADD_FAILURE() << "direct.yaml accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("direct.yaml: needs a vdr-glove and a vdr-grasp"),
              std::string::npos)
        << e.what();
  }
  // A deployment that fixes the link of a service.
  const fs::path own = root_ / "fixed-link.yaml";
  {
    std::ifstream in(folders_.deploy_dir / "deployments" / "ve-in-space.yaml");
    std::ofstream out(own);
    for (std::string line; std::getline(in, line);) {
      out << line << "\n";
      if (line.find("program: vdr-grasp") != std::string::npos) {
        out << line.substr(0, line.find("program")) << "env: {VDR_LINK: \"custom:delay=1\"}\n";
      }
    }
  }
  try {
    load_topology(own.string(), folders_, env_);
    ADD_FAILURE() << "a fixed link accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("gets its VDR_LINK from the deployment"),
              std::string::npos)
        << e.what();
  }
}

// --chaos needs every service it may kill to come back: the shipped
// topologies restart their pipeline stages; the glove (the operator model
// cannot resume) and a deployment without restart policies are refused.
TEST_F(Topologies, ChaosNeedsARestartPolicyForEveryServiceItKills) {
  const auto defaults = parse_names(kDefaultChaosServices, "--chaos-services");
  const Topology remote = load_topology("ve-in-space", folders_, env_);
  const Topology local = load_topology("local", folders_, env_);
  EXPECT_NO_THROW(check_chaos_services(remote, defaults));
  EXPECT_NO_THROW(check_chaos_services(local, defaults));
  EXPECT_TRUE(remote.operator_loop_crosses_link);
  EXPECT_FALSE(local.operator_loop_crosses_link);
  const auto message = [](const Topology& t, const std::vector<std::string>& services) {
    try {
      check_chaos_services(t, services);
    } catch (const OptionError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted";
    return std::string();
  };
  EXPECT_EQ(message(remote, {"glove"}),
            "--chaos-services: " + remote.file.string() +
                ": service glove has no restart policy (restart: never); a killed glove would "
                "stay down: give it restart: on-failure");
  EXPECT_EQ(message(remote, {"grasp", "robot"}),
            "--chaos-services: " + remote.file.string() + ": no service 'robot'");
  // local's robot is not restarted: a restarted robot would begin with the object back at its
  // start.
  EXPECT_NE(message(local, {"robot"}).find("service robot has no restart policy"),
            std::string::npos);

  // ve-in-space.yaml without its restart policies.
  const fs::path own = root_ / "no-restarts.yaml";
  {
    std::ifstream in(folders_.deploy_dir / "deployments" / "ve-in-space.yaml");
    std::ofstream out(own);
    for (std::string line; std::getline(in, line);) {
      if (line.find("restart:") == std::string::npos) out << line << "\n";
    }
  }
  const Topology bare = load_topology(own.string(), folders_, env_);
  EXPECT_NE(message(bare, defaults).find("service grasp has no restart policy"), std::string::npos);
}

TEST_F(Topologies, LaunchRequestCarriesTheRunsLinkDomainAndFolders) {
  const Topology remote = load_topology("ve-in-space", folders_, env_);
  const auto runs = plan_runs({"ve-in-space"}, {0.5}, 1, std::nullopt, 0.01, 120);
  ASSERT_EQ(runs.size(), 1u);
  const launcher::SpawnRequest r = launch_request(runs[0], remote, folders_, 90.0, env_);
  EXPECT_EQ(r.executable, folders_.bin_dir / "vdr-launch");
  ASSERT_GE(r.argv.size(), 3u);
  EXPECT_EQ(r.argv[0], r.executable.string());
  EXPECT_EQ(r.argv[1], "run");
  EXPECT_EQ(r.argv[2], remote.file.string());
  const auto after = [&](const std::string& option) {
    const auto it = std::find(r.argv.begin(), r.argv.end(), option);
    return it == r.argv.end() || it + 1 == r.argv.end() ? std::string("(none)") : *(it + 1);
  };
  EXPECT_EQ(after("--domain"), std::to_string(runs[0].domain));
  EXPECT_EQ(after("--timeout"), "90");
  EXPECT_EQ(after("--run-dir"), (folders_.out / "runs" / runs[0].name).string());
  EXPECT_EQ(after("--models-dir"), "(none)");
  EXPECT_EQ(r.log_path, folders_.out / "runs" / runs[0].name / "launcher.log");
  const auto has = [&](const std::string& entry) {
    return std::find(r.environment.begin(), r.environment.end(), entry) != r.environment.end();
  };
  EXPECT_TRUE(has("VDR_LINK=" + link_string(runs[0])));
  EXPECT_TRUE(has("HOME=/tmp"));
  EXPECT_FALSE(has("VDR_SEGMENT=ground"));
}

}  // namespace
}  // namespace vdr::experiment
