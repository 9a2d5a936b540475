#pragma once
// Which file, if any, an HTTP request target names (docs/viz.md):
//   /               -> <web root>/index.html
//   /app/<path>     -> <web root>/<path>
//   /three/<path>   -> <web root>/node_modules/three/<path>
//   /models/<path>  -> <models dir>/<path>
//   /meshes/<n>/<name> -> exactly the mesh files the scene builder listed
//                      (meshes outside the models folder, e.g. found
//                      through the package path), and nothing else
// Nothing outside those roots is ever served: "..", ".", empty segments,
// backslashes, NUL and absolute paths are refused (400), also when
// percent-encoded, and so is a '%' left after decoding (double encoding);
// a file that a symbolic link takes outside its root is 404. Pure path
// logic; the caller reads the file.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vdr::viz {

struct StaticFile {
  int status{404};             // 200: `path` is a regular file to send; else 400 or 404
  std::filesystem::path path;  // absolute, canonical (status 200 only)
  std::string content_type;    // status 200 only
  std::string reason;          // why not, for the response body (status != 200)
};

// One mesh served by its own URL: `url` is the request path exactly as the
// scene names it ("/meshes/0/part.stl", percent-encoded), `file` the
// absolute path it serves.
struct MeshFile {
  std::string url;
  std::filesystem::path file;
};

// "text/html; charset=utf-8", "text/javascript; charset=utf-8", ... by the
// file's extension; "application/octet-stream" for an unknown one.
std::string content_type_for(const std::filesystem::path& file);

// Decodes %XX escapes; false for a malformed escape.
bool percent_decode(std::string_view in, std::string& out);

class StaticFileResolver {
 public:
  // Neither folder needs to exist (then its routes answer 404). `meshes`:
  // the only files /meshes/ serves, each under its own URL.
  StaticFileResolver(std::filesystem::path web_root, std::filesystem::path models_dir,
                     std::vector<MeshFile> meshes = {});

  // `target`: the request target as received, e.g. "/app/main.js?v=2".
  StaticFile resolve(std::string_view target) const;

  const std::filesystem::path& web_root() const { return web_root_; }
  const std::filesystem::path& models_dir() const { return models_dir_; }

 private:
  StaticFile under(const std::filesystem::path& root, std::string_view relative) const;

  std::filesystem::path web_root_;
  std::filesystem::path models_dir_;
  std::vector<MeshFile> meshes_;
};

}  // namespace vdr::viz
