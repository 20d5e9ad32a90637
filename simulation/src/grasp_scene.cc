// The MJCF of a grasp scene (grasp_scene.h): hand + free object + obstacles.
#include "graspq/simulation/grasp_scene.h"

#include <cmath>
#include <locale>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "graspq/common/error.h"

namespace graspq::simulation {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << v;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string PoseAttributes(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return "pos=\"" + Vec(X.translation()) + "\" quat=\"" + Num(q.w()) + " " + Num(q.x()) + " " +
         Num(q.y()) + " " + Num(q.z()) + "\"";
}

std::string ObjectMesh(const SimulationObject& o) {
  std::string vertex, face;
  for (const Eigen::Vector3d& v : o.vertices_O) vertex += (vertex.empty() ? "" : " ") + Vec(v);
  for (const Eigen::Vector3i& t : o.triangles) {
    face += (face.empty() ? "" : " ") + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " +
            std::to_string(t[2]);
  }
  return "<mesh name=\"" + std::string(kObjectBody) + ":mesh\" vertex=\"" + vertex + "\" face=\"" +
         face + "\"/>";
}

void AddObject(const SimulationObject& o, MjcfOptions* options) {
  const std::string origin = "object '" + o.name + "'";
  options->extra_assets.push_back({ObjectMesh(o), 0, origin + " mesh (the repaired surface)"});
  auto& b = options->extra_bodies;
  b.push_back({"<body name=\"" + std::string(kObjectBody) + "\" " + PoseAttributes(o.X_WO) + ">", 0,
               origin + " (free body at X_WO)"});
  b.push_back({"<freejoint name=\"" + std::string(kObjectBody) + ":free\"/>", 1, origin + " free joint"});
  const Eigen::Matrix3d& I = o.I_Cm_O;
  b.push_back({"<inertial pos=\"" + Vec(o.p_OCm) + "\" mass=\"" + Num(o.mass) + "\" fullinertia=\"" +
                   Num(I(0, 0)) + " " + Num(I(1, 1)) + " " + Num(I(2, 2)) + " " + Num(I(0, 1)) + " " +
                   Num(I(0, 2)) + " " + Num(I(1, 2)) + "\"/>",
               1, origin + " mass properties (graspq's)"});
  b.push_back({"<geom name=\"" + std::string(kObjectBody) + ":mesh\" type=\"mesh\" mesh=\"" +
                   std::string(kObjectBody) + ":mesh\"/>",
               1, origin + " collision geom (MuJoCo: convex hull)"});
  b.push_back({"</body>", 0, ""});
}

void AddObstacle(const SimulationObstacle& ob, int index, MjcfOptions* options) {
  const std::string name = ObstacleBodyName(index);
  const std::string origin = "obstacle " + std::to_string(index) + " '" + ob.name + "'";
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::string geom;
  if (ob.type == SimulationObstacle::Type::kHalfspace) {
    // A plane's solid side is its local -z: frame with z = n at the point n·offset.
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ob.normal_W.normalized())
                     .toRotationMatrix();
    X.translation() = ob.normal_W.normalized() * ob.offset;
    geom = "type=\"plane\" size=\"0 0 1\"";
  } else {
    X = ob.X_WB;
    geom = "type=\"box\" size=\"" + Vec(ob.size / 2.0) + "\"";
  }
  auto& b = options->extra_bodies;
  b.push_back({"<body name=\"" + name + "\" " + PoseAttributes(X) + ">", 0, origin});
  b.push_back({"<geom name=\"" + name + ":geom\" " + geom + "/>", 1, origin + " geom"});
  b.push_back({"</body>", 0, ""});
}

}  // namespace

void SimulationObject::Validate() const {
  GRASPQ_THROW_UNLESS(vertices_O.size() >= 4 && triangles.size() >= 4, "object '", name,
                      "': a simulated object needs a closed mesh (at least 4 vertices and 4 triangles), got ",
                      vertices_O.size(), " vertices and ", triangles.size(), " triangles");
  const int nv = static_cast<int>(vertices_O.size());
  for (const Eigen::Vector3i& t : triangles) {
    GRASPQ_THROW_UNLESS((t.array() >= 0).all() && (t.array() < nv).all(), "object '", name,
                        "': triangle index out of range: ", t.transpose());
  }
  for (const Eigen::Vector3d& v : vertices_O)
    GRASPQ_THROW_UNLESS(v.allFinite(), "object '", name, "': vertex not finite");
  GRASPQ_THROW_UNLESS(std::isfinite(mass) && mass > 0, "object '", name, "': mass must be positive, got ", mass);
  GRASPQ_THROW_UNLESS(p_OCm.allFinite() && I_Cm_O.allFinite() && X_WO.matrix().allFinite(), "object '", name,
                      "': centre of mass, inertia or pose not finite");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (I_Cm_O + I_Cm_O.transpose()));
  GRASPQ_THROW_UNLESS(eig.eigenvalues().minCoeff() > 0, "object '", name,
                      "': inertia is not positive definite (eigenvalues ", eig.eigenvalues().transpose(), ")");
}

std::string ObstacleBodyName(int index) { return "graspq_obstacle_" + std::to_string(index); }

MjcfDocument GraspSceneMjcf(const kinematics::HandModel& hand, const Eigen::Isometry3d& X_WH,
                            const SimulationObject& object,
                            const std::vector<SimulationObstacle>& obstacles, MjcfOptions options) {
  object.Validate();
  options.X_WH = X_WH;
  options.extra_assets.clear();
  options.extra_bodies.clear();
  AddObject(object, &options);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const SimulationObstacle& ob = obstacles[i];
    GRASPQ_THROW_UNLESS(ob.type != SimulationObstacle::Type::kHalfspace || (ob.normal_W.allFinite() &&
                                                                            ob.normal_W.norm() > 1e-12 &&
                                                                            std::isfinite(ob.offset)),
                        "obstacle ", i, " '", ob.name, "': half-space normal must be non-zero and finite");
    GRASPQ_THROW_UNLESS(ob.type != SimulationObstacle::Type::kBox ||
                            (ob.size.allFinite() && (ob.size.array() > 0).all() && ob.X_WB.matrix().allFinite()),
                        "obstacle ", i, " '", ob.name, "': box size must be positive and finite");
    AddObstacle(ob, static_cast<int>(i), &options);
  }
  return ExportMjcf(hand, options);
}

}  // namespace graspq::simulation
