#pragma once
// What the services need to know about a hand beyond its URDF: which link is
// the palm, which links are fingertips and which way each pushes, which links
// may touch the object, and which glove mapping drives its joints. One YAML
// file per hand beside its URDF (`<name>.hand.yaml` beside `<name>.urdf`;
// format in docs/hand_model.md), checked against the model; derived from the
// model, with a warning for each guess, when the file is absent.

#include <vdr/model/model.hpp>

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace vdr::model {

struct Fingertip {
  std::string link;
  std::string finger;  // what tools call it (vdr-validate-force --finger); the link by default
  // Unit, link frame: the direction in which the tip pushes on what it
  // touches (paper, eq. 2's D_f axis; docs/force.md).
  Eigen::Vector3d push_axis_link{Eigen::Vector3d::UnitZ()};
};

struct HandDescription {
  std::string source;   // the file read, or the URDF it was derived from
  bool derived{false};  // no file: everything below was derived from the model
  std::string palm;     // the link a grasped object is attached to
  std::vector<Fingertip> fingertips;
  // Hand links that may touch objects; empty: every link with collision elements.
  std::vector<std::string> contact_links;
  std::string glove_mapping;  // absolute path of the glove mapping, empty when none is named
  // One line per guess made while deriving, for the service's log.
  std::vector<std::string> warnings;

  // nullptr when `link` is no fingertip.
  const Fingertip* fingertip_of_link(std::string_view link) const;
  // nullptr when no fingertip has that finger name.
  const Fingertip* fingertip_of_finger(std::string_view finger) const;
};

// `<urdf without .urdf>.hand.yaml`: where a hand's description lives.
std::string hand_description_path(const std::string& urdf_path);

// Reads the description at `path` and checks it against `hand`. Throws
// ModelError naming the file, the line and the key: a link the model lacks
// (naming the model's file), a contact link without collision elements, a
// zero push axis, a finger named twice, a glove mapping that does not exist,
// an unknown key.
HandDescription load_hand_description(const std::string& path, const Model& hand);

// The description beside the hand's URDF (Model::source()) when that file
// exists, else derive_hand_description().
HandDescription find_hand_description(const Model& hand);

// What can be derived from the model alone: the root link as palm, the leaf
// links with collision elements as fingertips pushing along their +z, every
// link with collision elements as a contact link, no glove mapping; each with
// a warning saying so and naming the file that would settle it.
HandDescription derive_hand_description(const Model& hand);

}  // namespace vdr::model
