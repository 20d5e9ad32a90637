// The paper's study: its qualitative observations asserted on the computed data, the checker itself on
// data that violates them, and a cross-check of the pipeline against the SynGrasp reference PCR.
#include "graspq/experiments/paper_study.h"

#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "graspq/experiments/csv.h"
#include "graspq/kinematics/urdf_loader.h"

namespace graspq::experiments {
namespace {

const kinematics::HandModel& Hand() {
  static const kinematics::HandModel hand =
      kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/anthropomorphic20/anthropomorphic20.urdf");
  return hand;
}

std::string GoldenPath(const std::string& name) { return std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/" + name + ".json"; }

RobustnessValue Rv(double value, const char* status) {
  RobustnessValue v;
  v.value = value;
  v.status = status;
  return v;
}

std::map<std::string, Observation> ById(const std::vector<Observation>& obs) {
  std::map<std::string, Observation> m;
  for (const auto& o : obs) m[o.id] = o;
  return m;
}

/// The default study (the paper's grids) with the bundled PCA synergies, computed once.
class PaperStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PaperStudyOptions o;
    o.threads = 2;
    result_ = new PaperStudyResult(
        RunPaperStudy(Hand(), PaperReferencePosture(), Hand().Synergy("pca").S, "pca", o));
    observations_ = new std::map<std::string, Observation>(ById(CheckPaperObservations(*result_)));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete observations_;
  }
  static const Observation& Obs(const std::string& id) { return observations_->at(id); }
  static PaperStudyResult* result_;
  static std::map<std::string, Observation>* observations_;
};
PaperStudyResult* PaperStudyTest::result_ = nullptr;
std::map<std::string, Observation>* PaperStudyTest::observations_ = nullptr;

TEST_F(PaperStudyTest, FiguresHaveTheExpectedRows) {
  const PaperStudyResult& r = *result_;
  EXPECT_EQ(r.fig4.size(), 6u);       // nz = 1..6
  EXPECT_EQ(r.fig5.size(), 4u * 6u);  // 3, 4, 5, 6 contacts × nz
  EXPECT_EQ(r.fig6.size(), 8u * 5u);  // (4 μ + 4 f_max) × 5 grasps
  EXPECT_EQ(r.fig7.size(), 8u);
  for (const auto& row : r.fig5) EXPECT_EQ(row.pgr.status, "optimal") << row.grasp << " nz " << row.nz;
  for (const auto& row : r.fig6) {
    EXPECT_EQ(row.pgr.status, "optimal");
    EXPECT_EQ(row.q_f.status, row.contacts == 2 ? "degenerate" : "force_closure") << row.contacts;
  }
  // Fig. 7's actuation: one actuator per finger.
  Eigen::MatrixXd A(3, 6);
  A << 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1;
  EXPECT_EQ(r.actuation_fig7, A);
  // The CSVs have one line per row plus the header, and parse back.
  EXPECT_EQ(ParseCsv(Fig4Csv(r)).size(), r.fig4.size() + 1);
  EXPECT_EQ(ParseCsv(Fig5Csv(r)).size(), r.fig5.size() + 1);
  EXPECT_EQ(ParseCsv(Fig6Csv(r)).size(), r.fig6.size() + 1);
  EXPECT_EQ(ParseCsv(Fig7Csv(r)).size(), r.fig7.size() + 1);
  const nlohmann::json j = nlohmann::json::parse(PaperStudyJson(r, CheckPaperObservations(r)));
  EXPECT_EQ(j.at("format"), "graspq.study.paper");
  EXPECT_EQ(j.at("observations").size(), observations_->size());
  EXPECT_EQ(j.at("conventions").at("pcr_method"), "bicchi_cost");
}

// ---- The paper's observations that graspq reproduces -------------------------------------------------

TEST_F(PaperStudyTest, ZeroWithTwoContacts) {
  EXPECT_TRUE(Obs("zero_with_two_contacts").holds) << Obs("zero_with_two_contacts").numbers_json;
  for (const auto& row : result_->fig6) {
    if (row.contacts == 2) {
      EXPECT_EQ(row.pgr.value, 0.0);
      EXPECT_EQ(row.q_f.value, 0.0);
    }
  }
}

TEST_F(PaperStudyTest, QualityNonDecreasingInContactsFullyActuated) {
  EXPECT_TRUE(Obs("nondecreasing_in_contacts_fig6").holds) << Obs("nondecreasing_in_contacts_fig6").numbers_json;
}

TEST_F(PaperStudyTest, QualityHigherWithFrictionAndForceBound) {
  EXPECT_TRUE(Obs("nondecreasing_in_friction").holds) << Obs("nondecreasing_in_friction").numbers_json;
  EXPECT_TRUE(Obs("nondecreasing_in_max_force").holds) << Obs("nondecreasing_in_max_force").numbers_json;
  // Q_F scales linearly with f_max (same grasp, same μ).
  std::map<double, double> q5;
  for (const auto& row : result_->fig6) {
    if (row.sweep == "max_force" && row.contacts == 5) q5[row.max_force] = row.q_f.value;
  }
  EXPECT_NEAR(q5.at(40.0) / q5.at(10.0), 4.0, 1e-6);
}

TEST_F(PaperStudyTest, PgrAtLeastPcrAndPositiveWherePcrIsZero) {
  EXPECT_TRUE(Obs("pgr_ge_pcr").holds) << Obs("pgr_ge_pcr").numbers_json;
  EXPECT_TRUE(Obs("pgr_positive_where_pcr_zero").holds) << Obs("pgr_positive_where_pcr_zero").numbers_json;
  EXPECT_EQ(result_->fig4.front().pcr.status, "no_feasible_force");
}

TEST_F(PaperStudyTest, NonDecreasingInSynergies) {
  EXPECT_TRUE(Obs("nondecreasing_in_synergies").holds) << Obs("nondecreasing_in_synergies").numbers_json;
}

TEST_F(PaperStudyTest, UnderactuatedSlightlyLowerWithTheSameTrend) {
  EXPECT_TRUE(Obs("underactuated_lower").holds) << Obs("underactuated_lower").numbers_json;
  EXPECT_TRUE(Obs("underactuated_same_trend").holds) << Obs("underactuated_same_trend").numbers_json;
  EXPECT_TRUE(Obs("underactuated_slightly_lower").holds) << Obs("underactuated_slightly_lower").numbers_json;
}

// ---- Where graspq disagrees with the paper (docs/paper-study.md explains why) ------------------------

TEST_F(PaperStudyTest, NestedPrecisionGraspsAreMonotoneButThePowerGraspIsNotAbovePrecision5AtLowNz) {
  // precision3 ⊂ precision4 ⊂ precision5 (same fingertips plus one): PGR is non-decreasing along them at
  // every nz. The power grasp is a different contact set; with one synergy its PGR is below precision5's.
  std::map<std::pair<std::string, int>, double> pgr;
  for (const auto& row : result_->fig5) pgr[{row.grasp, row.nz}] = row.pgr.value;
  for (int nz = 1; nz <= 6; ++nz) {
    EXPECT_LE(pgr.at({"precision3", nz}), pgr.at({"precision4", nz}) * (1 + 1e-6)) << nz;
    EXPECT_LE(pgr.at({"precision4", nz}), pgr.at({"precision5", nz}) * (1 + 1e-6)) << nz;
  }
  EXPECT_LT(pgr.at({"power6", 1}), pgr.at({"precision5", 1}));
  EXPECT_FALSE(Obs("nondecreasing_in_contacts_fig5").holds);
}

TEST_F(PaperStudyTest, FourToFiveContactsIsNotALittleChangeAndPowerGraspIsNotMuchHigher) {
  EXPECT_FALSE(Obs("little_change_4_to_5").holds);
  EXPECT_FALSE(Obs("power_grasp_much_higher").holds);
  const nlohmann::json little = nlohmann::json::parse(Obs("little_change_4_to_5").numbers_json);
  EXPECT_GT(little.at("worst_relative_change").get<double>(), kLittleChange);
  const nlohmann::json much = nlohmann::json::parse(Obs("power_grasp_much_higher").numbers_json);
  EXPECT_LT(much.at("smallest_ratio").get<double>(), kMuchHigher);
  EXPECT_GT(much.at("smallest_ratio").get<double>(), 0.5);  // the power grasp is not far below either
}

// ---- The checker detects violations ------------------------------------------------------------------

TEST(PaperObservationsTest, CheckerDetectsViolations) {
  PaperStudyResult r;
  r.fig4 = {{1, Rv(0.0, "no_feasible_force"), Rv(5.0, "optimal")},
            {2, Rv(3.0, "optimal"), Rv(2.0, "optimal")},
            {3, Rv(1.0, "optimal"), Rv(6.0, "optimal")}};
  auto fig6 = [](int nc, double pgr, double qf, double mu) {
    Fig6Row row;
    row.sweep = "friction";
    row.friction = mu;
    row.max_force = 30;
    row.contacts = nc;
    row.grasp = "g" + std::to_string(nc);
    row.pgr.value = pgr;
    row.q_f.value = qf;
    return row;
  };
  // μ = 0.5: monotone in nc; μ = 1: drops from 4 to 5 contacts and is not zero at 2 contacts.
  for (int nc = 2; nc <= 6; ++nc) r.fig6.push_back(fig6(nc, nc == 2 ? 0 : nc, nc == 2 ? 0 : nc, 0.5));
  const double pgr1[] = {1, 3, 5, 4, 9}, qf1[] = {0, 3, 5, 5.1, 9};
  for (int nc = 2; nc <= 6; ++nc) r.fig6.push_back(fig6(nc, pgr1[nc - 2], qf1[nc - 2], 1.0));
  Fig7Row a, b;
  a.sweep = b.sweep = "friction";
  a.friction = 0.5;
  b.friction = 1.0;
  a.pgr_full.value = 2, a.pgr_synergies.value = 2.5;  // underactuated above fully actuated
  b.pgr_full.value = 4, b.pgr_synergies.value = 1.0;  // and going down while full goes up
  a.q_f.value = 10, a.q_u.value = 9;
  b.q_f.value = 20, b.q_u.value = 5;  // ratio 0.25 < 0.5
  r.fig7 = {a, b};
  const auto obs = ById(CheckPaperObservations(r));
  EXPECT_FALSE(obs.at("pgr_ge_pcr").holds);                    // nz = 2: 2 < 3
  EXPECT_TRUE(obs.at("pgr_positive_where_pcr_zero").holds);    // nz = 1: 0 and 5
  EXPECT_FALSE(obs.at("nondecreasing_in_synergies").holds);    // PCR 3 → 1
  EXPECT_FALSE(obs.at("nondecreasing_in_contacts_fig6").holds);
  EXPECT_FALSE(obs.at("zero_with_two_contacts").holds);
  EXPECT_FALSE(obs.at("nondecreasing_in_friction").holds);    // nc = 5: 5 → 4; fig7 PGR synergies 2.5 → 1
  EXPECT_FALSE(obs.at("underactuated_lower").holds);
  EXPECT_FALSE(obs.at("underactuated_same_trend").holds);
  EXPECT_FALSE(obs.at("underactuated_slightly_lower").holds);
  EXPECT_FALSE(obs.at("power_grasp_much_higher").holds);  // 9/5 = 1.8 ok for μ=1 but 6/5 for μ = 0.5
}

TEST(PaperObservationsTest, CheckerAcceptsDataThatFollowsThePaper) {
  PaperStudyResult r;
  r.fig4 = {{1, Rv(0.0, "no_feasible_force"), Rv(5.0, "optimal")}, {2, Rv(3.0, "optimal"), Rv(6.0, "optimal")}};
  for (double mu : {0.5, 1.0}) {
    for (int nc = 2; nc <= 6; ++nc) {
      Fig6Row row;
      row.sweep = "friction";
      row.friction = mu;
      row.max_force = 30;
      row.contacts = nc;
      const double v[] = {0, 2, 4, 4.2, 9};
      row.pgr.value = mu * v[nc - 2];
      row.q_f.value = mu * v[nc - 2];
      r.fig6.push_back(row);
    }
  }
  for (int nz = 1; nz <= 2; ++nz) {
    int nc = 3;
    for (const double v : {2.0, 4.0, 4.1, 9.0}) {
      r.fig5.push_back({"g" + std::to_string(nc), nc, nz, Rv(v * nz, "optimal")});
      ++nc;
    }
  }
  Fig7Row a, b;
  a.sweep = b.sweep = "friction";
  a.friction = 0.5, b.friction = 1.0;
  a.pgr_full.value = 2, a.pgr_synergies.value = 1.8, a.q_f.value = 10, a.q_u.value = 8;
  b.pgr_full.value = 4, b.pgr_synergies.value = 3.5, b.q_f.value = 20, b.q_u.value = 15;
  r.fig7 = {a, b};
  for (const auto& o : CheckPaperObservations(r)) {
    if (o.id == "nondecreasing_in_max_force") continue;  // no f_max sweep in this data: vacuous
    EXPECT_TRUE(o.holds) << o.id << ": " << o.numbers_json;
  }
}

// ---- Cross-check of the whole pipeline against SynGrasp -----------------------------------------------

TEST(PaperStudyReferenceTest, ReproducesSynGraspPcrWithSantelloSynergies) {
  // precision5_ftip: 5 fingertips at q_m, Santello S_full, μ = 0.8, f_min = 1, f_max = 30, k = 0.001,
  // Ks = I N/mm, Kq = I N·mm/rad. The reference PCR (SynGrasp's SG_PCR, fminsearch) is 0 (≈1e-12) for
  // nz ≤ 6 and 8.547, 9.008, 28.81 for nz = 7, 8, 9.
  std::ifstream in(GoldenPath("precision5_ftip"));
  const nlohmann::json g = nlohmann::json::parse(in);
  const std::vector<double> ref = g.at("PCR_nz_1_to_15").get<std::vector<double>>();
  const Eigen::MatrixXd S = LoadStudySynergyMatrix(GoldenPath("precision5_ftip"), 20);
  ASSERT_EQ(S.cols(), 15);
  VirtualObjectGrasp geo =
      BuildVirtualObjectGrasp(Hand(), PaperReferencePosture(), PaperGrasps()[3].contacts);
  for (auto& c : geo.contacts) {
    c.friction = 0.8;
    c.max_force = 30;
  }
  quality::RobustnessModel m;
  m.contacts = geo.contacts;
  m.reference_point = geo.center;
  m.torque_scale = geo.max_contact_distance;
  m.hand_jacobian = geo.hand_jacobian;
  m.joint_stiffness = 1e-3 * Eigen::MatrixXd::Identity(20, 20);
  m.contact_stiffness = quality::ContactStiffness::Uniform(1000, 1000);
  m.synergies = S;
  m.min_force = 1;
  for (int nz = 1; nz <= 9; ++nz) {
    m.activated_synergies = nz;
    const quality::PcrResult r = quality::ComputePcr(m, DefaultStudyPcrOptions());
    if (ref[static_cast<size_t>(nz - 1)] < 1e-9) {
      EXPECT_EQ(r.value, 0.0) << nz;
    } else {
      // fminsearch stopped at TolX = TolFun = 1e-3: agree to 1e-4 relative.
      EXPECT_NEAR(r.value, ref[static_cast<size_t>(nz - 1)], 1e-4 * ref[static_cast<size_t>(nz - 1)]) << nz;
    }
  }
}

// ---- The paper's own set-up (--reference syngrasp) -------------------------------------------------------

// The bundled Santello matrix is the toolbox's (S_full of the reference data, written by SynGrasp).
TEST(PaperStudySyngraspTest, BundledSantelloMatrixIsTheToolboxs) {
  const Eigen::MatrixXd bundled =
      LoadStudySynergyMatrix(std::string(GRASPQ_DATA_DIR) + "/synergies/santello_syngrasp.txt", 20);
  const Eigen::MatrixXd golden = LoadStudySynergyMatrix(GoldenPath("precision5_ftip"), 20);
  ASSERT_EQ(bundled.cols(), 15);
  EXPECT_LE((bundled - golden).cwiseAbs().maxCoeff(), 1e-15);
}

// The authors' script: a = 0.5·ones(1,15), cases '3'-'6'.
TEST(PaperStudySyngraspTest, SetUpIsTheScripts) {
  const PaperStudyOptions o = SyngraspReferenceOptions();
  EXPECT_EQ(o.setup, "syngrasp");
  EXPECT_EQ(o.pgr_method, quality::PgrMethod::kSyngrasp);
  EXPECT_EQ(o.pcr.method, quality::PcrMethod::kBicchiCost);
  EXPECT_DOUBLE_EQ(o.precision_alpha, 0.5);
  EXPECT_DOUBLE_EQ(o.friction, 0.8);
  EXPECT_DOUBLE_EQ(o.min_force, 1.0);
  EXPECT_DOUBLE_EQ(o.max_force, 30.0);
  ASSERT_EQ(o.power_contacts.size(), 6u);
  const char* fingers[] = {"thumb", "index", "middle"};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(o.power_contacts[static_cast<size_t>(k)].finger, fingers[k % 3]);
    EXPECT_EQ(o.power_contacts[static_cast<size_t>(k)].link, k < 3 ? 3 : 4);
    EXPECT_DOUBLE_EQ(o.power_contacts[static_cast<size_t>(k)].alpha, 0.5);
  }
  for (const auto& g : PaperGrasps(o.fingers, o.distal_link, o.precision_alpha)) {
    if (g.name == "power6") continue;
    for (const auto& c : g.contacts) EXPECT_DOUBLE_EQ(c.alpha, 0.5);
  }
}

// The whole pipeline under the toolbox's set-up reproduces PGR_bruteforce where the reference data has the
// grasps: the fingertip cases (α = 1; the reference data has no α = 0.5 case): Fig. 4's PGR of precision5 and
// Fig. 5's of precision3 for nz = 1..6, and Fig. 4's PCR (the toolbox's all-sticking value, ~1e-12 = zero).
TEST(PaperStudySyngraspTest, FigureFourAndFiveAreTheToolboxsNumbersForTheFingertipGrasps) {
#ifdef GRASPQ_TEST_SANITIZED
  const int nz_max = 3;  // ~10x slower under the sanitizers: the power grasp's 729 combinations per nz
#else
  const int nz_max = 6;
#endif
  PaperStudyOptions o = SyngraspReferenceOptions();
  o.max_synergies = nz_max;
  o.precision_alpha = 1.0;
  o.friction_grid = {0.8};
  o.max_force_grid = {30};
  o.fig7_synergies = 1;
  o.threads = 2;
  o.statics_force_limits = true;
  const Eigen::MatrixXd S = LoadStudySynergyMatrix(GoldenPath("precision5_ftip"), 20);
  const PaperStudyResult r = RunPaperStudy(Hand(), PaperReferencePosture(), S, "santello", o);
  std::ifstream in5(GoldenPath("precision5_ftip")), in3(GoldenPath("precision3_ftip"));
  const nlohmann::json g5 = nlohmann::json::parse(in5), g3 = nlohmann::json::parse(in3);
  ASSERT_EQ(r.fig4.size(), static_cast<size_t>(nz_max));
  for (int nz = 1; nz <= nz_max; ++nz) {
    const double pgr5 = g5["PGR_bruteforce"]["PGR"][nz - 1].get<double>();
    const RobustnessValue& v = r.fig4[static_cast<size_t>(nz - 1)].pgr;
    EXPECT_NEAR(v.value, pgr5, 2e-3 * pgr5) << nz;
    EXPECT_GE(v.value, pgr5 * (1 - 1e-12)) << nz;
    EXPECT_LT(r.fig4[static_cast<size_t>(nz - 1)].pcr.value, 1e-9) << nz;  // SynGrasp: ~1e-12 (infeasible)
    EXPECT_EQ(r.fig4[static_cast<size_t>(nz - 1)].pcr.status, "no_feasible_force") << nz;
    const double pgr3 = g3["PGR_bruteforce"]["PGR"][nz - 1].get<double>();
    for (const auto& row : r.fig5) {
      if (row.grasp == "precision3" && row.nz == nz) {
        EXPECT_NEAR(row.pgr.value, pgr3, 2e-3 * pgr3) << nz;
        EXPECT_GE(row.pgr.value, pgr3 * (1 - 1e-12)) << nz;
      }
    }
  }
  // The statics column is computed (the URDF torque limits bound every contact force).
  for (const auto& row : r.fig6) {
    EXPECT_NE(row.q_f_statics.status, "not_computed") << row.grasp;
    if (row.contacts >= 3) {
      EXPECT_GT(row.q_f_statics.value, 0.0) << row.grasp;
    }
  }
  EXPECT_EQ(r.fig7.front().q_f_statics.status, "force_closure");
  // Side by side with graspq's set-up: every observation and every figure row carries both.
  PaperStudyOptions g;
  g.friction_grid = {0.8};
  g.max_force_grid = {30};
  g.max_synergies = 2;
  g.fig7_synergies = 1;
  g.threads = 2;
  const PaperStudyResult rg = RunPaperStudy(Hand(), PaperReferencePosture(), S, "santello", g);
  const nlohmann::json j = nlohmann::json::parse(
      PaperStudyComparisonJson({{&r, CheckPaperObservations(r)}, {&rg, CheckPaperObservations(rg)}}));
  EXPECT_EQ(j["setups"], nlohmann::json({"syngrasp", "graspq"}));
  ASSERT_FALSE(j["observations"].empty());
  for (const auto& ob : j["observations"]) {
    EXPECT_TRUE(ob.contains("syngrasp") && ob.contains("graspq")) << ob["id"];
  }
  ASSERT_EQ(j["figures"]["fig4"].size(), static_cast<size_t>(nz_max));
  EXPECT_TRUE(j["figures"]["fig4"][1]["graspq"].is_object());
  EXPECT_TRUE(j["figures"]["fig4"][2]["graspq"].is_null());  // graspq's run stopped at nz = 2
  EXPECT_EQ(j["figures"]["fig4"][0]["syngrasp"]["pgr"]["value"].get<double>(), r.fig4[0].pgr.value);
  EXPECT_EQ(j["per_setup"]["syngrasp"]["conventions"]["pgr_method"], "syngrasp");
  EXPECT_EQ(j["per_setup"]["graspq"]["conventions"]["pgr_method"], "graspq");
  const std::string csv = Fig4Csv(r) + Fig4Csv(rg, false);
  EXPECT_EQ(ParseCsv(csv).size(), 1u + static_cast<size_t>(nz_max) + 2u);
  EXPECT_EQ(csv.rfind("setup,nz,", 0), 0u);
}

TEST(PaperStudyOptionsTest, ResultsDoNotDependOnThreadsAndBadOptionsThrow) {
  PaperStudyOptions o;
  o.friction_grid = {0.8};
  o.max_force_grid = {30};
  o.max_synergies = 1;
  o.fig7_synergies = 1;
  const Eigen::MatrixXd S = Hand().Synergy("pca").S;
  o.threads = 1;
  const PaperStudyResult a = RunPaperStudy(Hand(), PaperReferencePosture(), S, "pca", o);
  o.threads = 2;
  const PaperStudyResult b = RunPaperStudy(Hand(), PaperReferencePosture(), S, "pca", o);
  EXPECT_EQ(Fig4Csv(a), Fig4Csv(b));
  EXPECT_EQ(Fig5Csv(a), Fig5Csv(b));
  EXPECT_EQ(Fig6Csv(a), Fig6Csv(b));
  EXPECT_EQ(Fig7Csv(a), Fig7Csv(b));

  PaperStudyOptions bad;
  bad.max_force = 0.5;  // below f_min = 1
  EXPECT_THROW(bad.Validate(), InputError);
  bad = PaperStudyOptions();
  bad.friction_grid = {};
  EXPECT_THROW(bad.Validate(), InputError);
  bad = PaperStudyOptions();
  bad.power_contacts = {{"thumb", 4, 1.0}};
  EXPECT_THROW(bad.Validate(), InputError);
  EXPECT_THROW(RunPaperStudy(Hand(), Eigen::VectorXd::Zero(3), S, "pca", PaperStudyOptions()), InputError);
  EXPECT_THROW(RunPaperStudy(Hand(), PaperReferencePosture(), Eigen::MatrixXd::Zero(5, 2), "x", PaperStudyOptions()),
               InputError);
}

TEST(PaperStudyOptionsTest, AFailingComputationIsRecordedAndTheStudyGoesOn) {
  PaperStudyOptions o;
  o.friction_grid = {0.8};
  o.max_force_grid = {30};
  o.max_synergies = 1;
  o.fig7_synergies = 1;
  o.threads = 2;
  o.before_job = [](const std::string& job, const quality::Grasp&) {
    if (job.rfind("PGR precision3 ", 0) == 0) throw InternalError("injected failure: " + job);
  };
  const PaperStudyResult r = RunPaperStudy(Hand(), PaperReferencePosture(), Hand().Synergy("pca").S, "pca", o);
  ASSERT_FALSE(r.failures.empty());
  for (const auto& f : r.failures) {
    EXPECT_EQ(f.job.rfind("PGR precision3 ", 0), 0u) << f.job;
    EXPECT_EQ(f.message, "injected failure: " + f.job);
    EXPECT_EQ(f.grasp.contacts.size(), 3u);
    ASSERT_TRUE(f.robustness.has_value());
    EXPECT_EQ(f.robustness->hand_jacobian.rows(), 9);
  }
  bool saw_failed = false, saw_ok = false;
  for (const auto& row : r.fig6) {
    if (row.grasp == "precision3") {
      saw_failed = true;
      EXPECT_TRUE(std::isnan(row.pgr.value));
      EXPECT_EQ(row.pgr.status, "numerical_failure");
      EXPECT_NE(row.q_f.status, "numerical_failure");  // the other measures of the grasp are computed
    } else {
      saw_ok = saw_ok || (row.pgr.status != "numerical_failure" && !std::isnan(row.pgr.value));
    }
  }
  EXPECT_TRUE(saw_failed);
  EXPECT_TRUE(saw_ok);
}

TEST(PaperStudyOptionsTest, SynergyFilesInEveryAcceptedFormat) {
  const std::string dir = ::testing::TempDir();
  const Eigen::MatrixXd golden = LoadStudySynergyMatrix(GoldenPath("precision5_ftip"), 20);
  {
    std::ofstream f(dir + "/s.txt");
    f << "# a comment\n\n";
    for (int i = 0; i < 20; ++i) f << golden(i, 0) << ", " << golden(i, 1) << "\t" << golden(i, 2) << "\n";
  }
  const Eigen::MatrixXd t = LoadStudySynergyMatrix(dir + "/s.txt", 20);
  ASSERT_EQ(t.cols(), 3);
  EXPECT_LE((t - golden.leftCols(3)).cwiseAbs().maxCoeff(), 1e-5);
  {
    std::ofstream f(dir + "/s.yaml");
    f << "S:\n";
    for (int i = 0; i < 20; ++i) f << "  - [" << i << ", 1]\n";
  }
  EXPECT_EQ(LoadStudySynergyMatrix(dir + "/s.yaml", 20, "S")(7, 0), 7.0);
  {
    std::ofstream f(dir + "/ragged.txt");
    f << "1 2\n3\n";
  }
  try {
    LoadStudySynergyMatrix(dir + "/ragged.txt", 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2 has 1 numbers, the first row has 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadStudySynergyMatrix(dir + "/s.txt", 19), InputError);
  EXPECT_THROW(LoadStudySynergyMatrix(dir + "/missing.txt", 20), InputError);
}

}  // namespace
}  // namespace graspq::experiments
