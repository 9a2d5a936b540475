// The link string (common/link): parse_link_config, from --link, $VDR_LINK and
// a deployment's `link`. A config that parses must print as text that parses
// back to the same values (link.hpp promises it).

#include "fuzz_support.hpp"

#include <vdr/link/link.hpp>

#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdr::fuzz::text_of(data, size);
  (void)vdr::link::link_segment_from_string(text);
  (void)vdr::link::link_preset_from_string(text);
  vdr::link::LinkConfig config;
  try {
    config = vdr::link::parse_link_config(text);
  } catch (const vdr::link::LinkError&) {
    return 0;
  }
  const std::string printed = vdr::link::to_string(config);
  const vdr::link::LinkConfig again = vdr::link::parse_link_config(printed);
  if (vdr::link::to_string(again) != printed) {
    std::fprintf(stderr, "'%s' prints as '%s', which parses back as '%s'\n", text.c_str(),
                 printed.c_str(), vdr::link::to_string(again).c_str());
    std::abort();
  }
  return 0;
}
