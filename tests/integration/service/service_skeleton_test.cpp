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
