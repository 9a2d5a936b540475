#pragma once
// The time-scaling of a scripted motion, shared by scenario files and the
// operator model.

#include <vdr/core/enum_names.hpp>

#include <cstddef>
#include <optional>
#include <string_view>

namespace vdr::glove {

// Time-scaling s(tau) of a segment, tau in [0, 1] -> s in [0, 1].
enum class Profile {
  kMinimumJerk,  // 10 tau^3 - 15 tau^4 + 6 tau^5: zero velocity and acceleration at both ends
  kSmoothstep,   // 3 tau^2 - 2 tau^3: zero velocity at both ends
};

inline constexpr auto kProfileNames = core::enum_names<Profile>("minimum_jerk", "smoothstep");
static_assert(kProfileNames.size() == static_cast<std::size_t>(Profile::kSmoothstep) + 1);

// s(tau); tau is clamped into [0, 1], s(0) == 0 and s(1) == 1 exactly.
double profile_value(Profile profile, double tau);

}  // namespace vdr::glove
