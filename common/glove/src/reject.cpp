#include <vdr/glove/reject.hpp>

#include <vdr/core/enum_names.hpp>

#include <numeric>

namespace vdr::glove {

std::string_view to_string(RejectReason reason) {
  static constexpr auto kNames = core::enum_names<RejectReason>(
      "too_short", "bad_magic", "bad_version", "bad_flags", "length_mismatch",
      "wrong_channel_count", "malformed", "not_a_number", "infinite", "out_of_range",
      "non_unit_quaternion", "stale");
  static_assert(kNames.size() == kNumRejectReasons);
  return kNames(reason);
}

std::uint64_t RejectCounts::total() const {
  return std::accumulate(counts_.begin(), counts_.end(), std::uint64_t{0});
}

std::string RejectCounts::to_string() const {
  const std::uint64_t n = total();
  if (n == 0) return "none";
  std::string out = std::to_string(n) + " rejected (";
  bool first = true;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    if (counts_[i] == 0) continue;
    if (!first) out += ", ";
    first = false;
    out += std::to_string(counts_[i]) + " " +
           std::string(glove::to_string(static_cast<RejectReason>(i)));
  }
  return out + ")";
}

}  // namespace vdr::glove
