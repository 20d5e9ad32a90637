// Q_ε under contact uncertainty (uncertainty.h); the bound is derived in docs/measures.md, "Quality under
// uncertainty".
#include "graspq/quality/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "graspq/common/error.h"
#include "graspq/quality/statics_force_set.h"

namespace graspq::quality {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The largest ‖f‖ of a contact's force set: f_max for the magnitude bound, f_max·√(1 + μ²) for the
/// normal bound (the linear cone's edges reach it, the exact cone's boundary too).
double LargestForce(const ContactWrenchSet& set) {
  return set.force_bound == ForceBound::kMagnitude ? set.max_force
                                                   : set.max_force * std::sqrt(1.0 + set.friction * set.friction);
}

/// 2 sin(θ/2): the largest ‖R v − v‖ / ‖v‖ over rotations R by at most θ.
double ChordFactor(double theta) { return 2.0 * std::sin(0.5 * theta); }


/// A unit vector perpendicular to n, uniformly distributed on that circle.
Eigen::Vector3d RandomPerpendicular(const Eigen::Vector3d& n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  const Eigen::Vector3d t1 = DefaultTangent(n);
  const Eigen::Vector3d t2 = n.cross(t1);
  const double a = angle(rng);
  return std::cos(a) * t1 + std::sin(a) * t2;
}

/// A uniformly distributed unit vector.
Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  } while (!(v.norm() > 1e-12));
  return v.normalized();
}

/// Δ and σ of the set `combined`: SupportShiftBound, or StaticsSupportShift under force_limits statics.
StaticsShift WorstCaseShift(const WrenchSpaceModel& model, const Grasp& grasp,
                            const std::vector<ContactUncertainty>& combined) {
  if (model.statics) return StaticsSupportShift(model, grasp.contacts, *grasp.statics, combined);
  StaticsShift out;
  out.shift = SupportShiftBound(model, grasp.contacts, combined);
  return out;
}

/// σ·(L − Δ), rounded down, when L − Δ > 0; L − Δ (≤ 0: certifies nothing) otherwise.
double ScaledWorstCaseLower(double nominal_lower, const StaticsShift& shift) {
  const double lower = CertifiedWorstCaseLower(nominal_lower, shift.shift);
  if (!(lower > 0.0) || shift.scale == 1.0) return lower;
  return shift.scale * lower * (1.0 - 4.0 * std::numeric_limits<double>::epsilon());
}

/// The largest uniform position radius r (normal angles as given) whose certified worst case stays
/// above `threshold`: Δ(r) is continuous and increasing and σ(r) decreasing, so bisection on
/// σ(r)·(L − Δ(r)) > threshold.
double IcrRadius(const WrenchSpaceModel& model, const Grasp& grasp, std::vector<ContactUncertainty> uncertainty,
                 const ObjectPoseUncertainty& pose, double nominal_lower, double threshold) {
  const std::vector<Contact>& contacts = grasp.contacts;
  const auto lower_at = [&](double r) {
    for (auto& u : uncertainty) u.position = r;
    const auto combined = CombineObjectPoseUncertainty(contacts, model.conventions.reference_point, uncertainty, pose);
    return ScaledWorstCaseLower(nominal_lower, WorstCaseShift(model, grasp, combined));
  };
  if (!(lower_at(0.0) > threshold)) return 0.0;
  double lo = 0.0;
  double hi = model.conventions.torque_radius;
  for (int k = 0; k < 200 && lower_at(hi) > threshold; ++k) {
    lo = hi;
    hi *= 2.0;
  }
  for (int k = 0; k < 200 && hi - lo > 1e-13 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (lower_at(mid) > threshold ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

void ContactUncertainty::Validate(int index) const {
  GRASPQ_THROW_UNLESS(std::isfinite(position) && position >= 0.0, "contact ", index,
                      ": uncertainty.position must be a finite number >= 0, got ", position);
  GRASPQ_THROW_UNLESS(std::isfinite(normal_angle) && normal_angle >= 0.0 && normal_angle < 0.5 * kPi, "contact ",
                      index, ": uncertainty.normal_angle must be in [0, pi/2) rad (below 90 degrees), got ",
                      normal_angle);
}

void ObjectPoseUncertainty::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(translation) && translation >= 0.0,
                      "uncertainty.object_pose.translation must be a finite number >= 0, got ", translation);
  GRASPQ_THROW_UNLESS(std::isfinite(rotation) && rotation >= 0.0 && rotation < 0.5 * kPi,
                      "uncertainty.object_pose.rotation must be in [0, pi/2) rad (below 90 degrees), got ", rotation);
}

std::vector<ContactUncertainty> CombineObjectPoseUncertainty(const std::vector<Contact>& contacts,
                                                             const Eigen::Vector3d& c,
                                                             const std::vector<ContactUncertainty>& uncertainty,
                                                             const ObjectPoseUncertainty& pose) {
  GRASPQ_THROW_UNLESS(uncertainty.size() == contacts.size(), "uncertainty: one entry per contact expected (",
                      contacts.size(), "), got ", uncertainty.size());
  std::vector<ContactUncertainty> out = uncertainty;
  if (!pose.Active()) return out;
  for (std::size_t j = 0; j < out.size(); ++j) {
    // ‖(Rᵀ − I)(p − c) − Rᵀt‖ ≤ 2 sin(φ/2)·‖p − c‖ + τ; frame angles add along SO(3)'s geodesics.
    out[j].position += pose.translation + ChordFactor(pose.rotation) * (contacts[j].p_WC - c).norm();
    out[j].normal_angle += pose.rotation;
    GRASPQ_THROW_UNLESS(out[j].normal_angle < 0.5 * kPi, "contact ", j,
                        ": uncertainty.normal_angle + object_pose.rotation must stay below pi/2 rad, got ",
                        out[j].normal_angle);
  }
  return out;
}

void WorstCaseOptions::Validate() const {
  epsilon.Validate();
  object_pose.Validate();
  GRASPQ_THROW_UNLESS(samples >= 0 && samples <= 1000000, "uncertainty.samples must be in [0, 1e6], got ", samples);
  GRASPQ_THROW_UNLESS(std::isfinite(icr_threshold) && icr_threshold >= 0.0,
                      "uncertainty.icr_threshold must be a finite number >= 0 [N], got ", icr_threshold);
}

double CertifiedWorstCaseLower(double nominal_lower, double support_shift) {
  return nominal_lower - support_shift * (1.0 + 1e-12) - 4.0 * std::numeric_limits<double>::epsilon() * nominal_lower;
}

const char* ToString(WorstCaseStatus status) {
  switch (status) {
    case WorstCaseStatus::kCertified: return "certified";
    case WorstCaseStatus::kVacuous: return "vacuous";
    case WorstCaseStatus::kNotRobust: return "not_robust";
    case WorstCaseStatus::kNotForceClosure: return "not_force_closure";
    case WorstCaseStatus::kUndecided: return "undecided";
    case WorstCaseStatus::kNotCertifiable: return "not_certifiable";
  }
  return "unknown";
}

std::vector<double> ContactWrenchShifts(const WrenchSpaceModel& model, const std::vector<Contact>& contacts,
                                        const std::vector<ContactUncertainty>& uncertainty) {
  GRASPQ_THROW_UNLESS(uncertainty.size() == model.contacts.size() && contacts.size() == model.contacts.size(),
                      "uncertainty: one entry per contact expected (", model.contacts.size(), "), got ",
                      uncertainty.size());
  const double rho = model.conventions.torque_radius;
  const Eigen::Vector3d& c = model.conventions.reference_point;
  std::vector<double> delta(model.contacts.size(), 0.0);
  for (std::size_t j = 0; j < model.contacts.size(); ++j) {
    const ContactWrenchSet& set = model.contacts[j];
    const ContactUncertainty& u = uncertainty[j];
    const double s = ChordFactor(u.normal_angle);
    const double arm = (contacts[static_cast<std::size_t>(set.contact_index)].p_WC - c).norm();
    const double force = LargestForce(set);
    // w' − w = [R f − f; ((p' − p) × R f + (p − c) × (R f − f)) / ρ] and the torsion column's n' − n.
    delta[j] = force * std::hypot(s, (u.position + arm * s) / rho) + set.torsional_friction * force * s / rho;
  }
  return delta;
}

double SupportShiftBound(const WrenchSpaceModel& model, const std::vector<Contact>& contacts,
                         const std::vector<ContactUncertainty>& uncertainty) {
  GRASPQ_THROW_UNLESS(model.statics == nullptr,
                      "SupportShiftBound: force_limits statics has its own bound (StaticsSupportShift)");
  const std::vector<double> delta = ContactWrenchShifts(model, contacts, uncertainty);
  double shift = 0.0;
  for (const ActuatorGroup& g : model.groups) {
    double worst = 0.0;
    for (std::size_t k = 0; k < g.contacts.size(); ++k) {
      worst = std::max(worst, g.weights[k] * delta[static_cast<std::size_t>(g.contacts[k])]);
    }
    shift += worst;
  }
  return shift;
}

std::optional<double> WorstCaseLowerBound(const WrenchSpaceModel& model, const Grasp& grasp,
                                          const std::vector<ContactUncertainty>& combined, double nominal_lower) {
  const StaticsShift shift = WorstCaseShift(model, grasp, combined);
  if (!shift.certifiable) return std::nullopt;
  return ScaledWorstCaseLower(nominal_lower, shift);
}

Grasp PerturbGrasp(const Grasp& nominal, const WrenchConventions& conventions,
                   const std::vector<Eigen::Vector3d>& dp, const std::vector<Eigen::Matrix3d>& R) {
  GRASPQ_THROW_UNLESS(dp.size() == nominal.contacts.size() && R.size() == nominal.contacts.size(),
                      "PerturbGrasp: one displacement and one rotation per contact expected");
  Grasp g = nominal;
  g.reference_point = conventions.reference_point;
  g.torque_radius = conventions.torque_radius;
  g.object.reset();
  for (std::size_t j = 0; j < g.contacts.size(); ++j) {
    Contact& c = g.contacts[j];
    const Eigen::Matrix3d frame = ContactFrame(nominal.contacts[j]);
    c.p_WC += dp[j];
    c.n_WC = R[j] * frame.col(2);
    c.t1_WC = R[j] * frame.col(0);
  }
  if (g.statics) {  // the point moves on its link: v(p + dp) = v(p) + ω × dp
    GRASPQ_THROW_UNLESS(g.statics->angular_jacobians.size() == g.contacts.size(),
                        "statics.angular_jacobians (hand_angular_jacobian in a grasp file): a perturbed grasp "
                        "under force_limits statics needs the angular Jacobian of every contact's link");
    for (std::size_t j = 0; j < g.contacts.size(); ++j) {
      Eigen::Matrix3d skew;
      skew << 0.0, -dp[j].z(), dp[j].y(), dp[j].z(), 0.0, -dp[j].x(), -dp[j].y(), dp[j].x(), 0.0;
      g.statics->jacobians[j] -= skew * g.statics->angular_jacobians[j];
    }
  }
  return g;
}

WorstCaseResult ComputeWorstCaseEpsilon(const Grasp& grasp, WrenchSpace space,
                                        const std::vector<ContactUncertainty>& uncertainty,
                                        const WorstCaseOptions& options) {
  options.Validate();
  GRASPQ_THROW_UNLESS(uncertainty.size() == grasp.contacts.size(), "uncertainty: one entry per contact expected (",
                      grasp.contacts.size(), "), got ", uncertainty.size());
  for (std::size_t j = 0; j < uncertainty.size(); ++j) uncertainty[j].Validate(static_cast<int>(j));
  const WrenchSpaceModel model = BuildWrenchSpace(grasp, space);
  WorstCaseResult out;
  out.space = space;
  out.uncertainty = uncertainty;
  out.object_pose = options.object_pose;
  out.combined =
      CombineObjectPoseUncertainty(grasp.contacts, model.conventions.reference_point, uncertainty, options.object_pose);
  out.conventions = model.conventions;
  const StaticsShift shift = WorstCaseShift(model, grasp, out.combined);
  out.support_shift = shift.shift;
  out.force_scale = shift.scale;
  out.nominal = ComputeEpsilon(model, options.epsilon);
  const EpsilonResult& nominal = out.nominal;
  if (nominal.status == EpsilonStatus::kNotForceClosure || nominal.status == EpsilonStatus::kDegenerate ||
      nominal.status == EpsilonStatus::kUnboundedForce) {
    out.status = WorstCaseStatus::kNotForceClosure;
    if (options.icr) out.icr_radius = 0.0;
    return out;
  }
  out.upper = nominal.upper;
  const double certified = ScaledWorstCaseLower(nominal.lower, shift);
  if (!shift.certifiable) {
    out.status = WorstCaseStatus::kNotCertifiable;
  } else if (nominal.status == EpsilonStatus::kUndecided) {
    out.status = WorstCaseStatus::kUndecided;
  } else {
    out.status = certified > 0.0 ? WorstCaseStatus::kCertified : WorstCaseStatus::kVacuous;
    out.lower = std::max(0.0, certified);
  }

  // Upper bound: explicit grasps at the extreme points of the set. With an object-pose uncertainty the
  // object is first moved by exactly τ and turned by exactly φ about a random axis (seen from the object:
  // every contact p ↦ Rᵀ(p − c − t) + c, frames turned by Rᵀ); then every contact is moved by exactly r_j
  // in a random direction and its frame tilted by exactly θ_j about a random axis perpendicular to the
  // normal. Every sample is a member of the set.
  std::mt19937_64 rng(options.seed);
  const std::size_t nc = grasp.contacts.size();
  const Eigen::Vector3d& c = model.conventions.reference_point;
  std::vector<Eigen::Vector3d> dp(nc);
  std::vector<Eigen::Matrix3d> R(nc);
  for (int k = 0; k < options.samples; ++k) {
    Eigen::Matrix3d pose_R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d pose_t = Eigen::Vector3d::Zero();
    if (options.object_pose.Active()) {
      pose_R = Eigen::AngleAxisd(options.object_pose.rotation, RandomUnit(rng)).toRotationMatrix();
      pose_t = options.object_pose.translation * RandomUnit(rng);
    }
    for (std::size_t j = 0; j < nc; ++j) {
      const Eigen::Vector3d p = grasp.contacts[j].p_WC;
      const Eigen::Vector3d moved = pose_R.transpose() * (p - c - pose_t) + c;
      const Eigen::Vector3d n = pose_R.transpose() * ContactFrame(grasp.contacts[j]).col(2);
      dp[j] = moved - p + uncertainty[j].position * RandomUnit(rng);
      R[j] = Eigen::AngleAxisd(uncertainty[j].normal_angle, RandomPerpendicular(n, rng)).toRotationMatrix() *
             pose_R.transpose();
    }
    const Grasp perturbed = PerturbGrasp(grasp, model.conventions, dp, R);
    const EpsilonResult r = ComputeEpsilon(perturbed, space, options.epsilon);
    ++out.samples;
    const bool fails = r.status == EpsilonStatus::kNotForceClosure || r.status == EpsilonStatus::kDegenerate;
    const double upper = fails ? 0.0 : r.upper;
    if (upper < out.upper) {
      out.upper = upper;
      out.worst_sample = k;
      if (fails) {
        out.status = WorstCaseStatus::kNotRobust;
        out.witness = perturbed.contacts;
      }
    }
    // A sample below the certified bound would be a defect of the bound (or of Q_ε's certification).
    GRASPQ_DEMAND(fails ? out.lower == 0.0 : out.lower <= r.upper + r.rounding_allowance,
                  "worst-case lower bound ", out.lower, " above the certified upper bound ", r.upper,
                  " of perturbed grasp sample ", k, " (seed ", options.seed, ")");
  }
  if (out.status == WorstCaseStatus::kNotRobust) out.upper = 0.0;
  if (options.icr) {
    out.icr_radius = nominal.status == EpsilonStatus::kForceClosure && shift.certifiable
                         ? IcrRadius(model, grasp, uncertainty, options.object_pose, nominal.lower,
                                     options.icr_threshold)
                         : 0.0;
  }
  return out;
}

}  // namespace graspq::quality
