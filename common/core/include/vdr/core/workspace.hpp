#pragma once
// The workspace every pose that enters the system must lie in. A hand or an
// object kilometres away is no teleoperation input but a fault (a corrupt
// datagram, a runaway writer), and positions near the largest doubles
// overflow FCL's bounding volumes: commands, hand states and object states
// outside it are rejected where they enter, with a reason.

#include <cmath>

namespace vdr::core {

// |x|, |y| and |z| of every position, m, in the world frame.
inline constexpr double kWorkspaceHalfExtentM = 100.0;

// True for a finite position inside the workspace.
inline bool within_workspace(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) &&
         std::abs(x) <= kWorkspaceHalfExtentM && std::abs(y) <= kWorkspaceHalfExtentM &&
         std::abs(z) <= kWorkspaceHalfExtentM;
}

}  // namespace vdr::core
