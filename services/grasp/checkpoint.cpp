#include "checkpoint.hpp"

#include <vdr/core/segment.hpp>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vdr::grasp_service {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "vdr-grasp-checkpoint";
constexpr int kVersion = 1;

// A pose as its rotation, row by row, and its translation: 12 doubles that
// JSON round-trips exactly, so the resumed pose is the same to the last bit.
json pose_json(const Eigen::Isometry3d& T) {
  json out = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.push_back(T.linear()(r, c));
  for (int i = 0; i < 3; ++i) out.push_back(T.translation()(i));
  return out;
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Reads fields of one JSON object, naming the path of a bad one.
class Fields {
 public:
  Fields(const json& object, std::string path, const std::string& source)
      : object_(object), path_(std::move(path)), source_(source) {
    if (!object_.is_object()) fail(path_.empty() ? "the checkpoint" : path_, "must be an object");
  }

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw CheckpointError(source_ + ": " + where + ": " + problem);
  }
  std::string where(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const json& at(const char* key) const {
    const auto it = object_.find(key);
    if (it == object_.end()) fail(where(key), "missing");
    return *it;
  }
  Fields child(const char* key) const { return Fields(at(key), where(key), source_); }
  double number(const char* key) const {
    const json& v = at(key);
    if (!v.is_number()) fail(where(key), "must be a number");
    return v.get<double>();
  }
  std::uint64_t count(const char* key) const {
    const json& v = at(key);
    if (!v.is_number_unsigned()) fail(where(key), "must be a whole number >= 0");
    return v.get<std::uint64_t>();
  }
  bool flag(const char* key) const {
    const json& v = at(key);
    if (!v.is_boolean()) fail(where(key), "must be true or false");
    return v.get<bool>();
  }
  std::string text(const char* key) const {
    const json& v = at(key);
    if (!v.is_string()) fail(where(key), "must be a string");
    return v.get<std::string>();
  }
  std::vector<double> numbers(const char* key, std::size_t n) const {
    const json& v = at(key);
    if (!v.is_array() || v.size() != n)
      fail(where(key), "must be " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const json& x : v) {
      if (!x.is_number()) fail(where(key), "must be " + std::to_string(n) + " numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  Eigen::Vector3d vector(const char* key) const {
    const auto v = numbers(key, 3);
    return {v[0], v[1], v[2]};
  }
  Eigen::Isometry3d pose(const char* key) const {
    const auto v = numbers(key, 12);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = v[static_cast<std::size_t>(3 * r + c)];
    T.translation() = Eigen::Vector3d(v[9], v[10], v[11]);
    return T;
  }

 private:
  const json& object_;
  std::string path_;
  const std::string& source_;
};

[[noreturn]] void fail_system(const std::string& what, const std::filesystem::path& path) {
  throw CheckpointError(path.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

std::string to_json_text(const ServiceCheckpoint& c) {
  const auto& k = c.controller;
  const auto& f = k.frame;
  json frame = {{"parent", f.parent},
                {"T_parent_object", pose_json(f.T_parent_object)},
                {"T_world_object", pose_json(f.T_world_object)},
                {"velocity_world_mps", vector_json(f.velocity_world_mps)},
                {"attached", f.attached},
                {"resting", f.resting},
                {"last_follow_time_s", f.last_follow_time_s},
                {"fall_start_time_s", f.fall_start_time_s},
                {"fall_start_position_world", vector_json(f.fall_start_position_world)},
                {"fall_start_velocity_world_mps", vector_json(f.fall_start_velocity_world_mps)}};
  json stability = {{"initialised", k.stability.initialised},
                    {"stable", k.stability.stable},
                    {"since_s", k.stability.since_s},
                    {"reason", k.stability.reason}};
  json controller = {{"segment", std::string(core::to_string(k.segment))},
                     {"last_time_s", k.last_time_s},
                     {"last_contact_time_s", k.last_contact_time_s},
                     {"approach_armed", k.approach_armed},
                     {"lifted", k.lifted},
                     {"stability", std::move(stability)},
                     {"frame", std::move(frame)}};
  json out = {{"format", kFormat},
              {"version", kVersion},
              {"run_id", c.run_id},
              {"object", c.object},
              {"palm_link", c.palm_link},
              {"last_sequence", c.last_sequence},
              {"last_stamp_ns", c.last_stamp_ns},
              {"first_stamp_ns", c.first_stamp_ns},
              {"events", c.events},
              {"written_unix_ns", c.written_unix_ns},
              {"controller", std::move(controller)}};
  // Non-finite numbers cannot be written as JSON; resume() refuses them anyway.
  return out.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

ServiceCheckpoint parse_checkpoint(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw CheckpointError(source + ": not a checkpoint (JSON): " + e.what());
  }
  const Fields top(doc, "", source);
  if (top.text("format") != kFormat) top.fail("format", "must be \"" + std::string(kFormat) + "\"");
  if (top.count("version") != static_cast<std::uint64_t>(kVersion)) {
    top.fail("version", "must be " + std::to_string(kVersion) + " (written by another version?)");
  }
  ServiceCheckpoint c;
  c.run_id = top.text("run_id");
  c.object = top.text("object");
  c.palm_link = top.text("palm_link");
  c.last_sequence = top.count("last_sequence");
  c.last_stamp_ns = top.count("last_stamp_ns");
  c.first_stamp_ns = top.count("first_stamp_ns");
  c.events = top.count("events");
  c.written_unix_ns = top.count("written_unix_ns");

  const Fields k = top.child("controller");
  const std::string segment = k.text("segment");
  const auto parsed = core::segment_from_string(segment);
  if (!parsed) k.fail(k.where("segment"), "'" + segment + "' is not a segment");
  auto& out = c.controller;
  out.segment = *parsed;
  out.last_time_s = k.number("last_time_s");
  out.last_contact_time_s = k.number("last_contact_time_s");
  out.approach_armed = k.flag("approach_armed");
  out.lifted = k.flag("lifted");
  const Fields s = k.child("stability");
  out.stability.initialised = s.flag("initialised");
  out.stability.stable = s.flag("stable");
  out.stability.since_s = s.number("since_s");
  out.stability.reason = s.text("reason");
  const Fields f = k.child("frame");
  out.frame.parent = f.text("parent");
  out.frame.T_parent_object = f.pose("T_parent_object");
  out.frame.T_world_object = f.pose("T_world_object");
  out.frame.velocity_world_mps = f.vector("velocity_world_mps");
  out.frame.attached = f.flag("attached");
  out.frame.resting = f.flag("resting");
  out.frame.last_follow_time_s = f.number("last_follow_time_s");
  out.frame.fall_start_time_s = f.number("fall_start_time_s");
  out.frame.fall_start_position_world = f.vector("fall_start_position_world");
  out.frame.fall_start_velocity_world_mps = f.vector("fall_start_velocity_world_mps");
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const ServiceCheckpoint& checkpoint) {
  const std::string text = to_json_text(checkpoint);
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_system("cannot create", tmp);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = saved;
      fail_system("cannot write", tmp);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    fail_system("cannot write", tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    fail_system("cannot replace", path);
  }
}

std::optional<ServiceCheckpoint> read_checkpoint(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !ec) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path.string() + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CheckpointError(path.string() + ": cannot read it");
  return parse_checkpoint(text.str(), path.string());
}

}  // namespace vdr::grasp_service
