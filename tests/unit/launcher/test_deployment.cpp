#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vdr/launcher/deployment.hpp>
#include <vdr/launcher/expand.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string parse_error(const std::string& yaml) {
  try {
    parse_deployment(yaml, "test.yaml");
  } catch (const DeploymentError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return {};
}

// A service block with one extra line, for the many per-key checks.
std::string one_service(const std::string& extra) {
  return "name: demo\n"
         "services:\n"
         "  - name: a\n"
         "    program: /bin/true\n" +
         extra;
}

TEST(LauncherParseDeployment, ReadsEveryKey) {
  const std::string yaml =
      "name: pipeline\n"
      "domain: 7\n"
      "env: {COMMON: one, LEVEL: 3}\n"
      "services:\n"
      "  - name: kinematics\n"
      "    program: vdr-kinematics\n"
      "    args: [\"--model\", \"${VDR_MODELS}/vdr_hand.urdf\", --rate, 100]\n"
      "    env: {ONLY_HERE: x}\n"
      "    segment: space\n"
      "    critical: false\n"
      "    start_after_s: 0.5\n"
      "  - name: glove\n"
      "    program: /usr/bin/vdr-glove\n"
      "    segment: ground\n"
      "    exit_ends_deployment: true\n"
      "    pass_domain: false\n";
  const DeploymentSpec dut = parse_deployment(yaml, "test.yaml");
  EXPECT_EQ(dut.file, "test.yaml");
  EXPECT_EQ(dut.name, "pipeline");
  EXPECT_EQ(dut.domain, 7);
  ASSERT_EQ(dut.env.size(), 2U);
  EXPECT_EQ(dut.env[0].first, "COMMON");
  EXPECT_EQ(dut.env[1].second.text, "3");
  ASSERT_EQ(dut.services.size(), 2U);

  const ServiceSpec& k = dut.services[0];
  EXPECT_EQ(k.name, "kinematics");
  EXPECT_EQ(k.program.text, "vdr-kinematics");
  EXPECT_EQ(k.program.location, "test.yaml:6:14: services[0] (kinematics).program");
  ASSERT_EQ(k.args.size(), 4U);
  EXPECT_EQ(k.args[1].text, "${VDR_MODELS}/vdr_hand.urdf");
  EXPECT_EQ(k.args[3].text, "100");
  ASSERT_EQ(k.env.size(), 1U);
  EXPECT_EQ(k.env[0].first, "ONLY_HERE");
  EXPECT_EQ(k.segment, LinkSegment::kSpace);
  EXPECT_FALSE(k.critical);
  EXPECT_FALSE(k.exit_ends_deployment);
  EXPECT_TRUE(k.pass_domain);
  EXPECT_DOUBLE_EQ(k.start_after_s, 0.5);

  const ServiceSpec& g = dut.services[1];
  EXPECT_EQ(g.segment, LinkSegment::kGround);
  EXPECT_TRUE(g.critical);
  EXPECT_TRUE(g.exit_ends_deployment);
  EXPECT_FALSE(g.pass_domain);
  EXPECT_TRUE(g.args.empty());
  EXPECT_DOUBLE_EQ(g.start_after_s, 0.0);
}

TEST(LauncherParseDeployment, DomainDefaultsToZero) {
  const DeploymentSpec dut = parse_deployment(one_service(""), "test.yaml");
  EXPECT_EQ(dut.domain, 0);
}

TEST(LauncherParseDeployment, RejectsYamlSyntaxErrors) {
  const std::string message = parse_error("name: [unclosed\nservices: []\n");
  EXPECT_THAT(message, HasSubstr("test.yaml:"));
  EXPECT_THAT(message, HasSubstr("test.yaml:2:9: malformed YAML: end of sequence flow not found"));
}

TEST(LauncherParseDeployment, RejectsNonMappingDocuments) {
  EXPECT_EQ(parse_error("- a\n- b\n"),
            "test.yaml:1:1: deployment: expected a map with keys name, domain, link, env, "
            "security, discovery, hosts, services, got a list");
  EXPECT_THAT(parse_error(""),
              HasSubstr("test.yaml: deployment: expected a map with keys name, domain"));
}

TEST(LauncherParseDeployment, RejectsUnknownTopLevelKeys) {
  EXPECT_EQ(
      parse_error("name: demo\nservics: []\n"),
      "test.yaml:2:1: deployment: unknown key 'servics' (expected one of: name, domain, link, "
      "env, security, discovery, hosts, services)");
}

TEST(LauncherParseDeployment, RejectsMissingNameAndServices) {
  EXPECT_EQ(parse_error("domain: 1\nservices: [{name: a, program: x}]\n"),
            "test.yaml:1:1: deployment: missing key 'name'");
  EXPECT_EQ(parse_error("name: demo\n"), "test.yaml:1:1: deployment: missing key 'services'");
}

TEST(LauncherParseDeployment, RejectsBadDeploymentNames) {
  EXPECT_EQ(parse_error("name: my demo\nservices: [{name: a, program: x}]\n"),
            "test.yaml:1:7: name: 'my demo' is not a valid deployment name (letters, digits, '_', "
            "'-', '.')");
  EXPECT_EQ(parse_error("name: [a]\nservices: [{name: a, program: x}]\n"),
            "test.yaml:1:7: name: expected a string, got a list");
}

TEST(LauncherParseDeployment, RejectsBadDomains) {
  EXPECT_EQ(parse_error("name: d\ndomain: abc\nservices: [{name: a, program: x}]\n"),
            "test.yaml:2:9: domain: expected a DDS domain id, an integer in 0..232, got 'abc'");
  EXPECT_THAT(
      parse_error("name: d\ndomain: 233\nservices: [{name: a, program: x}]\n"),
      HasSubstr(
          "test.yaml:2:9: domain: expected a DDS domain id, an integer in 0..232, got '233'"));
  EXPECT_THAT(parse_error("name: d\ndomain: -1\nservices: [{name: a, program: x}]\n"),
              HasSubstr("got '-1'"));
  EXPECT_THAT(parse_error("name: d\ndomain: 1.5\nservices: [{name: a, program: x}]\n"),
              HasSubstr("got '1.5'"));
}

TEST(LauncherParseDeployment, RejectsBadServiceLists) {
  EXPECT_EQ(parse_error("name: d\nservices: []\n"),
            "test.yaml:2:11: services: expected a non-empty list of services, got an empty list");
  EXPECT_EQ(parse_error("name: d\nservices: {a: 1}\n"),
            "test.yaml:2:11: services: expected a non-empty list of services, got a map");
  EXPECT_EQ(parse_error("name: d\nservices: [foo]\n"),
            "test.yaml:2:12: services[0]: expected a service map, got 'foo'");
}

TEST(LauncherParseDeployment, RejectsUnknownServiceKeysNamingTheService) {
  EXPECT_EQ(
      parse_error(one_service("    argz: []\n")),
      "test.yaml:5:5: services[0] (a): unknown key 'argz' (expected one of: name, host, program, "
      "args, "
      "env, segment, "
      "critical, start_after_s, exit_ends_deployment, pass_domain, restart, restart_backoff_s, "
      "restart_backoff_max_s, restart_limit, identity)");
}

TEST(LauncherParseDeployment, RejectsDuplicateKeys) {
  EXPECT_EQ(parse_error(one_service("    program: /bin/false\n")),
            "test.yaml:5:5: services[0] (a): duplicate key 'program'");
}

TEST(LauncherParseDeployment, RejectsMissingOrEmptyProgram) {
  EXPECT_EQ(parse_error("name: d\nservices:\n  - name: a\n    args: []\n"),
            "test.yaml:3:5: services[0] (a): missing key 'program'");
  EXPECT_EQ(parse_error("name: d\nservices:\n  - name: a\n    program: ''\n"),
            "test.yaml:4:14: services[0] (a).program: must not be empty");
  EXPECT_EQ(parse_error("name: d\nservices:\n  - name: a\n    program:\n"),
            "test.yaml:4:5: services[0] (a).program: expected a string, got nothing");
}

TEST(LauncherParseDeployment, RejectsMissingAndDuplicateServiceNames) {
  EXPECT_EQ(parse_error("name: d\nservices:\n  - program: x\n"),
            "test.yaml:3:5: services[0]: missing key 'name'");
  EXPECT_EQ(
      parse_error("name: d\nservices:\n  - {name: a, program: x}\n  - {name: a, program: y}\n"),
      "test.yaml:4:12: services[1].name: duplicate service name 'a'");
  EXPECT_EQ(parse_error("name: d\nservices:\n  - {name: a/b, program: x}\n"),
            "test.yaml:3:12: services[0].name: 'a/b' is not a valid service name (letters, digits, "
            "'_', '-', '.')");
  EXPECT_EQ(
      parse_error("name: d\nservices:\n  - {name: supervisor, program: x}\n"),
      "test.yaml:3:12: services[0].name: 'supervisor' is reserved for the launcher's own log");
}

TEST(LauncherParseDeployment, RejectsBadArgs) {
  EXPECT_EQ(parse_error(one_service("    args: --model\n")),
            "test.yaml:5:11: services[0] (a).args: expected a list of strings, got '--model'");
  EXPECT_EQ(parse_error(one_service("    args: [--model, {x: 1}]\n")),
            "test.yaml:5:21: services[0] (a).args[1]: expected a string, got a map");
  EXPECT_EQ(parse_error(one_service("    args: [--rate, 1, --domain, 3]\n")),
            "test.yaml:5:23: services[0] (a).args[2]: the launcher passes --domain itself (set "
            "pass_domain: false "
            "to pass your own)");
  EXPECT_NO_THROW(parse_deployment(one_service("    pass_domain: false\n    args: [--domain, 3]\n"),
                                   "test.yaml"));
}

TEST(LauncherParseDeployment, RejectsBadTypesOfFlagsAndDelays) {
  EXPECT_EQ(parse_error(one_service("    critical: maybe\n")),
            "test.yaml:5:15: services[0] (a).critical: expected true or false, got 'maybe'");
  EXPECT_EQ(parse_error(one_service("    exit_ends_deployment: [true]\n")),
            "test.yaml:5:27: services[0] (a).exit_ends_deployment: expected true or false, got a "
            "list");
  EXPECT_EQ(parse_error(one_service("    pass_domain: 2\n")),
            "test.yaml:5:18: services[0] (a).pass_domain: expected true or false, got '2'");
  EXPECT_EQ(parse_error(one_service("    start_after_s: -1\n")),
            "test.yaml:5:20: services[0] (a).start_after_s: expected a finite number of seconds >= "
            "0, got '-1'");
  EXPECT_THAT(parse_error(one_service("    start_after_s: .nan\n")), HasSubstr("got '.nan'"));
  EXPECT_THAT(parse_error(one_service("    start_after_s: soon\n")), HasSubstr("got 'soon'"));
}

TEST(LauncherParseDeployment, RestartDefaultsToNever) {
  const DeploymentSpec dut = parse_deployment(one_service(""), "test.yaml");
  const RestartPolicy& policy = dut.services.at(0).restart;
  EXPECT_EQ(policy.mode, RestartMode::kNever);
  EXPECT_DOUBLE_EQ(policy.backoff_s, 0.1);
  EXPECT_DOUBLE_EQ(policy.backoff_max_s, 5.0);
  EXPECT_EQ(policy.limit_count, 5);
  EXPECT_DOUBLE_EQ(policy.limit_window_s, 60.0);
}

TEST(LauncherParseDeployment, ReadsRestartPolicies) {
  const DeploymentSpec dut =
      parse_deployment(one_service("    restart: on-failure\n"
                                   "    restart_backoff_s: 0.25\n"
                                   "    restart_backoff_max_s: 2\n"
                                   "    restart_limit: {count: 3, window_s: 10}\n"
                                   "  - name: b\n"
                                   "    program: /bin/true\n"
                                   "    restart: always\n"
                                   "    restart_backoff_s: 8\n"),
                       "test.yaml");
  const RestartPolicy& a = dut.services.at(0).restart;
  EXPECT_EQ(a.mode, RestartMode::kOnFailure);
  EXPECT_DOUBLE_EQ(a.backoff_s, 0.25);
  EXPECT_DOUBLE_EQ(a.backoff_max_s, 2.0);
  EXPECT_EQ(a.limit_count, 3);
  EXPECT_DOUBLE_EQ(a.limit_window_s, 10.0);
  const RestartPolicy& b = dut.services.at(1).restart;
  EXPECT_EQ(b.mode, RestartMode::kAlways);
  EXPECT_DOUBLE_EQ(b.backoff_s, 8.0);
  EXPECT_DOUBLE_EQ(b.backoff_max_s, 8.0) << "the default cap never undercuts the first delay";
  EXPECT_EQ(b.limit_count, 5);
}

TEST(LauncherParseDeployment, RejectsBadRestartPolicies) {
  EXPECT_EQ(parse_error(one_service("    restart: sometimes\n")),
            "test.yaml:5:14: services[0] (a).restart: expected never, on-failure or always, got "
            "'sometimes'");
  EXPECT_EQ(parse_error(one_service("    restart: [always]\n")),
            "test.yaml:5:14: services[0] (a).restart: expected never, on-failure or always, got a "
            "list");
  EXPECT_EQ(parse_error(one_service("    restart: always\n    exit_ends_deployment: true\n")),
            "test.yaml:5:14: services[0] (a).restart: always contradicts exit_ends_deployment: "
            "true (its clean exit ends the deployment); use on-failure");
  EXPECT_EQ(parse_error(one_service("    restart_backoff_s: 1\n")),
            "test.yaml:5:24: services[0] (a).restart_backoff_s: has no effect without restart: "
            "on-failure or always");
  EXPECT_EQ(parse_error(one_service("    restart: never\n    restart_limit: {count: 2}\n")),
            "test.yaml:6:20: services[0] (a).restart_limit: has no effect without restart: "
            "on-failure or always");
  EXPECT_EQ(parse_error(one_service("    restart: on-failure\n    restart_backoff_s: -1\n")),
            "test.yaml:6:24: services[0] (a).restart_backoff_s: expected a finite number of "
            "seconds >= 0, got '-1'");
  EXPECT_THAT(parse_error(one_service("    restart: on-failure\n    restart_backoff_s: .inf\n")),
              HasSubstr("restart_backoff_s: expected a finite number of seconds >= 0, got '.inf'"));
  EXPECT_EQ(parse_error(one_service("    restart: on-failure\n    restart_backoff_s: 1\n"
                                    "    restart_backoff_max_s: 0.5\n")),
            "test.yaml:7:28: services[0] (a).restart_backoff_max_s: must not be less than "
            "restart_backoff_s (1), got '0.5'");
  EXPECT_EQ(parse_error(one_service("    restart: always\n    restart_limit: 3\n")),
            "test.yaml:6:20: services[0] (a).restart_limit: expected a map with keys count and "
            "window_s, got '3'");
  EXPECT_EQ(parse_error(one_service("    restart: always\n    restart_limit: {count: 0}\n")),
            "test.yaml:6:28: services[0] (a).restart_limit.count: expected an integer >= 1 "
            "(restarts), got '0'");
  EXPECT_THAT(parse_error(one_service("    restart: always\n    restart_limit: {count: 2.5}\n")),
              HasSubstr("restart_limit.count: expected an integer >= 1 (restarts), got '2.5'"));
  EXPECT_EQ(parse_error(one_service("    restart: always\n    restart_limit: {window_s: 0}\n")),
            "test.yaml:6:31: services[0] (a).restart_limit.window_s: expected a finite number of "
            "seconds > 0, got '0'");
  EXPECT_THAT(
      parse_error(one_service("    restart: always\n    restart_limit: {count: 2, per: 10}\n")),
      HasSubstr("test.yaml:6:31: services[0] (a).restart_limit: unknown key 'per' (expected one "
                "of: count, window_s)"));
}

TEST(LauncherParseDeployment, RejectsBadSegments) {
  EXPECT_EQ(parse_error(one_service("    segment: orbit\n")),
            "test.yaml:5:14: services[0] (a).segment: expected ground or space, got 'orbit'");
}

TEST(LauncherParseDeployment, RejectsBadEnvironments) {
  EXPECT_EQ(parse_error(one_service("    env: [A]\n")),
            "test.yaml:5:10: services[0] (a).env: expected a map of variable names to values, "
            "got a list");
  EXPECT_EQ(parse_error(one_service("    env: {1ABC: x}\n")),
            "test.yaml:5:11: services[0] (a).env: invalid environment variable name '1ABC' "
            "(letters, digits and "
            "'_', not starting with a digit)");
  EXPECT_EQ(parse_error(one_service("    env: {VDR_DOMAIN: 4}\n")),
            "test.yaml:5:11: services[0] (a).env: 'VDR_DOMAIN' is set by the launcher and cannot "
            "be set in the file");
  EXPECT_EQ(
      parse_error("name: d\nenv: {VDR_MODELS: /m}\nservices: [{name: a, program: x}]\n"),
      "test.yaml:2:7: env: 'VDR_MODELS' is set by the launcher and cannot be set in the file");
  EXPECT_EQ(parse_error(one_service("    env: {A: [1, 2]}\n")),
            "test.yaml:5:14: services[0] (a).env.A: expected a string, got a list");
}

TEST(LauncherParseDeployment, ReadsSecurityAndIdentities) {
  const DeploymentSpec dut = parse_deployment(
      "name: d\nsecurity: {dir: '${VDR_RUN_DIR}/pki'}\nservices:\n"
      "  - {name: a, program: vdr-tool}\n"
      "  - {name: b, program: vdr-tool, identity: observer-1}\n",
      "test.yaml");
  ASSERT_TRUE(dut.security_dir.has_value());
  EXPECT_EQ(dut.security_dir->text, "${VDR_RUN_DIR}/pki");
  EXPECT_EQ(dut.services[0].identity, "");
  EXPECT_EQ(dut.services[1].identity, "observer-1");
}

TEST(LauncherParseDeployment, RejectsBadSecurity) {
  EXPECT_EQ(parse_error("name: d\nsecurity: /tmp/pki\nservices: [{name: a, program: x}]\n"),
            "test.yaml:2:11: security: expected a map with key dir, got '/tmp/pki'");
  EXPECT_THAT(parse_error("name: d\nsecurity: {}\nservices: [{name: a, program: x}]\n"),
              HasSubstr("test.yaml:2:11: security: missing key 'dir'"));
  EXPECT_THAT(
      parse_error("name: d\nsecurity: {dir: x, ca: y}\nservices: [{name: a, program: x}]\n"),
      HasSubstr("test.yaml:2:"));
  EXPECT_THAT(parse_error("name: d\nsecurity: {dir: ''}\nservices: [{name: a, program: x}]\n"),
              HasSubstr("security.dir: expected the directory deploy/security/vdr-pki wrote"));
  EXPECT_THAT(parse_error(one_service("    identity: ../glove\n")),
              HasSubstr("services[0] (a).identity: '../glove' is not a valid identity name"));
  EXPECT_THAT(parse_error(one_service("    env: {VDR_SECURITY_IDENTITY: glove}\n")),
              HasSubstr("'VDR_SECURITY_IDENTITY' is set by the launcher"));
}

TEST(LauncherParseDeploymentFile, NamesAMissingFile) {
  try {
    parse_deployment_file("/nonexistent/launcher/deployment.yaml");
    FAIL() << "no error";
  } catch (const DeploymentError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/launcher/deployment.yaml: cannot read: No such file or directory");
  }
}

TEST(LauncherParseDeploymentFile, ReadsTheExampleDeployment) {
  const DeploymentSpec dut =
      parse_deployment_file(fs::path(VDR_SOURCE_DIR) / "deploy/deployments/pipeline.yaml");
  EXPECT_EQ(dut.name, "pipeline");
  ASSERT_EQ(dut.services.size(), 2U);
  EXPECT_EQ(dut.services[0].name, "kinematics");
  EXPECT_EQ(dut.services[1].name, "glove");
  EXPECT_TRUE(dut.services[1].exit_ends_deployment);
}

// Every deployment the repository ships parses, and the ones with a grasp
// service give it a checkpoint in the run directory and a restart policy.
TEST(LauncherParseDeploymentFile, EveryShippedDeploymentParses) {
  int files = 0;
  for (const auto& entry :
       fs::directory_iterator(fs::path(VDR_SOURCE_DIR) / "deploy/deployments")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++files;
    const DeploymentSpec spec = parse_deployment_file(entry.path());
    EXPECT_FALSE(spec.services.empty());
  }
  EXPECT_GE(files, 2);
  const DeploymentSpec ha =
      parse_deployment_file(fs::path(VDR_SOURCE_DIR) / "deploy/deployments/grasp-ha.yaml");
  int standbys = 0;
  for (const auto& s : ha.services) {
    bool is_standby = false;
    for (const auto& a : s.args) is_standby = is_standby || a.text == "--standby";
    standbys += is_standby ? 1 : 0;
    if (s.name == "grasp") {
      EXPECT_FALSE(s.critical) << "its death must not end the deployment";
      EXPECT_EQ(s.restart.mode, RestartMode::kNever) << "a restarted primary would repeat events";
    }
  }
  EXPECT_EQ(standbys, 1);
}

TEST(LauncherExpandVariables, ReplacesKnownVariables) {
  const auto lookup = [](const std::string& name) -> std::optional<std::string> {
    if (name == "A") return "alpha";
    if (name == "B_2") return "";
    return std::nullopt;
  };
  EXPECT_EQ(expand_variables({"x${A}y${B_2}z", "here"}, lookup), "xalphayz");
  EXPECT_EQ(expand_variables({"${A}${A}", "here"}, lookup), "alphaalpha");
  EXPECT_EQ(expand_variables({"no variables", "here"}, lookup), "no variables");
  // Only ${ is special; $${ stands for a literal ${, for shell scripts.
  EXPECT_EQ(expand_variables({"$A $$ $", "here"}, lookup), "$A $$ $");
  EXPECT_EQ(expand_variables({"$${HOME} ${A}", "here"}, lookup), "${HOME} alpha");
}

TEST(LauncherExpandVariables, DefaultsApplyWhenTheVariableIsUnsetOrEmpty) {
  const auto lookup = [](const std::string& name) -> std::optional<std::string> {
    if (name == "PORT") return "9001";
    if (name == "EMPTY") return "";
    return std::nullopt;
  };
  EXPECT_EQ(expand_variables({"${PORT:-8080}", "here"}, lookup), "9001");
  EXPECT_EQ(expand_variables({"${UNSET:-8080}", "here"}, lookup), "8080");
  EXPECT_EQ(expand_variables({"${EMPTY:-127.0.0.1}", "here"}, lookup), "127.0.0.1");
  EXPECT_EQ(expand_variables({"${UNSET:-}x", "here"}, lookup), "x");
  // The default is literal text: no expansion inside it.
  EXPECT_EQ(expand_variables({"${UNSET:-$PORT a:-b}", "here"}, lookup), "$PORT a:-b");
}

TEST(LauncherExpandVariables, NamesTheVariableAndTheLocation) {
  const auto none = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  const auto error = [&none](const std::string& text) {
    try {
      expand_variables({text, "f.yaml:3:4: services[0] (a).args[1]"}, none);
    } catch (const DeploymentError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("${MISSING}/x"),
            "f.yaml:3:4: services[0] (a).args[1]: unknown variable 'MISSING' in '${MISSING}/x'");
  EXPECT_EQ(
      error("${OPEN"),
      "f.yaml:3:4: services[0] (a).args[1]: unterminated variable reference '${' in '${OPEN'");
  EXPECT_EQ(error("${}"),
            "f.yaml:3:4: services[0] (a).args[1]: empty variable reference '${}' in '${}'");
  EXPECT_EQ(error("${9X}"),
            "f.yaml:3:4: services[0] (a).args[1]: invalid variable name '9X' in '${9X}'");
  EXPECT_EQ(error("${:-8080}"),
            "f.yaml:3:4: services[0] (a).args[1]: empty variable reference '${:-8080}' in "
            "'${:-8080}'");
  EXPECT_EQ(error("${9X:-1}"),
            "f.yaml:3:4: services[0] (a).args[1]: invalid variable name '9X' in '${9X:-1}'");
  EXPECT_EQ(error("${A-B}"),
            "f.yaml:3:4: services[0] (a).args[1]: invalid variable name 'A-B' in '${A-B}'");
}

// A scratch folder with an executable file in it.
class LauncherPlanDeployment : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/vdr-launcher-plan-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    fs::create_directories(dir_ / "bin");
    make_executable(dir_ / "bin" / "vdr-tool");
    settings_.bin_dir = dir_ / "bin";
    settings_.models_dir = "/models";
    settings_.deploy_dir = "/deploy";
    settings_.run_dir = "/run/here";
    settings_.environment = {{"PATH", "/usr/bin:/bin"}, {"HOME", "/home/op"}};
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void make_executable(const fs::path& path) {
    std::ofstream(path) << "#!/bin/sh\n";
    fs::permissions(path, fs::perms::owner_all);
  }

  std::string plan_error(const std::string& yaml) const {
    try {
      plan_deployment(parse_deployment(yaml, "test.yaml"), settings_);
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

TEST_F(LauncherPlanDeployment, BuildsArgvAndEnvironment) {
  const std::string yaml =
      "name: demo\n"
      "domain: 4\n"
      "env: {MODEL: '${VDR_MODELS}/hand.urdf', HOME: /override}\n"
      "services:\n"
      "  - name: tool\n"
      "    program: vdr-tool\n"
      "    segment: space\n"
      "    env: {WHERE: '${HOME}-${VDR_SEGMENT}'}\n"
      "    args: [--model, '${MODEL}', --log, '${VDR_RUN_DIR}/x', --home, '${WHERE}', "
      "'$${KEEP}']\n";
  const DeploymentPlan dut = plan_deployment(parse_deployment(yaml, "test.yaml"), settings_);
  EXPECT_EQ(dut.name, "demo");
  EXPECT_EQ(dut.domain, 4);
  EXPECT_EQ(dut.run_dir, "/run/here");
  ASSERT_EQ(dut.services.size(), 1U);
  const ServicePlan& tool = dut.services[0];
  EXPECT_EQ(tool.executable, dir_ / "bin" / "vdr-tool");
  EXPECT_EQ(tool.log_path, "/run/here/tool.log");
  const std::vector<std::string> expected_argv{
      "vdr-tool", "--model",         "/models/hand.urdf", "--log",    "/run/here/x",
      "--home",   "/override-space", "${KEEP}",           "--domain", "4"};
  EXPECT_EQ(tool.argv, expected_argv);
  EXPECT_EQ(env_value(tool, "VDR_DOMAIN"), "4");
  EXPECT_EQ(env_value(tool, "VDR_SEGMENT"), "space");
  EXPECT_EQ(env_value(tool, "VDR_SERVICE"), "tool");
  EXPECT_EQ(env_value(tool, "VDR_DEPLOYMENT"), "demo");
  EXPECT_EQ(env_value(tool, "VDR_MODELS"), "/models");
  EXPECT_EQ(env_value(tool, "VDR_DEPLOY"), "/deploy");
  EXPECT_EQ(env_value(tool, "VDR_RUN_DIR"), "/run/here");
  EXPECT_EQ(env_value(tool, "HOME"), "/override");
  EXPECT_EQ(env_value(tool, "MODEL"), "/models/hand.urdf");
  EXPECT_EQ(env_value(tool, "PATH"), "/usr/bin:/bin");
  EXPECT_TRUE(std::is_sorted(tool.environment.begin(), tool.environment.end()));
}

TEST_F(LauncherPlanDeployment, DomainOverrideAndPassDomain) {
  settings_.domain_override = 9;
  const DeploymentPlan dut = plan_deployment(
      parse_deployment("name: d\ndomain: 2\nservices:\n"
                       "  - {name: a, program: vdr-tool}\n"
                       "  - {name: b, program: vdr-tool, pass_domain: false, args: [x]}\n",
                       "test.yaml"),
      settings_);
  EXPECT_EQ(dut.domain, 9);
  EXPECT_EQ(dut.services[0].argv, (std::vector<std::string>{"vdr-tool", "--domain", "9"}));
  EXPECT_EQ(dut.services[1].argv, (std::vector<std::string>{"vdr-tool", "x"}));
  EXPECT_EQ(env_value(dut.services[1], "VDR_DOMAIN"), "9");
  EXPECT_EQ(env_value(dut.services[1], "VDR_SEGMENT"), "<unset>");

  settings_.domain_override = 500;
  EXPECT_EQ(plan_error("name: d\nservices: [{name: a, program: vdr-tool}]\n"),
            "test.yaml: domain 500 is out of range 0..232");
}

TEST_F(LauncherPlanDeployment, OrdersServicesByStartDelay) {
  const DeploymentPlan dut =
      plan_deployment(parse_deployment("name: d\nservices:\n"
                                       "  - {name: late, program: vdr-tool, start_after_s: 2}\n"
                                       "  - {name: first, program: vdr-tool}\n"
                                       "  - {name: second, program: vdr-tool}\n"
                                       "  - {name: middle, program: vdr-tool, start_after_s: 1}\n",
                                       "test.yaml"),
                      settings_);
  ASSERT_EQ(dut.services.size(), 4U);
  EXPECT_EQ(dut.services[0].name, "first");
  EXPECT_EQ(dut.services[1].name, "second");
  EXPECT_EQ(dut.services[2].name, "middle");
  EXPECT_EQ(dut.services[3].name, "late");
}

TEST_F(LauncherPlanDeployment, UnknownVariablesNameFileServiceAndVariable) {
  EXPECT_EQ(plan_error("name: d\nservices:\n  - name: kin\n    program: vdr-tool\n"
                       "    args: [--model, '${VDR_MODLES}/hand.urdf']\n"),
            "test.yaml:5:21: services[0] (kin).args[1]: unknown variable 'VDR_MODLES' in "
            "'${VDR_MODLES}/hand.urdf'");
  EXPECT_EQ(
      plan_error("name: d\nservices:\n  - name: kin\n    program: '${NOWHERE}/tool'\n"),
      "test.yaml:4:14: services[0] (kin).program: unknown variable 'NOWHERE' in '${NOWHERE}/tool'");
  // Values of one env mapping do not see each other.
  EXPECT_EQ(plan_error("name: d\nservices:\n  - name: kin\n    program: vdr-tool\n    env: {A: "
                       "'1', B: '${A}'}\n"),
            "test.yaml:5:22: services[0] (kin).env.B: unknown variable 'A' in '${A}'");
}

TEST_F(LauncherPlanDeployment, ReportsProgramsThatAreNotFound) {
  EXPECT_EQ(plan_error("name: d\nservices:\n  - {name: a, program: vdr-nothing}\n"),
            "test.yaml:3:24: services[0] (a).program: program 'vdr-nothing' not found: not an "
            "executable file in "
            "the bin dir " +
                (dir_ / "bin").string() + " nor on PATH");
  EXPECT_EQ(plan_error("name: d\nservices:\n  - {name: a, program: /no/such/tool}\n"),
            "test.yaml:3:24: services[0] (a).program: program '/no/such/tool' not found: it is not "
            "an executable "
            "file");
  EXPECT_EQ(plan_error("name: d\nservices:\n  - {name: a, program: sub/tool}\n"),
            "test.yaml:3:24: services[0] (a).program: program 'sub/tool' not found: not an "
            "executable file in the "
            "bin dir " +
                (dir_ / "bin").string());
}

TEST_F(LauncherPlanDeployment, ResolvesProgramsInBinDirThenPath) {
  fs::create_directories(dir_ / "path1");
  fs::create_directories(dir_ / "path2");
  make_executable(dir_ / "path2" / "only-on-path");
  make_executable(dir_ / "path1" / "vdr-tool");
  std::ofstream(dir_ / "path1" / "only-on-path") << "not executable\n";
  const std::string path = (dir_ / "path1").string() + ":" + (dir_ / "path2").string();

  EXPECT_EQ(resolve_program("vdr-tool", dir_ / "bin", path), dir_ / "bin" / "vdr-tool");
  EXPECT_EQ(resolve_program("only-on-path", dir_ / "bin", path), dir_ / "path2" / "only-on-path");
  EXPECT_EQ(resolve_program((dir_ / "path1" / "vdr-tool").string(), dir_ / "bin", ""),
            dir_ / "path1" / "vdr-tool");
  EXPECT_EQ(resolve_program("../path2/only-on-path", dir_ / "bin", ""),
            dir_ / "path2" / "only-on-path");
  EXPECT_FALSE(resolve_program("only-on-path", dir_ / "bin", "").has_value());
  EXPECT_FALSE(resolve_program("sub/only-on-path", dir_ / "bin", path).has_value());
}

TEST_F(LauncherPlanDeployment, LinkReachesEveryServiceAsVdrLink) {
  const std::string yaml =
      "name: d\n"
      "link: '${WHICH}'\n"
      "env: {WHICH: moon}\n"
      "services:\n"
      "  - {name: a, program: vdr-tool, segment: ground}\n"
      "  - {name: b, program: vdr-tool, segment: space}\n"
      "  - {name: c, program: vdr-tool, env: {VDR_LINK: none}}\n";
  settings_.environment["WHICH"] = "moon";
  const DeploymentPlan from_file = plan_deployment(parse_deployment(yaml, "test.yaml"), settings_);
  EXPECT_EQ(from_file.link, "moon");
  ASSERT_EQ(from_file.services.size(), 3U);
  EXPECT_EQ(env_value(from_file.services[0], "VDR_LINK"), "moon");
  EXPECT_EQ(env_value(from_file.services[1], "VDR_LINK"), "moon");
  EXPECT_EQ(env_value(from_file.services[2], "VDR_LINK"), "none");  // the service's own env wins

  settings_.link_override = "custom:delay=0.5";
  const DeploymentPlan overridden = plan_deployment(parse_deployment(yaml, "test.yaml"), settings_);
  EXPECT_EQ(overridden.link, "custom:delay=0.5");
  EXPECT_EQ(env_value(overridden.services[1], "VDR_LINK"), "custom:delay=0.5");

  settings_.link_override.reset();
  const DeploymentPlan none = plan_deployment(
      parse_deployment("name: d\nservices:\n  - {name: a, program: vdr-tool}\n", "test.yaml"),
      settings_);
  EXPECT_EQ(none.link, "");
  EXPECT_EQ(env_value(none.services[0], "VDR_LINK"), "<unset>");
}

TEST(LauncherParseDeployment, RejectsAnEmptyOrNonScalarLink) {
  const auto error = [](const std::string& yaml) {
    try {
      parse_deployment(yaml, "test.yaml");
    } catch (const DeploymentError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("name: d\nlink: ''\nservices:\n  - {name: a, program: x}\n")
                .find("test.yaml:2:7: link: expected a link preset or custom:... text"),
            std::string::npos)
      << error("name: d\nlink: ''\nservices:\n  - {name: a, program: x}\n");
  EXPECT_NE(error("name: d\nlink: [moon]\nservices:\n  - {name: a, program: x}\n")
                .find("test.yaml:2:7: link:"),
            std::string::npos)
      << error("name: d\nlink: [moon]\nservices:\n  - {name: a, program: x}\n");
}

TEST_F(LauncherPlanDeployment, SecuredServicesGetTheirIdentity) {
  fs::create_directories(dir_ / "pki" / "identities" / "a");
  fs::create_directories(dir_ / "pki" / "identities" / "watcher");
  const std::string yaml = "name: d\nsecurity: {dir: '" + (dir_ / "pki").string() +
                           "'}\nservices:\n"
                           "  - {name: a, program: vdr-tool}\n"
                           "  - {name: b, program: vdr-tool, identity: watcher}\n";
  DeploymentPlan dut = plan_deployment(parse_deployment(yaml, "test.yaml"), settings_);
  EXPECT_EQ(dut.security_dir, dir_ / "pki");
  EXPECT_EQ(env_value(dut.services[0], "VDR_SECURITY_DIR"), (dir_ / "pki").string());
  EXPECT_EQ(env_value(dut.services[0], "VDR_SECURITY_IDENTITY"), "a");
  EXPECT_EQ(env_value(dut.services[1], "VDR_SECURITY_IDENTITY"), "watcher");

  // --security none switches it off; --security DIR replaces the file's.
  settings_.security_override = "";
  dut = plan_deployment(parse_deployment(yaml, "test.yaml"), settings_);
  EXPECT_TRUE(dut.security_dir.empty());
  EXPECT_EQ(env_value(dut.services[0], "VDR_SECURITY_DIR"), "<unset>");
  settings_.security_override = (dir_ / "elsewhere").string();
  EXPECT_EQ(plan_error(yaml), "test.yaml: --security: " + (dir_ / "elsewhere").string() +
                                  " is not a directory (create it with deploy/security/vdr-pki "
                                  "--out " +
                                  (dir_ / "elsewhere").string() + " --deployment test.yaml)");
  settings_.security_override.reset();

  fs::remove_all(dir_ / "pki" / "identities" / "watcher");
  EXPECT_THAT(plan_error(yaml),
              HasSubstr("test.yaml:5:5: services[1] (b): no DDS Security identity 'watcher': " +
                        (dir_ / "pki" / "identities" / "watcher").string() + " is missing"));
}

TEST_F(LauncherPlanDeployment, SecurityWithDiscoveryServersIsRefusedNamingTheKey) {
  fs::create_directories(dir_ / "pki" / "identities" / "a");
  const std::string yaml =
      "name: d\nsecurity: {dir: '" + (dir_ / "pki").string() +
      "'}\ndiscovery: server\nhosts:\n"
      "  - {name: ground, address: 127.0.0.1, segment: ground, discovery_server: {port: 11811}}\n"
      "services:\n  - {name: a, program: vdr-tool, host: ground}\n";
  EXPECT_THAT(plan_error(yaml),
              HasSubstr("DDS Security with 'discovery: server' is not supported yet"));
}

}  // namespace
}  // namespace vdr::launcher
