#pragma once
// ${NAME} expansion in deployment files. NAME is [A-Za-z_][A-Za-z0-9_]*; ${NAME:-default} gives
// the default (literal text up to the first '}') when NAME is unset or empty, so a file can name
// a setting that `vdr-launch --set NAME=...` or the environment may change; "$${" stands for a
// literal "${" (so shell scripts can still use ${x}); any other '$' is kept as it is.

#include <functional>
#include <optional>
#include <string>

#include <vdr/launcher/deployment.hpp>

namespace vdr::launcher {

// The value of a variable, nullopt when it is not defined.
using VariableLookup = std::function<std::optional<std::string>(const std::string& name)>;

// Throws DeploymentError naming `text.location` and the variable when a variable is unknown, or
// the reference is malformed (unterminated, empty or invalid name).
std::string expand_variables(const SourceText& text, const VariableLookup& lookup);

}  // namespace vdr::launcher
