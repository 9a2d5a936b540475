// Runs the real vdr-launch on deployments of /bin/sh scripts. Workers trap SIGTERM and log it, so
// the logs show how each one was stopped. Every `run` carries --timeout as a safety net.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vdr/launcher/process.hpp>
#include <vdr/launcher/state.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct Finished {
  int exit_code = -1;  // 128 + signal when killed
  std::string output;  // stdout and stderr, interleaved
};

// Starts vdr-launch with `args`, stdout and stderr on `out_fd`.
pid_t spawn_launch(const std::vector<std::string>& args, int out_fd) {
  std::vector<std::string> words{VDR_LAUNCH_EXE};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(out_fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

Finished launch(const std::vector<std::string>& args) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return {};
  const pid_t pid = spawn_launch(args, pipe_fds[1]);
  ::close(pipe_fds[1]);
  Finished result;
  char buffer[4096];
  while (true) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    result.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  result.exit_code = wait_exit_code(pid);
  return result;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Polls `done` every 10 ms for up to 10 s (a bound against hanging, not a timing assertion).
bool eventually(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// A service that logs "<name> ready ...", then idles until SIGTERM, which it logs too.
std::string worker(const std::string& name, const std::string& extra_keys = "") {
  return "  - name: " + name + "\n" + extra_keys +
         "    program: /bin/sh\n"
         "    args:\n"
         "      - -c\n"
         "      - |\n"
         "        trap 'echo \"" +
         name +
         " got SIGTERM\"; exit 0' TERM\n"
         "        echo \"" +
         name +
         " ready args=$0,$1 VDR_DOMAIN=$VDR_DOMAIN stdin=$(readlink /proc/$$/fd/0)\"\n"
         "        while :; do sleep 0.05; done\n";
}

// A service running `script` after `waits_for` logged "ready".
std::string scripted(const std::string& name, const std::string& waits_for,
                     const std::string& script, const std::string& extra_keys = "") {
  return "  - name: " + name + "\n" + extra_keys +
         "    program: /bin/sh\n"
         "    args:\n"
         "      - -c\n"
         "      - |\n"
         "        while ! grep -q ready \"$VDR_RUN_DIR/" +
         waits_for +
         ".log\" 2>/dev/null; do sleep 0.02; done\n"
         "        " +
         script + "\n";
}

class LauncherVdrLaunch : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/vdr-launch-test-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    run_dir_ = dir_ / "run";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string deployment(const std::string& services, const std::string& name = "test") {
    const fs::path file = dir_ / (name + ".yaml");
    std::ofstream(file) << "name: " << name << "\nservices:\n" << services;
    return file.string();
  }

  Finished run(const std::string& file, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"run", file, "--run-dir", run_dir_.string(), "--timeout", "20"};
    args.insert(args.end(), extra.begin(), extra.end());
    return launch(args);
  }

  // `vdr-launch run FILE` in the background, its output into output(); its pid, -1 if the output
  // file cannot be opened.
  pid_t run_in_background(const std::string& file, const std::string& timeout_s) {
    const int out_fd = ::open(output().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out_fd < 0) return -1;
    const pid_t pid =
        spawn_launch({"run", file, "--run-dir", run_dir_.string(), "--timeout", timeout_s}, out_fd);
    ::close(out_fd);
    return pid;
  }
  fs::path output() const { return dir_ / "output.txt"; }

  std::string log_of(const std::string& service) const {
    return read_text(run_dir_ / (service + ".log"));
  }
  RunState state() const { return read_state_file(run_dir_); }

  fs::path dir_;
  fs::path run_dir_;
};

ServiceState service_in(const RunState& state, const std::string& name) {
  for (const ServiceState& s : state.services) {
    if (s.name == name) return s;
  }
  throw std::runtime_error("no service " + name);
}

TEST_F(LauncherVdrLaunch, ExitOfAnEndingServiceStopsTheOthersCleanly) {
  const std::string file = deployment(
      worker("alpha") + worker("beta") +
      scripted("ender", "beta", "grep -q ready \"$VDR_RUN_DIR/alpha.log\" || exit 9; exit 0",
               "    exit_ends_deployment: true\n"));
  const Finished dut = run(file, {"--domain", "7"});
  EXPECT_EQ(dut.exit_code, 0) << dut.output;
  EXPECT_THAT(dut.output,
              HasSubstr("service ender exited with status 0: its exit ends the deployment"));
  EXPECT_THAT(dut.output, Not(HasSubstr("last 20 lines")));
  for (const std::string name : {"alpha", "beta"}) {
    const std::string log = log_of(name);
    EXPECT_THAT(log, HasSubstr(name + " ready args=--domain,7 VDR_DOMAIN=7 stdin=/dev/null"))
        << log;
    EXPECT_THAT(log, HasSubstr(name + " got SIGTERM")) << log;
    const ServiceState s = service_in(state(), name);
    EXPECT_EQ(s.status, ServiceStatus::kExited);
    EXPECT_EQ(s.exit_status, 0);
    EXPECT_TRUE(s.stopped_by_launcher);
    EXPECT_FALSE(s.killed_after_grace);
  }
  const RunState final_state = state();
  EXPECT_EQ(final_state.status, SupervisorStatus::kStopped);
  EXPECT_EQ(final_state.exit_code, 0);
  EXPECT_EQ(final_state.domain, 7);
  EXPECT_EQ(service_in(final_state, "ender").exit_status, 0);
  EXPECT_FALSE(service_in(final_state, "ender").stopped_by_launcher);
}

TEST_F(LauncherVdrLaunch, CriticalServiceFailureIsReportedWithItsLogTail) {
  const std::string file = deployment(
      worker("alpha") +
      scripted("crasher", "alpha",
               "i=1; while [ $i -le 30 ]; do echo \"crash line $i\"; i=$((i+1)); done; exit 3"));
  const Finished dut = run(file);
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("service crasher exited with status 3\n"));
  EXPECT_THAT(dut.output,
              HasSubstr("last 20 lines of " + (run_dir_ / "crasher.log").string() + ":\n"));
  EXPECT_THAT(dut.output, HasSubstr("  | crash line 11\n"));
  EXPECT_THAT(dut.output, HasSubstr("  | crash line 30\n"));
  EXPECT_THAT(dut.output, Not(HasSubstr("  | crash line 10\n")));
  EXPECT_THAT(dut.output, HasSubstr("critical service crasher failed: stopping the deployment"));
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
  const RunState final_state = state();
  EXPECT_EQ(final_state.status, SupervisorStatus::kFailed);
  EXPECT_EQ(final_state.exit_code, 1);
  EXPECT_EQ(final_state.reason, "service crasher exited with status 3");
}

TEST_F(LauncherVdrLaunch, ServiceKilledBySignalIsReportedBySignalName) {
  const std::string file =
      deployment(worker("alpha") +
                     scripted("segv", "alpha", "echo about to crash; ulimit -c 0; kill -SEGV $$"),
                 "signalled");
  // No --run-dir: the default is a new folder /tmp/vdr-run-<name>-<pid>.
  const Finished dut = launch({"run", file, "--timeout", "20"});
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("service segv killed by signal SIGSEGV"));
  EXPECT_THAT(dut.output, HasSubstr("  | about to crash\n"));
  const std::string marker = "run dir /tmp/vdr-run-signalled-";
  const std::size_t at = dut.output.find(marker);
  ASSERT_NE(at, std::string::npos) << dut.output;
  const fs::path default_run_dir = dut.output.substr(at + 8, dut.output.find('\n', at) - at - 8);
  EXPECT_EQ(service_in(read_state_file(default_run_dir), "segv").signal, "SIGSEGV");
  EXPECT_THAT(read_text(default_run_dir / "alpha.log"), HasSubstr("alpha got SIGTERM"));
  fs::remove_all(default_run_dir);
}

TEST_F(LauncherVdrLaunch, StartStatusStopRoundTrip) {
  const std::string file = deployment(worker("alpha") + worker("beta", "    segment: space\n"));
  const Finished started =
      launch({"start", file, "--run-dir", run_dir_.string(), "--timeout", "30"});
  ASSERT_EQ(started.exit_code, 0) << started.output;
  // The last line is the run directory, for scripts.
  EXPECT_THAT(started.output, HasSubstr("\n" + run_dir_.string() + "\n"));
  EXPECT_THAT(started.output, HasSubstr("started alpha (pid "));
  EXPECT_THAT(started.output, HasSubstr("started beta (pid "));

  const Finished status = launch({"status", run_dir_.string()});
  EXPECT_EQ(status.exit_code, 0) << status.output;
  EXPECT_THAT(status.output, HasSubstr("supervisor pid"));
  EXPECT_THAT(status.output, HasSubstr("running"));
  EXPECT_THAT(status.output, HasSubstr((run_dir_ / "beta.log").string()));
  const RunState running = state();
  ASSERT_EQ(running.services.size(), 2U);
  EXPECT_TRUE(process_alive(running.supervisor));
  for (const ServiceState& s : running.services) EXPECT_TRUE(process_alive(s.process)) << s.name;
  EXPECT_EQ(service_in(running, "beta").segment, "space");

  // One supervisor per run directory.
  const Finished second = launch({"start", file, "--run-dir", run_dir_.string()});
  EXPECT_EQ(second.exit_code, 4) << second.output;
  EXPECT_THAT(second.output, HasSubstr("is in use by a running supervisor"));

  const Finished stopped = launch({"stop", run_dir_.string()});
  EXPECT_EQ(stopped.exit_code, 0) << stopped.output;
  EXPECT_THAT(stopped.output, HasSubstr("alpha: exited with status 0 (stopped)"));
  EXPECT_THAT(stopped.output, HasSubstr("stopped: exit code 0"));
  EXPECT_FALSE(process_alive(running.supervisor));
  for (const ServiceState& s : running.services) EXPECT_FALSE(process_alive(s.process)) << s.name;
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
  EXPECT_THAT(log_of("beta"), HasSubstr("beta got SIGTERM"));
  EXPECT_THAT(read_text(run_dir_ / "supervisor.log"),
              HasSubstr("received SIGTERM: stopping the deployment"));

  const Finished after = launch({"status", run_dir_.string()});
  EXPECT_EQ(after.exit_code, 3) << after.output;
  EXPECT_THAT(after.output, HasSubstr("exited with status 0 (stopped)"));

  const Finished again = launch({"stop", run_dir_.string()});
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("nothing to stop"));
}

TEST_F(LauncherVdrLaunch, StartFailsWithTheReportWhenACriticalServiceDiesAtOnce) {
  const std::string file =
      deployment(worker("alpha") + scripted("bad", "alpha", "echo 'no model'; exit 4"));
  const Finished dut = launch({"start", file, "--run-dir", run_dir_.string(), "--timeout", "30"});
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("service bad exited with status 4"));
  EXPECT_THAT(dut.output, HasSubstr("  | no model\n"));
  EXPECT_THAT(dut.output, HasSubstr("failed to start"));
  EXPECT_FALSE(process_alive(state().supervisor));
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
}

TEST_F(LauncherVdrLaunch, NonCriticalFailureIsReportedAndTheDeploymentGoesOn) {
  const std::string file =
      deployment(worker("alpha") +
                 scripted("flaky", "alpha", "echo flaky output; exit 2", "    critical: false\n") +
                 scripted("ender", "alpha",
                          "while ! grep -q output \"$VDR_RUN_DIR/flaky.log\"; do sleep 0.02; done; "
                          "sleep 0.1; exit 0",
                          "    exit_ends_deployment: true\n"));
  const Finished dut = run(file);
  EXPECT_EQ(dut.exit_code, 0) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("service flaky exited with status 2"));
  EXPECT_THAT(dut.output, HasSubstr("last line of " + (run_dir_ / "flaky.log").string() +
                                    ":\n  | flaky output\n"));
  EXPECT_THAT(dut.output, HasSubstr("service flaky is not critical: the deployment goes on"));
  EXPECT_THAT(dut.output,
              HasSubstr("service ender exited with status 0: its exit ends the deployment"));
}

// docs/launcher.md: when every service has exited and all are non-critical, the
// launcher exits 0 if all exited with status 0, else 1.
TEST_F(LauncherVdrLaunch, NonCriticalServicesThatAllExitCleanlyEndTheDeploymentWithZero) {
  const std::string clean = deployment(
      "  - name: one\n"
      "    program: /bin/sh\n"
      "    args: [-c, 'exit 0']\n"
      "    critical: false\n"
      "  - name: two\n"
      "    program: /bin/sh\n"
      "    args: [-c, 'sleep 0.2; exit 0']\n"
      "    critical: false\n");
  const Finished ok = run(clean);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(state().reason, "every service has exited");
  EXPECT_THAT(ok.output, Not(HasSubstr("last line of")));  // no failure report
}

TEST_F(LauncherVdrLaunch, SigtermToTheLauncherStopsEveryServiceCleanly) {
  const std::string file = deployment(worker("alpha") + worker("beta"));
  const fs::path output = this->output();
  const pid_t pid = run_in_background(file, "20");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(eventually([&] {
    return log_of("alpha").find("ready") != std::string::npos &&
           log_of("beta").find("ready") != std::string::npos;
  }));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  EXPECT_EQ(wait_exit_code(pid), 0) << read_text(output);
  EXPECT_THAT(read_text(output), HasSubstr("received SIGTERM: stopping the deployment"));
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
  EXPECT_THAT(log_of("beta"), HasSubstr("beta got SIGTERM"));
  EXPECT_EQ(state().status, SupervisorStatus::kStopped);
}

TEST_F(LauncherVdrLaunch, ServicesIgnoringSigtermAreKilledAfterTheGrace) {
  const std::string stubborn =
      "  - name: stubborn\n"
      "    program: /bin/sh\n"
      "    args: [-c, \"trap '' TERM; echo ready; while :; do sleep 0.05; done\"]\n";
  const std::string file = deployment(
      stubborn + scripted("ender", "stubborn", "exit 0", "    exit_ends_deployment: true\n"));
  const Finished dut = run(file, {"--grace", "0.2"});
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("service stubborn did not stop within 0.2 s: sending SIGKILL"));
  const ServiceState s = service_in(state(), "stubborn");
  EXPECT_TRUE(s.killed_after_grace);
  EXPECT_EQ(s.signal, "SIGKILL");
}

std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t count = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
    ++count;
  return count;
}

TEST_F(LauncherVdrLaunch, ServiceKilledWithSigkillIsRestartedAndCounted) {
  const std::string file =
      deployment(worker("alpha", "    restart: on-failure\n") + worker("beta"));
  const fs::path output = this->output();
  const pid_t pid = run_in_background(file, "30");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(eventually([&] {
    return log_of("alpha").find("ready") != std::string::npos &&
           log_of("beta").find("ready") != std::string::npos;
  }));
  const ProcessIdentity first = service_in(state(), "alpha").process;
  const ProcessIdentity beta = service_in(state(), "beta").process;
  ASSERT_TRUE(process_alive(first));
  ASSERT_EQ(::kill(first.pid, SIGKILL), 0);

  // The restarted run appends to the log, so "ready" appears once per run.
  ServiceState alpha;
  ASSERT_TRUE(eventually([&] {
    alpha = service_in(state(), "alpha");
    return alpha.status == ServiceStatus::kRunning && alpha.restarts == 1 &&
           count_of(log_of("alpha"), "alpha ready") == 2;
  })) << read_text(output);
  EXPECT_NE(alpha.process.pid, first.pid);
  EXPECT_TRUE(process_alive(alpha.process));
  EXPECT_FALSE(process_alive(first));
  ASSERT_TRUE(alpha.last_exit.has_value());
  EXPECT_EQ(alpha.last_exit->signal, "SIGKILL");
  EXPECT_FALSE(alpha.last_exit->exit_status.has_value());
  EXPECT_GT(alpha.last_exit->at_s, 0.0);
  EXPECT_FALSE(alpha.exit_status.has_value()) << "the exit fields describe the current run";
  EXPECT_EQ(alpha.restart, "on-failure");
  // Nothing else was touched.
  const ServiceState beta_now = service_in(state(), "beta");
  EXPECT_EQ(beta_now.restarts, 0);
  EXPECT_EQ(beta_now.process.pid, beta.pid);
  EXPECT_TRUE(process_alive(beta));

  const Finished status = launch({"status", run_dir_.string()});
  EXPECT_EQ(status.exit_code, 0) << status.output;
  EXPECT_THAT(status.output,
              HasSubstr("restarts 1 (on-failure), last exit: killed by signal SIGKILL "));

  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  EXPECT_EQ(wait_exit_code(pid), 0) << read_text(output);
  const std::string text = read_text(output);
  EXPECT_THAT(text, HasSubstr("service alpha killed by signal SIGKILL"));
  EXPECT_THAT(text,
              HasSubstr("restarting service alpha in 0.1 s (restart 1; limit 5 within 60 s)"));
  EXPECT_THAT(text, HasSubstr("restarted alpha (pid " + std::to_string(alpha.process.pid) +
                              "), restart 1"));
  EXPECT_THAT(text, Not(HasSubstr("critical service alpha failed")));
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
  EXPECT_EQ(state().status, SupervisorStatus::kStopped);
  EXPECT_EQ(service_in(state(), "alpha").restarts, 1);
}

TEST_F(LauncherVdrLaunch, WhatAKilledRunLeftInItsGroupIsKilledBeforeTheRestart) {
  const std::string file = deployment(
      "  - name: parent\n"
      "    program: /bin/sh\n"
      "    args: [-c, 'sleep 300 & echo \"child=$!\"; while :; do sleep 0.05; done']\n"
      "    restart: on-failure\n");
  const fs::path output = this->output();
  const pid_t pid = run_in_background(file, "30");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(eventually([&] { return log_of("parent").find("child=") != std::string::npos; }));
  const std::string log = log_of("parent");
  const pid_t child_pid = std::stoi(log.substr(log.find("child=") + 6));
  const std::optional<ProcessIdentity> child = identify_process(child_pid);
  ASSERT_TRUE(child.has_value());
  ASSERT_EQ(::kill(service_in(state(), "parent").process.pid, SIGKILL), 0);
  EXPECT_TRUE(eventually([&] {
    return service_in(state(), "parent").restarts == 1 && count_of(log_of("parent"), "child=") == 2;
  })) << read_text(output);
  EXPECT_TRUE(eventually([&] { return !process_alive(*child); }));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  EXPECT_EQ(wait_exit_code(pid), 0) << read_text(output);
  EXPECT_THAT(read_text(output),
              HasSubstr("service parent left processes in its process group: killing them "
                        "before the restart"));
}

TEST_F(LauncherVdrLaunch, ServiceThatKeepsFailingSpendsItsBudgetAndTheDeploymentFails) {
  const std::string file =
      deployment(worker("alpha") + scripted("crasher", "alpha", "echo crash run; exit 3",
                                            "    restart: on-failure\n"
                                            "    restart_backoff_s: 0.05\n"
                                            "    restart_limit: {count: 2, window_s: 60}\n"));
  const Finished dut = run(file);
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output,
              HasSubstr("restarting service crasher in 0.05 s (restart 1; limit 2 within 60 s)"));
  EXPECT_THAT(dut.output,
              HasSubstr("restarting service crasher in 0.1 s (restart 2; limit 2 within 60 s)"));
  EXPECT_THAT(dut.output,
              HasSubstr("service crasher: restart limit spent (2 restarts within 60 s)"));
  EXPECT_THAT(dut.output, HasSubstr("critical service crasher failed: stopping the deployment"));
  EXPECT_EQ(count_of(dut.output, "service crasher exited with status 3\n"), 3U) << dut.output;
  EXPECT_EQ(count_of(log_of("crasher"), "crash run"), 3U);
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));

  const RunState final_state = state();
  EXPECT_EQ(final_state.status, SupervisorStatus::kFailed);
  EXPECT_EQ(final_state.exit_code, 1);
  EXPECT_EQ(final_state.reason,
            "service crasher exited with status 3: restart limit spent (2 restarts within 60 s)");
  const ServiceState crasher = service_in(final_state, "crasher");
  EXPECT_EQ(crasher.status, ServiceStatus::kExited);
  EXPECT_EQ(crasher.restarts, 2);
  EXPECT_EQ(crasher.exit_status, 3);
  ASSERT_TRUE(crasher.last_exit.has_value());
  EXPECT_EQ(crasher.last_exit->exit_status, 3);
}

// on-failure leaves a clean exit alone; always restarts it. Both services are non-critical, so
// the deployment ends when neither is left, with nothing timed.
TEST_F(LauncherVdrLaunch, OnFailureLeavesACleanExitAloneAndAlwaysRestartsIt) {
  const std::string file = deployment(
      "  - name: oneshot\n"
      "    program: /bin/sh\n"
      "    args: [-c, 'echo oneshot done; exit 0']\n"
      "    critical: false\n"
      "    restart: on-failure\n"
      "  - name: looper\n"
      "    program: /bin/sh\n"
      "    args: [-c, 'echo looper run; exit 0']\n"
      "    critical: false\n"
      "    restart: always\n"
      "    restart_backoff_s: 0.05\n"
      "    restart_limit: {count: 2, window_s: 60}\n");
  const Finished dut = run(file);
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output,
              HasSubstr("service looper: restart limit spent (2 restarts within 60 s)"));
  EXPECT_THAT(dut.output, HasSubstr("service looper is not critical: the deployment goes on"));
  EXPECT_THAT(dut.output, Not(HasSubstr("restarting service oneshot")));
  EXPECT_EQ(count_of(log_of("oneshot"), "oneshot done"), 1U);
  EXPECT_EQ(count_of(log_of("looper"), "looper run"), 3U);
  const RunState final_state = state();
  EXPECT_EQ(final_state.reason, "every service has exited");
  EXPECT_EQ(service_in(final_state, "oneshot").restarts, 0);
  EXPECT_EQ(service_in(final_state, "oneshot").exit_status, 0);
  EXPECT_EQ(service_in(final_state, "looper").restarts, 2);
  EXPECT_EQ(service_in(final_state, "looper").exit_status, 0);
}

TEST_F(LauncherVdrLaunch, TimeoutStopsEverythingWithExitCode5) {
  const std::string file = deployment(worker("alpha"));
  const Finished dut = launch({"run", file, "--run-dir", run_dir_.string(), "--timeout", "0.3"});
  EXPECT_EQ(dut.exit_code, 5) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("timeout: the deployment ran for 0.3 s"));
  EXPECT_EQ(state().reason, "timeout after 0.3 s");
}

TEST_F(LauncherVdrLaunch, ServicesGetSigtermWhenTheSupervisorIsKilled) {
  const std::string file = deployment(worker("alpha"));
  const int out_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  const pid_t pid =
      spawn_launch({"run", file, "--run-dir", run_dir_.string(), "--timeout", "20"}, out_fd);
  ::close(out_fd);
  ASSERT_TRUE(eventually([&] { return log_of("alpha").find("ready") != std::string::npos; }));
  const ProcessIdentity alpha = service_in(state(), "alpha").process;
  ASSERT_TRUE(process_alive(alpha));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  EXPECT_EQ(wait_exit_code(pid), 128 + SIGKILL);
  EXPECT_TRUE(eventually([&] { return !process_alive(alpha); }));
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
}

TEST_F(LauncherVdrLaunch, ProgramsThatCannotBeExecutedAreReported) {
  const fs::path broken = dir_ / "not-a-program";
  std::ofstream(broken) << "\x01\x02 neither ELF nor script\n";
  fs::permissions(broken, fs::perms::owner_all);
  const std::string file =
      // Started late, so that alpha has installed its SIGTERM trap.
      deployment(worker("alpha") + "  - name: broken\n    program: " + broken.string() +
                 "\n    start_after_s: 0.5\n");
  const Finished dut = run(file);
  EXPECT_EQ(dut.exit_code, 1) << dut.output;
  EXPECT_THAT(dut.output, HasSubstr("cannot start service broken: cannot execute " +
                                    broken.string() + ": Exec format error"));
  EXPECT_EQ(service_in(state(), "broken").status, ServiceStatus::kFailedToStart);
  EXPECT_THAT(log_of("alpha"), HasSubstr("alpha got SIGTERM"));
}

TEST_F(LauncherVdrLaunch, CommandLineErrorsExitWith2) {
  const Finished unknown = launch({"run", "--bogus", "x.yaml"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.output, HasSubstr("--bogus"));
  EXPECT_EQ(launch({}).exit_code, 2);
  EXPECT_EQ(launch({"launch"}).exit_code, 2);
  EXPECT_EQ(launch({"status"}).exit_code, 2);
  EXPECT_EQ(launch({"run", "x.yaml", "--domain", "999"}).exit_code, 2);
  EXPECT_EQ(launch({"run", "x.yaml", "--grace", "-1"}).exit_code, 2);
}

// A file names a setting with a default (${NAME:-default}); --set and the environment change it
// without editing the file, --set winning.
TEST_F(LauncherVdrLaunch, SetGivesVariablesOverTheEnvironmentAndDefaults) {
  const std::string file = deployment(
      "  - name: a\n    program: /bin/sh\n"
      "    args: [-c, 'echo \"port=$0 bind=$1 env=$VDR_TEST_PORT\"', '${VDR_TEST_PORT:-8080}',\n"
      "           '${VDR_TEST_BIND:-127.0.0.1}']\n"
      "    exit_ends_deployment: true\n",
      "settings");
  ASSERT_EQ(run(file).exit_code, 0);
  EXPECT_THAT(log_of("a"), HasSubstr("port=8080 bind=127.0.0.1 env=\n"));
  fs::remove_all(run_dir_);
  const Finished set = run(file, {"--set", "VDR_TEST_PORT=9123", "--set", "VDR_TEST_BIND=0.0.0.0"});
  ASSERT_EQ(set.exit_code, 0) << set.output;
  EXPECT_THAT(log_of("a"), HasSubstr("port=9123 bind=0.0.0.0 env=9123\n"));

  ::setenv("VDR_TEST_PORT", "9200", 1);
  fs::remove_all(run_dir_);
  ASSERT_EQ(run(file).exit_code, 0);
  EXPECT_THAT(log_of("a"), HasSubstr("port=9200 bind=127.0.0.1"));
  fs::remove_all(run_dir_);
  ASSERT_EQ(run(file, {"--set", "VDR_TEST_PORT=9300"}).exit_code, 0);
  EXPECT_THAT(log_of("a"), HasSubstr("port=9300 bind=127.0.0.1"));
  ::unsetenv("VDR_TEST_PORT");

  const Finished not_pair = run(file, {"--set", "VDR_TEST_PORT"});
  EXPECT_EQ(not_pair.exit_code, 2);
  EXPECT_THAT(not_pair.output, HasSubstr("'VDR_TEST_PORT' is not KEY=VALUE"));
  const Finished bad_name = run(file, {"--set", "9X=1"});
  EXPECT_EQ(bad_name.exit_code, 2);
  EXPECT_THAT(bad_name.output, HasSubstr("'9X' (in '9X=1') is not a variable name"));
  const Finished builtin = run(file, {"--set", "VDR_DOMAIN=3"});
  EXPECT_EQ(builtin.exit_code, 2);
  EXPECT_THAT(builtin.output, HasSubstr("'VDR_DOMAIN' is set by the launcher itself"));
}

TEST_F(LauncherVdrLaunch, HelpOnEveryCommand) {
  for (const std::string command : {"run", "start", "status", "stop"}) {
    const Finished help = launch({command, "--help"});
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_THAT(help.output, HasSubstr("Exit codes:")) << command;
  }
  EXPECT_EQ(launch({"--help"}).exit_code, 0);
}

TEST_F(LauncherVdrLaunch, DeploymentErrorsNameFileAndKey) {
  const std::string bad = deployment("  - name: a\n    progam: /bin/true\n", "bad");
  const Finished invalid = run(bad);
  EXPECT_EQ(invalid.exit_code, 4);
  EXPECT_THAT(invalid.output, HasSubstr(bad + ":4:5: services[0] (a): unknown key 'progam'"));
  EXPECT_FALSE(fs::exists(run_dir_)) << "nothing is created for an invalid deployment";

  const std::string unknown_variable =
      deployment("  - name: a\n    program: /bin/sh\n    args: [-c, '${NOT_DEFINED_ANYWHERE}']\n",
                 "variables");
  const Finished expansion = run(unknown_variable);
  EXPECT_EQ(expansion.exit_code, 4);
  EXPECT_THAT(expansion.output,
              HasSubstr(unknown_variable + ":5:16: services[0] (a).args[1]: unknown variable "
                                           "'NOT_DEFINED_ANYWHERE'"));

  const Finished no_state = launch({"status", (dir_ / "nowhere").string()});
  EXPECT_EQ(no_state.exit_code, 4);
  EXPECT_THAT(no_state.output, HasSubstr((dir_ / "nowhere" / "state.json").string()));
}

}  // namespace
}  // namespace vdr::launcher
