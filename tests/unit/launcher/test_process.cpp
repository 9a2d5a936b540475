#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include <vdr/launcher/process.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;

// Forks a child that runs `body` and exits; returns its wait status.
template <typename Body>
int status_of_child(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return status;
}

TEST(LauncherSignalName, NamesCommonAndRealTimeSignals) {
  EXPECT_EQ(signal_name(SIGSEGV), "SIGSEGV");
  EXPECT_EQ(signal_name(SIGTERM), "SIGTERM");
  EXPECT_EQ(signal_name(SIGKILL), "SIGKILL");
  EXPECT_EQ(signal_name(SIGRTMIN), "SIGRTMIN");
  EXPECT_EQ(signal_name(SIGRTMIN + 3), "SIGRTMIN+3");
  EXPECT_EQ(signal_name(1000), "signal 1000");
}

TEST(LauncherDescribeWaitStatus, ExitCodesAndSignals) {
  EXPECT_EQ(describe_wait_status(status_of_child([] { ::_exit(3); })), "exited with status 3");
  EXPECT_EQ(describe_wait_status(status_of_child([] {})), "exited with status 0");
  EXPECT_EQ(describe_wait_status(status_of_child([] { ::kill(::getpid(), SIGKILL); })),
            "killed by signal SIGKILL");
}

TEST(LauncherProcessIdentity, TellsLiveProcessesFromGoneOnes) {
  const auto self = identify_process(::getpid());
  ASSERT_TRUE(self.has_value());
  EXPECT_EQ(self->pid, ::getpid());
  EXPECT_GT(self->start_ticks, 0U);
  EXPECT_TRUE(process_alive(*self));
  // Same pid, other start time: a reused pid is not the process we knew.
  EXPECT_FALSE(process_alive(ProcessIdentity{self->pid, self->start_ticks + 1}));
  EXPECT_FALSE(identify_process(0).has_value());
  EXPECT_FALSE(identify_process(-5).has_value());
}

TEST(LauncherProcessIdentity, ZombiesCountAsGone) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  // Until it is reaped the child is a zombie; it must not look alive.
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    gone = !identify_process(pid).has_value();
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone);
  EXPECT_TRUE(fs::exists("/proc/" + std::to_string(pid)));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
}

class LauncherTailLines : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/vdr-launcher-tail-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(LauncherTailLines, ReturnsTheLastLines) {
  const fs::path file = dir_ / "log";
  {
    std::ofstream out(file);
    for (int i = 1; i <= 30; ++i) out << "line " << i << "\n";
  }
  const std::vector<std::string> dut = tail_lines(file, 20);
  ASSERT_EQ(dut.size(), 20U);
  EXPECT_EQ(dut.front(), "line 11");
  EXPECT_EQ(dut.back(), "line 30");
  EXPECT_EQ(tail_lines(file, 100).size(), 30U);
  EXPECT_TRUE(tail_lines(file, 0).empty());
}

TEST_F(LauncherTailLines, KeepsAnUnterminatedLastLineAndSurvivesHugeFiles) {
  const fs::path file = dir_ / "log";
  {
    std::ofstream out(file);
    for (int i = 0; i < 20000; ++i) out << "filler line number " << i << "\n";
    out << "last words";
  }
  const std::vector<std::string> dut = tail_lines(file, 2);
  ASSERT_EQ(dut.size(), 2U);
  EXPECT_EQ(dut[0], "filler line number 19999");
  EXPECT_EQ(dut[1], "last words");
  EXPECT_TRUE(tail_lines(dir_ / "missing", 20).empty());
}

TEST(LauncherShellQuote, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(shell_quote("--model"), "--model");
  EXPECT_EQ(shell_quote("/a/b.urdf"), "/a/b.urdf");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

TEST(LauncherSelfExecutable, IsTheRunningTestBinary) {
  const fs::path dut = self_executable();
  EXPECT_TRUE(dut.is_absolute());
  EXPECT_TRUE(fs::exists(dut));
}

class LauncherChildProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vdr-child-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  SpawnRequest sh(const std::string& script) const {
    return {"/bin/sh", {"/bin/sh", "-c", script}, {"GREETING=hello"}, dir_ / "child.log"};
  }
  fs::path dir_;
};

TEST_F(LauncherChildProcess, RunsWithItsEnvironmentAndLogAndReportsTheExit) {
  ChildProcess dut(sh("echo \"$GREETING from $$\"; echo oops >&2; exit 3"));
  const auto status = dut.wait_for(std::chrono::seconds(10));
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(*status), 3);
  EXPECT_FALSE(dut.running());
  EXPECT_EQ(dut.log(), "hello from " + std::to_string(dut.pid()) + "\noops\n");
}

TEST_F(LauncherChildProcess, StopsWithSigtermAndThenSigkill) {
  ChildProcess polite(sh("sleep 30"));
  EXPECT_TRUE(polite.running());
  EXPECT_EQ(exit_code(polite.stop(std::chrono::seconds(10))), -SIGTERM);
  // Ignores SIGTERM: the grace period ends in SIGKILL.
  ChildProcess stubborn(sh("trap '' TERM; echo ready; while :; do sleep 1; done"));
  for (int i = 0; i < 500 && stubborn.log().empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(exit_code(stubborn.stop(std::chrono::milliseconds(300))), -SIGKILL);
}

TEST_F(LauncherChildProcess, AProgramThatCannotRunIsAnError) {
  try {
    ChildProcess dut({dir_ / "missing", {"missing"}, {}, dir_ / "child.log"});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot execute " + (dir_ / "missing").string()),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ChildProcess({"/bin/sh", {"/bin/sh"}, {}, dir_ / "no" / "dir" / "log"}),
               std::runtime_error);
}

TEST(LauncherEnvironment, EntriesAreNameEqualsValue) {
  EXPECT_EQ(environment_entries({{"A", "1"}, {"B", "x=y"}}),
            (std::vector<std::string>{"A=1", "B=x=y"}));
  ::setenv("VDR_CHILD_TEST", "42", 1);
  EXPECT_EQ(current_environment().at("VDR_CHILD_TEST"), "42");
}

}  // namespace
}  // namespace vdr::launcher
