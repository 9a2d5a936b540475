#include <vdr/glove/profile.hpp>

#include <algorithm>

namespace vdr::glove {

double profile_value(Profile profile, double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  switch (profile) {
    case Profile::kMinimumJerk:
      return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
    case Profile::kSmoothstep:
      return t * t * (3.0 - 2.0 * t);
  }
  return t;
}

}  // namespace vdr::glove
