#pragma once
// Inputs shaped like the §7.2 scenario's, shared by the conversion tests:
// the shipped hand, a glove sample for every actuated joint, a contact set of
// the three fingertips on the cylinder plus the cylinder on the table.

#include <vdr/collision/contact.hpp>
#include <vdr/glove/source.hpp>
#include <vdr/model/model.hpp>

#include <string>
#include <vector>

namespace vdr::test {

model::Model shipped_hand();

// Every actuated joint of `hand` at `value` rad, the wrist at (x, 0.1, 0.2).
glove::GloveSample glove_sample(const model::Model& hand, double value, double x);

// Names the contact set views: they must outlive it.
struct ContactNames {
  std::vector<std::string> links{"thumb_tip", "index_tip", "middle_tip"};
  std::string object{"cylinder"};
  std::string support{"table"};
};

// Three fingertip contacts (kinds sorted as the collision scene sorts them),
// then the object on the support; `depth` sets every depth.
collision::ContactSet contact_set(const ContactNames& names, double depth);

}  // namespace vdr::test
