#pragma once
/// \file
/// The simulated study of the paper (Pozzi, Malvezzi, Prattichizzo, "Grasp quality evaluation in
/// underactuated robotic hands", Sec. IV-C and V; PCR/PGR from RA-L 2(1):329–336, 2017) on a 20-DOF
/// anthropomorphic hand at its reference posture q_m, with contacts on a virtual object
/// (link_contacts.h). docs/paper-study.md describes the set-up, the figures and the checks.
///
/// Grasps (PaperGrasps): precision grasps with 2 (thumb, index), 3 (+ middle), 4 (+ ring) and
/// 5 (+ little) fingertip contacts, and a 6-contact power grasp with two contacts on each of thumb,
/// index and middle (middle-phalanx pad at α = 0.5 of link 3, fingertip at α = 1 of link 4), in the
/// order thumb, thumb, index, index, middle, middle. Figure 6's "number of contacts" axis is
/// 2, 3, 4, 5 = the precision grasps and 6 = the power grasp.
///
/// Figures:
///  - Fig. 4: PCR and PGR vs the number nz of activated synergies, 5-contact precision grasp.
///  - Fig. 5: PGR vs nz for the 3-, 4-, 5- and 6-contact grasps.
///  - Fig. 6: PGR and Q_F vs the number of contacts for each μ of friction_grid (f_max = max_force)
///    and each f_max of max_force_grid (μ = friction), fully actuated (S = I).
///  - Fig. 7: power grasp; PGR fully actuated and with the first `fig7_synergies` synergies; Q_F and
///    Q_U with A = [[1 1 0 0 0 0], [0 0 1 1 0 0], [0 0 0 0 1 1]] (one actuator per finger), vs μ and
///    vs f_max.
/// Every contact has the same μ, f_min and f_max. External wrench w = 0 (as in the paper and SynGrasp).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/experiments/link_contacts.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/pgr_method.h"
#include "graspq/quality/robustness.h"

namespace graspq::experiments {

/// The reference posture q_m of the paper's simulations (20 values [rad], joint order thumb q1..q4, index,
/// middle, ring, little): the mean posture of Santello's grasp data mapped onto SynGrasp's paradigmatic
/// hand (SynGrasp utils/qm.mat; /work/shared/docs/paradigmatic-hand.md; the `q` of the SynGrasp reference
/// data). An input of the study, not a result.
Eigen::VectorXd PaperReferencePosture();

/// Loads a synergy matrix (nq × n) for the study from `path`:
///  - .json / .yaml / .yml: the field `S_full` if the top level is a mapping that has it (the SynGrasp
///    reference data), else the field `key` if given, else the top-level value (a list of rows);
///  - any other extension: plain text, one matrix row per line, numbers separated by spaces, tabs or
///    commas; blank lines and lines starting with '#' are skipped.
/// Throws InputError naming the file (and line / field) if it is unreadable, ragged, has non-numbers, or
/// has not `nq` rows.
Eigen::MatrixXd LoadStudySynergyMatrix(const std::string& path, int nq, const std::string& key = "");

/// One grasp of the study: a name and its contacts along the links.
struct StudyGraspSpec {
  std::string name;  ///< "precision2" … "precision5", "power6".
  std::vector<LinkFractionContact> contacts;  ///< In grasp order.
};

/// The five grasps of the study in the order precision2, precision3, precision4, precision5, power6,
/// for the fingers named `fingers` (thumb, index, middle, ring, little) whose distal link is number
/// `distal_link` (4 for the anthropomorphic hand). Throws InputError if fingers has not 5 names.
/// `precision_alpha` is α of the precision grasps' contacts on the distal link (1 = fingertip).
std::vector<StudyGraspSpec> PaperGrasps(const std::vector<std::string>& fingers = {"thumb", "index", "middle",
                                                                                    "ring", "little"},
                                        int distal_link = 4, double precision_alpha = 1.0);

/// The PCR options the study uses by default: method kBicchiCost, other fields at their defaults.
quality::PcrOptions DefaultStudyPcrOptions();

/// Options of the study. Defaults are the paper's values (μ = 0.8, f_min = 1 N, f_max = 30 N) and
/// SynGrasp's stiffness defaults converted to SI (Ks = I N/mm = 1000 N/m, Kq = I N·mm/rad = 1e-3 N·m/rad).
struct PaperStudyOptions {
  double friction = 0.8;    ///< μ of Fig. 4, 5 and of the f_max sweeps.
  double min_force = 1.0;   ///< f_min [N].
  double max_force = 30.0;  ///< f_max [N] of Fig. 4, 5 and of the μ sweeps.
  std::vector<double> friction_grid = {0.3, 0.5, 0.8, 1.0};   ///< μ values of Fig. 6 and 7.
  std::vector<double> max_force_grid = {10.0, 20.0, 30.0, 40.0};  ///< f_max values of Fig. 6 and 7 [N].
  int max_synergies = 6;    ///< nz = 1 … min(max_synergies, columns of S) in Fig. 4 and 5.
  int fig7_synergies = 3;   ///< nz of the underactuated PGR of Fig. 7.
  double contact_stiffness = 1000.0;  ///< Ks = k·I₃ per contact [N/m] (world x, y, z; isotropic).
  double joint_stiffness = 1e-3;      ///< Kq = k·I [N·m/rad].
  /// PCR method and settings (default: SynGrasp's Bicchi cost with k = 0.001 N, as the paper).
  quality::PcrOptions pcr = DefaultStudyPcrOptions();
  /// Q_F / Q_U conventions: ‖f‖ ≤ f_max (the paper's eq. (3)), linear cone with 8 edges; moments about
  /// the contact centroid divided by ρ = max_i ‖p_i − c‖ (ρ is used by the PCR/PGR as well).
  quality::ForceBound force_bound = quality::ForceBound::kMagnitude;
  quality::ConeOptions cone;
  std::vector<std::string> fingers = {"thumb", "index", "middle", "ring", "little"};  ///< Finger names.
  /// Called with each computation's description (StudyFailure::job) and grasp just before its measure
  /// runs, from worker threads (thread-safe, deterministic). For fault injection in tests: what it throws
  /// is that computation's numerical failure. Empty: not called.
  std::function<void(const std::string& job, const quality::Grasp& grasp)> before_job;
  /// Replaces the contacts of the power grasp (exactly 6; empty = PaperGrasps' default). Fig. 7's
  /// actuation matrix then has one actuator per distinct finger, in order of first appearance.
  std::vector<LinkFractionContact> power_contacts;
  int distal_link = 4;  ///< Movable-link number of the distal phalanx.
  int threads = 1;      ///< Worker threads (results do not depend on it).
  /// Name of the set-up, written in the `setup` column of the CSV files and in summary.json:
  /// "graspq" (graspq's definitions, the default) or "syngrasp" (SyngraspReferenceOptions).
  std::string setup = "graspq";
  /// α of the precision grasps' contacts on the distal link (1 = fingertip; the authors' script: 0.5).
  double precision_alpha = 1.0;
  /// PGR definition. kSyngrasp: the toolbox's BruteForcePGR (quality/pgr_syngrasp.h), and Fig. 4's PCR
  /// is the toolbox's too (its all-sticking combination: SGVcostPCR on the virtual object).
  quality::PgrMethod pgr_method = quality::PgrMethod::kGraspq;
  /// Also compute Q_F with force_limits = statics in Figs. 6 and 7 (the hand's URDF joint torque limits
  /// and actuators at q_m, no contact caps; the column q_f_statics): what the hand could really exert.
  bool statics_force_limits = false;

  /// Throws InputError naming the field: μ < 0, f_min < 0, f_max ≤ f_min, empty or non-finite grids,
  /// max_synergies < 1, fig7_synergies < 1, stiffness ≤ 0, threads < 1, power_contacts neither empty nor
  /// of size 6, precision_alpha outside (0, 1], an empty setup name, bad PCR or cone options.
  void Validate() const;
};

/// The set-up of the paper's own computations, as the authors' script ran it
/// (SynGrasp PGRscript_automatic_paper.m, cases '3'–'6', with BruteForcePGR.m): contacts at α = 0.5 of
/// the distal link for the precision grasps (a = 0.5·ones(1,15)), the power grasp's six contacts at
/// α = 0.5 of links 3 then 4 of thumb, index, middle in the script's order (thumb 3, index 3, middle 3,
/// thumb 4, index 4, middle 4); the virtual object re-made for every combination and the rest of
/// BruteForcePGR (PgrMethod::kSyngrasp, Bicchi cost with k = 0.001 N); μ = 0.8, f_min = 1 N, f_max = 30 N,
/// Ks = I N/mm, Kq = I N·mm/rad (SI: 1000 N/m, 1e-3 N·m/rad), q_m; Santello's synergies are the caller's
/// (data/synergies/santello_syngrasp.txt). setup = "syngrasp". The grids, nz range, threads and
/// statics_force_limits are taken from `base`.
PaperStudyOptions SyngraspReferenceOptions(const PaperStudyOptions& base = {});

/// A PCR or PGR value and how it was obtained.
struct RobustnessValue {
  double value = 0.0;      ///< PCR / PGR (units: docs/robustness.md; N² for the Bicchi cost, N for exact).
  std::string status;      ///< PcrStatusName / PgrStatusName.
  std::string combination; ///< PGR: best contact states, one letter per contact (S sticking, L sliding, D detached).
  long long evaluated = 0; ///< PGR: combinations whose PCR was computed.
  double seconds = 0.0;    ///< Wall time.
};

/// An ε-measure value (Q_F or Q_U) and its status.
struct EpsilonValue {
  double value = 0.0;   ///< [N] (moments divided by ρ).
  std::string status;   ///< EpsilonStatus name.
  double seconds = 0.0; ///< Wall time.
};

/// Fig. 4 row.
struct Fig4Row {
  int nz = 0;           ///< Activated synergies.
  RobustnessValue pcr;  ///< PCR of the all-sticking 5-contact grasp.
  RobustnessValue pgr;  ///< PGR of the 5-contact grasp.
};

/// Fig. 5 row.
struct Fig5Row {
  std::string grasp;     ///< StudyGraspSpec::name.
  int contacts = 0;      ///< Its number of contacts.
  int nz = 0;            ///< Activated synergies.
  RobustnessValue pgr;   ///< PGR.
};

/// Fig. 6 row (fully actuated).
struct Fig6Row {
  std::string sweep;  ///< "friction" (f_max fixed) or "max_force" (μ fixed).
  double friction = 0.0;   ///< μ.
  double max_force = 0.0;  ///< f_max [N].
  int contacts = 0;        ///< 2 … 6 (6 = the power grasp).
  std::string grasp;       ///< StudyGraspSpec::name.
  RobustnessValue pgr;     ///< PGR, fully actuated.
  EpsilonValue q_f;        ///< Q_F.
  EpsilonValue q_f_statics;  ///< Q_F with the statics force limits (status "not_computed" unless asked).
};

/// Fig. 7 row (power grasp).
struct Fig7Row {
  std::string sweep;  ///< "friction" or "max_force".
  double friction = 0.0;   ///< μ.
  double max_force = 0.0;  ///< f_max [N].
  RobustnessValue pgr_full;       ///< Fully actuated.
  RobustnessValue pgr_synergies;  ///< First fig7_synergies synergies.
  EpsilonValue q_f;
  EpsilonValue q_u;               ///< A = one actuator per finger.
  EpsilonValue q_f_statics;       ///< Q_F with the statics force limits (status "not_computed" unless asked).
};

/// One of the paper's qualitative observations, checked on the computed data.
struct Observation {
  std::string id;         ///< Stable key, e.g. "zero_with_two_contacts".
  std::string figures;    ///< Which figures it is checked on, e.g. "6".
  std::string statement;  ///< The paper's claim, and the exact test applied.
  bool holds = false;
  /// The values the test looked at (and the worst case), as JSON text (an object or an array).
  std::string numbers_json;
  /// The check's threshold: the relative tolerance of a comparison (kObservationTolerance), the zero level
  /// (1e-9), or the number given to a vague word (kLittleChange, kMuchHigher, kSlightlyLower).
  double threshold = 0.0;
};

/// A computation of the study that threw (a qhull or solver failure, an InternalError). Its value is NaN
/// with status "numerical_failure" in the figures; the study went on.
struct StudyFailure {
  std::string job;      ///< E.g. "PGR power6 mu=0.8 fmax=30 nz=3" (nz = -1: fully actuated).
  std::string message;  ///< what() of the exception.
  /// The grasp as the measure saw it (contacts with μ and f_max, c, ρ, force bound, cone; A for Q_U):
  /// with `robustness` (PCR / PGR jobs: J, S, nz, Kq, Ks, f_min) all a `graspq score` reproducer needs.
  quality::Grasp grasp;
  std::optional<quality::RobustnessModel> robustness;
};

/// Everything the study computed.
struct PaperStudyResult {
  PaperStudyOptions options;   ///< The options it ran with.
  std::string synergy_source;  ///< Where S came from (free text).
  int synergy_columns = 0;     ///< Columns of S available.
  std::vector<StudyGraspSpec> grasps;  ///< precision2 … precision5, power6.
  std::vector<VirtualObjectGrasp> grasp_geometry;  ///< Same order as grasps.
  Eigen::MatrixXd actuation_fig7;  ///< The n_a × 6 A of Fig. 7 (one actuator per finger of the power grasp).
  std::vector<Fig4Row> fig4;  ///< nz = 1 … nz_max.
  std::vector<Fig5Row> fig5;  ///< Grasp-major (precision3, precision4, precision5, power6), then nz.
  std::vector<Fig6Row> fig6;  ///< The μ sweep, then the f_max sweep; grasps 2 … 6 contacts per point.
  std::vector<Fig7Row> fig7;  ///< The μ sweep, then the f_max sweep.
  std::vector<StudyFailure> failures;  ///< Computations that threw, in job order (deterministic).
  double seconds = 0.0;       ///< Wall time.
};

/// Runs the study for `hand` at posture `posture` (q_m, nq) with synergy matrix `synergies` (nq × n,
/// columns by importance; the activation around q_m only enters through J·S). Throws InputError on
/// invalid options, sizes, or a hand without the fingers/links of the grasps.
PaperStudyResult RunPaperStudy(const kinematics::HandModel& hand, const Eigen::VectorXd& posture,
                               const Eigen::MatrixXd& synergies, const std::string& synergy_source,
                               const PaperStudyOptions& options = {});

/// Relative tolerance of the comparisons in CheckPaperObservations: a ≥ b holds if
/// a ≥ b − kObservationTolerance·max(|a|, |b|) (the PCR optimisers stop at ~1e-9 relative).
inline constexpr double kObservationTolerance = 1e-6;
/// "Little change" from 4 to 5 contacts: |v5 − v4| ≤ kLittleChange·max(v4, v5).
inline constexpr double kLittleChange = 0.10;
/// "Much higher" for the power grasp: v6 ≥ kMuchHigher·v5.
inline constexpr double kMuchHigher = 1.5;
/// "Slightly lower" with underactuation: Q_U ≥ kSlightlyLower·Q_F and PGR_U ≥ kSlightlyLower·PGR_F.
inline constexpr double kSlightlyLower = 0.5;

/// The paper's observations checked on `result` (docs/paper-study.md lists them), from a table with one
/// row per observation (id, figures, statement, threshold, check function; paper_study.cc): quality
/// non-decreasing in the number of contacts (Fig. 5, 6), zero with two contacts, little change from
/// 4 to 5 contacts, much higher for the power grasp, non-decreasing in μ and f_max, PGR ≥ PCR,
/// PGR > 0 where PCR = 0 with one synergy, non-decreasing in nz, and underactuated lower than, close
/// to, and with the same trend as fully actuated (Fig. 7).
std::vector<Observation> CheckPaperObservations(const PaperStudyResult& result);

/// fig4.csv: header line, then one row per Fig4Row (numbers with 17 significant digits; columns in
/// docs/paper-study.md).
/// The first column is the set-up (PaperStudyOptions::setup); `header` = false leaves out the header line,
/// to append a second set-up's rows.
std::string Fig4Csv(const PaperStudyResult& result, bool header = true);
/// fig5.csv, like Fig4Csv.
std::string Fig5Csv(const PaperStudyResult& result, bool header = true);
/// fig6.csv, like Fig4Csv (with q_f_statics, q_f_statics_status).
std::string Fig6Csv(const PaperStudyResult& result, bool header = true);
/// fig7.csv, like Fig4Csv (with q_f_statics, q_f_statics_status).
std::string Fig7Csv(const PaperStudyResult& result, bool header = true);

/// JSON summary (text, 2-space indent): format tag, conventions, grasps (contact points and normals), the
/// observations, and every figure's data. Layout: docs/paper-study.md.
std::string PaperStudyJson(const PaperStudyResult& result, const std::vector<Observation>& observations);

/// One set-up's study and its observations, for PaperStudyComparisonJson.
struct StudySetupRun {
  const PaperStudyResult* result = nullptr;
  std::vector<Observation> observations;
};

/// JSON (text) with several set-ups side by side, in the order given (the paper's first): format
/// `graspq.study.paper.comparison`; `setups` (names); `all_observations_hold` per set-up; `observations`:
/// [{id, figures, statement, <setup>: {holds, numbers}, ...}]; `figures`: fig4..fig7 rows paired by their
/// keys (fig4 nz; fig5 grasp, contacts, nz; fig6 sweep, μ, f_max, contacts, grasp; fig7 sweep, μ, f_max),
/// each with one object per set-up (null where that set-up has no such row); `per_setup`: each set-up's
/// conventions, grasps and Fig. 7 actuation. Throws InputError if `runs` is empty.
std::string PaperStudyComparisonJson(const std::vector<StudySetupRun>& runs);

}  // namespace graspq::experiments
