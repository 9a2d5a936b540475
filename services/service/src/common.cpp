#include <vdr/service/common.hpp>

#include <vdr/core/workspace.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>

namespace vdr::service {

dds::ParticipantConfig DdsOptions::participant_config(const std::string& program) const {
  dds::ParticipantConfig config;
  config.domain_id = domain_id;
  config.profiles_file = profiles_file;
  config.name = program + ":" + source_id;
  return config;
}

dds::QosClass DdsOptions::stream_class() const {
  return *dds::qos_class_from_string(stream_qos);  // validated by add_dds_options
}

namespace {
std::atomic<bool> g_thread_dispatch_preferred{false};
}  // namespace

void prefer_thread_dispatch() { g_thread_dispatch_preferred = true; }
bool thread_dispatch_preferred() { return g_thread_dispatch_preferred; }

void add_domain_options(CLI::App& app, DdsOptions& options) {
  app.add_option("--domain", options.domain_id,
                 "DDS domain id, 0..232 (default: $VDR_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--qos-file", options.profiles_file,
                 "Fast DDS XML profiles (default: $VDR_QOS_FILE, $FASTRTPS_DEFAULT_PROFILES_FILE, "
                 "else deploy/qos/vdr_profiles.xml)");
}

void add_dds_options(CLI::App& app, DdsOptions& options, const std::string& default_source_id) {
  options.source_id = default_source_id;
  add_domain_options(app, options);
  app.add_option("--qos", options.stream_qos,
                 "QoS class of the stream topics: stream (best effort, newest only) or lockstep "
                 "(reliable, every sample in order)")
      ->check(CLI::IsMember({"stream", "lockstep"}))
      ->capture_default_str();
  app.add_option("--source-id", options.source_id, "Instance key of the samples this writes")
      ->capture_default_str();
  app.add_option("--dispatch", options.dispatch,
                 "Where the main inputs are handled: inline (on the middleware's receive thread: "
                 "one wake-up per sample; --qos stream only), thread (on the service's own "
                 "thread), auto (inline for --qos stream in a process of its own)")
      ->check(CLI::IsMember({"auto", "inline", "thread"}))
      ->capture_default_str();
}

int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return -1;
}

bool is_finite(const msg::Pose& pose) {
  const auto& p = pose.position_m();
  const auto& q = pose.orientation();
  for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::optional<std::string> workspace_problem(const msg::Vector3& p) {
  if (core::within_workspace(p.x(), p.y(), p.z())) return std::nullopt;
  return "position (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
         std::to_string(p.z()) + ") m is outside the workspace (|x|, |y|, |z| <= " +
         std::to_string(core::kWorkspaceHalfExtentM) + " m)";
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

void to_msg(const Eigen::Isometry3d& T, msg::Pose& out) {
  to_msg(Eigen::Vector3d(T.translation()), out.position_m());
  const Eigen::Quaterniond q(T.rotation());
  auto& o = out.orientation();
  o.x(q.x());
  o.y(q.y());
  o.z(q.z());
  o.w(q.w());
}

void to_msg(const Eigen::Vector3d& v, msg::Vector3& out) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}

msg::Pose to_msg(const Eigen::Isometry3d& T) {
  msg::Pose pose;
  to_msg(T, pose);
  return pose;
}

Eigen::Isometry3d from_msg(const msg::Pose& pose) {
  const auto& o = pose.orientation();
  Eigen::Quaterniond q(o.w(), o.x(), o.y(), o.z());
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = from_msg(pose.position_m());
  return T;
}

msg::Vector3 to_msg(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  to_msg(v, m);
  return m;
}

Eigen::Vector3d from_msg(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

void log(const std::string& program, const std::string& message) {
  // One write per line: services composed into one process (vdr-compose)
  // log from several threads, and their lines must not interleave.
  std::string line;
  line.reserve(program.size() + message.size() + 4);
  line.append("[").append(program).append("] ").append(message).append("\n");
  std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
  std::cerr.flush();
}

}  // namespace vdr::service
