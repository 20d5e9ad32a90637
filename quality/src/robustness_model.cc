// Robustness model: validation, preparation of the combination-independent data, the structure of
// one contact-state combination, the internal forces and combination indexing.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/robustness.h"
#include "robustness_internal.h"

namespace graspq::quality {
namespace internal {

Prepared Prepare(const RobustnessModel& model, double rank_tolerance) {
  model.Validate();
  Prepared p;
  p.nc = static_cast<int>(model.contacts.size());
  const int nq = static_cast<int>(model.hand_jacobian.cols());
  for (const Contact& c : model.contacts) {
    p.frame.push_back(ContactFrame(c));
    p.mu.push_back(c.friction);
    p.fmax.push_back(c.max_force);
  }
  p.fmin = model.min_force;
  p.limit = model.limit_force_magnitude;
  p.G = ComputeGraspMatrix(model.contacts, model.reference_point, model.torque_scale);
  const Eigen::MatrixXd Ks = ContactStiffnessMatrix(model.contacts, model.contact_stiffness);
  const Eigen::MatrixXd Kq = model.joint_stiffness.size() == 0
                                 ? Eigen::MatrixXd::Identity(nq, nq)
                                 : model.joint_stiffness;
  p.C = ComputeContactCompliance(Ks, model.hand_jacobian, Kq);
  const int nz = model.ActiveSynergyCount();
  p.JS = model.synergies.size() == 0 ? model.hand_jacobian
                                     : Eigen::MatrixXd(model.hand_jacobian *
                                                       model.synergies.leftCols(nz));
  p.w.head<3>() = model.external_wrench.head<3>();
  p.w.tail<3>() = model.external_wrench.tail<3>() / model.torque_scale;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(p.G * p.G.transpose(), Eigen::EigenvaluesOnly);
  const double smax2 = std::max(0.0, eig.eigenvalues().maxCoeff());
  // λ_min(G_c G_cᵀ) is accurate to ~ε λ_max: keep rank_tolerance ≥ 1e-7 (σ ratio).
  p.gram_threshold = rank_tolerance * rank_tolerance * smax2;
  for (int i = 0; i < p.nc; ++i) {
    const Eigen::Matrix<double, 6, 3> Gi = p.G.middleCols<3>(3 * i);
    p.gram_stick.push_back(Gi * Gi.transpose());
    const Vector6d gn = Gi * p.frame[i].col(2);
    p.gram_slide.push_back(gn * gn.transpose());
  }
  return p;
}

// λ_min of a 6 × 6 Gram matrix, and whether it is rank 6 under the prepared threshold.
double GramMinEigenvalue(const Matrix6d& gram) {
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(gram, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()[0];
}

// The controllable internal-force basis E of a full-rank structure (the expensive part).
void AddInternalForceBasis(const Prepared& p, const InternalForceOptions& ifo, Structure* s) {
  const Eigen::MatrixXd JSc = s->M.transpose() * p.JS;
  s->E = ComputeControllableInternalForces(s->Gc, s->Kc, JSc, ifo);
}

Structure BuildStructure(const Prepared& p, const std::vector<ContactState>& states,
                         const InternalForceOptions& ifo, bool need_basis) {
  Structure s;
  s.states = states;
  for (int i = 0; i < p.nc; ++i) {
    if (states[i] == ContactState::kDetached) continue;
    s.active.push_back(i);
    s.offset.push_back(s.m);
    s.m += states[i] == ContactState::kSticking ? 3 : 1;
  }
  s.M = Eigen::MatrixXd::Zero(3 * p.nc, s.m);
  for (std::size_t a = 0; a < s.active.size(); ++a) {
    const int i = s.active[a];
    if (states[i] == ContactState::kSticking) {
      s.M.block<3, 3>(3 * i, s.offset[a]).setIdentity();
    } else {
      s.M.block<3, 1>(3 * i, s.offset[a]) = p.frame[i].col(2);
    }
  }
  s.Gc = p.G * s.M;
  Matrix6d gram = Matrix6d::Zero();
  for (int i = 0; i < p.nc; ++i) {
    if (states[i] == ContactState::kSticking) gram += p.gram_stick[i];
    if (states[i] == ContactState::kSliding) gram += p.gram_slide[i];
  }
  Eigen::SelfAdjointEigenSolver<Matrix6d> geig(gram, Eigen::EigenvaluesOnly);
  s.rank = 0;
  for (int k = 0; k < 6; ++k) s.rank += geig.eigenvalues()[k] > p.gram_threshold ? 1 : 0;
  s.full_rank = s.rank == 6 && s.m >= 6;
  if (!s.full_rank) return s;
  const Eigen::MatrixXd Cc = s.M.transpose() * p.C * s.M;
  const Eigen::LLT<Eigen::MatrixXd> llt(Cc);
  s.Kc = llt.solve(Eigen::MatrixXd::Identity(s.m, s.m));
  s.Kc = (0.5 * (s.Kc + s.Kc.transpose())).eval();
  const Eigen::MatrixXd KGt = s.Kc * s.Gc.transpose();
  const Matrix6d GKGt = s.Gc * KGt;
  const Eigen::LLT<Matrix6d> gl(GKGt);
  s.GKR = gl.solve(KGt.transpose()).transpose();
  // σ_max(G_K^R)² = λ_max(G_K^Rᵀ G_K^R), a 6 × 6 problem.
  Eigen::SelfAdjointEigenSolver<Matrix6d> seig(s.GKR.transpose() * s.GKR, Eigen::EigenvaluesOnly);
  s.sigma_max = std::sqrt(std::max(0.0, seig.eigenvalues()[5]));
  s.lambda0 = -s.GKR * p.w;
  if (need_basis) AddInternalForceBasis(p, ifo, &s);
  return s;
}

}  // namespace internal

const char* ContactStateName(ContactState state) {
  switch (state) {
    case ContactState::kSticking: return "sticking";
    case ContactState::kSliding: return "sliding";
    case ContactState::kDetached: return "detached";
  }
  return "?";
}

int RobustnessModel::ActiveSynergyCount() const {
  if (synergies.size() == 0) return static_cast<int>(hand_jacobian.cols());
  return activated_synergies < 0 ? static_cast<int>(synergies.cols()) : activated_synergies;
}

void RobustnessModel::Validate() const {
  ValidateContacts(contacts);
  const long nc = static_cast<long>(contacts.size());
  GRASPQ_THROW_UNLESS(reference_point.allFinite(), "reference_point: not finite");
  GRASPQ_THROW_UNLESS(std::isfinite(torque_scale) && torque_scale > 0.0,
                      "torque_scale: must be finite and > 0, got ", torque_scale);
  GRASPQ_THROW_UNLESS(hand_jacobian.rows() == 3 * nc, "hand_jacobian: expected 3·nc = ", 3 * nc,
                      " rows for ", nc, " contacts, got ", hand_jacobian.rows(), " x ",
                      hand_jacobian.cols());
  GRASPQ_THROW_UNLESS(hand_jacobian.cols() >= 1, "hand_jacobian: has no columns (nq = 0)");
  GRASPQ_THROW_UNLESS(hand_jacobian.allFinite(), "hand_jacobian: has non-finite entries");
  const long nq = hand_jacobian.cols();
  if (joint_stiffness.size() != 0) {
    GRASPQ_THROW_UNLESS(joint_stiffness.rows() == nq && joint_stiffness.cols() == nq,
                        "joint_stiffness: expected ", nq, " x ", nq, " (nq from hand_jacobian), got ",
                        joint_stiffness.rows(), " x ", joint_stiffness.cols());
    ValidateSpd(joint_stiffness, "joint_stiffness");
  }
  if (synergies.size() != 0) {
    GRASPQ_THROW_UNLESS(synergies.rows() == nq, "synergies: expected ", nq,
                        " rows (nq from hand_jacobian), got ", synergies.rows());
    GRASPQ_THROW_UNLESS(synergies.allFinite(), "synergies: has non-finite entries");
    GRASPQ_THROW_UNLESS(activated_synergies >= -1 && activated_synergies <= synergies.cols(),
                        "activated_synergies: ", activated_synergies, " is outside [0, ",
                        synergies.cols(), "] (columns of synergies)");
  } else {
    GRASPQ_THROW_UNLESS(activated_synergies == -1 || activated_synergies == nq,
                        "activated_synergies: ", activated_synergies,
                        " given without a synergy matrix (fully actuated: nz = nq = ", nq, ")");
  }
  GRASPQ_THROW_UNLESS(std::isfinite(min_force) && min_force >= 0.0,
                      "min_force: must be finite and >= 0, got ", min_force);
  GRASPQ_THROW_UNLESS(external_wrench.allFinite(), "external_wrench: not finite");
  GRASPQ_THROW_UNLESS(pgr_groups.empty() || static_cast<long>(pgr_groups.size()) == nc, "pgr_groups: expected ",
                      nc, " labels (one per contact) or none, got ", pgr_groups.size());
  ContactStiffnessMatrix(contacts, contact_stiffness);  // validates
}

InternalForceBasis ComputeInternalForces(const RobustnessModel& model,
                                         const InternalForceOptions& options) {
  options.Validate();
  const internal::Prepared p = internal::Prepare(model, 1e-6);
  const Eigen::MatrixXd K = Eigen::LLT<Eigen::MatrixXd>(p.C).solve(
      Eigen::MatrixXd::Identity(p.C.rows(), p.C.cols()));
  return ComputeControllableInternalForces(p.G, 0.5 * (K + K.transpose()), p.JS, options);
}

std::int64_t CombinationIndex(const std::vector<ContactState>& states) {
  std::int64_t idx = 0;
  for (ContactState s : states) idx = 3 * idx + static_cast<int>(s);
  return idx;
}

std::vector<ContactState> CombinationFromIndex(std::int64_t index, int nc) {
  std::vector<ContactState> out(nc);
  for (int i = nc - 1; i >= 0; --i) {
    out[i] = static_cast<ContactState>(index % 3);
    index /= 3;
  }
  return out;
}

}  // namespace graspq::quality
