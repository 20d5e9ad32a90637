// Mesh collision links (STL in mm with <mesh scale>, COLLADA) behave like the equivalent primitive links in
// collision, distance, closing and the approach frame: the bundled mesh gripper against a copy of it whose
// meshes are replaced by the boxes they describe (an independent, analytic reference).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <random>
#include <set>
#include <sstream>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/collision.h"
#include "graspq/planner/planner.h"

namespace graspq::planner {
namespace {

namespace fs = std::filesystem;

const std::string kPackage = std::string(GRASPQ_DATA_DIR) + "/hands/graspq_gripper_2f_description";
const std::string kUrdf = kPackage + "/urdf/gripper_2f.urdf";

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void ReplaceAll(std::string* text, const std::string& from, const std::string& to) {
  std::size_t n = 0;
  for (std::size_t at = text->find(from); at != std::string::npos; at = text->find(from, at + to.size()), ++n) {
    text->replace(at, from.size(), to);
  }
  ASSERT_GT(n, 0u) << from;
}

// The same hand with every mesh element replaced by the box the mesh is (dimensions of
// scripts/generate_mesh_hand.py, mm -> m).
kinematics::HandModel PrimitiveTwin() {
  std::string urdf = Slurp(kUrdf);
  const std::string pkg = "package://graspq_gripper_2f_description/meshes/collision/";
  const std::string origin = "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry>";
  ReplaceAll(&urdf, origin + "<mesh filename=\"" + pkg + "palm.stl\" scale=\"0.001 0.001 0.001\"/>",
             "<origin xyz=\"0 0 -0.0225\"/>\n      <geometry><box size=\"0.11 0.03 0.045\"/>");
  ReplaceAll(&urdf, origin + "<mesh filename=\"" + pkg + "proximal.stl\" scale=\"0.001 0.001 0.001\"/>",
             "<origin xyz=\"0 0 0.025\"/>\n      <geometry><box size=\"0.012 0.02 0.05\"/>");
  ReplaceAll(&urdf, origin + "<mesh filename=\"" + pkg + "distal.dae\"/>",
             "<origin xyz=\"0 0 0.02\"/>\n      <geometry><box size=\"0.012 0.02 0.04\"/>");
  const fs::path dir = fs::path(::testing::TempDir()) / ("graspq_mesh_twin_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "twin.urdf") << urdf;
  kinematics::LoadOptions o;
  o.sidecar_path = kPackage + "/urdf/gripper_2f.actuation.yaml";
  return kinematics::LoadHand((dir / "twin.urdf").string(), o);
}

TEST(MeshLinks, CollisionAndDistanceEqualThePrimitiveTwin) {
  const kinematics::HandModel mesh = kinematics::LoadHand(kUrdf);
  const kinematics::HandModel twin = PrimitiveTwin();
  ASSERT_EQ(mesh.links.size(), twin.links.size());
  const objects::ObjectModel sphere = objects::MakeSphere(0.03);
  const CollisionScene a(mesh, sphere, Eigen::Isometry3d::Identity(), {});
  const CollisionScene b(twin, sphere, Eigen::Isometry3d::Identity(), {});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-0.08, 0.08), ang(-M_PI, M_PI);
  int hits = 0, total = 0;
  for (int i = 0; i < 300; ++i) {
    Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
    X_WH.linear() = (Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitY()))
                        .toRotationMatrix();
    X_WH.translation() = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    const auto X = kinematics::ForwardKinematics(mesh, X_WH, mesh.open_posture);
    for (int l = 0; l < static_cast<int>(mesh.links.size()); ++l) {
      if (!a.HasGeometry(l)) continue;
      ++total;
      const LinkObjectProximity pa = a.ObjectProximity(l, X[static_cast<std::size_t>(l)]);
      const LinkObjectProximity pb = b.ObjectProximity(l, X[static_cast<std::size_t>(l)]);
      // FCL's primitive-vs-mesh distance runs GJK with a tolerance (mesh-vs-mesh is exact per triangle):
      // up to ~2e-5 m apart measured; a wrong <mesh scale> or offset would be millimetres.
      EXPECT_NEAR(pa.distance, pb.distance, 5e-5) << "link " << mesh.links[static_cast<std::size_t>(l)].name;
      if (pb.distance > 1e-5) {
        EXPECT_FALSE(a.CollidesWithObject(l, X[static_cast<std::size_t>(l)]));
      } else if (b.CollidesWithObject(l, X[static_cast<std::size_t>(l)])) {
        // Surface intersection (the sphere is not inside a box of the hand at these poses).
        EXPECT_TRUE(a.CollidesWithObject(l, X[static_cast<std::size_t>(l)]));
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 10) << "of " << total;
}

TEST(MeshLinks, ApproachFrameUsesTheMeshExtent) {
  const kinematics::HandModel mesh = kinematics::LoadHand(kUrdf);
  const kinematics::HandModel twin = PrimitiveTwin();
  const objects::ObjectModel sphere = objects::MakeSphere(0.03);
  const CollisionScene scene(mesh, sphere, Eigen::Isometry3d::Identity(), {});
  double reach = 0, twin_reach = 0;
  const ApproachFrame f = HandApproachFrame(mesh, &reach, &scene);
  const ApproachFrame g = HandApproachFrame(twin, &twin_reach);
  EXPECT_LT((f.p_HP - Eigen::Vector3d::Zero()).norm(), 1e-7) << f.p_HP.transpose();  // the palm's top face
  EXPECT_LT((f.p_HP - g.p_HP).norm(), 1e-7);
  // Proximal 50 mm + distal 40 mm above the palm (mesh coordinates are float32 in the readers: 1e-7 m).
  EXPECT_NEAR(reach, 0.09, 1e-7);
  EXPECT_NEAR(reach, twin_reach, 1e-7);
  // Palm mesh support along +z is its top face (z = 0), along -x its side (x = -55 mm).
  EXPECT_NEAR(scene.MeshSupport(0, 0, Eigen::Vector3d::UnitZ()), 0.0, 1e-7);
  EXPECT_NEAR(scene.MeshSupport(0, 0, -Eigen::Vector3d::UnitX()), 0.055, 1e-7);
  EXPECT_TRUE(std::isnan(scene.MeshSupport(0, 1, Eigen::Vector3d::UnitZ())));  // the flange is a cylinder
}

TEST(MeshLinks, ClosingOnACylinderMatchesThePrimitiveTwin) {
  const kinematics::HandModel mesh = kinematics::LoadHand(kUrdf);
  const kinematics::HandModel twin = PrimitiveTwin();
  objects::PrimitiveOptions po;
  const objects::ObjectModel cylinder = objects::MakeCylinder(0.02, 0.1, po);
  // The hand above the lying cylinder (axis y), fingers straddling it in x.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // approach -z
  X_WH.translation() = Eigen::Vector3d(0, 0, 0.085);
  const CollisionScene a(mesh, cylinder, X_WO, {});
  const CollisionScene b(twin, cylinder, X_WO, {});
  const ClosingResult ra = CloseHand(mesh, cylinder, a, X_WH, mesh.open_posture);
  const ClosingResult rb = CloseHand(twin, cylinder, b, X_WH, twin.open_posture);
  EXPECT_EQ(ClosingStatusName(ra.status), std::string(ClosingStatusName(rb.status)));
  EXPECT_EQ(ra.object_links, rb.object_links);
  EXPECT_LT((ra.q - rb.q).cwiseAbs().maxCoeff(), 1e-6) << ra.q.transpose() << " vs " << rb.q.transpose();
  ASSERT_FALSE(ra.contacts.empty());
  std::set<int> links;
  for (const HandContact& c : ra.contacts) links.insert(c.link);
  EXPECT_GE(links.size(), 2u);  // both fingers touch
}

}  // namespace
}  // namespace graspq::planner
