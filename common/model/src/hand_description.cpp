#include <vdr/model/hand_description.hpp>

#include <vdr/yaml/yaml.hpp>

#include <filesystem>
#include <set>
#include <system_error>

namespace vdr::model {

namespace fs = std::filesystem;

const Fingertip* HandDescription::fingertip_of_link(std::string_view link) const {
  for (const Fingertip& f : fingertips) {
    if (f.link == link) return &f;
  }
  return nullptr;
}

const Fingertip* HandDescription::fingertip_of_finger(std::string_view finger) const {
  for (const Fingertip& f : fingertips) {
    if (f.finger == finger) return &f;
  }
  return nullptr;
}

std::string hand_description_path(const std::string& urdf_path) {
  fs::path p(urdf_path);
  if (p.extension() == ".urdf") p.replace_extension();
  return p.string() + ".hand.yaml";
}

HandDescription load_hand_description(const std::string& path, const Model& hand) {
  const yaml::Document doc = yaml::parse_document(yaml::read_file(path, &yaml::raise<ModelError>),
                                                  path, &yaml::raise<ModelError>);
  const yaml::Reader& r = doc.reader;
  const YAML::Node& root = doc.root;
  r.require_map(root, "");
  r.check_keys(root, "", {"palm", "fingertips", "contact_links", "glove_mapping"});
  const auto require_link = [&](const YAML::Node& node, const std::string& key) {
    std::string name = r.text(node, key);
    if (hand.link_index(name) < 0) {
      r.fail(node, key, "'" + name + "' is not a link of " + hand.source());
    }
    return name;
  };

  HandDescription out;
  out.source = path;
  out.palm = require_link(r.require(root, "", "palm"), "palm");

  const YAML::Node tips = r.require(root, "", "fingertips");
  r.require_sequence(tips, "fingertips");
  std::set<std::string> fingers;
  std::set<std::string> tip_links;
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const std::string at = yaml::index_path("fingertips", i);
    const YAML::Node tip = tips[i];
    r.require_map(tip, at);
    r.check_keys(tip, at, {"link", "finger", "push_axis"});
    Fingertip f;
    f.link = require_link(r.require(tip, at, "link"), yaml::join_path(at, "link"));
    f.finger = tip["finger"] ? r.text(tip["finger"], yaml::join_path(at, "finger")) : f.link;
    if (tip["push_axis"]) {
      const std::string key = yaml::join_path(at, "push_axis");
      const Eigen::Vector3d axis = r.vector3(tip["push_axis"], key);
      if (!(axis.norm() > 1e-9)) r.fail(tip["push_axis"], key, "must not be zero");
      f.push_axis_link = axis.normalized();
    }
    if (!tip_links.insert(f.link).second) {
      r.fail(tip, at, "link '" + f.link + "' is a fingertip already");
    }
    if (!fingers.insert(f.finger).second) {
      r.fail(tip, at, "finger '" + f.finger + "' is named twice");
    }
    out.fingertips.push_back(std::move(f));
  }

  if (const YAML::Node links = root["contact_links"]; links && !links.IsNull()) {
    r.require_sequence(links, "contact_links");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < links.size(); ++i) {
      const std::string at = yaml::index_path("contact_links", i);
      std::string name = require_link(links[i], at);
      if (hand.link(name).collisions.empty()) {
        r.fail(links[i], at, "link '" + name + "' has no collision element in " + hand.source());
      }
      if (!seen.insert(name).second) r.fail(links[i], at, "'" + name + "' is listed twice");
      out.contact_links.push_back(std::move(name));
    }
  }

  if (const YAML::Node mapping = root["glove_mapping"]; mapping && !mapping.IsNull()) {
    const std::string name = r.text(mapping, "glove_mapping");
    fs::path file(name);
    if (file.is_relative()) file = fs::path(path).parent_path() / file;
    std::error_code error;
    if (!fs::is_regular_file(file, error)) {
      r.fail(mapping, "glove_mapping", "'" + file.lexically_normal().string() + "' does not exist");
    }
    out.glove_mapping = fs::weakly_canonical(fs::absolute(file)).string();
  }
  return out;
}

HandDescription derive_hand_description(const Model& hand) {
  HandDescription out;
  out.source = hand.source();
  out.derived = true;
  const std::string file = hand_description_path(hand.source());
  out.palm = hand.root().name;
  out.warnings.push_back("no hand description " + file + ": palm taken as the root link '" +
                         out.palm + "'");
  std::string tips;
  for (const Link& link : hand.links()) {
    if (!link.child_links.empty() || link.collisions.empty() || link.index == 0) continue;
    Fingertip f;
    f.link = link.name;
    f.finger = link.name;
    tips += (tips.empty() ? "'" : ", '") + link.name + "'";
    out.fingertips.push_back(std::move(f));
  }
  out.warnings.push_back(
      tips.empty()
          ? "no hand description " + file + ": no fingertips (no leaf link has collision elements)"
          : "no hand description " + file + ": fingertips taken as the leaf links " + tips +
                ", each pushing along its +z");
  return out;
}

HandDescription find_hand_description(const Model& hand) {
  const std::string path = hand_description_path(hand.source());
  std::error_code error;
  if (fs::is_regular_file(path, error)) return load_hand_description(path, hand);
  return derive_hand_description(hand);
}

}  // namespace vdr::model
