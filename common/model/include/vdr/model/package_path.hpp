#pragma once
// package://NAME/REST mesh URIs, the convention of ROS robot descriptions,
// resolved the way ROS finds a package (docs/hand_model.md, "Package URIs"),
// without ROS: the package NAME is a folder that holds a package.xml whose
// <name> is NAME, or a folder called NAME.

#include <string>
#include <vector>

namespace vdr::model {

// Adds folders (a list separated by ':') to the front of the search path,
// after any added before: a program's --package-path. Thread-safe (services
// composed in one process each add theirs).
void add_package_path(const std::string& folders);

// The folders searched for packages, in order: those added with
// add_package_path(), then $VDR_PACKAGE_PATH, then $ROS_PACKAGE_PATH, each a
// list separated by ':' (empty entries skipped).
std::vector<std::string> package_search_path();

// The absolute path of the file package://NAME/REST names. Looked for, in
// order: the URDF's folder and the folders above it (one of them is the
// package: it holds a package.xml naming NAME, or is called NAME and holds
// a package.xml); then each folder F of `search_path`: F itself when its
// package.xml names NAME, F/NAME, then the packages below F (a package.xml
// naming NAME, at most 4 levels down). Throws ModelError naming `where`, the
// URI and what was searched when the package or the file is not found.
std::string resolve_package_uri(const std::string& uri, const std::string& urdf_dir,
                                const std::vector<std::string>& search_path,
                                const std::string& where);

}  // namespace vdr::model
