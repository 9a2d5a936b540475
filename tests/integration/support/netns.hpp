#pragma once
// Two hosts on one machine for multi-host tests: two Linux network namespaces joined by a veth
// pair, with an address each, multicast off and no route for it. Needs root and iproute2's `ip`.

#include <optional>
#include <string>

namespace vdr::test {

class TwoHostNetwork {
 public:
  // Names from `tag` (e.g. the test's pid): namespaces vdr-<tag>-g and vdr-<tag>-s, veths
  // vdr-<tag>-g0 and vdr-<tag>-s0 (interface names have at most 15 characters: keep `tag` short).
  explicit TwoHostNetwork(const std::string& tag);
  // Removes whatever it created, and first kills every process left in its namespaces.
  ~TwoHostNetwork();
  TwoHostNetwork(const TwoHostNetwork&) = delete;
  TwoHostNetwork& operator=(const TwoHostNetwork&) = delete;

  // Removes leftovers of the same names, then creates everything. Empty on success, else what
  // failed (the command and its output), for a skip message.
  std::string create();
  // Kills the processes in both namespaces (but this one) and deletes them (and so the veths).
  void destroy();

  // Empty when neither namespace can send multicast: no route for 239.0.0.0/8 and the MULTICAST
  // flag off on the veth; else what was found.
  std::string multicast_problem() const;
  // Whether the namespaces still exist (for the cleanup check).
  bool exists() const;

  const std::string& ground_ns() const { return ground_ns_; }
  const std::string& space_ns() const { return space_ns_; }
  static constexpr const char* kGroundAddress = "10.77.0.1";
  static constexpr const char* kSpaceAddress = "10.77.0.2";

 private:
  std::string ground_ns_, space_ns_, ground_veth_, space_veth_;
};

// Moves the calling thread into a named network namespace (/var/run/netns/<name>) and back
// on destruction. Sockets (and threads) the thread creates meanwhile stay in that namespace.
class NetnsScope {
 public:
  explicit NetnsScope(const std::string& name);  // throws std::runtime_error
  ~NetnsScope();
  NetnsScope(const NetnsScope&) = delete;
  NetnsScope& operator=(const NetnsScope&) = delete;

 private:
  int original_fd_{-1};
};

// Sets an environment variable for its lifetime, restoring the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const std::string& name, const std::string& value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> previous_;
};

// Runs a shell command; returns its exit status and sets `output` (stdout and stderr).
int run_command(const std::string& command, std::string* output = nullptr);

}  // namespace vdr::test
