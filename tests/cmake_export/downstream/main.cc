// A downstream user of the installed graspq package: builds a grasp matrix and checks one entry.
#include <cmath>
#include <iostream>

#include "graspq/common/version.h"
#include "graspq/planner/backend.h"
#include "graspq/quality/grasp_matrix.h"

int main() {
  std::vector<graspq::quality::Contact> contacts(2);
  contacts[0].p_WC = Eigen::Vector3d(0.1, 0.0, 0.0);
  contacts[1].p_WC = Eigen::Vector3d(-0.1, 0.0, 0.0);
  const Eigen::MatrixXd G = graspq::quality::ComputeGraspMatrix(contacts, Eigen::Vector3d::Zero());
  // Moment of a unit y-force at (0.1, 0, 0) about the origin is +0.1 about z.
  const bool ok = G.rows() == 6 && G.cols() == 6 && std::abs(G(5, 1) - 0.1) < 1e-15 &&
                  !graspq::planner::BackendVersions().empty();
  std::cout << "graspq " << graspq::kVersion << (ok ? " ok" : " WRONG") << "\n";
  return ok ? 0 : 1;
}
