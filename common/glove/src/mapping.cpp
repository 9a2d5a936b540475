#include <vdr/glove/mapping.hpp>

#include <vdr/glove/error.hpp>

#include "glove_yaml.hpp"

#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace vdr::glove {

Mapping::Mapping(std::vector<ChannelMapping> channels, std::vector<DefaultJoint> defaults,
                 std::string source_name)
    : channels_(std::move(channels)),
      defaults_(std::move(defaults)),
      source_(std::move(source_name)) {
  if (channels_.empty()) throw GloveError(source_ + ": mapping has no channels");
  std::unordered_set<std::string> channel_names;
  std::unordered_map<std::string, std::string> driver_of;  // joint -> first channel driving it
  for (const auto& c : channels_) {
    const std::string where = source_ + ": channel '" + c.channel + "'";
    if (c.channel.empty()) throw GloveError(source_ + ": empty channel name");
    if (!channel_names.insert(c.channel).second) throw GloveError(where + ": listed twice");
    if (c.targets.empty()) throw GloveError(where + ": drives no joint");
    std::unordered_set<std::string> own;
    for (const auto& t : c.targets) {
      if (t.joint.empty()) throw GloveError(where + ": empty joint name");
      if (!own.insert(t.joint).second)
        throw GloveError(where + ": joint '" + t.joint + "' listed twice");
      if (!std::isfinite(t.scale) || !std::isfinite(t.offset_rad)) {
        throw GloveError(where + ": joint '" + t.joint + "': scale and offset_rad must be finite");
      }
      if (driver_of.emplace(t.joint, c.channel).second) joints_.push_back(t.joint);
    }
  }
  std::unordered_set<std::string> default_names;
  for (const auto& d : defaults_) {
    if (d.joint.empty()) throw GloveError(source_ + ": defaults_rad: empty joint name");
    if (!std::isfinite(d.position_rad)) {
      throw GloveError(source_ + ": defaults_rad: joint '" + d.joint + "' must be finite");
    }
    const auto driven = driver_of.find(d.joint);
    if (driven != driver_of.end()) {
      throw GloveError(source_ + ": defaults_rad: joint '" + d.joint + "' is driven by channel '" +
                       driven->second + "' and cannot also have a default");
    }
    if (!default_names.insert(d.joint).second) {
      throw GloveError(source_ + ": defaults_rad: joint '" + d.joint + "' listed twice");
    }
    joints_.push_back(d.joint);
  }
}

Mapping Mapping::from_yaml_file(const std::string& path) {
  return from_yaml_string(yaml::read_file(path, detail::kRaise), path);
}

Mapping Mapping::from_yaml_string(const std::string& yaml, const std::string& source_name) {
  const auto [r, root] = yaml::parse_document(yaml, source_name, detail::kRaise);
  r.check_keys(root, "", {"channels", "defaults_rad"});
  const YAML::Node channels_node = r.require(root, "", "channels");
  r.check_unique_keys(channels_node, "channels");
  if (channels_node.size() == 0)
    r.fail(channels_node, "channels", "at least one channel is required");

  std::vector<ChannelMapping> channels;
  std::unordered_map<std::string, std::string> driver_of;
  for (const auto& entry : channels_node) {
    ChannelMapping c;
    c.channel = entry.first.Scalar();
    const std::string path = yaml::join_path("channels", c.channel);
    const YAML::Node list = entry.second;
    r.require_sequence(list, path);
    if (list.size() == 0) r.fail(list, path, "drives no joint");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string ipath = yaml::index_path(path, i);
      r.check_keys(item, ipath, {"joint", "scale", "offset_rad"});
      MappingTarget t;
      t.joint = r.text(r.require(item, ipath, "joint"), ipath + ".joint");
      t.scale = r.number(r.require(item, ipath, "scale"), ipath + ".scale");
      if (item["offset_rad"]) t.offset_rad = r.number(item["offset_rad"], ipath + ".offset_rad");
      for (const auto& earlier : c.targets) {
        if (earlier.joint == t.joint) r.fail(item, ipath, "joint '" + t.joint + "' listed twice");
      }
      driver_of.emplace(t.joint, c.channel);
      c.targets.push_back(std::move(t));
    }
    channels.push_back(std::move(c));
  }

  std::vector<DefaultJoint> defaults;
  if (const YAML::Node d = root["defaults_rad"]; d) {
    r.check_unique_keys(d, "defaults_rad");
    for (const auto& entry : d) {
      const std::string joint = entry.first.Scalar();
      const std::string path = yaml::join_path("defaults_rad", joint);
      const double position = r.number(entry.second, path);
      const auto driven = driver_of.find(joint);
      if (driven != driver_of.end()) {
        r.fail(
            entry.first, path,
            "joint is driven by channel '" + driven->second + "' and cannot also have a default");
      }
      defaults.push_back({joint, position});
    }
  }
  return Mapping(std::move(channels), std::move(defaults), source_name);
}

}  // namespace vdr::glove
