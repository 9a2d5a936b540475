#pragma once
// GloveSample -> HandCommand, and what the operator model perceives of
// ContactForces: the glove service's only contact with the IDL types.

#include <vdr/glove/source.hpp>

#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vdr::glove_service {

// Fills `out` from `sample`. `source_stamp_ns`: the sample's nominal time
// (system clock, ns); `publish_stamp_ns`: when it is published.
void to_hand_command(const glove::GloveSample& sample, const std::string& source_id,
                     std::uint64_t sequence_number, std::uint64_t source_stamp_ns,
                     std::uint64_t publish_stamp_ns, msg::HandCommand& out);

// The fingertip contact force the operator feels, N: the sum of the normal
// forces of the contacts between `object` and any of `fingertip_links`.
double fingertip_force_n(const msg::ContactForces& forces, const std::string& object,
                         const std::vector<std::string>& fingertip_links);

}  // namespace vdr::glove_service
