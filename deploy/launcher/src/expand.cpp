#include <vdr/launcher/expand.hpp>

#include <cctype>

namespace vdr::launcher {
namespace {

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

[[noreturn]] void fail(const SourceText& text, const std::string& what) {
  throw DeploymentError(text.location + ": " + what + " in '" + text.text + "'");
}

}  // namespace

std::string expand_variables(const SourceText& text, const VariableLookup& lookup) {
  const std::string& in = text.text;
  std::string out;
  out.reserve(in.size());
  std::size_t i = 0;
  while (i < in.size()) {
    if (in.compare(i, 3, "$${") == 0) {
      out += "${";
      i += 3;
      continue;
    }
    if (in.compare(i, 2, "${") != 0) {
      out += in[i];
      ++i;
      continue;
    }
    const std::size_t close = in.find('}', i + 2);
    if (close == std::string::npos) fail(text, "unterminated variable reference '${'");
    const std::string reference = in.substr(i + 2, close - i - 2);
    // ${NAME:-default}: the default (taken literally) when NAME is unset or empty.
    const std::size_t default_at = reference.find(":-");
    const std::string name = reference.substr(0, default_at);
    if (name.empty()) fail(text, "empty variable reference '${" + reference + "}'");
    bool valid = is_name_start(name.front());
    for (const char c : name) valid = valid && is_name_char(c);
    if (!valid) fail(text, "invalid variable name '" + name + "'");
    const std::optional<std::string> value = lookup(name);
    if (default_at != std::string::npos) {
      out += value && !value->empty() ? *value : reference.substr(default_at + 2);
    } else {
      if (!value) fail(text, "unknown variable '" + name + "'");
      out += *value;
    }
    i = close + 1;
  }
  return out;
}

}  // namespace vdr::launcher
