#include <vdr/viz/static_files.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <system_error>
#include <utility>

namespace vdr::viz {
namespace {

namespace fs = std::filesystem;

StaticFile refused(int status, std::string reason) {
  StaticFile f;
  f.status = status;
  f.reason = std::move(reason);
  return f;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// True when `path` is `root` or lies below it (both canonical).
bool inside(const fs::path& root, const fs::path& path) {
  auto r = root.begin();
  auto p = path.begin();
  for (; r != root.end(); ++r, ++p) {
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

}  // namespace

std::string content_type_for(const fs::path& file) {
  static const std::array<std::pair<const char*, const char*>, 17> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"},
      {".stl", "model/stl"},
      {".obj", "model/obj"},
      {".dae", "model/vnd.collada+xml"},
      {".glb", "model/gltf-binary"},
      {".gltf", "model/gltf+json"},
  }};
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& [e, type] : kTypes) {
    if (ext == e) return type;
  }
  return "application/octet-stream";
}

bool percent_decode(std::string_view in, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out += in[i];
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int hi = hex_value(in[i + 1]);
    const int lo = hex_value(in[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return true;
}

StaticFileResolver::StaticFileResolver(fs::path web_root, fs::path models_dir,
                                       std::vector<MeshFile> meshes)
    : web_root_(std::move(web_root)),
      models_dir_(std::move(models_dir)),
      meshes_(std::move(meshes)) {}

StaticFile StaticFileResolver::resolve(std::string_view target) const {
  // The query and the fragment do not name the file.
  const std::size_t end = target.find_first_of("?#");
  std::string_view path = target.substr(0, end);
  if (path == "/" || path == "/index.html") return under(web_root_, "index.html");
  if (starts_with(path, "/app/")) return under(web_root_, path.substr(5));
  if (starts_with(path, "/three/"))
    return under(web_root_ / "node_modules" / "three", path.substr(7));
  if (starts_with(path, "/models/")) return under(models_dir_, path.substr(8));
  if (starts_with(path, "/meshes/")) {
    // Compared as sent, not decoded: a listed URL is the only spelling.
    for (const auto& m : meshes_) {
      if (m.url != path) continue;
      std::error_code ec;
      if (!fs::is_regular_file(m.file, ec)) return refused(404, "mesh file is gone");
      StaticFile out;
      out.status = 200;
      out.path = m.file;
      out.content_type = content_type_for(m.file);
      return out;
    }
    return refused(404, "not a mesh of the loaded models");
  }
  return refused(404, "no such route");
}

StaticFile StaticFileResolver::under(const fs::path& root, std::string_view relative) const {
  std::string decoded;
  if (!percent_decode(relative, decoded)) return refused(400, "malformed percent-encoding");
  if (decoded.empty()) return refused(404, "no file named");
  if (decoded.find('\0') != std::string::npos) return refused(400, "NUL in the path");
  if (decoded.find('\\') != std::string::npos) return refused(400, "backslash in the path");
  // A '%' after decoding was encoded twice: a proxy or a second decoder
  // could turn "%252e%252e" into "..", so no such name is served.
  if (decoded.find('%') != std::string::npos) return refused(400, "'%' after decoding the path");
  if (decoded.front() == '/') return refused(400, "absolute path");
  std::size_t start = 0;
  while (start <= decoded.size()) {
    const std::size_t slash = std::min(decoded.find('/', start), decoded.size());
    const std::string_view segment = std::string_view(decoded).substr(start, slash - start);
    if (segment.empty() || segment == "." || segment == "..") {
      return refused(400, "'.', '..' or an empty segment in the path");
    }
    start = slash + 1;
  }
  std::error_code ec;
  const fs::path canonical_root = fs::canonical(root, ec);
  if (ec) return refused(404, "not found");
  const fs::path file = fs::canonical(canonical_root / fs::path(decoded), ec);
  if (ec) return refused(404, "not found");
  // A symbolic link may point anywhere: what counts is where the file is.
  if (!inside(canonical_root, file)) return refused(404, "not found");
  if (!fs::is_regular_file(file, ec)) return refused(404, "not a file");
  StaticFile out;
  out.status = 200;
  out.path = file;
  out.content_type = content_type_for(file);
  return out;
}

}  // namespace vdr::viz
