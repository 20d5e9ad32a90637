// BuildGraspScene + WriteGlb: the .glb is checked structurally by glb_check.h (written from the glTF
// spec), read back by tinygltf, and its link nodes are compared with forward kinematics.
#include "graspq/scene/gltf.h"

#include <tiny_gltf.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "glb_check.h"
#include "scratch_dir.h"
#include "graspq/common/error.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/primitives.h"
#include "graspq/scene/grasp_scene.h"

namespace graspq::scene {
namespace {

using nlohmann::json;

struct Fixture {
  kinematics::HandModel hand = kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/barrett_like/barrett_like.urdf");
  objects::ObjectModel object = objects::MakeBox({0.06, 0.04, 0.08});
};

SceneInput TwoGrasps(const Fixture& f) {
  SceneInput in;
  in.hand = &f.hand;
  in.object = &f.object;
  in.X_WO.translation() = Eigen::Vector3d(0, 0, 0.04);
  in.object_label = "box";
  ObstacleGlyph table;
  in.obstacles.push_back(table);
  for (int g = 0; g < 2; ++g) {
    GraspGlyphs grasp;
    grasp.name = "grasp " + std::to_string(g);
    kinematics::HandState s;
    s.X_WH.translation() = Eigen::Vector3d(0.01 * g, 0, 0.2);
    s.X_WH.linear() = Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    s.q = f.hand.open_posture;
    grasp.state = s;
    if (g == 1) {
      grasp.pregrasp = s;
      grasp.approach_path_W = {{0, 0, 0.3}, {0, 0, 0.25}, {0, 0, 0.2}};
    }
    grasp.contacts.push_back({{0.03, 0, 0.04}, {-1, 0, 0}, 0.5, 10.0, "f1_link3", "f1", "a1"});
    grasp.contacts.push_back({{-0.03, 0, 0.04}, {1, 0, 0}, 0.5, 5.0, "f2_link3", "f2", "a2"});
    Eigen::Matrix<double, 6, 1> w;
    w << 0, 0, 1, 0.3, 0, 0;
    grasp.weakest_direction = w.normalized();
    grasp.p_W_reference = Eigen::Vector3d(0, 0, 0.04);
    grasp.extras = {{"Q_U", 0.1 * g}};
    in.grasps.push_back(grasp);
  }
  return in;
}

int CountKind(const json& doc, std::size_t scene, const std::string& kind) {
  int count = 0;
  std::vector<std::size_t> stack;
  for (const auto& r : doc["scenes"][scene]["nodes"]) stack.push_back(r);
  while (!stack.empty()) {
    const auto& n = doc["nodes"][stack.back()];
    stack.pop_back();
    if (n.contains("extras") && n["extras"].value("graspq_kind", "") == kind) ++count;
    for (const auto& c : n.value("children", json::array())) stack.push_back(c);
  }
  return count;
}

TEST(Gltf, GraspSceneIsAValidGlbWithOneSceneAndWorldRootPerGrasp) {
  const Fixture f;
  const SceneInput in = TwoGrasps(f);
  const std::string glb = WriteGlb(BuildGraspScene(in));
  const json doc = test_support::CheckGlb(glb);
  ASSERT_TRUE(doc.is_object());
  ASSERT_EQ(doc["scenes"].size(), 2u);
  EXPECT_EQ(doc["scene"], 0);
  for (std::size_t s = 0; s < 2; ++s) {
    const auto& root = doc["nodes"][doc["scenes"][s]["nodes"][0].get<std::size_t>()];
    EXPECT_EQ(root["name"], "graspq world (z-up)");
    // -90 degrees about x: (x, y, z, w) = (-sin 45, 0, 0, cos 45).
    EXPECT_NEAR(root["rotation"][0].get<double>(), -std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(root["rotation"][3].get<double>(), std::sqrt(0.5), 1e-12);
    EXPECT_EQ(CountKind(doc, s, "object"), 1);
    EXPECT_EQ(CountKind(doc, s, "obstacle"), 1);
    EXPECT_EQ(CountKind(doc, s, "link"), static_cast<int>(f.hand.links.size()));
    EXPECT_EQ(CountKind(doc, s, "contact"), 2);
    EXPECT_EQ(CountKind(doc, s, "cone"), 2);
    EXPECT_EQ(CountKind(doc, s, "normal"), 2);
    EXPECT_EQ(CountKind(doc, s, "weakest_force"), 1);
    EXPECT_EQ(CountKind(doc, s, "weakest_moment"), 1);
  }
  EXPECT_EQ(CountKind(doc, 0, "pregrasp_link"), 0);
  EXPECT_EQ(CountKind(doc, 1, "pregrasp_link"), static_cast<int>(f.hand.links.size()));
  EXPECT_EQ(CountKind(doc, 1, "approach_path"), 1);
  EXPECT_EQ(doc["scenes"][1]["extras"]["Q_U"].get<double>(), 0.1);
  EXPECT_GT(doc["asset"]["extras"]["cone_scale_m_per_N"].get<double>(), 0);
}

TEST(Gltf, LinkNodesAreNamedAfterLinksAndPlacedByForwardKinematics) {
  const Fixture f;
  const SceneInput in = TwoGrasps(f);
  const json doc = test_support::CheckGlb(WriteGlb(BuildGraspScene(in)));
  const auto X_WL = kinematics::ForwardKinematics(f.hand, *in.grasps[0].state);
  std::size_t checked = 0;
  std::vector<std::size_t> stack{doc["scenes"][0]["nodes"][0].get<std::size_t>()};
  while (!stack.empty()) {
    const auto& n = doc["nodes"][stack.back()];
    stack.pop_back();
    for (const auto& c : n.value("children", json::array())) stack.push_back(c);
    if (!n.contains("extras") || n["extras"].value("graspq_kind", "") != "link") continue;
    const int l = f.hand.LinkIndex(n["name"]);
    const auto& X = X_WL[static_cast<std::size_t>(l)];
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    if (n.contains("translation")) t = {n["translation"][0].get<double>(), n["translation"][1].get<double>(), n["translation"][2].get<double>()};
    EXPECT_LT((t - X.translation()).norm(), 1e-12) << n["name"];
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (n.contains("rotation")) q = Eigen::Quaterniond(n["rotation"][3].get<double>(), n["rotation"][0].get<double>(), n["rotation"][1].get<double>(), n["rotation"][2].get<double>());
    EXPECT_LT((q.toRotationMatrix() - X.linear()).norm(), 1e-9) << n["name"];
    ++checked;
  }
  EXPECT_EQ(checked, f.hand.links.size());
}

TEST(Gltf, ContactAndConeExtrasCarryTheNumbersAndTheConeIsToScale) {
  const Fixture f;
  const SceneInput in = TwoGrasps(f);
  const Scene scene = BuildGraspScene(in);
  const double s = scene.extras["cone_scale_m_per_N"];
  EXPECT_NEAR(s, 0.4 * f.object.torque_radius() / 10.0, 1e-15);  // largest f_max = 10 N
  int cones = 0;
  for (const auto& n : scene.nodes) {
    if (n.extras.value("graspq_kind", "") != "cone") continue;
    const double fmax = n.extras["max_force_N"];
    const Mesh& m = scene.meshes[static_cast<std::size_t>(n.mesh)];
    // Apex at the contact, base centre at p - h n (outside the object), base radius mu h.
    double far = 0;
    for (const auto& p : m.positions) far = std::max(far, static_cast<double>(p.z()));
    EXPECT_NEAR(far, fmax * s, 1e-6);
    const Eigen::Vector3d axis_W = n.X_PN.linear() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d n_W(n.extras["normal"][0].get<double>(), n.extras["normal"][1].get<double>(), n.extras["normal"][2].get<double>());
    EXPECT_NEAR(axis_W.dot(-n_W), 1.0, 1e-12);
    EXPECT_NEAR(n.extras["radius_m"].get<double>(), 0.5 * fmax * s, 1e-15);
    ++cones;
  }
  EXPECT_EQ(cones, 4);
}

TEST(Gltf, TinygltfReadsItBackWithoutWarnings) {
  const Fixture f;
  const std::string glb = WriteGlb(BuildGraspScene(TwoGrasps(f)));
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                          static_cast<unsigned int>(glb.size())))
      << err;
  EXPECT_EQ(warn, "");
  EXPECT_EQ(model.scenes.size(), 2u);
}

TEST(Gltf, KhronosValidatorReportsNoErrorAndNoWarning) {
#ifndef GRASPQ_GLTF_VALIDATE
  GTEST_SKIP() << "viewer/node_modules/gltf-validator not installed";
#else
  const Fixture f;
  const std::string path = test_support::ScratchDir() + "validator.glb", report = test_support::ScratchDir() + "validator.txt";
  {
    std::ofstream out(path, std::ios::binary);
    out << WriteGlb(BuildGraspScene(TwoGrasps(f)));
  }
  const std::string cmd = std::string("'") + GRASPQ_NODE + "' '" + GRASPQ_GLTF_VALIDATE + "' '" + path + "' >'" + report + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_EQ(status, 0) << text.str();
  const json r = json::parse(text.str());
  EXPECT_EQ(r["errors"], 0) << text.str();
  EXPECT_EQ(r["warnings"], 0) << text.str();
#endif
}

TEST(Gltf, ContactOnlySceneNeedsNoHandOrObject) {
  SceneInput in;
  GraspGlyphs g;
  g.contacts.push_back({{0, 0, 0}, {0, 0, 1}, 0.3, 1.0, "", "", ""});
  in.grasps.push_back(g);
  const json doc = test_support::CheckGlb(WriteGlb(BuildGraspScene(in)));
  EXPECT_EQ(CountKind(doc, 0, "contact"), 1);
  EXPECT_EQ(CountKind(doc, 0, "link"), 0);
}

TEST(Gltf, BadInputIsRefusedWithTheReason) {
  const Fixture f;
  SceneInput in = TwoGrasps(f);
  in.grasps[0].contacts[1].max_force = 0;
  try {
    BuildGraspScene(in);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp 0 contact 1: max_force"), std::string::npos) << e.what();
  }
  in = TwoGrasps(f);
  in.grasps[1].state->q.resize(1);
  EXPECT_THROW(BuildGraspScene(in), InputError);
  in = TwoGrasps(f);
  in.hand = nullptr;
  EXPECT_THROW(BuildGraspScene(in), InputError);
  in.grasps.clear();
  EXPECT_THROW(BuildGraspScene(in), InputError);
  const Scene empty;
  EXPECT_THROW(WriteGlb(empty), InputError);
}

}  // namespace
}  // namespace graspq::scene
