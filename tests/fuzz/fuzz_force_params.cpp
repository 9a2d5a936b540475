// Force parameter YAML (common/force): parse_parameters, behind --config of vdr-force.

#include "fuzz_support.hpp"

#include <vdr/force/parameters.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)vdr::force::parse_parameters(vdr::fuzz::text_of(data, size), "fuzz.yaml");
  } catch (const vdr::force::ParameterError&) {
  }
  return 0;
}
