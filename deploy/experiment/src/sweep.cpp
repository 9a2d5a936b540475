#include <vdr/experiment/sweep.hpp>

#include <vdr/plot/plot.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace vdr::experiment {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kDomainsPerSweep = 10;

std::vector<std::string> split(const std::string& text, const std::string& option) {
  std::vector<std::string> items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) items.push_back(item);
  if (!text.empty() && text.back() == ',') items.emplace_back();
  if (items.empty()) throw OptionError(option + ": empty list");
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].empty()) {
      throw OptionError(option + " '" + text + "': item " + std::to_string(i + 1) + " is empty");
    }
  }
  return items;
}

// Shortest text that reads back as the same double.
std::string number(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::ofstream open_for_writing(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  return out;
}

void finish_writing(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw std::runtime_error("error writing '" + path.string() + "'");
}

}  // namespace

std::vector<double> parse_delays(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (const std::string& item : split(text, option)) {
    double v = 0.0;
    const char* first = item.data();
    const char* last = item.data() + item.size();
    const auto [end, ec] = std::from_chars(first, last, v);
    if (ec != std::errc{} || end != last) {
      throw OptionError(option + " '" + text + "': '" + item + "' is not a number of seconds");
    }
    if (!std::isfinite(v) || v < 0.0 || v > kMaxDelayS) {
      throw OptionError(option + " '" + text + "': delay " + item + " s outside [0, " +
                        number(kMaxDelayS) + "] s");
    }
    if (std::find(out.begin(), out.end(), v) != out.end()) {
      throw OptionError(option + " '" + text + "': delay " + item + " s listed twice");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> parse_names(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  for (const std::string& item : split(text, option)) {
    if (item.find_first_of(" \t") != std::string::npos) {
      throw OptionError(option + " '" + text + "': '" + item + "' contains a blank");
    }
    if (std::find(out.begin(), out.end(), item) != out.end()) {
      throw OptionError(option + " '" + text + "': '" + item + "' listed twice");
    }
    out.push_back(item);
  }
  return out;
}

double jitter_for(double delay_s, std::optional<double> jitter_s) {
  const double j = jitter_s ? *jitter_s : std::min(0.05 * delay_s, 0.020);
  return std::min(j, delay_s);
}

std::string link_string(const PlannedRun& run) {
  std::ostringstream out;
  out << std::setprecision(10) << "custom:delay=" << run.delay_s << ",jitter=" << run.jitter_s
      << ",loss=" << run.loss << ",seed=" << run.seed;
  return out.str();
}

std::vector<PlannedRun> plan_runs(const std::vector<std::string>& topologies,
                                  const std::vector<double>& delays_s, int repeats,
                                  std::optional<double> jitter_s, double loss, int domain_base) {
  std::vector<PlannedRun> runs;
  for (int r = 1; r <= repeats; ++r) {
    for (const double d : delays_s) {
      for (const auto& t : topologies) {
        PlannedRun run;
        run.index = static_cast<int>(runs.size()) + 1;
        run.topology = t;
        run.delay_s = d;
        run.repeat = r;
        run.jitter_s = jitter_for(d, jitter_s);
        run.loss = loss;
        run.seed = static_cast<std::uint64_t>(run.index);
        run.domain = domain_base + (run.index - 1) % kDomainsPerSweep;
        std::ostringstream name;
        name << std::filesystem::path(t).stem().string() << "_d" << d << "_r" << r;
        run.name = name.str();
        runs.push_back(run);
      }
    }
  }
  return runs;
}

std::optional<GloveSummary> parse_glove_summary(const std::string& log_text) {
  static const std::regex line(
      "summary: published=([0-9]+) skipped_ticks=([0-9]+) .* operator=([a-z_]+) "
      "stop_closure=(\\S+) feedback_delay_p50_s=(\\S+) lift_s=(\\S+) start_stamp_ns=([0-9]+)");
  std::optional<GloveSummary> out;
  for (auto it = std::sregex_iterator(log_text.begin(), log_text.end(), line);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    GloveSummary s;
    s.published = std::stoull(m[1]);
    s.skipped_ticks = std::stoull(m[2]);
    s.outcome = m[3];
    const auto to_double = [](const std::string& text) {
      try {
        return std::stod(text);
      } catch (const std::exception&) {
        return kNaN;  // "nan" from the glove when it has no value
      }
    };
    s.stop_closure = to_double(m[4]);
    s.feedback_delay_s = to_double(m[5]);
    s.lift_s = to_double(m[6]);
    s.start_stamp_ns = std::stoll(m[7]);
    out = s;
  }
  return out;
}

std::string describe_kills(const std::vector<KillRecord>& kills) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  bool first = true;
  for (const auto& k : kills) {
    if (!k.done) continue;
    out << (first ? "" : ";") << k.service << '@' << k.at_s << "s(pid " << k.pid << ')';
    first = false;
  }
  return out.str();
}

int RunResult::kills_done() const {
  return static_cast<int>(
      std::count_if(kills.begin(), kills.end(), [](const KillRecord& k) { return k.done; }));
}

std::string progress_line(const RunResult& r, int total_runs) {
  std::ostringstream out;
  out << '[' << r.run.index << '/' << total_runs << "] " << r.run.topology
      << " delay=" << number(r.run.delay_s) << " s repeat " << r.run.repeat << ": ";
  if (!r.ended) {
    out << (r.timed_out ? "timed out" : "did not end cleanly");
  } else {
    out << (r.metrics.success ? "success" : "failure");
  }
  out << std::fixed << std::setprecision(1) << ", overshoot ";
  if (std::isnan(r.metrics.force_overshoot_n)) {
    out << "-";
  } else {
    out << r.metrics.force_overshoot_n << " N";
  }
  out << ", " << r.wall_s << " s";
  if (r.planned_kills > 0) {
    out << ", kills " << r.kills_done() << '/' << r.planned_kills;
    const char* sep = " (";
    for (const auto& k : r.kills) {
      if (!k.done) continue;
      out << sep << k.service << " at " << std::setprecision(2) << k.at_s << " s";
      sep = ", ";
    }
    if (r.kills_done() > 0) out << ')';
    out << std::setprecision(1);
    out << ", restarts ";
    if (r.restarts < 0) {
      out << '-';
    } else {
      out << r.restarts;
    }
  }
  if (r.planned_kills > 0 || !r.metrics.event_sequence.ok()) {
    out << ", events " << r.metrics.event_sequence.describe();
  }
  if (!r.metrics.success && !r.metrics.failure.empty()) out << " (" << r.metrics.failure << ")";
  if (!r.note.empty()) out << " [" << r.note << "]";
  return out.str();
}

const std::vector<MetricSpec>& metric_specs() {
  static const std::vector<MetricSpec> specs{
      {"force_overshoot_n", "Peak fingertip force above the target", "force overshoot (N)",
       [](const RunResult& r) { return r.metrics.force_overshoot_n; }},
      {"peak_force_n", "Peak fingertip force", "fingertip force (N)",
       [](const RunResult& r) { return r.metrics.peak_force_n; }},
      {"penetration_overshoot_mm", "Penetration beyond the depth at the target force",
       "penetration overshoot (mm)",
       [](const RunResult& r) { return r.metrics.penetration_overshoot_m * 1e3; }},
      {"max_depth_mm", "Deepest fingertip penetration", "depth (mm)",
       [](const RunResult& r) { return r.metrics.max_depth_m * 1e3; }},
      {"time_to_stable_s", "First fingertip contact to the attach", "time (s)",
       [](const RunResult& r) { return r.metrics.time_to_stable_s; }},
      {"time_to_lift_s", "First fingertip contact to the operator's lift", "time (s)",
       [](const RunResult& r) { return r.time_to_lift_s; }},
      {"spurious_transitions", "Attach/detach events beyond the one pair", "events",
       [](const RunResult& r) { return static_cast<double>(r.metrics.spurious_transitions); }},
      {"displacement_error_mm", "Final object position from the commanded one", "error (mm)",
       [](const RunResult& r) { return r.metrics.displacement_error_m * 1e3; }},
      {"stop_closure", "Closure at which the operator stopped closing",
       "closure (0 open, 1 closed)", [](const RunResult& r) { return r.stop_closure; }},
      {"feedback_delay_s", "Feedback delay perceived by the operator (median)", "delay (s)",
       [](const RunResult& r) { return r.feedback_delay_s; }},
      {"uplink_latency_s", "Command latency in the space segment (median)", "latency (s)",
       [](const RunResult& r) { return r.uplink_latency_s; }},
      {"wall_s", "Duration of the run", "time (s)", [](const RunResult& r) { return r.wall_s; }},
  };
  return specs;
}

std::vector<SummaryRow> summarize(const std::vector<RunResult>& results) {
  std::vector<std::string> topologies;
  std::vector<double> delays;
  for (const auto& r : results) {
    if (std::find(topologies.begin(), topologies.end(), r.run.topology) == topologies.end()) {
      topologies.push_back(r.run.topology);
    }
    if (std::find(delays.begin(), delays.end(), r.run.delay_s) == delays.end()) {
      delays.push_back(r.run.delay_s);
    }
  }
  std::vector<SummaryRow> rows;
  for (const auto& t : topologies) {
    for (const double d : delays) {
      SummaryRow row;
      row.topology = t;
      row.delay_s = d;
      std::vector<std::vector<double>> values(metric_specs().size());
      for (const auto& r : results) {
        if (r.run.topology != t || r.run.delay_s != d) continue;
        ++row.runs;
        row.ended += r.ended ? 1 : 0;
        row.successes += r.ended && r.metrics.success ? 1 : 0;
        row.kills += r.kills_done();
        row.restarts += std::max(0, r.restarts);
        row.event_sequence_faults += r.metrics.event_sequence.ok() ? 0 : 1;
        for (std::size_t k = 0; k < values.size(); ++k) {
          values[k].push_back(metric_specs()[k].value(r));
        }
      }
      if (row.runs == 0) continue;
      for (const auto& v : values) row.metrics.push_back(stats::summarize(v));
      rows.push_back(row);
    }
  }
  return rows;
}

void write_trace_csv(const std::filesystem::path& path, const RunRecording& recording) {
  struct Row {
    std::int64_t stamp_ns{0};
    double force_n{kNaN};
    const ContactRecord* contacts{nullptr};
    std::string events;
  };
  std::map<std::uint64_t, Row> rows;
  std::vector<std::string> tips;
  for (const auto& f : recording.forces) {
    rows[f.sequence].stamp_ns = f.stamp_ns;
    rows[f.sequence].force_n = f.fingertip_force_n;
  }
  for (const auto& c : recording.contacts) {
    rows[c.sequence].stamp_ns = c.stamp_ns;
    rows[c.sequence].contacts = &c;
    for (const auto& t : c.tips) {
      if (std::find(tips.begin(), tips.end(), t.link) == tips.end()) tips.push_back(t.link);
    }
  }
  static const char* const kEventNames[] = {"segment", "attached", "detached", "resting"};
  for (const auto& e : recording.events) {
    if (e.kind == EventKind::kSegmentChanged) continue;
    auto& row = rows[e.sequence];
    row.stamp_ns = e.stamp_ns;
    row.events +=
        std::string(row.events.empty() ? "" : " ") + kEventNames[static_cast<int>(e.kind)];
  }
  std::sort(tips.begin(), tips.end());
  std::ofstream out = open_for_writing(path);
  out << "sequence,time_s,fingertip_force_n";
  for (const auto& t : tips) out << ',' << t << "_depth_mm";
  out << ",events\n";
  const std::int64_t t0 = rows.empty() ? 0 : rows.begin()->second.stamp_ns;
  for (const auto& [sequence, row] : rows) {
    out << sequence << ',' << number(static_cast<double>(row.stamp_ns - t0) * 1e-9) << ','
        << number(row.force_n);
    for (const auto& t : tips) {
      double depth = row.contacts ? 0.0 : kNaN;
      if (row.contacts) {
        for (const auto& d : row.contacts->tips) {
          if (d.link == t) depth = d.depth_m * 1e3;
        }
      }
      out << ',' << number(depth);
    }
    out << ',' << row.events << '\n';
  }
  finish_writing(out, path);
}

namespace {

std::string runs_csv_header() {
  std::ostringstream out;
  out << "run,topology,delay_s,repeat,jitter_s,loss,seed,domain,ended,launcher_exit,timed_out,"
         "success,operator_outcome,attach_count,detach_count,force_samples,contact_samples";
  for (const auto& m : metric_specs()) out << ',' << m.key;
  out << ",depth_at_target_mm,displacement_x_mm,displacement_y_mm,displacement_z_mm,chaos_seed,"
         "kills_planned,kills,restarts,restarts_by_service,kill_list,grasp_events,event_last,"
         "event_missing,event_duplicates,event_sequence_ok,failure,note\n";
  return out.str();
}

std::string runs_csv_row(const RunResult& r) {
  std::ostringstream out;
  const RunMetrics& m = r.metrics;
  out << r.run.index << ',' << csv_field(r.run.topology) << ',' << number(r.run.delay_s) << ','
      << r.run.repeat << ',' << number(r.run.jitter_s) << ',' << number(r.run.loss) << ','
      << r.run.seed << ',' << r.run.domain << ',' << (r.ended ? 1 : 0) << ',' << r.launcher_exit
      << ',' << (r.timed_out ? 1 : 0) << ',' << (r.ended && m.success ? 1 : 0) << ','
      << csv_field(r.operator_outcome) << ',' << m.attach_count << ',' << m.detach_count << ','
      << r.force_samples << ',' << r.contact_samples;
  for (const auto& spec : metric_specs()) out << ',' << number(spec.value(r));
  out << ',' << number(m.depth_at_target_m * 1e3) << ',' << number(m.displacement_m.x() * 1e3)
      << ',' << number(m.displacement_m.y() * 1e3) << ',' << number(m.displacement_m.z() * 1e3)
      << ',';
  if (r.planned_kills > 0) out << r.chaos_seed;
  out << ',' << r.planned_kills << ',' << r.kills_done() << ',';
  if (r.restarts >= 0) out << r.restarts;
  const EventSequence& e = m.event_sequence;
  out << ',' << csv_field(r.restarts_by_service) << ',' << csv_field(describe_kills(r.kills)) << ','
      << e.events << ',' << e.last << ',' << e.missing << ',' << e.duplicates << ','
      << (e.ok() ? 1 : 0) << ',' << csv_field(m.failure) << ',' << csv_field(r.note) << '\n';
  return out.str();
}

}  // namespace

RunsCsvWriter::RunsCsvWriter(std::filesystem::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot write '" + path_.string() + "': " + std::strerror(errno));
  }
  write_line(runs_csv_header());
}

RunsCsvWriter::~RunsCsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RunsCsvWriter::append(const RunResult& result) {
  write_line(runs_csv_row(result));
  ++rows_;
}

void RunsCsvWriter::write_line(const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    const int error = n < 0 ? errno : ENOSPC;
    // A part of a line would make the last row unreadable: cut it off.
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) {
      ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
    }
    throw std::runtime_error("error writing '" + path_.string() + "': " + std::strerror(error) +
                             " (kept its first " + std::to_string(rows_) + " rows)");
  }
  size_ += static_cast<std::int64_t>(line.size());
}

void write_runs_csv(const std::filesystem::path& path, const std::vector<RunResult>& results) {
  RunsCsvWriter out(path);
  for (const auto& r : results) out.append(r);
}

void write_kills_csv(const std::filesystem::path& path, const std::vector<KillRecord>& kills) {
  std::ofstream out = open_for_writing(path);
  out << "kill,planned_s,at_s,service,pid,done,note\n";
  int index = 0;
  for (const auto& k : kills) {
    out << ++index << ',' << number(k.planned_s) << ',' << number(k.at_s) << ','
        << csv_field(k.service) << ',' << k.pid << ',' << (k.done ? 1 : 0) << ','
        << csv_field(k.note) << '\n';
  }
  finish_writing(out, path);
}

void write_summary_csv(const std::filesystem::path& path, const std::vector<SummaryRow>& rows) {
  std::filesystem::path partial = path;
  partial += ".partial";
  std::ofstream out = open_for_writing(partial);
  out << "topology,delay_s,runs,ended,successes,success_rate";
  for (const auto& m : metric_specs()) {
    out << ',' << m.key << "_mean," << m.key << "_min," << m.key << "_max";
  }
  out << ",kills,restarts,event_sequence_faults\n";
  for (const auto& row : rows) {
    out << csv_field(row.topology) << ',' << number(row.delay_s) << ',' << row.runs << ','
        << row.ended << ',' << row.successes << ','
        << number(static_cast<double>(row.successes) / row.runs);
    for (const auto& s : row.metrics) {
      out << ',' << number(s.mean) << ',' << number(s.min) << ',' << number(s.max);
    }
    out << ',' << row.kills << ',' << row.restarts << ',' << row.event_sequence_faults << '\n';
  }
  try {
    finish_writing(out, path);
  } catch (...) {
    out.close();
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  out.close();
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw std::runtime_error("cannot write '" + path.string() + "': " + ec.message());
}

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const std::vector<SummaryRow>& rows) {
  static const char* const kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};
  std::vector<std::string> topologies;
  for (const auto& row : rows) {
    if (std::find(topologies.begin(), topologies.end(), row.topology) == topologies.end()) {
      topologies.push_back(row.topology);
    }
  }
  // Series per topology; `value` picks (mean, min, max) from a row.
  const auto chart_of = [&](const std::string& title, const std::string& y_label,
                            const std::function<Stats(const SummaryRow&)>& value) {
    plot::Panel panel;
    panel.x_label = "one-way delay (s)";
    panel.y_label = y_label;
    panel.zero_in_view = true;
    for (std::size_t k = 0; k < topologies.size(); ++k) {
      plot::Series s;
      s.label = topologies[k];
      s.color = kColors[k % (sizeof(kColors) / sizeof(kColors[0]))];
      s.markers = true;
      s.width_px = 2.0;
      std::vector<const SummaryRow*> mine;
      for (const auto& row : rows) {
        if (row.topology == topologies[k]) mine.push_back(&row);
      }
      std::sort(mine.begin(), mine.end(),
                [](const SummaryRow* a, const SummaryRow* b) { return a->delay_s < b->delay_s; });
      for (const SummaryRow* row : mine) {
        const Stats st = value(*row);
        s.x.push_back(row->delay_s);
        s.y.push_back(st.mean);
        s.y_low.push_back(st.min);
        s.y_high.push_back(st.max);
      }
      panel.series.push_back(std::move(s));
    }
    plot::Figure figure;
    figure.title = title;
    figure.panel_height_px = 390.0;
    figure.panels.push_back(std::move(panel));
    return figure;
  };
  std::vector<std::filesystem::path> files;
  const auto write = [&](const std::string& stem, const plot::Figure& figure) {
    const std::filesystem::path path = dir / (stem + ".svg");
    std::ofstream out = open_for_writing(path);
    out << plot::render_svg(figure);
    finish_writing(out, path);
    files.push_back(path);
  };
  write("success_rate",
        chart_of("Grasp success rate", "successful runs / runs", [](const SummaryRow& row) {
          const double rate = static_cast<double>(row.successes) / row.runs;
          return Stats{static_cast<std::size_t>(row.runs), rate, rate, rate, 0.0};
        }));
  for (std::size_t k = 0; k < metric_specs().size(); ++k) {
    const MetricSpec& spec = metric_specs()[k];
    write(spec.key, chart_of(spec.title, spec.axis_label,
                             [k](const SummaryRow& row) { return row.metrics[k]; }));
  }
  return files;
}

}  // namespace vdr::experiment
