#include "graspq/planner/scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/jacobian.h"
#include "graspq/planner/hand_statics.h"
#include "graspq/quality/support.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::planner {

const char* ObjectiveName(Objective objective) {
  switch (objective) {
    case Objective::kQU: return "qu";
    case Objective::kQF: return "qf";
    case Objective::kQS: return "qs";
    case Objective::kPCR: return "pcr";
    case Objective::kPGR: return "pgr";
    case Objective::kForceClosureThenPGR: return "fc_pgr";
    case Objective::kRobustQU: return "robust_qu";
  }
  return "qu";
}

Objective ParseObjective(const std::string& name) {
  for (Objective o : {Objective::kQU, Objective::kQF, Objective::kQS, Objective::kPCR, Objective::kPGR,
                      Objective::kForceClosureThenPGR, Objective::kRobustQU}) {
    if (name == ObjectiveName(o)) return o;
  }
  throw InputError("unknown objective '" + name + "' (expected qu, qf, qs, pcr, pgr, fc_pgr or robust_qu)");
}

const char* StaticsActuationName(StaticsActuation actuation) {
  return actuation == StaticsActuation::kSynergies ? "synergies" : "hand";
}

StaticsActuation ParseStaticsActuation(const std::string& name) {
  for (StaticsActuation a : {StaticsActuation::kHand, StaticsActuation::kSynergies}) {
    if (name == StaticsActuationName(a)) return a;
  }
  throw InputError("unknown statics actuation '" + name + "' (expected hand or synergies)");
}

bool NeedsRobustness(Objective objective) {
  return objective == Objective::kPCR || objective == Objective::kPGR ||
         objective == Objective::kForceClosureThenPGR;
}

void ScoringOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(friction) && friction >= 0, "scoring.friction must be >= 0, got ", friction);
  GRASPQ_THROW_UNLESS(std::isfinite(torsional_friction) && torsional_friction >= 0,
                      "scoring.torsional_friction must be >= 0 [m], got ", torsional_friction);
  GRASPQ_THROW_UNLESS(std::isfinite(default_max_force) && default_max_force > 0,
                      "scoring.default_max_force must be > 0 [N], got ", default_max_force);
  GRASPQ_THROW_UNLESS(std::isfinite(palm_max_force) && palm_max_force > 0,
                      "scoring.palm_max_force must be > 0 [N], got ", palm_max_force);
  GRASPQ_THROW_UNLESS(std::isfinite(min_force) && min_force >= 0, "scoring.min_force must be >= 0 [N], got ",
                      min_force);
  GRASPQ_THROW_UNLESS(pgr_max_evaluations >= 0, "scoring.pgr_max_evaluations must be >= 0, got ",
                      pgr_max_evaluations);
  GRASPQ_THROW_UNLESS(force_limits != quality::ForceLimitModel::kGiven,
                      "scoring.force_limits must be statics or paper, got given");
  GRASPQ_THROW_UNLESS(std::isfinite(uncertainty_position) && uncertainty_position >= 0,
                      "scoring.uncertainty_position must be >= 0 [m], got ", uncertainty_position);
  GRASPQ_THROW_UNLESS(std::isfinite(uncertainty_normal_angle) && uncertainty_normal_angle >= 0 &&
                          uncertainty_normal_angle < 1.5707963267948966,
                      "scoring.uncertainty_normal_angle must be in [0, pi/2) [rad], got ", uncertainty_normal_angle);
  uncertainty_object_pose.Validate();
  GRASPQ_THROW_UNLESS(statics_actuation == StaticsActuation::kHand || force_limits == quality::ForceLimitModel::kStatics,
                      "scoring.statics_actuation = synergies needs force_limits statics");
  GRASPQ_THROW_UNLESS(std::isfinite(link_force_cap) && link_force_cap > 0,
                      "scoring.link_force_cap must be > 0 [N], got ", link_force_cap);
  cone.Validate();
  epsilon.Validate();
  pcr.Validate();
}

GraspModel BuildGraspModel(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                           const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WH,
                           const Eigen::VectorXd& q, const std::vector<HandContact>& contacts,
                           const PreshapeModel& preshape, const ScoringOptions& options,
                           const std::vector<int>& blocked_links) {
  GRASPQ_THROW_UNLESS(!contacts.empty(), "grasp model: no contacts");
  kinematics::CheckJointVector(hand, q, "grasp joint values");
  const int nc = static_cast<int>(contacts.size());
  const int nq = hand.nq();
  GraspModel m;
  const kinematics::LinkPoses X = kinematics::ForwardKinematics(hand, X_WH, q);

  // Jacobians and the links no joint moves.
  std::vector<Eigen::MatrixXd> jacobians;
  m.hand_jacobian.resize(3 * nc, nq);
  std::vector<bool> fixed_link(static_cast<std::size_t>(nc), false);
  for (int j = 0; j < nc; ++j) {
    const HandContact& hc = contacts[static_cast<std::size_t>(j)];
    Eigen::Matrix3Xd Jj = kinematics::PointJacobian(hand, X, hc.link, hc.p_W);
    jacobians.emplace_back(Jj);
    m.hand_jacobian.middleRows(3 * j, 3) = Jj;
    const std::vector<bool> moving = kinematics::CoordinatesMovingLink(hand, hc.link);
    bool any = false;
    for (bool b : moving) any = any || b;
    fixed_link[static_cast<std::size_t>(j)] = !any;
    m.contact_links.push_back(hc.link);
  }

  // Contacts.
  auto& cs = m.grasp.contacts;
  for (int j = 0; j < nc; ++j) {
    const HandContact& hc = contacts[static_cast<std::size_t>(j)];
    quality::Contact c;
    c.p_WC = hc.p_W;
    c.n_WC = hc.n_W;
    c.friction = options.friction;
    c.model = options.contact_model;
    c.torsional_friction = options.contact_model == quality::ContactModel::kSoftFinger ? options.torsional_friction : 0.0;
    c.finger = hand.FingerName(hc.link);
    c.link = hand.links[static_cast<std::size_t>(hc.link)].name;
    c.max_force = 1.0;
    cs.push_back(c);
  }

  // Realizable force bounds from the joint torque limits (non-positive URDF efforts count as absent).
  Eigen::VectorXd limits = kinematics::EffortLimits(hand);
  for (int k = 0; k < limits.size(); ++k) {
    if (!(limits[k] > 0)) limits[k] = std::numeric_limits<double>::infinity();
  }
  m.joint_torque_limits = limits;
  m.realizable = quality::ComputeRealizableForces(cs, jacobians, limits);
  for (int j = 0; j < nc; ++j) {
    const double s = m.realizable.max_normal_force[j];
    if (fixed_link[static_cast<std::size_t>(j)]) {
      cs[static_cast<std::size_t>(j)].max_force = options.palm_max_force;
    } else if (std::isfinite(s) && s > 0) {
      cs[static_cast<std::size_t>(j)].max_force = s;
    } else {
      cs[static_cast<std::size_t>(j)].max_force = options.default_max_force;
    }
  }

  m.grasp.force_limits = options.force_limits;
  if (options.force_limits == quality::ForceLimitModel::kStatics) {
    Eigen::VectorXd caps(nc);
    for (int j = 0; j < nc; ++j)
      caps[j] = fixed_link[static_cast<std::size_t>(j)] ? options.palm_max_force : options.link_force_cap;
    HandStaticsOptions so;
    if (options.statics_actuation == StaticsActuation::kSynergies) {
      GRASPQ_THROW_UNLESS(preshape.kind() == PreshapeKind::kSynergy,
                          "scoring.statics_actuation = synergies needs a synergy pre-shape (hand '", hand.name,
                          "' plans with its actuators: give a hand with a synergy basis or preshape = <basis>)");
      so.synergies = preshape.matrix();
    }
    if (options.joint_stops) {
      so.stops = JointsAtStops(hand, q);
      for (const JointStop& b : BlockedLinkStops(hand, blocked_links, so.stops)) so.stops.push_back(b);
    }
    HandStaticsModel hs = BuildHandStatics(hand, jacobians, limits, caps, so);
    m.grasp.statics = std::move(hs.statics);
    for (const HandContact& hc : contacts)  // the worst case under uncertainty moves points on their links
      m.grasp.statics->angular_jacobians.emplace_back(kinematics::LinkAngularJacobian(hand, X, hc.link));
    m.actuator_effort_source = std::move(hs.effort_source);
    m.statics_transmission = hs.transmission;
    m.statics_stops_used = hs.stops_used;
    m.statics_stops_dropped = hs.stops_dropped;
  }

  // Actuation matrix: contacts moved by the same set of actuators share one group (one row, labelled
  // with those actuators' names, '+'-joined), plus a wrist row for contacts no actuator reaches.
  const kinematics::ActuationGroups groups = kinematics::GroupContactsByInputs(
      kinematics::ActuatorContactIncidence(hand, kinematics::ActuationSynergyMatrix(hand), m.contact_links));
  Eigen::MatrixXd A = groups.matrix;
  for (const auto& inputs : groups.inputs) {
    std::string label;
    for (int a : inputs) label += (label.empty() ? "" : "+") + hand.actuators[static_cast<std::size_t>(a)].name;
    m.actuator_labels.push_back(label);
  }
  std::vector<int> unreached;
  for (int j = 0; j < nc; ++j) {
    if (A.rows() == 0 || A.col(j).maxCoeff() <= 0) unreached.push_back(j);
  }
  if (!unreached.empty()) {
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(A.rows() + 1, nc);
    if (A.rows() > 0) B.topRows(A.rows()) = A;
    for (int j : unreached) B(A.rows(), j) = 1.0;
    A = B;
    m.actuator_labels.push_back("wrist");
  }
  for (int j = 0; j < nc; ++j) {
    std::string label;
    for (int a = 0; a < A.rows(); ++a) {
      if (A(a, j) > 0) label = m.actuator_labels[static_cast<std::size_t>(a)];
    }
    m.contact_actuators.push_back(label);
  }
  m.grasp.actuation = A;

  // Conventions.
  const Eigen::Vector3d p_WCm = X_WO * object.mass_properties().p_OCm;
  quality::ObjectSummary summary;
  summary.p_WCm = p_WCm;
  summary.surface_radius = object.torque_radius();
  m.grasp.object = summary;
  m.grasp.reference_point = p_WCm;
  m.grasp.torque_radius = object.torque_radius();
  m.grasp.force_bound = options.force_bound;
  m.grasp.cone = options.cone;

  // Robustness model.
  quality::RobustnessModel& r = m.robustness;
  r.contacts = cs;
  r.reference_point = p_WCm;
  r.torque_scale = object.torque_radius();
  r.hand_jacobian = m.hand_jacobian;
  if (hand.joint_stiffness.size() == nq && (hand.joint_stiffness.array() > 0).all()) {
    r.joint_stiffness = hand.joint_stiffness.asDiagonal();
  } else {
    r.joint_stiffness = Eigen::MatrixXd::Identity(nq, nq);
  }
  r.contact_stiffness = options.contact_stiffness;
  r.synergies = preshape.kind() == PreshapeKind::kSynergy ? preshape.matrix()
                                                          : kinematics::ActuationSynergyMatrix(hand);
  r.activated_synergies = -1;
  r.min_force = options.min_force;
  // One PGR contact state per hand link: a link's patch points stick, slide or detach together
  // (3^links combinations instead of 3^contacts; docs/robustness.md "State groups").
  r.pgr_groups = m.contact_links;
  return m;
}

namespace {

constexpr double kHalfPi = 1.5707963267948966;

quality::WrenchSpace SpaceOf(Objective objective) {
  switch (objective) {
    case Objective::kQF: return quality::WrenchSpace::kF;
    case Objective::kQS: return quality::WrenchSpace::kS;
    default: return quality::WrenchSpace::kU;
  }
}

/// Certified upper bound of Q: min over ±e_i of h(u). Also the rank.
double CheapUpperBound(const quality::WrenchSpaceModel& ws, int* queries) {
  double ub = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    for (double s : {1.0, -1.0}) {
      quality::Vector6d u = quality::Vector6d::Zero();
      u[i] = s;
      ub = std::min(ub, quality::EvaluateSupport(ws, u));
      ++*queries;
    }
  }
  return std::max(0.0, ub);
}

quality::PgrOptions PgrOptionsFor(const ScoringOptions& options) {
  quality::PgrOptions p;
  p.pcr = options.pcr;
  p.max_evaluations = options.pgr_max_evaluations;
  p.threads = 1;
  return p;
}

// Sets the score to a robustness value (PCR or PGR); a non-positive one rejects the grasp.
void ScoreRobustness(double value, ObjectiveValue* v) {
  v->score = value;
  if (!(v->score > 0)) {
    v->score = 0;
    v->rejection = kRejectZeroRobustness;
  }
}

}  // namespace

std::vector<quality::ContactUncertainty> ContactUncertaintyOf(const GraspModel& model, const ScoringOptions& options) {
  const auto& contacts = model.grasp.contacts;
  constexpr double kMaxAngle = 1.5707963267948966 * (1.0 - 1e-9);
  std::vector<quality::ContactUncertainty> u(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    double angle = options.uncertainty_normal_angle;
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (j == i || model.contact_links[j] != model.contact_links[i]) continue;
      const double c = contacts[i].n_WC.normalized().dot(contacts[j].n_WC.normalized());
      angle = std::max(angle, std::acos(std::clamp(c, -1.0, 1.0)));
    }
    u[i] = {options.uncertainty_position, std::min(angle, kMaxAngle)};
  }
  return u;
}

quality::WorstCaseOptions WorstCaseOptionsOf(const ScoringOptions& options) {
  quality::WorstCaseOptions wo;
  wo.epsilon = options.epsilon;
  wo.samples = 8;
  wo.icr = true;
  wo.object_pose = options.uncertainty_object_pose;
  return wo;
}

ObjectiveValue EvaluateObjective(const GraspModel& model, Objective objective, const ScoringOptions& options,
                                 double threshold) {
  ObjectiveValue v;
  const quality::WrenchSpace space = SpaceOf(objective);
  const quality::WrenchSpaceModel ws = quality::BuildWrenchSpace(model.grasp, space);
  const quality::WrenchSpaceRank rank = quality::ComputeWrenchSpaceRank(ws);
  if (rank.rank < 6) {
    v.rejection = kRejectDegenerate;
    return v;
  }
  if (objective == Objective::kPCR || objective == Objective::kPGR) {
    if (objective == Objective::kPCR) {
      v.pcr = quality::ComputePcr(model.robustness, options.pcr);
      ScoreRobustness(v.pcr->value, &v);
    } else {
      v.pgr = quality::ComputePgr(model.robustness, PgrOptionsFor(options));
      ScoreRobustness(v.pgr->value, &v);
    }
    return v;
  }
  v.upper_bound = CheapUpperBound(ws, &v.support_queries);
  if (!(v.upper_bound > 0)) {
    v.rejection = kRejectNotForceClosure;
    return v;
  }
  // For fc_pgr the threshold applies to PGR, not to Q: no bound rejection in the force-closure stage.
  if (objective != Objective::kForceClosureThenPGR && v.upper_bound <= threshold) {
    v.rejection = kRejectBound;
    return v;
  }
  v.epsilon = quality::ComputeEpsilon(ws, options.epsilon);
  v.support_queries += v.epsilon->support_queries;
  v.force_closure = v.epsilon->status == quality::EpsilonStatus::kForceClosure;
  if (!v.force_closure) {
    v.rejection = v.epsilon->status == quality::EpsilonStatus::kDegenerate ? kRejectDegenerate
                                                                          : kRejectNotForceClosure;
    return v;
  }
  if (objective == Objective::kForceClosureThenPGR) {
    v.pgr = quality::ComputePgr(model.robustness, PgrOptionsFor(options));
    ScoreRobustness(v.pgr->value, &v);
    return v;
  }
  v.score = v.epsilon->value;
  if (objective == Objective::kRobustQU) {
    // Theorem 2 of docs/measures.md: every grasp of the uncertainty set has Q_U ≥ L − Δ (σ·(L − Δ) under
    // statics; S/U with a non-square transmission or a one-sided stop are not certifiable: score 0).
    // The object-pose uncertainty adds to every contact's angle; a sum at π/2 or above certifies nothing.
    std::vector<quality::ContactUncertainty> u = ContactUncertaintyOf(model, options);
    bool bounded = true;
    for (const auto& c : u) bounded = bounded && c.normal_angle + options.uncertainty_object_pose.rotation < kHalfPi;
    v.score = 0.0;
    if (bounded) {
      u = quality::CombineObjectPoseUncertainty(model.grasp.contacts, ws.conventions.reference_point, u,
                                                options.uncertainty_object_pose);
      v.score = quality::WorstCaseLowerBound(ws, model.grasp, u, v.epsilon->lower).value_or(0.0);
    }
    if (!(v.score > 0.0)) {
      v.score = 0.0;
      v.rejection = kRejectWorstCaseNotCertified;
    }
  }
  return v;
}

GraspMeasures ComputeMeasures(const GraspModel& model, const ScoringOptions& options, bool robustness) {
  GraspMeasures m;
  m.q_s = quality::ComputeEpsilon(model.grasp, quality::WrenchSpace::kS, options.epsilon);
  m.q_f = quality::ComputeEpsilon(model.grasp, quality::WrenchSpace::kF, options.epsilon);
  m.q_u = quality::ComputeEpsilon(model.grasp, quality::WrenchSpace::kU, options.epsilon);
  if (options.report_uncertainty) {
    m.q_u_worst = quality::ComputeWorstCaseEpsilon(model.grasp, quality::WrenchSpace::kU,
                                                   ContactUncertaintyOf(model, options), WorstCaseOptionsOf(options));
  }
  if (robustness) {
    m.pcr = quality::ComputePcr(model.robustness, options.pcr);
    m.pgr = quality::ComputePgr(model.robustness, PgrOptionsFor(options));
  }
  return m;
}

}  // namespace graspq::planner
