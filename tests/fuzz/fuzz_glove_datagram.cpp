// The live glove's UDP datagram (common/glove): parse_datagram against the
// calibration of deploy/glove, as vdr-glove --source udp does for every
// datagram that arrives. A datagram that parses must encode to bytes that
// parse again to the same values.

#include "fuzz_support.hpp"
#include "glove_model.hpp"

#include <vdr/glove/datagram.hpp>

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const vdr::glove::Calibration& calibration = vdr::fuzz::deploy_glove_model().calibration();
  // The first parse without a previous sequence, the second after sequence 7.
  (void)vdr::glove::parse_datagram(data, size, calibration, 7u);
  const vdr::glove::ParseResult result =
      vdr::glove::parse_datagram(data, size, calibration, std::nullopt);
  const auto* datagram = std::get_if<vdr::glove::Datagram>(&result);
  if (datagram == nullptr) return 0;
  const std::vector<std::uint8_t> bytes = vdr::glove::encode_datagram(*datagram);
  const vdr::glove::ParseResult again =
      vdr::glove::parse_datagram(bytes.data(), bytes.size(), calibration, std::nullopt);
  const auto* decoded = std::get_if<vdr::glove::Datagram>(&again);
  if (decoded == nullptr || decoded->sequence != datagram->sequence ||
      decoded->raw != datagram->raw || decoded->wrist.has_value() != datagram->wrist.has_value()) {
    std::fprintf(stderr,
                 "an accepted datagram does not survive encode_datagram and parse_datagram\n");
    std::abort();
  }
  return 0;
}
