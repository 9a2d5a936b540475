// The chaos sweep without processes: the kill schedule from a seed, the
// window, the GraspEvent sequence check, and what a chaos run writes
// (progress line, runs.csv, summary.csv, kills.csv).

#include <vdr/experiment/chaos.hpp>
#include <vdr/experiment/metrics.hpp>
#include <vdr/experiment/sweep.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace vdr::experiment {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kServices{"grasp", "force", "collision", "kinematics"};

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// Column `key` of data line `row` (1-based) of a CSV file.
std::string column(const std::vector<std::string>& lines, std::size_t row, const std::string& key) {
  const auto header = fields(lines.at(0));
  const auto values = fields(lines.at(row));
  EXPECT_EQ(header.size(), values.size()) << lines.at(row);
  for (std::size_t i = 0; i < header.size() && i < values.size(); ++i) {
    if (header[i] == key) return values[i];
  }
  ADD_FAILURE() << "no column " << key;
  return {};
}

TEST(ExperimentChaos, TheSameSeedGivesTheSameScheduleOnEveryPlatform) {
  // The schedule of run 1 of a default chaos sweep (seed 1) in direct at no
  // delay (window 5.2 s): its own generator, so these numbers hold anywhere.
  const auto plan = plan_kills(2, kServices, 5.2, kChaosMinGapS, 1);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_NEAR(plan[0].at_s, 2.379558616, 1e-9);
  EXPECT_EQ(plan[0].service, "kinematics");
  EXPECT_NEAR(plan[1].at_s, 4.132283381, 1e-9);
  EXPECT_EQ(plan[1].service, "force");

  const auto again = plan_kills(2, kServices, 5.2, kChaosMinGapS, 1);
  const auto other = plan_kills(2, kServices, 5.2, kChaosMinGapS, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(again[i].at_s, plan[i].at_s);
    EXPECT_EQ(again[i].service, plan[i].service);
  }
  EXPECT_NE(other[0].at_s, plan[0].at_s);
}

TEST(ExperimentChaos, KillsFallInTheWindowSpacedAndSpreadOverTheServices) {
  std::map<std::string, int> hits;
  int early = 0;
  constexpr int kSeeds = 2000;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const auto plan = plan_kills(3, kServices, 5.2, 1.0, seed);
    ASSERT_EQ(plan.size(), 3u);
    for (std::size_t i = 0; i < plan.size(); ++i) {
      EXPECT_GE(plan[i].at_s, 0.0);
      EXPECT_LT(plan[i].at_s, 5.2);
      if (i > 0) {
        EXPECT_GE(plan[i].at_s - plan[i - 1].at_s, 1.0 - 1e-12) << "seed " << seed;
      }
      ++hits[plan[i].service];
    }
    early += plan[0].at_s < 1.0 ? 1 : 0;
  }
  ASSERT_EQ(hits.size(), kServices.size());
  for (const auto& [service, n] : hits) {
    EXPECT_NEAR(n / (3.0 * kSeeds), 0.25, 0.03) << service;
  }
  // The first kill is uniform's least of three over 3.2 s: below 1 s with
  // probability 1 - (2.2/3.2)^3 = 0.675.
  EXPECT_NEAR(early / static_cast<double>(kSeeds), 0.675, 0.04);
}

TEST(ExperimentChaos, AWindowTooShortForTheGapsSharesItOut) {
  const auto plan = plan_kills(5, {"force"}, 2.0, 1.0, 9);
  ASSERT_EQ(plan.size(), 5u);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_LT(plan[i].at_s, 2.0);
    EXPECT_EQ(plan[i].service, "force");
    if (i > 0) {
      EXPECT_GE(plan[i].at_s - plan[i - 1].at_s, 0.4 - 1e-12);
    }
  }
  EXPECT_TRUE(plan_kills(0, {}, 5.0, 1.0, 1).empty());
  EXPECT_THROW(plan_kills(-1, kServices, 5.0, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(plan_kills(1, {}, 5.0, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(plan_kills(1, kServices, std::nan(""), 1.0, 1), std::invalid_argument);
  EXPECT_THROW(plan_kills(1, kServices, 5.0, -1.0, 1), std::invalid_argument);
}

TEST(ExperimentChaos, ParsesASeedAndRefusesAnythingElse) {
  EXPECT_EQ(parse_seed("0", "--chaos-seed"), 0u);
  EXPECT_EQ(parse_seed("18446744073709551615", "--chaos-seed"), 18446744073709551615ULL);
  const auto message = [](const std::string& text) {
    try {
      parse_seed(text, "--chaos-seed");
    } catch (const OptionError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << text << " accepted";
    return std::string();
  };
  EXPECT_EQ(message("-3"), "--chaos-seed '-3': not a non-negative integer");
  EXPECT_EQ(message("+3"), "--chaos-seed '+3': not a non-negative integer");
  EXPECT_EQ(message("x"), "--chaos-seed 'x': not a non-negative integer");
  EXPECT_EQ(message("1.5"), "--chaos-seed '1.5': not a non-negative integer");
  EXPECT_EQ(message(""), "--chaos-seed '': not a non-negative integer");
  EXPECT_EQ(message("18446744073709551616"),
            "--chaos-seed '18446744073709551616': beyond 18446744073709551615");
}

TEST(ExperimentChaos, WindowOpeningSeedsAndTheWindowsLength) {
  EXPECT_EQ(chaos_from_string("attach"), ChaosFrom::kAttach);
  EXPECT_EQ(chaos_from_string("contact"), ChaosFrom::kContact);
  EXPECT_EQ(chaos_from_string("Attach"), std::nullopt);
  EXPECT_EQ(chaos_seed(0, 3), 3u);
  EXPECT_EQ(chaos_seed(100, 3), 103u);
  const auto op = glove::OperatorConfig::from_yaml_file(std::string(VDR_SOURCE_DIR) +
                                                        "/deploy/glove/operator_cylinder.yaml");
  // reaction 0.2 + lift 1 + carry 3 + place 1 s, plus the perception's round trip.
  EXPECT_NEAR(chaos_window_s(op, 0.0), 5.2, 1e-12);
  EXPECT_NEAR(chaos_window_s(op, 1.0), 6.2, 1e-12);
}

std::vector<EventRecord> numbered(const std::vector<std::uint64_t>& numbers) {
  std::vector<EventRecord> out;
  for (const auto n : numbers) out.push_back({n, 0, EventKind::kSegmentChanged, n});
  return out;
}

TEST(ExperimentChaos, TheEventSequenceCheckFindsGapsAndDuplicates) {
  const EventSequence ok = check_event_sequence(numbered({1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.events, 8u);
  EXPECT_EQ(ok.last, 8u);
  EXPECT_EQ(ok.describe(), "1..8 ok");
  // Arrival order does not matter.
  EXPECT_TRUE(check_event_sequence(numbered({2, 1, 4, 3})).ok());

  const EventSequence gap = check_event_sequence(numbered({1, 2, 4, 5}));
  EXPECT_FALSE(gap.ok());
  EXPECT_EQ(gap.missing, 1u);
  EXPECT_EQ(gap.duplicates, 0u);
  EXPECT_EQ(gap.describe(), "1..5: 1 missing");
  // A restart that numbers from 1 again.
  const EventSequence again = check_event_sequence(numbered({1, 2, 3, 4, 1, 2, 3, 5}));
  EXPECT_EQ(again.missing, 0u);
  EXPECT_EQ(again.duplicates, 3u);
  EXPECT_EQ(again.describe(), "1..5: 3 duplicates");
  const EventSequence late = check_event_sequence(numbered({3, 4}));
  EXPECT_EQ(late.missing, 2u);
  const EventSequence zero = check_event_sequence(numbered({0, 1}));
  EXPECT_EQ(zero.unnumbered, 1u);
  EXPECT_EQ(zero.describe(), "1..1: 1 numbered 0");
  EXPECT_EQ(check_event_sequence({}).describe(), "none");
  EXPECT_TRUE(check_event_sequence({}).ok());

  // compute_metrics carries it.
  RunRecording r;
  r.events = numbered({1, 3});
  r.objects.push_back({});
  RunTask task;
  task.target_force_n = 15.0;
  EXPECT_EQ(compute_metrics(r, task).event_sequence.missing, 1u);
}

RunResult chaos_result() {
  RunResult r;
  r.run.index = 1;
  r.run.topology = "direct";
  r.run.repeat = 1;
  r.ended = true;
  r.launcher_exit = 0;
  r.operator_outcome = "completed";
  r.wall_s = 17.2;
  r.stop_closure = r.feedback_delay_s = r.uplink_latency_s = r.time_to_lift_s = std::nan("");
  r.metrics.force_overshoot_n = 12.6;
  r.metrics.success = true;
  r.metrics.event_sequence = check_event_sequence(numbered({1, 2, 3, 4, 5, 6, 7, 8}));
  r.planned_kills = 3;
  r.chaos_seed = 1;
  r.kills = {{2.3795, 2.3817, "kinematics", 8040, true, ""},
             {4.1322, 4.1341, "force", 8038, true, ""},
             {4.9, 6.9, "grasp", 0, false, "grasp was restarting for 2 s"}};
  r.restarts = 2;
  r.restarts_by_service = "force=1;kinematics=1";
  return r;
}

TEST(ExperimentChaos, AChaosRunShowsItsKillsRestartsAndEvents) {
  RunResult r = chaos_result();
  EXPECT_EQ(progress_line(r, 1),
            "[1/1] direct delay=0 s repeat 1: success, overshoot 12.6 N, 17.2 s, kills 2/3 "
            "(kinematics at 2.38 s, force at 4.13 s), restarts 2, events 1..8 ok");
  EXPECT_EQ(describe_kills(r.kills), "kinematics@2.38s(pid 8040);force@4.13s(pid 8038)");
  // Without chaos the line is as before, unless the events are out of order.
  RunResult plain = r;
  plain.planned_kills = 0;
  plain.kills.clear();
  EXPECT_EQ(progress_line(plain, 1),
            "[1/1] direct delay=0 s repeat 1: success, overshoot 12.6 N, 17.2 s");
  plain.metrics.event_sequence = check_event_sequence(numbered({1, 2, 2}));
  EXPECT_EQ(progress_line(plain, 1),
            "[1/1] direct delay=0 s repeat 1: success, overshoot 12.6 N, 17.2 s, events 1..2: 1 "
            "duplicate");
}

TEST(ExperimentChaos, RunsSummaryAndKillsFilesCarryTheChaosColumns) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vdr_experiment_chaos_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunResult broken = chaos_result();
  broken.run.index = 2;
  broken.metrics.event_sequence = check_event_sequence(numbered({1, 2, 4}));
  broken.restarts = 1;
  broken.restarts_by_service = "force=1";
  write_runs_csv(dir / "runs.csv", {chaos_result(), broken});
  const auto runs = lines_of(dir / "runs.csv");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(column(runs, 1, "chaos_seed"), "1");
  EXPECT_EQ(column(runs, 1, "kills_planned"), "3");
  EXPECT_EQ(column(runs, 1, "kills"), "2");
  EXPECT_EQ(column(runs, 1, "restarts"), "2");
  EXPECT_EQ(column(runs, 1, "restarts_by_service"), "force=1;kinematics=1");
  EXPECT_EQ(column(runs, 1, "kill_list"), "kinematics@2.38s(pid 8040);force@4.13s(pid 8038)");
  EXPECT_EQ(column(runs, 1, "grasp_events"), "8");
  EXPECT_EQ(column(runs, 1, "event_last"), "8");
  EXPECT_EQ(column(runs, 1, "event_sequence_ok"), "1");
  EXPECT_EQ(column(runs, 2, "event_missing"), "1");
  EXPECT_EQ(column(runs, 2, "event_sequence_ok"), "0");

  write_summary_csv(dir / "summary.csv", summarize({chaos_result(), broken}));
  const auto summary = lines_of(dir / "summary.csv");
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(column(summary, 1, "kills"), "4");
  EXPECT_EQ(column(summary, 1, "restarts"), "3");
  EXPECT_EQ(column(summary, 1, "event_sequence_faults"), "1");

  write_kills_csv(dir / "kills.csv", chaos_result().kills);
  const auto kills = lines_of(dir / "kills.csv");
  ASSERT_EQ(kills.size(), 4u);
  EXPECT_EQ(kills[0], "kill,planned_s,at_s,service,pid,done,note");
  EXPECT_EQ(kills[1], "1,2.3795,2.3817,kinematics,8040,1,");
  EXPECT_EQ(kills[3], "3,4.9,6.9,grasp,0,0,grasp was restarting for 2 s");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vdr::experiment
