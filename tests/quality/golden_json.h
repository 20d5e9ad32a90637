#pragma once
// Reading ../shared/golden/syngrasp/*.json in tests (GRASPQ_GOLDEN_DIR is set by tests/quality/CMakeLists.txt).
#include <fstream>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace graspq::quality::testing {

/// The golden SynGrasp case `name` (e.g. "precision5_ftip"); a missing file fails the test.
inline nlohmann::json LoadGolden(const std::string& name) {
  const std::string path = std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/" + name + ".json";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

/// A JSON matrix (array of rows) or scalar (1 × 1) as an Eigen matrix.
inline Eigen::MatrixXd GoldenMatrix(const nlohmann::json& j) {
  if (j.is_number()) return Eigen::MatrixXd::Constant(1, 1, j.get<double>());
  Eigen::MatrixXd m(static_cast<int>(j.size()), static_cast<int>(j[0].size()));
  for (int i = 0; i < m.rows(); ++i)
    for (int k = 0; k < m.cols(); ++k) m(i, k) = j[i][k].get<double>();
  return m;
}

}  // namespace graspq::quality::testing
