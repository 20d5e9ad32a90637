#pragma once
/// \file
/// Internals shared by the robustness measures (not installed). The files, one concern each:
///  - robustness_model.cc: RobustnessModel validation, model preparation (Prepared: everything that
///    does not depend on the contact-state combination) and the structure of one combination
///    (Structure: reduced coordinates, G_c, K_c, G_K^R, the internal-force basis E), ComputeInternalForces,
///    combination indexing;
///  - pcr.cc: the PCR front door (names, PcrOptions, ComputePcr / ComputeCombinationPcr), the margins of
///    eq. (15) and their per-contact bounds;
///  - pcr_exact.cc: the exact PCR (eq. (18)) as an SOCP (assembly, solve, certificate, status);
///  - pcr_bicchi.cc: the Bicchi-cost PCR (SynGrasp's measure);
///  - pgr_search.cc: the pruned PGR search (eq. (19)).
/// Conventions: docs/robustness.md.

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/robustness.h"

namespace graspq::quality::internal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------------
// Model preparation: everything that does not depend on the contact-state combination.
struct Prepared {
  int nc = 0;
  std::vector<Eigen::Matrix3d> frame;  // [t1 t2 n] per contact (world)
  std::vector<double> mu, fmax;
  double fmin = 0.0;
  bool limit = true;
  Eigen::MatrixXd G;   // 6 × 3nc (moment rows / ρ)
  Eigen::MatrixXd C;   // contact compliance Ks⁻¹ + J Kq⁻¹ Jᵀ, 3nc × 3nc
  Eigen::MatrixXd JS;  // 3nc × nz
  Vector6d w = Vector6d::Zero();  // external wrench in G's units
  double gram_threshold = 0.0;    // λ_min(G_c G_cᵀ) must exceed this for rank 6
  std::vector<Matrix6d> gram_stick, gram_slide;  // per-contact contributions to G_c G_cᵀ
};

/// Prepares `model` (validated here; throws InputError). `rank_tolerance` is the σ ratio of the rank
/// test of every combination (PcrOptions::grasp_rank_tolerance).
Prepared Prepare(const RobustnessModel& model, double rank_tolerance);

/// λ_min of a 6 × 6 Gram matrix (rank 6 iff it exceeds Prepared::gram_threshold).
double GramMinEigenvalue(const Matrix6d& gram);

// ------------------------------------------------------------------------------------------------
// One combination: reduced coordinates λ (sticking: 3 world components, sliding: the normal force).
struct Structure {
  std::vector<ContactState> states;
  std::vector<int> active;  // contact indices
  std::vector<int> offset;  // reduced offset of each active contact
  int m = 0;
  bool full_rank = false;
  int rank = 0;
  Eigen::MatrixXd M;    // 3nc × m, orthonormal columns: f_world = M λ
  Eigen::MatrixXd Gc;   // 6 × m
  Eigen::MatrixXd Kc;   // m × m
  Eigen::MatrixXd GKR;  // m × 6
  double sigma_max = 0.0;
  Eigen::VectorXd lambda0;  // −G_K^R w
  InternalForceBasis E;
};

// The controllable internal-force basis E of a full-rank structure (the expensive part).
void AddInternalForceBasis(const Prepared& p, const InternalForceOptions& ifo, Structure* s);

/// The structure of the combination `states` (one per contact); E only when need_basis.
Structure BuildStructure(const Prepared& p, const std::vector<ContactState>& states,
                         const InternalForceOptions& ifo, bool need_basis = true);

// Per-contact upper bounds on the min margin t (valid for any force; docs/robustness.md "Bounds").
double MarginBound(const Prepared& p, int i, ContactState state);

// All margins of eq. (15) at reduced force λ.
std::vector<Margin> EvaluateMargins(const Prepared& p, const Structure& s,
                                    const Eigen::VectorXd& lambda);

/// min_k of the margins' values (+inf for none).
double MinMargin(const std::vector<Margin>& margins);

/// The force scale F = max(f_min, ‖λ₀‖∞, f_max of the active contacts when limited), 1 if that is 0.
double ForceScale(const Prepared& p, const Structure& s);

// Fills the result fields that describe the force at λ = λ0 + E y.
void FillForces(const Prepared& p, const Structure& s, const Eigen::VectorXd& y, PcrResult* r);

/// r->active = the margins within 1e-6·scale of the smallest, smallest first.
void MarkActive(double scale, PcrResult* r);

// Bicchi's v(σ) and its derivatives.
struct BicchiV {
  double k, a, b, c;
  explicit BicchiV(double kk) : k(kk), a(1.5 / std::pow(kk, 4)), b(4.0 / std::pow(kk, 3)),
                                c(3.0 / (kk * kk)) {}
  double operator()(double s, double* d1 = nullptr, double* d2 = nullptr) const {
    if (s < -k) {
      const double s2 = s * s;
      if (d1) *d1 = -1.0 / (s2 * s);
      if (d2) *d2 = 3.0 / (s2 * s2);
      return 0.5 / s2;
    }
    if (d1) *d1 = 2.0 * a * s + b;
    if (d2) *d2 = 2.0 * a;
    return (a * s + b) * s + c;
  }
};

// The exact PCR of a prepared structure (full rank). `warm_world` (3nc, may be empty) seeds y.
PcrResult SolveExact(const Prepared& p, const Structure& s, const PcrOptions& opt,
                     const Eigen::VectorXd& warm_world);

// Bicchi-cost PCR: minimise V from the exact optimum (strictly feasible), Newton with Armijo steps.
PcrResult SolveBicchi(const Prepared& p, const Structure& s, const PcrOptions& opt,
                      const Eigen::VectorXd& warm_world);

/// The PCR of a structure by opt.method (rank_deficient when the structure is not full rank).
PcrResult EvaluateStructure(const Prepared& p, const Structure& s, const PcrOptions& opt,
                            const Eigen::VectorXd& warm_world);

}  // namespace graspq::quality::internal
