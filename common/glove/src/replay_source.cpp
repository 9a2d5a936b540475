#include <vdr/glove/replay_source.hpp>

#include <vdr/glove/error.hpp>

#include "glove_yaml.hpp"
#include "pose.hpp"
#include "scenario_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace vdr::glove {
namespace {

constexpr std::string_view kTimeColumn = "time_s";
// Seconds since the Unix epoch until the year 2286: recordings stamped with
// the system clock fit, and the rows' differences keep microseconds.
constexpr double kMaxAbsoluteTimeS = 1e10;
constexpr std::string_view kWristColumns[7] = {"wrist_x",  "wrist_y",  "wrist_z", "wrist_qx",
                                               "wrist_qy", "wrist_qz", "wrist_qw"};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(line.substr(begin)));
      return;
    }
    fields.push_back(trim(line.substr(begin, comma - begin)));
    begin = comma + 1;
  }
}

// Locale-independent; accepts an optional leading '+', "nan" and "inf".
bool parse_number(std::string_view s, double& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc{} && end == s.data() + s.size();
}

std::string num(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

// One column of the header: what it feeds.
struct Column {
  enum class Kind { kTime, kWrist, kChannel } kind;
  std::size_t index;  // wrist: 0..6 in kWristColumns order; channel: calibration index
};

}  // namespace

ReplaySource::ReplaySource(GloveModel model, ReplayOptions options, std::string source_name)
    : model_(std::move(model)), options_(std::move(options)), source_(std::move(source_name)) {}

ReplaySource ReplaySource::from_csv_file(const std::string& path, GloveModel model,
                                         ReplayOptions options) {
  return from_csv_string(yaml::read_file(path, detail::kRaise), path, std::move(model),
                         std::move(options));
}

ReplaySource ReplaySource::from_csv_string(const std::string& csv, const std::string& source_name,
                                           GloveModel model, ReplayOptions options) {
  ReplaySource source(std::move(model), std::move(options), source_name);
  source.parse(csv);
  return source;
}

void ReplaySource::parse(const std::string& csv) {
  const Calibration& calibration = model_.calibration();
  std::vector<std::string_view> fields;
  std::vector<Column> columns;

  // Header.
  const std::string_view text(csv);
  std::size_t pos = 0;
  std::size_t line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    return true;
  };
  std::string_view line;
  if (!next_line(line) || trim(line).empty()) {
    throw GloveError(source_ + ":1: expected a header row starting with time_s, got an empty line");
  }
  // A byte-order mark, as spreadsheet programs write it, is not part of the first name.
  constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
  if (line.substr(0, kUtf8Bom.size()) == kUtf8Bom) line.remove_prefix(kUtf8Bom.size());
  split_fields(line, fields);
  bool have_time = false;
  bool wrist_seen[7] = {false, false, false, false, false, false, false};
  std::vector<bool> channel_seen(calibration.size(), false);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string name(fields[i]);
    const std::string where = source_ + ":1: column " + std::to_string(i + 1) + " '" + name + "'";
    if (name.empty())
      throw GloveError(source_ + ":1: column " + std::to_string(i + 1) + ": empty name");
    bool duplicate = false;
    if (name == kTimeColumn) {
      duplicate = have_time;
      have_time = true;
      columns.push_back({Column::Kind::kTime, 0});
    } else if (const auto* w = std::find(std::begin(kWristColumns), std::end(kWristColumns), name);
               w != std::end(kWristColumns)) {
      const auto k = static_cast<std::size_t>(w - std::begin(kWristColumns));
      duplicate = wrist_seen[k];
      wrist_seen[k] = true;
      columns.push_back({Column::Kind::kWrist, k});
    } else if (const auto c = calibration.index_of(name)) {
      duplicate = channel_seen[*c];
      channel_seen[*c] = true;
      columns.push_back({Column::Kind::kChannel, *c});
    } else {
      throw GloveError(where + ": neither time_s, a wrist column nor a channel of calibration " +
                       calibration.source());
    }
    if (duplicate) throw GloveError(where + ": duplicate column");
  }
  if (!have_time) throw GloveError(source_ + ":1: header has no time_s column");
  const auto wrist_count = std::count(std::begin(wrist_seen), std::end(wrist_seen), true);
  if (wrist_count != 0 && wrist_count != 7) {
    std::string missing;
    for (std::size_t k = 0; k < 7; ++k) {
      if (!wrist_seen[k]) missing += (missing.empty() ? "" : ", ") + std::string(kWristColumns[k]);
    }
    throw GloveError(source_ + ":1: wrist columns must be all seven or none; missing " + missing);
  }
  has_wrist_ = wrist_count == 7;
  std::string missing;
  for (std::size_t c = 0; c < channel_seen.size(); ++c) {
    if (!channel_seen[c])
      missing += (missing.empty() ? "'" : ", '") + calibration.channels()[c].name + "'";
  }
  if (!missing.empty()) {
    throw GloveError(source_ + ":1: header lacks calibration channel column(s) " + missing);
  }

  // Rows.
  std::vector<double> raw(calibration.size());
  std::vector<JointValue> joints;
  double wrist[7] = {0, 0, 0, 0, 0, 0, 1};
  auto reject = [this, &line_number](RejectReason reason, std::string detail) {
    rejects_.add(reason);
    rejected_rows_.push_back({line_number, {reason, std::move(detail)}});
  };
  bool have_row = false;
  double last_time_s = 0.0;
  while (next_line(line)) {
    if (trim(line).empty()) continue;
    split_fields(line, fields);
    if (fields.size() != columns.size()) {
      reject(RejectReason::kWrongChannelCount,
             std::to_string(fields.size()) + " fields, expected " + std::to_string(columns.size()));
      continue;
    }
    double time_s = 0.0;
    bool malformed = false;
    for (std::size_t i = 0; i < fields.size() && !malformed; ++i) {
      double value = 0.0;
      if (!parse_number(fields[i], value)) {
        reject(RejectReason::kMalformed, "column " + std::to_string(i + 1) + ": '" +
                                             std::string(fields[i]) + "' is not a number");
        malformed = true;
        break;
      }
      switch (columns[i].kind) {
        case Column::Kind::kTime:
          time_s = value;
          break;
        case Column::Kind::kWrist:
          wrist[columns[i].index] = value;
          break;
        case Column::Kind::kChannel:
          raw[columns[i].index] = value;
          break;
      }
    }
    if (malformed) continue;
    if (std::isnan(time_s)) {
      reject(RejectReason::kNotANumber, "time_s: NaN");
      continue;
    }
    if (std::isinf(time_s)) {
      reject(RejectReason::kInfinite, "time_s: infinite");
      continue;
    }
    if (auto r = model_.check(raw)) {
      reject(r->reason, std::move(r->detail));
      continue;
    }
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    if (has_wrist_) {
      if (auto r = detail::check_wrist(wrist, position_m, orientation)) {
        reject(r->reason, std::move(r->detail));
        continue;
      }
    }
    if (have_row && !(time_s > last_time_s)) {
      reject(RejectReason::kStale,
             "time_s " + num(time_s) + " not after the previous row's " + num(last_time_s));
      continue;
    }
    // A time no recording has: beyond it the source's duration overflows the
    // glove's tick count (a row at 1e300 s made it publish nothing and exit 0).
    if (std::abs(time_s) > kMaxAbsoluteTimeS) {
      throw GloveError(source_ + ":" + std::to_string(line_number) + ": time_s " + num(time_s) +
                       " outside [" + num(-kMaxAbsoluteTimeS) + ", " + num(kMaxAbsoluteTimeS) +
                       "] s");
    }
    if (have_row && time_s - start_time_s_ > detail::max_duration_s()) {
      throw GloveError(source_ + ":" + std::to_string(line_number) + ": time_s " + num(time_s) +
                       " is " + num(time_s - start_time_s_) + " s after the first row's " +
                       num(start_time_s_) + ", beyond " + num(detail::max_duration_s()) +
                       " s, the longest a recording may last");
    }
    if (!have_row) start_time_s_ = time_s;
    have_row = true;
    last_time_s = time_s;
    times_s_.push_back(time_s - start_time_s_);
    model_.to_joints(raw, joints);
    for (const auto& j : joints) joints_rad_.push_back(j.position_rad);
    if (has_wrist_) {
      positions_m_.push_back(position_m);
      orientations_.push_back(orientation);
    }
  }
  if (times_s_.empty()) {
    throw GloveError(source_ + ": no usable data row; rejects: " + rejects_.to_string() +
                     (rejected_rows_.empty()
                          ? std::string()
                          : "; first at line " + std::to_string(rejected_rows_.front().line) +
                                ": " + rejected_rows_.front().rejection.detail));
  }
}

std::optional<GloveSample> ReplaySource::sample_at(double t_s) {
  if (std::isnan(t_s)) throw std::invalid_argument("ReplaySource::sample_at: t_s is NaN");
  const double t = std::clamp(t_s, 0.0, times_s_.back());
  // i: last row with time <= t; rows are strictly increasing and times_s_[0] == 0 <= t.
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(times_s_.begin(), times_s_.end(), t) -
                               times_s_.begin()) -
      1;
  const std::size_t j = std::min(i + 1, times_s_.size() - 1);
  const double alpha = j == i ? 0.0 : (t - times_s_[i]) / (times_s_[j] - times_s_[i]);

  GloveSample sample;
  sample.time_s = t;
  const auto& names = model_.mapping().joints();
  const std::size_t n = names.size();
  sample.joints.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sample.joints[k].joint = names[k];
    sample.joints[k].position_rad =
        (1.0 - alpha) * joints_rad_[i * n + k] + alpha * joints_rad_[j * n + k];
  }
  if (has_wrist_) {
    sample.T_world_wrist =
        detail::make_pose(detail::lerp(positions_m_[i], positions_m_[j], alpha),
                          detail::slerp(orientations_[i], orientations_[j], alpha));
  } else {
    sample.T_world_wrist = options_.T_world_wrist;
  }
  return sample;
}

double ReplaySource::duration_s() const { return times_s_.back(); }

std::string ReplaySource::describe() const {
  std::ostringstream out;
  out.precision(6);
  out << "replay " << source_ << ": " << times_s_.size() << " rows, " << duration_s() << " s, "
      << model_.num_channels() << " channels -> " << model_.mapping().joints().size() << " joints, "
      << (has_wrist_ ? "wrist from file" : "fixed wrist") << ", rejects: " << rejects_.to_string();
  return out.str();
}

}  // namespace vdr::glove
