// The scene's geometry as foxglove.SceneUpdate entities: the hand model's
// shapes per link, the scene's object and support, meshes as models served
// under /models/, and the colours of contact.

#include <vdr/viz/scene_builder.hpp>

#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace vdr::viz {
namespace {

using nlohmann::json;
const std::string kModels = VDR_MODELS_DIR;

std::map<std::string, json> by_id(const json& update) {
  std::map<std::string, json> out;
  for (const auto& e : update["entities"]) out[e["id"].get<std::string>()] = e;
  return out;
}

std::string metadata(const json& entity, const std::string& key) {
  for (const auto& kv : entity["metadata"]) {
    if (kv["key"] == key) return kv["value"];
  }
  return "";
}

const json kRed = {{"r", 1.0}, {"g", 0.0}, {"b", 0.0}, {"a", 1.0}};

class VizSceneBuilder : public ::testing::Test {
 protected:
  model::Model hand = model::Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  scene::Scene world = scene::load_scene(
      std::string(VDR_SOURCE_DIR) + "/deploy/scenes/cylinder_on_table.yaml", kModels);
};

TEST_F(VizSceneBuilder, OneEntityPerShapedLinkObjectAndSupport) {
  const SceneBuilder dut(hand, world, kModels);
  const json update = dut.scene_update({}, 1'000'000'002ull);
  EXPECT_EQ(update["deletions"], json::array());
  std::size_t shaped = 0;
  for (const auto& l : hand.links()) shaped += !l.visuals.empty() || !l.collisions.empty();
  EXPECT_EQ(update["entities"].size(), shaped + 2);
  const auto entities = by_id(update);
  for (const auto& l : hand.links()) {
    const bool has_shapes = !l.visuals.empty() || !l.collisions.empty();
    EXPECT_EQ(entities.count(l.name), has_shapes ? 1u : 0u) << l.name;
  }
  for (const auto& [id, e] : entities) {
    EXPECT_EQ(e["frame_id"], id);
    EXPECT_EQ(e["frame_locked"], true);
    EXPECT_EQ(e["lifetime"], (json{{"sec", 0}, {"nsec", 0}}));
    EXPECT_EQ(e["timestamp"], (json{{"sec", 1}, {"nsec", 2}}));
    EXPECT_EQ(metadata(e, "in_contact"), "false");
    for (const char* list :
         {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
      EXPECT_TRUE(e[list].is_array()) << id << " " << list;
    }
  }
  EXPECT_EQ(metadata(entities.at("palm"), "kind"), "hand");
  EXPECT_EQ(metadata(entities.at("cylinder"), "kind"), "object");
  EXPECT_EQ(metadata(entities.at("table"), "kind"), "support");
}

TEST_F(VizSceneBuilder, PrimitivesHaveFoxglovesSizesAndTheUrdfPoses) {
  const SceneBuilder dut(hand, world, kModels);
  const auto entities = by_id(dut.scene_update({}, 0));
  // Palm: box 95 x 85 x 25 mm, centred 47.5 mm along +x.
  const json& palm = entities.at("palm")["cubes"].at(0);
  EXPECT_EQ(palm["size"], (json{{"x", 0.095}, {"y", 0.085}, {"z", 0.025}}));
  EXPECT_EQ(palm["pose"]["position"], (json{{"x", 0.0475}, {"y", 0.0}, {"z", 0.0}}));
  EXPECT_NEAR(palm["color"]["r"].get<double>(), 0.55, 1e-6);
  // A fingertip: sphere of radius 6 mm -> size 12 mm.
  const json& tip = entities.at("index_tip")["spheres"].at(0);
  EXPECT_NEAR(tip["size"]["x"].get<double>(), 0.012, 1e-12);
  EXPECT_NEAR(tip["size"]["z"].get<double>(), 0.012, 1e-12);
  // The cylinder: r 25 mm, 120 mm long, along its frame's z.
  const json& cyl = entities.at("cylinder")["cylinders"].at(0);
  EXPECT_EQ(cyl["size"], (json{{"x", 0.05}, {"y", 0.05}, {"z", 0.12}}));
  EXPECT_EQ(cyl["bottom_scale"], 1.0);
  EXPECT_EQ(cyl["top_scale"], 1.0);
  EXPECT_EQ(cyl["pose"]["orientation"], (json{{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}));
  // The table top: 0.8 x 0.6 x 0.04 m, 20 mm below its frame (the top face).
  const json& table = entities.at("table")["cubes"].at(0);
  EXPECT_EQ(table["size"], (json{{"x", 0.8}, {"y", 0.6}, {"z", 0.04}}));
  EXPECT_EQ(table["pose"]["position"]["z"], -0.02);
}

TEST_F(VizSceneBuilder, HandLinksInContactTurnRedAndOthersKeepTheirColour) {
  const SceneBuilder dut(hand, world, kModels);
  const auto before = by_id(dut.scene_update({}, 0));
  const auto after = by_id(dut.scene_update({"index_tip", "thumb_tip", "cylinder"}, 0));
  EXPECT_EQ(after.at("index_tip")["spheres"][0]["color"], kRed);
  EXPECT_EQ(after.at("thumb_tip")["spheres"][0]["color"], kRed);
  EXPECT_EQ(metadata(after.at("index_tip"), "in_contact"), "true");
  EXPECT_NE(before.at("index_tip")["spheres"][0]["color"], kRed);
  EXPECT_EQ(after.at("middle_tip"), before.at("middle_tip"));
  // The object is marked, not recoloured.
  EXPECT_EQ(metadata(after.at("cylinder"), "in_contact"), "true");
  EXPECT_EQ(after.at("cylinder")["cylinders"], before.at("cylinder")["cylinders"]);
}

TEST_F(VizSceneBuilder, SupportsAndObjectsStartWhereTheSceneSays) {
  const SceneBuilder dut(hand, world, kModels);
  const json supports = dut.support_transforms(5);
  ASSERT_EQ(supports.size(), 1u);
  EXPECT_EQ(supports[0]["parent_frame_id"], "world");
  EXPECT_EQ(supports[0]["child_frame_id"], "table");
  const json objects = dut.initial_object_transforms(5);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0]["child_frame_id"], "cylinder");
  EXPECT_EQ(objects[0]["translation"], (json{{"x", 0.0}, {"y", 0.0}, {"z", 0.06}}));
  EXPECT_EQ(dut.object_names(), std::vector<std::string>{"cylinder"});
}

std::string mesh_hand(const std::string& mesh) {
  return R"(<robot name="m"><link name="base"><visual><origin xyz="0 0 0.01" rpy="0 0 0"/>
    <geometry><mesh filename=")" +
         mesh + R"(" scale="0.001 0.001 0.001"/></geometry></visual></link></robot>)";
}

TEST(VizSceneMeshes, MeshIsAModelUnderTheModelsRoute) {
  const auto hand = model::Model::from_urdf_string(mesh_hand("meshes/sphere_r10mm_ico3.stl"),
                                                   "mesh_hand.urdf", kModels);
  const SceneBuilder dut(hand, scene::Scene{}, kModels);
  const json update = dut.scene_update({"base"}, 0);
  ASSERT_EQ(update["entities"].size(), 1u);
  const json& m = update["entities"][0]["models"].at(0);
  EXPECT_EQ(m["url"], "/models/meshes/sphere_r10mm_ico3.stl");
  EXPECT_EQ(m["media_type"], "model/stl");
  EXPECT_EQ(m["scale"], (json{{"x", 0.001}, {"y", 0.001}, {"z", 0.001}}));
  EXPECT_EQ(m["override_color"], true);
  EXPECT_EQ(m["color"], kRed);
  EXPECT_EQ(m["pose"]["position"]["z"], 0.01);
}

TEST(VizSceneMeshes, MediaTypesAndUrls) {
  EXPECT_EQ(mesh_media_type("a/b.STL"), "model/stl");
  EXPECT_EQ(mesh_media_type("b.obj"), "model/obj");
  EXPECT_EQ(mesh_media_type("b.dae"), "model/vnd.collada+xml");
  EXPECT_EQ(mesh_media_type("b.glb"), "model/gltf-binary");
  EXPECT_EQ(mesh_media_type("b.ply"), "");
  EXPECT_EQ(model_url(kModels + "/meshes/a b#.stl", kModels), "/models/meshes/a%20b%23.stl");
  EXPECT_EQ(model_url(kModels + "/./meshes/../meshes/x.stl", kModels + "/"),
            "/models/meshes/x.stl");
  EXPECT_THROW(model_url("/etc/passwd", kModels), SceneError);
  EXPECT_THROW(model_url(kModels + "/../README.md", kModels), SceneError);
}

std::string two_mesh_hand(const std::string& a, const std::string& b) {
  const auto link = [](const std::string& name, const std::string& mesh) {
    return "<link name=\"" + name + "\"><visual><geometry><mesh filename=\"" + mesh +
           "\"/></geometry></visual></link>";
  };
  return "<robot name=\"m\">" + link("base", a) + link("tip", b) + link("other", a) +
         R"(<joint name="j" type="fixed"><parent link="base"/><child link="tip"/></joint>)"
         R"(<joint name="k" type="fixed"><parent link="base"/><child link="other"/></joint>)"
         "</robot>";
}

// A mesh outside the models folder (here: the models folder is another
// one) gets a URL of its own, once per file, and is listed for the server.
TEST(VizSceneMeshes, MeshesOutsideTheModelsFolderAreListedEachOnce) {
  const std::string sphere = kModels + "/meshes/sphere_r10mm_ico3.stl";
  const std::string cylinder = kModels + "/meshes/cylinder_r25mm_l120mm_n128.stl";
  const auto hand =
      model::Model::from_urdf_string(two_mesh_hand(sphere, cylinder), "outside.urdf", kModels);
  const std::string other = std::string(VDR_SOURCE_DIR) + "/docs";
  const SceneBuilder dut(hand, scene::Scene{}, other);
  const auto entities = by_id(dut.scene_update({}, 0));
  EXPECT_EQ(entities.at("base")["models"].at(0)["url"], "/meshes/0/sphere_r10mm_ico3.stl");
  EXPECT_EQ(entities.at("tip")["models"].at(0)["url"], "/meshes/1/cylinder_r25mm_l120mm_n128.stl");
  EXPECT_EQ(entities.at("other")["models"].at(0)["url"], "/meshes/0/sphere_r10mm_ico3.stl");
  ASSERT_EQ(dut.mesh_files().size(), 2u);
  EXPECT_EQ(dut.mesh_files()[0].url, "/meshes/0/sphere_r10mm_ico3.stl");
  EXPECT_EQ(dut.mesh_files()[0].file, std::filesystem::canonical(sphere));
  EXPECT_EQ(dut.mesh_files()[1].file, std::filesystem::canonical(cylinder));
  // Inside the models folder the same meshes keep their /models/ URLs, unlisted.
  const SceneBuilder inside(hand, scene::Scene{}, kModels);
  EXPECT_TRUE(inside.mesh_files().empty());
  EXPECT_EQ(by_id(inside.scene_update({}, 0)).at("tip")["models"].at(0)["url"],
            "/models/meshes/cylinder_r25mm_l120mm_n128.stl");
  EXPECT_EQ(listed_mesh_url(3, "/x/a b#.stl"), "/meshes/3/a%20b%23.stl");
}

// package://NAME/... resolved by the model loader (here: the URDF lies in
// the package) and served from outside the models folder.
TEST(VizSceneMeshes, APackageMeshIsListed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "vdr_viz_scene_package_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "acme_hand/meshes");
  fs::create_directories(dir / "acme_hand/urdf");
  std::ofstream(dir / "acme_hand/package.xml") << "<package><name>acme_hand</name></package>";
  fs::copy_file(kModels + "/meshes/sphere_r10mm_ico3.stl", dir / "acme_hand/meshes/palm.stl");
  const auto hand = model::Model::from_urdf_string(mesh_hand("package://acme_hand/meshes/palm.stl"),
                                                   (dir / "acme_hand/urdf/h.urdf").string(),
                                                   (dir / "acme_hand/urdf").string());
  const SceneBuilder dut(hand, scene::Scene{}, kModels);
  ASSERT_EQ(dut.mesh_files().size(), 1u);
  EXPECT_EQ(dut.mesh_files()[0].url, "/meshes/0/palm.stl");
  EXPECT_EQ(dut.mesh_files()[0].file, fs::canonical(dir / "acme_hand/meshes/palm.stl"));
  fs::remove_all(dir);
}

TEST(VizSceneMeshes, UnsupportedMeshFormatIsAnErrorNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / "vdr_viz_scene_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "part.ply") << "ply\n";
  const auto hand = model::Model::from_urdf_string(mesh_hand("part.ply"), "ply.urdf", dir.string());
  try {
    SceneBuilder dut(hand, scene::Scene{}, dir.string());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("part.ply': not a format"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdr::viz
