#include "test_support.hpp"

#include <vdr/glove/error.hpp>
#include <vdr/glove/replay_source.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace vdr::glove {
namespace {

using test::error_of;

constexpr const char* kWristHeader =
    "time_s,wrist_x,wrist_y,wrist_z,wrist_qx,wrist_qy,wrist_qz,wrist_qw,a,b,abd\n";

// Rotation of 90 degrees about z: (qx, qy, qz, qw) = (0, 0, sin 45, cos 45).
constexpr const char* kGoodCsv =
    "time_s,wrist_x,wrist_y,wrist_z,wrist_qx,wrist_qy,wrist_qz,wrist_qw,a,b,abd\n"
    "10.0, 0.0, 0.0, 0.0, 0, 0, 0, 1, 500, 0, 0\n"
    "10.5, 0.1, 0.0, 0.2, 0, 0, 0.70710678118654752, 0.70710678118654752, 700, -50, 10\n"
    "11.0, 0.1, 0.2, 0.2, 0, 0, 0.70710678118654752, 0.70710678118654752, 900, -100, 20\n";

std::vector<double> positions(const GloveSample& s) {
  std::vector<double> out;
  for (const auto& j : s.joints) out.push_back(j.position_rad);
  return out;
}

void expect_joints_near(const GloveSample& s, const std::vector<double>& expected) {
  const auto actual = positions(s);
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], 1e-12) << "joint " << s.joints[i].joint;
  }
}

TEST(GloveReplaySource, ReadsGoodFileAndRebasesTime) {
  auto dut = ReplaySource::from_csv_string(kGoodCsv, "good.csv", test::test_model());
  EXPECT_EQ(dut.num_rows(), 3U);
  EXPECT_TRUE(dut.has_wrist());
  EXPECT_DOUBLE_EQ(dut.start_time_s(), 10.0);
  EXPECT_DOUBLE_EQ(dut.duration_s(), 1.0);
  EXPECT_EQ(dut.rejects().total(), 0U);
  EXPECT_NE(dut.describe().find("good.csv: 3 rows"), std::string::npos) << dut.describe();

  const auto s0 = dut.sample_at(0.0);
  ASSERT_TRUE(s0);
  EXPECT_DOUBLE_EQ(s0->time_s, 0.0);
  EXPECT_EQ(s0->segment, core::Segment::kIdle);
  EXPECT_TRUE(std::isnan(s0->closure));
  expect_joints_near(*s0, test::expected_joints(500, 0, 0));
  EXPECT_TRUE(s0->T_world_wrist.isApprox(Eigen::Isometry3d::Identity(), 1e-12));

  const auto s1 = dut.sample_at(0.5);
  ASSERT_TRUE(s1);
  expect_joints_near(*s1, test::expected_joints(700, -50, 10));
  EXPECT_TRUE(s1->T_world_wrist.translation().isApprox(Eigen::Vector3d(0.1, 0.0, 0.2), 1e-12));
}

TEST(GloveReplaySource, InterpolatesLinearlyAndSlerpsTheWrist) {
  auto dut = ReplaySource::from_csv_string(kGoodCsv, "good.csv", test::test_model());
  // A quarter of the way through the first interval: raw values are affine
  // in time, so the joints are those of the interpolated raw values.
  const auto s = dut.sample_at(0.125);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->time_s, 0.125);
  expect_joints_near(*s, test::expected_joints(550, -12.5, 2.5));
  EXPECT_TRUE(s->T_world_wrist.translation().isApprox(Eigen::Vector3d(0.025, 0.0, 0.05), 1e-12));
  // Slerp from identity to 90 deg about z, a quarter of the way: 22.5 deg.
  const Eigen::AngleAxisd rotation(s->T_world_wrist.rotation());
  EXPECT_NEAR(rotation.angle(), M_PI / 8.0, 1e-9);
  EXPECT_TRUE(rotation.axis().isApprox(Eigen::Vector3d::UnitZ(), 1e-9));

  const auto mid = dut.sample_at(0.75);
  ASSERT_TRUE(mid);
  expect_joints_near(*mid, test::expected_joints(800, -75, 15));
  EXPECT_TRUE(mid->T_world_wrist.translation().isApprox(Eigen::Vector3d(0.1, 0.1, 0.2), 1e-12));
}

TEST(GloveReplaySource, HoldsTheEndsOutsideTheRecording) {
  auto dut = ReplaySource::from_csv_string(kGoodCsv, "good.csv", test::test_model());
  const auto before = dut.sample_at(-3.0);
  ASSERT_TRUE(before);
  EXPECT_DOUBLE_EQ(before->time_s, 0.0);
  expect_joints_near(*before, test::expected_joints(500, 0, 0));
  const auto after = dut.sample_at(42.0);
  ASSERT_TRUE(after);
  EXPECT_DOUBLE_EQ(after->time_s, 1.0);
  expect_joints_near(*after, test::expected_joints(900, -100, 20));
  EXPECT_THROW(dut.sample_at(std::nan("")), std::invalid_argument);
}

TEST(GloveReplaySource, FileWithoutWristUsesTheConfiguredPose) {
  ReplayOptions options;
  options.T_world_wrist.translation() = Eigen::Vector3d(0.0, 0.0, 0.5);
  // Columns in any order.
  auto dut = ReplaySource::from_csv_string("abd,time_s,b,a\n0,0,0,100\n10,1,0,300\n", "plain.csv",
                                           test::test_model(), options);
  EXPECT_FALSE(dut.has_wrist());
  const auto s = dut.sample_at(0.5);
  ASSERT_TRUE(s);
  expect_joints_near(*s, test::expected_joints(200, 0, 5));
  EXPECT_TRUE(s->T_world_wrist.isApprox(options.T_world_wrist, 1e-15));
}

TEST(GloveReplaySource, BadRowsAreRejectedCountedAndSkipped) {
  const std::string csv = std::string(kWristHeader) +
                          "0.0, 0, 0, 0, 0, 0, 0, 1, 100, 0, 0\n"    // 2 good
                          "0.1, 0, 0, 0, 0, 0, 0, 1, nan, 0, 0\n"    // 3 NaN
                          "0.2, 0, 0, 0, 0, 0, 0, 1, 100, inf, 0\n"  // 4 infinite
                          "0.3, 0, 0, 0, 0, 0, 0, 1, 1001, 0, 0\n"   // 5 out of range
                          "0.4, 0, 0, 0, 0, 0, 0, 1, 100, 0\n"       // 6 wrong count
                          "0.5, 0, 0, 0, 0, 0, 0, 1, 1x0, 0, 0\n"    // 7 malformed
                          "0.6, 0, 0, 0, 0, 0, 0, 2, 100, 0, 0\n"    // 8 non-unit quaternion
                          "\n"                                       // 9 blank: ignored
                          "1.0, 0, 0, 0, 0, 0, 0, 1, 300, 0, 0\r\n"  // 10 good (CRLF)
                          "1.0, 0, 0, 0, 0, 0, 0, 1, 500, 0, 0\n"    // 11 stale (same time)
                          "0.9, 0, 0, 0, 0, 0, 0, 1, 500, 0, 0\n"    // 12 stale (backwards)
                          "nan, 0, 0, 0, 0, 0, 0, 1, 500, 0, 0\n"    // 13 NaN time
                          "2.0, 0, 0, 0, 0, 0, 0, 1, 500, 0, 0\n";   // 14 good
  auto dut = ReplaySource::from_csv_string(csv, "bad_rows.csv", test::test_model());
  EXPECT_EQ(dut.num_rows(), 3U);
  const RejectCounts& r = dut.rejects();
  EXPECT_EQ(r.count(RejectReason::kNotANumber), 2U);
  EXPECT_EQ(r.count(RejectReason::kInfinite), 1U);
  EXPECT_EQ(r.count(RejectReason::kOutOfRange), 1U);
  EXPECT_EQ(r.count(RejectReason::kWrongChannelCount), 1U);
  EXPECT_EQ(r.count(RejectReason::kMalformed), 1U);
  EXPECT_EQ(r.count(RejectReason::kNonUnitQuaternion), 1U);
  EXPECT_EQ(r.count(RejectReason::kStale), 2U);
  EXPECT_EQ(r.total(), 9U);

  const auto& rows = dut.rejected_rows();
  ASSERT_EQ(rows.size(), 9U);
  EXPECT_EQ(rows[0].line, 3U);
  EXPECT_EQ(rows[0].rejection.detail, "channel 'a': NaN");
  EXPECT_EQ(rows[2].line, 5U);
  EXPECT_EQ(rows[2].rejection.detail, "channel 'a': raw 1001 outside [0, 1000]");
  EXPECT_EQ(rows[3].line, 6U);
  EXPECT_EQ(rows[3].rejection.detail, "10 fields, expected 11");
  EXPECT_EQ(rows[4].line, 7U);
  EXPECT_EQ(rows[4].rejection.detail, "column 9: '1x0' is not a number");
  EXPECT_EQ(rows[6].line, 11U);
  EXPECT_EQ(rows[6].rejection.reason, RejectReason::kStale);
  EXPECT_EQ(rows[8].line, 13U);
  EXPECT_EQ(rows[8].rejection.detail, "time_s: NaN");

  // Interpolation runs between the good rows only: t = 0.5 is half-way from
  // row 2 (raw a 100) to row 10 (raw a 300).
  const auto s = dut.sample_at(0.5);
  ASSERT_TRUE(s);
  expect_joints_near(*s, test::expected_joints(200, 0, 0));
  EXPECT_DOUBLE_EQ(dut.duration_s(), 2.0);
}

TEST(GloveReplaySource, BadHeaderNamesFileLineAndColumn) {
  const auto model = test::test_model();
  const test::TempFile unknown("glove_unknown_column.csv", "time_s,a,b,abd,foo\n0,1,1,1,1\n");
  EXPECT_EQ(error_of([&] { ReplaySource::from_csv_file(unknown.path(), model); }),
            unknown.path() +
                ":1: column 5 'foo': neither time_s, a wrist column nor a channel of calibration "
                "calib.yaml");
  EXPECT_EQ(error_of([&] { ReplaySource::from_csv_string("a,b,abd\n1,1,1\n", "x.csv", model); }),
            "x.csv:1: header has no time_s column");
  EXPECT_EQ(
      error_of([&] { ReplaySource::from_csv_string("time_s,a,abd\n0,1,1\n", "x.csv", model); }),
      "x.csv:1: header lacks calibration channel column(s) 'b'");
  EXPECT_EQ(error_of([&] {
              ReplaySource::from_csv_string("time_s,a,b,abd,a\n0,1,1,1,1\n", "x.csv", model);
            }),
            "x.csv:1: column 5 'a': duplicate column");
  EXPECT_EQ(error_of([&] {
              ReplaySource::from_csv_string("time_s,wrist_x,wrist_y,a,b,abd\n0,0,0,1,1,1\n",
                                            "x.csv", model);
            }),
            "x.csv:1: wrist columns must be all seven or none; missing wrist_z, wrist_qx, "
            "wrist_qy, wrist_qz, wrist_qw");
  EXPECT_EQ(error_of([&] { ReplaySource::from_csv_string("", "x.csv", model); }),
            "x.csv:1: expected a header row starting with time_s, got an empty line");
  EXPECT_EQ(error_of([&] { ReplaySource::from_csv_string("time_s,a,,b,abd\n", "x.csv", model); }),
            "x.csv:1: column 3: empty name");
  const std::string missing =
      error_of([&] { ReplaySource::from_csv_file("/nonexistent/rec.csv", model); });
  EXPECT_EQ(missing.rfind("/nonexistent/rec.csv: cannot read", 0), 0U) << missing;
}

TEST(GloveReplaySource, FileWithoutUsableRowsIsAnError) {
  EXPECT_EQ(error_of([] {
              ReplaySource::from_csv_string("time_s,a,b,abd\n0,2000,0,0\n0.1,nan,0,0\n", "x.csv",
                                            test::test_model());
            }),
            "x.csv: no usable data row; rejects: 2 rejected (1 not_a_number, 1 out_of_range); "
            "first at line 2: channel 'a': raw 2000 outside [0, 1000]");
  EXPECT_EQ(error_of([] {
              ReplaySource::from_csv_string("time_s,a,b,abd\n", "x.csv", test::test_model());
            }),
            "x.csv: no usable data row; rejects: none");
}

// A row at t = 1e300 made the glove publish nothing and exit 0 (the
// recording's duration overflowed its tick count).
TEST(GloveReplaySource, TimesBeyondTheBoundsAreRefusedNamingFileLineAndValue) {
  EXPECT_EQ(error_of([] {
              ReplaySource::from_csv_string("time_s,a,b,abd\n0,600,50,20\n1e300,600,50,20\n",
                                            "late.csv", test::test_model());
            }),
            "late.csv:3: time_s 1e+300 outside [-10000000000, 10000000000] s");
  EXPECT_EQ(error_of([] {
              ReplaySource::from_csv_string("time_s,a,b,abd\n0,600,50,20\n2e7,600,50,20\n",
                                            "long.csv", test::test_model());
            }),
            "long.csv:3: time_s 20000000 is 20000000 s after the first row's 0, beyond 10000000 "
            "s, the longest a recording may last");
  // Recordings stamped with the system clock are fine.
  auto dut = ReplaySource::from_csv_string(
      "time_s,a,b,abd\n1765900000.0,600,50,20\n1765900000.5,600,50,20\n", "unix.csv",
      test::test_model());
  EXPECT_DOUBLE_EQ(dut.duration_s(), 0.5);
}

TEST(GloveReplaySource, AcceptsAByteOrderMarkBeforeTheHeader) {
  auto dut = ReplaySource::from_csv_string("\xEF\xBB\xBFtime_s,a,b,abd\n0,600,50,20\n", "bom.csv",
                                           test::test_model());
  EXPECT_EQ(dut.num_rows(), 1U);
}

TEST(GloveReplaySource, SingleRowIsHeldForever) {
  auto dut = ReplaySource::from_csv_string("time_s,a,b,abd\n3.0,600,50,20\n", "one.csv",
                                           test::test_model());
  EXPECT_DOUBLE_EQ(dut.duration_s(), 0.0);
  const auto s = dut.sample_at(1.0);
  ASSERT_TRUE(s);
  expect_joints_near(*s, test::expected_joints(600, 50, 20));
}

}  // namespace
}  // namespace vdr::glove
