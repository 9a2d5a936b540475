#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <vdr/launcher/state.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

RunState sample_state(const fs::path& run_dir) {
  RunState state;
  state.deployment = "pipeline";
  state.file = "/x/pipeline.yaml";
  state.domain = 12;
  state.run_dir = run_dir;
  state.status = SupervisorStatus::kStopping;
  state.supervisor = {4242, 987654321ULL};
  state.started_at_s = 1700000000.25;
  state.grace_s = 2.5;
  state.exit_code = std::nullopt;
  state.reason = "received SIGINT";
  ServiceState a;
  a.name = "kinematics";
  a.status = ServiceStatus::kExited;
  a.process = {4243, 987654400ULL};
  a.started_at_s = 1700000001.5;
  a.exited_at_s = 1700000009.75;
  a.exit_status = 0;
  a.stopped_by_launcher = true;
  a.segment = "space";
  a.log_path = run_dir / "kinematics.log";
  a.executable = "/bin/vdr-kinematics";
  a.argv = {"vdr-kinematics", "--model", "a b.urdf"};
  ServiceState b;
  b.name = "glove";
  b.status = ServiceStatus::kFailedToStart;
  b.error = "cannot execute /bin/vdr-glove: Permission denied";
  b.signal = "SIGSEGV";
  b.critical = false;
  b.exit_ends_deployment = true;
  b.killed_after_grace = true;
  ServiceState c;
  c.name = "grasp";
  c.status = ServiceStatus::kRestarting;
  c.restart = "on-failure";
  c.restarts = 3;
  c.last_exit = ExitRecord{std::nullopt, "SIGKILL", 1700000011.125};
  c.restart_at_s = 1700000011.5;
  state.services = {a, b, c};
  return state;
}

void expect_same(const RunState& a, const RunState& b) {
  EXPECT_EQ(a.deployment, b.deployment);
  EXPECT_EQ(a.file, b.file);
  EXPECT_EQ(a.domain, b.domain);
  EXPECT_EQ(a.run_dir, b.run_dir);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.supervisor.pid, b.supervisor.pid);
  EXPECT_EQ(a.supervisor.start_ticks, b.supervisor.start_ticks);
  EXPECT_DOUBLE_EQ(a.started_at_s, b.started_at_s);
  EXPECT_DOUBLE_EQ(a.grace_s, b.grace_s);
  EXPECT_EQ(a.exit_code, b.exit_code);
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_EQ(a.services.size(), b.services.size());
  for (std::size_t i = 0; i < a.services.size(); ++i) {
    const ServiceState& x = a.services[i];
    const ServiceState& y = b.services[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.process.pid, y.process.pid);
    EXPECT_EQ(x.process.start_ticks, y.process.start_ticks);
    EXPECT_DOUBLE_EQ(x.started_at_s, y.started_at_s);
    EXPECT_DOUBLE_EQ(x.exited_at_s, y.exited_at_s);
    EXPECT_EQ(x.exit_status, y.exit_status);
    EXPECT_EQ(x.signal, y.signal);
    EXPECT_EQ(x.error, y.error);
    EXPECT_EQ(x.stopped_by_launcher, y.stopped_by_launcher);
    EXPECT_EQ(x.killed_after_grace, y.killed_after_grace);
    EXPECT_EQ(x.critical, y.critical);
    EXPECT_EQ(x.exit_ends_deployment, y.exit_ends_deployment);
    EXPECT_EQ(x.restart, y.restart);
    EXPECT_EQ(x.restarts, y.restarts);
    ASSERT_EQ(x.last_exit.has_value(), y.last_exit.has_value());
    if (x.last_exit) {
      EXPECT_EQ(x.last_exit->exit_status, y.last_exit->exit_status);
      EXPECT_EQ(x.last_exit->signal, y.last_exit->signal);
      EXPECT_DOUBLE_EQ(x.last_exit->at_s, y.last_exit->at_s);
    }
    EXPECT_DOUBLE_EQ(x.restart_at_s, y.restart_at_s);
    EXPECT_EQ(x.segment, y.segment);
    EXPECT_EQ(x.log_path, y.log_path);
    EXPECT_EQ(x.executable, y.executable);
    EXPECT_EQ(x.argv, y.argv);
  }
}

TEST(LauncherRunStateJson, RoundTrips) {
  const RunState dut = sample_state("/tmp/run");
  expect_same(parse_state(format_state(dut), "state.json"), dut);
  RunState finished = dut;
  finished.status = SupervisorStatus::kFailed;
  finished.exit_code = 1;
  expect_same(parse_state(format_state(finished), "state.json"), finished);
}

TEST(LauncherRunStateJson, RestartFieldsAreWrittenAsDocumented) {
  const nlohmann::json dut = nlohmann::json::parse(format_state(sample_state("/tmp/run")));
  const nlohmann::json& grasp = dut["services"][2];
  EXPECT_EQ(grasp["status"], "restarting");
  EXPECT_EQ(grasp["restart"], "on-failure");
  EXPECT_EQ(grasp["restarts"], 3);
  EXPECT_TRUE(grasp["last_exit"]["exit_status"].is_null());
  EXPECT_EQ(grasp["last_exit"]["signal"], "SIGKILL");
  EXPECT_DOUBLE_EQ(grasp["last_exit"]["at_s"].get<double>(), 1700000011.125);
  EXPECT_TRUE(dut["services"][0]["last_exit"].is_null());
  EXPECT_EQ(dut["services"][0]["restarts"], 0);
  EXPECT_EQ(dut["services"][0]["restart"], "never");
}

// A state file of a supervisor from before restart policies is still read.
TEST(LauncherRunStateJson, ReadsStateFilesWithoutRestartFields) {
  nlohmann::json old = nlohmann::json::parse(format_state(sample_state("/tmp/run")));
  for (nlohmann::json& service : old["services"]) {
    for (const char* key : {"restart", "restarts", "last_exit", "restart_at_s"}) service.erase(key);
  }
  old["services"][2]["status"] = "exited";
  const RunState dut = parse_state(old.dump(), "state.json");
  ASSERT_EQ(dut.services.size(), 3U);
  EXPECT_EQ(dut.services[2].restart, "never");
  EXPECT_EQ(dut.services[2].restarts, 0);
  EXPECT_FALSE(dut.services[2].last_exit.has_value());
}

TEST(LauncherRunStateJson, NamesTheInputAndTheKey) {
  const auto error = [](const std::string& text) {
    try {
      parse_state(text, "run/state.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("{not json"), HasSubstr("run/state.json: malformed JSON"));
  EXPECT_EQ(error("{}"), "run/state.json: missing key deployment");

  nlohmann::json broken = nlohmann::json::parse(format_state(sample_state("/tmp/run")));
  broken["services"][1].erase("log");
  EXPECT_EQ(error(broken.dump()), "run/state.json: missing key services[1].log");
  broken = nlohmann::json::parse(format_state(sample_state("/tmp/run")));
  broken["services"][0]["status"] = "dancing";
  EXPECT_EQ(error(broken.dump()), "run/state.json: services[0].status: unknown status 'dancing'");
  broken = nlohmann::json::parse(format_state(sample_state("/tmp/run")));
  broken["domain"] = "twelve";
  EXPECT_THAT(error(broken.dump()), HasSubstr("run/state.json: bad value of domain"));
}

TEST(LauncherRunStateFile, WritesAtomicallyAndReadsBack) {
  char pattern[] = "/tmp/vdr-launcher-state-XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const fs::path dir = pattern;
  const RunState dut = sample_state(dir);
  write_state_file(dut);
  EXPECT_TRUE(fs::exists(dir / "state.json"));
  EXPECT_FALSE(fs::exists(dir / "state.json.tmp"));
  expect_same(read_state_file(dir), dut);
  fs::remove_all(dir);
  try {
    read_state_file(dir);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "state.json").string() + ": cannot open"));
  }
}

}  // namespace
}  // namespace vdr::launcher
