#pragma once
// One definition of each statistic the tools report, so that a p99 printed
// by vdr-monitor, the viewer, the experiment and bench_pipeline means the
// same thing.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace vdr::stats {

// The p-quantile of `values` by nearest rank on the index: the element at
// index round(p * (n - 1)) of the sorted values, so p = 0.5 is the middle
// element (the upper one of two), p = 1 the maximum. An element of the data,
// never an interpolation. Empty values: nullopt. std::invalid_argument when
// p is not in [0, 1]. O(n): partial sort of the copy.
std::optional<double> percentile(std::vector<double> values, double p);
// The same on `values` in place: reorders them, copies nothing.
std::optional<double> percentile_in_place(std::vector<double>& values, double p);
std::optional<double> median(std::vector<double> values);

// Of the values that are not NaN: how many, their mean, extremes and
// population standard deviation (over n); all NaN when there is none.
struct Summary {
  std::size_t count{0};
  double mean{0.0};
  double min{0.0};
  double max{0.0};
  double std_dev{0.0};
};
Summary summarize(const std::vector<double>& values);

// Sequence numbers of one source in arrival order, against the highest seen
// so far. A sample skipped and then delivered late counts in both `gaps` and
// `late`.
struct SequenceCounts {
  std::uint64_t received{0};
  std::uint64_t gaps{0};      // numbers jumped over when the sequence went forward by more than 1
  std::uint64_t late{0};      // below the highest so far (reordered)
  std::uint64_t repeated{0};  // equal to the highest so far (duplicates)
};

class SequenceTracker {
 public:
  void add(std::uint64_t sequence);
  const SequenceCounts& counts() const { return counts_; }
  // 0 before the first add().
  std::uint64_t highest() const { return highest_; }

 private:
  SequenceCounts counts_;
  std::uint64_t highest_{0};  // meaningful iff counts_.received > 0
};

// SequenceTracker over `arrivals`, and the number of distinct values among
// them (the samples that arrived at least once).
struct SequenceReport {
  SequenceCounts counts;
  std::uint64_t distinct{0};
};
SequenceReport check_sequences(const std::vector<std::uint64_t>& arrivals);

}  // namespace vdr::stats
