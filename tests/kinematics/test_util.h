#pragma once
// Helpers shared by the graspq::kinematics tests: bundled hand paths, seeded random postures and
// poses, temporary files for bad-input cases.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/kinematics.h"

namespace graspq::kinematics::testing {

inline const std::vector<std::string>& BundledHandNames() {
  static const std::vector<std::string> names{"anthropomorphic20", "adaptive_gripper_3f", "barrett_like",
                                              "parallel_jaw", "softhand_like"};
  return names;
}

inline std::string HandPath(const std::string& name) {
  return std::string(GRASPQ_DATA_DIR) + "/hands/" + name + "/" + name + ".urdf";
}

inline HandModel LoadBundled(const std::string& name) {
  LoadOptions options;
  options.require_sidecar = true;
  return LoadHand(HandPath(name), options);
}

/// Uniform posture within the limits (continuous joints: [-pi, pi]).
inline Eigen::VectorXd RandomPosture(const HandModel& model, std::mt19937* rng) {
  Eigen::VectorXd q(model.nq());
  const Eigen::VectorXd lo = LowerLimits(model), hi = UpperLimits(model);
  for (int k = 0; k < model.nq(); ++k) {
    const double a = std::isfinite(lo[k]) ? lo[k] : -M_PI, b = std::isfinite(hi[k]) ? hi[k] : M_PI;
    q[k] = std::uniform_real_distribution<double>(a, b)(*rng);
  }
  return q;
}

inline Eigen::Isometry3d RandomPose(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond r(n(*rng), n(*rng), n(*rng), n(*rng));
  r.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = r.toRotationMatrix();
  X.translation() = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)) * 0.3;
  return X;
}

/// A fresh directory under the GoogleTest temp dir (unique per call).
inline std::filesystem::path FreshDir(const std::string& tag) {
  static int counter = 0;
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("graspq_kin_" + tag + "_" + std::to_string(::getpid()) + "_" +
                                     std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace graspq::kinematics::testing
