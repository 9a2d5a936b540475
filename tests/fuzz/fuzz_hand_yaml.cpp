// Hand descriptions (common/model, load_hand_description): each input as the
// description of the shipped VDR hand, checked against its model as every
// service checks it at start. The shipped descriptions are the seeds.

#include "fuzz_support.hpp"

#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const vdr::model::Model hand =
      vdr::model::Model::from_urdf_file(VDR_SOURCE_DIR "/deploy/models/vdr_hand.urdf");
  const std::string path = vdr::fuzz::write_input_file(data, size, ".hand.yaml");
  try {
    const vdr::model::HandDescription d = vdr::model::load_hand_description(path, hand);
    // What the services then use: every name is a link of the hand.
    for (const auto& tip : d.fingertips) (void)hand.link(tip.link);
    (void)hand.link(d.palm);
  } catch (const vdr::model::ModelError&) {
  }
  return 0;
}
