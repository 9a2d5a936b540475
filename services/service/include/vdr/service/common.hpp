#pragma once
// What every service shares: the DDS options on its command line, pose and
// time conversions between IDL and Eigen, and a log line format.

#include <vdr/dds/dds.hpp>

#include <vdr_idl/common.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vdr::service {

// --domain, --qos-file, --qos, --source-id: parsed into this.
struct DdsOptions {
  std::optional<int> domain_id;
  std::string profiles_file;
  std::string stream_qos{"stream"};  // QoS class of the stream topics: stream or lockstep
  std::string source_id;
  // Where a service's main inputs are handled (docs/architecture.md, "Dispatch"):
  // "inline" on the middleware's receive thread, "thread" on the service's own,
  // "auto" inline for the best-effort stream class in a process of its own.
  std::string dispatch{"auto"};

  dds::ParticipantConfig participant_config(const std::string& program) const;
  // The class for stream topics; throws CLI::ValidationError text on a bad name.
  dds::QosClass stream_class() const;
};

// Adds the shared options to `app`; `default_source_id` names the service.
void add_dds_options(CLI::App& app, DdsOptions& options, const std::string& default_source_id);
// Under --dispatch auto, the services of this process handle their inputs on
// their own threads (vdr-compose: intraprocess delivery runs a reader's
// listener on the writer's thread, so inline handlers would chain the stages
// of the process into one call stack).
void prefer_thread_dispatch();
bool thread_dispatch_preferred();
// Only --domain and --qos-file, for tools that choose their QoS per topic
// and write nothing of their own (vdr-monitor).
void add_domain_options(CLI::App& app, DdsOptions& options);

// Runs CLI11's parser; on --help or an error prints and returns the exit code
// to use (0 or 2), else returns -1.
int parse_command_line(CLI::App& app, int argc, char** argv);

// System clock, ns since the Unix epoch (the stage stamps of msg::Header).
std::uint64_t now_ns();

// In place: every field of `out` is assigned, nothing is allocated, no
// temporary of a generated type is made. The value-returning forms are for
// code off the per-sample path.
void to_msg(const Eigen::Isometry3d& T, msg::Pose& out);
void to_msg(const Eigen::Vector3d& v, msg::Vector3& out);
// A bounded IDL string (msg::Name, string<N>) from any text, without a
// temporary std::string; text longer than the bound is cut at the bound.
template <std::size_t N>
void assign_name(eprosima::fastrtps::fixed_string<N>& out, std::string_view text) {
  char buffer[N + 1];
  const std::size_t n = text.size() < N ? text.size() : N;
  text.copy(buffer, n);
  buffer[n] = '\0';
  out = static_cast<const char*>(buffer);
}

// The checks of a pose where it enters a service: every component finite;
// the position inside the workspace (vdr/core/workspace.hpp), else why not:
// "position (x, y, z) m is outside the workspace (|x|, |y|, |z| <= 100 m)".
bool is_finite(const msg::Pose& pose);
std::optional<std::string> workspace_problem(const msg::Vector3& position_m);

msg::Pose to_msg(const Eigen::Isometry3d& T);
Eigen::Isometry3d from_msg(const msg::Pose& pose);
msg::Vector3 to_msg(const Eigen::Vector3d& v);
Eigen::Vector3d from_msg(const msg::Vector3& v);

// "[vdr-glove] message" on stderr, one line, flushed.
void log(const std::string& program, const std::string& message);

}  // namespace vdr::service
