#pragma once
/// \file
/// graspq's grasp planner: samples wrist poses and pre-shape activations (GraspSearchSpace), closes the
/// hand on the object (CloseHand), scores the grasps (EvaluateObjective) with early rejection, refines the
/// best ones with NLopt, keeps the top-K distinct grasps, computes all their measures and checks their
/// approach with OMPL. docs/planner.md describes the algorithm, the closing model and its limits.
///
/// Determinism: candidate i is drawn from an OMPL sampler seeded with DeriveSeed(seed, i); candidates are
/// evaluated in batches of `batch_size` whose early-rejection threshold is fixed before the batch starts,
/// and merged by index. The result is therefore a function of (problem, options without `threads`) and
/// the number of batches evaluated: it does not depend on the thread count. When the sample budget ends
/// the search, it is fully reproducible; when the time limit ends it, the number of batches is whatever
/// fitted in the time (reported), and a rerun with `max_samples` = that count reproduces the result.
/// The sampling phase ends at 80 % of the time limit when refinement is on; refinement evaluations past the
/// time limit are skipped (summary.refine_time_limited). Measures and approach checks run after that.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/approach.h"
#include "graspq/planner/clearance.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/collision.h"
#include "graspq/planner/preshape.h"
#include "graspq/planner/refine.h"
#include "graspq/planner/scoring.h"
#include "graspq/planner/search_space.h"

namespace graspq::planner {

/// Where the object is and what else is in the world.
struct PlanningScene {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< Object pose in world.
  std::vector<Obstacle> obstacles;                         ///< E.g. Obstacle::Table(0).
  /// Throws InputError if X_WO is not a finite rigid transform or an obstacle is invalid.
  void Validate() const;
};

/// The object resting on a table at height `table_height` [m]: X_WO translates the object so that its
/// bounding box's lowest point is on the table and its bounding-box centre is above the world origin;
/// the obstacles are {Obstacle::Table(table_height)}.
PlanningScene ObjectOnTable(const objects::ObjectModel& object, double table_height = 0.0);

/// Local refinement of the best candidates.
struct RefinementOptions {
  bool enabled = true;
  int candidates = 0;              ///< How many of the best distinct candidates to refine (0: 2·grasps).
  double position_radius = 0.01;   ///< Box half-width of the wrist position offset [m], > 0.
  double angle_radius = 0.15;      ///< Box half-width of the wrist rotation vector [rad], > 0.
  double activation_fraction = 0.15;  ///< Box half-width of the activation offset, fraction of its range.
  RefineOptions nlopt;             ///< Algorithm (SBPLX) and evaluations per candidate.
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// Local search during sampling (issue 17): a share of each batch's candidates is drawn near the best
/// grasps found so far instead of from the global proposals — elite resampling, the sampling step of a
/// cross-entropy search without its Gaussian fit (the landscape over pose × activation is multi-modal):
/// candidate i of a batch draws, with probability `ratio`, one of the `elites` best distinct accepted
/// candidates of the pool at the batch's start (uniformly, from its seed), perturbs it within the radii
/// (GraspSearchSpace::SampleNear) and places it like any sample. The pool is the same whatever the thread
/// count at every batch start, so the run stays a function of (options, seed).
struct LocalSearchOptions {
  /// Share of candidates drawn near an elite once one exists, in [0, 1). Default 0.5: with the opposition
  /// proposal at 0.5 it found a higher best Q_U at a fixed time budget than independent samples in every
  /// case measured (docs/planner.md, "Search at a fixed time budget").
  double ratio = 0.5;
  int elites = 8;                   ///< How many of the best distinct candidates serve as centres (≥ 1).
  double position_radius = 0.01;    ///< Per-axis half-width of the wrist offset [m], > 0.
  double angle_radius = 0.2;        ///< Largest wrist rotation [rad], > 0.
  double activation_fraction = 0.1; ///< Half-width of the activation offset, fraction of its range, in [0, 1].
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// Options of PlanGrasps. Defaults are a sensible interactive run.
struct PlannerOptions {
  Objective objective = Objective::kQU;
  int grasps = 5;                  ///< K, grasps to return (≥ 1).
  double time_limit = 30.0;        ///< Wall-clock budget of the search [s] (> 0), see the file comment.
  int max_samples = 2000;          ///< Sample budget (≥ 1).
  std::uint64_t seed = 1;          ///< Seed of every random choice.
  int threads = 0;                 ///< Worker threads (0: all cores). Does not change the result.
  int batch_size = 32;             ///< Candidates per batch (fixed: part of the result's definition).
  /// Sampler: approach ratio, stand-off range (standoff_max < 0: the hand's reach, see docs), cone.
  SamplerOptions sampler;
  bool auto_standoff = true;       ///< Use [0, reach] of the hand as stand-off range (reach from its geometry).
  /// How a sampled pre-grasp is made collision-free (clearance.h): kClearance (default: the open hand is
  /// lifted out of the table exactly, backed off the object by bisection or brought in to its first touch by
  /// conservative advancement, then stands off by a margin in [placement_options.margin_min, margin_max]) or
  /// kRetreat (the sampler up to issue 17: `retreat_step` steps, pre-shapes in the table rejected by the closing).
  PlacementMode placement = PlacementMode::kClearance;
  PlacementOptions placement_options;
  /// A pre-grasp whose hand intersects the object (kRetreat samples, refinement perturbations) is moved back
  /// along the approach axis in steps of `retreat_step` until it is free, by at most the hand's reach (else it
  /// is rejected). 0 disables it.
  double retreat_step = 0.005;
  PreshapeOptions preshape;
  ClosingOptions closing;
  ScoringOptions scoring;
  RefinementOptions refinement;
  LocalSearchOptions local_search;
  double distinct_distance = 0.02;     ///< Returned grasps are ≥ this apart in PoseDistance [m].
  double distinct_angle_scale = 0.05;  ///< Length per radian in PoseDistance [m/rad].
  ApproachOptions approach;
  /// Called with every candidate's grasp model just before its objective is evaluated, from worker
  /// threads (must be thread-safe and deterministic). For fault injection in tests and for diagnostics:
  /// whatever it throws is that candidate's numerical failure (PlanResult::failures). Empty: not called.
  std::function<void(const GraspModel&)> before_objective;
  /// Throws InputError naming the field (e.g. "grasps", "closing.step") if a value is out of range.
  void Validate() const;
};

/// The closing options the planner runs CloseHand with: options.closing, with the quasi-static
/// closing's stick–slip friction set from the scoring (μ, times cos(π/m) for a linear cone of m edges:
/// the inscribed cone the measures use, so a finger the closing holds by friction is held within the
/// cone the statics check).
ClosingOptions ClosingOptionsFor(const PlannerOptions& options);

/// The sampler options the planner draws with: options.sampler, with the opposition proposal's cone set
/// to the friction cone the closing uses (atan of ClosingOptionsFor(options).friction). The stand-off
/// range is resolved later from the hand's reach when options.auto_standoff is set.
SamplerOptions SamplerOptionsFor(const PlannerOptions& options);

/// Per-phase timings [s], summed over worker threads (CPU-like).
struct PhaseTimes {
  double sampling = 0;    ///< Drawing candidates, including the clearance placement's FK and FCL distances.
  double preshape = 0;    ///< The planner's pre-shape check before closing (the retreat's FCL tests).
  double closing = 0;     ///< CloseHand's FCL collision and distance queries (its own pre-shape check too), surface queries.
  double kinematics = 0;  ///< Forward kinematics, closing velocities, Jacobians, grasp model assembly.
  double quality = 0;     ///< Objective and measures.
  /// Component-wise sum.
  PhaseTimes& operator+=(const PhaseTimes& o) {
    sampling += o.sampling;
    preshape += o.preshape;
    closing += o.closing;
    kinematics += o.kinematics;
    quality += o.quality;
    return *this;
  }
};

/// One returned grasp.
struct PlannedGrasp {
  int rank = 0;                      ///< 1 = best.
  std::uint64_t candidate = 0;       ///< Index of the sample it came from.
  bool refined = false;              ///< True if NLopt improved it.
  GraspSample sample;                ///< Pre-grasp: wrist pose and activation z as sampled (or refined).
  /// Wrist pose of the grasp (= sample.X_WH unless the closing's wrist compliance moved it).
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_preshape;        ///< nq pre-shape joint values.
  Eigen::VectorXd q;                 ///< nq joint values after closing.
  std::vector<HandContact> contacts; ///< Contacts from the closing model.
  GraspModel model;                  ///< The quality grasp and the robustness inputs.
  double score = 0;                  ///< Objective value.
  GraspMeasures measures;            ///< Q_S, Q_F, Q_U (+ PCR, PGR for robustness objectives).
  bool force_closure = false;        ///< measures.q_u is force closure.
  ApproachResult approach;           ///< Approach check.
  PhaseTimes times;                  ///< Time spent on this grasp's final evaluation and measures.
};

/// How the planning ended.
enum class PlanStatus {
  kSuccess,         ///< `grasps` grasps with a positive objective were found.
  kPartial,         ///< Fewer than `grasps`, but at least one.
  kNoGraspFound,    ///< None with a positive objective (e.g. no force-closure grasp for Q).
};

/// "success", "partial", "no_grasp_found".
const char* PlanStatusName(PlanStatus status);

/// Rejection reason (CandidateEvaluation::rejection, PlanSummary::rejections) of a candidate whose
/// evaluation threw (a qhull or solver failure, an InternalError): the failure stays local to it.
inline constexpr const char* kRejectNumericalFailure = "numerical_failure";
/// Rejection reason of a candidate the clearance placement gave up on (GraspSample::placement_failed).
inline constexpr const char* kRejectNoClearPlacement = "no_clear_placement";

/// A candidate whose evaluation threw. The run went on without it; enough is kept to reproduce it.
struct CandidateFailure {
  std::uint64_t candidate = 0;      ///< Sample index (DeriveSeed(seed, candidate) draws it).
  std::string phase;                ///< "sampling", "refinement", "measures" or "approach".
  std::string message;              ///< what() of the exception.
  GraspSample sample;               ///< The pre-grasp evaluated (after any retreat, or the perturbed one).
  /// The grasp model when it was built before the failure (all a `graspq score` reproducer needs).
  std::optional<GraspModel> model;
};

/// Counters and timings of a run.
struct PlanSummary {
  std::uint64_t samples = 0;         ///< Candidates drawn and evaluated.
  std::uint64_t approach_samples = 0;  ///< Of which from the approach proposal.
  std::uint64_t opposition_samples = 0;  ///< Of which from the opposition proposal.
  std::uint64_t local_samples = 0;     ///< Of which drawn near an elite (LocalSearchOptions).
  std::uint64_t accepted = 0;        ///< Candidates with a positive objective.
  std::uint64_t numerical_failures = 0;  ///< Evaluations that threw (all phases; = PlanResult::failures.size()).
  std::map<std::string, std::uint64_t> rejections;  ///< Reason → count (docs/planner.md lists them).
  int batches = 0;                   ///< Batches evaluated.
  std::string stop_reason;           ///< "sample_budget" or "time_limit".
  int refined = 0;                   ///< Candidates refined.
  int refine_improved = 0;           ///< Of which NLopt improved.
  std::uint64_t refine_evaluations = 0;  ///< Objective evaluations made by NLopt.
  bool refine_time_limited = false;  ///< The time limit cut the refinement short (not reproducible then).
  double sampling_seconds = 0;       ///< Wall time of the sampling phase.
  double refine_seconds = 0;         ///< Wall time of the refinement.
  double measures_seconds = 0;       ///< Wall time of the final measures.
  double approach_seconds = 0;       ///< Wall time of the approach checks.
  double total_seconds = 0;          ///< Wall time of PlanGrasps.
  double evaluations_per_second = 0; ///< samples / sampling_seconds.
  /// Sampled candidates whose force closure was certified (Q_ε of the objective's space computed with a
  /// positive certified lower bound; candidates cut by the cheap bound first are not counted: unknown).
  std::uint64_t force_closure = 0;
  /// Of which pairwise distinct (greedy in candidate order, PoseDistance ≥ distinct_distance, the same
  /// criterion as the returned grasps): the figure that measures a planner's yield.
  std::uint64_t distinct_force_closure = 0;
  double distinct_force_closure_per_second = 0;  ///< distinct_force_closure / sampling_seconds.
  PhaseTimes times;                  ///< Summed over threads, sampling + refinement.
  std::uint64_t collision_checks = 0;  ///< FCL queries.
  std::uint64_t seed = 0;
  int threads = 1;
  double reach = 0;                  ///< Hand reach along the approach axis used for the stand-off [m].
  std::map<std::string, std::string> versions;  ///< graspq and third-party versions.
};

/// Result of PlanGrasps.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoGraspFound;
  std::vector<PlannedGrasp> grasps;  ///< Best first, pairwise distinct.
  /// Evaluations that threw, in a deterministic order (phase, then candidate index). A grasp whose final
  /// measures or approach check threw is not in `grasps`. Non-empty: the run completed with failures.
  std::vector<CandidateFailure> failures;
  PlanSummary summary;
  ApproachFrame approach_frame;      ///< Palm centre and approach axis used.
  std::string preshape_kind;         ///< "synergy" or "actuator".
  std::string preshape_basis;        ///< Synergy basis name ("" for actuators).
  std::vector<std::string> activation_labels;  ///< Names of the activation coordinates.
};

/// Progress of a run, reported between batches.
struct PlanProgress {
  double fraction = 0;              ///< max(samples / max_samples, elapsed / time_limit), ≤ 1.
  std::uint64_t samples = 0;
  std::uint64_t accepted = 0;
  double best_score = 0;
  std::string phase;                ///< "sampling", "refining", "measures", "approach".
};

/// Called from the calling thread between batches.
using ProgressCallback = std::function<void(const PlanProgress&)>;

/// The palm centre and approach axis of a hand, from its palm geometry and HandModel::approach_H:
/// the palm centre is the centroid of the palm link's collision surface shifted along the approach
/// axis to its outermost point (at the open posture). Also returns the hand's reach: the largest extent of
/// the finger links' geometry beyond the palm centre along the approach axis at the open posture [m].
/// Mesh collision elements need the loaded meshes of `collision` (the hand's CollisionScene); without it
/// a mesh counts as its frame origin only.
ApproachFrame HandApproachFrame(const kinematics::HandModel& hand, double* reach = nullptr,
                                const CollisionScene* collision = nullptr);

/// Plans grasps (file comment). Throws InputError on invalid options or scene; expected outcomes (no
/// force-closure grasp, budget reached) are in the result, and so are candidates whose evaluation threw
/// (PlanResult::failures: counted, kept for a reproducer, the run goes on).
PlanResult PlanGrasps(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                      const PlanningScene& scene, const PlannerOptions& options,
                      const ProgressCallback& progress = nullptr);

/// Evaluates one candidate (closing + objective) exactly as the planner does; for tests and for the
/// `graspq plan` re-evaluation of a given pose. `threshold` is the early-rejection bound.
struct CandidateEvaluation {
  GraspSample sample;               ///< The pre-grasp evaluated (the input, moved back if it had to retreat).
  double retreat = 0;               ///< How far it was moved back along the approach axis [m].
  ClosingResult closing;
  std::optional<GraspModel> model;  ///< Set when the hand touched the object.
  ObjectiveValue value;             ///< score and rejection.
  std::string rejection;            ///< "" if accepted, else the reason (closing, objective, kRejectNumericalFailure).
  std::string error;                ///< rejection = kRejectNumericalFailure: what() of the exception.
  PhaseTimes times;
};

/// The context PlanGrasps builds once (collision scene, pre-shape map, approach frame): exposed so that
/// tests and benchmarks can evaluate candidates without a full run.
class PlanningContext {
 public:
  /// Throws like PlanGrasps.
  PlanningContext(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                  const PlanningScene& scene, const PlannerOptions& options);
  ~PlanningContext();
  PlanningContext(PlanningContext&&) noexcept;

  /// Evaluates the sample (closing, contacts, grasp model, objective). Does not throw on a numerical
  /// failure: an exception from the closing, the model or the objective becomes rejection
  /// kRejectNumericalFailure with `error` set (and `model` when it was built).
  CandidateEvaluation Evaluate(const GraspSample& sample, double threshold = 0.0) const;
  /// Draws candidate `index` of the run (seeded with DeriveSeed(options.seed, index)); with
  /// PlacementMode::kClearance also places it (clear = true) or, after placement_options.attempts draws,
  /// gives up (placement_failed = true). Deterministic: a function of (options, index) only.
  GraspSample Sample(std::uint64_t index) const;
  /// Draws candidate `index` near `center` (LocalSearchOptions radii, seeded by the index) and places it
  /// like Sample (clearance placement; a perturbation that cannot be placed is redrawn). Deterministic.
  GraspSample SampleNear(std::uint64_t index, const GraspSample& center) const;
  /// The search space.
  const GraspSearchSpace& space() const;
  /// The collision scene.
  const CollisionScene& collision() const;
  /// The pre-shape map.
  const PreshapeModel& preshape() const;
  /// The approach frame.
  const ApproachFrame& approach_frame() const;
  /// The hand's reach [m].
  double reach() const;
  /// The clearance queries of the scene's hand.
  const HandClearance& clearance() const;
  /// The resolved largest placement back-off [m] (placement_options.max_backoff, or the reach when < 0).
  double placement_max_backoff() const;

 private:
  friend PlanResult PlanGrasps(const kinematics::HandModel&, const objects::ObjectModel&, const PlanningScene&,
                               const PlannerOptions&, const ProgressCallback&);
  struct Impl;
  /// An opposition sample whose pre-shape fingertips span less than its section plus the margin gets a
  /// new activation, uniform in the bounds and seeded by (index, attempt), up to kApertureRedraws times;
  /// then it is kept as it is. Other samples are not changed.
  void WidenPreshape(std::uint64_t index, int attempt, GraspSample* s) const;
  /// The clearance placement of `s` (attempt-th draw of candidate `index`); false if it was refused.
  bool PlaceSample(std::uint64_t index, int attempt, GraspSample* s) const;
  /// Evaluate without the failure handling: fills `e` (e->sample set) as far as it gets, may throw.
  void EvaluateInto(double threshold, CandidateEvaluation* e) const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspq::planner
