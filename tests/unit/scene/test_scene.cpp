#include <vdr/scene/scene.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace vdr::scene {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

void expect_error(const std::string& yaml, const std::string& fragment) {
  const auto path = write("vdr_scene_test.yaml", yaml);
  try {
    load_scene(path, VDR_MODELS_DIR);
    FAIL() << "expected SceneError for:\n" << yaml;
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Scene, LoadsTheCylinderScene) {
  const auto dut =
      load_scene(VDR_SOURCE_DIR "/deploy/scenes/cylinder_on_table.yaml", VDR_MODELS_DIR);
  ASSERT_EQ(dut.objects.size(), 1u);
  ASSERT_EQ(dut.supports.size(), 1u);
  EXPECT_EQ(dut.objects[0].name, "cylinder");
  EXPECT_NEAR(dut.objects[0].T_world_body.translation().z(), 0.06, 1e-15);
  EXPECT_TRUE(std::filesystem::exists(dut.hand_model_path));
  EXPECT_TRUE(std::filesystem::path(dut.supports[0].model_path).is_absolute());
}

TEST(Scene, RpyIsRollPitchYaw) {
  const auto path = write("vdr_scene_rpy.yaml",
                          "hand: vdr_hand.urdf\nobjects:\n  - {name: c, model: cylinder.urdf, "
                          "rpy_rad: [0, 0, 1.5707963267948966]}\n");
  const auto dut = load_scene(path, VDR_MODELS_DIR);
  const Eigen::Vector3d x = dut.objects[0].T_world_body.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((x - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

// Absurd finite values were acted on: mass_kg 1e308 made the grasp publish force = inf.
TEST(Scene, EachValueHasAPhysicalRange) {
  expect_error(
      "hand: vdr_hand.urdf\nobjects:\n  - {name: a, model: cylinder.urdf, mass_kg: 1e308}\n",
      "vdr_scene_test.yaml:3:46: objects[0] (a).mass_kg: 1e+308 outside [1e-06, 10000] kg");
  expect_error(
      "hand: vdr_hand.urdf\nobjects:\n  - {name: a, model: cylinder.urdf, position_m: "
      "[0, 1e30, 0]}\n",
      "vdr_scene_test.yaml:3:53: objects[0] (a).position_m[1]: 1e+30 outside [-100, 100] m");
  expect_error(
      "hand: vdr_hand.urdf\nsupports:\n  - {name: t, model: table.urdf, rpy_rad: "
      "[0, 0, 1e300]}\n",
      "vdr_scene_test.yaml:3:50: supports[0] (t).rpy_rad[2]: 1e+300 outside [-100, 100] rad");
  const auto path = write("vdr_scene_heavy.yaml",
                          "hand: vdr_hand.urdf\nobjects:\n  - {name: c, model: cylinder.urdf, "
                          "mass_kg: 10000, position_m: [100, -100, 0]}\n");
  EXPECT_DOUBLE_EQ(load_scene(path, VDR_MODELS_DIR).objects[0].mass_kg, 10000.0);
}

TEST(Scene, BadInputIsNamed) {
  expect_error("objects: []\n", "vdr_scene_test.yaml:1:1: document: missing key 'hand'");
  expect_error("hand: vdr_hand.urdf\nextra: 1\n", "unknown key 'extra'");
  expect_error("hand: nothere.urdf\n", "no such file");
  expect_error(
      "hand: vdr_hand.urdf\nobjects:\n  - {name: a, model: cylinder.urdf}\n"
      "supports:\n  - {name: a, model: table.urdf}\n",
      "name 'a' used twice");
  expect_error(
      "hand: vdr_hand.urdf\nobjects:\n  - {name: a, model: cylinder.urdf, position_m: [1, 2]}\n",
      "vdr_scene_test.yaml:3:49: objects[0] (a).position_m: expected a list of 3 numbers, got 2 "
      "entries");
  expect_error("hand: vdr_hand.urdf\nobjects:\n  - {name: a, model: cylinder.urdf, mass_kg: -1}\n",
               "vdr_scene_test.yaml:3:46: objects[0] (a).mass_kg: -1 outside [1e-06, 10000] kg");
  expect_error("hand: vdr_hand.urdf\nobjects:\n  - {name: a, model: cylinder.urdf, colour: red}\n",
               "unknown key 'colour'");
  expect_error("hand: [unclosed\n", "vdr_scene_test.yaml:");
}

}  // namespace
}  // namespace vdr::scene
