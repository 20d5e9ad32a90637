#include "graspq/kinematics/synergy.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "graspq/common/error.h"
#include "sidecar.h"

namespace graspq::kinematics {

SynergyBasis ComputePcaSynergies(const Eigen::MatrixXd& postures, int nz_max, const std::string& name) {
  const Eigen::Index nq = postures.rows(), np = postures.cols();
  GRASPQ_THROW_UNLESS(np >= 2, "ComputePcaSynergies: need at least 2 postures, got ", np);
  GRASPQ_THROW_UNLESS(nq >= 1, "ComputePcaSynergies: postures have no coordinates");
  GRASPQ_THROW_UNLESS(postures.allFinite(), "ComputePcaSynergies: postures contain non-finite values");
  const Eigen::Index n_keep = nz_max < 0 ? std::min(nq, np - 1) : nz_max;
  GRASPQ_THROW_UNLESS(n_keep >= 1 && n_keep <= nq, "ComputePcaSynergies: nz_max = ", nz_max,
                      " must be in 1..", nq);
  SynergyBasis b;
  b.name = name;
  b.q0 = postures.rowwise().mean();
  const Eigen::MatrixXd D = postures.colwise() - b.q0;
  const Eigen::MatrixXd C = (D * D.transpose()) / static_cast<double>(np - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
  GRASPQ_DEMAND(eig.info() == Eigen::Success, "eigen-decomposition of the posture covariance failed");
  // Eigen sorts ascending: reverse.
  std::vector<Eigen::Index> order(static_cast<size_t>(nq));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index c) {
    return eig.eigenvalues()[a] > eig.eigenvalues()[c];
  });
  b.S.resize(nq, n_keep);
  b.explained_variance.resize(n_keep);
  for (Eigen::Index i = 0; i < n_keep; ++i) {
    Eigen::VectorXd v = eig.eigenvectors().col(order[static_cast<size_t>(i)]).normalized();
    Eigen::Index imax = 0;
    for (Eigen::Index k = 1; k < nq; ++k) {
      if (std::abs(v[k]) > std::abs(v[imax]) + 1e-12) imax = k;
    }
    if (v[imax] < 0) v = -v;
    b.S.col(i) = v;
    b.explained_variance[i] = std::max(0.0, eig.eigenvalues()[order[static_cast<size_t>(i)]]);
  }
  b.total_variance = C.trace();
  b.source = "PCA of " + std::to_string(np) + " postures";
  return b;
}

Eigen::VectorXd ExplainedVarianceRatio(const SynergyBasis& basis) {
  GRASPQ_THROW_UNLESS(basis.explained_variance.size() > 0 && std::isfinite(basis.total_variance) &&
                          basis.total_variance > 0,
                      "synergy basis '", basis.name, "' has no explained variances");
  return basis.explained_variance / basis.total_variance;
}

Eigen::MatrixXd SynergyMatrix(const HandModel& model, const std::string& basis_name, int nz) {
  const SynergyBasis& b = model.Synergy(basis_name);
  GRASPQ_THROW_UNLESS(nz >= 1 && nz <= b.S.cols(), "synergy basis '", basis_name, "' of hand '",
                      model.name, "' has ", b.S.cols(), " columns; nz = ", nz, " is out of range");
  return b.S.leftCols(nz);
}

Eigen::VectorXd SynergyPosture(const SynergyBasis& basis, const Eigen::VectorXd& z) {
  GRASPQ_THROW_UNLESS(z.size() <= basis.S.cols(), "synergy basis '", basis.name, "' has ",
                      basis.S.cols(), " columns, got ", z.size(), " activations");
  GRASPQ_THROW_UNLESS(z.allFinite(), "synergy activations of basis '", basis.name, "' are not finite");
  return basis.q0 + basis.S.leftCols(z.size()) * z;
}

Eigen::MatrixXd PostureMatrix(const HandModel& model) {
  Eigen::MatrixXd P(model.nq(), static_cast<Eigen::Index>(model.postures.size()));
  for (size_t i = 0; i < model.postures.size(); ++i) P.col(static_cast<Eigen::Index>(i)) = model.postures[i].q;
  return P;
}

Eigen::MatrixXd LoadMatrixFile(const std::string& path, const std::string& key) {
  GRASPQ_THROW_UNLESS(std::filesystem::is_regular_file(path), path, ": matrix file not found");
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    GRASPQ_THROW_UNLESS(false, path, ": cannot read matrix file");
  } catch (const YAML::Exception& e) {
    GRASPQ_THROW_UNLESS(false, path, ":", e.mark.line + 1, ":", e.mark.column + 1, ": malformed file: ",
                        e.msg);
  }
  std::string field = key.empty() ? std::string("(top level)") : key;
  if (!key.empty()) {
    std::stringstream parts(key);
    std::string part, walked;
    while (std::getline(parts, part, '.')) {
      walked += (walked.empty() ? "" : ".") + part;
      if (node.IsSequence() && !part.empty() &&
          part.find_first_not_of("0123456789") == std::string::npos) {
        const size_t index = std::stoul(part);
        GRASPQ_THROW_UNLESS(index < node.size(), path, ": no element '", walked, "' (the list has ",
                            node.size(), " entries)");
        node = node[index];
        continue;
      }
      GRASPQ_THROW_UNLESS(node.IsMap() && node[part], path, ": no field '", walked, "'");
      node = node[part];
    }
  }
  return internal::ReadMatrix(path, node, field);
}

SynergyBasis LoadSynergyFile(const HandModel& model, const std::string& path, const std::string& key,
                             const Eigen::VectorXd& q0, const std::string& name) {
  SynergyBasis b;
  b.name = name;
  b.S = LoadMatrixFile(path, key);
  GRASPQ_THROW_UNLESS(b.S.rows() == model.nq(), path, ": ", key.empty() ? "matrix" : key, " has ",
                      b.S.rows(), " rows, hand '", model.name, "' has nq = ", model.nq());
  GRASPQ_THROW_UNLESS(q0.size() == model.nq(), "LoadSynergyFile: q0 has ", q0.size(),
                      " entries, hand '", model.name, "' has nq = ", model.nq());
  b.q0 = q0;
  b.source = path + (key.empty() ? "" : " (" + key + ")");
  return b;
}

std::string SynergyBasisYaml(const HandModel& model, const SynergyBasis& basis) {
  GRASPQ_THROW_UNLESS(basis.q0.size() == model.nq() && basis.S.rows() == model.nq(),
                      "SynergyBasisYaml: basis '", basis.name, "' does not match hand '", model.name, "'");
  std::ostringstream out;
  out.precision(17);
  out << "  - name: " << basis.name << "\n";
  if (!basis.source.empty()) {
    YAML::Emitter e;
    e << YAML::DoubleQuoted << basis.source;
    out << "    source: " << e.c_str() << "\n";
  }
  out << "    q0: {";
  for (int k = 0; k < model.nq(); ++k) out << (k ? ", " : "") << model.QName(k) << ": " << basis.q0[k];
  out << "}\n    matrix:\n";
  for (int k = 0; k < model.nq(); ++k) {
    out << "      - [";
    for (Eigen::Index c = 0; c < basis.S.cols(); ++c) out << (c ? ", " : "") << basis.S(k, c);
    out << "]  # " << model.QName(k) << "\n";
  }
  if (basis.explained_variance.size() > 0) {
    out << "    explained_variance: [";
    for (Eigen::Index c = 0; c < basis.explained_variance.size(); ++c) {
      out << (c ? ", " : "") << basis.explained_variance[c];
    }
    out << "]\n";
  }
  if (std::isfinite(basis.total_variance)) out << "    total_variance: " << basis.total_variance << "\n";
  return out.str();
}

}  // namespace graspq::kinematics
