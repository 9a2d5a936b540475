#pragma once
// The glove's files are read with vdr_yaml; its problems are GloveErrors.
// Private to vdr_glove.

#include <vdr/glove/error.hpp>
#include <vdr/yaml/yaml.hpp>

namespace vdr::glove::detail {

inline constexpr yaml::Raise kRaise = &yaml::raise<GloveError>;

}  // namespace vdr::glove::detail
