// DDS Security end to end (docs/security.md): the material of
// deploy/security/vdr-pki, real vdr-kinematics processes, security-probe
// processes with chosen identities (or none), and a raw capture of the wire.
// One process per participant; the test's own reader (identity "watcher",
// role observer) sees what the secured system publishes.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace vdr {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

const std::string kBin = VDR_BIN_DIR;
const std::string kModel = std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf";
// A joint of every HandCommand the probes write (and of every HandState).
const std::string kJointName = "thumb_cmc_abduction";
// Probe commands that may move the hand start here; the unauthenticated probe's start at 1.
constexpr std::uint64_t kAllowedFirstSequence = 1000000;

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int run_to_end(const std::vector<std::string>& argv, const std::string& log,
               std::chrono::seconds timeout = 60s) {
  test::Process p(argv, log);
  const auto status = p.wait(timeout);
  EXPECT_TRUE(status.has_value()) << argv[0] << " did not end:\n" << p.log();
  return status.value_or(-1);
}

// The PKI of the tests, made once: the services, the test's watcher, and an
// intruder with a valid identity but the monitor's (observer) permissions.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::make_temp_dir("vdr-security-test");
    pki_ = dir_ + "/pki";
    const int status = run_to_end(
        {"/bin/bash", VDR_PKI, "--out", pki_, "--quiet", "--identity", "kinematics=kinematics",
         "--identity", "glove=glove", "--identity", "grasp=grasp", "--identity", "watcher=observer",
         "--identity", "intruder=observer"},
        dir_ + "/pki.log");
    ASSERT_EQ(status, 0) << read_file(dir_ + "/pki.log");
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir_);
  }

  // argv run with the identity `identity` of `pki` (empty: unauthenticated).
  static std::vector<std::string> as(const std::string& identity, std::vector<std::string> argv,
                                     const std::string& pki = pki_) {
    std::vector<std::string> out{"/usr/bin/env"};
    if (identity.empty()) {
      out.insert(out.end(), {"-u", "VDR_SECURITY_DIR", "-u", "VDR_SECURITY_IDENTITY"});
    } else {
      out.push_back("VDR_SECURITY_DIR=" + pki);
      out.push_back("VDR_SECURITY_IDENTITY=" + identity);
    }
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }

  static std::vector<std::string> kinematics(int domain) {
    return {kBin + "/vdr-kinematics", "--model", kModel, "--report-period", "0", "--domain",
            std::to_string(domain)};
  }
  static std::vector<std::string> probe(int domain, std::vector<std::string> args) {
    std::vector<std::string> out{kBin + "/security-probe", "--domain", std::to_string(domain)};
    out.insert(out.end(), args.begin(), args.end());
    return out;
  }

  static dds::ParticipantConfig watcher_config(int domain, bool secured = true) {
    dds::ParticipantConfig c;
    c.domain_id = domain;
    c.name = "security-test-watcher";
    c.security = dds::SecurityConfig{secured ? pki_ : std::string(), "watcher"};
    return c;
  }

  static std::string dir_;
  static std::string pki_;
};
std::string Security::dir_;
std::string Security::pki_;

// What the watcher counts of HandState, split by the command it answers.
struct HandStates {
  std::atomic<std::uint64_t> from_unauthenticated{0};  // sequence < kAllowedFirstSequence
  std::atomic<std::uint64_t> from_allowed{0};
  void count(const msg::HandState& s) {
    ++(s.header().sequence_number() < kAllowedFirstSequence ? from_unauthenticated : from_allowed);
  }
};

std::uint64_t received(const std::string& log, const std::string& topic) {
  std::smatch m;
  const std::regex re("received " + topic + " ([0-9]+)");
  if (!std::regex_search(log, m, re)) {
    ADD_FAILURE() << "no count of " << topic << " in:\n" << log;
    return ~0ULL;
  }
  return std::stoull(m[1]);
}

TEST_F(Security, UnauthenticatedParticipantReceivesNothingAndItsCommandsChangeNothing) {
  const int domain = VDR_TEST_DOMAIN;
  dds::Participant watcher(watcher_config(domain));
  HandStates states;
  dds::Reader<msg::HandState> hand(
      watcher, topics::kHandState, dds::QosClass::kMonitor,
      [&](const msg::HandState& s, const dds::SampleInfo&) { states.count(s); });
  test::Process kin(as("kinematics", kinematics(domain)), dir_ + "/kinematics-1.log");
  ASSERT_TRUE(hand.wait_for_writers(1, 20s)) << "secured kinematics did not match\n" << kin.log();

  // An unauthenticated probe commands the hand for 3 s, alone, then listens
  // while an authorised one (the glove's identity) commands it.
  test::Process intruder(as("", probe(domain, {"--read", "--write", "HandCommand", "--write-for",
                                               "3", "--duration", "8", "--first-sequence", "1"})),
                         dir_ + "/unauthenticated.log");
  std::this_thread::sleep_for(4s);
  EXPECT_EQ(states.from_unauthenticated.load(), 0u);
  const int glove = run_to_end(
      as("glove", probe(domain, {"--write", "HandCommand", "--write-for", "3", "--duration", "3.5",
                                 "--first-sequence", std::to_string(kAllowedFirstSequence)})),
      dir_ + "/glove-probe.log");
  EXPECT_EQ(glove, 0) << read_file(dir_ + "/glove-probe.log");
  const auto status = intruder.wait(20s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 0) << intruder.log();

  // The system ran: the authorised commands moved the hand.
  EXPECT_GT(states.from_allowed.load(), 50u) << kin.log();
  // The unauthenticated participant changed nothing and saw nothing.
  EXPECT_EQ(states.from_unauthenticated.load(), 0u);
  const std::string log = intruder.log();
  EXPECT_THAT(log, HasSubstr("wrote 150 matched 0"));
  for (const auto& topic : topics::names()) EXPECT_EQ(received(log, topic), 0u) << topic;
}

TEST_F(Security, MonitorPermissionsCannotWriteCommandsOrObjectState) {
  const int domain = VDR_TEST_DOMAIN + 1;
  dds::Participant watcher(watcher_config(domain));
  HandStates states;
  std::atomic<std::uint64_t> objects{0};
  dds::Reader<msg::HandState> hand(
      watcher, topics::kHandState, dds::QosClass::kMonitor,
      [&](const msg::HandState& s, const dds::SampleInfo&) { states.count(s); });
  // ObjectState has exclusive ownership: only a state reader matches its writers.
  dds::Reader<msg::ObjectState> object(
      watcher, topics::kObjectState, dds::QosClass::kState,
      [&](const msg::ObjectState&, const dds::SampleInfo&) { ++objects; });
  test::Process kin(as("kinematics", kinematics(domain)), dir_ + "/kinematics-2.log");
  ASSERT_TRUE(hand.wait_for_writers(1, 20s)) << kin.log();

  // A valid identity with the monitor's grant: its writers are refused,
  // its reading is allowed (it sees the authorised commands' HandStates).
  test::Process reader(as("intruder", probe(domain, {"--read", "--duration", "8"})),
                       dir_ + "/intruder-read.log");
  for (const char* topic : {"HandCommand", "ObjectState"}) {
    const std::string log = dir_ + "/intruder-" + topic + ".log";
    EXPECT_EQ(
        run_to_end(as("intruder", probe(domain, {"--write", topic, "--write-for", "2", "--duration",
                                                 "2", "--first-sequence", "1"})),
                   log),
        0)
        << read_file(log);
    EXPECT_THAT(read_file(log), HasSubstr("writer refused: cannot create a writer on topic 'vdr/" +
                                          std::string(topic) + "': refused by access control"));
    EXPECT_THAT(read_file(log), ::testing::Not(HasSubstr("wrote ")));
  }
  EXPECT_EQ(states.from_unauthenticated.load(), 0u);
  EXPECT_EQ(objects.load(), 0u);

  // The same writers with the identities allowed to write them do reach the system.
  EXPECT_EQ(run_to_end(as("glove", probe(domain, {"--write", "HandCommand", "--first-sequence",
                                                  std::to_string(kAllowedFirstSequence)})),
                       dir_ + "/glove-2.log"),
            0);
  EXPECT_EQ(
      run_to_end(as("grasp", probe(domain, {"--write", "ObjectState"})), dir_ + "/grasp-2.log"), 0);
  EXPECT_GT(states.from_allowed.load(), 50u);
  EXPECT_GT(objects.load(), 0u);
  ASSERT_TRUE(reader.wait(20s).has_value());
  EXPECT_GT(received(reader.log(), topics::kHandState), 0u) << reader.log();
}

// A copy of the PKI in which `change` alters one thing.
std::string altered_copy(const std::string& pki, const std::string& name,
                         const std::function<void(const std::string&)>& change) {
  const std::string copy = fs::path(pki).parent_path().string() + "/" + name;
  fs::remove_all(copy);
  fs::copy(pki, copy, fs::copy_options::recursive);
  change(copy);
  return copy;
}

// The topics a permissions file grants under <publish> or <subscribe>.
std::set<std::string> granted(const std::string& permissions_xml, const std::string& what) {
  std::set<std::string> out;
  const std::string open = "<" + what + ">", close = "</" + what + ">";
  for (auto at = permissions_xml.find(open); at != std::string::npos;
       at = permissions_xml.find(open, at + 1)) {
    const auto end = permissions_xml.find(close, at);
    const std::string block = permissions_xml.substr(at, end - at);
    for (auto t = block.find("<topic>"); t != std::string::npos; t = block.find("<topic>", t + 1)) {
      const auto e = block.find("</topic>", t);
      out.insert(block.substr(t + 7, e - t - 7));
    }
  }
  return out;
}

// The robot's grants (docs/security.md): in local.yaml it publishes its telemetry and
// acknowledgements only, and no VE service is granted them; in direct.yaml (no VE,
// vdr-robot --operator-feedback) it also publishes ContactForces and GraspStatus.
TEST_F(Security, RobotRolesGrantItsTopicsAndKeepItOffTheVes) {
  const std::string deployments = std::string(VDR_SOURCE_DIR) + "/deploy/deployments/";
  std::map<std::string, std::string> pki;
  for (const char* name : {"local", "direct"}) {
    pki[name] = dir_ + "/pki-" + name;
    ASSERT_EQ(run_to_end({"/bin/bash", VDR_PKI, "--out", pki[name], "--quiet", "--deployment",
                          deployments + name + ".yaml", "--identity", "viewer=observer"},
                         dir_ + "/pki-" + name + ".log"),
              0)
        << read_file(dir_ + "/pki-" + name + ".log");
  }
  const auto permissions = [&](const std::string& deployment, const std::string& identity) {
    return read_file(pki[deployment] + "/identities/" + identity + "/permissions.xml");
  };
  const std::set<std::string> robot_topics{"vdr/RobotState", "vdr/CommandAck"};
  EXPECT_EQ(granted(permissions("local", "robot"), "publish"), robot_topics);
  EXPECT_EQ(granted(permissions("local", "robot"), "subscribe"),
            std::set<std::string>{"vdr/HandCommand"});
  for (const char* ve : {"kinematics", "collision", "force", "grasp", "glove"}) {
    for (const std::string& t : robot_topics) {
      EXPECT_EQ(granted(permissions("local", ve), "subscribe").count(t), 0u)
          << ve << " reads " << t;
    }
  }
  for (const std::string& t : robot_topics) {
    EXPECT_EQ(granted(permissions("local", "viewer"), "subscribe").count(t), 1u) << t;
  }
  EXPECT_EQ(granted(permissions("direct", "robot"), "publish"),
            (std::set<std::string>{"vdr/RobotState", "vdr/CommandAck", "vdr/ContactForces",
                                   "vdr/GraspStatus"}));
}

TEST_F(Security, TamperedPermissionsAndForeignCertificatesAreRefusedAtStart) {
  const int domain = VDR_TEST_DOMAIN + 2;
  // One byte of the signed text: "vdr/HandState" becomes "vdr/HandStatf".
  const std::string tampered = altered_copy(pki_, "tampered", [](const std::string& dir) {
    const std::string file = dir + "/identities/kinematics/permissions.p7s";
    std::string text = read_file(file);
    const auto at = text.find("<topic>vdr/HandState</topic>");
    ASSERT_NE(at, std::string::npos);
    text[at + std::string("<topic>vdr/HandStat").size()] = 'f';
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  });
  // The identity of kinematics from another CA (a PKI of its own).
  const std::string other_pki = dir_ + "/other-pki";
  ASSERT_EQ(run_to_end({"/bin/bash", VDR_PKI, "--out", other_pki, "--quiet", "--identity",
                        "kinematics=kinematics"},
                       dir_ + "/other-pki.log"),
            0);
  const std::string foreign = altered_copy(pki_, "foreign", [&](const std::string& dir) {
    for (const char* f : {"cert.pem", "key.pem"}) {
      fs::copy_file(other_pki + "/identities/kinematics/" + f, dir + "/identities/kinematics/" + f,
                    fs::copy_options::overwrite_existing);
    }
  });
  const std::string keyless = altered_copy(pki_, "keyless", [](const std::string& dir) {
    fs::remove(dir + "/identities/kinematics/key.pem");
  });
  // The identity's key swapped for the watcher's: the certificate no longer matches.
  const std::string mismatched = altered_copy(pki_, "mismatched", [](const std::string& dir) {
    fs::copy_file(dir + "/identities/watcher/key.pem", dir + "/identities/kinematics/key.pem",
                  fs::copy_options::overwrite_existing);
  });

  // The identity's certificate re-issued by the right CA, with its key, but expired yesterday.
  const std::string expired = altered_copy(pki_, "expired", [](const std::string& dir) {
    const std::string id = dir + "/identities/kinematics";
    ASSERT_EQ(run_to_end({"/usr/bin/openssl", "req", "-new", "-key", id + "/key.pem", "-subj",
                          "/O=VDR Grasp/CN=kinematics", "-out", dir + "/req.csr"},
                         dir + "/req.log"),
              0);
    ASSERT_EQ(run_to_end({"/usr/bin/openssl", "x509", "-req", "-in", dir + "/req.csr", "-CA",
                          dir + "/ca/identity_ca.pem", "-CAkey", dir + "/ca/identity_ca.key",
                          "-set_serial", "7", "-days", "-1", "-out", id + "/cert.pem"},
                         dir + "/x509.log"),
              0)
        << read_file(dir + "/x509.log");
  });

  struct Case {
    std::string pki, file, reason;
  };
  for (const Case& c :
       {Case{tampered, "/identities/kinematics/permissions.p7s",
             "signature does not verify against the permissions CA"},
        Case{foreign, "/identities/kinematics/cert.pem", "not issued by the identity CA"},
        Case{expired, "/identities/kinematics/cert.pem", "certificate expired on"},
        Case{keyless, "/identities/kinematics/key.pem", "missing (private key)"},
        Case{mismatched, "/identities/kinematics/key.pem", "does not match the certificate"}}) {
    const std::string log = dir_ + "/refused-" + fs::path(c.pki).filename().string() + ".log";
    const int status = run_to_end(as("kinematics", kinematics(domain), c.pki), log, 30s);
    EXPECT_NE(status, 0) << read_file(log);
    EXPECT_THAT(read_file(log), HasSubstr("security file " + c.pki + c.file + ": " + c.reason));
  }
}

// The link transport cannot tell the segments apart under security (docs/security.md, "Limits"):
// the combination is refused rather than run without the link.
TEST_F(Security, ASecuredServiceOnASpaceLinkRefusesToStart) {
  std::vector<std::string> argv = as("kinematics", kinematics(VDR_TEST_DOMAIN + 2));
  argv.insert(argv.begin() + 1, {"VDR_LINK=moon", "VDR_SEGMENT=space"});
  const std::string log = dir_ + "/link.log";
  EXPECT_NE(run_to_end(argv, log, 30s), 0);
  EXPECT_THAT(read_file(log), HasSubstr("DDS Security and a space link cannot be combined"));
}

// The payload bytes of every UDP datagram of `domain` while an authorised
// (or, unsecured, any) probe commands kinematics for 3 s.
struct Capture {
  std::string bytes;
  std::uint64_t hand_states{0};
  bool not_permitted{false};  // no CAP_NET_RAW: the capture could not run
};
Capture capture_run(int domain, bool secured, const std::string& dir, const std::string& pki) {
  Capture out;
  // RTPS default port mapping: every port of domain d lies in 7400 + 250 d + [0, 250).
  const int base = 7400 + 250 * domain;
  const std::string file = dir + "/capture-" + std::to_string(domain) + ".bin";
  test::Process capture({kBin + "/udp-capture", "--port-min", std::to_string(base), "--port-max",
                         std::to_string(base + 249), "--duration", "9", "--out", file},
                        file + ".log");
  dds::ParticipantConfig c;
  c.domain_id = domain;
  c.name = "security-test-watcher";
  c.security = dds::SecurityConfig{secured ? pki : std::string(), "watcher"};
  dds::Participant watcher(c);
  std::atomic<std::uint64_t> states{0};
  dds::Reader<msg::HandState> hand(
      watcher, topics::kHandState, dds::QosClass::kMonitor,
      [&](const msg::HandState&, const dds::SampleInfo&) { ++states; });
  const auto who = [&](const std::string& identity) { return secured ? identity : std::string(); };
  const auto with = [&](const std::string& identity, std::vector<std::string> argv) {
    std::vector<std::string> out{"/usr/bin/env"};
    if (who(identity).empty()) {
      out.insert(out.end(), {"-u", "VDR_SECURITY_DIR", "-u", "VDR_SECURITY_IDENTITY"});
    } else {
      out.insert(out.end(), {"VDR_SECURITY_DIR=" + pki, "VDR_SECURITY_IDENTITY=" + identity});
    }
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  };
  test::Process kin(
      with("kinematics", {kBin + "/vdr-kinematics", "--model", kModel, "--report-period", "0",
                          "--domain", std::to_string(domain)}),
      dir + "/capture-kinematics-" + std::to_string(domain) + ".log");
  EXPECT_TRUE(hand.wait_for_writers(1, 20s)) << kin.log();
  const int probe =
      run_to_end(with("glove", {kBin + "/security-probe", "--domain", std::to_string(domain),
                                "--write", "HandCommand", "--write-for", "3", "--duration", "3.5",
                                "--first-sequence", std::to_string(kAllowedFirstSequence)}),
                 dir + "/capture-probe-" + std::to_string(domain) + ".log");
  EXPECT_EQ(probe, 0);
  const auto status = capture.wait(30s);
  out.not_permitted = capture.log().find("needs CAP_NET_RAW") != std::string::npos;
  EXPECT_TRUE(out.not_permitted || (status.has_value() && *status == 0)) << capture.log();
  out.bytes = read_file(file);
  out.hand_states = states.load();
  return out;
}

TEST_F(Security, TheWireCarriesNoJointNameWhenSecuredAndDoesWhenNot) {
  const Capture secured = capture_run(VDR_TEST_DOMAIN + 3, true, dir_, pki_);
  if (secured.not_permitted) GTEST_SKIP() << "udp-capture needs CAP_NET_RAW (run as root)";
  const Capture plain = capture_run(VDR_TEST_DOMAIN + 4, false, dir_, pki_);
  // Both runs moved the hand and the capture saw their traffic.
  EXPECT_GT(secured.hand_states, 50u);
  EXPECT_GT(plain.hand_states, 50u);
  EXPECT_GT(secured.bytes.size(), 10000u);
  EXPECT_GT(plain.bytes.size(), 10000u);
  EXPECT_EQ(secured.bytes.find(kJointName), std::string::npos)
      << "plaintext joint name in the secured capture";
  EXPECT_NE(plain.bytes.find(kJointName), std::string::npos)
      << "the unsecured capture lacks the joint name: the capture does not see the data";
  std::cout << "secured capture " << secured.bytes.size() << " bytes, unsecured "
            << plain.bytes.size() << " bytes\n";
}

}  // namespace
}  // namespace vdr
