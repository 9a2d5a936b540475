// Which file a request target names, and that nothing outside the web root,
// three.js and the models folder is ever served, however the path is spelt.

#include <vdr/viz/static_files.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace vdr::viz {
namespace {

namespace fs = std::filesystem;

class VizStaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    base = fs::temp_directory_path() / ("vdr_viz_static_" + std::to_string(::getpid()));
    fs::remove_all(base);
    web = base / "web";
    models = base / "models";
    fs::create_directories(web / "js");
    fs::create_directories(web / "node_modules/three/build");
    fs::create_directories(models / "meshes");
    write(web / "index.html");
    write(web / "js/main.mjs");
    write(web / "style.css");
    write(web / "node_modules/three/build/three.module.js");
    write(models / "meshes/part.stl");
    write(models / "hand.urdf");
    write(base / "secret.txt");
    fs::create_symlink(base / "secret.txt", web / "link_out.txt");
    fs::create_symlink(web / "style.css", web / "link_in.css");
  }
  void TearDown() override { fs::remove_all(base); }

  static void write(const fs::path& p) { std::ofstream(p) << p.filename().string(); }

  StaticFile get(const std::string& target) const {
    return StaticFileResolver(web, models).resolve(target);
  }

  fs::path base, web, models;
};

TEST_F(VizStaticFiles, RoutesMapToTheirRoots) {
  const StaticFile index = get("/");
  ASSERT_EQ(index.status, 200) << index.reason;
  EXPECT_EQ(index.path, fs::canonical(web / "index.html"));
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(get("/index.html").path, index.path);

  const StaticFile js = get("/app/js/main.mjs?v=3#top");
  ASSERT_EQ(js.status, 200) << js.reason;
  EXPECT_EQ(js.path, fs::canonical(web / "js/main.mjs"));
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");

  const StaticFile three = get("/three/build/three.module.js");
  ASSERT_EQ(three.status, 200) << three.reason;
  EXPECT_EQ(three.path, fs::canonical(web / "node_modules/three/build/three.module.js"));

  const StaticFile mesh = get("/models/meshes/part.stl");
  ASSERT_EQ(mesh.status, 200) << mesh.reason;
  EXPECT_EQ(mesh.path, fs::canonical(models / "meshes/part.stl"));
  EXPECT_EQ(mesh.content_type, "model/stl");

  EXPECT_EQ(get("/app/link_in.css").status, 200);
  EXPECT_EQ(get("/app/js%2Fmain.mjs").status, 200);
}

TEST_F(VizStaticFiles, UnknownRoutesMissingFilesAndFoldersAre404) {
  EXPECT_EQ(get("/secret.txt").status, 404);
  EXPECT_EQ(get("/etc/passwd").status, 404);
  EXPECT_EQ(get("/app/missing.js").status, 404);
  EXPECT_EQ(get("/app/js").status, 404);
  EXPECT_EQ(get("/app/").status, 404);
  EXPECT_EQ(get("/three/").status, 404);
  EXPECT_EQ(get("/models/meshes").status, 404);
  EXPECT_EQ(get("").status, 404);
  EXPECT_EQ(get("/appx/index.html").status, 404);
  EXPECT_EQ(StaticFileResolver(base / "none", models).resolve("/").status, 404);
}

TEST_F(VizStaticFiles, TraversalAndAbsolutePathsAreRefusedHoweverSpelt) {
  for (const std::string target : {"/app/../secret.txt",
                                   "/app/js/../../secret.txt",
                                   "/app/%2e%2e/secret.txt",
                                   "/app/%2E%2E/secret.txt",
                                   "/app/..%2fsecret.txt",
                                   "/app/%2e%2e%2fsecret.txt",
                                   "/three/../../../secret.txt",
                                   "/models/../secret.txt",
                                   "/models/meshes/../../secret.txt",
                                   "/app//etc/passwd",
                                   "/app/%2fetc/passwd",
                                   "/models//etc/passwd",
                                   "/app/.%2e/secret.txt",
                                   "/app/./index.html",
                                   "/app/js//main.mjs",
                                   "/app/..\\secret.txt",
                                   "/app/%5c..%5csecret.txt",
                                   "/app/index.html%00.js",
                                   "/app/%zz",
                                   "/app/%252e%252e/secret.txt",
                                   "/app/%252e%252e%252fsecret.txt",
                                   "/models/%25",
                                   "/app/%2500",
                                   "/app/%2",
                                   "/models/.."}) {
    const StaticFile f = get(target);
    EXPECT_EQ(f.status, 400) << target << ": " << f.reason;
    EXPECT_TRUE(f.path.empty()) << target;
  }
}

TEST_F(VizStaticFiles, MeshesRouteServesExactlyTheListedFiles) {
  write(base / "outside.stl");
  write(base / "beside.stl");
  const StaticFileResolver dut(web, models,
                               {{"/meshes/0/outside.stl", base / "outside.stl"},
                                {"/meshes/1/a%20b.stl", models / "meshes/part.stl"}});
  const StaticFile listed = dut.resolve("/meshes/0/outside.stl?v=1");
  ASSERT_EQ(listed.status, 200) << listed.reason;
  EXPECT_EQ(listed.path, base / "outside.stl");
  EXPECT_EQ(listed.content_type, "model/stl");
  EXPECT_EQ(dut.resolve("/meshes/1/a%20b.stl").status, 200);
  // Only the listed spelling; no folder of a listed file is opened.
  for (const std::string target :
       {"/meshes/0/beside.stl", "/meshes/0/secret.txt", "/meshes/1/outside.stl",
        "/meshes/0/%6Futside.stl", "/meshes/1/a b.stl", "/meshes/0/outside.stl/",
        "/meshes/0/../0/outside.stl", "/meshes/0/./outside.stl", "/meshes//0/outside.stl",
        "/meshes/0", "/meshes/", "/meshes/2/outside.stl"}) {
    const StaticFile f = dut.resolve(target);
    EXPECT_EQ(f.status, 404) << target;
    EXPECT_TRUE(f.path.empty()) << target;
  }
  // Without a list the route serves nothing.
  EXPECT_EQ(get("/meshes/0/outside.stl").status, 404);
  // A listed file that went away.
  fs::remove(base / "outside.stl");
  EXPECT_EQ(dut.resolve("/meshes/0/outside.stl").status, 404);
}

TEST_F(VizStaticFiles, ASymbolicLinkOutOfTheRootIsNotFollowed) {
  const StaticFile f = get("/app/link_out.txt");
  EXPECT_EQ(f.status, 404) << f.reason;
  EXPECT_TRUE(f.path.empty());
}

TEST(VizStaticFileNames, ContentTypesByExtension) {
  EXPECT_EQ(content_type_for("a.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type_for("a.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_for("a.MJS"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_for("a.css"), "text/css; charset=utf-8");
  EXPECT_EQ(content_type_for("a.json"), "application/json");
  EXPECT_EQ(content_type_for("a.png"), "image/png");
  EXPECT_EQ(content_type_for("a.svg"), "image/svg+xml");
  EXPECT_EQ(content_type_for("a.stl"), "model/stl");
  EXPECT_EQ(content_type_for("a.obj"), "model/obj");
  EXPECT_EQ(content_type_for("a.dae"), "model/vnd.collada+xml");
  EXPECT_EQ(content_type_for("a.bin"), "application/octet-stream");
  EXPECT_EQ(content_type_for("Makefile"), "application/octet-stream");
}

TEST(VizStaticFileNames, PercentDecoding) {
  std::string out;
  EXPECT_TRUE(percent_decode("a%20b%2Fc", out));
  EXPECT_EQ(out, "a b/c");
  EXPECT_FALSE(percent_decode("a%2", out));
  EXPECT_FALSE(percent_decode("%g0", out));
  EXPECT_FALSE(percent_decode("%", out));
}

}  // namespace
}  // namespace vdr::viz
