// The sweep without processes: options, the plan of runs and their links,
// the glove's summary line, progress lines, the summary, the files, the plots.

#include <vdr/experiment/sweep.hpp>
#include <vdr/link/link.hpp>

#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vdr::experiment {
namespace {

namespace fs = std::filesystem;
const double kNaN = std::nan("");

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OptionError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an OptionError";
  return {};
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(ExperimentSweep, ParsesDelaysAndRefusesNonsense) {
  EXPECT_EQ(parse_delays("0,0.1,0.27,0.5,1.28,3.5", "--delays"),
            (std::vector<double>{0, 0.1, 0.27, 0.5, 1.28, 3.5}));
  EXPECT_EQ(parse_delays("2", "--delays"), (std::vector<double>{2}));
  EXPECT_EQ(message_of([] { parse_delays("0,abc", "--delays"); }),
            "--delays '0,abc': 'abc' is not a number of seconds");
  EXPECT_EQ(message_of([] { parse_delays("0.1s", "--delays"); }),
            "--delays '0.1s': '0.1s' is not a number of seconds");
  EXPECT_EQ(message_of([] { parse_delays("-1", "--delays"); }),
            "--delays '-1': delay -1 s outside [0, 10] s");
  EXPECT_EQ(message_of([] { parse_delays("11", "--delays"); }),
            "--delays '11': delay 11 s outside [0, 10] s");
  EXPECT_EQ(message_of([] { parse_delays("nan", "--delays"); }),
            "--delays 'nan': delay nan s outside [0, 10] s");
  EXPECT_EQ(message_of([] { parse_delays("0.5,0.50", "--delays"); }),
            "--delays '0.5,0.50': delay 0.50 s listed twice");
  EXPECT_EQ(message_of([] { parse_delays("0,,1", "--delays"); }),
            "--delays '0,,1': item 2 is empty");
  EXPECT_EQ(message_of([] { parse_delays("0,", "--delays"); }), "--delays '0,': item 2 is empty");
  EXPECT_EQ(message_of([] { parse_delays("", "--delays"); }), "--delays: empty list");
}

TEST(ExperimentSweep, ParsesNames) {
  EXPECT_EQ(parse_names("direct,local", "--topologies"),
            (std::vector<std::string>{"direct", "local"}));
  EXPECT_EQ(message_of([] { parse_names("direct,direct", "--topologies"); }),
            "--topologies 'direct,direct': 'direct' listed twice");
  EXPECT_EQ(message_of([] { parse_names("direct, local", "--topologies"); }),
            "--topologies 'direct, local': ' local' contains a blank");
}

TEST(ExperimentSweep, JitterIsFivePercentCappedAndNeverAboveTheDelay) {
  EXPECT_DOUBLE_EQ(jitter_for(0.0, std::nullopt), 0.0);
  EXPECT_DOUBLE_EQ(jitter_for(0.1, std::nullopt), 0.005);
  EXPECT_DOUBLE_EQ(jitter_for(0.27, std::nullopt), 0.0135);
  EXPECT_DOUBLE_EQ(jitter_for(0.5, std::nullopt), 0.02);
  EXPECT_DOUBLE_EQ(jitter_for(3.5, std::nullopt), 0.02);
  EXPECT_DOUBLE_EQ(jitter_for(0.5, 0.05), 0.05);
  EXPECT_DOUBLE_EQ(jitter_for(0.01, 0.05), 0.01);
  EXPECT_DOUBLE_EQ(jitter_for(0.0, 0.05), 0.0);
}

TEST(ExperimentSweep, PlansRepeatsThenDelaysThenTopologies) {
  const auto runs = plan_runs({"direct", "local"}, {0.0, 0.5, 1.28}, 2, std::nullopt, 0.01, 201);
  ASSERT_EQ(runs.size(), 12U);
  EXPECT_EQ(runs[0].topology, "direct");
  EXPECT_EQ(runs[1].topology, "local");
  EXPECT_EQ(runs[1].delay_s, 0.0);
  EXPECT_EQ(runs[2].delay_s, 0.5);
  EXPECT_EQ(runs[5].repeat, 1);
  EXPECT_EQ(runs[6].repeat, 2);
  EXPECT_EQ(runs[6].delay_s, 0.0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, static_cast<int>(i) + 1);
    EXPECT_EQ(runs[i].seed, i + 1);
    EXPECT_EQ(runs[i].domain, 201 + static_cast<int>(i % 10));
    EXPECT_DOUBLE_EQ(runs[i].loss, 0.01);
    // Every link string is one the DDS layer accepts, with the same values.
    const link::LinkConfig link = link::parse_link_config(link_string(runs[i]));
    EXPECT_DOUBLE_EQ(link.one_way_delay_s, runs[i].delay_s);
    EXPECT_DOUBLE_EQ(link.jitter_s, runs[i].jitter_s);
    EXPECT_DOUBLE_EQ(link.loss, 0.01);
    EXPECT_EQ(link.seed, runs[i].seed);
  }
  EXPECT_EQ(runs[11].domain, 202);
  EXPECT_EQ(runs[11].name, "local_d1.28_r2");
  EXPECT_EQ(link_string(runs[3]), "custom:delay=0.5,jitter=0.02,loss=0.01,seed=4");
  // A topology given as a path is named by its file.
  EXPECT_EQ(plan_runs({"/x/my_topology.yaml"}, {0.1}, 1, 0.0, 0.0, 0)[0].name,
            "my_topology_d0.1_r1");
}

TEST(ExperimentSweep, ReadsTheGloveSummary) {
  const std::string log =
      "[vdr-glove] operator t=0.000 s: reach (start)\n"
      "[vdr-glove] summary: published=1859 skipped_ticks=2 without_sample=0 rejected=0 (none) "
      "operator=completed stop_closure=1.03777 feedback_delay_p50_s=1.01588 lift_s=9.873 "
      "start_stamp_ns=1800000000123456789\n";
  const auto s = parse_glove_summary(log);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->published, 1859U);
  EXPECT_EQ(s->skipped_ticks, 2U);
  EXPECT_EQ(s->outcome, "completed");
  EXPECT_DOUBLE_EQ(s->stop_closure, 1.03777);
  EXPECT_DOUBLE_EQ(s->feedback_delay_s, 1.01588);
  EXPECT_DOUBLE_EQ(s->lift_s, 9.873);
  EXPECT_EQ(s->start_stamp_ns, 1800000000123456789LL);
  const auto gave_up = parse_glove_summary(
      "summary: published=10 skipped_ticks=0 without_sample=0 rejected=0 (none) "
      "operator=gave_up stop_closure=1.2 feedback_delay_p50_s=nan lift_s=nan start_stamp_ns=5\n");
  ASSERT_TRUE(gave_up.has_value());
  EXPECT_EQ(gave_up->outcome, "gave_up");
  EXPECT_TRUE(std::isnan(gave_up->lift_s));
  EXPECT_TRUE(std::isnan(gave_up->feedback_delay_s));
  // A scenario glove has no operator fields; a log without a summary has nothing.
  EXPECT_FALSE(
      parse_glove_summary("summary: published=10 skipped_ticks=0 without_sample=0 "
                          "rejected=0 (none)\n"));
  EXPECT_FALSE(parse_glove_summary(""));
}

RunResult result(const std::string& topology, double delay_s, int repeat, double overshoot_n,
                 bool success) {
  RunResult r;
  r.run.index = repeat;
  r.run.topology = topology;
  r.run.delay_s = delay_s;
  r.run.repeat = repeat;
  r.ended = true;
  r.launcher_exit = 0;
  r.operator_outcome = "completed";
  r.wall_s = 12.34;
  r.stop_closure = r.feedback_delay_s = r.uplink_latency_s = r.time_to_lift_s = kNaN;
  r.metrics.force_overshoot_n = overshoot_n;
  r.metrics.peak_force_n = overshoot_n + 15.0;
  r.metrics.time_to_stable_s = kNaN;
  r.metrics.success = success;
  r.metrics.failure = success ? "" : "attached 2 times (expected once)";
  r.metrics.attach_count = success ? 1 : 2;
  return r;
}

TEST(ExperimentSweep, ProgressLines) {
  RunResult r = result("direct", 0.27, 2, 1.4, true);
  r.run.index = 3;
  r.wall_s = 12.34;
  EXPECT_EQ(progress_line(r, 36),
            "[3/36] direct delay=0.27 s repeat 2: success, overshoot 1.4 N, 12.3 s");
  r.metrics = RunMetrics{};
  r.metrics.force_overshoot_n = kNaN;
  r.metrics.failure = "no ObjectState recorded";
  r.ended = false;
  r.timed_out = true;
  r.note = "no writer of vdr/ContactSet";
  EXPECT_EQ(progress_line(r, 36),
            "[3/36] direct delay=0.27 s repeat 2: timed out, overshoot -, 12.3 s (no ObjectState "
            "recorded) [no writer of vdr/ContactSet]");
}

std::vector<RunResult> four_results() {
  return {result("direct", 0.0, 1, 8.0, true), result("local", 0.0, 1, 9.0, true),
          result("direct", 0.5, 1, 30.0, true), result("direct", 0.5, 2, 40.0, false),
          result("local", 0.5, 1, 8.5, true)};
}

std::size_t metric_index(const std::string& key) {
  for (std::size_t i = 0; i < metric_specs().size(); ++i) {
    if (metric_specs()[i].key == key) return i;
  }
  ADD_FAILURE() << key;
  return 0;
}

TEST(ExperimentSweep, SummarisesPerTopologyAndDelay) {
  const auto rows = summarize(four_results());
  ASSERT_EQ(rows.size(), 4U);
  EXPECT_EQ(rows[0].topology, "direct");
  EXPECT_EQ(rows[0].delay_s, 0.0);
  EXPECT_EQ(rows[1].topology, "direct");
  EXPECT_EQ(rows[1].delay_s, 0.5);
  EXPECT_EQ(rows[1].runs, 2);
  EXPECT_EQ(rows[1].successes, 1);
  const Stats& overshoot = rows[1].metrics[metric_index("force_overshoot_n")];
  EXPECT_EQ(overshoot.count, 2u);
  EXPECT_DOUBLE_EQ(overshoot.mean, 35.0);
  EXPECT_DOUBLE_EQ(overshoot.min, 30.0);
  EXPECT_DOUBLE_EQ(overshoot.max, 40.0);
  EXPECT_EQ(rows[1].metrics[metric_index("time_to_stable_s")].count, 0u);
  EXPECT_EQ(rows[3].topology, "local");
  EXPECT_DOUBLE_EQ(rows[3].metrics[metric_index("force_overshoot_n")].mean, 8.5);
}

TEST(ExperimentSweep, WritesRunsSummaryTraceAndPlots) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vdr_experiment_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto results = four_results();
  write_runs_csv(dir / "runs.csv", results);
  const auto runs = lines(read(dir / "runs.csv"));
  ASSERT_EQ(runs.size(), 1 + results.size());
  EXPECT_EQ(runs[0].rfind("run,topology,delay_s,repeat,", 0), 0U) << runs[0];
  EXPECT_NE(runs[0].find(",force_overshoot_n,"), std::string::npos);
  EXPECT_EQ(runs[1].rfind("1,direct,0,1,", 0), 0U) << runs[1];
  // No value is an empty field, text with a comma is quoted.
  EXPECT_NE(runs[1].find(",,"), std::string::npos);

  write_summary_csv(dir / "summary.csv", summarize(results));
  const auto summary = lines(read(dir / "summary.csv"));
  ASSERT_EQ(summary.size(), 5U);
  EXPECT_EQ(summary[0].rfind("topology,delay_s,runs,ended,successes,success_rate,"
                             "force_overshoot_n_mean,force_overshoot_n_min,force_overshoot_n_max",
                             0),
            0U);
  EXPECT_EQ(summary[2].rfind("direct,0.5,2,2,1,0.5,35,30,40,", 0), 0U) << summary[2];

  const auto files = write_plots(dir, summarize(results));
  EXPECT_EQ(files.size(), 1 + metric_specs().size());
  const std::string svg = read(dir / "force_overshoot_n.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find(">direct</text>"), std::string::npos);
  EXPECT_NE(svg.find(">local</text>"), std::string::npos);
  EXPECT_NE(read(dir / "success_rate.svg").find("Grasp success rate"), std::string::npos);

  RunRecording rec;
  rec.forces = {{2, 1'000'000'000, 1.5}, {1, 990'000'000, 0.0}};
  rec.contacts = {{1, 990'000'000, {}}, {2, 1'000'000'000, {{"thumb_tip", 0.5e-3}}}};
  rec.events = {{2, 1'000'000'000, EventKind::kAttached}};
  write_trace_csv(dir / "trace.csv", rec);
  EXPECT_EQ(read(dir / "trace.csv"),
            "sequence,time_s,fingertip_force_n,thumb_tip_depth_mm,events\n"
            "1,0,0,0,\n"
            "2,0.01,1.5,0.5,attached\n");
  EXPECT_THROW(write_runs_csv(dir / "no" / "such" / "runs.csv", results), std::runtime_error);
  fs::remove_all(dir);
}

// Appends results until a write fails; returns the error ("" if none).
std::string append_until_error(RunsCsvWriter& dut, int count) {
  const auto results = four_results();
  try {
    for (int i = 0; i < count; ++i)
      dut.append(results[static_cast<std::size_t>(i) % results.size()]);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

// The text write_runs_csv gives for `rows` of append_until_error's results.
std::string expected_text(std::size_t rows, const fs::path& dir) {
  const auto results = four_results();
  std::vector<RunResult> first;
  for (std::size_t i = 0; i < rows; ++i) first.push_back(results[i % results.size()]);
  write_runs_csv(dir / "expected.csv", first);
  return read(dir / "expected.csv");
}

// A full disk used to leave runs.csv empty: the whole table was rewritten
// after each run. A file that cannot grow (RLIMIT_FSIZE, in a child) keeps
// its header and every complete row; the row that did not fit is cut off.
TEST(ExperimentRunsCsv, AFileThatCannotGrowKeepsTheRowsWrittenBefore) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vdr_experiment_fsize";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string full = expected_text(4, dir);
  const std::string two_rows = expected_text(2, dir);
  const fs::path path = dir / "runs.csv";
  const fs::path message_path = dir / "message.txt";
  // Room for the header, two rows and half of the third.
  const rlim_t limit = two_rows.size() + (expected_text(3, dir).size() - two_rows.size()) / 2;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead
    const rlimit r{limit, limit};
    if (setrlimit(RLIMIT_FSIZE, &r) != 0) _exit(3);
    std::string message;
    try {
      RunsCsvWriter dut(path);
      message = append_until_error(dut, 4);
    } catch (const std::exception& e) {
      message = std::string("opening: ") + e.what();
    }
    std::ofstream(message_path) << message;
    _exit(message.empty() ? 1 : 0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_EQ(read(message_path),
            "error writing '" + path.string() + "': File too large (kept its first 2 rows)");
  EXPECT_EQ(read(path), two_rows);
  EXPECT_LT(two_rows.size(), full.size());
  fs::remove_all(dir);
}

// The same on a full file system: a 64 KiB tmpfs (mounting needs root).
TEST(ExperimentRunsCsv, AFullDiskKeepsTheRowsWrittenBefore) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vdr_experiment_tmpfs";
  fs::create_directories(dir);
  if (mount("tmpfs", dir.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=64k") != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(dir);
    GTEST_SKIP() << "cannot mount a tmpfs on " << dir << " (" << why
                 << "): run as root to test a full disk";
  }
  std::string message;
  std::size_t rows = 0;
  {
    RunsCsvWriter dut(dir / "runs.csv");
    message = append_until_error(dut, 100000);
    rows = dut.rows();
  }
  const std::string written = read(dir / "runs.csv");
  umount(dir.c_str());
  EXPECT_EQ(message, "error writing '" + (dir / "runs.csv").string() +
                         "': No space left on device (kept its first " + std::to_string(rows) +
                         " rows)");
  EXPECT_GT(rows, 10U);
  const fs::path elsewhere = fs::path(::testing::TempDir()) / "vdr_experiment_tmpfs_expected";
  fs::create_directories(elsewhere);
  EXPECT_EQ(written, expected_text(rows, elsewhere));
  fs::remove_all(elsewhere);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vdr::experiment
