// Numeric options: NaN, infinity and absurd values are refused where CLI11's
// own checks let them through (issue found: `vdr-glove --rate nan` published
// nothing and exited 0; `--duration 1e18` overflowed the tick count).

#include <vdr/cli/checks.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace vdr {
namespace {

std::string check(const CLI::Validator& v, std::string input) { return v(input); }

TEST(CliChecks, FiniteRangeRefusesNanInfinityAndOutOfRange) {
  const CLI::Validator rate = cli::finite_range(1.0, 5000.0);
  EXPECT_EQ(check(rate, "100"), "");
  EXPECT_EQ(check(rate, "1"), "");
  EXPECT_EQ(check(rate, "5000"), "");
  EXPECT_NE(check(rate, "nan"), "");
  EXPECT_NE(check(rate, "NaN"), "");
  EXPECT_NE(check(rate, "inf"), "");
  EXPECT_NE(check(rate, "-inf"), "");
  EXPECT_NE(check(rate, "0.5"), "");
  EXPECT_NE(check(rate, "5001"), "");
  EXPECT_NE(check(rate, "fast"), "");
  EXPECT_NE(check(rate, "nan").find("not a finite number"), std::string::npos);
  // CLI11's own Range lets NaN through: the reason for these checks.
  std::string nan = "nan";
  EXPECT_EQ(CLI::Range(1.0, 5000.0)(nan), "");
}

TEST(CliChecks, FinitePositiveRefusesZeroAndHugeValues) {
  const CLI::Validator timeout = cli::finite_positive(cli::kMaxSeconds);
  EXPECT_EQ(check(timeout, "10"), "");
  EXPECT_NE(check(timeout, "0"), "");
  EXPECT_NE(check(timeout, "-1"), "");
  EXPECT_NE(check(timeout, "1e300"), "");
  EXPECT_NE(check(timeout, "nan"), "");
}

struct Result {
  int exit_code{-1};
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) {
    r.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(CliChecks, ProgramsRefuseNonFiniteAndAbsurdNumbersWithExitCode2) {
  const std::string bin = VDR_BIN_DIR;
  const std::string scenario = std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml";
  const std::string glove = bin + "/vdr-glove --source scenario --scenario " + scenario;
  const std::string model = std::string(VDR_SOURCE_DIR) + "/deploy/models/vdr_hand.urdf";
  const std::string scene = std::string(VDR_SOURCE_DIR) + "/deploy/scenes/cylinder_on_table.yaml";
  const std::vector<std::pair<std::string, std::string>> cases{
      {glove + " --rate nan", "--rate"},
      {glove + " --rate inf", "--rate"},
      {glove + " --duration 1e18", "--duration"},
      {glove + " --wait-timeout 1e300", "--wait-timeout"},
      {glove + " --linger nan", "--linger"},
      {bin + "/vdr-kinematics --model " + model + " --report-period nan", "--report-period"},
      {bin + "/vdr-grasp --scene " + scene + " --mu nan", "--mu"},
      {bin + "/vdr-grasp --scene " + scene + " --floor-z -inf", "--floor-z"},
      {bin + "/vdr-launch run " + std::string(VDR_SOURCE_DIR) +
           "/deploy/deployments/pipeline.yaml --grace nan",
       "--grace"},
  };
  for (const auto& [command, option] : cases) {
    const Result r = run(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << command << "\n" << r.output;
  }
}

}  // namespace
}  // namespace vdr
