// The per-client queues: latest frame per channel, events queued, the
// oldest dropped beyond the limit and counted for that client only; the
// hub's subscriptions, latched frames and counters.

#include <vdr/viz/channels.hpp>
#include <vdr/viz/hub.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>

namespace vdr::viz {
namespace {

constexpr std::uint32_t kState = 1;  // coalesced, latched
constexpr std::uint32_t kOther = 2;  // coalesced, not latched
constexpr std::uint32_t kEvent = 3;  // queued

OutgoingFrame frame(std::uint32_t channel, std::uint64_t stamp) {
  return {channel, 0, stamp, std::make_shared<const std::string>(std::to_string(stamp))};
}

std::vector<HubChannel> test_channels() {
  HubChannel state;
  state.channel.id = kState;
  state.channel.topic = "/state";
  state.latched = true;
  HubChannel other;
  other.channel.id = kOther;
  other.channel.topic = "/other";
  HubChannel event;
  event.channel.id = kEvent;
  event.channel.topic = "/event";
  event.coalesce = false;
  return {state, other, event};
}

std::vector<std::string> payloads(const std::vector<OutgoingFrame>& frames) {
  std::vector<std::string> out;
  for (const auto& f : frames) out.push_back(*f.payload);
  return out;
}

TEST(VizClientQueue, NewerFrameReplacesTheWaitingOneAndGoesToTheBack) {
  ClientQueue dut(8);
  dut.push(frame(kState, 1), true);
  dut.push(frame(kOther, 2), true);
  dut.push(frame(kState, 3), true);
  std::vector<OutgoingFrame> out;
  EXPECT_EQ(dut.take_all(out), 2u);
  EXPECT_EQ(payloads(out), (std::vector<std::string>{"2", "3"}));
  EXPECT_EQ(dut.replaced(), 1u);
  EXPECT_EQ(dut.dropped(), 0u);
  EXPECT_EQ(dut.pushed(), 3u);
  EXPECT_EQ(dut.size(), 0u);
}

TEST(VizClientQueue, EventsAllQueueInOrder) {
  ClientQueue dut(8);
  for (std::uint64_t i = 1; i <= 5; ++i) dut.push(frame(kEvent, i), false);
  std::vector<OutgoingFrame> out;
  dut.take_all(out);
  EXPECT_EQ(payloads(out), (std::vector<std::string>{"1", "2", "3", "4", "5"}));
  EXPECT_EQ(dut.replaced(), 0u);
}

TEST(VizClientQueue, BeyondTheLimitTheOldestAreDroppedAndCounted) {
  ClientQueue dut(3);
  for (std::uint64_t i = 1; i <= 7; ++i) dut.push(frame(kEvent, i), false);
  EXPECT_EQ(dut.size(), 3u);
  EXPECT_EQ(dut.dropped(), 4u);
  std::vector<OutgoingFrame> out;
  dut.take_all(out);
  EXPECT_EQ(payloads(out), (std::vector<std::string>{"5", "6", "7"}));
}

TEST(VizClientQueue, OverflowDropsTheStalestFrameNotTheNewestState) {
  ClientQueue dut(2);
  dut.push(frame(kState, 1), true);
  dut.push(frame(kEvent, 2), false);
  dut.push(frame(kState, 3), true);   // replaces 1, now the newest
  dut.push(frame(kEvent, 4), false);  // overflow: 2 is the oldest
  std::vector<OutgoingFrame> out;
  dut.take_all(out);
  EXPECT_EQ(payloads(out), (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(dut.dropped(), 1u);
  EXPECT_EQ(dut.replaced(), 1u);
}

TEST(VizClientQueue, DiscardChannelIsNotADrop) {
  ClientQueue dut(8);
  dut.push(frame(kEvent, 1), false);
  dut.push(frame(kState, 2), true);
  dut.push(frame(kEvent, 3), false);
  dut.discard_channel(kEvent);
  EXPECT_EQ(dut.size(), 1u);
  EXPECT_EQ(dut.dropped(), 0u);
}

TEST(VizClientQueue, ZeroLimitIsRefused) { EXPECT_THROW(ClientQueue(0), std::invalid_argument); }

TEST(VizHub, RefusesDuplicateChannelIdsAndZeroLimit) {
  auto channels = test_channels();
  EXPECT_THROW(Hub(channels, 0), std::invalid_argument);
  channels[1].channel.id = kState;
  EXPECT_THROW(Hub(channels, 4), std::invalid_argument);
}

TEST(VizHub, FramesGoOnlyToSubscribersWithTheirSubscriptionIds) {
  Hub dut(test_channels(), 16);
  const auto a = dut.add_client("a");
  const auto b = dut.add_client("b");
  dut.subscribe(a, 10, kOther);
  dut.subscribe(b, 20, kOther);
  dut.subscribe(b, 21, kEvent);
  dut.publish(kOther, 5, "x");
  dut.publish(kEvent, 6, "e");
  std::vector<OutgoingFrame> fa, fb;
  dut.take_round(a, fa);
  dut.take_round(b, fb);
  ASSERT_EQ(fa.size(), 1u);
  EXPECT_EQ(fa[0].subscription_id, 10u);
  EXPECT_EQ(fa[0].timestamp_ns, 5u);
  ASSERT_EQ(fb.size(), 2u);
  EXPECT_EQ(fb[0].subscription_id, 20u);
  EXPECT_EQ(fb[1].subscription_id, 21u);
  EXPECT_EQ(*fb[1].payload, "e");
  // One payload, shared.
  EXPECT_EQ(fa[0].payload.get(), fb[0].payload.get());
}

TEST(VizHub, SubscribeErrorsNameTheProblem) {
  Hub dut(test_channels(), 4);
  const auto a = dut.add_client("a");
  dut.subscribe(a, 1, kState);
  try {
    dut.subscribe(a, 2, 99);
    FAIL();
  } catch (const HubError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown channel 99");
  }
  try {
    dut.subscribe(a, 1, kOther);
    FAIL();
  } catch (const HubError& e) {
    EXPECT_EQ(std::string(e.what()), "subscription id 1 is already in use");
  }
  try {
    dut.subscribe(a, 3, kState);
    FAIL();
  } catch (const HubError& e) {
    EXPECT_NE(std::string(e.what()).find("already subscribed to channel 1 ('/state')"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(dut.unsubscribe(a, 42), HubError);
  EXPECT_THROW(dut.subscribe(12345, 1, kState), HubError);
  EXPECT_THROW(dut.publish(99, 0, "x"), std::invalid_argument);
}

TEST(VizHub, LatchedFrameReachesANewSubscriberAtOnce) {
  Hub dut(test_channels(), 4);
  EXPECT_TRUE(dut.wanted(kState));   // latched: kept for later subscribers
  EXPECT_FALSE(dut.wanted(kOther));  // nobody listens
  dut.publish(kState, 1, "old");
  dut.publish(kState, 2, "new");
  dut.publish(kOther, 3, "lost");
  const auto a = dut.add_client("a");
  dut.subscribe(a, 5, kState);
  dut.subscribe(a, 6, kOther);
  std::vector<OutgoingFrame> out;
  dut.take_round(a, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(*out[0].payload, "new");
  EXPECT_EQ(out[0].subscription_id, 5u);
  EXPECT_EQ(out[0].timestamp_ns, 2u);
  EXPECT_TRUE(dut.wanted(kOther));
}

TEST(VizHub, UnsubscribeStopsFramesAndDiscardsWaitingOnes) {
  Hub dut(test_channels(), 8);
  const auto a = dut.add_client("a");
  dut.subscribe(a, 1, kEvent);
  dut.publish(kEvent, 1, "e1");
  dut.unsubscribe(a, 1);
  dut.publish(kEvent, 2, "e2");
  std::vector<OutgoingFrame> out;
  EXPECT_EQ(dut.take_round(a, out), 0u);
  EXPECT_FALSE(dut.wanted(kEvent));
  // The id may be used again.
  dut.subscribe(a, 1, kEvent);
  dut.publish(kEvent, 3, "e3");
  EXPECT_EQ(dut.take_round(a, out), 1u);
}

TEST(VizHub, AClientThatNeverTakesFillsOnlyItsOwnQueue) {
  Hub dut(test_channels(), 4);
  const auto stalled = dut.add_client("stalled");
  const auto reader = dut.add_client("reader");
  for (const auto c : {stalled, reader}) {
    dut.subscribe(c, 1, kState);
    dut.subscribe(c, 2, kEvent);
  }
  std::vector<OutgoingFrame> out;
  std::size_t received = 0;
  for (std::uint64_t i = 1; i <= 100; ++i) {
    dut.publish(kState, i, "s" + std::to_string(i));
    dut.publish(kEvent, i, "e" + std::to_string(i));
    if (i % 2 == 0) {  // the reader takes a round every second sample
      out.clear();
      received += dut.take_round(reader, out);
    }
  }
  const auto stats = dut.stats();
  ASSERT_EQ(stats.size(), 2u);
  const ClientStats& s = stats[0].id == stalled ? stats[0] : stats[1];
  const ClientStats& r = stats[0].id == reader ? stats[0] : stats[1];
  // Every state but the first replaced the waiting one; the events beyond
  // the limit were dropped, oldest first.
  EXPECT_EQ(s.queued, 4u);
  EXPECT_EQ(s.replaced, 99u);
  EXPECT_EQ(s.dropped, 97u);
  EXPECT_EQ(s.pushed, s.replaced + s.dropped + s.queued);
  EXPECT_EQ(r.dropped, 0u);
  EXPECT_EQ(r.queued, 0u);
  EXPECT_EQ(r.rounds, 50u);
  EXPECT_EQ(received, 150u);  // per round: the latest state and both events
  // The reader's last round ended with the newest of each.
  EXPECT_EQ(*out.back().payload, "e100");
}

TEST(VizHub, CountersAddUpAcrossThreadsAndRemovedClients) {
  Hub dut(channel_table(), 8);
  std::vector<std::uint64_t> clients;
  for (int i = 0; i < 3; ++i) {
    clients.push_back(dut.add_client("c" + std::to_string(i)));
    for (const auto& c : dut.channels()) dut.subscribe(clients.back(), c.channel.id, c.channel.id);
  }
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> taken{0};
  std::thread sender([&] {
    std::vector<OutgoingFrame> out;
    while (!done) {
      out.clear();
      taken += dut.take_round(clients[0], out);
      dut.record_sent(clients[0], out.size(), out.size());
    }
  });
  std::vector<std::thread> publishers;
  for (int p = 0; p < 2; ++p) {
    publishers.emplace_back([&, p] {
      std::mt19937 rng(1234 + p);
      std::uniform_int_distribution<std::uint32_t> channel(1, 9);
      for (int i = 0; i < 5000; ++i) dut.publish(channel(rng), i, "x");
    });
  }
  for (auto& t : publishers) t.join();
  done = true;
  sender.join();
  std::vector<OutgoingFrame> rest;
  taken += dut.take_round(clients[0], rest);
  const auto stats = dut.stats();
  std::uint64_t replaced = 0, dropped = 0;
  for (const auto& s : stats) {
    EXPECT_EQ(s.pushed, 10000u) << s.remote;
    if (s.id != clients[0]) {
      EXPECT_EQ(s.pushed, s.replaced + s.dropped + s.queued) << s.remote;
    }
    replaced += s.replaced;
    dropped += s.dropped;
  }
  const ClientStats& first = stats[0];
  EXPECT_EQ(first.pushed, first.replaced + first.dropped + taken);
  dut.remove_client(clients[1]);
  const HubTotals t = dut.totals();
  EXPECT_EQ(t.clients, 3u);
  EXPECT_EQ(t.published, 10000u);
  EXPECT_EQ(t.replaced, replaced);
  EXPECT_EQ(t.dropped, dropped);
  EXPECT_EQ(dut.stats().size(), 2u);
}

}  // namespace
}  // namespace vdr::viz
