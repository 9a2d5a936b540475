// URDF loader (common/model): Model::from_urdf_string, the path every program's
// --model and every scene model takes. Anything but a Model or a ModelError is
// a finding.

#include "fuzz_support.hpp"

#include <vdr/model/model.hpp>

#include <console_bridge/console.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // urdfdom's warnings for the inputs that load would flood the output.
  static const bool quiet = [] {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
    return true;
  }();
  (void)quiet;
  try {
    const vdr::model::Model model = vdr::model::Model::from_urdf_string(
        vdr::fuzz::text_of(data, size), "fuzz.urdf", VDR_SOURCE_DIR "/deploy/models");
    Eigen::VectorXd q = (model.lower_limits() + model.upper_limits()) / 2.0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (!std::isfinite(q[i])) q[i] = 0.0;
    }
    model.clamp(q);
    (void)model.total_mass_kg();
  } catch (const vdr::model::ModelError&) {
  }
  return 0;
}
