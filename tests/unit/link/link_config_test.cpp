// The space link without a network: presets, parsing and its errors, the
// environment fallbacks, and the LinkModel's delay, jitter, loss, bandwidth
// and ordering, on a simulated clock.

#include <vdr/link/link.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace vdr::link {
namespace {

using Clock = LinkModel::Clock;
using std::chrono::duration;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return duration<double>(b - a).count();
}

Clock::time_point at(double s) {
  return Clock::time_point{} +
         std::chrono::duration_cast<Clock::duration>(duration<double>(1000.0 + s));
}

// The text of the LinkError `text` raises, or "" when it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_link_config(text);
  } catch (const LinkError& e) {
    return e.what();
  }
  return "";
}

TEST(LinkConfig, PresetsHaveTheDocumentedDelays) {
  EXPECT_TRUE(is_transparent(link_preset(LinkPreset::kNone)));
  EXPECT_DOUBLE_EQ(link_preset(LinkPreset::kGeo).one_way_delay_s, 0.27);
  EXPECT_DOUBLE_EQ(link_preset(LinkPreset::kIss).one_way_delay_s, 0.5);
  EXPECT_DOUBLE_EQ(link_preset(LinkPreset::kMoon).one_way_delay_s, 1.28);
  EXPECT_DOUBLE_EQ(link_preset(LinkPreset::kEtsvii).one_way_delay_s, 3.5);
  for (const auto preset : {LinkPreset::kNone, LinkPreset::kGeo, LinkPreset::kIss,
                            LinkPreset::kMoon, LinkPreset::kEtsvii}) {
    const LinkConfig c = link_preset(preset);
    EXPECT_NO_THROW(validate(c, to_string(preset)));
    EXPECT_EQ(link_preset_from_string(to_string(preset)), preset);
    const LinkConfig parsed = parse_link_config(std::string(to_string(preset)));
    EXPECT_DOUBLE_EQ(parsed.one_way_delay_s, c.one_way_delay_s);
    EXPECT_DOUBLE_EQ(parsed.jitter_s, c.jitter_s);
    EXPECT_DOUBLE_EQ(parsed.loss, c.loss);
    if (preset != LinkPreset::kNone) {
      EXPECT_GT(c.jitter_s, 0.0);
      EXPECT_GT(c.loss, 0.0);
      EXPECT_LT(c.loss, 0.05);
    }
  }
  EXPECT_FALSE(link_preset_from_string("mars"));
}

TEST(LinkConfig, ParsesCustomValuesAndOverrides) {
  const LinkConfig dut = parse_link_config("custom:delay=0.3,jitter=0.02,loss=0.1,bw=1e6");
  EXPECT_DOUBLE_EQ(dut.one_way_delay_s, 0.3);
  EXPECT_DOUBLE_EQ(dut.jitter_s, 0.02);
  EXPECT_DOUBLE_EQ(dut.loss, 0.1);
  EXPECT_DOUBLE_EQ(dut.bandwidth_bps, 1e6);

  const LinkConfig moon = parse_link_config(" moon : loss=0.1 , seed=42 ");
  EXPECT_DOUBLE_EQ(moon.one_way_delay_s, 1.28);
  EXPECT_DOUBLE_EQ(moon.loss, 0.1);
  EXPECT_EQ(moon.seed, 42u);

  const LinkConfig custom = parse_link_config("custom:delay=0.25,queue=0.5,bw=2e5,seed=9");
  const LinkConfig back = parse_link_config(to_string(custom));
  EXPECT_DOUBLE_EQ(back.one_way_delay_s, custom.one_way_delay_s);
  EXPECT_DOUBLE_EQ(back.jitter_s, custom.jitter_s);
  EXPECT_DOUBLE_EQ(back.loss, custom.loss);
  EXPECT_DOUBLE_EQ(back.bandwidth_bps, custom.bandwidth_bps);
  EXPECT_DOUBLE_EQ(back.max_queue_s, custom.max_queue_s);
  EXPECT_EQ(back.seed, custom.seed);
}

TEST(LinkConfig, ErrorsNameTheTextAndWhatIsWrong) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases{
      {"", "empty"},
      {"mars", "unknown preset 'mars'"},
      {"custom:dly=1", "unknown key 'dly'"},
      {"custom:delay", "'delay' is not key=value"},
      {"custom:delay=abc", "delay expects a number, got 'abc'"},
      {"custom:delay=nan", "delay expects a number, got 'nan'"},
      {"custom:delay=1e999", "delay expects a number"},
      {"custom:delay=0.1,delay=0.2", "key 'delay' given twice"},
      {"custom:loss=1.5", "loss = 1.5 is out of range"},
      {"custom:delay=-1", "delay = -1 is out of range"},
      {"custom:bw=-5", "bw = -5 is out of range"},
      {"custom:queue=0", "queue = 0 is out of range"},
      {"custom:delay=0.1,jitter=0.2", "jitter 0.2 s exceeds the one-way delay 0.1 s"},
      {"custom:seed=-1", "seed expects an unsigned integer, got '-1'"},
      {"custom:", "nothing after ':'"},
      {"custom:delay=0.1,,loss=0.1", "empty item"},
  };
  for (const auto& c : cases) {
    const std::string what = parse_error(c.text);
    EXPECT_NE(what.find("link '" + c.text + "'"), std::string::npos) << c.text << ": " << what;
    EXPECT_NE(what.find(c.expected), std::string::npos) << c.text << ": " << what;
  }
}

class LinkSetupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("VDR_LINK");
    ::unsetenv("VDR_SEGMENT");
  }
  void TearDown() override { SetUp(); }

  // `dut` puts the participant in `segment` behind a link of `delay_s` one way.
  static void expect_setup(const LinkSetup& dut, LinkSegment segment, double delay_s) {
    ASSERT_TRUE(dut.segment);
    EXPECT_EQ(*dut.segment, segment);
    ASSERT_TRUE(dut.link);
    EXPECT_DOUBLE_EQ(dut.link->one_way_delay_s, delay_s);
  }
};

TEST_F(LinkSetupTest, ExplicitValuesWinOverTheEnvironment) {
  ::setenv("VDR_LINK", "geo", 1);
  ::setenv("VDR_SEGMENT", "space", 1);
  expect_setup(resolve_link_setup(parse_link_config("moon"), "ground"), LinkSegment::kGround, 1.28);
}

TEST_F(LinkSetupTest, EnvironmentIsTheFallback) {
  ::setenv("VDR_LINK", "iss", 1);
  ::setenv("VDR_SEGMENT", "space", 1);
  expect_setup(resolve_link_setup(std::nullopt, ""), LinkSegment::kSpace, 0.5);
}

TEST_F(LinkSetupTest, NoSegmentMeansOutsideTheLink) {
  ::setenv("VDR_LINK", "moon", 1);
  const LinkSetup tool = resolve_link_setup(std::nullopt, "");
  EXPECT_FALSE(tool.segment);
  EXPECT_FALSE(tool.link);
  // Explicitly asking for a link without a segment would silently do nothing.
  EXPECT_THROW(resolve_link_setup(parse_link_config("moon"), ""), LinkError);
  // A transparent link needs no segment and installs nothing.
  const LinkSetup none = resolve_link_setup(parse_link_config("none"), "ground");
  EXPECT_TRUE(none.segment);
  EXPECT_FALSE(none.link);
}

TEST_F(LinkSetupTest, BadEnvironmentNamesTheVariable) {
  ::setenv("VDR_SEGMENT", "orbit", 1);
  try {
    resolve_link_setup(std::nullopt, "");
    FAIL() << "VDR_SEGMENT=orbit accepted";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("VDR_SEGMENT='orbit': expected ground or space"),
              std::string::npos)
        << e.what();
  }
  ::setenv("VDR_SEGMENT", "ground", 1);
  ::setenv("VDR_LINK", "custom:loss=2", 1);
  try {
    resolve_link_setup(std::nullopt, "");
    FAIL() << "VDR_LINK with loss 2 accepted";
  } catch (const LinkError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("VDR_LINK: link 'custom:loss=2'"), std::string::npos) << what;
    EXPECT_NE(what.find("loss = 2 is out of range"), std::string::npos) << what;
  }
  LinkConfig nan_delay;
  nan_delay.one_way_delay_s = std::nan("");
  EXPECT_THROW(resolve_link_setup(nan_delay, "ground"), LinkError);
}

TEST(LinkModel, DelayOnlyIsExact) {
  LinkModel dut(parse_link_config("custom:delay=0.27"), 1);
  for (int i = 0; i < 100; ++i) {
    const auto now = at(0.01 * i);
    const auto due = dut.admit(now, 200);
    ASSERT_TRUE(due);
    EXPECT_NEAR(seconds_between(now, *due), 0.27, 1e-9);
  }
  EXPECT_EQ(dut.stats().delivered, 100u);
}

TEST(LinkModel, JitterIsUniformWithinBounds) {
  constexpr double kDelay = 0.5;
  constexpr double kJitter = 0.05;
  LinkModel dut(parse_link_config("custom:delay=0.5,jitter=0.05"), 1);
  constexpr int kCount = 20000;
  double sum = 0.0;
  int below_center = 0;
  double lowest = 1e9;
  double highest = -1e9;
  for (int i = 0; i < kCount; ++i) {
    // One second apart: the no-reordering rule never applies.
    const auto now = at(1.0 * i);
    const auto due = dut.admit(now, 100);
    ASSERT_TRUE(due);
    const double d = seconds_between(now, *due);
    ASSERT_GE(d, kDelay - kJitter - 1e-9);
    ASSERT_LE(d, kDelay + kJitter + 1e-9);
    sum += d;
    below_center += d < kDelay ? 1 : 0;
    lowest = std::min(lowest, d);
    highest = std::max(highest, d);
  }
  EXPECT_NEAR(sum / kCount, kDelay, 0.002);
  EXPECT_NEAR(static_cast<double>(below_center) / kCount, 0.5, 0.02);
  EXPECT_LT(lowest, kDelay - 0.99 * kJitter);
  EXPECT_GT(highest, kDelay + 0.99 * kJitter);
}

TEST(LinkModel, NeverReordersAndKeepsTheBounds) {
  LinkModel dut(parse_link_config("custom:delay=0.2,jitter=0.01"), 3);
  Clock::time_point previous{};
  int held_back = 0;
  for (int i = 0; i < 5000; ++i) {
    const auto now = at(0.001 * i);
    const auto due = dut.admit(now, 100);
    ASSERT_TRUE(due);
    ASSERT_GE(*due, previous);
    const double d = seconds_between(now, *due);
    ASSERT_GE(d, 0.19 - 1e-9);
    ASSERT_LE(d, 0.21 + 1e-9);
    if (i > 0 && *due == previous) ++held_back;
    previous = *due;
  }
  EXPECT_GT(held_back, 0) << "1 ms spacing with 10 ms jitter must hold some datagrams back";
}

TEST(LinkModel, LossRateAndReproducibility) {
  const LinkConfig config = parse_link_config("custom:loss=0.2,seed=7");
  LinkModel dut(config, 99);
  LinkModel same(config, 99);
  LinkModel other_stream(config, 100);
  constexpr int kCount = 100000;
  int lost = 0;
  int differs = 0;
  for (int i = 0; i < kCount; ++i) {
    const auto now = at(0.0001 * i);
    const bool a = dut.admit(now, 64).has_value();
    EXPECT_EQ(a, same.admit(now, 64).has_value());
    differs += a != other_stream.admit(now, 64).has_value() ? 1 : 0;
    lost += a ? 0 : 1;
  }
  EXPECT_NEAR(static_cast<double>(lost) / kCount, 0.2, 0.005);
  EXPECT_EQ(dut.stats().lost, static_cast<std::uint64_t>(lost));
  EXPECT_GT(differs, kCount / 10) << "another stream seed must draw another sequence";

  LinkModel all(parse_link_config("custom:loss=1"), 1);
  LinkModel none(parse_link_config("custom:loss=0"), 1);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(all.admit(at(i), 10));
    EXPECT_TRUE(none.admit(at(i), 10));
  }
}

TEST(LinkModel, BandwidthPacesAndTailDrops) {
  // 1 Mbit/s: a 972-octet datagram plus 28 octets of headers takes 8 ms.
  LinkModel dut(parse_link_config("custom:delay=0.1,bw=1e6,queue=0.1"), 1);
  const auto t0 = at(0.0);
  std::vector<double> due_s;
  for (int i = 0; i < 20; ++i) {
    const auto due = dut.admit(t0, 972);
    if (due) due_s.push_back(seconds_between(t0, *due));
  }
  // Datagrams wait at most 0.1 s for the transmitter: 1 + floor(0.1 / 0.008) = 13 pass.
  ASSERT_EQ(due_s.size(), 13u);
  EXPECT_EQ(dut.stats().overflowed, 7u);
  for (std::size_t i = 0; i < due_s.size(); ++i) {
    EXPECT_NEAR(due_s[i], 0.1 + 0.008 * static_cast<double>(i + 1), 1e-9) << i;
  }
  // Once the queue drained, a datagram only pays its own transmission time.
  const auto later = at(10.0);
  const auto due = dut.admit(later, 972);
  ASSERT_TRUE(due);
  EXPECT_NEAR(seconds_between(later, *due), 0.108, 1e-9);
}

TEST(LinkSegment, Names) {
  EXPECT_EQ(link_segment_from_string("ground"), LinkSegment::kGround);
  EXPECT_EQ(link_segment_from_string("space"), LinkSegment::kSpace);
  EXPECT_FALSE(link_segment_from_string("Ground"));
  EXPECT_EQ(to_string(LinkSegment::kSpace), "space");
}

}  // namespace
}  // namespace vdr::link
