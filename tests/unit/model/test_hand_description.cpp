// The hand description: read and checked against the model, or derived from
// it with a warning per guess.

#include <vdr/model/hand_description.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace vdr::model {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A two-finger gripper: base -> left_pad, base -> right_pad (both leaves with collision
// elements), and a sensor leaf without one.
constexpr const char* kGripper = R"(<robot name="gripper">
  <link name="base"><collision><geometry><box size="0.04 0.04 0.02"/></geometry></collision></link>
  <joint name="left" type="prismatic"><parent link="base"/><child link="left_pad"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <link name="left_pad"><collision><geometry><sphere radius="0.006"/></geometry></collision></link>
  <joint name="right" type="prismatic"><parent link="base"/><child link="right_pad"/>
    <axis xyz="-1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <link name="right_pad"><collision><geometry><sphere radius="0.006"/></geometry></collision></link>
  <joint name="cam" type="fixed"><parent link="base"/><child link="camera"/></joint>
  <link name="camera"/>
</robot>)";

class HandDescriptionFile : public ::testing::Test {
 protected:
  HandDescriptionFile() {
    std::string pattern = (fs::temp_directory_path() / "vdr_hand_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir_ = pattern;
    urdf_ = (dir_ / "gripper.urdf").string();
    std::ofstream(urdf_) << kGripper;
  }
  ~HandDescriptionFile() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  Model model() const { return Model::from_urdf_file(urdf_); }
  std::string write(const std::string& text) const {
    const std::string path = hand_description_path(urdf_);
    std::ofstream(path) << text;
    return path;
  }
  std::string error_of(const std::string& text) const {
    const std::string path = write(text);
    try {
      load_hand_description(path, model());
    } catch (const ModelError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ModelError for:\n" << text;
    return "";
  }

  fs::path dir_;
  std::string urdf_;
};

TEST_F(HandDescriptionFile, SitsBesideTheUrdf) {
  EXPECT_EQ(hand_description_path("/a/b/hand.urdf"), "/a/b/hand.hand.yaml");
  EXPECT_EQ(hand_description_path("/a/b/hand"), "/a/b/hand.hand.yaml");
}

TEST_F(HandDescriptionFile, IsReadAndFoundBesideTheUrdf) {
  std::ofstream(dir_ / "gripper_mapping.yaml") << "channels: {}\n";
  write(R"(palm: base
fingertips:
  - {link: left_pad, finger: left, push_axis: [2, 0, 0]}
  - {link: right_pad}
contact_links: [left_pad, right_pad]
glove_mapping: gripper_mapping.yaml
)");
  const HandDescription dut = find_hand_description(model());
  EXPECT_FALSE(dut.derived);
  EXPECT_TRUE(dut.warnings.empty());
  EXPECT_EQ(dut.palm, "base");
  ASSERT_EQ(dut.fingertips.size(), 2u);
  EXPECT_EQ(dut.fingertips[0].finger, "left");
  EXPECT_TRUE(dut.fingertips[0].push_axis_link.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_EQ(dut.fingertips[1].finger, "right_pad");  // the link's name by default
  EXPECT_TRUE(dut.fingertips[1].push_axis_link.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(dut.fingertip_of_finger("left"), &dut.fingertips[0]);
  EXPECT_EQ(dut.fingertip_of_link("right_pad"), &dut.fingertips[1]);
  EXPECT_EQ(dut.fingertip_of_link("base"), nullptr);
  EXPECT_EQ(dut.contact_links, (std::vector<std::string>{"left_pad", "right_pad"}));
  EXPECT_EQ(dut.glove_mapping, fs::weakly_canonical(dir_ / "gripper_mapping.yaml").string());
}

TEST_F(HandDescriptionFile, IsDerivedWithAWarningPerGuessWhenAbsent) {
  const HandDescription dut = find_hand_description(model());
  EXPECT_TRUE(dut.derived);
  EXPECT_EQ(dut.palm, "base");
  ASSERT_EQ(dut.fingertips.size(), 2u);  // the camera has no collision element
  EXPECT_EQ(dut.fingertips[0].link, "left_pad");
  EXPECT_EQ(dut.fingertips[1].link, "right_pad");
  EXPECT_TRUE(dut.contact_links.empty());
  EXPECT_TRUE(dut.glove_mapping.empty());
  ASSERT_EQ(dut.warnings.size(), 2u);
  const std::string file = hand_description_path(urdf_);
  EXPECT_TRUE(contains(dut.warnings[0], "no hand description " + file)) << dut.warnings[0];
  EXPECT_TRUE(contains(dut.warnings[0], "palm taken as the root link 'base'")) << dut.warnings[0];
  EXPECT_TRUE(contains(dut.warnings[1], "'left_pad', 'right_pad', each pushing along its +z"))
      << dut.warnings[1];
}

TEST_F(HandDescriptionFile, MistakesNameTheFileTheLineTheKeyAndTheModel) {
  const std::string file = hand_description_path(urdf_);
  struct Case {
    std::string text;
    std::string what;
  };
  for (const Case& c : {
           Case{"palm: palm\nfingertips: []\n",
                file + ":1:7: palm: 'palm' is not a link of " + urdf_},
           Case{"fingertips: []\n", "document: missing key 'palm'"},
           Case{"palm: base\nfingertips:\n  - {link: left_tip}\n",
                ":3:12: fingertips[0].link: 'left_tip' is not a link of " + urdf_},
           Case{"palm: base\nfingertips:\n  - {link: left_pad, push_axis: [0, 0, 0]}\n",
                "fingertips[0].push_axis: must not be zero"},
           Case{"palm: base\nfingertips:\n  - {link: left_pad, finger: a}\n  - {link: right_pad, "
                "finger: a}\n",
                "fingertips[1]: finger 'a' is named twice"},
           Case{"palm: base\nfingertips:\n  - {link: left_pad}\n  - {link: left_pad}\n",
                "fingertips[1]: link 'left_pad' is a fingertip already"},
           Case{"palm: base\nfingertips: []\ncontact_links: [camera]\n",
                "contact_links[0]: link 'camera' has no collision element"},
           Case{"palm: base\nfingertips: []\nglove_mapping: nowhere.yaml\n",
                "glove_mapping: '" + (dir_ / "nowhere.yaml").string() + "' does not exist"},
           Case{"palm: base\nfingertips: []\npalm_link: base\n", "palm_link"},
           Case{"palm: [base\n", "malformed YAML"},
       }) {
    const std::string message = error_of(c.text);
    EXPECT_TRUE(contains(message, c.what)) << message << "\n  expected: " << c.what;
  }
}

TEST(HandDescriptionShipped, TheVdrHandsNamesItsFivePalmarFingertipsAndItsGloveMapping) {
  const Model hand = Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf");
  const HandDescription dut = find_hand_description(hand);
  EXPECT_FALSE(dut.derived);
  EXPECT_EQ(dut.palm, "palm");
  ASSERT_EQ(dut.fingertips.size(), 5u);
  for (const char* finger : {"thumb", "index", "middle", "ring", "little"}) {
    const Fingertip* tip = dut.fingertip_of_finger(finger);
    ASSERT_NE(tip, nullptr) << finger;
    EXPECT_EQ(tip->link, std::string(finger) + "_tip");
  }
  EXPECT_TRUE(contains(dut.glove_mapping, "deploy/glove/mapping.yaml")) << dut.glove_mapping;
}

}  // namespace
}  // namespace vdr::model
