#include "graspq/quality/wrench_space.h"

#include <cmath>
#include <limits>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/statics_force_set.h"
#include "svd6.h"

namespace graspq::quality {
namespace {

// Largest ‖w‖ over a contact's wrench set (an upper bound for the exact cone).
double ContactScale(const ContactWrenchSet& set, ConeModel model) {
  if (model == ConeModel::kLinear) {
    double s = 0.0;
    for (Eigen::Index k = 0; k < set.vertices.cols(); ++k)
      s = std::max(s, set.vertices.col(k).norm());
    return s;
  }
  // ‖force_map‖₂ ≤ √(1 + ‖p−c‖²/ρ²); the force is at most f_max·√(1+μ²) long, torsion γ f_max.
  const double fmax = set.max_force;
  const double arm = set.force_map.block<3, 3>(3, 0).norm();  // Frobenius ≥ spectral
  return fmax * (std::sqrt(1.0 + set.friction * set.friction) * std::sqrt(1.0 + arm * arm) +
                 set.torsional_friction * set.torsion_map.norm());
}

}  // namespace

const char* ToString(WrenchSpace space) {
  switch (space) {
    case WrenchSpace::kS:
      return "S";
    case WrenchSpace::kF:
      return "F";
    case WrenchSpace::kU:
      return "U";
  }
  return "?";
}

const char* MeasureName(WrenchSpace space) {
  switch (space) {
    case WrenchSpace::kS:
      return "Q_S";
    case WrenchSpace::kF:
      return "Q_F";
    case WrenchSpace::kU:
      return "Q_U";
  }
  return "Q_?";
}

std::vector<ContactWrenchSet> BuildContactWrenchSets(const Grasp& grasp,
                                                     const WrenchConventions& conventions) {
  const Eigen::Vector3d& c = conventions.reference_point;
  const double rho = conventions.torque_radius;
  const bool linear = conventions.cone.model == ConeModel::kLinear;
  const int m = conventions.cone.edges;
  std::vector<ContactWrenchSet> sets;
  sets.reserve(grasp.contacts.size());
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    const Contact& contact = grasp.contacts[i];
    ContactWrenchSet set;
    set.contact_index = static_cast<int>(i);
    set.force_map.topRows<3>().setIdentity();
    set.force_map.bottomRows<3>() = Skew(contact.p_WC - c) / rho;
    set.frame = ContactFrame(contact);
    const Eigen::Vector3d n = set.frame.col(2);
    const bool soft =
        contact.model == ContactModel::kSoftFinger && contact.torsional_friction > 0.0;
    if (soft) set.torsion_map.tail<3>() = n / rho;
    set.friction = contact.friction;
    set.torsional_friction = soft ? contact.torsional_friction : 0.0;
    set.max_force = contact.max_force;
    set.force_bound = conventions.force_bound;
    if (linear && contact.max_force > 0.0) {
      const double mu = contact.friction;
      const double beta =
          conventions.force_bound == ForceBound::kNormal ? 1.0 : 1.0 / std::sqrt(1.0 + mu * mu);
      const int edges = mu > 0.0 ? m : 1;
      const double fn = contact.max_force * beta;
      set.vertices.resize(6, soft ? 2 * edges : edges);
      for (int j = 0; j < edges; ++j) {
        const double theta = 2.0 * M_PI * j / m;
        const Eigen::Vector3d f =
            fn *
            (n + mu * (std::cos(theta) * set.frame.col(0) + std::sin(theta) * set.frame.col(1)));
        const Vector6d w = set.force_map * f;
        if (soft) {
          const double tau = set.torsional_friction * fn;
          set.vertices.col(2 * j) = w + tau * set.torsion_map;
          set.vertices.col(2 * j + 1) = w - tau * set.torsion_map;
        } else {
          set.vertices.col(j) = w;
        }
      }
    } else {
      set.vertices.resize(6, 0);
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

WrenchSpaceModel BuildWrenchSpace(const Grasp& grasp, WrenchSpace space) {
  WrenchSpaceModel model;
  model.space = space;
  model.conventions = ResolveConventions(grasp);  // validates the grasp
  model.contacts = BuildContactWrenchSets(grasp, model.conventions);
  const int nc = static_cast<int>(grasp.contacts.size());
  if (grasp.statics) {
    model.statics =
        BuildStaticsSpace(grasp.contacts, model.contacts, model.conventions, *grasp.statics, space);
    model.scale = model.statics->scale;
    return model;
  }
  switch (space) {
    case WrenchSpace::kS: {
      ActuatorGroup all;
      for (int j = 0; j < nc; ++j) {
        all.contacts.push_back(j);
        all.weights.push_back(1.0);
      }
      model.groups.push_back(std::move(all));
      break;
    }
    case WrenchSpace::kF:
      for (int j = 0; j < nc; ++j) model.groups.push_back(ActuatorGroup{{j}, {1.0}});
      break;
    case WrenchSpace::kU: {
      GRASPQ_THROW_UNLESS(
          grasp.actuation.has_value(),
          "actuation: GWS_U (Q_U) needs an actuation matrix and the grasp has none");
      const Eigen::MatrixXd& A = *grasp.actuation;
      for (Eigen::Index a = 0; a < A.rows(); ++a) {
        ActuatorGroup group;
        for (int j = 0; j < nc; ++j) {
          if (A(a, j) > 0.0) {
            group.contacts.push_back(j);
            group.weights.push_back(A(a, j));
          }
        }
        model.groups.push_back(std::move(group));
      }
      break;
    }
  }
  const ConeModel cone = model.conventions.cone.model;
  for (const ActuatorGroup& group : model.groups) {
    double s = 0.0;
    for (std::size_t k = 0; k < group.contacts.size(); ++k) {
      s = std::max(s, group.weights[k] * ContactScale(model.contacts[group.contacts[k]], cone));
    }
    model.scale += s;
  }
  return model;
}

WrenchSpaceRank ComputeWrenchSpaceRank(const WrenchSpaceModel& model) {
  std::vector<bool> reached(model.contacts.size(), false);
  for (const ActuatorGroup& g : model.groups) {
    for (int j : g.contacts) reached[j] = true;
  }
  std::vector<Vector6d> columns;
  if (model.statics) {
    for (Eigen::Index k = 0; k < model.statics->span.cols(); ++k)
      columns.push_back(model.statics->span.col(k));
    std::fill(reached.begin(), reached.end(), false);  // the contacts' own sets are not used
  }
  const bool linear = model.conventions.cone.model == ConeModel::kLinear;
  for (std::size_t j = 0; j < model.contacts.size(); ++j) {
    const ContactWrenchSet& set = model.contacts[j];
    if (!reached[j] || set.max_force <= 0.0) continue;
    if (linear) {
      for (Eigen::Index k = 0; k < set.vertices.cols(); ++k) columns.push_back(set.vertices.col(k));
    } else {
      const double fmax = set.max_force;
      columns.push_back(fmax * set.force_map * set.frame.col(2));
      if (set.friction > 0.0) {
        columns.push_back(fmax * set.friction * set.force_map * set.frame.col(0));
        columns.push_back(fmax * set.friction * set.force_map * set.frame.col(1));
      }
      if (set.torsional_friction > 0.0) {
        columns.push_back(fmax * set.torsional_friction * set.torsion_map);
      }
    }
  }
  WrenchSpaceRank result;
  if (columns.empty()) {
    result.rank = 0;
    result.condition = 0.0;
    result.null_direction = Vector6d::Unit(0);
    return result;
  }
  Eigen::MatrixXd M(6, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) M.col(static_cast<Eigen::Index>(k)) = columns[k];
  Vector6d sigma;
  Matrix6d U;
  internal::LeftSingular6(M, &sigma, &U);
  const double smax = sigma[0];
  int rank = 0;
  for (int k = 0; k < 6; ++k) {
    if (sigma[k] > kRankTolerance * smax) ++rank;
  }
  result.rank = rank;
  result.condition = smax > 0.0 ? sigma[5] / smax : 0.0;
  result.principal_directions = U;
  // Column 5 of the full U is orthogonal to the span when rank < 6 (also when K < 6).
  result.null_direction = U.col(5);
  return result;
}

std::int64_t ExplicitPointCount(const WrenchSpaceModel& model) {
  GRASPQ_THROW_UNLESS(model.conventions.cone.model == ConeModel::kLinear,
                      "explicit method: needs a linear friction cone (an exact cone has no finite "
                      "point set); use the support-function method");
  GRASPQ_THROW_UNLESS(!model.statics,
                      "explicit method: force_limits statics has no finite point set here; use "
                      "the support-function method");
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  std::int64_t total = 1;
  for (const ActuatorGroup& g : model.groups) {
    std::int64_t k = 1;
    for (int j : g.contacts) k += model.contacts[j].vertices.cols();
    if (total > kMax / k) return kMax;
    total *= k;
  }
  return total;
}

Matrix6Xd ExplicitWrenchPoints(const WrenchSpaceModel& model, std::int64_t max_points) {
  const std::int64_t count = ExplicitPointCount(model);
  GRASPQ_THROW_UNLESS(count <= max_points, "explicit method: ", MeasureName(model.space), " with ",
                      model.contacts.size(), " contacts needs ", count,
                      " Minkowski points, more than the limit of ", max_points,
                      " (use the support-function method, or raise the limit)");
  // Per group: the origin and the weighted vertices of its contacts.
  std::vector<Matrix6Xd> group_points;
  for (const ActuatorGroup& g : model.groups) {
    Eigen::Index k = 1;
    for (int j : g.contacts) k += model.contacts[j].vertices.cols();
    Matrix6Xd pts(6, k);
    pts.col(0).setZero();
    Eigen::Index col = 1;
    for (std::size_t a = 0; a < g.contacts.size(); ++a) {
      const Matrix6Xd& v = model.contacts[g.contacts[a]].vertices;
      pts.middleCols(col, v.cols()) = g.weights[a] * v;
      col += v.cols();
    }
    group_points.push_back(std::move(pts));
  }
  Matrix6Xd points(6, static_cast<Eigen::Index>(count));
  std::vector<Eigen::Index> digit(group_points.size(), 0);
  Vector6d sum = Vector6d::Zero();
  for (std::int64_t idx = 0; idx < count; ++idx) {
    sum.setZero();
    for (std::size_t g = 0; g < group_points.size(); ++g) sum += group_points[g].col(digit[g]);
    points.col(static_cast<Eigen::Index>(idx)) = sum;
    for (std::size_t g = 0; g < group_points.size(); ++g) {  // odometer increment
      if (++digit[g] < group_points[g].cols()) break;
      digit[g] = 0;
    }
  }
  return points;
}

}  // namespace graspq::quality
