// The service skeleton: what every pipeline service relies on, checked with a
// real participant on its own domain.

#include <vdr/dds/dds.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;
// Test cases run as processes of their own, in parallel under ctest -j, on one
// domain: each has its own topic, so that none receives another's samples.
std::string topic_of_this_test() {
  return std::string("test/skeleton/") +
         testing::UnitTest::GetInstance()->current_test_info()->name();
}

// argv for Service::parse(), on the test's domain.
struct Argv {
  std::vector<std::string> args;
  std::vector<char*> pointers;
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    for (auto& s : args) pointers.push_back(s.data());
  }
  int argc() { return static_cast<int>(pointers.size()); }
  char** argv() { return pointers.data(); }
};

Argv service_args(std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"vdr-test", "--domain", std::to_string(VDR_TEST_DOMAIN), "--qos",
                                "lockstep"};
  args.insert(args.end(), extra.begin(), extra.end());
  return Argv(args);
}

msg::HandCommand command(std::uint64_t seq) {
  msg::HandCommand c;
  c.source_id("test");
  c.header().sequence_number(seq);
  return c;
}

// A writer of the test's topic in a participant of its own, as another process's would be.
struct Peer {
  dds::Participant participant{[] {
    dds::ParticipantConfig c;
    c.domain_id = VDR_TEST_DOMAIN;
    c.name = "peer";
    return c;
  }()};
  dds::Writer<msg::HandCommand> writer{participant, topic_of_this_test(), dds::QosClass::kLockstep};
};

TEST(ServiceSkeleton, InputsAreHandledOnTheServiceThreadInOrderAndDrainedAtTheEnd) {
  service::Service svc("test", "test");
  auto args = service_args();
  ASSERT_EQ(svc.parse(args.argc(), args.argv()), -1);
  std::vector<std::uint64_t> got;
  std::atomic<bool> other_thread{false};
  const auto main_thread = std::this_thread::get_id();
  std::string summary;
  constexpr std::uint64_t kCount = 300;
  Peer peer;
  const int code = svc.run([&] {
    service::Input<msg::HandCommand> in(svc, topic_of_this_test(), dds::QosClass::kLockstep,
                                        [&](const msg::HandCommand& c) {
                                          if (std::this_thread::get_id() != main_thread) {
                                            other_thread = true;
                                          }
                                          got.push_back(c.header().sequence_number());
                                        });
    svc.summary([&] {
      summary = "handled=" + std::to_string(got.size());
      return summary;
    });
    ASSERT_TRUE(peer.writer.wait_for_readers(1, 10s));
    // Half before spinning, half while it spins, and shutdown requested as
    // soon as the last is written: the drain at the end must take the rest.
    for (std::uint64_t i = 1; i <= kCount / 2; ++i) ASSERT_TRUE(peer.writer.write(command(i)));
    std::thread producer([&] {
      for (std::uint64_t i = kCount / 2 + 1; i <= kCount; ++i) peer.writer.write(command(i));
      peer.writer.wait_for_acknowledgments(30s);
      dds::request_shutdown();
    });
    svc.spin();
    producer.join();
  });
  EXPECT_EQ(code, 0);
  EXPECT_FALSE(other_thread);
  ASSERT_EQ(got.size(), kCount);
  for (std::uint64_t i = 0; i < kCount; ++i) EXPECT_EQ(got[i], i + 1);
  EXPECT_EQ(summary, "handled=" + std::to_string(kCount));
}

// argv with --qos stream, where --dispatch auto handles inputs inline.
Argv stream_args(std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"vdr-test", "--domain", std::to_string(VDR_TEST_DOMAIN), "--qos",
                                "stream"};
  args.insert(args.end(), extra.begin(), extra.end());
  return Argv(args);
}

TEST(ServiceSkeleton, InlineDispatchHandlesSamplesWhereTheyArriveInOrderNeverBesideItsOwnTasks) {
  service::Service svc("test", "test");
  auto args = stream_args();
  ASSERT_EQ(svc.parse(args.argc(), args.argv()), -1);
  ASSERT_TRUE(svc.inline_dispatch());
  std::vector<std::uint64_t> got;
  std::atomic<int> on_middleware_thread{0};
  std::atomic<bool> in_handler{false}, in_task{false};
  std::atomic<int> overlaps{0}, tasks{0};
  std::atomic<std::uint64_t> handled{0};
  const auto main_thread = std::this_thread::get_id();
  std::string summary;
  constexpr std::uint64_t kCount = 300;
  Peer peer;  // reliable, so that none is lost: the order and the count are the test
  const int code = svc.run([&] {
    service::Input<msg::HandCommand> in(svc, topic_of_this_test(), dds::QosClass::kLockstep,
                                        [&](const msg::HandCommand& c) {
                                          if (std::this_thread::get_id() != main_thread)
                                            ++on_middleware_thread;
                                          if (in_task) ++overlaps;
                                          in_handler = true;
                                          std::this_thread::sleep_for(50us);
                                          in_handler = false;
                                          got.push_back(c.header().sequence_number());
                                          ++handled;
                                        });
    std::atomic<int> matched{0};
    svc.every(1ms, [&] {
      if (in_handler) ++overlaps;
      in_task = true;
      ++tasks;
      // A status of the listened reader, under the dispatch lock: it takes the
      // reader's own mutex, which the middleware's thread holds as it delivers.
      matched = in.stats().matched_writers;
      std::this_thread::sleep_for(200us);
      in_task = false;
    });
    svc.summary([&] {
      summary = "handled=" + std::to_string(got.size());
      return summary;
    });
    ASSERT_TRUE(peer.writer.wait_for_readers(1, 10s));
    // Half before spinning (handled by spin() first, on this thread), half while it spins.
    for (std::uint64_t i = 1; i <= kCount / 2; ++i) ASSERT_TRUE(peer.writer.write(command(i)));
    ASSERT_TRUE(peer.writer.wait_for_acknowledgments(30s));
    std::thread producer([&] {
      // The first while spin() still drains the first half; each next one once
      // the last was handled, so that the receive thread finds the lock free
      // unless a periodic task holds it.
      for (std::uint64_t i = kCount / 2 + 1; i <= kCount; ++i) {
        peer.writer.write(command(i));
        for (int k = 0; k < 20000 && handled < i; ++k) std::this_thread::sleep_for(50us);
      }
      peer.writer.wait_for_acknowledgments(30s);
      // Acknowledged is received, not yet handled: the handler may still be at the last one.
      for (int i = 0; i < 1000 && handled < kCount; ++i) std::this_thread::sleep_for(5ms);
      dds::request_shutdown();
    });
    svc.spin();
    producer.join();
    EXPECT_EQ(matched.load(), 1);
  });
  EXPECT_EQ(code, 0);
  ASSERT_EQ(got.size(), kCount);
  for (std::uint64_t i = 0; i < kCount; ++i) EXPECT_EQ(got[i], i + 1);
  EXPECT_GE(on_middleware_thread.load(), 1) << "nothing was handled on the receive thread";
  EXPECT_GT(tasks.load(), 0);
  EXPECT_EQ(overlaps.load(), 0) << "a handler ran beside a periodic task";
  EXPECT_EQ(summary, "handled=" + std::to_string(kCount));
}

TEST(ServiceSkeleton, InlineDispatchIsRefusedWhereAHandlerCouldBlockTheReceiveThread) {
  const auto run_with = [](std::vector<std::string> argv, const std::string& blocking) {
    service::Service svc("test", "test");
    Argv args(std::move(argv));
    EXPECT_EQ(svc.parse(args.argc(), args.argv()), -1);
    if (!blocking.empty()) svc.handlers_may_block(blocking);
    testing::internal::CaptureStderr();
    bool inline_dispatch = false;
    const int code = svc.run([&] {
      service::Input<msg::HandCommand> in(svc, topic_of_this_test(), dds::QosClass::kLockstep,
                                          [](const msg::HandCommand&) {});
      inline_dispatch = svc.inline_dispatch();
    });
    return std::make_tuple(code, inline_dispatch, testing::internal::GetCapturedStderr());
  };
  const std::string domain = std::to_string(VDR_TEST_DOMAIN);
  {
    auto [code, inl, err] =
        run_with({"vdr-test", "--domain", domain, "--qos", "lockstep", "--dispatch", "inline"}, "");
    EXPECT_EQ(code, 1);
    EXPECT_NE(err.find("--dispatch inline: its handlers would block the receive thread: --qos "
                       "lockstep (a reliable write may wait for acknowledgements)"),
              std::string::npos)
        << err;
  }
  {
    auto [code, inl, err] = run_with(
        {"vdr-test", "--domain", domain, "--qos", "stream", "--dispatch", "inline"}, "it waits");
    EXPECT_EQ(code, 1);
    EXPECT_NE(err.find("would block the receive thread: it waits"), std::string::npos) << err;
  }
  {
    auto [code, inl, err] =
        run_with({"vdr-test", "--domain", domain, "--qos", "stream"}, "it waits");
    EXPECT_EQ(code, 0) << err;
    EXPECT_FALSE(inl) << "auto must keep a blocking handler on the service's thread";
  }
  {
    auto [code, inl, err] = run_with({"vdr-test", "--domain", domain, "--qos", "lockstep"}, "");
    EXPECT_EQ(code, 0) << err;
    EXPECT_FALSE(inl);
  }
  {
    auto [code, inl, err] =
        run_with({"vdr-test", "--domain", domain, "--qos", "stream", "--dispatch", "thread"}, "");
    EXPECT_EQ(code, 0) << err;
    EXPECT_FALSE(inl);
  }
  {
    auto [code, inl, err] = run_with({"vdr-test", "--domain", domain, "--qos", "stream"}, "");
    EXPECT_EQ(code, 0) << err;
    EXPECT_TRUE(inl);
  }
  {
    // vdr-compose's services: auto keeps their inputs on their own threads.
    service::prefer_thread_dispatch();
    auto [code, inl, err] = run_with({"vdr-test", "--domain", domain, "--qos", "stream"}, "");
    EXPECT_EQ(code, 0) << err;
    EXPECT_FALSE(inl);
  }
}

TEST(ServiceSkeleton, AListenersExceptionStopsTheServiceWithAMessage) {
  service::Service svc("test", "test");
  auto args = service_args();
  ASSERT_EQ(svc.parse(args.argc(), args.argv()), -1);
  Peer peer;
  testing::internal::CaptureStderr();
  const int code = svc.run([&] {
    service::Listener<msg::HandCommand> l(svc, topic_of_this_test(), dds::QosClass::kLockstep,
                                          [](const msg::HandCommand& c, const dds::SampleInfo&) {
                                            if (c.header().sequence_number() == 3) {
                                              throw std::runtime_error("sample 3 is bad");
                                            }
                                          });
    ASSERT_TRUE(peer.writer.wait_for_readers(1, 10s));
    for (std::uint64_t i = 1; i <= 5; ++i) ASSERT_TRUE(peer.writer.write(command(i)));
    svc.spin();  // no shutdown is ever requested: only the failure can end it
  });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_NE(
      err.find("[vdr-test] error: handling a sample of "
               "test/skeleton/AListenersExceptionStopsTheServiceWithAMessage: sample 3 is bad"),
      std::string::npos)
      << err;
  EXPECT_FALSE(dds::shutdown_requested());
}

TEST(ServiceSkeleton, AnInputHandlersExceptionStopsTheServiceWithAMessage) {
  service::Service svc("test", "test");
  auto args = service_args();
  ASSERT_EQ(svc.parse(args.argc(), args.argv()), -1);
  Peer peer;
  testing::internal::CaptureStderr();
  const int code = svc.run([&] {
    service::Input<msg::HandCommand> in(
        svc, topic_of_this_test(), dds::QosClass::kLockstep,
        [](const msg::HandCommand&) { throw std::invalid_argument("cannot handle this"); });
    ASSERT_TRUE(peer.writer.wait_for_readers(1, 10s));
    ASSERT_TRUE(peer.writer.write(command(1)));
    svc.spin();
  });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("[vdr-test] error: cannot handle this"), std::string::npos) << err;
}

TEST(ServiceSkeleton, AnInlineHandlersExceptionStopsTheServiceWithAMessage) {
  service::Service svc("test", "test");
  auto args = stream_args();
  ASSERT_EQ(svc.parse(args.argc(), args.argv()), -1);
  Peer peer;
  testing::internal::CaptureStderr();
  std::atomic<int> calls{0};
  const int code = svc.run([&] {
    service::Input<msg::HandCommand> in(svc, topic_of_this_test(), dds::QosClass::kLockstep,
                                        [&](const msg::HandCommand&) {
                                          ++calls;
                                          throw std::invalid_argument("cannot handle this");
                                        });
    ASSERT_TRUE(peer.writer.wait_for_readers(1, 10s));
    std::thread producer([&] {
      // After spin() began: handled on the receive thread.
      std::this_thread::sleep_for(200ms);
      for (std::uint64_t i = 1; i <= 3; ++i) peer.writer.write(command(i));
    });
    struct Join {
      std::thread& t;
      ~Join() { t.join(); }
    } join{producer};
    svc.spin();  // no shutdown is ever requested: only the failure can end it
  });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("[vdr-test] error: handling a sample of "
                     "test/skeleton/AnInlineHandlersExceptionStopsTheServiceWithAMessage: cannot "
                     "handle this"),
            std::string::npos)
      << err;
  EXPECT_EQ(calls.load(), 1) << "nothing is handled after a handler failed";
}

TEST(ServiceSkeleton, ShutdownWakesAWaitSetWithoutPolling) {
  // The wait is for ten minutes and the test's ctest timeout (120 s) is shorter: only
  // the guard condition can end it in time.
  dds::WaitSet waitset;
  std::thread requester([] {
    std::this_thread::sleep_for(100ms);
    dds::request_shutdown();
  });
  EXPECT_TRUE(waitset.wait(std::chrono::minutes(10)));
  requester.join();
  // Once requested, every later wait returns at once too.
  dds::WaitSet later;
  EXPECT_TRUE(later.wait(std::chrono::minutes(10)));
}

TEST(ServiceSkeleton, ATopicsClassComesFromTheTopicList) {
  service::Service svc("test", "test");
  auto args = service_args();  // --qos lockstep
  ASSERT_EQ(svc.parse(args.argc(), args.argv()), -1);
  EXPECT_EQ(svc.qos_of(topics::kHandState), dds::QosClass::kLockstep);
  EXPECT_EQ(svc.qos_of(topics::kObjectState), dds::QosClass::kState);
  EXPECT_EQ(svc.qos_of(topics::kGraspEvent), dds::QosClass::kEvent);
  EXPECT_THROW(svc.qos_of("vdr/NoSuchTopic"), std::invalid_argument);
}

TEST(ServiceSkeleton, HelpAndBadOptionsGiveTheirExitCodes) {
  {
    service::Service svc("test", "A test service.");
    Argv help({"vdr-test", "--help"});
    testing::internal::CaptureStdout();
    EXPECT_EQ(svc.parse(help.argc(), help.argv()), 0);
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_NE(out.find("A test service."), std::string::npos) << out;
    EXPECT_NE(out.find("--domain"), std::string::npos) << out;
  }
  {
    service::Service svc("test", "A test service.");
    Argv bad({"vdr-test", "--no-such-option"});
    testing::internal::CaptureStderr();
    EXPECT_EQ(svc.parse(bad.argc(), bad.argv()), 2);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("no-such-option"), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace vdr
