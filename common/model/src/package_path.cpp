#include <vdr/model/model.hpp>
#include <vdr/model/package_path.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>

namespace vdr::model {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxSearchDepth = 4;
constexpr std::uintmax_t kMaxManifestBytes = 1 << 20;

void append_list(const char* text, std::vector<std::string>& out) {
  if (text == nullptr) return;
  std::stringstream in(text);
  std::string entry;
  while (std::getline(in, entry, ':')) {
    if (!entry.empty()) out.push_back(entry);
  }
}

// The <name> of the package.xml in `dir`, if it has one.
std::optional<std::string> manifest_name(const fs::path& dir) {
  const fs::path manifest = dir / "package.xml";
  std::error_code error;
  if (!fs::is_regular_file(manifest, error)) return std::nullopt;
  const auto size = fs::file_size(manifest, error);
  if (error || size > kMaxManifestBytes) return std::nullopt;
  std::ifstream in(manifest, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  static const std::regex name(R"(<name>\s*([^<\s]+)\s*</name>)");
  std::smatch m;
  const std::string content = text.str();
  if (!std::regex_search(content, m, name)) return std::nullopt;
  return m[1].str();
}

bool is_dir(const fs::path& p) {
  std::error_code error;
  return fs::is_directory(p, error);
}

// A package named `name` below `root`, breadth first, at most kMaxSearchDepth levels down.
std::optional<fs::path> find_below(const fs::path& root, const std::string& name) {
  std::vector<fs::path> level{root};
  for (int depth = 0; depth < kMaxSearchDepth && !level.empty(); ++depth) {
    std::vector<fs::path> next;
    for (const fs::path& dir : level) {
      std::error_code error;
      for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, error),
           end;
           !error && it != end; it.increment(error)) {
        if (!it->is_directory(error) || it->is_symlink(error)) continue;
        const fs::path child = it->path();
        const auto child_name = manifest_name(child);
        if (child_name == name) return child;
        // ROS does not descend into a package, nor into hidden folders.
        if (!child_name && child.filename().string().rfind('.', 0) != 0) next.push_back(child);
      }
    }
    level = std::move(next);
  }
  return std::nullopt;
}

std::mutex added_mutex;
std::vector<std::string> added;  // guarded by added_mutex

}  // namespace

void add_package_path(const std::string& folders) {
  std::lock_guard<std::mutex> lock(added_mutex);
  append_list(folders.c_str(), added);
}

std::vector<std::string> package_search_path() {
  std::vector<std::string> out;
  {
    std::lock_guard<std::mutex> lock(added_mutex);
    out = added;
  }
  append_list(std::getenv("VDR_PACKAGE_PATH"), out);
  append_list(std::getenv("ROS_PACKAGE_PATH"), out);
  return out;
}

std::string resolve_package_uri(const std::string& uri, const std::string& urdf_dir,
                                const std::vector<std::string>& search_path,
                                const std::string& where) {
  const std::string scheme = "package://";
  const std::string rest_of_uri = uri.substr(scheme.size());
  const auto slash = rest_of_uri.find('/');
  const std::string name = rest_of_uri.substr(0, slash);
  const std::string rest = slash == std::string::npos ? "" : rest_of_uri.substr(slash + 1);
  if (name.empty() || rest.empty() || name == "." || name == "..") {
    throw ModelError(where + ": mesh '" + uri + "': a package URI is package://NAME/PATH");
  }
  std::optional<fs::path> package;
  // The URDF's own package: its folder or one above it.
  for (fs::path dir = fs::absolute(urdf_dir).lexically_normal(); !package;
       dir = dir.parent_path()) {
    const auto own = manifest_name(dir);
    if (own == name || (own && dir.filename() == name)) package = dir;
    if (dir == dir.root_path() || dir.parent_path() == dir) break;
  }
  for (const std::string& root_text : search_path) {
    if (package) break;
    const fs::path root = fs::absolute(root_text).lexically_normal();
    if (!is_dir(root)) continue;
    if (manifest_name(root) == name) {
      package = root;
    } else if (is_dir(root / name)) {
      package = root / name;
    } else {
      package = find_below(root, name);
    }
  }
  if (!package) {
    std::string searched = "the URDF's folder " +
                           fs::absolute(urdf_dir).lexically_normal().string() +
                           " and those above it";
    if (search_path.empty()) {
      searched += "; no package path is set (VDR_PACKAGE_PATH, ROS_PACKAGE_PATH or --package-path)";
    } else {
      searched += "; the package path:";
      for (const auto& root : search_path) searched += " " + root;
    }
    throw ModelError(where + ": mesh '" + uri + "': package '" + name + "' not found (searched " +
                     searched + ")");
  }
  const fs::path file = (*package / rest).lexically_normal();
  std::error_code error;
  if (!fs::is_regular_file(file, error)) {
    throw ModelError(where + ": mesh '" + uri + "': package '" + name + "' is " +
                     package->string() + ", but it has no file '" + rest + "'");
  }
  return fs::absolute(file).string();
}

}  // namespace vdr::model
