// Grasp parameter YAML (common/grasp): parse_parameters, behind --config of vdr-grasp.

#include "fuzz_support.hpp"

#include <vdr/grasp/parameters.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)vdr::grasp::parse_parameters(vdr::fuzz::text_of(data, size), "fuzz.yaml");
  } catch (const vdr::grasp::ParameterError&) {
  }
  return 0;
}
