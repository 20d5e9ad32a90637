// The SynGrasp reproduction of the PGR (pgr_syngrasp.h) against the toolbox's own numbers:
// PGR_bruteforce of GRASPQ_GOLDEN_DIR/syngrasp/precision3_ftip.json and precision5_ftip.json (BruteForcePGR
// run unchanged in Octave; README there): the PGR and its best combination for nz = 1..6, and the 1/cost of
// every one of the 3^nc combinations (quality_all). The toolbox stopped fminsearch at TolX = TolFun = 1e-3;
// graspq minimises to convergence, so its value is never the lower one.
//
// Units: the files are mm, N, N·mm with identity stiffnesses; the model here is SI (J/1000, Ks = 1000 N/m,
// Kq = 1e-3 N·m/rad). The PGR is a function of forces only (N²): unit-free in the lengths.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "graspq/common/error.h"
#include "graspq/quality/pgr_syngrasp.h"
#include "graspq/quality/robustness.h"
#include "golden_json.h"

namespace graspq::quality {
namespace {

using nlohmann::json;

json Load(const std::string& name) { return testing::LoadGolden(name); }
Eigen::MatrixXd Mat(const json& j) { return testing::GoldenMatrix(j); }

// The toolbox's set-up in SI: μ = 0.8, f_min = 1 N, f_max = 30 N, Ks = I N/mm, Kq = I N·mm/rad, Santello S.
// The normals and the reference point given here are deliberately not the toolbox's (the method re-makes
// the virtual object): they must not matter.
RobustnessModel SiModel(const json& j, int nz) {
  const int nc = j["nc"].get<int>();
  const Eigen::MatrixXd P = Mat(j["contact_points"]);
  RobustnessModel m;
  for (int i = 0; i < nc; ++i) {
    Contact k;
    k.p_WC = P.row(i).transpose() / 1000.0;
    k.n_WC = Eigen::Vector3d(1.0, 2.0, 3.0 + i).normalized();
    k.friction = 0.8;
    k.max_force = 30.0;
    m.contacts.push_back(k);
  }
  m.reference_point = Eigen::Vector3d(0.01, -0.02, 0.03);
  m.torque_scale = 0.05;
  m.hand_jacobian = Mat(j["J"]) / 1000.0;
  m.joint_stiffness = 1e-3 * Eigen::MatrixXd::Identity(20, 20);
  m.contact_stiffness = ContactStiffness::Uniform(1000.0, 1000.0);
  m.synergies = Mat(j["S_full"]);
  m.activated_synergies = nz;
  m.min_force = 1.0;
  return m;
}

constexpr double kRel = 2e-3;  // the toolbox's fminsearch tolerance (TolX = TolFun = 1e-3)

class SyngraspPgr : public ::testing::TestWithParam<std::string> {};

TEST_P(SyngraspPgr, EqualsBruteForcePgrForOneToSixSynergies) {
  const json j = Load(GetParam());
  const json& pg = j["PGR_bruteforce"];
  const int nc = j["nc"].get<int>();
  PgrOptions opt;
  opt.method = PgrMethod::kSyngrasp;
  for (int nz = 1; nz <= 6; ++nz) {
    ASSERT_EQ(pg["nz"][nz - 1].get<int>(), nz);
    const double expect = pg["PGR"][nz - 1].get<double>();
    const PgrResult r = ComputePgr(SiModel(j, nz), opt);
    ASSERT_EQ(r.status, PgrStatus::kOptimal);
    EXPECT_EQ(r.total, static_cast<std::int64_t>(std::pow(3, nc)));
    EXPECT_EQ(r.evaluated + r.pruned_rank, r.total);
    EXPECT_NEAR(r.value, expect, kRel * expect) << GetParam() << " nz " << nz;
    EXPECT_GE(r.value, expect * (1 - 1e-12)) << GetParam() << " nz " << nz;
    EXPECT_EQ(r.best.status, PcrStatus::kOptimal);
    EXPECT_EQ(r.best.value, r.value);
    const json& best = pg["combopt"][nz - 1];
    for (int i = 0; i < nc; ++i) {
      EXPECT_EQ(static_cast<int>(r.best_combination[i]) + 1, best[i].get<int>()) << "nz " << nz << " contact " << i;
    }
  }
}

// Every one of the 3^nc combinations for nz = 1..6 (1/cost of each, quality_all). graspq's value is never below
// the toolbox's; it agrees to 2e-3 except where fminsearch (TolX = TolFun = 1e-3 in 4-5 dimensions) stopped
// visibly early, and at one combination where the toolbox's E is rounding noise (below).
TEST_P(SyngraspPgr, EveryCombinationEqualsTheToolboxs) {
  const json j = Load(GetParam());
  const json& pg = j["PGR_bruteforce"];
  const Eigen::MatrixXd combos = Mat(pg["combinations"]);
  const Eigen::MatrixXd quality = Mat(pg["quality_all"]);
  const int nc = j["nc"].get<int>();
  int feasible = 0, agree = 0, sliding_agree = 0, early_stop = 0;
  for (int nz = 1; nz <= 6; ++nz) {
    const RobustnessModel m = SiModel(j, nz);
    for (int k = 0; k < combos.rows(); ++k) {
      std::vector<ContactState> st;
      bool sliding = false;
      for (int i = 0; i < nc; ++i) {
        st.push_back(static_cast<ContactState>(static_cast<int>(combos(k, i)) - 1));
        sliding = sliding || st.back() == ContactState::kSliding;
      }
      ASSERT_EQ(CombinationIndex(st), k);
      const double expect = quality(nz - 1, k);
      const PcrResult r = ComputeSyngraspCombinationPcr(m, st);
      const std::string at = GetParam() + " nz " + std::to_string(nz) + " combination " + std::to_string(k);
      if (expect == 0.0) {
        EXPECT_EQ(r.status, PcrStatus::kRankDeficient) << at;
        EXPECT_EQ(r.value, 0.0) << at;
        continue;
      }
      ASSERT_TRUE(r.status == PcrStatus::kOptimal || r.status == PcrStatus::kNoFeasibleForce) << at;
      if (GetParam() == "precision5_ftip" && nz == 2 && k == 217) {
        // D D S S L: N(G_c) is one-dimensional (σ_6(G_c) = 0.80 in mm units) and has no component at the
        // sliding contact, so every internal force leaves it at s = 0 < f_min: no feasible force. The
        // toolbox's ima(P) (tolerance eps·‖P‖_F·1e6 = 6.4e-13) kept a second column for P's rounding noise
        // (σ₂ = 1.4e-12, not in N(G_c)) and found 22.5 with it; at nz = 5, 6 it agrees with us.
        EXPECT_EQ(r.status, PcrStatus::kNoFeasibleForce) << at;
        EXPECT_NEAR(expect, 22.5256, 1e-3) << at;
        EXPECT_NEAR(r.value, quality(4, k), 1e-6 * quality(4, k)) << at;
        continue;
      }
      EXPECT_GE(r.value, expect * (1 - 1e-6)) << at;
      if (expect < 2e-6) {
        // Penalty branch (1/cost < 2k²): no strictly feasible force, for the toolbox and for us.
        EXPECT_EQ(r.status, PcrStatus::kNoFeasibleForce) << at;
        EXPECT_LE(r.value, 2e-6 * nc) << at;
        EXPECT_NEAR(r.value, expect, 0.05 * expect) << at;
        continue;
      }
      EXPECT_EQ(r.status, PcrStatus::kOptimal) << at;
      EXPECT_GT(r.min_margin, 0.0) << at;
      ++feasible;
      if (std::abs(r.value - expect) <= kRel * expect) {
        ++agree;
        if (sliding) ++sliding_agree;
      } else {
        ++early_stop;  // ours is higher (checked above): fminsearch stopped early
        EXPECT_LE(r.value, 1.7 * expect) << at;
      }
    }
  }
  EXPECT_LE(early_stop, feasible / 20) << GetParam();
  if (GetParam() == "precision5_ftip") {
    EXPECT_GT(agree, 200) << "feasible " << feasible;
    EXPECT_GT(sliding_agree, 100) << sliding_agree;
  } else {
    EXPECT_EQ(early_stop, 0);
  }
}

TEST_P(SyngraspPgr, DoesNotDependOnThreadsBatchesOrTorqueScale) {
  const json j = Load(GetParam());
  PgrOptions a;
  a.method = PgrMethod::kSyngrasp;
  PgrOptions b = a;
  b.threads = 3;
  b.batch_size = 5;
  RobustnessModel m = SiModel(j, 4);
  const PgrResult ra = ComputePgr(m, a);
  m.torque_scale = 7.0;
  const PgrResult rb = ComputePgr(m, b);
  EXPECT_EQ(ra.best_index, rb.best_index);
  EXPECT_NEAR(ra.value, rb.value, 1e-9 * ra.value);
  EXPECT_EQ(ra.evaluated, rb.evaluated);
}

INSTANTIATE_TEST_SUITE_P(SynGrasp, SyngraspPgr, ::testing::Values("precision3_ftip", "precision5_ftip"));

TEST(SyngraspPgrBudget, EvaluationBudgetStopsInIndexOrderWithAValidBound) {
  const json j = Load("precision5_ftip");
  PgrOptions opt;
  opt.method = PgrMethod::kSyngrasp;
  opt.max_evaluations = 7;
  opt.batch_size = 3;
  const PgrResult r = ComputePgr(SiModel(j, 2), opt);
  EXPECT_EQ(r.status, PgrStatus::kEvaluationBudget);
  EXPECT_EQ(r.evaluated, 7);
  EXPECT_GT(r.unexplored, 0);
  opt.max_evaluations = 0;
  const PgrResult full = ComputePgr(SiModel(j, 2), opt);
  EXPECT_LE(r.value, full.value);
  EXPECT_GE(r.upper_bound, full.value);
  EXPECT_EQ(full.upper_bound, full.value);
}

TEST(SyngraspPgrInput, RejectsUnboundedForceAndUnknownNames) {
  const json j = Load("precision3_ftip");
  RobustnessModel m = SiModel(j, 1);
  m.limit_force_magnitude = false;
  PgrOptions opt;
  opt.method = PgrMethod::kSyngrasp;
  EXPECT_THROW(ComputePgr(m, opt), InputError);
  EXPECT_THROW(ComputeSyngraspCombinationPcr(SiModel(j, 1), {ContactState::kSticking}), InputError);
  EXPECT_EQ(ParsePgrMethod("syngrasp"), PgrMethod::kSyngrasp);
  EXPECT_EQ(ParsePgrMethod("graspq"), PgrMethod::kGraspq);
  EXPECT_STREQ(PgrMethodName(PgrMethod::kSyngrasp), "syngrasp");
  try {
    ParsePgrMethod("pozzi", "grasp.json: pgr_method");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp.json: pgr_method: unknown PGR method 'pozzi'"), std::string::npos);
  }
}

}  // namespace
}  // namespace graspq::quality
