// The process-wide acknowledgement budget at exit (vdr/dds/shutdown.hpp):
// its configuration, and that every wait shares one deadline.

#include <vdr/dds/dds.hpp>
#include <vdr/dds/shutdown.hpp>

#include <gtest/gtest.h>

#include <stdlib.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

namespace vdr::dds {
namespace {

using namespace std::chrono_literals;

struct BudgetEnv {
  explicit BudgetEnv(const char* value) { setenv("VDR_EXIT_ACK_BUDGET_S", value, 1); }
  ~BudgetEnv() { unsetenv("VDR_EXIT_ACK_BUDGET_S"); }
};

TEST(DdsExitBudget, DefaultIsBelowTheLaunchersGrace) {
  unsetenv("VDR_EXIT_ACK_BUDGET_S");
  EXPECT_EQ(exit_ack_budget(), kDefaultExitAckBudget);
  EXPECT_LT(kDefaultExitAckBudget, 5s);  // vdr-launch --grace default
}

TEST(DdsExitBudget, EnvironmentSetsIt) {
  BudgetEnv env("0.75");
  EXPECT_EQ(exit_ack_budget(), 750ms);
}

TEST(DdsExitBudget, BadValuesAreNamed) {
  for (const char* bad : {"abc", "-1", "61", "1s", "nan"}) {
    BudgetEnv env(bad);
    try {
      exit_ack_budget();
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("VDR_EXIT_ACK_BUDGET_S"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(DdsExitBudget, ParticipantRefusesABadBudgetAtStart) {
  BudgetEnv env("forever");
  ParticipantConfig config;
  config.domain_id = VDR_TEST_DOMAIN;
  try {
    Participant p(config);
    ADD_FAILURE() << "participant created with a bad budget";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("VDR_EXIT_ACK_BUDGET_S"), std::string::npos) << e.what();
  }
}

// One deadline from the shutdown request: what is left only shrinks, and is
// zero once the budget has passed, however many waits come after.
TEST(DdsExitBudget, OneDeadlineFromTheShutdownRequest) {
  BudgetEnv env("0.2");
  request_shutdown();
  const auto first = exit_ack_budget_left();
  EXPECT_LE(first, 200ms);
  std::this_thread::sleep_for(250ms);
  EXPECT_EQ(exit_ack_budget_left(), 0ms);
  EXPECT_EQ(exit_ack_budget_left(), 0ms);
}

}  // namespace
}  // namespace vdr::dds
