#pragma once
// One table of names for an enum whose enumerators run 0..N-1: the same table
// gives the name of a value and the value of a name, so that the two
// directions cannot drift apart.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace vdr::core {

template <typename Enum, std::size_t N>
struct EnumNames {
  std::array<std::string_view, N> names;  // names[i] is the name of Enum(i)

  static constexpr std::size_t size() { return N; }

  // "unknown" for a value outside 0..N-1.
  constexpr std::string_view operator()(Enum value) const {
    const auto i = static_cast<std::size_t>(value);
    return i < N ? names[i] : std::string_view{"unknown"};
  }

  // nullopt for any text that is not one of the names.
  constexpr std::optional<Enum> parse(std::string_view text) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (names[i] == text) return static_cast<Enum>(i);
    }
    return std::nullopt;
  }

  // "a, b, c", for messages that list what is allowed.
  std::string joined(std::string_view separator = ", ") const {
    std::string out;
    for (const auto name : names) {
      if (!out.empty()) out += separator;
      out += name;
    }
    return out;
  }
};

// EnumNames<Enum, N> with N the number of names given, so that a
// static_assert against the enum's last value catches a missing name.
template <typename Enum, typename... Names>
constexpr EnumNames<Enum, sizeof...(Names)> enum_names(Names... names) {
  return {{std::string_view{names}...}};
}

}  // namespace vdr::core
