// The glove's YAML files (common/glove): each input is read as all four of
// them, as vdr-glove reads them — a calibration and a mapping (each made into
// a glove model with the shipped other half, as --calibration and --mapping
// are), a scripted scenario (--scenario) and an operator model (--operator)
// — and a file that loads is then used: the scenario and the operator are
// sampled across their duration, the model turns a mid-range datagram's
// channels into joint positions. The real files of deploy/glove are the seeds.

#include "fuzz_support.hpp"
#include "glove_model.hpp"

#include <vdr/glove/calibration.hpp>
#include <vdr/glove/error.hpp>
#include <vdr/glove/glove_model.hpp>
#include <vdr/glove/mapping.hpp>
#include <vdr/glove/operator_source.hpp>
#include <vdr/glove/scenario_source.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

// Every channel in the middle of its calibrated range, turned into joint positions.
void convert_mid_range(const vdr::glove::GloveModel& model) {
  std::vector<double> raw;
  for (const auto& c : model.calibration().channels()) raw.push_back(0.5 * (c.raw_min + c.raw_max));
  std::vector<vdr::glove::JointValue> joints;
  if (!model.check(raw)) model.to_joints(raw, joints);
}

// Samples a source at 8 times across its duration (a huge duration is refused at load).
void sample_across(vdr::glove::Source& source) {
  const double duration_s = source.duration_s();
  const double end_s = std::isfinite(duration_s) ? duration_s : 60.0;
  for (int i = 0; i <= 8; ++i) (void)source.sample_at(end_s * i / 8.0);
  (void)source.describe();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vdr::glove;
  const std::string text = vdr::fuzz::text_of(data, size);
  try {
    convert_mid_range(GloveModel(Calibration::from_yaml_string(text, "calibration.yaml"),
                                 vdr::fuzz::deploy_glove_model().mapping()));
  } catch (const GloveError&) {
  }
  try {
    convert_mid_range(GloveModel(vdr::fuzz::deploy_glove_model().calibration(),
                                 Mapping::from_yaml_string(text, "mapping.yaml")));
  } catch (const GloveError&) {
  }
  try {
    ScenarioSource scenario = ScenarioSource::from_yaml_string(text, "scenario.yaml");
    sample_across(scenario);
  } catch (const GloveError&) {
  }
  try {
    OperatorSource source(OperatorConfig::from_yaml_string(text, "operator.yaml"));
    sample_across(source);
  } catch (const GloveError&) {
  }
  return 0;
}
