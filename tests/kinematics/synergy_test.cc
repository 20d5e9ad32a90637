#include "graspq/kinematics/synergy.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::LoadBundled;

// The stored PCA basis of the anthropomorphic hand is the PCA of its stored posture set.
TEST(Synergy, StoredPcaReproducesThePostureSet) {
  const HandModel model = LoadBundled("anthropomorphic20");
  ASSERT_GE(model.postures.size(), 20u);
  for (const Posture& p : model.postures) {
    EXPECT_NE(p.taxonomy.find("Feix"), std::string::npos) << p.name;
    EXPECT_TRUE(WithinLimits(model, p.q)) << p.name;
  }
  const Eigen::MatrixXd P = PostureMatrix(model);
  const SynergyBasis& stored = model.Synergy("pca");
  const SynergyBasis pca = ComputePcaSynergies(P, static_cast<int>(stored.S.cols()));
  EXPECT_LT((stored.q0 - P.rowwise().mean()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((stored.q0 - pca.q0).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(stored.explained_variance.size(), stored.S.cols());
  EXPECT_LT((stored.explained_variance - pca.explained_variance).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(stored.total_variance, pca.total_variance, 1e-12);
  // Total variance = trace of the sample covariance.
  const Eigen::MatrixXd D = P.colwise() - P.rowwise().mean();
  EXPECT_NEAR(pca.total_variance, (D * D.transpose()).trace() / (P.cols() - 1), 1e-12);
  // Orthonormal columns; directions equal up to sign where the eigenvalues are well separated.
  EXPECT_LT((stored.S.transpose() * stored.S - Eigen::MatrixXd::Identity(stored.S.cols(), stored.S.cols()))
                .cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::VectorXd& ev = pca.explained_variance;
  for (Eigen::Index i = 0; i < stored.S.cols(); ++i) {
    double gap = std::numeric_limits<double>::infinity();
    if (i > 0) gap = std::min(gap, ev[i - 1] - ev[i]);
    if (i + 1 < ev.size()) gap = std::min(gap, ev[i] - ev[i + 1]);
    if (gap < 1e-6) continue;
    EXPECT_NEAR(std::abs(stored.S.col(i).dot(pca.S.col(i))), 1.0, 1e-8) << "column " << i;
  }
  const Eigen::VectorXd ratio = ExplainedVarianceRatio(stored);
  EXPECT_GT(ratio[0], ratio[1]);
  EXPECT_LE(ratio.sum(), 1.0 + 1e-12);
  EXPECT_GT(ratio.head(3).sum(), 0.5);
}

TEST(Synergy, PcaOfAnalyticCase) {
  // Points along a line q = c + t d: one direction, variance = var(t) |d|².
  Eigen::MatrixXd P(3, 4);
  const Eigen::Vector3d c(0.1, 0.2, 0.3), d(1.0, -2.0, 2.0);
  const double t[4] = {-1.5, -0.5, 0.5, 1.5};
  for (int i = 0; i < 4; ++i) P.col(i) = c + t[i] * d;
  const SynergyBasis b = ComputePcaSynergies(P);
  EXPECT_LT((b.q0 - c).norm(), 1e-15);
  EXPECT_EQ(b.S.cols(), 3);
  // Sample variance of t = (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3; |d|² = 9.
  EXPECT_NEAR(b.explained_variance[0], 15.0, 1e-12);
  EXPECT_NEAR(b.explained_variance[1], 0.0, 1e-12);
  // Sign rule: largest-magnitude entry positive (d/|d| = [1/3, -2/3, 2/3]: first max is -2/3 → flip).
  EXPECT_LT((b.S.col(0) - Eigen::Vector3d(-1.0, 2.0, -2.0) / 3.0).norm(), 1e-12) << b.S.col(0);
  EXPECT_NEAR(ExplainedVarianceRatio(b)[0], 1.0, 1e-12);
  EXPECT_THROW(ComputePcaSynergies(Eigen::MatrixXd::Zero(3, 1)), InputError);
  EXPECT_THROW(ComputePcaSynergies(P, 4), InputError);
}

TEST(Synergy, PostureFromActivations) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const SynergyBasis& b = model.Synergy("pca");
  Eigen::VectorXd z(2);
  z << 0.3, -0.2;
  const Eigen::VectorXd q = SynergyPosture(b, z);
  EXPECT_LT((q - (b.q0 + b.S.col(0) * 0.3 - b.S.col(1) * 0.2)).norm(), 1e-15);
  EXPECT_EQ(SynergyMatrix(model, "pca", 4), b.S.leftCols(4));
  EXPECT_THROW(SynergyMatrix(model, "pca", 0), InputError);
  EXPECT_THROW(SynergyMatrix(model, "pca", 16), InputError);
  try {
    SynergyMatrix(model, "santello", 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("available: pca"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SynergyPosture(b, Eigen::VectorXd::Zero(40)), InputError);
}

// The 20 × 15 Santello matrix of the reference data loads and applies as q = qm + S z.
TEST(Synergy, LoadsSantelloMatrixFromReferenceData) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const std::string path = std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/precision5_ftip.json";
  const Eigen::MatrixXd S = LoadMatrixFile(path, "S_full");
  ASSERT_EQ(S.rows(), 20);
  ASSERT_EQ(S.cols(), 15);
  EXPECT_EQ(S.row(8).cwiseAbs().maxCoeff(), 0.0);  // row 9: middle-finger abduction
  const Eigen::MatrixXd q = LoadMatrixFile(path, "q");
  ASSERT_EQ(q.cols(), 1);
  const SynergyBasis b = LoadSynergyFile(model, path, "S_full", q.col(0), "santello");
  EXPECT_EQ(b.S, S);
  EXPECT_EQ(SynergyPosture(b, Eigen::VectorXd::Zero(3)), q.col(0));
  // The per_nz block of the reference holds S_full(:, 1:nz).
  const Eigen::MatrixXd S2 = LoadMatrixFile(path, "per_nz.1.S");
  EXPECT_EQ(S2, S.leftCols(2));
}

TEST(Synergy, MatrixFileErrorsNameFileAndField) {
  const auto dir = testing::FreshDir("matrix");
  const std::string bad = testing::WriteFile(dir / "m.json", R"({"M": [[1, 2], [3]], "N": [[1, null]]})");
  try {
    LoadMatrixFile(bad, "M");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ragged"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadMatrixFile(bad, "N"), InputError);
  try {
    LoadMatrixFile(bad, "missing.key");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no field 'missing'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadMatrixFile((dir / "nope.yaml").string()), InputError);
  const std::string yaml = testing::WriteFile(dir / "m.yaml", "S:\n  - [1, 2]\n  - [3, 4]\n");
  Eigen::MatrixXd expected(2, 2);
  expected << 1, 2, 3, 4;
  EXPECT_EQ(LoadMatrixFile(yaml, "S"), expected);
  const HandModel model = LoadBundled("parallel_jaw");
  EXPECT_THROW(LoadSynergyFile(model, yaml, "S", Eigen::VectorXd::Zero(1)), InputError);
}

// A PCA basis written with SynergyBasisYaml into a sidecar loads back identically.
TEST(Synergy, YamlRoundTripThroughTheSidecar) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const SynergyBasis pca = ComputePcaSynergies(PostureMatrix(model), 5, "mine");
  const auto dir = testing::FreshDir("roundtrip");
  const std::string urdf = testing::WriteFile(dir / "hand.urdf", testing::ReadFile(testing::HandPath("anthropomorphic20")));
  std::string sidecar = testing::ReadFile(model.sidecar_path);
  const size_t at = sidecar.find("postures:");
  ASSERT_NE(at, std::string::npos);
  sidecar.insert(at, SynergyBasisYaml(model, pca));
  testing::WriteFile(dir / "hand.actuation.yaml", sidecar);
  const HandModel loaded = LoadHand(urdf);
  const SynergyBasis& b = loaded.Synergy("mine");
  EXPECT_EQ(b.S, pca.S);
  EXPECT_EQ(b.q0, pca.q0);
  EXPECT_EQ(b.explained_variance, pca.explained_variance);
  EXPECT_EQ(b.total_variance, pca.total_variance);
  EXPECT_EQ(b.source, pca.source);
}

}  // namespace
}  // namespace graspq::kinematics
