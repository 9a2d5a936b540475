#pragma once
// --package-path for the programs that load robot descriptions: folders
// searched for the packages of package:// mesh URIs, before
// $VDR_PACKAGE_PATH and $ROS_PACKAGE_PATH (vdr/model/package_path.hpp).
// Header-only, so that vdr_service itself does not depend on vdr_model.

#include <vdr/model/package_path.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace vdr::service {

inline void add_package_path_option(CLI::App& app) {
  app.add_option_function<std::vector<std::string>>(
      "--package-path",
      [](const std::vector<std::string>& folders) {
        for (const auto& f : folders) model::add_package_path(f);
      },
      "Folders (separated by ':', or the option repeated) searched for the packages of "
      "package:// mesh URIs, before $VDR_PACKAGE_PATH and $ROS_PACKAGE_PATH "
      "(docs/hand_model.md)");
}

}  // namespace vdr::service
