#include "graspq/kinematics/urdf_loader.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::FreshDir;
using testing::WriteFile;

// A small valid hand: palm -> j1 (revolute) -> l1 -> j2 (revolute) -> l2, plus a mimic finger.
std::string SmallUrdf(const std::string& extra_links = "", const std::string& extra_joints = "",
                      const std::string& l1_collision = "<box size=\"0.02 0.02 0.04\"/>") {
  return R"(<?xml version="1.0"?>
<robot name="small">
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0 0 0.02"/><geometry>)" + l1_collision + R"(</geometry></collision></link>
  <link name="l2"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="m1"><collision><geometry><cylinder radius="0.01" length="0.03"/></geometry></collision></link>
)" + extra_links + R"(
  <joint name="j1" type="revolute">
    <parent link="palm"/><child link="l1"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.5" effort="2" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.04"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="jm" type="revolute">
    <parent link="palm"/><child link="m1"/>
    <origin xyz="-0.03 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="1.5" effort="2" velocity="1"/>
    <mimic joint="j1" multiplier="0.5" offset="0.1"/>
  </joint>
)" + extra_joints + "</robot>\n";
}

// Expects LoadHand to throw an InputError whose message contains every fragment.
void ExpectLoadError(const std::string& urdf_path, const std::vector<std::string>& fragments,
                     const LoadOptions& options = {}) {
  try {
    LoadHand(urdf_path, options);
    ADD_FAILURE() << "no error for " << urdf_path;
  } catch (const InputError& e) {
    for (const auto& f : fragments) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << "'" << f << "' not in: " << e.what();
    }
  }
}

TEST(LoadHand, SmallHandWithoutSidecarGetsDefaults) {
  const auto dir = FreshDir("small");
  const HandModel m = LoadHand(WriteFile(dir / "small.urdf", SmallUrdf()));
  EXPECT_EQ(m.name, "small");
  EXPECT_TRUE(m.sidecar_path.empty());
  ASSERT_EQ(m.nq(), 2);
  EXPECT_EQ(m.QName(0), "j1");
  EXPECT_EQ(m.QName(1), "j2");
  ASSERT_EQ(m.links.size(), 4u);
  EXPECT_EQ(m.links[0].name, "palm");
  EXPECT_EQ(m.links[1].name, "l1");  // DFS, children in document order
  EXPECT_EQ(m.links[2].name, "l2");
  EXPECT_EQ(m.links[3].name, "m1");
  const Joint& jm = m.joints[static_cast<size_t>(m.JointIndex("jm"))];
  EXPECT_TRUE(jm.is_mimic());
  EXPECT_EQ(jm.q_index, 0);
  EXPECT_EQ(jm.multiplier, 0.5);
  EXPECT_EQ(jm.offset, 0.1);
  EXPECT_EQ(m.na(), 2);  // one per independent joint
  EXPECT_EQ(m.actuators[0].name, "j1");
  EXPECT_EQ(m.fingers.size(), 2u);  // root branches with motion: l1, m1
  EXPECT_EQ(m.fingers[0].tip_link, m.LinkIndex("l2"));
  EXPECT_EQ(m.FingerName(m.LinkIndex("l2")), "l1");
  EXPECT_EQ(m.open_posture, Eigen::Vector2d(0, 0));
  EXPECT_EQ(LowerLimits(m), Eigen::Vector2d(-0.5, 0));
  EXPECT_EQ(EffortLimits(m), Eigen::Vector2d(2, 1));
  const CollisionShape& s = m.links[1].collisions.at(0);
  EXPECT_EQ(s.type, ShapeType::kBox);
  EXPECT_EQ(s.X_LG.translation(), Eigen::Vector3d(0, 0, 0.02));
  // Self-collision pairs: palm-l2 and l1-m1, l2-m1; not palm-l1, l1-l2, palm-m1 (adjacent).
  const std::vector<std::pair<int, int>> expected{{0, 2}, {1, 3}, {2, 3}};
  EXPECT_EQ(m.self_collision_pairs, expected);
  EXPECT_THROW(LoadHand(dir / "small.urdf", [] { LoadOptions o; o.require_sidecar = true; return o; }()),
               InputError);
}

TEST(LoadHand, MalformedXmlNamesFileAndLine) {
  const auto dir = FreshDir("xml");
  const std::string path = WriteFile(dir / "bad.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n");
  ExpectLoadError(path, {"bad.urdf:", "malformed XML"});
  ExpectLoadError(WriteFile(dir / "notrobot.urdf", "<hand/>"), {"notrobot.urdf", "<robot>"});
  ExpectLoadError((dir / "absent.urdf").string(), {"absent.urdf", "not found"});
}

TEST(LoadHand, MissingMeshFileNamesLinkAndFile) {
  const auto dir = FreshDir("mesh");
  const std::string urdf = SmallUrdf("", "", "<mesh filename=\"meshes/l1.stl\"/>");
  ExpectLoadError(WriteFile(dir / "h.urdf", urdf), {"h.urdf", "link 'l1'", "meshes/l1.stl", "not found"});
  // Present: resolved relative to the URDF.
  WriteFile(dir / "meshes" / "l1.stl", "solid x\nendsolid x\n");
  const HandModel m = LoadHand((dir / "h.urdf").string());
  EXPECT_EQ(m.links[1].collisions[0].type, ShapeType::kMesh);
  EXPECT_EQ(m.links[1].collisions[0].mesh_file, (dir / "meshes" / "l1.stl").lexically_normal().string());
  // package://<pkg>/... resolves to an ancestor directory named <pkg> (or a child of one).
  const auto pkg = dir / "myhand";
  WriteFile(pkg / "meshes" / "l1.stl", "solid x\nendsolid x\n");
  const std::string p2 = WriteFile(pkg / "urdf" / "h.urdf", SmallUrdf("", "", "<mesh filename=\"package://myhand/meshes/l1.stl\" scale=\"0.001 0.001 0.001\"/>"));
  const HandModel m2 = LoadHand(p2);
  EXPECT_EQ(m2.links[1].collisions[0].mesh_file, (pkg / "meshes" / "l1.stl").lexically_normal().string());
  EXPECT_EQ(m2.links[1].collisions[0].mesh_scale, Eigen::Vector3d::Constant(0.001));
  const std::string p3 = WriteFile(pkg / "urdf" / "h3.urdf", SmallUrdf("", "", "<mesh filename=\"package://nopkg/l1.stl\"/>"));
  ExpectLoadError(p3, {"h3.urdf:4:", "link 'l1' <collision>", "package://nopkg/l1.stl", "unknown package 'nopkg'",
                       "--package-path"});
  LoadOptions no_check;
  no_check.check_mesh_files = false;
  EXPECT_NO_THROW(LoadHand(WriteFile(dir / "h4.urdf", SmallUrdf("", "", "<mesh filename=\"gone.stl\"/>")), no_check));
}

TEST(LoadHand, SeveralCollisionElementsVisualsAndMeshScaleAreKept) {
  const auto dir = FreshDir("elements");
  WriteFile(dir / "meshes" / "v.dae", "<COLLADA/>");
  WriteFile(dir / "meshes" / "c.stl", "solid c\nendsolid c\n");
  const std::string urdf = WriteFile(dir / "h.urdf", R"(<robot name="e">
  <link name="palm">
    <visual><origin xyz="0 0 0.1"/><geometry><mesh filename="meshes/v.dae"/></geometry></visual>
    <collision name="body"><geometry><mesh filename="file://meshes/c.stl" scale="0.001 0.002 -0.001"/></geometry></collision>
    <collision name="flange"><origin xyz="0 0 -0.05"/><geometry><cylinder radius="0.03" length="0.01"/></geometry></collision>
  </link>
</robot>
)");
  const HandModel m = LoadHand(urdf);
  const Link& palm = m.links.at(0);
  ASSERT_EQ(palm.collisions.size(), 2u);
  EXPECT_EQ(palm.collisions[0].name, "body");
  EXPECT_EQ(palm.collisions[0].mesh_scale, Eigen::Vector3d(0.001, 0.002, -0.001));
  EXPECT_EQ(palm.collisions[0].mesh_uri, "file://meshes/c.stl");
  EXPECT_EQ(palm.collisions[0].source, urdf + ":4: link 'palm' <collision #1>");
  EXPECT_EQ(palm.collisions[1].type, ShapeType::kCylinder);
  EXPECT_EQ(palm.collisions[1].source, urdf + ":5: link 'palm' <collision #2>");
  ASSERT_EQ(palm.visuals.size(), 1u);
  EXPECT_EQ(palm.visuals[0].type, ShapeType::kMesh);
  EXPECT_EQ(palm.visuals[0].mesh_file, (dir / "meshes" / "v.dae").lexically_normal().string());
  EXPECT_EQ(palm.visuals[0].X_LG.translation(), Eigen::Vector3d(0, 0, 0.1));
  EXPECT_EQ(palm.visuals[0].source, urdf + ":3: link 'palm' <visual>");
  // A missing visual mesh is an error too (a viewer needs it), naming <visual>.
  ExpectLoadError(WriteFile(dir / "v.urdf", R"(<robot name="v">
  <link name="palm"><visual><geometry><mesh filename="meshes/none.dae"/></geometry></visual></link>
</robot>
)"),
                  {"v.urdf:2: link 'palm' <visual>", "meshes/none.dae", "not found"});
  // <mesh scale> must be three finite non-zero numbers.
  for (const char* scale : {"0.001 0.001", "0 1 1", "1 nan 1", "a b c"}) {
    ExpectLoadError(WriteFile(dir / "s.urdf", std::string(R"(<robot name="s">
  <link name="palm"><collision><geometry><mesh filename="meshes/c.stl" scale=")") + scale + R"("/></geometry></collision></link>
</robot>
)"),
                    {"s.urdf:2:", "link 'palm' <collision>", "scale", scale});
  }
  // Visual elements get the same geometry checks as collision elements.
  ExpectLoadError(WriteFile(dir / "g.urdf", R"(<robot name="g">
  <link name="palm"><visual><geometry/></visual></link>
</robot>
)"),
                  {"g.urdf:2:", "<visual> without a <geometry> shape"});
}

TEST(LoadHand, MimicCycleIsReported) {
  const auto dir = FreshDir("cycle");
  std::string urdf = SmallUrdf("<link name=\"a\"/><link name=\"b\"/>", R"(
  <joint name="ja" type="revolute"><parent link="palm"/><child link="a"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="jb"/></joint>
  <joint name="jb" type="revolute"><parent link="palm"/><child link="b"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="ja"/></joint>
)");
  ExpectLoadError(WriteFile(dir / "c.urdf", urdf), {"c.urdf:", "mimic cycle", "ja", "jb"});
  std::string unknown = SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="ja" type="revolute"><parent link="palm"/><child link="a"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="nosuch"/></joint>
)");
  ExpectLoadError(WriteFile(dir / "u.urdf", unknown), {"u.urdf:", "joint 'ja'", "'nosuch'", "unknown joint"});
}

TEST(LoadHand, StructuralErrors) {
  const auto dir = FreshDir("struct");
  ExpectLoadError(WriteFile(dir / "f.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="free" type="floating"><parent link="palm"/><child link="a"/></joint>)")),
                  {"f.urdf:", "joint 'free'", "floating", "not supported"});
  ExpectLoadError(WriteFile(dir / "r.urdf", SmallUrdf("<link name=\"a\"/><link name=\"b\"/>", R"(
  <joint name="jx" type="fixed"><parent link="a"/><child link="b"/></joint>)")),
                  {"r.urdf", "2 roots", "a", "palm"});
  ExpectLoadError(WriteFile(dir / "l.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="nolimit" type="revolute"><parent link="palm"/><child link="a"/></joint>)")),
                  {"l.urdf:", "joint 'nolimit'", "<limit"});
  ExpectLoadError(WriteFile(dir / "i.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="inv" type="revolute"><parent link="palm"/><child link="a"/>
    <limit lower="1" upper="0" effort="1" velocity="1"/></joint>)")),
                  {"i.urdf:", "joint 'inv'", "lower limit 1 > upper limit 0"});
  ExpectLoadError(WriteFile(dir / "e.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="neg" type="prismatic"><parent link="palm"/><child link="a"/>
    <limit lower="0" upper="1" effort="-3" velocity="1"/></joint>)")),
                  {"e.urdf:", "joint 'neg'", "negative effort"});
  ExpectLoadError(WriteFile(dir / "p.urdf", SmallUrdf("", R"(
  <joint name="dup" type="fixed"><parent link="palm"/><child link="nolink"/></joint>)")),
                  {"p.urdf:", "joint 'dup'", "unknown child link 'nolink'"});
  ExpectLoadError(WriteFile(dir / "z.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="zero" type="continuous"><parent link="palm"/><child link="a"/><axis xyz="0 0 0"/></joint>)")),
                  {"z.urdf:", "joint 'zero'", "zero <axis>"});
  ExpectLoadError(WriteFile(dir / "o.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="orig" type="fixed"><parent link="palm"/><child link="a"/><origin xyz="1 nan 0"/></joint>)")),
                  {"o.urdf:", "joint 'orig'", "<origin xyz>"});
}

TEST(LoadHand, ContinuousJointsHaveInfiniteLimits) {
  const auto dir = FreshDir("cont");
  const HandModel m = LoadHand(WriteFile(dir / "c.urdf", SmallUrdf("<link name=\"a\"/>", R"(
  <joint name="spin" type="continuous"><parent link="palm"/><child link="a"/><axis xyz="0 0 2"/></joint>)")));
  const int k = m.QIndex("spin");
  EXPECT_EQ(LowerLimits(m)[k], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(EffortLimits(m)[k], std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.joints[static_cast<size_t>(m.JointIndex("spin"))].axis_J, Eigen::Vector3d::UnitZ());
}

// Sidecar errors name the file, the line and the element.
class SidecarErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir("sidecar");
    urdf_ = WriteFile(dir_ / "small.urdf", SmallUrdf());
  }
  void Expect(const std::string& sidecar, const std::vector<std::string>& fragments) {
    WriteFile(dir_ / "small.actuation.yaml", sidecar);
    std::vector<std::string> all = fragments;
    all.push_back("small.actuation.yaml");
    ExpectLoadError(urdf_, all);
  }
  std::filesystem::path dir_;
  std::string urdf_;
};

TEST_F(SidecarErrors, UnknownJointInActuator) {
  Expect("actuators:\n  - name: a\n    ratios: {j1: 1, j9: 0.5}\n",
         {":3:", "actuators[0].ratios", "unknown joint 'j9'"});
}

TEST_F(SidecarErrors, MimicJointGivenAsActuated) {
  Expect("actuators:\n  - name: a\n    ratios: {jm: 1}\n", {"joint 'jm' is a mimic of 'j1'"});
}

TEST_F(SidecarErrors, UnknownLinkInFinger) {
  Expect("fingers:\n  - name: f\n    base_link: l1\n    tip_link: l7\n", {":4:", "fingers[0].tip_link", "unknown link 'l7'"});
  Expect("fingers:\n  - name: f\n    base_link: l1\n    pad_links: [m1]\n", {"pad_links[0]", "not in finger 'f'"});
}

TEST_F(SidecarErrors, WrongVectorLength) {
  Expect("open_posture: [0.1, 0.2, 0.3]\n", {":1:", "open_posture", "expected 2 numbers", "got 3"});
  Expect("synergies:\n  - name: s\n    q0: [0, 0]\n    matrix: [[1], [2], [3]]\n",
         {"synergies[0]", "3 rows", "nq = 2"});
  Expect("synergies:\n  - name: s\n    q0: [0, 0]\n    matrix: [[1, 0], [2]]\n", {"synergies[0].matrix[1]", "ragged"});
}

TEST_F(SidecarErrors, OutOfLimitsAndBadValues) {
  Expect("open_posture: {j2: 2.0}\n", {"open_posture", "joint 'j2' = 2", "outside its limits [0, 1.5]"});
  Expect("postures:\n  - name: p\n    q: [0, -1]\n", {"postures[0].q (p)", "joint 'j2'"});
  Expect("joint_stiffness: {j1: -1}\n", {"joint_stiffness", "must be positive"});
  Expect("actuators:\n  - name: a\n    ratios: {j1: one}\n", {"actuators[0].ratios.j1", "expected a number, got 'one'"});
  Expect("actuators:\n  - name: a\n    ratios: {j1: 1}\n    closing_sign: 2\n", {"closing_sign", "must be 1, -1 or 0"});
}

TEST_F(SidecarErrors, UnknownKeysAndSyntax) {
  Expect("actuator:\n  - name: a\n", {":1:", "unknown key 'actuator'"});
  Expect("actuators:\n  - name: a\n    ratio: {j1: 1}\n", {":3:", "actuators[0]", "unknown key 'ratio'"});
  Expect("actuators: [\n", {"malformed actuation sidecar"});
  Expect("hand: other\n", {"hand: the sidecar is for 'other'", "robot 'small'"});
  Expect("format: graspq-actuation/9\n", {"unsupported 'graspq-actuation/9'"});
  Expect("joint_order: [j2, j2]\n", {"joint_order", "listed twice"});
  Expect("joint_order: [j2]\n", {"joint_order", "'j1' is missing"});
  Expect("joint_order: [j2, jm]\n", {"joint_order", "'jm' is a mimic joint"});
}

TEST(LoadHand, SidecarSetsOrderActuatorsFingersAndPostures) {
  const auto dir = FreshDir("good");
  const std::string urdf = WriteFile(dir / "small.urdf", SmallUrdf());
  WriteFile(dir / "small.actuation.json", R"({
    "format": "graspq-actuation/1", "hand": "small", "joint_order": ["j2", "j1"],
    "palm": {"link": "palm", "approach": [0, 0, 2]},
    "fingers": [{"name": "f", "base_link": "l1", "tip_link": "l2", "tip_point": [0, 0, 0.01], "pad_links": ["l2"]}],
    "actuators": [{"name": "tendon", "ratios": {"j1": 1.0, "j2": 0.5}, "effort": 3, "adaptive": false}],
    "joint_stiffness": [2, 3], "open_posture": {"j1": 0.2},
    "synergies": [{"name": "s", "q0": [0, 0], "matrix": [[1], [0]]}],
    "postures": [{"name": "p", "taxonomy": "t", "q": {"j2": 1.0}}],
    "collision_ignore": [["l2", "m1"]]})");
  const HandModel m = LoadHand(urdf);
  EXPECT_EQ(m.sidecar_path, (dir / "small.actuation.json").string());
  EXPECT_EQ(m.QName(0), "j2");
  EXPECT_EQ(m.QIndex("j1"), 1);
  EXPECT_EQ(m.joints[static_cast<size_t>(m.JointIndex("jm"))].q_index, 1);
  EXPECT_EQ(m.approach_H, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(m.na(), 1);
  EXPECT_EQ(m.actuators[0].ratios, Eigen::Vector2d(0.5, 1.0));
  EXPECT_FALSE(m.actuators[0].adaptive);
  EXPECT_EQ(ActuatorEffortLimits(m)[0], 3.0);
  EXPECT_EQ(m.fingers.at(0).p_tip_L, Eigen::Vector3d(0, 0, 0.01));
  EXPECT_EQ(m.links[static_cast<size_t>(m.LinkIndex("m1"))].finger, -1);
  EXPECT_EQ(m.joint_stiffness, Eigen::Vector2d(2, 3));
  EXPECT_EQ(m.open_posture, Eigen::Vector2d(0, 0.2));
  EXPECT_EQ(m.postures.at(0).q, Eigen::Vector2d(1.0, 0.2));  // unlisted joints take the open posture
  EXPECT_EQ(m.Synergy("s").S, Eigen::Vector2d(1, 0));
  const std::vector<std::pair<int, int>> expected{{0, 2}, {1, 3}};
  EXPECT_EQ(m.self_collision_pairs, expected);
  EXPECT_EQ(FindSidecar(urdf), m.sidecar_path);
}

}  // namespace
}  // namespace graspq::kinematics
