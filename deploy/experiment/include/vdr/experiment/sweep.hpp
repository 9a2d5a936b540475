#pragma once
// The sweep of the space-link experiment without the processes: its options,
// the list of runs, the link of each run, the per-run results, their summary
// per topology and delay, the CSV files and the figures. vdr-experiment runs
// the deployments; everything it decides or writes is here, so that it can be
// tested without DDS.

#include <vdr/experiment/metrics.hpp>
#include <vdr/stats/stats.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::experiment {

// A bad command-line value; what() names the option and the item.
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Longest one-way delay a run may ask for, s (ETS-VII's 3.5 s with room to spare).
inline constexpr double kMaxDelayS = 10.0;

// "0,0.1,0.27": one-way delays in s, in the order given. Each finite, in
// [0, kMaxDelayS], none twice. Throws OptionError naming `option` and the item.
std::vector<double> parse_delays(const std::string& text, const std::string& option);
// "ve-in-space,local": non-empty items without blanks, none twice.
std::vector<std::string> parse_names(const std::string& text, const std::string& option);

// The link's jitter for a delay: `jitter_s` if given, else 5 % of the delay
// capped at 20 ms; never more than the delay (a link cannot jitter more).
double jitter_for(double delay_s, std::optional<double> jitter_s);

struct PlannedRun {
  int index{0};  // 1-based, in run order
  std::string topology;
  double delay_s{0.0};  // one way
  int repeat{0};        // 1-based
  double jitter_s{0.0};
  double loss{0.0};
  std::uint64_t seed{0};  // of the link's draws: the run's index
  int domain{0};          // DDS domain
  std::string name;       // "<topology>_d<delay>_r<repeat>": names its folder
};

// The VDR_LINK value of a run: "custom:delay=...,jitter=...,loss=...,seed=...".
std::string link_string(const PlannedRun& run);

// Every run: repeats outermost, then delays, then topologies, so that an
// interrupted sweep has covered every delay and topology once before it
// repeats any. Domains cycle through domain_base .. domain_base + 9.
std::vector<PlannedRun> plan_runs(const std::vector<std::string>& topologies,
                                  const std::vector<double>& delays_s, int repeats,
                                  std::optional<double> jitter_s, double loss, int domain_base);

// The glove's summary line (services/glove): what the operator model reports.
struct GloveSummary {
  std::uint64_t published{0};
  std::uint64_t skipped_ticks{0};
  std::string outcome;  // completed, gave_up, running
  double stop_closure{0.0};
  double feedback_delay_s{0.0};    // median arrival - command time of the feedback
  double lift_s{0.0};              // source time at which the lift began; NaN: never
  std::int64_t start_stamp_ns{0};  // system clock at source time 0, ns
};
// The last "summary: published=..." line of a glove log with operator fields;
// nullopt if there is none.
std::optional<GloveSummary> parse_glove_summary(const std::string& log_text);

// One kill of a chaos run (docs/experiments.md, "Chaos"), as it happened.
struct KillRecord {
  double planned_s{0.0};  // after the chaos window opened (the attach or the first contact)
  double at_s{0.0};  // when it was sent (or given up), after the window opened; NaN: never tried
  std::string service;
  int pid{0};        // the process that got SIGKILL; 0 when none did
  bool done{false};  // SIGKILL was delivered
  std::string note;  // why not, when not done
};

// "force@1.23s(pid 4711);grasp@3.40s(pid 4720)": the kills done.
std::string describe_kills(const std::vector<KillRecord>& kills);

struct RunResult {
  PlannedRun run;
  // The deployment ended by itself: the launcher exited 0 (the glove, its
  // exit_ends_deployment service, finished and everything stopped cleanly).
  bool ended{false};
  int launcher_exit{-1};  // -1: it had to be killed
  bool timed_out{false};
  std::string operator_outcome;  // from the glove's summary; "unknown" without one
  double stop_closure{0.0};      // closure at which the operator stopped closing
  double feedback_delay_s{0.0};  // as the operator perceived it (median)
  // First fingertip contact (on the remote side) -> the operator begins the
  // lift, having perceived the attach, s: the grasp as the operator lives it.
  double time_to_lift_s{0.0};
  double uplink_latency_s{0.0};  // median HandCommand latency in the space segment
  double wall_s{0.0};            // the whole run, s
  std::size_t force_samples{0};
  std::size_t contact_samples{0};
  RunMetrics metrics;
  std::string note;  // what went wrong besides the metrics, if anything
  // Chaos: kills asked for (0: none), the schedule's seed, what each did.
  int planned_kills{0};
  std::uint64_t chaos_seed{0};
  std::vector<KillRecord> kills;
  int kills_done() const;
  // Restarts the launcher performed in the run, all services (its final
  // state.json); -1 when that could not be read.
  int restarts{-1};
  std::string restarts_by_service;  // "force=1;grasp=1": the services restarted
};

// "[3/36] ve-in-space delay=0.27 s repeat 2: success, overshoot 1.4 N, 12.3 s"; with
// chaos also ", kills 2/2 (force@1.23s, grasp@3.40s), restarts 2, events 1..8 ok".
std::string progress_line(const RunResult& result, int total_runs);

// A figure of a run, as plotted and summarised. NaN: no value.
struct MetricSpec {
  std::string key;         // CSV column stem, file name of its plot
  std::string title;       // of its plot
  std::string axis_label;  // its plot's y axis, with the unit
  std::function<double(const RunResult&)> value;
};
// The figures of runs.csv and summary.csv, in column order.
const std::vector<MetricSpec>& metric_specs();

// Over the runs with a value (NaNs are left out).
using Stats = stats::Summary;

struct SummaryRow {
  std::string topology;
  double delay_s{0.0};
  int runs{0};
  int ended{0};
  int successes{0};
  std::vector<Stats> metrics;    // per metric_specs()
  int kills{0};                  // done, over the runs
  int restarts{0};               // over the runs whose launcher state was read
  int event_sequence_faults{0};  // runs whose GraspEvents had a gap or a duplicate
};
// One row per topology and delay, topologies and delays in first-seen order.
std::vector<SummaryRow> summarize(const std::vector<RunResult>& results);

// Writers; throw std::runtime_error naming the file when it cannot be written.
// The time series of one run, one row per glove sample seen (by sequence):
// time from the first sample, fingertip force, the overlap of each fingertip
// (the columns: every fingertip that touched), the grasp events.
void write_trace_csv(const std::filesystem::path& path, const RunRecording& recording);
void write_runs_csv(const std::filesystem::path& path, const std::vector<RunResult>& results);
// A chaos run's kills, one row each: planned and actual time after the first
// contact, service, pid, whether SIGKILL was sent and why not.
void write_kills_csv(const std::filesystem::path& path, const std::vector<KillRecord>& kills);

// runs.csv as a sweep goes: the header when it opens, each run's row as soon
// as the run is known, each written to the file at once. A sweep that dies or
// fills its disk keeps every row written before: on a write error the file is
// cut back to its last complete row and std::runtime_error names the file
// (rewriting the whole table after each run left it empty on a full disk).
class RunsCsvWriter {
 public:
  // Creates (or empties) `path` and writes the header.
  explicit RunsCsvWriter(std::filesystem::path path);
  ~RunsCsvWriter();
  RunsCsvWriter(const RunsCsvWriter&) = delete;
  RunsCsvWriter& operator=(const RunsCsvWriter&) = delete;

  void append(const RunResult& result);
  const std::filesystem::path& path() const { return path_; }
  std::size_t rows() const { return rows_; }  // complete rows in the file

 private:
  void write_line(const std::string& line);

  std::filesystem::path path_;
  int fd_{-1};            // open for writing while this lives
  std::int64_t size_{0};  // bytes of the complete lines in the file
  std::size_t rows_{0};
};
// Written beside `path` and renamed over it: a failed write leaves the previous one.
void write_summary_csv(const std::filesystem::path& path, const std::vector<SummaryRow>& rows);
// One SVG per metric (plus the success rate): metric against the delay, one
// line per topology through the means, bars from min to max. Returns the files.
std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const std::vector<SummaryRow>& rows);

}  // namespace vdr::experiment
