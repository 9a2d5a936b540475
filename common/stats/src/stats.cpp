#include <vdr/stats/stats.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vdr::stats {

std::optional<double> percentile_in_place(std::vector<double>& values, double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("percentile: p must be in [0, 1], not " + std::to_string(p));
  }
  if (values.empty()) return std::nullopt;
  const auto last = values.size() - 1;
  const auto k = std::min(last, static_cast<std::size_t>(p * static_cast<double>(last) + 0.5));
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

std::optional<double> percentile(std::vector<double> values, double p) {
  return percentile_in_place(values, p);
}

std::optional<double> median(std::vector<double> values) {
  return percentile_in_place(values, 0.5);
}

Summary summarize(const std::vector<double>& values) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Summary s;
  s.mean = s.min = s.max = s.std_dev = kNaN;
  double sum = 0.0;
  for (const double v : values) {
    if (std::isnan(v)) continue;
    if (s.count == 0) s.min = s.max = v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
    sum += v;
    ++s.count;
  }
  if (s.count == 0) return s;
  s.mean = sum / static_cast<double>(s.count);
  double squares = 0.0;
  for (const double v : values) {
    if (!std::isnan(v)) squares += (v - s.mean) * (v - s.mean);
  }
  s.std_dev = std::sqrt(squares / static_cast<double>(s.count));
  return s;
}

void SequenceTracker::add(std::uint64_t sequence) {
  if (counts_.received++ == 0) {
    highest_ = sequence;
    return;
  }
  if (sequence > highest_) {
    counts_.gaps += sequence - highest_ - 1;
    highest_ = sequence;
  } else if (sequence == highest_) {
    ++counts_.repeated;
  } else {
    ++counts_.late;
  }
}

SequenceReport check_sequences(const std::vector<std::uint64_t>& arrivals) {
  SequenceTracker tracker;
  for (const auto s : arrivals) tracker.add(s);
  std::vector<std::uint64_t> sorted = arrivals;
  std::sort(sorted.begin(), sorted.end());
  SequenceReport r;
  r.counts = tracker.counts();
  r.distinct =
      static_cast<std::uint64_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  return r;
}

}  // namespace vdr::stats
