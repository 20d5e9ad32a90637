// Reproduces the SynGrasp 2.2 reference data in GRASPQ_GOLDEN_DIR/syngrasp (README there): G from the
// contacts, K_eq, the controllable internal force projectors and dimensions for nz = 1..6, Bicchi-cost
// PCR (PCR_refined) for nz = 1..6, and the per-combination numbers of PGR_bruteforce where the toolbox's
// definition coincides with ours (docs/robustness.md, "SynGrasp").
//
// Units: the files are in mm, N, N·mm with identity stiffnesses (N/mm, N·mm/rad). The library is SI.
// We convert to metres (J/1000, Ks = 1000 N/m, Kq = 0.001 N·m/rad, so K_SI = 1000 K_mm) and check that
// the unit-free quantities (E, dim E, the Bicchi PCR — its only dimensional constant k is a force) agree,
// and also feed the mm values directly to the plain-value functions.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/internal_forces.h"
#include "graspq/quality/robustness.h"
#include "golden_json.h"
#include "graspq/quality/stiffness.h"

namespace graspq::quality {
namespace {

using nlohmann::json;

json Load(const std::string& name) { return testing::LoadGolden(name); }
Eigen::MatrixXd Mat(const json& j) { return testing::GoldenMatrix(j); }

double RelDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

struct Case {
  json j;
  int nc = 0;
  std::vector<Contact> contacts_mm;
  Eigen::Vector3d center_mm;
  Eigen::MatrixXd J_mm, S_full;
};

Case LoadCase(const std::string& name) {
  Case c;
  c.j = Load(name);
  c.nc = c.j["nc"].get<int>();
  const Eigen::MatrixXd P = Mat(c.j["contact_points"]);
  const Eigen::MatrixXd N = Mat(c.j["contact_normals"]);
  for (int i = 0; i < c.nc; ++i) {
    Contact k;
    k.p_WC = P.row(i).transpose();
    k.n_WC = N.row(i).transpose();
    k.friction = 0.8;
    k.max_force = 30.0;
    c.contacts_mm.push_back(k);
  }
  const auto& oc = c.j["object_center"];
  c.center_mm = Eigen::Vector3d(oc[0].get<double>(), oc[1].get<double>(), oc[2].get<double>());
  c.J_mm = Mat(c.j["J"]);
  c.S_full = Mat(c.j["S_full"]);
  return c;
}

// The model in SI units for nz synergies (Santello S, Kz = I is irrelevant for E and PCR).
RobustnessModel SiModel(const Case& c, int nz) {
  RobustnessModel m;
  for (const Contact& k : c.contacts_mm) {
    Contact s = k;
    s.p_WC = k.p_WC / 1000.0;
    m.contacts.push_back(s);
  }
  m.reference_point = c.center_mm / 1000.0;
  m.torque_scale = 1.0;
  m.hand_jacobian = c.J_mm / 1000.0;                                   // mm/rad → m/rad
  m.joint_stiffness = 1e-3 * Eigen::MatrixXd::Identity(20, 20);        // N·mm/rad → N·m/rad
  m.contact_stiffness = ContactStiffness::Full(1000.0 * Eigen::MatrixXd::Identity(3 * c.nc, 3 * c.nc));
  m.synergies = c.S_full;
  m.activated_synergies = nz;
  m.min_force = 1.0;
  return m;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, GraspMatrixJacobianAndStiffness) {
  const Case c = LoadCase(GetParam());
  // G in the file's units (mm) with our convention [I; [p − c]×].
  const Eigen::MatrixXd G = ComputeGraspMatrix(c.contacts_mm, c.center_mm, 1.0);
  EXPECT_LT(RelDiff(G, Mat(c.j["G"])), 1e-12);
  EXPECT_LT((ContactCentroid(c.contacts_mm) - c.center_mm).norm(), 1e-9);
  // Normals point from the contact to the centre.
  for (const Contact& k : c.contacts_mm) {
    EXPECT_LT(((c.center_mm - k.p_WC).normalized() - k.n_WC).norm(), 1e-9);
  }
  // K_eq = (Ks⁻¹ + J Kq⁻¹ Jᵀ)⁻¹ in mm units, and ×1000 in SI.
  const Eigen::MatrixXd Ks = Mat(c.j["Ks"]);
  const Eigen::MatrixXd Kq = Mat(c.j["Kq"]);
  const Eigen::MatrixXd Keq = Mat(c.j["K_contact_eq"]);
  EXPECT_LT(RelDiff(ComputeGraspStiffness(Ks, c.J_mm, Kq), Keq), 1e-8);
  const RobustnessModel si = SiModel(c, 1);
  const Eigen::MatrixXd Ksi = ComputeGraspStiffness(
      ContactStiffnessMatrix(si.contacts, si.contact_stiffness), si.hand_jacobian,
      si.joint_stiffness);
  EXPECT_LT(RelDiff(Ksi, 1000.0 * Keq), 1e-8);
}

TEST_P(Golden, InternalForceProjectorsForOneToSixSynergies) {
  const Case c = LoadCase(GetParam());
  const auto& per_nz = c.j["per_nz"];
  ASSERT_EQ(per_nz.size(), 6u);
  const Eigen::MatrixXd Keq = Mat(c.j["K_contact_eq"]);
  const Eigen::MatrixXd G = ComputeGraspMatrix(c.contacts_mm, c.center_mm, 1.0);
  for (int nz = 1; nz <= 6; ++nz) {
    const json& g = per_nz[nz - 1];
    ASSERT_EQ(g["nz"].get<int>(), nz);
    const Eigen::MatrixXd P = Mat(g["projector_E"]);
    // SI model through the public API.
    const InternalForceBasis E = ComputeInternalForces(SiModel(c, nz));
    EXPECT_EQ(E.dimension, g["dim_E"].get<int>()) << "nz " << nz;
    EXPECT_EQ(E.dimension, c.j["dim_E_nz_1_to_15"][nz - 1].get<int>());
    EXPECT_LT((Projector(E.basis) - P).norm(), 1e-8) << "nz " << nz;
    EXPECT_LT((G * E.basis).norm(), 1e-9);
    // mm values fed directly to the plain-value function.
    const InternalForceBasis Emm =
        ComputeControllableInternalForces(G, Keq, c.J_mm * c.S_full.leftCols(nz));
    EXPECT_EQ(Emm.dimension, E.dimension);
    EXPECT_LT((Projector(Emm.basis) - P).norm(), 1e-8) << "nz " << nz;
  }
}

TEST_P(Golden, BicchiCostPcrRefinedForOneToSixSynergies) {
  const Case c = LoadCase(GetParam());
  PcrOptions opt;
  opt.method = PcrMethod::kBicchiCost;
  opt.bicchi_k = 0.001;
  for (int nz = 1; nz <= 6; ++nz) {
    const json& pcr = c.j["per_nz"][nz - 1]["PCR"];
    const double expect = pcr["PCR_refined"].get<double>();
    const PcrResult r = ComputePcr(SiModel(c, nz), opt);
    if (expect < 1e-9) {
      // No feasible internal force (the toolbox's cost sits in its penalty branch).
      EXPECT_EQ(r.status, PcrStatus::kNoFeasibleForce) << "nz " << nz;
      EXPECT_EQ(r.value, 0.0);
      EXPECT_LE(r.min_margin, 0.0);
    } else {
      ASSERT_EQ(r.status, PcrStatus::kOptimal) << "nz " << nz;
      EXPECT_NEAR(r.value, expect, 1e-4 * expect) << "nz " << nz;
      EXPECT_NEAR(r.bicchi_cost, pcr["cost_refined"].get<double>(),
                  1e-4 * pcr["cost_refined"].get<double>());
      // The toolbox's optimum is at least as costly as ours (we minimise to convergence).
      EXPECT_GE(r.value, expect * (1 - 1e-9));
      // Normal / tangential magnitudes at the optimum.
      const json& fn = pcr["lambda_refined_normal"];
      for (int i = 0; i < c.nc; ++i) {
        const Eigen::Vector3d f = r.force_world.segment<3>(3 * i);
        const double n = f.dot(c.contacts_mm[i].n_WC);
        const double e = fn[i].get<double>();
        EXPECT_NEAR(n, e, 1e-2 * std::max(1.0, std::abs(e))) << "nz " << nz;
      }
    }
    // The exact PCR is unit-dependent only through σ_max(G_K^R) (torque scale): min margins are N.
    const PcrResult ex = ComputePcr(SiModel(c, nz));
    EXPECT_EQ(ex.status == PcrStatus::kOptimal, expect >= 1e-9) << "nz " << nz;
  }
}

// Per-combination numbers of PGR_bruteforce for combinations with sticking and detached contacts only.
// There the toolbox's per-combination computation equals ours applied to the re-centred sub-grasp
// (remaining contacts, their centroid as centre and normals recomputed towards it; K = Ks does not
// enter at w = 0). The toolbox used fminsearch with TolX = 1e-3 from y0 = 0.5 (not refined), so its
// values are at most ours and agree to ~1e-3.
TEST_P(Golden, PgrBruteforceCombinationsWithoutSliding) {
  const Case c = LoadCase(GetParam());
  const json& pg = c.j["PGR_bruteforce"];
  const Eigen::MatrixXd combos = Mat(pg["combinations"]);
  const Eigen::MatrixXd quality = Mat(pg["quality_all"]);
  PcrOptions opt;
  opt.method = PcrMethod::kBicchiCost;
  int compared = 0;
  for (int nz = 1; nz <= 6; ++nz) {
    for (int k = 0; k < combos.rows(); ++k) {
      bool sliding = false;
      std::vector<int> keep;
      for (int i = 0; i < c.nc; ++i) {
        const int s = static_cast<int>(combos(k, i));
        if (s == 2) sliding = true;
        if (s == 1) keep.push_back(i);
      }
      if (sliding) continue;
      const double expect = quality(nz - 1, k);
      if (keep.size() <= 2) {
        // One or two point contacts: rank(G) < 6, rejected by the toolbox too.
        EXPECT_EQ(expect, 0.0) << "nz " << nz << " combo " << k;
        continue;
      }
      RobustnessModel m = SiModel(c, nz);
      RobustnessModel sub = m;
      sub.contacts.clear();
      Eigen::MatrixXd J(3 * keep.size(), m.hand_jacobian.cols());
      for (std::size_t a = 0; a < keep.size(); ++a) {
        sub.contacts.push_back(m.contacts[keep[a]]);
        J.middleRows(3 * a, 3) = m.hand_jacobian.middleRows(3 * keep[a], 3);
      }
      sub.reference_point = ContactCentroid(sub.contacts);
      for (Contact& s : sub.contacts) s.n_WC = (sub.reference_point - s.p_WC).normalized();
      sub.hand_jacobian = J;
      sub.contact_stiffness = ContactStiffness::Full(
          1000.0 * Eigen::MatrixXd::Identity(3 * keep.size(), 3 * keep.size()));
      const PcrResult r = ComputePcr(sub, opt);
      if (expect == 0.0) {
        EXPECT_EQ(r.status, PcrStatus::kRankDeficient) << "nz " << nz << " combo " << k;
      } else if (expect < 2e-6) {
        // 1/cost < 2k² = 2e-6: some constraint sits in the penalty branch (σ ≥ −k) at the toolbox's
        // optimum, i.e. no strictly feasible force (unrefined fminsearch values, not the 1e-9 rule).
        EXPECT_EQ(r.value, 0.0) << "nz " << nz << " combo " << k;
      } else {
        EXPECT_GE(r.value, expect * (1 - 1e-6)) << "nz " << nz << " combo " << k;
        EXPECT_NEAR(r.value, expect, 2e-3 * expect) << "nz " << nz << " combo " << k;
        ++compared;
      }
    }
  }
  if (GetParam() == "precision5_ftip") {
    EXPECT_GT(compared, 20);
  }
}

// Our PGR (definitions of the issue: no re-centring, K = K_eq, sliding keeps G_i n_i) versus the
// toolbox's. They coincide where the toolbox's best combination is all-sticking and no other
// combination beats it under our definitions (precision3): then PGR = PCR = PCR_refined.
TEST_P(Golden, PgrAgreesWhereDefinitionsCoincide) {
  const Case c = LoadCase(GetParam());
  const json& pg = c.j["PGR_bruteforce"];
  PgrOptions opt;
  opt.pcr.method = PcrMethod::kBicchiCost;
  for (int nz = 1; nz <= 6; ++nz) {
    const PgrResult r = ComputePgr(SiModel(c, nz), opt);
    ASSERT_EQ(r.status, PgrStatus::kOptimal);
    EXPECT_EQ(r.total, static_cast<std::int64_t>(std::pow(3, c.nc)));
    const double pcr_refined = c.j["per_nz"][nz - 1]["PCR"]["PCR_refined"].get<double>();
    EXPECT_GE(r.value, (pcr_refined < 1e-9 ? 0.0 : pcr_refined) * (1 - 1e-9));
    const json& best = pg["combopt"][nz - 1];
    bool all_sticking = true;
    for (const auto& s : best) all_sticking = all_sticking && s.get<int>() == 1;
    if (GetParam() == "precision3_ftip") {
      ASSERT_TRUE(all_sticking);
      EXPECT_EQ(r.best_index, 0) << "nz " << nz;
      EXPECT_NEAR(r.value, pcr_refined, 1e-4 * pcr_refined);
      EXPECT_NEAR(r.value, pg["PGR"][nz - 1].get<double>(), 1e-4 * pcr_refined);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SynGrasp, Golden,
                         ::testing::Values("precision3_ftip", "precision5_ftip"));

}  // namespace
}  // namespace graspq::quality
