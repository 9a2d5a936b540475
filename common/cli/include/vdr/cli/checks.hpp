#pragma once
// Checks of numeric options. CLI11's NonNegativeNumber, PositiveNumber and
// Range let "nan" through (every comparison with NaN is false) and accept
// "inf" and 1e300 where a program then overflows a duration or a tick count:
// these refuse anything that is not a finite number within its bounds, with
// CLI11's usual message naming the option.

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace vdr::cli {

namespace detail {
// A finite number for which `in_bounds` holds, else a message naming `bounds`.
template <class InBounds>
CLI::Validator finite_number(InBounds in_bounds, const std::string& bounds,
                             const std::string& description) {
  return CLI::Validator(
      [in_bounds, bounds](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "not a number: " + input;
        if (!std::isfinite(v)) return "not a finite number: " + input;
        if (!in_bounds(v)) return "value " + input + " not in range " + bounds;
        return {};
      },
      description);
}
}  // namespace detail

// A finite number in [lo, hi].
inline CLI::Validator finite_range(double lo, double hi) {
  const std::string bounds =
      "[" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]";
  return detail::finite_number([lo, hi](double v) { return v >= lo && v <= hi; }, bounds,
                               "FINITE in " + bounds);
}

// A finite number > 0 and <= hi.
inline CLI::Validator finite_positive(double hi) {
  return detail::finite_number([hi](double v) { return v > 0.0 && v <= hi; },
                               "(0 - " + CLI::detail::to_string(hi) + "]", "FINITE > 0");
}

// Seconds a program may be told to run, wait or linger: 0 .. 10^7 s (116
// days), beyond which tick counts and timeouts would overflow.
inline constexpr double kMaxSeconds = 1e7;

}  // namespace vdr::cli
