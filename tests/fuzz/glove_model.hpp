#pragma once
// The glove model of deploy/glove (calibration.yaml, mapping.yaml), loaded
// once per harness process: the one every deployment uses.

#include <vdr/glove/calibration.hpp>
#include <vdr/glove/glove_model.hpp>
#include <vdr/glove/mapping.hpp>

namespace vdr::fuzz {

inline const glove::GloveModel& deploy_glove_model() {
  static const glove::GloveModel model(
      glove::Calibration::from_yaml_file(VDR_SOURCE_DIR "/deploy/glove/calibration.yaml"),
      glove::Mapping::from_yaml_file(VDR_SOURCE_DIR "/deploy/glove/mapping.yaml"));
  return model;
}

}  // namespace vdr::fuzz
