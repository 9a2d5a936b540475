// Deployment YAML (deploy/launcher): parse_deployment, then the ${VAR} expansion
// of every text it found, as vdr-launch does before it plans the processes.

#include "fuzz_support.hpp"

#include <vdr/launcher/deployment.hpp>
#include <vdr/launcher/expand.hpp>

#include <optional>
#include <string>

namespace {

std::optional<std::string> lookup(const std::string& name) {
  if (name == "VDR_MODELS" || name == "VDR_DEPLOY") return std::string("/opt/vdr");
  if (name == "EMPTY") return std::string();
  return std::nullopt;
}

void expand(const vdr::launcher::SourceText& text) {
  try {
    (void)vdr::launcher::expand_variables(text, lookup);
  } catch (const vdr::launcher::DeploymentError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const vdr::launcher::DeploymentSpec spec =
        vdr::launcher::parse_deployment(vdr::fuzz::text_of(data, size), "fuzz.yaml");
    if (spec.link) expand(*spec.link);
    if (spec.security_dir) expand(*spec.security_dir);
    for (const auto& [key, value] : spec.env) expand(value);
    for (const auto& service : spec.services) {
      expand(service.program);
      for (const auto& arg : service.args) expand(arg);
      for (const auto& [key, value] : service.env) expand(value);
    }
  } catch (const vdr::launcher::DeploymentError&) {
  }
  return 0;
}
