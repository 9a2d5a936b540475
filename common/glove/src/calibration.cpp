#include <vdr/glove/calibration.hpp>

#include <vdr/glove/error.hpp>

#include "glove_yaml.hpp"

#include <cmath>
#include <sstream>
#include <unordered_set>

namespace vdr::glove {
namespace {

std::string num(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

// Empty when `c` is usable, otherwise the problem.
std::string problem_of(const ChannelCalibration& c) {
  if (c.name.empty()) return "empty channel name";
  if (!std::isfinite(c.gain) || c.gain == 0.0)
    return "gain must be finite and non-zero, got " + num(c.gain);
  if (!std::isfinite(c.offset)) return "offset must be finite";
  if (!std::isfinite(c.raw_min) || !std::isfinite(c.raw_max))
    return "raw_min and raw_max must be finite";
  if (!(c.raw_min < c.raw_max)) {
    return "raw_max " + num(c.raw_max) + " is not above raw_min " + num(c.raw_min);
  }
  return {};
}

}  // namespace

Calibration::Calibration(std::vector<ChannelCalibration> channels, std::string source_name)
    : channels_(std::move(channels)), source_(std::move(source_name)) {
  if (channels_.empty()) throw GloveError(source_ + ": calibration has no channels");
  std::unordered_set<std::string> names;
  for (const auto& c : channels_) {
    const std::string problem = problem_of(c);
    if (!problem.empty()) throw GloveError(source_ + ": channel '" + c.name + "': " + problem);
    if (!names.insert(c.name).second) {
      throw GloveError(source_ + ": duplicate channel '" + c.name + "'");
    }
  }
}

Calibration Calibration::from_yaml_file(const std::string& path) {
  return from_yaml_string(yaml::read_file(path, detail::kRaise), path);
}

Calibration Calibration::from_yaml_string(const std::string& yaml, const std::string& source_name) {
  const auto [r, root] = yaml::parse_document(yaml, source_name, detail::kRaise);
  r.check_keys(root, "", {"device", "channels"});
  std::string device;
  if (root["device"]) device = r.text(root["device"], "device");
  const YAML::Node list = r.require(root, "", "channels");
  r.require_sequence(list, "channels");
  if (list.size() == 0) r.fail(list, "channels", "at least one channel is required");

  std::vector<ChannelCalibration> channels;
  std::unordered_set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string path = yaml::index_path("channels", i);
    r.check_keys(item, path, {"name", "gain", "offset", "raw_min", "raw_max"});
    ChannelCalibration c;
    c.name = r.text(r.require(item, path, "name"), path + ".name");
    const std::string cpath = path + " ('" + c.name + "')";
    c.gain = r.number(r.require(item, cpath, "gain"), cpath + ".gain");
    c.offset = r.number(r.require(item, cpath, "offset"), cpath + ".offset");
    c.raw_min = r.number(r.require(item, cpath, "raw_min"), cpath + ".raw_min");
    c.raw_max = r.number(r.require(item, cpath, "raw_max"), cpath + ".raw_max");
    if (c.gain == 0.0) r.fail(item["gain"], cpath + ".gain", "must be non-zero");
    if (!(c.raw_min < c.raw_max)) {
      r.fail(item["raw_max"], cpath + ".raw_max",
             num(c.raw_max) + " is not above raw_min " + num(c.raw_min));
    }
    if (!names.insert(c.name).second)
      r.fail(item["name"], path + ".name", "duplicate channel '" + c.name + "'");
    channels.push_back(std::move(c));
  }
  Calibration calibration(std::move(channels), source_name);
  calibration.device_ = std::move(device);
  return calibration;
}

std::optional<std::size_t> Calibration::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<Rejection> Calibration::check(const std::vector<double>& raw) const {
  const auto& channels = channels_;
  if (raw.size() != channels.size()) {
    return Rejection{
        RejectReason::kWrongChannelCount,
        std::to_string(raw.size()) + " channels, expected " + std::to_string(channels.size())};
  }
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (std::isnan(raw[i])) {
      return Rejection{RejectReason::kNotANumber, "channel '" + channels[i].name + "': NaN"};
    }
  }
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (std::isinf(raw[i])) {
      return Rejection{RejectReason::kInfinite, "channel '" + channels[i].name + "': infinite"};
    }
  }
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!channels[i].in_range(raw[i])) {
      return Rejection{RejectReason::kOutOfRange,
                       "channel '" + channels[i].name + "': raw " + num(raw[i]) + " outside [" +
                           num(channels[i].raw_min) + ", " + num(channels[i].raw_max) + "]"};
    }
  }
  return std::nullopt;
}

}  // namespace vdr::glove
