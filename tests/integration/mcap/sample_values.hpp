#pragma once
// Samples of every topic type with a distinct value in every field. Their
// JSON as @foxglove/omgidl-serialization decodes them is vdr::msg_json's
// with kMcapJson: enums as numbers, 64-bit integers as decimal text (BigInt
// there).

#include <vdr/msg_json/msg_json.hpp>

#include <cstdint>
#include <string>

namespace vdr::test {

// Successive distinct values: doubles that binary fractions cannot hold
// exactly, 64-bit integers above 2^53, names, enums and flags.
class ValueGen {
 public:
  explicit ValueGen(std::uint64_t seed) : k_(seed * 1000) {}
  double real() {
    const std::uint64_t k = ++k_;
    return -3.0 + 1.0 / static_cast<double>(k % 97 + 3) + static_cast<double>(k) * 1e-3;
  }
  std::uint64_t u64() { return 9'007'199'254'740'993ULL + ++k_ * 1'000'003ULL; }
  std::uint32_t u32() { return static_cast<std::uint32_t>(++k_ * 7919U); }
  bool flag() { return (++k_ & 1U) != 0; }
  std::string name(const char* prefix) { return prefix + std::to_string(++k_); }
  std::uint32_t pick(std::uint32_t n) { return static_cast<std::uint32_t>(++k_ % n); }

 private:
  std::uint64_t k_;
};

void fill(msg::HandCommand& s, ValueGen& g);
void fill(msg::HandState& s, ValueGen& g);
void fill(msg::ContactSet& s, ValueGen& g);
void fill(msg::ContactForces& s, ValueGen& g);
void fill(msg::GraspStatus& s, ValueGen& g);
void fill(msg::GraspEvent& s, ValueGen& g);
void fill(msg::ObjectState& s, ValueGen& g);
void fill(msg::RobotState& s, ValueGen& g);
void fill(msg::CommandAck& s, ValueGen& g);

inline constexpr msg_json::Options kMcapJson{msg_json::EnumStyle::kNumber,
                                             msg_json::U64Style::kText};

}  // namespace vdr::test
