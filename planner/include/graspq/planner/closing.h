#pragma once
/// \file
/// The closing model: from a wrist pose and a pre-shape, the hand closes until every finger is blocked
/// or at its limits, and the contacts with the object are extracted. docs/planner.md describes the model
/// and its limits. In short:
///  1. Pre-shape check: a link that already intersects the object or an obstacle rejects the pre-shape
///     (self-collisions present in the pre-shape are ignored from then on).
///  2. Closing: the wrist and the object are fixed. The joints move along the hand's closing velocity
///     (kinematics::ClosingVelocity: Σ closing_sign·ratios over the actuators, restricted to unblocked
///     joints); one fixed step is scaled so that no revolute joint moves more than `step` and no prismatic
///     joint more than `linear_step`. `method` says how the first contact is found: kFixedStep tests the
///     end of every fixed step; kConservativeAdvancement takes steps as long as distance lower bounds and
///     displacement bounds certify them collision-free (planner/src/link_motion_bound.h), then the fixed
///     step before the contact. If a moving link would intersect the
///     object, an obstacle or another link (self-collision pairs), the step is bisected to the last
///     collision-free fraction (resolution step/2^bisection_iterations in both methods), and the coordinates
///     that move the hit link are blocked: the link stops,
///     the joints distal to it keep closing (adaptive underactuated wrapping; a non-adaptive actuator
///     stops entirely, as ClosingVelocity defines). Joints stop at their limits. With
///     AdaptiveClosing::kQuasiStatic, a link of an adaptive finger that touches the object is not blocked:
///     the tendon keeps pulling and the step is projected onto the motions its touching links allow
///     (sticking or, past the Coulomb cone, slipping), until the finger is in static equilibrium.
///     Rigid couplings (non-adaptive actuators, e.g. the two mimic jaws of a parallel gripper) would stop
///     at the first touch and never squeeze an object that is not exactly centred. With
///     `wrist_compliance`, the first link of such an actuator that touches the object becomes an anchor:
///     the actuator keeps closing and the wrist follows so that the anchor stays in place (a compliant
///     wrist, or equivalently the object sliding with the first jaw), until another link touches; all
///     links are then collision-checked, since the whole hand moves. The final wrist pose is returned.
///  3. Contacts: every link whose geometry is within `contact_tolerance` of the object contributes up to
///     `max_contacts_per_link` contact points approximating its contact region: the link's probe points
///     that lie within `patch_tolerance` of the object surface (plus FCL's nearest point), projected onto
///     the surface; the points kept are the extremes of the patch along `max_contacts_per_link` directions
///     in its principal (PCA) frame — the corners of a rectangular patch, the ends of a line contact —
///     with spacing ≥ `min_contact_separation` (a patch smaller than that gives the single nearest point).
///     Each contact has the object's inward face normal at that point.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/collision.h"

namespace graspq::planner {

/// How CloseHand finds the first contact of each moving link (docs/planner.md, "Closing model").
enum class ClosingMethod {
  /// Fixed steps (`step`, `linear_step`) tested at their ends; a colliding step is bisected.
  kFixedStep,
  /// Conservative advancement: steps as long as FCL distance lower bounds certify collision-free
  /// (a link crosses free space in a few steps); the last step before a contact is bisected.
  kConservativeAdvancement,
};

/// "fixed_step", "conservative_advancement".
const char* ClosingMethodName(ClosingMethod method);

/// How an adaptive (underactuated) finger goes on once one of its links touches the object
/// (docs/planner.md, "Closing model").
enum class AdaptiveClosing {
  /// The touching link stops, with every joint that moves it; the joints distal to it keep closing.
  /// A finger whose distal link touches first stops with free proximal joints: under `statics` force
  /// limits its force set is {0} (no equilibrium, Birglen & Gosselin's ejection).
  kBlockLink,
  /// Quasi-static frictionless closing: the actuators keep pulling and the finger's joints move along
  /// the projection of the closing direction onto the motions that keep every touching link out of the
  /// object (and joints within their limits): distal links slide on the surface and distal joints give
  /// way while proximal ones close, until the closing direction lies in the cone of the contact normals
  /// and joint stops — a static equilibrium of the tendons against frictionless contacts.
  kQuasiStatic,
};

/// "block_link", "quasi_static".
const char* AdaptiveClosingName(AdaptiveClosing mode);
/// Parses AdaptiveClosingName; throws InputError naming the accepted values.
AdaptiveClosing ParseAdaptiveClosing(const std::string& name);

/// Options of CloseHand.
struct ClosingOptions {
  /// See AdaptiveClosing.
  AdaptiveClosing adaptive = AdaptiveClosing::kBlockLink;
  /// kQuasiStatic: Coulomb friction coefficient of the stick–slip test, ≥ 0: a touching link sticks at
  /// its contact point while the force that holds it there is inside the cone, and slips otherwise (0:
  /// frictionless sliding). The planner passes the scoring friction, scaled by the linear cone's
  /// inscribed ratio (ClosingOptionsFor).
  double friction = 0.5;
  /// kQuasiStatic: a finger has settled when its projected step is below this fraction of a step.
  double settle_fraction = 0.02;
  /// See ClosingMethod. The fixed step stays the default: conservative advancement agrees with it but is
  /// not faster on the bundled hands (docs/planner.md, "Closing speed").
  ClosingMethod method = ClosingMethod::kFixedStep;
  /// kConservativeAdvancement: also certify the step before each contact with FCL distances, so that no
  /// link tunnels through an object part thinner than one step (slower: FCL distances to a large mesh cost
  /// far more than collision tests). Without it, free space is certified with cheap bounds (bounding
  /// spheres, the object's signed distance at their centres) and the last step before a contact is a
  /// fixed step, tested at its end as in kFixedStep.
  bool certify_near_contact = false;
  double step = 0.02;                ///< Largest revolute joint increment per step [rad], > 0.
  double linear_step = 0.001;        ///< Largest prismatic joint increment per step [m], > 0.
  int bisection_iterations = 7;      ///< Bisections of a colliding step (resolution step / 2^n), ≥ 1.
  int max_steps = 600;               ///< Safety cap on closing steps, ≥ 1.
  double contact_tolerance = 1e-3;   ///< A link within this distance of the object touches it [m], > 0.
  double patch_tolerance = 5e-4;     ///< Probe points within this distance of the surface form the patch [m], > 0.
  int max_contacts_per_link = 4;     ///< Contact points per touching link, ≥ 1.
  double min_contact_separation = 0.005;  ///< Spacing of the contact points of one link [m], ≥ 0.
  bool self_collision = true;        ///< Block links that would hit another link (HandModel::self_collision_pairs).
  bool wrist_compliance = true;      ///< Self-centring of rigid couplings (see the file comment).
  double max_wrist_shift = 0.05;     ///< Largest wrist displacement of the self-centring [m], ≥ 0.
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// Outcome of CloseHand.
enum class ClosingStatus {
  kClosed,               ///< Every finger blocked, at its limits or (kQuasiStatic) in equilibrium.
  kPreshapeHitsObject,   ///< The pre-shape already intersects the object.
  kPreshapeHitsObstacle, ///< The pre-shape already intersects an obstacle.
  kStepLimit,            ///< max_steps reached before the hand stopped (the state reached is kept).
};

/// "closed", "preshape_hits_object", "preshape_hits_obstacle", "step_limit".
const char* ClosingStatusName(ClosingStatus status);

/// A contact found by the closing model (world frame W, SI units).
struct HandContact {
  int link = -1;                                   ///< Index into HandModel::links.
  int finger = -1;                                 ///< Index into HandModel::fingers (-1: palm / none).
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< Point on the object surface [m].
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< Inward unit normal of the object there.
  int face = -1;                                   ///< Object triangle of the point.
  double gap = 0.0;  ///< Distance from the link geometry to the object at this link [m] (≤ contact_tolerance).
};

/// Counters and timings of one CloseHand call.
struct ClosingStats {
  int steps = 0;              ///< Closing steps taken (including bisected ones).
  int collision_checks = 0;   ///< Link-vs-object/obstacle/link tests and distance bounds (CollisionScene calls).
  FclQueryCounts fcl;         ///< Narrow-phase FCL calls (collide, distance) behind those tests.
  int fk_evaluations = 0;     ///< Forward-kinematics evaluations.
  int sliding_steps = 0;      ///< kQuasiStatic: steps projected onto the touching links' constraints.
  int sliding_fallbacks = 0;  ///< kQuasiStatic: links that could not slide and were blocked instead.
  double collision_seconds = 0;   ///< Time in FCL (collision, distance) and surface queries.
  double kinematics_seconds = 0;  ///< Time in forward kinematics and closing velocities.
};

/// Result of CloseHand.
struct ClosingResult {
  ClosingStatus status = ClosingStatus::kClosed;
  Eigen::VectorXd q_preshape;         ///< nq pre-shape joint values (clamped into the limits).
  Eigen::VectorXd q;                  ///< nq joint values after closing.
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< Wrist pose after closing (moves only with wrist_compliance).
  int anchor_link = -1;               ///< Link the wrist followed (wrist_compliance), -1 if none.
  std::vector<int> object_links;      ///< Links that stopped on the object, in order of contact.
  std::vector<int> obstacle_links;    ///< Links that stopped on an obstacle.
  std::vector<int> self_blocked_links;  ///< Links that stopped on another link.
  std::vector<HandContact> contacts;  ///< Contacts (empty unless status is kClosed or kStepLimit).
  ClosingStats stats;
};

/// Runs the closing model (file comment) for the hand at wrist pose X_WH starting from the pre-shape
/// joint values q_preshape (nq; clamped into the limits). `scene` must have been built for the same hand.
/// Throws InputError on wrong sizes or invalid options.
ClosingResult CloseHand(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                        const CollisionScene& scene, const Eigen::Isometry3d& X_WH,
                        const Eigen::VectorXd& q_preshape, const ClosingOptions& options = {});

/// Contacts of the hand at a fixed configuration (step 3 of the model, without closing): used to
/// re-derive contacts of a grasp and by CloseHand. Adds the time spent to *stats if given.
std::vector<HandContact> ExtractContacts(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                         const CollisionScene& scene, const Eigen::Isometry3d& X_WH,
                                         const Eigen::VectorXd& q, const ClosingOptions& options = {},
                                         ClosingStats* stats = nullptr);

}  // namespace graspq::planner
