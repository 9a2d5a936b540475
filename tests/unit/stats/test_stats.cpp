// The statistics every tool reports, against hand-counted cases.

#include <vdr/stats/stats.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vdr::stats {
namespace {

TEST(Percentile, NearestRankOnTheIndex) {
  // 1..100 shuffled: index round(p * 99).
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);
  std::swap(v[3], v[97]);
  std::swap(v[0], v[50]);
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 0.5), 51.0);   // round(49.5) = 50: the upper middle
  EXPECT_EQ(percentile(v, 0.99), 99.0);  // round(98.01) = 98
  EXPECT_EQ(percentile(v, 1.0), 100.0);
  EXPECT_EQ(v[3], 98.0) << "percentile() works on a copy";
}

TEST(Percentile, MedianOfOddAndEvenCounts) {
  EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 3.0);
  EXPECT_EQ(median({7.5}), 7.5);
  EXPECT_FALSE(median({}).has_value());
}

TEST(Percentile, InPlaceReordersAndAgrees) {
  std::vector<double> v{9, 2, 7, 4, 5, 6, 3, 8, 1};
  EXPECT_EQ(percentile_in_place(v, 0.25), 3.0);
  EXPECT_EQ(v[2], 3.0);
  EXPECT_EQ(percentile_in_place(v, 0.999), 9.0);
}

TEST(Percentile, RefusesAProbabilityOutsideZeroOne) {
  EXPECT_THROW(percentile({1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, std::nan("")), std::invalid_argument);
}

TEST(Summary, LeavesNaNsOut) {
  const Summary s = summarize({2.0, std::nan(""), -1.0, 5.0});
  EXPECT_EQ(s.count, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_EQ(s.min, -1.0);
  EXPECT_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(s.std_dev, std::sqrt((0.0 + 9.0 + 9.0) / 3.0));
  const Summary none = summarize({std::nan("")});
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.min) && std::isnan(none.max) &&
              std::isnan(none.std_dev));
}

TEST(Sequences, GapsLateAndRepeated) {
  SequenceTracker dut;
  for (const std::uint64_t s : {10, 11, 14, 12, 14, 15, 9, 20}) dut.add(s);
  const SequenceCounts& c = dut.counts();
  EXPECT_EQ(c.received, 8u);
  EXPECT_EQ(c.gaps, 2u + 4u);  // 12, 13 and 16..19 jumped over
  EXPECT_EQ(c.late, 2u);       // 12 after 14, 9 after 15
  EXPECT_EQ(c.repeated, 1u);   // the second 14
  EXPECT_EQ(dut.highest(), 20u);
}

TEST(Sequences, FirstSampleSetsTheStart) {
  SequenceTracker dut;
  dut.add(1000);
  dut.add(1001);
  EXPECT_EQ(dut.counts().gaps, 0u);
  EXPECT_EQ(dut.counts().late, 0u);
}

TEST(Sequences, DistinctCountsEachNumberOnce) {
  const SequenceReport r = check_sequences({1, 2, 2, 4, 3, 4});
  EXPECT_EQ(r.counts.received, 6u);
  EXPECT_EQ(r.distinct, 4u);
  EXPECT_EQ(r.counts.late, 1u);
  EXPECT_EQ(r.counts.repeated, 2u);
  EXPECT_EQ(r.counts.gaps, 1u);
  EXPECT_EQ(check_sequences({}).distinct, 0u);
}

}  // namespace
}  // namespace vdr::stats
