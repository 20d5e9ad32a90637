#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/quality/statics_force_set.h"
#include "statics_lp.h"

namespace graspq::quality {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int Find(std::vector<int>* parent, int a) {
  while ((*parent)[a] != a) a = (*parent)[a] = (*parent)[(*parent)[a]];
  return a;
}

void Unite(std::vector<int>* parent, int a, int b) { (*parent)[Find(parent, a)] = Find(parent, b); }

// One contact's cone edges e_k (3-vectors, world): unit normal component for the normal bound,
// unit length for the magnitude bound, so that Σ_k λ_k is f_n (or bounds ‖f‖).
Eigen::Matrix3Xd ContactEdges(const ContactWrenchSet& set, const ConeOptions& cone) {
  const double mu = set.friction;
  const double beta = set.force_bound == ForceBound::kNormal ? 1.0 : 1.0 / std::sqrt(1.0 + mu * mu);
  const int edges = mu > 0.0 ? cone.edges : 1;
  Eigen::Matrix3Xd e(3, edges);
  for (int j = 0; j < edges; ++j) {
    const double theta = 2.0 * M_PI * j / cone.edges;
    e.col(j) = beta * (set.frame.col(2) + mu * (std::cos(theta) * set.frame.col(0) +
                                                std::sin(theta) * set.frame.col(1)));
  }
  return e;
}

// Appends rows to constraints.
void AddRow(internal::LpConstraints* k, const Eigen::RowVectorXd& row, double lo, double hi) {
  if (row.cwiseAbs().maxCoeff() == 0.0) return;  // 0 ∈ [lo, hi] always: nothing to constrain
  const Eigen::Index r = k->A.rows();
  k->A.conservativeResize(r + 1, row.size());
  k->A.row(r) = row;
  k->lo.conservativeResize(r + 1);
  k->hi.conservativeResize(r + 1);
  k->lo[r] = lo;
  k->hi[r] = hi;
}

// Everything about one group of contacts that share joints.
struct Group {
  std::vector<int> contacts;
  std::vector<int> joints;
  std::vector<int> column_contact;  // contact of each LP column
  Matrix6Xd generators;             // wrench per unit coefficient
  Eigen::MatrixXd torques;          // |joints| × cols: joint torque per unit coefficient
};

// Appends the per-link caps (force_limits.h, HandStatics::contact_caps) to a group's rows.
internal::LpConstraints AddCaps(internal::LpConstraints k, const Group& g,
                                const std::vector<Contact>& contacts, const HandStatics& statics,
                                const std::vector<int>& columns) {
  const auto cols = static_cast<Eigen::Index>(columns.size());
  if (statics.contact_caps.size() > 0) {
    // One cap per link: contacts with the same non-empty link label share the smallest of their
    // caps (so that splitting a contact into coincident copies does not multiply its cap).
    std::vector<bool> done(contacts.size(), false);
    for (int i : g.contacts) {
      if (done[i]) continue;
      std::vector<int> patch;
      for (int j : g.contacts) {
        if (j == i || (!contacts[i].link.empty() && contacts[j].link == contacts[i].link))
          patch.push_back(j);
      }
      double cap = kInf;
      for (int j : patch) {
        done[j] = true;
        cap = std::min(cap, statics.contact_caps[j]);
      }
      if (!std::isfinite(cap)) continue;
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(cols);
      for (Eigen::Index j = 0; j < cols; ++j) {
        const int owner = g.column_contact[columns[j]];
        for (int p : patch) row[j] = owner == p ? 1.0 : row[j];
      }
      AddRow(&k, row, -kInf, cap);
    }
  }
  return k;
}

// The rows of a group's force set: joint limits (always), the actuation (if `actuation`), caps.
internal::LpConstraints GroupRows(const Group& g, const std::vector<Contact>& contacts,
                                  const HandStatics& statics, bool actuation,
                                  const std::vector<int>& columns) {
  internal::LpConstraints k;
  const auto cols = static_cast<Eigen::Index>(columns.size());
  k.A.resize(0, cols);
  Eigen::MatrixXd tau(g.torques.rows(), cols);
  for (Eigen::Index j = 0; j < cols; ++j) tau.col(j) = g.torques.col(columns[j]);
  for (std::size_t q = 0; q < g.joints.size(); ++q) {
    const double limit = statics.joint_torque_limits[g.joints[q]];
    if (std::isfinite(limit)) AddRow(&k, tau.row(static_cast<Eigen::Index>(q)), -limit, limit);
  }
  if (actuation && !statics.IndependentJoints()) {
    // M = [T N] on the group's joints: τ = T e + N s. Rows of Uᵀ outside range(M) must be 0; the
    // efforts are e = (pseudo-inverse of M, its first rows)·τ.
    std::vector<int> t_cols;
    std::vector<int> n_cols;
    auto touches = [&](const Eigen::MatrixXd& m, Eigen::Index c) {
      for (int q : g.joints) {
        if (m(q, c) != 0.0) return true;
      }
      return false;
    };
    for (Eigen::Index c = 0; c < statics.transmission.cols(); ++c) {
      if (touches(statics.transmission, c)) t_cols.push_back(static_cast<int>(c));
    }
    for (Eigen::Index c = 0; c < statics.structure.cols(); ++c) {
      if (touches(statics.structure, c)) n_cols.push_back(static_cast<int>(c));
    }
    const auto nq = static_cast<Eigen::Index>(g.joints.size());
    const auto nm = static_cast<Eigen::Index>(t_cols.size() + n_cols.size());
    Eigen::MatrixXd M(nq, nm);
    for (Eigen::Index q = 0; q < nq; ++q) {
      for (std::size_t a = 0; a < t_cols.size(); ++a)
        M(q, static_cast<Eigen::Index>(a)) = statics.transmission(g.joints[q], t_cols[a]);
      for (std::size_t b = 0; b < n_cols.size(); ++b)
        M(q, static_cast<Eigen::Index>(t_cols.size() + b)) = statics.structure(g.joints[q], n_cols[b]);
    }
    if (nm == 0) {
      // No actuator or structure acts on these joints (or the group has none, a palm contact):
      // passive joints carry no torque, τ_q = 0 (force_limits.h).
      for (Eigen::Index q = 0; q < nq; ++q) AddRow(&k, tau.row(q), 0.0, 0.0);
      return AddCaps(k, g, contacts, statics, columns);
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    Eigen::Index rank = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-10 * sv[0] ? 1 : 0;
    GRASPQ_THROW_UNLESS(rank == nm, "statics.transmission/structure: the ", nm,
                        " columns acting on joints of contact group of contact ", g.contacts[0],
                        " are linearly dependent (rank ", rank, "); [T N] needs full column rank");
    const Eigen::MatrixXd U = svd.matrixU();
    for (Eigen::Index i = rank; i < nq; ++i) AddRow(&k, U.col(i).transpose() * tau, 0.0, 0.0);
    if (rank > 0) {
      const Eigen::MatrixXd pinv = svd.matrixV() *
                                   sv.head(rank).cwiseInverse().asDiagonal() *
                                   U.leftCols(rank).transpose();  // nm × nq
      for (std::size_t a = 0; a < t_cols.size(); ++a) {
        const double lo = statics.effort_lower[t_cols[a]];
        const double hi = statics.effort_upper[t_cols[a]];
        if (std::isfinite(lo) || std::isfinite(hi))
          AddRow(&k, pinv.row(static_cast<Eigen::Index>(a)) * tau, lo, hi);
      }
      if (statics.structure_lower.size() > 0) {  // one-sided structure reactions (stops)
        for (std::size_t b = 0; b < n_cols.size(); ++b) {
          const double lo = statics.structure_lower[n_cols[b]];
          const double hi = statics.structure_upper[n_cols[b]];
          if (std::isfinite(lo) || std::isfinite(hi))
            AddRow(&k, pinv.row(static_cast<Eigen::Index>(t_cols.size() + b)) * tau, lo, hi);
        }
      }
    }
  }
  return AddCaps(k, g, contacts, statics, columns);
}

StaticsBlock MakeBlock(const Group& g, const std::vector<Contact>& contacts,
                       const HandStatics& statics, bool actuation,
                       const std::vector<int>& columns, std::vector<ContactForceStatus>* status) {
  StaticsBlock block;
  const auto cols = static_cast<Eigen::Index>(columns.size());
  block.generators.resize(6, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    block.generators.col(j) = g.generators.col(columns[j]);
    const int i = g.column_contact[columns[j]];
    if (block.contacts.empty() || block.contacts.back() != i) block.contacts.push_back(i);
  }
  block.lp = std::make_shared<internal::StaticsLp>(GroupRows(g, contacts, statics, actuation, columns));
  block.bounded = block.lp->Bounded();
  block.coefficient_bound = block.bounded ? block.lp->CoefficientBound() : kInf;
  for (int i : block.contacts) {
    if (block.bounded) continue;
    std::vector<int> mine;
    for (Eigen::Index j = 0; j < cols; ++j) {
      if (g.column_contact[columns[j]] == i) mine.push_back(static_cast<int>(j));
    }
    if (!block.lp->ColumnsBounded(mine)) (*status)[i] = ContactForceStatus::kUnbounded;
  }
  return block;
}

}  // namespace

std::shared_ptr<const StaticsSpace> BuildStaticsSpace(const std::vector<Contact>& contacts,
                                                      const std::vector<ContactWrenchSet>& sets,
                                                      const WrenchConventions& conventions,
                                                      const HandStatics& statics,
                                                      WrenchSpace space) {
  const int nc = static_cast<int>(contacts.size());
  statics.Validate(nc);
  GRASPQ_THROW_UNLESS(conventions.cone.model == ConeModel::kLinear,
                      "force_limits statics: needs a linear friction cone (cone.model = linear); "
                      "the exact cone is not supported under statics");
  for (int i = 0; i < nc; ++i) {
    GRASPQ_THROW_UNLESS(sets[i].torsional_friction == 0.0, "contact ", i,
                        ": soft-finger contacts are not supported by force_limits statics (the "
                        "torsional moment needs the link's angular Jacobian)");
  }
  const auto nq = static_cast<int>(statics.joint_torque_limits.size());
  // Groups: joints coupled by a column of T or N, and contacts through the joints they move.
  std::vector<int> parent(static_cast<std::size_t>(nq));
  std::iota(parent.begin(), parent.end(), 0);
  auto couple = [&](const Eigen::MatrixXd& m) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      int first = -1;
      for (int q = 0; q < nq; ++q) {
        if (m(q, c) == 0.0) continue;
        if (first < 0) first = q; else Unite(&parent, q, first);
      }
    }
  };
  couple(statics.transmission);
  couple(statics.structure);
  std::vector<std::vector<int>> contact_joints(static_cast<std::size_t>(nc));
  for (int i = 0; i < nc; ++i) {
    for (int q = 0; q < nq; ++q) {
      if (statics.jacobians[i].col(q).cwiseAbs().maxCoeff() > 0.0) contact_joints[i].push_back(q);
    }
    for (std::size_t a = 1; a < contact_joints[i].size(); ++a)
      Unite(&parent, contact_joints[i][a], contact_joints[i][0]);
  }
  auto out = std::make_shared<StaticsSpace>();
  out->minkowski_sum = space != WrenchSpace::kS;
  out->group_of_contact.assign(static_cast<std::size_t>(nc), -1);
  out->contact_status.assign(static_cast<std::size_t>(nc), ContactForceStatus::kBounded);
  std::vector<Group> groups;
  std::vector<int> group_of_root(static_cast<std::size_t>(nq), -1);
  for (int i = 0; i < nc; ++i) {
    int g = -1;
    if (!contact_joints[i].empty()) {
      const int root = Find(&parent, contact_joints[i][0]);
      if (group_of_root[root] < 0) {
        group_of_root[root] = static_cast<int>(groups.size());
        groups.emplace_back();
        for (int q = 0; q < nq; ++q) {
          if (Find(&parent, q) == root) groups.back().joints.push_back(q);
        }
      }
      g = group_of_root[root];
    } else {  // moved by no joint (a palm contact): a group of its own with no joint rows
      g = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[g].contacts.push_back(i);
    out->group_of_contact[i] = g;
  }
  out->num_groups = static_cast<int>(groups.size());
  for (Group& g : groups) {
    std::vector<Eigen::Matrix3Xd> edges;
    Eigen::Index cols = 0;
    for (int i : g.contacts) {
      edges.push_back(ContactEdges(sets[i], conventions.cone));
      cols += edges.back().cols();
    }
    g.generators.resize(6, cols);
    g.torques.resize(static_cast<Eigen::Index>(g.joints.size()), cols);
    Eigen::Index col = 0;
    for (std::size_t c = 0; c < g.contacts.size(); ++c) {
      const int i = g.contacts[c];
      for (Eigen::Index k = 0; k < edges[c].cols(); ++k, ++col) {
        g.generators.col(col) = sets[i].force_map * edges[c].col(k);
        for (std::size_t q = 0; q < g.joints.size(); ++q)
          g.torques(static_cast<Eigen::Index>(q), col) =
              statics.jacobians[i].col(g.joints[q]).dot(edges[c].col(k));
        g.column_contact.push_back(i);
      }
    }
    const bool actuation = space != WrenchSpace::kF;
    if (space == WrenchSpace::kS) {
      for (int i : g.contacts) {
        std::vector<int> columns;
        for (Eigen::Index j = 0; j < cols; ++j) {
          if (g.column_contact[j] == i) columns.push_back(static_cast<int>(j));
        }
        out->blocks.push_back(MakeBlock(g, contacts, statics, actuation, columns, &out->contact_status));
      }
    } else {
      std::vector<int> columns(static_cast<std::size_t>(cols));
      std::iota(columns.begin(), columns.end(), 0);
      out->blocks.push_back(MakeBlock(g, contacts, statics, actuation, columns, &out->contact_status));
    }
  }
  bool all_bounded = true;
  for (const StaticsBlock& b : out->blocks) all_bounded = all_bounded && b.bounded;
  if (all_bounded) {
    std::vector<Eigen::MatrixXd> spans;
    Eigen::Index total = 0;
    for (const StaticsBlock& b : out->blocks) {
      const double gmax = b.generators.cols() > 0 ? b.generators.colwise().norm().maxCoeff() : 0.0;
      const double s = b.coefficient_bound * gmax;
      out->scale = out->minkowski_sum ? out->scale + s : std::max(out->scale, s);
      spans.push_back(b.generators * b.lp->SpanBasis());
      total += spans.back().cols();
    }
    out->span.resize(6, total);
    Eigen::Index col = 0;
    for (const Eigen::MatrixXd& s : spans) {
      out->span.middleCols(col, s.cols()) = s;
      col += s.cols();
    }
  } else {
    out->scale = kInf;
  }
  return out;
}

}  // namespace graspq::quality
