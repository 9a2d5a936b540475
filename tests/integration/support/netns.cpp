#include "netns.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace vdr::test {

int run_command(const std::string& command, std::string* output) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) text += buffer.data();
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TwoHostNetwork::TwoHostNetwork(const std::string& tag)
    : ground_ns_("vdr-" + tag + "-g"),
      space_ns_("vdr-" + tag + "-s"),
      ground_veth_("vdr-" + tag + "-g0"),
      space_veth_("vdr-" + tag + "-s0") {}

TwoHostNetwork::~TwoHostNetwork() { destroy(); }

std::string TwoHostNetwork::create() {
  destroy();  // leftovers of an earlier run with the same names
  // A veth left in the root namespace (its namespace move failed) goes with its name too.
  run_command("ip link del " + ground_veth_);
  const std::string g = "ip -n " + ground_ns_ + " ";
  const std::string s = "ip -n " + space_ns_ + " ";
  const std::string commands[] = {
      "ip netns add " + ground_ns_,
      "ip netns add " + space_ns_,
      "ip link add " + ground_veth_ + " type veth peer name " + space_veth_,
      "ip link set " + ground_veth_ + " netns " + ground_ns_,
      "ip link set " + space_veth_ + " netns " + space_ns_,
      g + "addr add " + kGroundAddress + "/24 dev " + ground_veth_,
      s + "addr add " + kSpaceAddress + "/24 dev " + space_veth_,
      g + "link set " + ground_veth_ + " multicast off",
      s + "link set " + space_veth_ + " multicast off",
      g + "link set " + ground_veth_ + " up",
      s + "link set " + space_veth_ + " up",
      g + "link set lo up",
      s + "link set lo up",
  };
  for (const std::string& command : commands) {
    std::string output;
    if (run_command(command, &output) != 0) {
      destroy();
      return "'" + command + "' failed: " + output;
    }
  }
  return {};
}

// Idempotent, and it works on leftovers of a crashed run: they are found by name.
void TwoHostNetwork::destroy() {
  for (const std::string& ns : {ground_ns_, space_ns_}) {
    std::string pids;
    if (run_command("ip netns pids " + ns, &pids) != 0) continue;
    std::istringstream in(pids);
    pid_t pid = 0;
    while (in >> pid) {
      if (pid != ::getpid()) ::kill(pid, SIGKILL);
    }
    // Let the killed processes go before the namespace is deleted.
    for (int i = 0; i < 100; ++i) {
      run_command("ip netns pids " + ns, &pids);
      std::istringstream left(pids);
      bool any = false;
      while (left >> pid) any = any || pid != ::getpid();
      if (!any) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    run_command("ip netns del " + ns);
  }
}

bool TwoHostNetwork::exists() const {
  std::string list;
  run_command("ip netns list", &list);
  std::istringstream in(list);
  std::string name;
  while (in >> name) {
    if (name == ground_ns_ || name == space_ns_) return true;
  }
  return false;
}

std::string TwoHostNetwork::multicast_problem() const {
  std::string problems;
  for (const auto& [ns, veth] : {std::pair{ground_ns_, ground_veth_}, {space_ns_, space_veth_}}) {
    std::string output;
    if (run_command("ip -n " + ns + " route get 239.255.0.1", &output) == 0) {
      problems += ns + " has a route for multicast: " + output;
    }
    run_command("ip -n " + ns + " -o link show " + veth, &output);
    const std::size_t open = output.find('<');
    const std::size_t close = output.find('>');
    const std::string flags = open == std::string::npos || close == std::string::npos
                                  ? output
                                  : output.substr(open, close - open + 1);
    if (flags.find("MULTICAST") != std::string::npos || flags.empty()) {
      problems += ns + " " + veth + " flags " + flags + "; ";
    }
  }
  return problems;
}

NetnsScope::NetnsScope(const std::string& name) {
  original_fd_ = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
  const std::string path = "/var/run/netns/" + name;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (original_fd_ < 0 || fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) {
    const std::string error = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    if (original_fd_ >= 0) ::close(original_fd_);
    throw std::runtime_error("cannot enter network namespace " + name + ": " + error);
  }
  ::close(fd);
}

NetnsScope::~NetnsScope() {
  if (::setns(original_fd_, CLONE_NEWNET) != 0) {
    std::fprintf(stderr, "NetnsScope: cannot return to the original network namespace: %s\n",
                 std::strerror(errno));
  }
  ::close(original_fd_);
}

ScopedEnv::ScopedEnv(const std::string& name, const std::string& value) : name_(name) {
  if (const char* old = std::getenv(name.c_str())) previous_ = old;
  ::setenv(name.c_str(), value.c_str(), 1);
}

ScopedEnv::~ScopedEnv() {
  if (previous_) {
    ::setenv(name_.c_str(), previous_->c_str(), 1);
  } else {
    ::unsetenv(name_.c_str());
  }
}

}  // namespace vdr::test
