// The hosts section of a deployment file, discovery modes and `--host` planning (no processes).

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vdr/launcher/deployment.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string parse_error(const std::string& yaml) {
  try {
    parse_deployment(yaml, "hosts.yaml");
  } catch (const DeploymentError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return {};
}

// Ground with a discovery server at 10.0.0.1:11811, space at 10.0.0.2; glove on ground,
// kinematics on space. `extra_host` is appended to the hosts list, `top` before it.
std::string two_hosts(const std::string& top = "discovery: server\n",
                      const std::string& ground_extra = "    discovery_server: {port: 11811}\n",
                      const std::string& kinematics_extra = "") {
  return "name: split\n" + top +
         "hosts:\n"
         "  - name: ground\n"
         "    address: 10.0.0.1\n"
         "    segment: ground\n" +
         ground_extra +
         "  - name: space\n"
         "    address: 10.0.0.2\n"
         "    segment: space\n"
         "services:\n"
         "  - name: glove\n"
         "    program: vdr-tool\n"
         "    host: ground\n"
         "  - name: kinematics\n"
         "    program: vdr-tool\n"
         "    host: space\n" +
         kinematics_extra;
}

TEST(LauncherHosts, ReadsHostsDiscoveryAndEachServicesHost) {
  const DeploymentSpec dut = parse_deployment(two_hosts(), "hosts.yaml");
  EXPECT_EQ(dut.discovery, DiscoveryMode::kServer);
  ASSERT_EQ(dut.hosts.size(), 2U);
  EXPECT_EQ(dut.hosts[0].name, "ground");
  EXPECT_EQ(dut.hosts[0].address, "10.0.0.1");
  EXPECT_EQ(dut.hosts[0].segment, LinkSegment::kGround);
  EXPECT_EQ(dut.hosts[0].discovery_server_port, 11811);
  EXPECT_EQ(dut.hosts[1].segment, LinkSegment::kSpace);
  EXPECT_FALSE(dut.hosts[1].discovery_server_port.has_value());
  ASSERT_EQ(dut.services.size(), 2U);
  EXPECT_EQ(dut.services[0].host, "ground");
  EXPECT_EQ(dut.services[1].host, "space");
  // A service takes its host's segment.
  EXPECT_EQ(dut.services[0].segment, LinkSegment::kGround);
  EXPECT_EQ(dut.services[1].segment, LinkSegment::kSpace);
}

TEST(LauncherHosts, DiscoveryDefaultsToMulticastAndHostsAreOptional) {
  const DeploymentSpec dut =
      parse_deployment("name: one\nservices:\n  - name: a\n    program: /bin/true\n", "hosts.yaml");
  EXPECT_EQ(dut.discovery, DiscoveryMode::kMulticast);
  EXPECT_TRUE(dut.hosts.empty());
  EXPECT_TRUE(dut.services[0].host.empty());
}

TEST(LauncherHosts, RejectsBadHostsNamingFileLineAndKey) {
  EXPECT_EQ(parse_error("name: x\nhosts: []\nservices:\n  - {name: a, program: p}\n"),
            "hosts.yaml:2:8: hosts: expected a non-empty list of hosts, got an empty list");
  EXPECT_EQ(parse_error("name: x\nhosts:\n  - {name: g, segment: ground, port: 1}\n"
                        "services:\n  - {name: a, program: p, host: g}\n"),
            "hosts.yaml:3:32: hosts[0] (g): unknown key 'port' (expected one of: name, "
            "address, interface, segment, discovery_server)");
  EXPECT_EQ(parse_error("name: x\nhosts:\n  - {name: g, segment: moon}\n"
                        "services:\n  - {name: a, program: p, host: g}\n"),
            "hosts.yaml:3:24: hosts[0] (g).segment: expected ground or space, got 'moon'");
  EXPECT_EQ(parse_error("name: x\nhosts:\n  - {name: g}\nservices:\n  - {name: a, program: p}\n"),
            "hosts.yaml:3:5: hosts[0] (g): missing key 'segment'");
  EXPECT_EQ(parse_error("name: x\nhosts:\n  - {name: g, address: 10.0.0.300, segment: ground}\n"
                        "services:\n  - {name: a, program: p, host: g}\n"),
            "hosts.yaml:3:24: hosts[0] (g).address: expected an IPv4 address such as "
            "192.168.1.10, got '10.0.0.300'");
  EXPECT_THAT(parse_error("name: x\nhosts:\n  - {name: g, address: 10.0.0.1, interface: eth0, "
                          "segment: ground}\nservices:\n  - {name: a, program: p, host: g}\n"),
              HasSubstr("hosts.yaml:3:45: hosts[0] (g).interface: give either address or "
                        "interface, not both"));
  EXPECT_EQ(parse_error("name: x\nhosts:\n  - {name: g, segment: ground}\n"
                        "  - {name: g, segment: space}\nservices:\n  - {name: a, program: p, "
                        "host: g}\n"),
            "hosts.yaml:4:12: hosts[1].name: duplicate host name 'g'");
  EXPECT_EQ(parse_error("name: x\nhosts:\n  - {name: g, address: 10.0.0.1, segment: ground}\n"
                        "  - {name: s, address: 10.0.0.1, segment: space}\nservices:\n"
                        "  - {name: a, program: p, host: g}\n"),
            "hosts.yaml:4:24: hosts[1] (s).address: address 10.0.0.1 is also the address of "
            "host g");
}

TEST(LauncherHosts, RejectsServicesWithoutOrWithAnUnknownHost) {
  std::string yaml = two_hosts("", "");
  yaml.replace(yaml.find("    host: space\n"), 16, "    host: moonbase\n");
  EXPECT_EQ(parse_error(yaml),
            "hosts.yaml:15:11: services[1] (kinematics).host: unknown host 'moonbase' (hosts: "
            "ground, space)");
  yaml = two_hosts("", "");
  yaml.replace(yaml.find("    host: space\n"), 16, "");
  EXPECT_EQ(parse_error(yaml),
            "hosts.yaml:13:5: services[1] (kinematics): missing key 'host' (every service "
            "names its host)");
  EXPECT_EQ(parse_error("name: x\nservices:\n  - {name: a, program: p, host: g}\n"),
            "hosts.yaml:3:33: services[0] (a).host: names a host, but the file has no hosts "
            "section");
  EXPECT_EQ(parse_error(two_hosts("", "", "    segment: ground\n")),
            "hosts.yaml:16:14: services[1] (kinematics).segment: ground contradicts the segment "
            "of its host space (space); leave it out to take the host's");
  EXPECT_EQ(parse_error(two_hosts("", "") + "  - name: discovery-server\n    program: p\n"
                                            "    host: ground\n"),
            "hosts.yaml:16:11: services[2].name: 'discovery-server' is reserved for the "
            "discovery servers the launcher runs");
}

TEST(LauncherHosts, RejectsInconsistentDiscovery) {
  EXPECT_EQ(parse_error(two_hosts("discovery: gossip\n")),
            "hosts.yaml:2:12: discovery: expected multicast or server, got 'gossip'");
  EXPECT_EQ(parse_error(two_hosts("discovery: server\n", "")),
            "hosts.yaml:2:12: discovery: server needs at least one host with a discovery_server "
            "in hosts");
  EXPECT_EQ(parse_error(two_hosts("")),
            "hosts.yaml:6:23: hosts[0] (ground).discovery_server: has no effect without "
            "discovery: server at the top of the file");
  EXPECT_EQ(parse_error(two_hosts("discovery: server\n", "    discovery_server: {port: 0}\n")),
            "hosts.yaml:7:30: hosts[0] (ground).discovery_server.port: expected a UDP port, an "
            "integer in 1..65535, got '0'");
  EXPECT_EQ(parse_error("name: x\ndiscovery: server\nhosts:\n  - {name: g, interface: eth0, "
                        "segment: ground, discovery_server: {port: 11811}}\nservices:\n"
                        "  - {name: a, program: p, host: g}\n"),
            "hosts.yaml:4:67: hosts[0] (g).discovery_server: a discovery server host needs an "
            "address (the other hosts connect to it)");
}

// A scratch bin dir with vdr-tool and vdr-discovery-server.
class LauncherHostPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/vdr-launcher-hosts-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    fs::create_directories(dir_ / "bin");
    for (const char* program : {"vdr-tool", kDiscoveryServerProgram}) {
      std::ofstream(dir_ / "bin" / program) << "#!/bin/sh\n";
      fs::permissions(dir_ / "bin" / program, fs::perms::owner_all);
    }
    settings_.bin_dir = dir_ / "bin";
    settings_.run_dir = "/run/here";
    settings_.environment = {{"PATH", "/usr/bin:/bin"}};
    settings_.interfaces = {{"lo", "127.0.0.1"}, {"eth0", "10.0.0.1"}};
  }
  void TearDown() override { fs::remove_all(dir_); }

  DeploymentPlan plan(const std::string& yaml) const {
    return plan_deployment(parse_deployment(yaml, "hosts.yaml"), settings_);
  }
  std::string plan_error(const std::string& yaml) const {
    try {
      plan(yaml);
    } catch (const DeploymentError& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
  LaunchSettings settings_;
};

std::string env_value(const ServicePlan& service, const std::string& key) {
  for (const std::string& entry : service.environment) {
    if (entry.rfind(key + "=", 0) == 0) return entry.substr(key.size() + 1);
  }
  return "<unset>";
}

std::vector<std::string> names(const DeploymentPlan& plan) {
  std::vector<std::string> out;
  for (const auto& s : plan.services) out.push_back(s.name);
  return out;
}

TEST_F(LauncherHostPlan, WithoutHostEveryServiceRunsHereWithMulticast) {
  const DeploymentPlan dut = plan(two_hosts());
  EXPECT_EQ(names(dut), (std::vector<std::string>{"glove", "kinematics"}));
  EXPECT_TRUE(dut.host.empty());
  EXPECT_TRUE(dut.discovery_servers.empty());
  EXPECT_EQ(env_value(dut.services[0], "VDR_SEGMENT"), "ground");
  EXPECT_EQ(env_value(dut.services[1], "VDR_SEGMENT"), "space");
  EXPECT_EQ(env_value(dut.services[1], "VDR_DISCOVERY_SERVERS"), "<unset>");
  EXPECT_EQ(env_value(dut.services[1], "VDR_DDS_INTERFACE"), "<unset>");
}

TEST_F(LauncherHostPlan, TheServerHostRunsItsServerFirstAndItsOwnServicesOnly) {
  settings_.host = "ground";
  const DeploymentPlan dut = plan(two_hosts());
  EXPECT_EQ(dut.host, "ground");
  EXPECT_EQ(dut.address, "10.0.0.1");
  EXPECT_EQ(names(dut), (std::vector<std::string>{"discovery-server", "glove"}));
  const ServicePlan& server = dut.services[0];
  EXPECT_EQ(server.executable, dir_ / "bin" / kDiscoveryServerProgram);
  EXPECT_EQ(server.argv,
            (std::vector<std::string>{kDiscoveryServerProgram, "--id", "0", "--address", "10.0.0.1",
                                      "--port", "11811", "--domain", "0"}));
  EXPECT_EQ(server.restart.mode, RestartMode::kAlways);
  EXPECT_EQ(env_value(server, "VDR_SEGMENT"), "ground");
  for (const ServicePlan& s : dut.services) {
    EXPECT_EQ(env_value(s, "VDR_HOST"), "ground") << s.name;
    EXPECT_EQ(env_value(s, "VDR_DDS_INTERFACE"), "10.0.0.1") << s.name;
    EXPECT_EQ(env_value(s, "VDR_DISCOVERY_SERVERS"), "0:ground@10.0.0.1:11811") << s.name;
  }
}

TEST_F(LauncherHostPlan, TheOtherHostRunsOnlyItsServicesAsClients) {
  settings_.host = "space";
  settings_.interfaces = {{"veth1", "10.0.0.2"}};
  const DeploymentPlan dut = plan(two_hosts());
  EXPECT_EQ(names(dut), (std::vector<std::string>{"kinematics"}));
  EXPECT_EQ(dut.services[0].host, "space");
  EXPECT_EQ(env_value(dut.services[0], "VDR_SEGMENT"), "space");
  EXPECT_EQ(env_value(dut.services[0], "VDR_DDS_INTERFACE"), "10.0.0.2");
  EXPECT_EQ(env_value(dut.services[0], "VDR_DISCOVERY_SERVERS"), "0:ground@10.0.0.1:11811");
}

TEST_F(LauncherHostPlan, RedundantServersAreAllListedAndNumberedInFileOrder) {
  settings_.host = "space";
  settings_.interfaces = {{"veth1", "10.0.0.2"}};
  std::string yaml = two_hosts();
  yaml.replace(yaml.find("    segment: space\n"), 19,
               "    segment: space\n    discovery_server: {port: 11900}\n");
  const DeploymentPlan dut = plan(yaml);
  EXPECT_EQ(names(dut), (std::vector<std::string>{"discovery-server", "kinematics"}));
  EXPECT_EQ(dut.services[0].argv[2], "1");
  EXPECT_EQ(env_value(dut.services[1], "VDR_DISCOVERY_SERVERS"),
            "0:ground@10.0.0.1:11811,1:space@10.0.0.2:11900");
}

TEST_F(LauncherHostPlan, AnInterfaceIsLookedUpOnThisMachine) {
  settings_.host = "space";
  settings_.interfaces = {{"wlan0", "192.168.5.7"}};
  std::string yaml = two_hosts("");
  yaml.replace(yaml.find("    address: 10.0.0.2\n"), 22, "    interface: wlan0\n");
  yaml.replace(yaml.find("    discovery_server: {port: 11811}\n"), 36, "");
  EXPECT_EQ(plan(yaml).address, "192.168.5.7");
  settings_.interfaces = {{"eth0", "10.9.9.9"}};
  EXPECT_EQ(plan_error(yaml),
            "hosts.yaml:7:16: hosts[1] (space).interface: this machine has no interface 'wlan0' "
            "with an IPv4 address (it has: eth0 10.9.9.9)");
}

TEST_F(LauncherHostPlan, RefusesAHostThatIsNotThisMachineOrNotInTheFile) {
  settings_.host = "space";  // 10.0.0.2, but this machine has 10.0.0.1
  EXPECT_EQ(plan_error(two_hosts()),
            "hosts.yaml:9:14: hosts[1] (space).address: 10.0.0.2 is not an address of this "
            "machine (wrong --host?; it has: eth0 10.0.0.1, lo 127.0.0.1)");
  settings_.host = "moonbase";
  EXPECT_EQ(plan_error(two_hosts()),
            "hosts.yaml: --host moonbase: no such host (hosts: ground, space)");
  EXPECT_EQ(plan_error("name: x\nservices:\n  - {name: a, program: vdr-tool}\n"),
            "hosts.yaml: --host moonbase: the file has no hosts section");
}

TEST_F(LauncherHostPlan, AHostWithoutServicesIsAnError) {
  settings_.host = "space";
  settings_.interfaces = {{"veth1", "10.0.0.2"}};
  std::string yaml = two_hosts();
  yaml.replace(yaml.find("    host: space\n"), 16, "    host: ground\n");
  EXPECT_EQ(plan_error(yaml), "hosts.yaml: host space has no services");
}

TEST_F(LauncherHostPlan, AMissingDiscoveryServerProgramNamesTheHost) {
  settings_.host = "ground";
  fs::remove(dir_ / "bin" / kDiscoveryServerProgram);
  settings_.environment["PATH"] = "/nonexistent";
  EXPECT_THAT(plan_error(two_hosts()),
              HasSubstr("hosts.yaml:4:5: hosts[0] (ground).discovery_server: program "
                        "'vdr-discovery-server' not found"));
}

}  // namespace
}  // namespace vdr::launcher
