// vdr-launch export systemd: the units of a host's share (no systemd needed).

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vdr/launcher/deployment.hpp>
#include <vdr/launcher/systemd.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const char* const kYaml =
    "name: split\n"
    "discovery: server\n"
    "hosts:\n"
    "  - {name: ground, address: 10.0.0.1, segment: ground, discovery_server: {port: 11811}}\n"
    "  - {name: space, address: 10.0.0.2, segment: space}\n"
    "services:\n"
    "  - name: glove\n"
    "    host: ground\n"
    "    program: vdr-tool\n"
    "    args: [--label, '50% \"quoted\" $${HOME}']\n"
    "    exit_ends_deployment: true\n"
    "    restart: on-failure\n"
    "    restart_backoff_s: 0.5\n"
    "    restart_limit: {count: 3, window_s: 30}\n"
    "    start_after_s: 1.5\n"
    "  - name: kinematics\n"
    "    host: space\n"
    "    program: vdr-tool\n";

class LauncherSystemd : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/vdr-launcher-systemd-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    fs::create_directories(dir_ / "bin");
    for (const char* program : {"vdr-tool", kDiscoveryServerProgram}) {
      std::ofstream(dir_ / "bin" / program) << "#!/bin/sh\n";
      fs::permissions(dir_ / "bin" / program, fs::perms::owner_all);
    }
    LaunchSettings settings;
    settings.bin_dir = dir_ / "bin";
    settings.run_dir = "/var/lib/vdr/split-ground";
    settings.environment = {{"PATH", "/usr/bin:/bin"}};
    settings.host = "ground";
    settings.interfaces = {{"eth0", "10.0.0.1"}};
    DeploymentPlan plan = plan_deployment(parse_deployment(kYaml, "split.yaml"), settings);
    plan.file = "/srv/split.yaml";
    units_ = systemd_units(plan, 7.0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  const std::string& unit(const std::string& name) const {
    static const std::string none;
    for (const auto& u : units_) {
      if (u.file_name == name) return u.text;
    }
    ADD_FAILURE() << "no unit " << name;
    return none;
  }

  fs::path dir_;
  std::vector<SystemdUnit> units_;
};

TEST_F(LauncherSystemd, OneServicePerServiceOfTheHostAndATarget) {
  std::vector<std::string> names;
  for (const auto& u : units_) names.push_back(u.file_name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"vdr-split-discovery-server.service",
                                      "vdr-split-glove.service", "vdr-split-ground.target"}));
  EXPECT_THAT(unit("vdr-split-ground.target"),
              HasSubstr("Wants=vdr-split-discovery-server.service vdr-split-glove.service\n"));
  EXPECT_THAT(unit("vdr-split-ground.target"), HasSubstr("WantedBy=multi-user.target\n"));
}

TEST_F(LauncherSystemd, ServiceUnitCarriesCommandEnvironmentLogAndRestartPolicy) {
  const std::string& glove = unit("vdr-split-glove.service");
  EXPECT_THAT(glove, HasSubstr("ExecStart=\"" + (dir_ / "bin" / "vdr-tool").string() +
                               "\" \"--label\" \"50%% \\\"quoted\\\" $${HOME}\" \"--domain\" "
                               "\"0\"\n"));
  EXPECT_THAT(glove, HasSubstr("Environment=\"VDR_DISCOVERY_SERVERS=0:ground@10.0.0.1:11811\"\n"));
  EXPECT_THAT(glove, HasSubstr("Environment=\"VDR_DDS_INTERFACE=10.0.0.1\"\n"));
  EXPECT_THAT(glove, HasSubstr("Environment=\"VDR_SEGMENT=ground\"\n"));
  EXPECT_THAT(glove, HasSubstr("StandardOutput=append:/var/lib/vdr/split-ground/glove.log\n"));
  EXPECT_THAT(glove, HasSubstr("WorkingDirectory=/var/lib/vdr/split-ground\n"));
  EXPECT_THAT(glove, HasSubstr("Restart=on-failure\nRestartSec=0.5\n"));
  EXPECT_THAT(glove, HasSubstr("StartLimitIntervalSec=30\nStartLimitBurst=4\n"));
  EXPECT_THAT(glove, HasSubstr("TimeoutStopSec=7\n"));
  EXPECT_THAT(glove, HasSubstr("ExecStartPre=/bin/sleep 1.5\n"));
  EXPECT_THAT(glove, HasSubstr("After=network-online.target vdr-split-discovery-server.service\n"));
  EXPECT_THAT(glove, HasSubstr("systemctl --no-block stop vdr-split-ground.target"));
  EXPECT_THAT(glove, HasSubstr("PartOf=vdr-split-ground.target\n"));
}

TEST_F(LauncherSystemd, TheDiscoveryServerAlwaysRestartsAndStartsFirst) {
  const std::string& server = unit("vdr-split-discovery-server.service");
  EXPECT_THAT(server, HasSubstr("Restart=always\n"));
  EXPECT_THAT(server, HasSubstr("\"--address\" \"10.0.0.1\" \"--port\" \"11811\""));
  EXPECT_THAT(server, HasSubstr("After=network-online.target\n"));
  EXPECT_THAT(server, Not(HasSubstr("ExecStopPost")));
}

TEST(LauncherSystemdQuote, EscapesQuotesBackslashesSpecifiersAndVariables) {
  EXPECT_EQ(systemd_quote("plain"), "\"plain\"");
  EXPECT_EQ(systemd_quote("a \"b\" \\c"), "\"a \\\"b\\\" \\\\c\"");
  EXPECT_EQ(systemd_quote("%h $HOME"), "\"%%h $$HOME\"");
}

}  // namespace
}  // namespace vdr::launcher
